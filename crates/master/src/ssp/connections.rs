//! Connectors and connections of an SSD, checked against the FMUs' model descriptions:
//! every connector names a variable of its FMU with the same causality, type and unit;
//! every connection goes from a declared output connector to a declared input connector
//! of the same type and unit.

use super::Package;
use crate::cosim::{Connection, VarRef};
use crate::description::{Causality, ModelDescription, ScalarVariable, VarType};
use crate::error::Result;
use crate::Fmu;
use rijke_fmi_schema::ssp::ssd::{Connector, ConnectorKind, Element, SystemStructureDescription};
use std::collections::HashMap;
use std::sync::Arc;

/// The components' descriptions and declared connectors.
pub(crate) struct Models<'a> {
    components: Vec<Model<'a>>,
}

pub(crate) struct Model<'a> {
    pub name: &'a str,
    pub description: &'a ModelDescription,
    connectors: HashMap<&'a str, &'a Connector>,
    /// Connector names in document order (for messages).
    order: Vec<&'a str>,
}

/// The SSP name of an FMU variable's type (the `ssc:` element).
pub(crate) fn type_name(t: VarType) -> &'static str {
    match t {
        VarType::Real => "Real",
        VarType::Integer => "Integer",
        VarType::Boolean => "Boolean",
        VarType::String => "String",
        VarType::Enumeration => "Enumeration",
        VarType::Unsupported(t) => t,
    }
}

fn kind_matches(kind: ConnectorKind, c: Causality) -> bool {
    matches!(
        (kind, c),
        (ConnectorKind::Input, Causality::Input)
            | (ConnectorKind::Output, Causality::Output)
            | (ConnectorKind::Parameter, Causality::Parameter)
            | (ConnectorKind::Parameter, Causality::StructuralParameter)
            | (
                ConnectorKind::CalculatedParameter,
                Causality::CalculatedParameter
            )
    )
}

impl<'a> Models<'a> {
    /// Checks every component's connectors against its FMU (`components` as loaded, in
    /// document order).
    pub fn new(
        ssd: &'a SystemStructureDescription,
        components: &'a [(String, Arc<Fmu>)],
        pkg: &Package,
    ) -> Result<Models<'a>> {
        let defined = |u: &str| ssd.units.as_ref().is_some_and(|d| d.get(u).is_some());
        let mut out = Vec::new();
        let elements = ssd.system.elements.iter().flat_map(|e| &e.elements);
        for (c, (name, fmu)) in elements
            .filter_map(|e| match e {
                Element::Component(c) => Some(c),
                _ => None,
            })
            .zip(components)
        {
            let md = fmu.description();
            let mut connectors = HashMap::new();
            let mut order = Vec::new();
            for k in c.connectors.iter().flat_map(|k| &k.connectors) {
                let what = format!("<ssd:Component name=\"{name}\">: connector {}", k.name);
                let v = md.variable(&k.name).ok_or_else(|| {
                    pkg.error(format!(
                        "{what}: {} ({}) has no variable of that name",
                        md.model_name, c.source
                    ))
                })?;
                if !kind_matches(k.kind, v.causality) {
                    return Err(pkg.error(format!(
                        "{what}: causality mismatch: the connector is kind=\"{}\", the FMU \
                         variable has causality=\"{}\"",
                        k.kind.xml(),
                        v.causality
                    )));
                }
                if let Some(t) = k.type_name() {
                    if t != type_name(v.var_type) {
                        return Err(pkg.error(format!(
                            "{what}: type mismatch: the connector is ssc:{t}, the FMU variable \
                             is {}",
                            type_name(v.var_type)
                        )));
                    }
                }
                if let Some(u) = k.unit() {
                    if v.unit.as_deref().is_some_and(|vu| vu != u) {
                        return Err(pkg.error(format!(
                            "{what}: unit mismatch: the connector has unit \"{u}\", the FMU \
                             variable \"{}\" (unit conversion is not supported)",
                            v.unit.as_deref().unwrap_or("")
                        )));
                    }
                    if !defined(u) {
                        return Err(pkg.error(format!(
                            "{what}: unit \"{u}\" is not defined in <ssd:Units>"
                        )));
                    }
                }
                if connectors.insert(k.name.as_str(), k).is_some() {
                    return Err(pkg.error(format!("{what} is declared twice")));
                }
                order.push(k.name.as_str());
            }
            out.push(Model {
                name: name.as_str(),
                description: md,
                connectors,
                order,
            });
        }
        Ok(Models { components: out })
    }

    /// The component called `name`.
    pub fn get(&self, name: &str) -> Option<&Model<'a>> {
        self.components.iter().find(|m| m.name == name)
    }

    /// The component names, for messages.
    pub fn names(&self) -> String {
        self.components
            .iter()
            .map(|m| m.name)
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// The SSD's connections, checked.
    pub fn connections(
        &self,
        ssd: &SystemStructureDescription,
        pkg: &Package,
    ) -> Result<Vec<Connection>> {
        let mut out = Vec::new();
        for c in ssd.system.connections.iter().flat_map(|c| &c.connections) {
            let what = format!("<ssd:Connection> {}", c.label());
            let end = |element: &Option<String>, connector: &str, want: ConnectorKind| {
                let e = element.as_deref().ok_or_else(|| {
                    pkg.error(format!(
                        "{what}: {connector} is a connector of the system itself; system \
                         connectors are not supported by this master"
                    ))
                })?;
                let m = self.get(e).ok_or_else(|| {
                    pkg.error(format!(
                        "{what}: the system has no component {e} (components: {})",
                        self.names()
                    ))
                })?;
                let k = m.connectors.get(connector).ok_or_else(|| {
                    pkg.error(format!(
                        "{what}: component {e} has no connector {connector} (declared: {})",
                        m.order.join(", ")
                    ))
                })?;
                if k.kind != want {
                    return Err(pkg.error(format!(
                        "{what}: causality mismatch: {e}.{connector} is kind=\"{}\", a \
                         connection needs an {} here",
                        k.kind.xml(),
                        want.xml()
                    )));
                }
                let v = m
                    .description
                    .variable(connector)
                    .expect("checked connector");
                Ok((
                    VarRef {
                        instance: e.to_string(),
                        name: connector.to_string(),
                    },
                    v,
                ))
            };
            let (from, fv) = end(&c.start_element, &c.start_connector, ConnectorKind::Output)?;
            let (to, tv) = end(&c.end_element, &c.end_connector, ConnectorKind::Input)?;
            check_compatible(&what, fv, tv, pkg)?;
            if let Some(t) = &c.linear_transformation {
                let identity =
                    t.factor.is_none_or(|f| f.0 == 1.0) && t.offset.is_none_or(|o| o.0 == 0.0);
                if !identity {
                    return Err(pkg.error(format!(
                        "{what}: <ssc:LinearTransformation> is not supported by this master"
                    )));
                }
            }
            out.push(Connection { from, to });
        }
        Ok(out)
    }
}

/// Same type (Enumerations travel as Integers) and unit at both ends.
fn check_compatible(
    what: &str,
    from: &ScalarVariable,
    to: &ScalarVariable,
    pkg: &Package,
) -> Result<()> {
    let num = |t: VarType| match t {
        VarType::Enumeration => VarType::Integer,
        t => t,
    };
    if num(from.var_type) != num(to.var_type) {
        return Err(pkg.error(format!(
            "{what}: type mismatch: a {} output connected to a {} input",
            type_name(from.var_type),
            type_name(to.var_type)
        )));
    }
    if let (Some(a), Some(b)) = (&from.unit, &to.unit) {
        if a != b {
            return Err(pkg.error(format!(
                "{what}: unit mismatch: \"{a}\" -> \"{b}\" (unit conversion is not supported)"
            )));
        }
    }
    Ok(())
}
