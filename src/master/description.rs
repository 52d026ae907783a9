//! Parsing of an FMI 2.0 `modelDescription.xml` (the parts a Co-Simulation master needs).

use super::error::{Error, Result};
use serde::Deserialize;
use std::collections::HashMap;

/// The parsed model description.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelDescription {
    pub fmi_version: String,
    pub model_name: String,
    pub guid: String,
    pub description: Option<String>,
    pub co_simulation: CoSimulation,
    pub default_experiment: Option<DefaultExperiment>,
    /// `ModelVariables` in file order.
    pub variables: Vec<ScalarVariable>,
    by_name: HashMap<String, usize>,
}

/// The `<CoSimulation>` element.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CoSimulation {
    pub model_identifier: String,
    pub needs_execution_tool: bool,
    pub can_handle_variable_communication_step_size: bool,
    pub can_interpolate_inputs: bool,
    pub max_output_derivative_order: u32,
    pub can_run_asynchronuously: bool,
    pub can_be_instantiated_only_once_per_process: bool,
    pub can_not_use_memory_management_functions: bool,
    pub can_get_and_set_fmu_state: bool,
    pub can_serialize_fmu_state: bool,
    pub provides_directional_derivative: bool,
}

/// The `<DefaultExperiment>` element.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DefaultExperiment {
    pub start_time: Option<f64>,
    pub stop_time: Option<f64>,
    pub tolerance: Option<f64>,
    pub step_size: Option<f64>,
}

/// Type of a scalar variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum VarType {
    Real,
    Integer,
    Boolean,
    String,
    Enumeration,
}

/// `causality` attribute (default `local`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    Local,
    Independent,
}

/// `variability` attribute (default `continuous`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

/// `initial` attribute (absent: none given).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Initial {
    Exact,
    Approx,
    Calculated,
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
            VarType::Boolean => Value::Boolean(parse_bool(t)?),
            VarType::String => Value::String(text.to_string()),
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

/// One `<ScalarVariable>`.
#[derive(Debug, Clone, PartialEq)]
pub struct ScalarVariable {
    pub name: String,
    pub value_reference: u32,
    pub description: Option<String>,
    pub var_type: VarType,
    pub causality: Causality,
    pub variability: Variability,
    pub initial: Option<Initial>,
    pub start: Option<Value>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub unit: Option<String>,
}

impl ModelDescription {
    /// Parse the text of a modelDescription.xml; checks that it is FMI 2.0 with a
    /// `<CoSimulation>` element and unique variable names.
    pub fn parse(xml: &str) -> Result<ModelDescription> {
        let raw: RawModelDescription =
            quick_xml::de::from_str(xml).map_err(|e| Error::Description {
                message: format!("not a valid FMI 2.0 model description: {e}"),
            })?;
        raw.convert()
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

fn parse_bool(t: &str) -> Option<bool> {
    match t.trim() {
        "true" | "1" => Some(true),
        "false" | "0" => Some(false),
        _ => None,
    }
}

fn desc_err(message: String) -> Error {
    Error::Description { message }
}

fn attr_bool(v: &Option<String>, what: &str) -> Result<bool> {
    match v {
        None => Ok(false),
        Some(s) => {
            parse_bool(s).ok_or_else(|| desc_err(format!("{what}=\"{s}\" is not a boolean")))
        }
    }
}

fn attr_f64(v: &Option<String>, what: &str) -> Result<Option<f64>> {
    match v {
        None => Ok(None),
        Some(s) => s
            .trim()
            .parse()
            .map(Some)
            .map_err(|_| desc_err(format!("{what}=\"{s}\" is not a number"))),
    }
}

#[derive(Deserialize)]
struct RawModelDescription {
    #[serde(rename = "@fmiVersion")]
    fmi_version: String,
    #[serde(rename = "@modelName")]
    model_name: String,
    #[serde(rename = "@guid")]
    guid: String,
    #[serde(rename = "@description")]
    description: Option<String>,
    #[serde(rename = "CoSimulation")]
    co_simulation: Option<RawCoSimulation>,
    #[serde(rename = "DefaultExperiment")]
    default_experiment: Option<RawDefaultExperiment>,
    #[serde(rename = "ModelVariables", default)]
    model_variables: RawModelVariables,
}

#[derive(Deserialize)]
struct RawCoSimulation {
    #[serde(rename = "@modelIdentifier")]
    model_identifier: String,
    #[serde(rename = "@needsExecutionTool")]
    needs_execution_tool: Option<String>,
    #[serde(rename = "@canHandleVariableCommunicationStepSize")]
    can_handle_variable_communication_step_size: Option<String>,
    #[serde(rename = "@canInterpolateInputs")]
    can_interpolate_inputs: Option<String>,
    #[serde(rename = "@maxOutputDerivativeOrder")]
    max_output_derivative_order: Option<String>,
    #[serde(rename = "@canRunAsynchronuously")]
    can_run_asynchronuously: Option<String>,
    #[serde(rename = "@canBeInstantiatedOnlyOncePerProcess")]
    can_be_instantiated_only_once_per_process: Option<String>,
    #[serde(rename = "@canNotUseMemoryManagementFunctions")]
    can_not_use_memory_management_functions: Option<String>,
    #[serde(rename = "@canGetAndSetFMUstate")]
    can_get_and_set_fmu_state: Option<String>,
    #[serde(rename = "@canSerializeFMUstate")]
    can_serialize_fmu_state: Option<String>,
    #[serde(rename = "@providesDirectionalDerivative")]
    provides_directional_derivative: Option<String>,
}

#[derive(Deserialize)]
struct RawDefaultExperiment {
    #[serde(rename = "@startTime")]
    start_time: Option<String>,
    #[serde(rename = "@stopTime")]
    stop_time: Option<String>,
    #[serde(rename = "@tolerance")]
    tolerance: Option<String>,
    #[serde(rename = "@stepSize")]
    step_size: Option<String>,
}

#[derive(Deserialize, Default)]
struct RawModelVariables {
    #[serde(rename = "ScalarVariable", default)]
    variables: Vec<RawScalarVariable>,
}

#[derive(Deserialize)]
struct RawScalarVariable {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "@valueReference")]
    value_reference: String,
    #[serde(rename = "@description")]
    description: Option<String>,
    #[serde(rename = "@causality")]
    causality: Option<String>,
    #[serde(rename = "@variability")]
    variability: Option<String>,
    #[serde(rename = "@initial")]
    initial: Option<String>,
    #[serde(rename = "Real")]
    real: Option<RawTyped>,
    #[serde(rename = "Integer")]
    integer: Option<RawTyped>,
    #[serde(rename = "Boolean")]
    boolean: Option<RawTyped>,
    #[serde(rename = "String")]
    string: Option<RawTyped>,
    #[serde(rename = "Enumeration")]
    enumeration: Option<RawTyped>,
}

#[derive(Deserialize)]
struct RawTyped {
    #[serde(rename = "@start")]
    start: Option<String>,
    #[serde(rename = "@min")]
    min: Option<String>,
    #[serde(rename = "@max")]
    max: Option<String>,
    #[serde(rename = "@unit")]
    unit: Option<String>,
}

impl RawModelDescription {
    fn convert(self) -> Result<ModelDescription> {
        if !self.fmi_version.trim().starts_with("2.") && self.fmi_version.trim() != "2" {
            return Err(desc_err(format!(
                "fmiVersion=\"{}\": only FMI 2.0 is supported",
                self.fmi_version
            )));
        }
        let cs = self.co_simulation.ok_or_else(|| {
            desc_err("no <CoSimulation> element: not a Co-Simulation FMU".to_string())
        })?;
        if cs.model_identifier.trim().is_empty() {
            return Err(desc_err("empty CoSimulation modelIdentifier".to_string()));
        }
        let co_simulation = CoSimulation {
            model_identifier: cs.model_identifier.clone(),
            needs_execution_tool: attr_bool(&cs.needs_execution_tool, "needsExecutionTool")?,
            can_handle_variable_communication_step_size: attr_bool(
                &cs.can_handle_variable_communication_step_size,
                "canHandleVariableCommunicationStepSize",
            )?,
            can_interpolate_inputs: attr_bool(&cs.can_interpolate_inputs, "canInterpolateInputs")?,
            max_output_derivative_order: match &cs.max_output_derivative_order {
                None => 0,
                Some(s) => s.trim().parse().map_err(|_| {
                    desc_err(format!(
                        "maxOutputDerivativeOrder=\"{s}\" is not an integer"
                    ))
                })?,
            },
            can_run_asynchronuously: attr_bool(
                &cs.can_run_asynchronuously,
                "canRunAsynchronuously",
            )?,
            can_be_instantiated_only_once_per_process: attr_bool(
                &cs.can_be_instantiated_only_once_per_process,
                "canBeInstantiatedOnlyOncePerProcess",
            )?,
            can_not_use_memory_management_functions: attr_bool(
                &cs.can_not_use_memory_management_functions,
                "canNotUseMemoryManagementFunctions",
            )?,
            can_get_and_set_fmu_state: attr_bool(
                &cs.can_get_and_set_fmu_state,
                "canGetAndSetFMUstate",
            )?,
            can_serialize_fmu_state: attr_bool(
                &cs.can_serialize_fmu_state,
                "canSerializeFMUstate",
            )?,
            provides_directional_derivative: attr_bool(
                &cs.provides_directional_derivative,
                "providesDirectionalDerivative",
            )?,
        };
        let default_experiment = match self.default_experiment {
            None => None,
            Some(d) => Some(DefaultExperiment {
                start_time: attr_f64(&d.start_time, "DefaultExperiment startTime")?,
                stop_time: attr_f64(&d.stop_time, "DefaultExperiment stopTime")?,
                tolerance: attr_f64(&d.tolerance, "DefaultExperiment tolerance")?,
                step_size: attr_f64(&d.step_size, "DefaultExperiment stepSize")?,
            }),
        };
        let mut variables = Vec::with_capacity(self.model_variables.variables.len());
        let mut by_name = HashMap::new();
        for raw in self.model_variables.variables {
            let v = raw.convert()?;
            if by_name.insert(v.name.clone(), variables.len()).is_some() {
                return Err(desc_err(format!("variable '{}' is declared twice", v.name)));
            }
            variables.push(v);
        }
        Ok(ModelDescription {
            fmi_version: self.fmi_version,
            model_name: self.model_name,
            guid: self.guid,
            description: self.description,
            co_simulation,
            default_experiment,
            variables,
            by_name,
        })
    }
}

impl RawScalarVariable {
    fn convert(self) -> Result<ScalarVariable> {
        let name = self.name;
        let ctx = |m: String| desc_err(format!("variable '{name}': {m}"));
        let value_reference = self.value_reference.trim().parse().map_err(|_| {
            ctx(format!(
                "valueReference=\"{}\" is not an unsigned integer",
                self.value_reference
            ))
        })?;
        let causality = match self.causality.as_deref().map(str::trim) {
            None | Some("local") => Causality::Local,
            Some("parameter") => Causality::Parameter,
            Some("calculatedParameter") => Causality::CalculatedParameter,
            Some("input") => Causality::Input,
            Some("output") => Causality::Output,
            Some("independent") => Causality::Independent,
            Some(other) => return Err(ctx(format!("unknown causality \"{other}\""))),
        };
        let variability = match self.variability.as_deref().map(str::trim) {
            None | Some("continuous") => Variability::Continuous,
            Some("constant") => Variability::Constant,
            Some("fixed") => Variability::Fixed,
            Some("tunable") => Variability::Tunable,
            Some("discrete") => Variability::Discrete,
            Some(other) => return Err(ctx(format!("unknown variability \"{other}\""))),
        };
        let initial = match self.initial.as_deref().map(str::trim) {
            None => None,
            Some("exact") => Some(Initial::Exact),
            Some("approx") => Some(Initial::Approx),
            Some("calculated") => Some(Initial::Calculated),
            Some(other) => return Err(ctx(format!("unknown initial \"{other}\""))),
        };
        let typed = [
            (VarType::Real, self.real),
            (VarType::Integer, self.integer),
            (VarType::Boolean, self.boolean),
            (VarType::String, self.string),
            (VarType::Enumeration, self.enumeration),
        ];
        let mut found = typed.into_iter().filter_map(|(t, e)| e.map(|e| (t, e)));
        let (var_type, el) = found
            .next()
            .ok_or_else(|| ctx("no type element (Real, Integer, ...)".to_string()))?;
        if found.next().is_some() {
            return Err(ctx("more than one type element".to_string()));
        }
        let start =
            match &el.start {
                None => None,
                Some(s) => Some(Value::parse(var_type, s).ok_or_else(|| {
                    ctx(format!("start=\"{s}\" is not a valid {var_type:?} value"))
                })?),
            };
        let (min, max) = if matches!(var_type, VarType::Boolean | VarType::String) {
            (None, None)
        } else {
            (
                attr_f64(&el.min, "min").map_err(|e| ctx(e.to_string()))?,
                attr_f64(&el.max, "max").map_err(|e| ctx(e.to_string()))?,
            )
        };
        Ok(ScalarVariable {
            value_reference,
            description: self.description,
            var_type,
            causality,
            variability,
            initial,
            start,
            min,
            max,
            unit: el.unit,
            name,
        })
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
    fn rejects_non_cs_and_fmi3() {
        let no_cs = XML.replace(
            r#"<CoSimulation modelIdentifier="m_id" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUstate="1"/>"#,
            "",
        );
        let e = ModelDescription::parse(&no_cs).unwrap_err().to_string();
        assert!(e.contains("CoSimulation"), "{e}");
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
