//! Resolved scalars and the batched reads and writes of an exchange.

use crate::description::{ScalarVariable, VarType};
use crate::error::Result;
use crate::instance::Instance;

/// A resolved scalar: instance index, value reference, element (FMI 3.0 arrays), type.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct Slot {
    pub(super) inst: usize,
    pub(super) vr: u32,
    /// Element index and element count of `vr` (0 and 1 for a scalar).
    pub(super) elem: u32,
    pub(super) count: u32,
    pub(super) ty: VarType,
}

/// Batched reads (or writes) of several scalars: one FMI call per instance and type, each
/// value reference once (an FMI 3.0 array with all its elements).
#[derive(Debug, Default, Clone)]
pub(super) struct Batch {
    groups: Vec<Group>,
}

/// The value references of one instance and type in a [`Batch`].
#[derive(Debug, Clone)]
struct Group {
    inst: usize,
    ty: VarType,
    vrs: Vec<u32>,
    /// Element count of each of `vrs`.
    counts: Vec<u32>,
    /// `(position in the caller's values, offset in the transfer buffer)` per scalar.
    pos: Vec<(usize, usize)>,
    /// The transfer buffer for Reals, reused so that an exchange does not allocate.
    reals: Vec<f64>,
    /// Elements in the transfer (the sum of the element counts of `vrs`).
    len: usize,
    /// Writes of arrays of which only some elements are written start from the current
    /// values, read once before the first write.
    primed: bool,
    /// `Some(p)` when the group's Reals are the caller's values `p..p + len` in transfer
    /// order (scalars, each once): the FMI call then reads or writes them in place.
    direct: Option<usize>,
}

impl Batch {
    pub(super) fn new(slots: &[Slot]) -> Batch {
        let mut groups: Vec<Group> = Vec::new();
        for (p, s) in slots.iter().enumerate() {
            let ty = match s.ty {
                VarType::Enumeration => VarType::Integer,
                t => t,
            };
            let gi = match groups.iter().position(|g| g.inst == s.inst && g.ty == ty) {
                Some(i) => i,
                None => {
                    groups.push(Group {
                        inst: s.inst,
                        ty,
                        vrs: Vec::new(),
                        counts: Vec::new(),
                        pos: Vec::new(),
                        reals: Vec::new(),
                        len: 0,
                        primed: true,
                        direct: None,
                    });
                    groups.len() - 1
                }
            };
            let g = &mut groups[gi];
            // Offset of the value reference in the transfer: found, or appended.
            let mut base = 0;
            let mut found = false;
            for (&vr, &n) in g.vrs.iter().zip(&g.counts) {
                if vr == s.vr {
                    found = true;
                    break;
                }
                base += n as usize;
            }
            if !found {
                g.vrs.push(s.vr);
                g.counts.push(s.count);
                g.len += s.count as usize;
                g.reals.resize(g.len, 0.0);
                g.primed &= s.count == 1;
            }
            g.pos.push((p, base + s.elem as usize));
        }
        for g in &mut groups {
            let p0 = g.pos.first().map_or(0, |&(p, _)| p);
            let in_order = g
                .pos
                .iter()
                .enumerate()
                .all(|(k, &(p, o))| o == k && p == p0 + k);
            g.direct = (g.ty == VarType::Real && g.len == g.pos.len() && in_order).then_some(p0);
        }
        Batch { groups }
    }

    pub(super) fn read(&mut self, instances: &mut [Instance], out: &mut [f64]) -> Result<()> {
        for g in &mut self.groups {
            let i = &mut instances[g.inst];
            match g.ty {
                VarType::Real => match g.direct {
                    Some(p) => i.get_real_into(&g.vrs, &mut out[p..p + g.len])?,
                    None => {
                        i.get_real_into(&g.vrs, &mut g.reals)?;
                        for &(p, o) in &g.pos {
                            out[p] = g.reals[o];
                        }
                    }
                },
                VarType::Integer => {
                    let v = i.get_integer(&g.vrs)?;
                    for &(p, o) in &g.pos {
                        out[p] = f64::from(v[o]);
                    }
                }
                VarType::Boolean => {
                    let v = i.get_boolean(&g.vrs)?;
                    for &(p, o) in &g.pos {
                        out[p] = if v[o] { 1.0 } else { 0.0 };
                    }
                }
                VarType::String | VarType::Enumeration | VarType::Unsupported(_) => {
                    unreachable!("checked at resolution")
                }
            }
        }
        Ok(())
    }

    pub(super) fn write(&mut self, instances: &mut [Instance], values: &[f64]) -> Result<()> {
        for g in &mut self.groups {
            let i = &mut instances[g.inst];
            match g.ty {
                VarType::Real => match g.direct {
                    Some(p) => i.set_real(&g.vrs, &values[p..p + g.len])?,
                    None => {
                        if !g.primed {
                            i.get_real_into(&g.vrs, &mut g.reals)?;
                            g.primed = true;
                        }
                        for &(p, o) in &g.pos {
                            g.reals[o] = values[p];
                        }
                        i.set_real(&g.vrs, &g.reals)?
                    }
                },
                VarType::Integer => {
                    let mut v = if g.primed {
                        vec![0; g.len]
                    } else {
                        i.get_integer(&g.vrs)?
                    };
                    for &(p, o) in &g.pos {
                        v[o] = values[p] as i32;
                    }
                    i.set_integer(&g.vrs, &v)?
                }
                VarType::Boolean => {
                    let mut v = if g.primed {
                        vec![false; g.len]
                    } else {
                        i.get_boolean(&g.vrs)?
                    };
                    for &(p, o) in &g.pos {
                        v[o] = values[p] != 0.0;
                    }
                    i.set_boolean(&g.vrs, &v)?
                }
                VarType::String | VarType::Enumeration | VarType::Unsupported(_) => {
                    unreachable!("checked at resolution")
                }
            }
        }
        Ok(())
    }
}

impl Slot {
    pub(super) fn of(inst: usize, v: &ScalarVariable) -> Slot {
        Slot {
            inst,
            vr: v.value_reference,
            elem: v.index(),
            count: v.count(),
            ty: v.var_type,
        }
    }
}
