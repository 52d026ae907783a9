//! What the master needs of a model description, the same for FMI 2.0 and 3.0: read with
//! the typed schema (`rijke-fmi-schema`) and flattened into scalar elements. FMI 3.0 arrays
//! appear as their elements `name[i]` (1-based), each with the array's value reference and
//! its element index, so that `p_mic[3]` names the same signal in both versions.

use super::error::{Error, Result};
use rijke_fmi_schema::common::flag;
use rijke_fmi_schema::{fmi2, fmi3, SchemaError};
use std::collections::HashMap;

pub use rijke_fmi_schema::{Causality, Initial, Variability};

pub use rijke_fmi_schema::FmiVersion;

/// The parsed model description.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelDescription {
    pub fmi_version: FmiVersion,
    pub model_name: String,
    /// The FMI 2.0 GUID or the FMI 3.0 instantiation token.
    pub guid: String,
    pub description: Option<String>,
    pub co_simulation: CoSimulation,
    pub default_experiment: Option<DefaultExperiment>,
    /// Scalar elements in file order (FMI 3.0 arrays expanded).
    pub variables: Vec<ScalarVariable>,
    by_name: HashMap<String, usize>,
}

/// The `<CoSimulation>` element (the flags both versions have).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CoSimulation {
    pub model_identifier: String,
    pub needs_execution_tool: bool,
    pub can_handle_variable_communication_step_size: bool,
    pub can_be_instantiated_only_once_per_process: bool,
    pub can_get_and_set_fmu_state: bool,
    pub can_serialize_fmu_state: bool,
    /// FMI 3.0 only.
    pub has_event_mode: bool,
}

/// The `<DefaultExperiment>` element.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DefaultExperiment {
    pub start_time: Option<f64>,
    pub stop_time: Option<f64>,
    pub tolerance: Option<f64>,
    pub step_size: Option<f64>,
}

/// Type of a scalar as the master exchanges it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum VarType {
    /// FMI 2.0 Real, FMI 3.0 Float64.
    Real,
    /// FMI 2.0 Integer, FMI 3.0 Int32.
    Integer,
    Boolean,
    String,
    /// FMI 2.0 Enumeration (exchanged as Integer).
    Enumeration,
    /// An FMI 3.0 type this master does not exchange (Float32, Int8..UInt64 but Int32,
    /// Binary, Clock, Enumeration): it can be listed, not read or written.
    Unsupported(&'static str),
}

/// A typed value (start values, values read or written by name).
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    Real(f64),
    Integer(i32),
    Boolean(bool),
    String(String),
}

impl Value {
    /// Parse `text` as a value of type `ty` (`true`/`false`/`1`/`0` for Booleans;
    /// Enumerations are Integers).
    pub fn parse(ty: VarType, text: &str) -> Option<Value> {
        let t = text.trim();
        Some(match ty {
            VarType::Real => Value::Real(t.parse().ok()?),
            VarType::Integer | VarType::Enumeration => Value::Integer(t.parse().ok()?),
            VarType::Boolean => Value::Boolean(rijke_fmi_schema::common::parse_bool(t)?),
            VarType::String => Value::String(text.to_string()),
            VarType::Unsupported(_) => return None,
        })
    }

    /// The value as a number (Booleans 0/1); `None` for strings.
    pub fn as_f64(&self) -> Option<f64> {
        match self {
            Value::Real(x) => Some(*x),
            Value::Integer(i) => Some(*i as f64),
            Value::Boolean(b) => Some(if *b { 1.0 } else { 0.0 }),
            Value::String(_) => None,
        }
    }
}

/// An element of an FMI 3.0 array variable: its 0-based index and the array's size.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Element {
    pub index: u32,
    pub count: u32,
}

/// One scalar: an FMI 2.0 `<ScalarVariable>`, an FMI 3.0 scalar variable, or one element
/// of an FMI 3.0 array.
#[derive(Debug, Clone, PartialEq)]
pub struct ScalarVariable {
    pub name: String,
    pub value_reference: u32,
    /// FMI 3.0 arrays: which element of the variable `value_reference` this is.
    pub element: Option<Element>,
    pub description: Option<String>,
    pub var_type: VarType,
    pub causality: Causality,
    pub variability: Variability,
    pub initial: Option<Initial>,
    pub start: Option<Value>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub unit: Option<String>,
    /// Whether the value may depend on the inputs at the same instant (direct feedthrough):
    /// false only for outputs whose `ModelStructure` entry lists no input among their
    /// dependencies. A master may then read it before setting the inputs.
    pub feedthrough: bool,
}

impl ScalarVariable {
    /// Number of elements a get or set of `value_reference` transfers (1 but for arrays).
    pub fn count(&self) -> u32 {
        self.element.map_or(1, |e| e.count)
    }

    /// Index of this scalar among them.
    pub fn index(&self) -> u32 {
        self.element.map_or(0, |e| e.index)
    }
}

fn desc_err(e: SchemaError) -> Error {
    Error::Description { message: e.0 }
}

fn invalid(message: String) -> Error {
    Error::Description { message }
}

impl ModelDescription {
    /// Parse the text of a modelDescription.xml (FMI 2.0 or 3.0, chosen by `fmiVersion`);
    /// checks that it has a `<CoSimulation>` element and unique variable names.
    pub fn parse(xml: &str) -> Result<ModelDescription> {
        let version = rijke_fmi_schema::fmi_version(xml).map_err(desc_err)?;
        let v = version.trim();
        if v.starts_with("2.") || v == "2" {
            Self::from_fmi2(fmi2::ModelDescription::from_xml(xml).map_err(desc_err)?)
        } else if v.starts_with("3.") {
            Self::from_fmi3(fmi3::ModelDescription::from_xml(xml).map_err(desc_err)?)
        } else {
            Err(invalid(format!(
                "fmiVersion=\"{version}\": only FMI 2.0 and 3.0 are supported"
            )))
        }
    }

    fn finish(
        fmi_version: FmiVersion,
        model_name: String,
        guid: Option<String>,
        description: Option<String>,
        co_simulation: CoSimulation,
        default_experiment: Option<DefaultExperiment>,
        variables: Vec<ScalarVariable>,
    ) -> Result<ModelDescription> {
        if co_simulation.model_identifier.trim().is_empty() {
            return Err(invalid("empty CoSimulation modelIdentifier".to_string()));
        }
        let guid = guid.ok_or_else(|| {
            invalid(match fmi_version {
                FmiVersion::V2 => "no guid attribute".to_string(),
                FmiVersion::V3 => "no instantiationToken attribute".to_string(),
            })
        })?;
        let mut by_name = HashMap::new();
        for (i, v) in variables.iter().enumerate() {
            if by_name.insert(v.name.clone(), i).is_some() {
                return Err(invalid(format!("variable '{}' is declared twice", v.name)));
            }
        }
        Ok(ModelDescription {
            fmi_version,
            model_name,
            guid,
            description,
            co_simulation,
            default_experiment,
            variables,
            by_name,
        })
    }

    fn from_fmi2(md: fmi2::ModelDescription) -> Result<ModelDescription> {
        let cs = md.co_simulation.ok_or_else(|| {
            invalid("no <CoSimulation> element: not a Co-Simulation FMU".to_string())
        })?;
        let co_simulation = CoSimulation {
            model_identifier: cs.model_identifier.clone(),
            needs_execution_tool: flag(&cs.needs_execution_tool),
            can_handle_variable_communication_step_size: flag(
                &cs.can_handle_variable_communication_step_size,
            ),
            can_be_instantiated_only_once_per_process: flag(
                &cs.can_be_instantiated_only_once_per_process,
            ),
            can_get_and_set_fmu_state: flag(&cs.can_get_and_set_fmu_state),
            can_serialize_fmu_state: flag(&cs.can_serialize_fmu_state),
            has_event_mode: false,
        };
        let input_index: Vec<bool> = md
            .model_variables
            .variables
            .iter()
            .map(|v| v.causality() == Causality::Input)
            .collect();
        // 1-based ModelVariables index -> whether the output depends on an input.
        let mut static_outputs = std::collections::HashSet::new();
        if let Some(outs) = &md.model_structure.outputs {
            for u in &outs.unknowns {
                if let Some(deps) = &u.dependencies {
                    let any_input = deps
                        .0
                        .iter()
                        .any(|&d| input_index.get(d as usize - 1).copied().unwrap_or(true));
                    if !any_input {
                        static_outputs.insert(u.index as usize);
                    }
                }
            }
        }
        let mut variables = Vec::with_capacity(md.model_variables.variables.len());
        for (k, sv) in md.model_variables.variables.into_iter().enumerate() {
            let t = sv.var_type().map_err(desc_err)?;
            let (var_type, start, min, max, unit) = match t {
                fmi2::VarType::Real => {
                    let r = sv.real.as_ref().expect("type checked");
                    (
                        VarType::Real,
                        r.start.map(|x| Value::Real(x.0)),
                        r.min.map(|x| x.0),
                        r.max.map(|x| x.0),
                        r.unit.clone(),
                    )
                }
                fmi2::VarType::Integer => {
                    let r = sv.integer.as_ref().expect("type checked");
                    (
                        VarType::Integer,
                        r.start.map(Value::Integer),
                        r.min.map(f64::from),
                        r.max.map(f64::from),
                        None,
                    )
                }
                fmi2::VarType::Enumeration => {
                    let r = sv.enumeration.as_ref().expect("type checked");
                    (
                        VarType::Enumeration,
                        r.start.map(Value::Integer),
                        r.min.map(f64::from),
                        r.max.map(f64::from),
                        None,
                    )
                }
                fmi2::VarType::Boolean => {
                    let r = sv.boolean.as_ref().expect("type checked");
                    (
                        VarType::Boolean,
                        r.start.map(|b| Value::Boolean(b.0)),
                        None,
                        None,
                        None,
                    )
                }
                fmi2::VarType::String => {
                    let r = sv.string.as_ref().expect("type checked");
                    (
                        VarType::String,
                        r.start.clone().map(Value::String),
                        None,
                        None,
                        None,
                    )
                }
            };
            variables.push(ScalarVariable {
                causality: sv.causality(),
                variability: sv.variability(),
                initial: sv.initial,
                name: sv.name,
                value_reference: sv.value_reference,
                element: None,
                description: sv.description,
                var_type,
                start,
                min,
                max,
                unit,
                feedthrough: !static_outputs.contains(&(k + 1)),
            });
        }
        let default_experiment = md.default_experiment.map(|d| DefaultExperiment {
            start_time: d.start(),
            stop_time: d.stop(),
            tolerance: d.tol(),
            step_size: d.step(),
        });
        Self::finish(
            FmiVersion::V2,
            md.model_name,
            md.guid,
            md.description,
            co_simulation,
            default_experiment,
            variables,
        )
    }

    fn from_fmi3(md: fmi3::ModelDescription) -> Result<ModelDescription> {
        let cs = md.co_simulation.clone().ok_or_else(|| {
            invalid("no <CoSimulation> element: not a Co-Simulation FMU".to_string())
        })?;
        let co_simulation = CoSimulation {
            model_identifier: cs.model_identifier.clone(),
            needs_execution_tool: flag(&cs.needs_execution_tool),
            can_handle_variable_communication_step_size: flag(
                &cs.can_handle_variable_communication_step_size,
            ),
            can_be_instantiated_only_once_per_process: flag(
                &cs.can_be_instantiated_only_once_per_process,
            ),
            can_get_and_set_fmu_state: flag(&cs.can_get_and_set_fmu_state),
            can_serialize_fmu_state: flag(&cs.can_serialize_fmu_state),
            has_event_mode: flag(&cs.has_event_mode),
        };
        let inputs: std::collections::HashSet<u32> = md
            .model_variables
            .variables
            .iter()
            .map(|v| v.common())
            .filter(|c| c.causality == Causality::Input)
            .map(|c| c.value_reference)
            .collect();
        let static_outputs: std::collections::HashSet<u32> = md
            .model_structure
            .outputs
            .iter()
            .filter(|u| {
                u.dependencies
                    .as_ref()
                    .is_some_and(|d| !d.0.iter().any(|vr| inputs.contains(vr)))
            })
            .map(|u| u.value_reference)
            .collect();
        let mut variables = Vec::new();
        for el in md.scalars().map_err(desc_err)? {
            let v = &md.model_variables.variables[el.variable];
            let c = v.common();
            let var_type = match v.base_type() {
                fmi3::BaseType::Float64 => VarType::Real,
                fmi3::BaseType::Int {
                    bits: 32,
                    signed: true,
                    enumeration: false,
                } => VarType::Integer,
                fmi3::BaseType::Boolean => VarType::Boolean,
                fmi3::BaseType::String => VarType::String,
                fmi3::BaseType::Float32 => VarType::Unsupported("Float32"),
                fmi3::BaseType::Int {
                    enumeration: true, ..
                } => VarType::Unsupported("Enumeration"),
                fmi3::BaseType::Int { .. } => VarType::Unsupported("integer other than Int32"),
                fmi3::BaseType::Binary => VarType::Unsupported("Binary"),
                fmi3::BaseType::Clock => VarType::Unsupported("Clock"),
            };
            let start = v
                .start_text(el.element as usize)
                .and_then(|t| Value::parse(var_type, &t));
            let (min, max) = v.range();
            let count = u32::try_from(el.count)
                .map_err(|_| invalid(format!("variable '{}': too many elements", c.name)))?;
            variables.push(ScalarVariable {
                name: el.name,
                value_reference: c.value_reference,
                element: (!c.dimensions.is_empty()).then_some(Element {
                    index: el.element as u32,
                    count,
                }),
                description: c.description.map(str::to_string),
                var_type,
                causality: c.causality,
                variability: v.variability(),
                initial: c.initial,
                start,
                min,
                max,
                unit: v.unit().map(str::to_string),
                feedthrough: !static_outputs.contains(&c.value_reference),
            });
        }
        let default_experiment = md.default_experiment.map(|d| DefaultExperiment {
            start_time: d.start(),
            stop_time: d.stop(),
            tolerance: d.tol(),
            step_size: d.step(),
        });
        Self::finish(
            FmiVersion::V3,
            md.model_name,
            md.instantiation_token,
            md.description,
            co_simulation,
            default_experiment,
            variables,
        )
    }

    /// The variable called `name`.
    pub fn variable(&self, name: &str) -> Option<&ScalarVariable> {
        self.by_name.get(name).map(|&i| &self.variables[i])
    }

    /// Variables with `causality = "output"`, in file order.
    pub fn outputs(&self) -> impl Iterator<Item = &ScalarVariable> {
        self.variables
            .iter()
            .filter(|v| v.causality == Causality::Output)
    }

    /// Variables with `causality = "input"`, in file order.
    pub fn inputs(&self) -> impl Iterator<Item = &ScalarVariable> {
        self.variables
            .iter()
            .filter(|v| v.causality == Causality::Input)
    }

    /// The model identifier of the Co-Simulation interface (the library's name).
    pub fn model_identifier(&self) -> &str {
        &self.co_simulation.model_identifier
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const XML: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="M" guid="{abc}">
  <CoSimulation modelIdentifier="m_id" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUstate="1"/>
  <UnitDefinitions><Unit name="s"><BaseUnit s="1"/></Unit></UnitDefinitions>
  <DefaultExperiment startTime="0.0" stopTime="2.0" stepSize="0.01"/>
  <ModelVariables>
    <ScalarVariable name="k" valueReference="0" causality="parameter" variability="fixed"><Real start="1.5" min="0" unit="s"/></ScalarVariable>
    <ScalarVariable name="u" valueReference="1" causality="input"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="n" valueReference="2" causality="output" variability="discrete" initial="calculated"><Integer/></ScalarVariable>
    <ScalarVariable name="on" valueReference="3" causality="parameter" variability="tunable"><Boolean start="true"/></ScalarVariable>
    <ScalarVariable name="x[1]" valueReference="4"><Real/></ScalarVariable>
  </ModelVariables>
  <ModelStructure><Outputs><Unknown index="3"/></Outputs></ModelStructure>
</fmiModelDescription>"#;

    #[test]
    fn parses_the_parts_a_master_needs() {
        let md = ModelDescription::parse(XML).unwrap();
        assert_eq!(md.guid, "{abc}");
        assert_eq!(md.model_identifier(), "m_id");
        assert!(md.co_simulation.can_handle_variable_communication_step_size);
        assert!(md.co_simulation.can_get_and_set_fmu_state);
        assert!(!md.co_simulation.can_serialize_fmu_state);
        assert_eq!(md.default_experiment.unwrap().step_size, Some(0.01));
        assert_eq!(md.variables.len(), 5);
        let k = md.variable("k").unwrap();
        assert_eq!(k.start, Some(Value::Real(1.5)));
        assert_eq!(k.min, Some(0.0));
        assert_eq!(k.unit.as_deref(), Some("s"));
        let n = md.variable("n").unwrap();
        assert_eq!(
            (n.var_type, n.causality),
            (VarType::Integer, Causality::Output)
        );
        assert_eq!(n.initial, Some(Initial::Calculated));
        assert_eq!(md.variable("on").unwrap().start, Some(Value::Boolean(true)));
        let x = md.variable("x[1]").unwrap();
        assert_eq!(
            (x.causality, x.variability),
            (Causality::Local, Variability::Continuous)
        );
        assert_eq!(md.outputs().count(), 1);
        assert_eq!(md.inputs().next().unwrap().name, "u");
    }

    #[test]
    fn rejects_non_cs_and_malformed() {
        let no_cs = XML.replace(
            r#"<CoSimulation modelIdentifier="m_id" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUstate="1"/>"#,
            "",
        );
        let e = ModelDescription::parse(&no_cs).unwrap_err().to_string();
        assert!(e.contains("CoSimulation"), "{e}");
        // FMI 2.0 content under fmiVersion 3.0 is not a valid FMI 3.0 description.
        let v3 = XML.replace(r#"fmiVersion="2.0""#, r#"fmiVersion="3.0""#);
        let e = ModelDescription::parse(&v3).unwrap_err().to_string();
        assert!(e.contains("3.0"), "{e}");
        let e = ModelDescription::parse("<not xml").unwrap_err().to_string();
        assert!(e.contains("modelDescription.xml"), "{e}");
        let dup = XML.replace(r#"name="u""#, r#"name="k""#);
        let e = ModelDescription::parse(&dup).unwrap_err().to_string();
        assert!(e.contains("'k' is declared twice"), "{e}");
    }
}
