//! The FMI 3.0 `modelDescription.xml` of a model, built from the same declarations as the
//! FMI 2.0 one into the typed schema ([`rijke_fmi_schema::fmi3`]).
//!
//! The instantiation token is `{FNV-1a-128 of the description serialized without it}`, the
//! same scheme as the FMI 2.0 GUID.

use super::TIME_VR;
use crate::core::hash::token_of;
use crate::core::model::{CoSimModel, ModelInfo};
use crate::core::vars::{Causality, Initial, Layout, Start, VarDecl, VarKind, Variables};
use crate::describe::{self, non_empty};
use rijke_fmi_schema::common::List;
use rijke_fmi_schema::fmi3 as schema;
use rijke_fmi_schema::{XsBool, XsDouble};

/// Start values of every element (a single declared value is repeated).
fn starts<T: Clone>(v: &[T], n: u32) -> Vec<T> {
    if v.len() == 1 {
        vec![v[0].clone(); n as usize]
    } else {
        v.to_vec()
    }
}

fn variable(d: &VarDecl, vr: u32) -> schema::Variable {
    let dimensions = match d.array {
        Some(n) => vec![schema::Dimension {
            start: Some(n as u64),
            value_reference: None,
        }],
        None => Vec::new(),
    };
    let init = d.effective_initial();
    let initial = if d.initial.is_some() {
        init.map(describe::initial)
    } else {
        None
    };
    let causality = Some(describe::causality(d.causality));
    let variability = Some(describe::variability(d.effective_variability()));
    let name = d.name.to_string();
    let description = d.description.map(str::to_string);
    let n = d.len();
    match d.kind {
        VarKind::Real => schema::Variable::Float64(schema::Float {
            name,
            value_reference: vr,
            description,
            causality,
            variability,
            initial,
            unit: d.unit.map(str::to_string),
            min: d.min.map(XsDouble),
            max: d.max.map(XsDouble),
            start: match &d.start {
                Some(Start::Real(v)) => Some(List(starts(v, n))),
                _ => None,
            },
            dimensions,
            ..Default::default()
        }),
        VarKind::Integer => schema::Variable::Int32(schema::Int {
            name,
            value_reference: vr,
            description,
            causality,
            variability,
            initial,
            min: d.min.map(|v| v as i64),
            max: d.max.map(|v| v as i64),
            start: match &d.start {
                Some(Start::Integer(v)) => {
                    Some(List(starts(v, n).into_iter().map(i64::from).collect()))
                }
                _ => None,
            },
            dimensions,
            ..Default::default()
        }),
        VarKind::Boolean => schema::Variable::Boolean(schema::Boolean {
            name,
            value_reference: vr,
            description,
            causality,
            variability,
            initial,
            start: match &d.start {
                Some(Start::Boolean(v)) => Some(List(starts(v, n))),
                _ => None,
            },
            dimensions,
            ..Default::default()
        }),
        VarKind::String => schema::Variable::String(schema::Text {
            name,
            value_reference: vr,
            description,
            causality,
            variability,
            initial,
            dimensions,
            start: match &d.start {
                Some(Start::String(v)) => starts(v, n)
                    .into_iter()
                    .map(|value| schema::TextStart { value })
                    .collect(),
                _ => Vec::new(),
            },
        }),
    }
}

fn build<M: CoSimModel>(token: Option<String>) -> schema::ModelDescription {
    let info: &ModelInfo = &M::INFO;
    let layout = Layout::new(M::Vars::declarations());
    let mut variables = vec![schema::Variable::Float64(schema::Float {
        name: "time".to_string(),
        value_reference: TIME_VR,
        description: Some("Simulation time".to_string()),
        causality: Some(rijke_fmi_schema::Causality::Independent),
        variability: Some(rijke_fmi_schema::Variability::Continuous),
        unit: info
            .units
            .iter()
            .any(|u| u.name == "s")
            .then(|| "s".to_string()),
        ..Default::default()
    })];
    let mut outputs = Vec::new();
    let mut initial_unknowns = Vec::new();
    let vr_of = |name: &str| layout.decls.iter().position(|x| x.name == name);
    for (k, d) in layout.decls.iter().enumerate() {
        let vr = k as u32 + 1;
        variables.push(variable(d, vr));
        let init = d.effective_initial();
        if d.causality == Causality::Output {
            let dependencies = d.depends_on.map(|deps| {
                let mut v: Vec<u32> = deps
                    .iter()
                    .filter_map(|dep| vr_of(dep).map(|p| p as u32 + 1))
                    .collect();
                v.sort_unstable();
                v.dedup();
                List(v)
            });
            outputs.push(schema::Unknown {
                value_reference: vr,
                dependencies,
            });
            if matches!(init, Some(Initial::Approx) | Some(Initial::Calculated)) {
                initial_unknowns.push(schema::Unknown {
                    value_reference: vr,
                    dependencies: None,
                });
            }
        } else if d.causality == Causality::CalculatedParameter {
            initial_unknowns.push(schema::Unknown {
                value_reference: vr,
                dependencies: None,
            });
        }
    }
    schema::ModelDescription {
        fmi_version: "3.0".to_string(),
        model_name: info.model_name.to_string(),
        instantiation_token: token,
        description: non_empty(info.description),
        author: non_empty(info.author),
        version: non_empty(info.version),
        copyright: non_empty(info.copyright),
        license: non_empty(info.license),
        generation_tool: Some(format!("rijke-fmi-export {}", env!("CARGO_PKG_VERSION"))),
        variable_naming_convention: Some("structured".to_string()),
        co_simulation: Some(schema::CoSimulation {
            model_identifier: info.model_identifier.to_string(),
            needs_execution_tool: info.needs_execution_tool.then_some(XsBool(true)),
            can_be_instantiated_only_once_per_process: info
                .can_be_instantiated_only_once_per_process
                .then_some(XsBool(true)),
            can_get_and_set_fmu_state: Some(XsBool(true)),
            can_serialize_fmu_state: Some(XsBool(true)),
            has_event_mode: Some(XsBool(false)),
            can_handle_variable_communication_step_size: Some(XsBool(true)),
            ..Default::default()
        }),
        unit_definitions: describe::unit_definitions(info),
        log_categories: Some(describe::log_categories(info, super::LOG_CATEGORIES)),
        default_experiment: describe::default_experiment(info),
        model_variables: schema::ModelVariables { variables },
        model_structure: schema::ModelStructure {
            outputs,
            initial_unknowns,
            ..Default::default()
        },
    }
}

/// The instantiation token: `{8-4-4-4-12}` hex of the FNV-1a-128 of the description
/// without it.
pub fn instantiation_token<M: CoSimModel>() -> String {
    token_of(&build::<M>(None).to_xml())
}

/// The complete FMI 3.0 model description of `M`.
///
/// # Panics
/// If the declarations are inconsistent (see [`check_model`](crate::check_model)).
pub fn model_description<M: CoSimModel>() -> schema::ModelDescription {
    if let Err(errs) = crate::check_model::<M>() {
        panic!(
            "invalid model '{}':\n  {}",
            M::INFO.model_identifier,
            errs.join("\n  ")
        );
    }
    build::<M>(Some(instantiation_token::<M>()))
}

/// The complete `modelDescription.xml` (FMI 3.0).
pub fn model_description_xml<M: CoSimModel>() -> String {
    model_description::<M>().to_xml()
}
