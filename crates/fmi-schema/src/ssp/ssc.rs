//! Types of the SSP 1.0 common namespace (`ssc:`, `SystemStructureCommon.xsd`) used by both
//! the SSD and the SSV files: units, connector types, annotations. Container elements
//! (`ssd:Units` / `ssv:Units`, `ssd:Annotations` / `ssv:Annotations`) get their prefixed
//! name from the field that holds them.

use crate::common::{BaseUnit, XsDouble};
use serde::{Deserialize, Serialize};

/// `<ssd:Units>` / `<ssv:Units>`: unit definitions referenced by `unit` attributes.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Units {
    #[serde(rename(serialize = "ssc:Unit", deserialize = "Unit"), default)]
    pub units: Vec<Unit>,
}

impl Units {
    /// The definition of `name`.
    pub fn get(&self, name: &str) -> Option<&Unit> {
        self.units.iter().find(|u| u.name == name)
    }
}

/// `<ssc:Unit name=".."><ssc:BaseUnit .../></ssc:Unit>` (the BaseUnit is required).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Unit {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename(serialize = "ssc:BaseUnit", deserialize = "BaseUnit"))]
    pub base_unit: BaseUnit,
}

/// `<ssc:Real unit=".."/>`, the type of a Real connector.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct RealType {
    #[serde(rename = "@unit", skip_serializing_if = "Option::is_none", default)]
    pub unit: Option<String>,
}

/// A type element without attributes (`<ssc:Integer/>`, `<ssc:Boolean/>`, ...).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct Empty {}

/// `<ssc:Enumeration name=".."/>`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct EnumerationType {
    #[serde(rename = "@name")]
    pub name: String,
}

/// `<ssd:Annotations>` / `<ssv:Annotations>`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Annotations {
    #[serde(
        rename(serialize = "ssc:Annotation", deserialize = "Annotation"),
        default
    )]
    pub annotations: Vec<Annotation>,
}

impl Annotations {
    /// Annotations holding just this project's experiment annotation.
    pub fn experiment(e: ExperimentAnnotation) -> Annotations {
        Annotations {
            annotations: vec![Annotation {
                kind: super::EXPERIMENT_ANNOTATION.to_string(),
                experiment: Some(e),
            }],
        }
    }

    /// The content of the first annotation of type [`super::EXPERIMENT_ANNOTATION`].
    pub fn find_experiment(&self) -> Option<&ExperimentAnnotation> {
        self.annotations
            .iter()
            .filter(|a| a.kind == super::EXPERIMENT_ANNOTATION)
            .find_map(|a| a.experiment.as_ref())
    }
}

/// `<ssc:Annotation type="..">`: tool-specific content. Only the content of this project's
/// annotation type is mapped; that of other types is skipped.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Annotation {
    #[serde(rename = "@type")]
    pub kind: String,
    #[serde(
        rename(serialize = "rijke:Experiment", deserialize = "Experiment"),
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub experiment: Option<ExperimentAnnotation>,
}

/// `<rijke:Experiment startTime=".." stopTime=".." stepSize=".."/>`: the time span and the
/// communication step of a run, which SSP 1.0 cannot state otherwise (its
/// `ssd:DefaultExperiment` has no step size; a parameter set no time span).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ExperimentAnnotation {
    /// The namespace declaration (written; not read: the check resolves namespaces).
    #[serde(
        rename = "@xmlns:rijke",
        skip_deserializing,
        default = "super::rijke_ns"
    )]
    pub xmlns: String,
    #[serde(
        rename = "@startTime",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub start_time: Option<XsDouble>,
    #[serde(rename = "@stopTime", skip_serializing_if = "Option::is_none", default)]
    pub stop_time: Option<XsDouble>,
    #[serde(rename = "@stepSize", skip_serializing_if = "Option::is_none", default)]
    pub step_size: Option<XsDouble>,
}

impl ExperimentAnnotation {
    pub fn new(start: Option<f64>, stop: Option<f64>, step: Option<f64>) -> Self {
        ExperimentAnnotation {
            xmlns: super::rijke_ns(),
            start_time: start.map(XsDouble),
            stop_time: stop.map(XsDouble),
            step_size: step.map(XsDouble),
        }
    }
}
