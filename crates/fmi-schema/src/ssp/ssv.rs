//! Parameter sets, `.ssv` files (`SystemStructureParameterValues.xsd`, SSP 1.0): named
//! values for FMU parameters and start values, typed `ssv:Real` (with unit), `ssv:Integer`,
//! `ssv:Boolean`, `ssv:String`, `ssv:Enumeration`.

use super::ssc::{Annotations, Units};
use crate::common::{XsBool, XsDouble};
use crate::SchemaError;
use serde::{Deserialize, Serialize};

/// `<ssv:ParameterSet version="1.0" name="..">`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename = "ssv:ParameterSet")]
pub struct ParameterSet {
    #[serde(rename = "@xmlns:ssv", skip_deserializing, default = "super::ssv_ns")]
    pub xmlns_ssv: String,
    #[serde(rename = "@xmlns:ssc", skip_deserializing, default = "super::ssc_ns")]
    pub xmlns_ssc: String,
    #[serde(rename = "@version")]
    pub version: String,
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(
        rename = "@description",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub description: Option<String>,
    #[serde(
        rename = "@generationTool",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub generation_tool: Option<String>,
    #[serde(rename(serialize = "ssv:Parameters", deserialize = "Parameters"))]
    pub parameters: Parameters,
    #[serde(
        rename(serialize = "ssv:Units", deserialize = "Units"),
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub units: Option<Units>,
    #[serde(
        rename(serialize = "ssv:Annotations", deserialize = "Annotations"),
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub annotations: Option<Annotations>,
}

impl ParameterSet {
    /// A set of version [`super::SSP_VERSION`] with the standard's namespaces.
    pub fn new(name: &str, parameters: Vec<Parameter>) -> Self {
        ParameterSet {
            xmlns_ssv: super::ssv_ns(),
            xmlns_ssc: super::ssc_ns(),
            version: super::SSP_VERSION.to_string(),
            name: name.to_string(),
            description: None,
            generation_tool: None,
            parameters: Parameters { parameters },
            units: None,
            annotations: None,
        }
    }

    /// Checks `xml` against the SSV's structure ([`super::check`]) and reads it. `file`
    /// names the document in messages.
    pub fn from_xml(xml: &str, file: &str) -> Result<Self, SchemaError> {
        super::check::check(xml, file, super::check::Document::Ssv)?;
        quick_xml::de::from_str(xml).map_err(|e| SchemaError(format!("{file}: {e}")))
    }

    /// The document text (XML declaration, two-space indent).
    pub fn to_xml(&self) -> String {
        crate::write_xml(self)
    }
}

/// `<ssv:Parameters>`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Parameters {
    #[serde(
        rename(serialize = "ssv:Parameter", deserialize = "Parameter"),
        default
    )]
    pub parameters: Vec<Parameter>,
}

/// `<ssv:Parameter name="..">` with exactly one value element (enforced by the check).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Parameter {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(
        rename = "@description",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub description: Option<String>,
    #[serde(
        rename(serialize = "ssv:Real", deserialize = "Real"),
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub real: Option<RealValue>,
    #[serde(
        rename(serialize = "ssv:Integer", deserialize = "Integer"),
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub integer: Option<IntegerValue>,
    #[serde(
        rename(serialize = "ssv:Boolean", deserialize = "Boolean"),
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub boolean: Option<BooleanValue>,
    #[serde(
        rename(serialize = "ssv:String", deserialize = "String"),
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub string: Option<TextValue>,
    #[serde(
        rename(serialize = "ssv:Enumeration", deserialize = "Enumeration"),
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub enumeration: Option<TextValue>,
}

/// `<ssv:Real value=".." unit=".."/>`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct RealValue {
    #[serde(rename = "@value")]
    pub value: XsDouble,
    #[serde(rename = "@unit", skip_serializing_if = "Option::is_none", default)]
    pub unit: Option<String>,
}

/// `<ssv:Integer value=".."/>`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct IntegerValue {
    #[serde(rename = "@value")]
    pub value: i32,
}

/// `<ssv:Boolean value=".."/>`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct BooleanValue {
    #[serde(rename = "@value")]
    pub value: XsBool,
}

/// `<ssv:String value=".."/>`, `<ssv:Enumeration value=".."/>`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct TextValue {
    #[serde(rename = "@value")]
    pub value: String,
}

/// The value of a parameter.
#[derive(Debug, Clone, PartialEq)]
pub enum ParameterValue {
    Real { value: f64, unit: Option<String> },
    Integer(i32),
    Boolean(bool),
    String(String),
    Enumeration(String),
}

impl ParameterValue {
    /// The element name without prefix (`Real`, `Integer`, ...).
    pub fn type_name(&self) -> &'static str {
        match self {
            ParameterValue::Real { .. } => "Real",
            ParameterValue::Integer(_) => "Integer",
            ParameterValue::Boolean(_) => "Boolean",
            ParameterValue::String(_) => "String",
            ParameterValue::Enumeration(_) => "Enumeration",
        }
    }
}

impl Parameter {
    /// `name` with value `value`.
    pub fn new(name: &str, value: ParameterValue) -> Parameter {
        let mut p = Parameter {
            name: name.to_string(),
            ..Parameter::default()
        };
        match value {
            ParameterValue::Real { value, unit } => {
                p.real = Some(RealValue {
                    value: XsDouble(value),
                    unit,
                })
            }
            ParameterValue::Integer(value) => p.integer = Some(IntegerValue { value }),
            ParameterValue::Boolean(b) => p.boolean = Some(BooleanValue { value: XsBool(b) }),
            ParameterValue::String(value) => p.string = Some(TextValue { value }),
            ParameterValue::Enumeration(value) => p.enumeration = Some(TextValue { value }),
        }
        p
    }

    /// The value (`None` only for a parameter without value element, which the check
    /// rejects).
    pub fn value(&self) -> Option<ParameterValue> {
        if let Some(r) = &self.real {
            return Some(ParameterValue::Real {
                value: r.value.0,
                unit: r.unit.clone(),
            });
        }
        if let Some(i) = &self.integer {
            return Some(ParameterValue::Integer(i.value));
        }
        if let Some(b) = &self.boolean {
            return Some(ParameterValue::Boolean(b.value.0));
        }
        if let Some(s) = &self.string {
            return Some(ParameterValue::String(s.value.clone()));
        }
        self.enumeration
            .as_ref()
            .map(|e| ParameterValue::Enumeration(e.value.clone()))
    }
}
