//! Parameter bindings and parameter sets (`.ssv`): their values as start values
//! `Component.variable=value`, each checked against its FMU variable (exists, may be set
//! before initialization, same type, same unit).

use super::connections::{type_name, Models};
use super::{package_path, Experiment, Package, ParameterSet};
use crate::cosim::{StartValue, VarRef};
use crate::description::{Causality, Initial, VarType, Variability};
use crate::error::Result;
use rijke_fmi_schema::ssp::ssd::{
    Element, ParameterBinding, SystemStructureDescription, SSV_MIME_TYPE,
};
use rijke_fmi_schema::ssp::ssv::{self, ParameterValue};
use std::collections::HashSet;

/// The values of all bindings in the order they apply: component bindings (in document
/// order), then the system's (bindings at a higher level take precedence).
pub(crate) fn bindings(
    pkg: &mut Package,
    ssd: &SystemStructureDescription,
    models: &Models,
) -> Result<Vec<StartValue>> {
    let mut out = Vec::new();
    for e in ssd.system.elements.iter().flat_map(|e| &e.elements) {
        let Element::Component(c) = e else { continue };
        for b in c.parameter_bindings.iter().flat_map(|b| &b.bindings) {
            let what = format!("<ssd:Component name=\"{}\">: {}", c.name, binding_label(b));
            let set = binding_set(pkg, b, &what)?;
            let prefix = format!("{}.{}", c.name, b.prefix.as_deref().unwrap_or(""));
            out.extend(values(pkg, &set, &prefix, models, &what)?);
        }
    }
    let sys = &ssd.system;
    for b in sys.parameter_bindings.iter().flat_map(|b| &b.bindings) {
        let what = format!("<ssd:System name=\"{}\">: {}", sys.name, binding_label(b));
        let set = binding_set(pkg, b, &what)?;
        let prefix = b.prefix.clone().unwrap_or_default();
        out.extend(values(pkg, &set, &prefix, models, &what)?);
    }
    Ok(out)
}

/// Every `.ssv` file of the package, read and checked (as system-level sets: names
/// `Component.variable`).
pub(crate) fn parameter_sets(pkg: &mut Package, models: &Models) -> Result<Vec<ParameterSet>> {
    let mut out: Vec<ParameterSet> = Vec::new();
    let mut names = HashSet::new();
    for source in pkg.files_ending(".ssv") {
        let text = pkg.read_text(&source, "parameter set")?;
        let set = ssv::ParameterSet::from_xml(&text, &source).map_err(|e| pkg.error(e.0))?;
        let what = format!("parameter set {source}");
        let values = values(pkg, &set, "", models, &what)?;
        if !names.insert(set.name.clone()) {
            return Err(pkg.error(format!(
                "two parameter sets are called '{}' (one is {source})",
                set.name
            )));
        }
        let note = set.annotations.as_ref().and_then(|a| a.find_experiment());
        out.push(ParameterSet {
            name: set.name.clone(),
            source,
            values,
            experiment: Experiment {
                start_time: note.and_then(|n| n.start_time).map(|x| x.0),
                stop_time: note.and_then(|n| n.stop_time).map(|x| x.0),
                step_size: note.and_then(|n| n.step_size).map(|x| x.0),
            },
        });
    }
    Ok(out)
}

/// `<ssd:ParameterBinding source="..">` (or without the source: inline values).
fn binding_label(b: &ParameterBinding) -> String {
    match &b.source {
        Some(s) => format!("<ssd:ParameterBinding source=\"{s}\">"),
        None => "<ssd:ParameterBinding> (inline)".to_string(),
    }
}

/// The parameter set of a binding: its `.ssv` source or its inline values.
fn binding_set(pkg: &mut Package, b: &ParameterBinding, what: &str) -> Result<ssv::ParameterSet> {
    if let Some(t) = b.mime_type.as_deref().filter(|t| *t != SSV_MIME_TYPE) {
        return Err(pkg.error(format!(
            "{what}: type {t} is not supported (only {SSV_MIME_TYPE})"
        )));
    }
    if b.source_base.as_deref() == Some("component") {
        return Err(pkg.error(format!("{what}: sourceBase=\"component\" is not supported")));
    }
    let inline = b
        .parameter_values
        .as_ref()
        .and_then(|v| v.parameter_set.clone());
    match (&b.source, inline) {
        (Some(src), None) => {
            let path = package_path(src).ok_or_else(|| {
                pkg.error(format!(
                    "{what}: source \"{src}\" is not a relative path inside the package"
                ))
            })?;
            let text = pkg.read_text(&path, what)?;
            ssv::ParameterSet::from_xml(&text, &path).map_err(|e| pkg.error(e.0))
        }
        (None, Some(set)) => Ok(set),
        (Some(_), Some(_)) => Err(pkg.error(format!(
            "{what}: has both a source and inline <ssd:ParameterValues>"
        ))),
        (None, None) => Err(pkg.error(format!(
            "{what}: has neither a source nor inline <ssd:ParameterValues>"
        ))),
    }
}

/// The set's parameters as start values, names prefixed with `prefix`.
fn values(
    pkg: &Package,
    set: &ssv::ParameterSet,
    prefix: &str,
    models: &Models,
    what: &str,
) -> Result<Vec<StartValue>> {
    let mut out = Vec::new();
    for p in &set.parameters.parameters {
        let full = format!("{prefix}{}", p.name);
        let at = format!("{what}: parameter {full}");
        let r = VarRef::split(&full)
            .ok_or_else(|| pkg.error(format!("{at}: expected the form Component.variable")))?;
        let m = models.get(&r.instance).ok_or_else(|| {
            pkg.error(format!(
                "{at}: the system has no component {} (components: {})",
                r.instance,
                models.names()
            ))
        })?;
        let v = m
            .description
            .variable(&r.name)
            .ok_or_else(|| pkg.error(format!("{at}: {} has no variable {}", r.instance, r.name)))?;
        let settable = v.variability != Variability::Constant
            && (matches!(
                v.causality,
                Causality::Parameter | Causality::Input | Causality::StructuralParameter
            ) || matches!(v.initial, Some(Initial::Exact | Initial::Approx)));
        if !settable {
            return Err(pkg.error(format!(
                "{at}: causality mismatch: the variable has causality=\"{}\" variability=\"{}\" \
                 and cannot be set before initialization",
                v.causality, v.variability
            )));
        }
        let value = p.value().ok_or_else(|| {
            pkg.error(format!(
                "{at}: only Real, Integer, Boolean and String values are supported"
            ))
        })?;
        let text = match (&value, v.var_type) {
            (ParameterValue::Real { value, unit }, VarType::Real) => {
                if let Some(u) = unit {
                    if v.unit.as_deref().is_some_and(|vu| vu != u) {
                        return Err(pkg.error(format!(
                            "{at}: unit mismatch: the value is in \"{u}\", the variable in \"{}\"",
                            v.unit.as_deref().unwrap_or("")
                        )));
                    }
                    if set.units.as_ref().is_none_or(|d| d.get(u).is_none()) {
                        return Err(pkg.error(format!(
                            "{at}: unit \"{u}\" is not defined in the set's <ssv:Units>"
                        )));
                    }
                }
                format!("{value:?}")
            }
            (ParameterValue::Integer(i), VarType::Integer | VarType::Enumeration) => i.to_string(),
            (ParameterValue::Boolean(b), VarType::Boolean) => b.to_string(),
            (ParameterValue::String(s), VarType::String) => s.clone(),
            _ => {
                return Err(pkg.error(format!(
                    "{at}: type mismatch: the value is ssv:{}, the variable is {}",
                    value.type_name(),
                    type_name(v.var_type)
                )))
            }
        };
        out.push(StartValue {
            variable: full,
            value: text,
        });
    }
    Ok(out)
}
