//! Typed `modelDescription.xml` for FMI 2.0 ([`fmi2`]) and FMI 3.0 ([`fmi3`]), one schema for
//! both directions: the FMU export builds these structs and writes them, the co-simulation
//! master reads them. Elements and attributes are declared in the order of the standard's
//! XSD, so a written description validates and is byte-for-byte reproducible (the FMI 2.0
//! GUID and the FMI 3.0 instantiation token are hashes of it).
//!
//! [`common`] holds what both versions share (causality, variability, units, log categories,
//! default experiment, the xs:double/xs:boolean attribute types). [`ssp`] has the SSP 1.0
//! system structure (`.ssd`) and parameter set (`.ssv`) files.

pub mod common;
pub mod fmi2;
pub mod fmi3;
pub mod ssp;

pub use common::{
    BaseUnit, Category, Causality, DefaultExperiment, Initial, LogCategories, Unit,
    UnitDefinitions, Variability, XsBool, XsDouble,
};

/// The FMI version of an FMU.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum FmiVersion {
    V2,
    V3,
}

impl FmiVersion {
    /// `"2.0"` / `"3.0"`.
    pub fn as_str(self) -> &'static str {
        match self {
            FmiVersion::V2 => "2.0",
            FmiVersion::V3 => "3.0",
        }
    }
}

/// An error reading a model description (malformed XML, a wrong type, a rule broken).
#[derive(Debug, Clone, PartialEq)]
pub struct SchemaError(pub String);

impl std::fmt::Display for SchemaError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for SchemaError {}

/// The `fmiVersion` attribute of a description, without parsing the rest (to pick the
/// schema).
pub fn fmi_version(xml: &str) -> Result<String, SchemaError> {
    #[derive(serde::Deserialize)]
    struct Root {
        #[serde(rename = "@fmiVersion")]
        fmi_version: String,
    }
    let r: Root = quick_xml::de::from_str(xml)
        .map_err(|e| SchemaError(format!("not an FMI model description: {e}")))?;
    Ok(r.fmi_version)
}

/// Serializes `root` with a two-space indent after the XML declaration, ending in a newline.
pub(crate) fn write_xml<T: serde::Serialize>(root: &T) -> String {
    let mut out = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let mut ser = quick_xml::se::Serializer::new(&mut out);
    ser.indent(' ', 2);
    root.serialize(ser)
        .expect("model description serialization cannot fail for these types");
    out.push('\n');
    out
}
