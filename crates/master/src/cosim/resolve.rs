//! Name resolution: start values, input table columns, connections and recorded variables
//! checked against the models' descriptions and turned into slots.

use super::batch::Slot;
use super::config::{Connection, StartValue, VarRef};
use crate::description::{Causality, ModelDescription, Value, VarType};
use crate::error::{Error, Result};
use crate::input::InputTable;
use std::collections::{HashMap, HashSet};

/// Name resolution against the models' descriptions.
pub(super) struct Resolver<'a> {
    pub(super) models: &'a [(&'a str, &'a ModelDescription)],
}

/// Whether values of `ty` travel as numbers (recorded, connected).
fn recordable(ty: VarType) -> bool {
    !matches!(ty, VarType::String | VarType::Unsupported(_))
}

impl Resolver<'_> {
    /// The start values, resolved and parsed by their variables' types.
    pub(super) fn start_values(&self, list: &[StartValue]) -> Result<Vec<(VarRef, Value)>> {
        let mut starts = Vec::new();
        for sv in list {
            let what = format!("start value '{sv}'");
            let (slot, r) = self.resolve(&sv.variable, &what)?;
            let value = Value::parse(slot.ty, &sv.value).ok_or_else(|| {
                Error::Config(format!(
                    "{what}: '{}' is not a {:?} value",
                    sv.value, slot.ty
                ))
            })?;
            starts.push((r, value));
        }

        Ok(starts)
    }

    /// The inputs an input table drives (its columns resolved) and their slots: inputs of a
    /// numeric type, each once.
    pub(super) fn table_inputs(
        &self,
        table: Option<&InputTable>,
    ) -> Result<(HashSet<VarRef>, Vec<Slot>)> {
        let mut driven = HashSet::new();
        let mut slots = Vec::new();
        for n in table.iter().flat_map(|t| &t.names) {
            let what = format!("input file column '{n}'");
            let (slot, r) = self.resolve(n, &what)?;
            let v = self.models[slot.inst]
                .1
                .variable(&r.name)
                .expect("resolved");
            if v.causality != Causality::Input {
                return Err(Error::Config(format!("{what}: {r} is not an input")));
            }
            if !recordable(slot.ty) {
                return Err(Error::Config(format!(
                    "{what}: {:?} inputs cannot be driven from a table",
                    slot.ty
                )));
            }
            if !driven.insert(r.clone()) {
                return Err(Error::Config(format!("{what}: {r} has two columns")));
            }
            slots.push(slot);
        }
        Ok((driven, slots))
    }

    /// The source and target slots of `connections` (output -> input, matching types, one
    /// source per input).
    pub(super) fn connections(&self, connections: &[Connection]) -> Result<(Vec<Slot>, Vec<Slot>)> {
        let models = self.models;
        let mut from_slots = Vec::new();
        let mut to_slots = Vec::new();
        let mut targets: HashMap<VarRef, &Connection> = HashMap::new();
        for c in connections {
            let what = format!("connection '{c}'");
            let from = self.qualified(&c.from, &what)?;
            let to = self.qualified(&c.to, &what)?;
            let (fv, tv) = (
                models[from.inst]
                    .1
                    .variable(&c.from.name)
                    .expect("resolved"),
                models[to.inst].1.variable(&c.to.name).expect("resolved"),
            );
            if fv.causality != Causality::Output {
                return Err(Error::Config(format!(
                    "{what}: {} is not an output",
                    c.from
                )));
            }
            if tv.causality != Causality::Input {
                return Err(Error::Config(format!("{what}: {} is not an input", c.to)));
            }
            if from.inst == to.inst {
                return Err(Error::Config(format!(
                    "{what}: connects an FMU to itself (not supported by this master)"
                )));
            }
            let num = |t: VarType| match t {
                VarType::Enumeration => VarType::Integer,
                t => t,
            };
            if num(from.ty) != num(to.ty) || !recordable(from.ty) {
                return Err(Error::Config(format!(
                    "{what}: cannot connect a {:?} output to a {:?} input",
                    from.ty, to.ty
                )));
            }
            if let Some(prev) = targets.insert(c.to.clone(), c) {
                return Err(Error::Config(format!(
                    "input {} is connected twice: '{prev}' and '{c}'",
                    c.to
                )));
            }
            from_slots.push(from);
            to_slots.push(to);
        }

        Ok((from_slots, to_slots))
    }

    /// The recorded variables (labels and slots): the given list, or every output.
    pub(super) fn recorded(&self, record: Option<&[String]>) -> Result<(Vec<String>, Vec<Slot>)> {
        let models = self.models;
        Ok(match record {
            Some(list) => {
                let mut v = Vec::new();
                for r in list {
                    let what = format!("recorded variable '{r}'");
                    let (slot, _) = self.resolve(r, &what)?;
                    if !recordable(slot.ty) {
                        return Err(Error::Config(format!(
                            "{what}: {:?} variables cannot be recorded",
                            slot.ty
                        )));
                    }
                    v.push((r.clone(), slot));
                }
                v.into_iter().unzip()
            }
            None => models
                .iter()
                .enumerate()
                .flat_map(|(i, (n, d))| {
                    d.outputs()
                        .filter(|v| recordable(v.var_type))
                        .map(move |v| (format!("{n}.{}", v.name), Slot::of(i, v)))
                })
                .unzip(),
        })
    }
}

impl Resolver<'_> {
    fn slot(&self, inst: usize, name: &str) -> Option<Slot> {
        self.models[inst]
            .1
            .variable(name)
            .map(|v| Slot::of(inst, v))
    }

    fn instance(&self, name: &str) -> Option<usize> {
        self.models.iter().position(|(n, _)| *n == name)
    }

    fn names(&self) -> String {
        self.models
            .iter()
            .map(|(n, _)| *n)
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// `A.x` with `A` an instance name.
    fn qualified(&self, r: &VarRef, what: &str) -> Result<Slot> {
        let inst = self.instance(&r.instance).ok_or_else(|| {
            Error::Config(format!(
                "{what}: no FMU instance {} (instances: {})",
                r.instance,
                self.names()
            ))
        })?;
        self.slot(inst, &r.name).ok_or_else(|| {
            Error::Config(format!("{what}: {} has no variable {}", r.instance, r.name))
        })
    }

    /// `A.x`, or a variable name unique among the models. Returns the slot and the
    /// qualified reference.
    fn resolve(&self, text: &str, what: &str) -> Result<(Slot, VarRef)> {
        if let Some(r) = VarRef::split(text) {
            if let Some(inst) = self.instance(&r.instance) {
                return match self.slot(inst, &r.name) {
                    Some(s) => Ok((s, r)),
                    None => Err(Error::Config(format!(
                        "{what}: {} has no variable {}",
                        r.instance, r.name
                    ))),
                };
            }
        }
        let hits: Vec<(Slot, &str)> = (0..self.models.len())
            .filter_map(|i| self.slot(i, text).map(|s| (s, self.models[i].0)))
            .collect();
        match hits.as_slice() {
            [(s, inst)] => Ok((
                *s,
                VarRef {
                    instance: inst.to_string(),
                    name: text.to_string(),
                },
            )),
            [] => Err(Error::Config(format!(
                "{what}: no FMU has a variable {text} (instances: {})",
                self.names()
            ))),
            many => Err(Error::Config(format!(
                "{what}: {text} is ambiguous ({}): qualify it as INSTANCE.{text}",
                many.iter()
                    .map(|(_, i)| format!("{i}.{text}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            ))),
        }
    }
}
