//! The independently propagated units: what they are built from, their decompositions
//! (shared between sign-similar blocks), and the merge of the isolated ones.

use super::dense::Dense;
use super::modal::Modal;
use crate::lti::eig::{eigen, eigen_packed, sign_similarity};
use crate::lti::sparse::sparse_left;
use nalgebra::DMatrix;
use num_complex::Complex64;

#[derive(Clone, Debug)]
pub(super) enum Kind {
    Modal(Box<Modal>),
    Dense(Box<Dense>),
}

/// What a unit is built from: its span (own states, then the feeder's), the inputs reaching
/// the span, the outputs it owns, and the span's matrices.
pub(super) struct UnitSpec {
    pub(super) span: Vec<usize>,
    pub(super) nr: usize,
    pub(super) feeder: Option<usize>,
    pub(super) inputs: Vec<usize>,
    pub(super) outputs: Vec<usize>,
    pub(super) a: DMatrix<f64>,
    pub(super) b: DMatrix<f64>,
    pub(super) c: DMatrix<f64>,
    pub(super) force_dense: bool,
}

/// One independently propagated unit.
#[derive(Clone, Debug)]
pub(super) struct Unit {
    /// Its states as columns of the symmetry basis.
    pub(super) states: Vec<usize>,
    /// Pattern input channels reaching it, and the pattern outputs it owns.
    pub(super) inputs: Vec<usize>,
    pub(super) outputs: Vec<usize>,
    pub(super) a: DMatrix<f64>,
    /// Its output rows over its states.
    pub(super) c: DMatrix<f64>,
    pub(super) cond: f64,
    pub(super) kind: Kind,
}

impl Unit {
    pub(super) fn state_len(&self) -> usize {
        match &self.kind {
            Kind::Modal(m) => 2 * m.lam.len(),
            Kind::Dense(d) => d.n(),
        }
    }

    /// `||A V - V Lambda||_F / (||A||_F ||V||_F)` over its own states: of the decomposition
    /// its propagation uses (a modal unit), or of one computed here (a dense unit, whose
    /// eigenvectors were too badly conditioned to propagate with). Only reports ask for it,
    /// so the build does not spend the product `A V` (for an asymmetric rig's 890-state unit,
    /// a tenth of the build).
    pub(super) fn residual(&self) -> Result<f64, String> {
        let n = match &self.kind {
            Kind::Modal(m) => m.v.nrows(),
            Kind::Dense(_) => self.states.len(),
        };
        let a = self.a.view((0, 0), (n, n));
        let owned;
        let (lam, v) = match &self.kind {
            Kind::Modal(m) => (m.lam.as_slice(), &m.v),
            Kind::Dense(_) => {
                owned = eigen(&a.into_owned())?;
                (owned.0.as_slice(), &owned.1)
            }
        };
        let mut r = sparse_left(&a, v);
        for (j, &l) in lam.iter().enumerate() {
            r.column_mut(j)
                .axpy(-l, &v.column(j), Complex64::new(1.0, 0.0));
        }
        Ok(r.norm() / (a.norm() * v.norm()))
    }

    /// A modal unit that nothing drives and nothing reads (an annulus mode no tube pattern
    /// couples to): only its own decay.
    fn is_isolated(&self) -> bool {
        self.inputs.is_empty()
            && self.outputs.is_empty()
            && matches!(&self.kind, Kind::Modal(m) if m.feed.is_none())
    }

    /// One unit of isolated units (block-diagonal), so that they cost one kernel call per
    /// step instead of one each.
    fn merge_isolated(parts: Vec<Unit>) -> Unit {
        let states: Vec<usize> = parts.iter().flat_map(|u| u.states.clone()).collect();
        let n = states.len();
        let mut a = DMatrix::zeros(n, n);
        let mut off = 0;
        let mut modals = Vec::new();
        let mut cond = 0.0f64;
        for u in parts {
            let k = u.states.len();
            a.view_mut((off, off), (k, k)).copy_from(&u.a);
            off += k;
            cond = cond.max(u.cond);
            if let Kind::Modal(m) = u.kind {
                modals.push(*m);
            }
        }
        Unit {
            states,
            inputs: Vec::new(),
            outputs: Vec::new(),
            a,
            c: DMatrix::zeros(0, n),
            cond,
            kind: Kind::Modal(Box::new(Modal::merge(modals))),
        }
    }
}

/// A unit block's eigenvalues and (unscaled) packed eigenvectors, kept while the units are
/// built.
pub(super) struct Decomposition {
    a: DMatrix<f64>,
    vals: Vec<Complex64>,
    u: DMatrix<f64>,
}

/// Blocks smaller than this are decomposed without looking for a sign-similar one.
const SHARE_MIN: usize = 16;

/// Relative entry tolerance of a sign-similar block (the rig's cos / sin pattern pairs differ
/// by about 1e-15 of their largest entry).
const SHARE_TOL: f64 = 1e-13;

/// `eigen_packed(a)`, or a decomposition already computed for a block `b` with
/// `a = S b S` (a cos pattern's for its sin partner, [`sign_similarity`]): its eigenvalues
/// and `S u`. Each unit's residual `A U - U Lambda` is still its own (computed from `a`).
pub(super) fn decompose(
    a: &DMatrix<f64>,
    known: &mut Vec<Decomposition>,
) -> Result<(Vec<Complex64>, DMatrix<f64>), String> {
    if a.nrows() < SHARE_MIN {
        return eigen_packed(a);
    }
    for d in known.iter() {
        if let Some(s) = sign_similarity(&d.a, a, SHARE_TOL) {
            let mut u = d.u.clone();
            for (i, &si) in s.iter().enumerate() {
                u.row_mut(i).scale_mut(si);
            }
            return Ok((d.vals.clone(), u));
        }
    }
    let (vals, u) = eigen_packed(a)?;
    known.push(Decomposition {
        a: a.clone(),
        vals: vals.clone(),
        u: u.clone(),
    });
    Ok((vals, u))
}

/// Replaces the isolated units by one (placed last) and renumbers the references to units.
pub(super) fn merge_isolated_units(units: Vec<Unit>, owner: &mut [(usize, usize)]) -> Vec<Unit> {
    if units.iter().filter(|u| u.is_isolated()).count() < 2 {
        return units;
    }
    let mut keep = Vec::new();
    let mut isolated = Vec::new();
    let mut new_index = vec![usize::MAX; units.len()];
    for (i, u) in units.into_iter().enumerate() {
        if u.is_isolated() {
            isolated.push(u);
        } else {
            new_index[i] = keep.len();
            keep.push(u);
        }
    }
    for o in owner.iter_mut() {
        o.0 = new_index[o.0];
    }
    for u in &mut keep {
        if let Kind::Modal(m) = &mut u.kind {
            if let Some(f) = &mut m.feed {
                f.unit = new_index[f.unit];
            }
        }
    }
    keep.push(Unit::merge_isolated(isolated));
    keep
}
