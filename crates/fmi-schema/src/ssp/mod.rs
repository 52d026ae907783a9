//! Typed SSP 1.0 files (System Structure and Parameterization, Modelica Association): the
//! system structure description `SystemStructure.ssd` ([`ssd`]), parameter sets `.ssv`
//! ([`ssv`]) and the common types they share ([`ssc`]). One schema for both directions: the
//! packaging writes these structs, the co-simulation master reads them.
//!
//! Elements are written with the standard's prefixes (`ssd:`, `ssc:`, `ssv:`) and in the
//! order of its XSD sequences, so that a written file validates against the SSP 1.0
//! schemas. Reading first runs [`check`], a structural check after the schemas (allowed
//! children, required and enumerated attributes, namespaces) whose messages name the
//! offending element and its line; the serde types then only map what passed.

pub mod check;
pub mod ssc;
pub mod ssd;
pub mod ssv;

/// Namespace of `SystemStructure.ssd` (`ssd:`).
pub const SSD_NS: &str = "http://ssp-standard.org/SSP1/SystemStructureDescription";
/// Namespace of the common types (`ssc:`).
pub const SSC_NS: &str = "http://ssp-standard.org/SSP1/SystemStructureCommon";
/// Namespace of parameter sets (`ssv:`).
pub const SSV_NS: &str = "http://ssp-standard.org/SSP1/SystemStructureParameterValues";
/// Namespace of parameter mappings (`ssm:`; accepted, not interpreted).
pub const SSM_NS: &str = "http://ssp-standard.org/SSP1/SystemStructureParameterMapping";
/// Namespace of signal dictionaries (`ssb:`; accepted, not interpreted).
pub const SSB_NS: &str = "http://ssp-standard.org/SSP1/SystemStructureSignalDictionary";

/// Version written into every SSP file.
pub const SSP_VERSION: &str = "1.0";

/// The `type` of this project's experiment annotation (SSP 1.0 has no step size, and a
/// parameter set no time span): an `ssc:Annotation` holding one `rijke:Experiment`.
pub const EXPERIMENT_ANNOTATION: &str = "rijke.Experiment";
/// Namespace of the `rijke:Experiment` annotation content (a URN: no domain is claimed).
pub const RIJKE_NS: &str = "urn:rijke:ssp:experiment";

/// The name of the default system structure description at the root of an `.ssp`.
pub const SSD_FILE: &str = "SystemStructure.ssd";

pub(crate) fn ssd_ns() -> String {
    SSD_NS.to_string()
}
pub(crate) fn ssc_ns() -> String {
    SSC_NS.to_string()
}
pub(crate) fn ssv_ns() -> String {
    SSV_NS.to_string()
}
pub(crate) fn rijke_ns() -> String {
    RIJKE_NS.to_string()
}

#[cfg(test)]
mod tests;
