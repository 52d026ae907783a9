//! `SystemStructure.ssd` (`SystemStructureDescription.xsd`, SSP 1.0): the system, its
//! components (FMUs) with their connectors, parameter bindings and connections, units and
//! the default experiment. Fields are declared in the order of the XSD sequences.

use super::ssc::{Annotations, Empty, EnumerationType, RealType, Units};
use super::ssv::ParameterSet;
use crate::common::{XsBool, XsDouble};
use crate::SchemaError;
use serde::{Deserialize, Serialize};

/// `<ssd:SystemStructureDescription version="1.0" name="..">`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename = "ssd:SystemStructureDescription")]
pub struct SystemStructureDescription {
    #[serde(rename = "@xmlns:ssd", skip_deserializing, default = "super::ssd_ns")]
    pub xmlns_ssd: String,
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
    #[serde(rename = "@author", skip_serializing_if = "Option::is_none", default)]
    pub author: Option<String>,
    #[serde(rename = "@license", skip_serializing_if = "Option::is_none", default)]
    pub license: Option<String>,
    #[serde(
        rename = "@generationTool",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub generation_tool: Option<String>,
    #[serde(rename(serialize = "ssd:System", deserialize = "System"))]
    pub system: System,
    #[serde(
        rename(serialize = "ssd:Units", deserialize = "Units"),
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub units: Option<Units>,
    #[serde(
        rename(serialize = "ssd:DefaultExperiment", deserialize = "DefaultExperiment"),
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub default_experiment: Option<DefaultExperiment>,
}

impl SystemStructureDescription {
    /// An SSD of version [`super::SSP_VERSION`] with the standard's namespaces.
    pub fn new(name: &str, system: System) -> Self {
        SystemStructureDescription {
            xmlns_ssd: super::ssd_ns(),
            xmlns_ssc: super::ssc_ns(),
            version: super::SSP_VERSION.to_string(),
            name: name.to_string(),
            description: None,
            author: None,
            license: None,
            generation_tool: None,
            system,
            units: None,
            default_experiment: None,
        }
    }

    /// Checks `xml` against the SSD's structure ([`super::check`]) and reads it. `file`
    /// names the document in messages.
    pub fn from_xml(xml: &str, file: &str) -> Result<Self, SchemaError> {
        super::check::check(xml, file, super::check::Document::Ssd)?;
        quick_xml::de::from_str(xml).map_err(|e| SchemaError(format!("{file}: {e}")))
    }

    /// The document text (XML declaration, two-space indent).
    pub fn to_xml(&self) -> String {
        crate::write_xml(self)
    }
}

/// `<ssd:System name="..">` (TElement, then TSystem's sequence).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct System {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(
        rename = "@description",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub description: Option<String>,
    #[serde(
        rename(serialize = "ssd:Connectors", deserialize = "Connectors"),
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub connectors: Option<Connectors>,
    #[serde(
        rename(serialize = "ssd:ParameterBindings", deserialize = "ParameterBindings"),
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub parameter_bindings: Option<ParameterBindings>,
    #[serde(
        rename(serialize = "ssd:Elements", deserialize = "Elements"),
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub elements: Option<Elements>,
    #[serde(
        rename(serialize = "ssd:Connections", deserialize = "Connections"),
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub connections: Option<Connections>,
}

/// `<ssd:Elements>`: components and subsystems in document order.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Elements {
    #[serde(rename = "$value", default)]
    pub elements: Vec<Element>,
}

/// A child of `<ssd:Elements>`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Element {
    #[serde(rename(serialize = "ssd:Component", deserialize = "Component"))]
    Component(Component),
    #[serde(rename(serialize = "ssd:System", deserialize = "System"))]
    System(System),
    #[serde(rename(
        serialize = "ssd:SignalDictionaryReference",
        deserialize = "SignalDictionaryReference"
    ))]
    SignalDictionaryReference(SignalDictionaryReference),
}

impl Element {
    /// The element's `name`.
    pub fn name(&self) -> &str {
        match self {
            Element::Component(c) => &c.name,
            Element::System(s) => &s.name,
            Element::SignalDictionaryReference(r) => &r.name,
        }
    }
}

/// `<ssd:Component name=".." source="resources/X.fmu">`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Component {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(
        rename = "@description",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub description: Option<String>,
    /// MIME type; absent: `application/x-fmu-sharedlibrary` (an FMU).
    #[serde(rename = "@type", skip_serializing_if = "Option::is_none", default)]
    pub mime_type: Option<String>,
    #[serde(rename = "@source")]
    pub source: String,
    /// `any` (default), `ModelExchange` or `CoSimulation`.
    #[serde(
        rename = "@implementation",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub implementation: Option<String>,
    #[serde(
        rename(serialize = "ssd:Connectors", deserialize = "Connectors"),
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub connectors: Option<Connectors>,
    #[serde(
        rename(serialize = "ssd:ParameterBindings", deserialize = "ParameterBindings"),
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub parameter_bindings: Option<ParameterBindings>,
}

/// The MIME type of an FMU component (the default of `Component@type`).
pub const FMU_MIME_TYPE: &str = "application/x-fmu-sharedlibrary";

/// `<ssd:SignalDictionaryReference name=".." dictionary="..">` (read to be rejected by
/// name: the master does not resolve signal dictionaries).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct SignalDictionaryReference {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@dictionary")]
    pub dictionary: String,
}

/// `<ssd:Connectors>`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Connectors {
    #[serde(
        rename(serialize = "ssd:Connector", deserialize = "Connector"),
        default
    )]
    pub connectors: Vec<Connector>,
}

/// `kind` of a connector.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum ConnectorKind {
    #[serde(rename = "input")]
    Input,
    #[serde(rename = "output")]
    Output,
    #[serde(rename = "parameter")]
    Parameter,
    #[serde(rename = "calculatedParameter")]
    CalculatedParameter,
    #[serde(rename = "inout")]
    Inout,
}

impl ConnectorKind {
    /// The attribute text.
    pub fn xml(self) -> &'static str {
        match self {
            ConnectorKind::Input => "input",
            ConnectorKind::Output => "output",
            ConnectorKind::Parameter => "parameter",
            ConnectorKind::CalculatedParameter => "calculatedParameter",
            ConnectorKind::Inout => "inout",
        }
    }
}

/// `<ssd:Connector name=".." kind="..">` with an optional type element (`ssc:Real unit=".."`,
/// `ssc:Integer`, ...; at most one, enforced by the check).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Connector {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@kind")]
    pub kind: ConnectorKind,
    #[serde(
        rename = "@description",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub description: Option<String>,
    #[serde(
        rename(serialize = "ssc:Real", deserialize = "Real"),
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub real: Option<RealType>,
    #[serde(
        rename(serialize = "ssc:Integer", deserialize = "Integer"),
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub integer: Option<Empty>,
    #[serde(
        rename(serialize = "ssc:Boolean", deserialize = "Boolean"),
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub boolean: Option<Empty>,
    #[serde(
        rename(serialize = "ssc:String", deserialize = "String"),
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub string: Option<Empty>,
    #[serde(
        rename(serialize = "ssc:Enumeration", deserialize = "Enumeration"),
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub enumeration: Option<EnumerationType>,
    #[serde(
        rename(serialize = "ssc:Binary", deserialize = "Binary"),
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub binary: Option<Empty>,
}

impl Connector {
    /// A connector of type `ssc:Real` with an optional unit.
    pub fn real(name: &str, kind: ConnectorKind, unit: Option<&str>) -> Connector {
        Connector {
            name: name.to_string(),
            kind,
            description: None,
            real: Some(RealType {
                unit: unit.map(str::to_string),
            }),
            integer: None,
            boolean: None,
            string: None,
            enumeration: None,
            binary: None,
        }
    }

    /// The declared type (`Real`, `Integer`, `Boolean`, `String`, `Enumeration`,
    /// `Binary`), `None` when left to the component.
    pub fn type_name(&self) -> Option<&'static str> {
        [
            (self.real.is_some(), "Real"),
            (self.integer.is_some(), "Integer"),
            (self.boolean.is_some(), "Boolean"),
            (self.string.is_some(), "String"),
            (self.enumeration.is_some(), "Enumeration"),
            (self.binary.is_some(), "Binary"),
        ]
        .into_iter()
        .find_map(|(set, n)| set.then_some(n))
    }

    /// The unit of a Real connector.
    pub fn unit(&self) -> Option<&str> {
        self.real.as_ref().and_then(|r| r.unit.as_deref())
    }
}

/// `<ssd:ParameterBindings>`: applied in order, later ones taking priority.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct ParameterBindings {
    #[serde(
        rename(serialize = "ssd:ParameterBinding", deserialize = "ParameterBinding"),
        default
    )]
    pub bindings: Vec<ParameterBinding>,
}

/// `<ssd:ParameterBinding source="resources/X.ssv">` or with inline values.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct ParameterBinding {
    #[serde(
        rename = "@description",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub description: Option<String>,
    /// MIME type; absent: `application/x-ssp-parameter-set`.
    #[serde(rename = "@type", skip_serializing_if = "Option::is_none", default)]
    pub mime_type: Option<String>,
    #[serde(rename = "@source", skip_serializing_if = "Option::is_none", default)]
    pub source: Option<String>,
    /// `SSD` (default) or `component`.
    #[serde(
        rename = "@sourceBase",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub source_base: Option<String>,
    /// Prepended to every parameter name of the source.
    #[serde(rename = "@prefix", skip_serializing_if = "Option::is_none", default)]
    pub prefix: Option<String>,
    #[serde(
        rename(serialize = "ssd:ParameterValues", deserialize = "ParameterValues"),
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub parameter_values: Option<ParameterValues>,
}

/// The MIME type of an SSV parameter set (the default of `ParameterBinding@type`).
pub const SSV_MIME_TYPE: &str = "application/x-ssp-parameter-set";

/// `<ssd:ParameterValues>`: an inline `<ssv:ParameterSet>`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct ParameterValues {
    #[serde(
        rename(serialize = "ssv:ParameterSet", deserialize = "ParameterSet"),
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub parameter_set: Option<ParameterSet>,
}

/// `<ssd:Connections>`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Connections {
    #[serde(
        rename(serialize = "ssd:Connection", deserialize = "Connection"),
        default
    )]
    pub connections: Vec<Connection>,
}

/// `<ssd:Connection startElement=".." startConnector=".." endElement=".." endConnector="..">`
/// (an absent element: a connector of the enclosing system).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Connection {
    #[serde(
        rename = "@description",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub description: Option<String>,
    #[serde(
        rename = "@startElement",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub start_element: Option<String>,
    #[serde(rename = "@startConnector")]
    pub start_connector: String,
    #[serde(
        rename = "@endElement",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub end_element: Option<String>,
    #[serde(rename = "@endConnector")]
    pub end_connector: String,
    #[serde(
        rename = "@suppressUnitConversion",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub suppress_unit_conversion: Option<XsBool>,
    #[serde(
        rename(
            serialize = "ssc:LinearTransformation",
            deserialize = "LinearTransformation"
        ),
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub linear_transformation: Option<LinearTransformation>,
}

impl Connection {
    /// `Element.connector -> Element.connector` (the system's own connectors without the
    /// element part).
    pub fn label(&self) -> String {
        let end = |e: &Option<String>, c: &str| match e {
            Some(e) => format!("{e}.{c}"),
            None => c.to_string(),
        };
        format!(
            "{} -> {}",
            end(&self.start_element, &self.start_connector),
            end(&self.end_element, &self.end_connector)
        )
    }
}

/// `<ssc:LinearTransformation factor=".." offset=".."/>` on a connection.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct LinearTransformation {
    #[serde(rename = "@factor", skip_serializing_if = "Option::is_none", default)]
    pub factor: Option<XsDouble>,
    #[serde(rename = "@offset", skip_serializing_if = "Option::is_none", default)]
    pub offset: Option<XsDouble>,
}

/// `<ssd:DefaultExperiment startTime=".." stopTime="..">`, with this project's experiment
/// annotation for the step size.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct DefaultExperiment {
    #[serde(
        rename = "@startTime",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub start_time: Option<XsDouble>,
    #[serde(rename = "@stopTime", skip_serializing_if = "Option::is_none", default)]
    pub stop_time: Option<XsDouble>,
    #[serde(
        rename(serialize = "ssd:Annotations", deserialize = "Annotations"),
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub annotations: Option<Annotations>,
}
