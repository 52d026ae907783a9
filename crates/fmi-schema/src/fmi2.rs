//! FMI 2.0 `modelDescription.xml` (`fmi2ModelDescription.xsd`), Co-Simulation part.

use crate::common::{
    Causality, DefaultExperiment, Initial, List, LogCategories, UnitDefinitions, Variability,
    XsBool, XsDouble,
};
use crate::SchemaError;
use serde::{Deserialize, Serialize};

/// `<fmiModelDescription fmiVersion="2.0" ...>`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(rename = "fmiModelDescription")]
pub struct ModelDescription {
    #[serde(rename = "@fmiVersion")]
    pub fmi_version: String,
    #[serde(rename = "@modelName")]
    pub model_name: String,
    /// `None` only while the GUID (a hash of the rest) is computed.
    #[serde(rename = "@guid", skip_serializing_if = "Option::is_none", default)]
    pub guid: Option<String>,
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
        rename = "@numberOfEventIndicators",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub number_of_event_indicators: Option<u32>,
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
        rename = "@canHandleVariableCommunicationStepSize",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub can_handle_variable_communication_step_size: Option<XsBool>,
    #[serde(
        rename = "@canInterpolateInputs",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub can_interpolate_inputs: Option<XsBool>,
    #[serde(
        rename = "@maxOutputDerivativeOrder",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub max_output_derivative_order: Option<u32>,
    #[serde(
        rename = "@canRunAsynchronuously",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub can_run_asynchronuously: Option<XsBool>,
    #[serde(
        rename = "@canBeInstantiatedOnlyOncePerProcess",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub can_be_instantiated_only_once_per_process: Option<XsBool>,
    #[serde(
        rename = "@canNotUseMemoryManagementFunctions",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub can_not_use_memory_management_functions: Option<XsBool>,
    #[serde(
        rename = "@canGetAndSetFMUstate",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub can_get_and_set_fmu_state: Option<XsBool>,
    #[serde(
        rename = "@canSerializeFMUstate",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub can_serialize_fmu_state: Option<XsBool>,
    #[serde(
        rename = "@providesDirectionalDerivative",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub provides_directional_derivative: Option<XsBool>,
}

/// `<ModelVariables>`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct ModelVariables {
    #[serde(rename = "ScalarVariable", default)]
    pub variables: Vec<ScalarVariable>,
}

/// `<ScalarVariable>` with exactly one type element.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct ScalarVariable {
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
    /// Absent: `local`.
    #[serde(
        rename = "@causality",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub causality: Option<Causality>,
    /// Absent: `continuous`.
    #[serde(
        rename = "@variability",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub variability: Option<Variability>,
    #[serde(rename = "@initial", skip_serializing_if = "Option::is_none", default)]
    pub initial: Option<Initial>,
    #[serde(rename = "Real", skip_serializing_if = "Option::is_none", default)]
    pub real: Option<RealType>,
    #[serde(rename = "Integer", skip_serializing_if = "Option::is_none", default)]
    pub integer: Option<IntegerType>,
    #[serde(rename = "Boolean", skip_serializing_if = "Option::is_none", default)]
    pub boolean: Option<BooleanType>,
    #[serde(rename = "String", skip_serializing_if = "Option::is_none", default)]
    pub string: Option<StringType>,
    #[serde(
        rename = "Enumeration",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub enumeration: Option<EnumerationType>,
}

/// `<Real>`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct RealType {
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
    pub start: Option<XsDouble>,
}

/// `<Integer>`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct IntegerType {
    #[serde(
        rename = "@declaredType",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub declared_type: Option<String>,
    #[serde(rename = "@min", skip_serializing_if = "Option::is_none", default)]
    pub min: Option<i32>,
    #[serde(rename = "@max", skip_serializing_if = "Option::is_none", default)]
    pub max: Option<i32>,
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none", default)]
    pub start: Option<i32>,
}

/// `<Boolean>`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct BooleanType {
    #[serde(
        rename = "@declaredType",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub declared_type: Option<String>,
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none", default)]
    pub start: Option<XsBool>,
}

/// `<String>`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct StringType {
    #[serde(
        rename = "@declaredType",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub declared_type: Option<String>,
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none", default)]
    pub start: Option<String>,
}

/// `<Enumeration>` (values travel as Integers).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct EnumerationType {
    #[serde(rename = "@declaredType", default)]
    pub declared_type: String,
    #[serde(rename = "@min", skip_serializing_if = "Option::is_none", default)]
    pub min: Option<i32>,
    #[serde(rename = "@max", skip_serializing_if = "Option::is_none", default)]
    pub max: Option<i32>,
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none", default)]
    pub start: Option<i32>,
}

/// `<ModelStructure>`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct ModelStructure {
    #[serde(rename = "Outputs", skip_serializing_if = "Option::is_none", default)]
    pub outputs: Option<Unknowns>,
    #[serde(
        rename = "Derivatives",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub derivatives: Option<Unknowns>,
    #[serde(
        rename = "InitialUnknowns",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub initial_unknowns: Option<Unknowns>,
}

/// A list of `<Unknown>`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Unknowns {
    #[serde(rename = "Unknown", default)]
    pub unknowns: Vec<Unknown>,
}

/// `<Unknown index=".." dependencies=".."/>`: `index` is 1-based into ModelVariables;
/// `dependencies` absent = depends on everything, `""` = on nothing.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Unknown {
    #[serde(rename = "@index")]
    pub index: u32,
    #[serde(
        rename = "@dependencies",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub dependencies: Option<List<u32>>,
}

/// The base type of a scalar variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum VarType {
    Real,
    Integer,
    Boolean,
    String,
    Enumeration,
}

impl ScalarVariable {
    /// The type of the (single) type element; an error names the variable.
    pub fn var_type(&self) -> Result<VarType, SchemaError> {
        let present = [
            (VarType::Real, self.real.is_some()),
            (VarType::Integer, self.integer.is_some()),
            (VarType::Boolean, self.boolean.is_some()),
            (VarType::String, self.string.is_some()),
            (VarType::Enumeration, self.enumeration.is_some()),
        ];
        let mut found = present.iter().filter(|(_, p)| *p).map(|(t, _)| *t);
        let t = found.next().ok_or_else(|| {
            SchemaError(format!(
                "variable '{}': no type element (Real, Integer, ...)",
                self.name
            ))
        })?;
        if found.next().is_some() {
            return Err(SchemaError(format!(
                "variable '{}': more than one type element",
                self.name
            )));
        }
        Ok(t)
    }

    /// `causality` with its default (`local`).
    pub fn causality(&self) -> Causality {
        self.causality.unwrap_or(Causality::Local)
    }

    /// `variability` with its default (`continuous`).
    pub fn variability(&self) -> Variability {
        self.variability.unwrap_or(Variability::Continuous)
    }
}

impl ModelDescription {
    /// Parses the text of an FMI 2.0 `modelDescription.xml`.
    pub fn from_xml(xml: &str) -> Result<ModelDescription, SchemaError> {
        let md: ModelDescription = quick_xml::de::from_str(xml)
            .map_err(|e| SchemaError(format!("not a valid FMI 2.0 model description: {e}")))?;
        let v = md.fmi_version.trim();
        if !(v.starts_with("2.") || v == "2") {
            return Err(SchemaError(format!(
                "fmiVersion=\"{}\" is not FMI 2.0",
                md.fmi_version
            )));
        }
        for sv in &md.model_variables.variables {
            sv.var_type()?;
        }
        Ok(md)
    }

    /// The description as XML text (declaration, two-space indent, final newline).
    pub fn to_xml(&self) -> String {
        crate::write_xml(self)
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
  </ModelVariables>
  <ModelStructure><Outputs><Unknown index="3" dependencies=""/></Outputs></ModelStructure>
</fmiModelDescription>"#;

    #[test]
    fn reads_and_writes() {
        let md = ModelDescription::from_xml(XML).unwrap();
        assert_eq!(md.guid.as_deref(), Some("{abc}"));
        let cs = md.co_simulation.as_ref().unwrap();
        assert_eq!(cs.model_identifier, "m_id");
        assert_eq!(cs.can_get_and_set_fmu_state, Some(XsBool(true)));
        let k = &md.model_variables.variables[0];
        assert_eq!(k.real.as_ref().unwrap().start, Some(XsDouble(1.5)));
        assert_eq!(
            md.model_variables.variables[1].causality(),
            Causality::Input
        );
        assert_eq!(
            md.model_variables.variables[2].var_type().unwrap(),
            VarType::Integer
        );
        let o = &md.model_structure.outputs.as_ref().unwrap().unknowns[0];
        assert_eq!(o.dependencies, Some(List(vec![])));
        let again = ModelDescription::from_xml(&md.to_xml()).unwrap();
        assert_eq!(again, md);
        let v3 = XML.replace(r#"fmiVersion="2.0""#, r#"fmiVersion="3.0""#);
        let e = ModelDescription::from_xml(&v3).unwrap_err().to_string();
        assert!(e.contains("3.0"), "{e}");
        let two = XML.replace("<Integer/>", "<Integer/><Real/>");
        let e = ModelDescription::from_xml(&two).unwrap_err().to_string();
        assert!(e.contains("'n': more than one type element"), "{e}");
    }
}
