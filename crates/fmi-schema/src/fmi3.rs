//! FMI 3.0 `modelDescription.xml` (`fmi3ModelDescription.xsd`, v3.0.2), Co-Simulation part.
//!
//! Array variables carry `<Dimension>` children and one value reference for all their
//! elements (row-major); [`ModelDescription::scalars`] expands them into elements named
//! `name[i]` (1-based), which is how the master addresses them.

use crate::common::{
    Causality, DefaultExperiment, Initial, List, LogCategories, UnitDefinitions, Variability,
    XsBool, XsDouble,
};
use crate::SchemaError;
use serde::{Deserialize, Serialize};

/// `<fmiModelDescription fmiVersion="3.0" ...>`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(rename = "fmiModelDescription")]
pub struct ModelDescription {
    #[serde(rename = "@fmiVersion")]
    pub fmi_version: String,
    #[serde(rename = "@modelName")]
    pub model_name: String,
    /// `None` only while the token (a hash of the rest) is computed.
    #[serde(
        rename = "@instantiationToken",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub instantiation_token: Option<String>,
    #[serde(
        rename = "@description",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub description: Option<String>,
    #[serde(rename = "@author", skip_serializing_if = "Option::is_none", default)]
    pub author: Option<String>,
    #[serde(rename = "@version", skip_serializing_if = "Option::is_none", default)]
    pub version: Option<String>,
    #[serde(
        rename = "@copyright",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub copyright: Option<String>,
    #[serde(rename = "@license", skip_serializing_if = "Option::is_none", default)]
    pub license: Option<String>,
    #[serde(
        rename = "@generationTool",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub generation_tool: Option<String>,
    #[serde(
        rename = "@variableNamingConvention",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub variable_naming_convention: Option<String>,
    #[serde(
        rename = "CoSimulation",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub co_simulation: Option<CoSimulation>,
    #[serde(
        rename = "UnitDefinitions",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub unit_definitions: Option<UnitDefinitions>,
    #[serde(
        rename = "LogCategories",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub log_categories: Option<LogCategories>,
    #[serde(
        rename = "DefaultExperiment",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub default_experiment: Option<DefaultExperiment>,
    #[serde(rename = "ModelVariables", default)]
    pub model_variables: ModelVariables,
    #[serde(rename = "ModelStructure", default)]
    pub model_structure: ModelStructure,
}

/// `<CoSimulation>`; absent flags are false.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct CoSimulation {
    #[serde(rename = "@modelIdentifier")]
    pub model_identifier: String,
    #[serde(
        rename = "@needsExecutionTool",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub needs_execution_tool: Option<XsBool>,
    #[serde(
        rename = "@canBeInstantiatedOnlyOncePerProcess",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub can_be_instantiated_only_once_per_process: Option<XsBool>,
    #[serde(
        rename = "@canGetAndSetFMUState",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub can_get_and_set_fmu_state: Option<XsBool>,
    #[serde(
        rename = "@canSerializeFMUState",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub can_serialize_fmu_state: Option<XsBool>,
    #[serde(
        rename = "@providesDirectionalDerivatives",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub provides_directional_derivatives: Option<XsBool>,
    #[serde(
        rename = "@providesAdjointDerivatives",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub provides_adjoint_derivatives: Option<XsBool>,
    #[serde(
        rename = "@providesPerElementDependencies",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub provides_per_element_dependencies: Option<XsBool>,
    #[serde(
        rename = "@maxOutputDerivativeOrder",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub max_output_derivative_order: Option<u32>,
    #[serde(
        rename = "@providesIntermediateUpdate",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub provides_intermediate_update: Option<XsBool>,
    #[serde(
        rename = "@mightReturnEarlyFromDoStep",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub might_return_early_from_do_step: Option<XsBool>,
    #[serde(
        rename = "@canReturnEarlyAfterIntermediateUpdate",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub can_return_early_after_intermediate_update: Option<XsBool>,
    #[serde(
        rename = "@fixedInternalStepSize",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub fixed_internal_step_size: Option<XsDouble>,
    #[serde(
        rename = "@hasEventMode",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub has_event_mode: Option<XsBool>,
    #[serde(
        rename = "@providesEvaluateDiscreteStates",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub provides_evaluate_discrete_states: Option<XsBool>,
    #[serde(
        rename = "@canHandleVariableCommunicationStepSize",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub can_handle_variable_communication_step_size: Option<XsBool>,
}

/// `<ModelVariables>`: typed variable elements in file order.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct ModelVariables {
    #[serde(rename = "$value", default)]
    pub variables: Vec<Variable>,
}

/// One variable element; the variant is the element name.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Variable {
    Float32(Float),
    Float64(Float),
    Int8(Int),
    UInt8(Int),
    Int16(Int),
    UInt16(Int),
    Int32(Int),
    UInt32(Int),
    Int64(Int),
    UInt64(Int),
    Boolean(Boolean),
    String(Text),
    Binary(Text),
    Enumeration(Int),
    Clock(Clock),
}

/// `<Dimension start=".."/>` (fixed size) or `<Dimension valueReference=".."/>` (size given
/// by a structural parameter).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Dimension {
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none", default)]
    pub start: Option<u64>,
    #[serde(
        rename = "@valueReference",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub value_reference: Option<u32>,
}

/// `<Float32>` / `<Float64>`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Float {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@valueReference")]
    pub value_reference: u32,
    #[serde(
        rename = "@description",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub description: Option<String>,
    #[serde(
        rename = "@causality",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub causality: Option<Causality>,
    #[serde(
        rename = "@variability",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub variability: Option<Variability>,
    #[serde(rename = "@initial", skip_serializing_if = "Option::is_none", default)]
    pub initial: Option<Initial>,
    #[serde(
        rename = "@declaredType",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub declared_type: Option<String>,
    #[serde(rename = "@unit", skip_serializing_if = "Option::is_none", default)]
    pub unit: Option<String>,
    #[serde(rename = "@min", skip_serializing_if = "Option::is_none", default)]
    pub min: Option<XsDouble>,
    #[serde(rename = "@max", skip_serializing_if = "Option::is_none", default)]
    pub max: Option<XsDouble>,
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none", default)]
    pub start: Option<List<f64>>,
    #[serde(
        rename = "@derivative",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub derivative: Option<u32>,
    #[serde(rename = "Dimension", default)]
    pub dimensions: Vec<Dimension>,
}

/// `<Int8>` .. `<UInt64>`, `<Enumeration>` (values as `i64`; UInt64 beyond `i64::MAX` is
/// not supported).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Int {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@valueReference")]
    pub value_reference: u32,
    #[serde(
        rename = "@description",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub description: Option<String>,
    #[serde(
        rename = "@causality",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub causality: Option<Causality>,
    #[serde(
        rename = "@variability",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub variability: Option<Variability>,
    #[serde(rename = "@initial", skip_serializing_if = "Option::is_none", default)]
    pub initial: Option<Initial>,
    #[serde(
        rename = "@declaredType",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub declared_type: Option<String>,
    #[serde(rename = "@min", skip_serializing_if = "Option::is_none", default)]
    pub min: Option<i64>,
    #[serde(rename = "@max", skip_serializing_if = "Option::is_none", default)]
    pub max: Option<i64>,
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none", default)]
    pub start: Option<List<i64>>,
    #[serde(rename = "Dimension", default)]
    pub dimensions: Vec<Dimension>,
}

/// `<Boolean>`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Boolean {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@valueReference")]
    pub value_reference: u32,
    #[serde(
        rename = "@description",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub description: Option<String>,
    #[serde(
        rename = "@causality",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub causality: Option<Causality>,
    #[serde(
        rename = "@variability",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub variability: Option<Variability>,
    #[serde(rename = "@initial", skip_serializing_if = "Option::is_none", default)]
    pub initial: Option<Initial>,
    #[serde(
        rename = "@declaredType",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub declared_type: Option<String>,
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none", default)]
    pub start: Option<List<bool>>,
    #[serde(rename = "Dimension", default)]
    pub dimensions: Vec<Dimension>,
}

/// `<String>` / `<Binary>`: start values are `<Start value=".."/>` children.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Text {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@valueReference")]
    pub value_reference: u32,
    #[serde(
        rename = "@description",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub description: Option<String>,
    #[serde(
        rename = "@causality",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub causality: Option<Causality>,
    #[serde(
        rename = "@variability",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub variability: Option<Variability>,
    #[serde(rename = "@initial", skip_serializing_if = "Option::is_none", default)]
    pub initial: Option<Initial>,
    #[serde(rename = "Dimension", default)]
    pub dimensions: Vec<Dimension>,
    #[serde(rename = "Start", default)]
    pub start: Vec<TextStart>,
}

/// `<Start value=".."/>` of a String or Binary variable.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct TextStart {
    #[serde(rename = "@value")]
    pub value: String,
}

/// `<Clock>` (read only to be skipped by the master).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Clock {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@valueReference")]
    pub value_reference: u32,
    #[serde(
        rename = "@description",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub description: Option<String>,
    #[serde(
        rename = "@causality",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub causality: Option<Causality>,
    #[serde(
        rename = "@variability",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub variability: Option<Variability>,
}

/// `<ModelStructure>`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct ModelStructure {
    #[serde(rename = "Output", default)]
    pub outputs: Vec<Unknown>,
    #[serde(rename = "ContinuousStateDerivative", default)]
    pub continuous_state_derivatives: Vec<Unknown>,
    #[serde(rename = "ClockedState", default)]
    pub clocked_states: Vec<Unknown>,
    #[serde(rename = "InitialUnknown", default)]
    pub initial_unknowns: Vec<Unknown>,
    #[serde(rename = "EventIndicator", default)]
    pub event_indicators: Vec<Unknown>,
}

/// `<Output valueReference=".." dependencies=".."/>` etc.: `dependencies` absent = depends
/// on everything, `""` = on nothing (value references, not indices).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Unknown {
    #[serde(rename = "@valueReference")]
    pub value_reference: u32,
    #[serde(
        rename = "@dependencies",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub dependencies: Option<List<u32>>,
}

/// The base type of a variable, as the master exchanges it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum BaseType {
    Float32,
    Float64,
    /// Int8 .. UInt64 and Enumeration, with their C width and signedness.
    Int {
        bits: u8,
        signed: bool,
        enumeration: bool,
    },
    Boolean,
    String,
    Binary,
    Clock,
}

/// What all variable elements have in common.
#[derive(Debug, Clone, Copy)]
pub struct Common<'a> {
    pub name: &'a str,
    pub value_reference: u32,
    pub description: Option<&'a str>,
    pub causality: Causality,
    pub variability: Option<Variability>,
    pub initial: Option<Initial>,
    pub dimensions: &'a [Dimension],
}

impl Variable {
    pub fn base_type(&self) -> BaseType {
        let int = |bits, signed| BaseType::Int {
            bits,
            signed,
            enumeration: false,
        };
        match self {
            Variable::Float32(_) => BaseType::Float32,
            Variable::Float64(_) => BaseType::Float64,
            Variable::Int8(_) => int(8, true),
            Variable::UInt8(_) => int(8, false),
            Variable::Int16(_) => int(16, true),
            Variable::UInt16(_) => int(16, false),
            Variable::Int32(_) => int(32, true),
            Variable::UInt32(_) => int(32, false),
            Variable::Int64(_) => int(64, true),
            Variable::UInt64(_) => int(64, false),
            Variable::Enumeration(_) => BaseType::Int {
                bits: 64,
                signed: true,
                enumeration: true,
            },
            Variable::Boolean(_) => BaseType::Boolean,
            Variable::String(_) => BaseType::String,
            Variable::Binary(_) => BaseType::Binary,
            Variable::Clock(_) => BaseType::Clock,
        }
    }

    /// The attributes every variable has (defaults applied to causality only).
    pub fn common(&self) -> Common<'_> {
        fn c<'a>(
            name: &'a str,
            vr: u32,
            d: &'a Option<String>,
            causality: Option<Causality>,
            variability: Option<Variability>,
            initial: Option<Initial>,
            dims: &'a [Dimension],
        ) -> Common<'a> {
            Common {
                name,
                value_reference: vr,
                description: d.as_deref(),
                causality: causality.unwrap_or(Causality::Local),
                variability,
                initial,
                dimensions: dims,
            }
        }
        match self {
            Variable::Float32(v) | Variable::Float64(v) => c(
                &v.name,
                v.value_reference,
                &v.description,
                v.causality,
                v.variability,
                v.initial,
                &v.dimensions,
            ),
            Variable::Int8(v)
            | Variable::UInt8(v)
            | Variable::Int16(v)
            | Variable::UInt16(v)
            | Variable::Int32(v)
            | Variable::UInt32(v)
            | Variable::Int64(v)
            | Variable::UInt64(v)
            | Variable::Enumeration(v) => c(
                &v.name,
                v.value_reference,
                &v.description,
                v.causality,
                v.variability,
                v.initial,
                &v.dimensions,
            ),
            Variable::Boolean(v) => c(
                &v.name,
                v.value_reference,
                &v.description,
                v.causality,
                v.variability,
                v.initial,
                &v.dimensions,
            ),
            Variable::String(v) | Variable::Binary(v) => c(
                &v.name,
                v.value_reference,
                &v.description,
                v.causality,
                v.variability,
                v.initial,
                &v.dimensions,
            ),
            Variable::Clock(v) => c(
                &v.name,
                v.value_reference,
                &v.description,
                v.causality,
                v.variability,
                None,
                &[],
            ),
        }
    }

    /// `variability` with the FMI 3.0 default (continuous for floats, discrete otherwise).
    pub fn variability(&self) -> Variability {
        self.common().variability.unwrap_or(match self.base_type() {
            BaseType::Float32 | BaseType::Float64 => Variability::Continuous,
            _ => Variability::Discrete,
        })
    }

    /// The unit of a float variable.
    pub fn unit(&self) -> Option<&str> {
        match self {
            Variable::Float32(v) | Variable::Float64(v) => v.unit.as_deref(),
            _ => None,
        }
    }

    /// Number of elements (1 for a scalar). Dimensions given by a structural parameter are
    /// resolved against `md` (their start value).
    pub fn element_count(&self, md: &ModelDescription) -> Result<u64, SchemaError> {
        let mut n: u64 = 1;
        for d in self.common().dimensions {
            let k = match (d.start, d.value_reference) {
                (Some(k), _) => k,
                (None, Some(vr)) => md.structural_size(vr).ok_or_else(|| {
                    SchemaError(format!(
                        "variable '{}': dimension value reference {vr} is not an integer \
                         structural parameter or constant with a start value",
                        self.common().name
                    ))
                })?,
                (None, None) => {
                    return Err(SchemaError(format!(
                        "variable '{}': <Dimension> without start or valueReference",
                        self.common().name
                    )))
                }
            };
            n = n.checked_mul(k).ok_or_else(|| {
                SchemaError(format!(
                    "variable '{}': too many elements",
                    self.common().name
                ))
            })?;
        }
        Ok(n)
    }

    /// Start value of element `i` as text (`None`: no start value). A single start value
    /// applies to every element.
    pub fn start_text(&self, i: usize) -> Option<String> {
        fn pick<T: Clone>(v: &[T], i: usize) -> Option<T> {
            if v.len() == 1 {
                v.first().cloned()
            } else {
                v.get(i).cloned()
            }
        }
        match self {
            Variable::Float32(v) | Variable::Float64(v) => v
                .start
                .as_ref()
                .and_then(|s| pick(&s.0, i))
                .map(|x| format!("{x:?}")),
            Variable::Int8(v)
            | Variable::UInt8(v)
            | Variable::Int16(v)
            | Variable::UInt16(v)
            | Variable::Int32(v)
            | Variable::UInt32(v)
            | Variable::Int64(v)
            | Variable::UInt64(v)
            | Variable::Enumeration(v) => v
                .start
                .as_ref()
                .and_then(|s| pick(&s.0, i))
                .map(|x| x.to_string()),
            Variable::Boolean(v) => v
                .start
                .as_ref()
                .and_then(|s| pick(&s.0, i))
                .map(|x| x.to_string()),
            Variable::String(v) | Variable::Binary(v) => pick(&v.start, i).map(|s| s.value),
            Variable::Clock(_) => None,
        }
    }

    /// The `(min, max)` of a numeric variable.
    pub fn range(&self) -> (Option<f64>, Option<f64>) {
        match self {
            Variable::Float32(v) | Variable::Float64(v) => (v.min.map(|x| x.0), v.max.map(|x| x.0)),
            Variable::Int8(v)
            | Variable::UInt8(v)
            | Variable::Int16(v)
            | Variable::UInt16(v)
            | Variable::Int32(v)
            | Variable::UInt32(v)
            | Variable::Int64(v)
            | Variable::UInt64(v)
            | Variable::Enumeration(v) => (v.min.map(|x| x as f64), v.max.map(|x| x as f64)),
            _ => (None, None),
        }
    }
}

/// One scalar element of a variable: `name` for a scalar, `name[i]` (1-based, row-major)
/// for the elements of an array.
#[derive(Debug, Clone, PartialEq)]
pub struct ScalarElement {
    pub name: String,
    /// Index of the variable in `ModelVariables`.
    pub variable: usize,
    /// 0-based element index and the variable's element count.
    pub element: u64,
    pub count: u64,
}

impl ModelDescription {
    /// Parses the text of an FMI 3.0 `modelDescription.xml` and checks the rules the master
    /// relies on (unique names and value references, exactly one independent variable).
    pub fn from_xml(xml: &str) -> Result<ModelDescription, SchemaError> {
        let md: ModelDescription = quick_xml::de::from_str(xml)
            .map_err(|e| SchemaError(format!("not a valid FMI 3.0 model description: {e}")))?;
        if !md.fmi_version.trim().starts_with("3.") {
            return Err(SchemaError(format!(
                "fmiVersion=\"{}\" is not FMI 3.0",
                md.fmi_version
            )));
        }
        let mut vrs = std::collections::HashSet::new();
        let mut independent = 0;
        for v in &md.model_variables.variables {
            let c = v.common();
            if !vrs.insert(c.value_reference) {
                return Err(SchemaError(format!(
                    "variable '{}': valueReference {} is used twice",
                    c.name, c.value_reference
                )));
            }
            if c.causality == Causality::Independent {
                independent += 1;
            }
            v.element_count(&md)?;
        }
        if independent != 1 {
            return Err(SchemaError(format!(
                "{independent} variables have causality=\"independent\", FMI 3.0 requires exactly one"
            )));
        }
        Ok(md)
    }

    /// The description as XML text (declaration, two-space indent, final newline).
    pub fn to_xml(&self) -> String {
        crate::write_xml(self)
    }

    /// The variable with value reference `vr`.
    pub fn by_value_reference(&self, vr: u32) -> Option<&Variable> {
        self.model_variables
            .variables
            .iter()
            .find(|v| v.common().value_reference == vr)
    }

    fn structural_size(&self, vr: u32) -> Option<u64> {
        let v = self.by_value_reference(vr)?;
        match v {
            Variable::UInt64(i)
            | Variable::Int64(i)
            | Variable::UInt32(i)
            | Variable::Int32(i)
            | Variable::UInt16(i)
            | Variable::Int16(i)
            | Variable::UInt8(i)
            | Variable::Int8(i) => i
                .start
                .as_ref()
                .and_then(|s| s.0.first())
                .and_then(|&k| u64::try_from(k).ok()),
            _ => None,
        }
    }

    /// Every scalar element, in file order (arrays expanded row-major as `name[i]`).
    pub fn scalars(&self) -> Result<Vec<ScalarElement>, SchemaError> {
        let mut out = Vec::new();
        for (k, v) in self.model_variables.variables.iter().enumerate() {
            let n = v.element_count(self)?;
            let name = v.common().name;
            if v.common().dimensions.is_empty() {
                out.push(ScalarElement {
                    name: name.to_string(),
                    variable: k,
                    element: 0,
                    count: 1,
                });
            } else {
                for e in 0..n {
                    out.push(ScalarElement {
                        name: format!("{name}[{}]", e + 1),
                        variable: k,
                        element: e,
                        count: n,
                    });
                }
            }
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const XML: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="M" instantiationToken="{tok}">
  <CoSimulation modelIdentifier="m" canGetAndSetFMUState="true" canSerializeFMUState="true"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous"/>
    <Float64 name="u" valueReference="1" causality="input" unit="V" start="0.0 1.0 2.0">
      <Dimension start="3"/>
    </Float64>
    <UInt64 name="n" valueReference="4" causality="structuralParameter" variability="fixed" start="2"/>
    <Int32 name="k" valueReference="2" causality="parameter" variability="fixed" start="7" min="0"/>
    <Boolean name="on" valueReference="3" causality="parameter" variability="tunable" start="true"/>
    <Float64 name="y" valueReference="5" causality="output">
      <Dimension valueReference="4"/>
    </Float64>
    <String name="s" valueReference="6" causality="parameter" variability="fixed"><Start value="hi"/></String>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="5" dependencies=""/>
    <InitialUnknown valueReference="5"/>
  </ModelStructure>
</fmiModelDescription>"#;

    #[test]
    fn reads_arrays_and_writes_back() {
        let md = ModelDescription::from_xml(XML).unwrap();
        assert_eq!(md.instantiation_token.as_deref(), Some("{tok}"));
        let vars = &md.model_variables.variables;
        assert_eq!(vars.len(), 7);
        assert_eq!(vars[1].base_type(), BaseType::Float64);
        assert_eq!(vars[1].element_count(&md).unwrap(), 3);
        assert_eq!(vars[1].start_text(2).as_deref(), Some("2.0"));
        assert_eq!(vars[5].element_count(&md).unwrap(), 2);
        assert_eq!(vars[3].start_text(0).as_deref(), Some("7"));
        assert_eq!(vars[4].start_text(0).as_deref(), Some("true"));
        assert_eq!(vars[6].start_text(0).as_deref(), Some("hi"));
        assert_eq!(vars[4].variability(), Variability::Tunable);
        let names: Vec<String> = md.scalars().unwrap().into_iter().map(|s| s.name).collect();
        assert_eq!(
            names,
            ["time", "u[1]", "u[2]", "u[3]", "n", "k", "on", "y[1]", "y[2]", "s"]
        );
        assert_eq!(
            md.model_structure.outputs[0].dependencies,
            Some(List(vec![]))
        );
        let again = ModelDescription::from_xml(&md.to_xml()).unwrap();
        assert_eq!(again, md);
    }

    #[test]
    fn rejects_what_the_master_cannot_use() {
        let e =
            ModelDescription::from_xml(&XML.replace("causality=\"independent\" ", "")).unwrap_err();
        assert!(e.0.contains("exactly one"), "{e}");
        let e = ModelDescription::from_xml(
            &XML.replace("valueReference=\"6\"", "valueReference=\"5\""),
        )
        .unwrap_err();
        assert!(e.0.contains("'s': valueReference 5 is used twice"), "{e}");
        let e =
            ModelDescription::from_xml(&XML.replace("fmiVersion=\"3.0\"", "fmiVersion=\"2.0\""))
                .unwrap_err();
        assert!(e.0.contains("not FMI 3.0"), "{e}");
    }
}
