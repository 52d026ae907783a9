//! Instance names and the default (by-name) connections.

use super::config::{Connection, VarRef};
use crate::description::{Causality, ModelDescription};
use crate::error::{Error, Result};
use crate::Fmu;
use std::collections::{HashMap, HashSet};
use std::path::Path;
use std::sync::Arc;

/// Instance names for FMUs given as files: the model identifiers, or, where identifiers
/// clash, the file stems (dots replaced by `_`); remaining clashes get `_2`, `_3`, ...
pub fn instance_names(files: &[(&Path, &ModelDescription)]) -> Vec<String> {
    let mut count: HashMap<&str, usize> = HashMap::new();
    for (_, d) in files {
        *count.entry(d.model_identifier()).or_default() += 1;
    }
    let mut names: Vec<String> = files
        .iter()
        .map(|(p, d)| {
            if count[d.model_identifier()] == 1 {
                d.model_identifier().to_string()
            } else {
                p.file_stem()
                    .map(|s| s.to_string_lossy().replace('.', "_"))
                    .filter(|s| !s.is_empty())
                    .unwrap_or_else(|| d.model_identifier().to_string())
            }
        })
        .collect();
    let mut seen: HashSet<String> = HashSet::new();
    for n in names.iter_mut() {
        if !seen.insert(n.clone()) {
            let mut k = 2;
            while seen.contains(&format!("{n}_{k}")) {
                k += 1;
            }
            *n = format!("{n}_{k}");
            seen.insert(n.clone());
        }
    }
    names
}

/// The default connections: every input of one model not in `explicit` (as a target) to the
/// output of the same name of another model. An input matched by outputs of several models
/// is an error (connect it explicitly).
pub fn connections_by_name(
    models: &[(&str, &ModelDescription)],
    explicit: &[Connection],
) -> Result<Vec<Connection>> {
    let taken: HashSet<&VarRef> = explicit.iter().map(|c| &c.to).collect();
    let mut out = Vec::new();
    for (dst, dd) in models {
        for input in dd.inputs() {
            let to = VarRef {
                instance: dst.to_string(),
                name: input.name.clone(),
            };
            if taken.contains(&to) {
                continue;
            }
            let sources: Vec<&str> = models
                .iter()
                .filter(|(src, sd)| {
                    src != dst
                        && sd
                            .variable(&input.name)
                            .is_some_and(|v| v.causality == Causality::Output)
                })
                .map(|(src, _)| *src)
                .collect();
            match sources.as_slice() {
                [] => {}
                [src] => out.push(Connection {
                    from: VarRef {
                        instance: src.to_string(),
                        name: input.name.clone(),
                    },
                    to,
                }),
                many => {
                    return Err(Error::Config(format!(
                        "input {to} matches the outputs of {} by name: connect it explicitly",
                        many.join(", ")
                    )))
                }
            }
        }
    }
    Ok(out)
}

/// Instance names must be non-empty, free of '.', and unique.
pub(super) fn check_instance_names(fmus: &[(String, Arc<Fmu>)]) -> Result<()> {
    if fmus.is_empty() {
        return Err(Error::Config("no FMU to simulate".to_string()));
    }
    let mut seen = HashSet::new();
    for (n, _) in fmus {
        if n.is_empty() || n.contains('.') {
            return Err(Error::Config(format!(
                "instance name '{n}': must be non-empty and contain no '.'"
            )));
        }
        if !seen.insert(n.clone()) {
            return Err(Error::Config(format!("instance name '{n}' is used twice")));
        }
    }
    Ok(())
}
