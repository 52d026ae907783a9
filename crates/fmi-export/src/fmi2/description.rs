//! The FMI 2.0 `modelDescription.xml` of a model, built from its declarations into the typed
//! schema ([`rijke_fmi_schema::fmi2`]).
//!
//! The GUID is `{FNV-1a-128 of the description serialized without the guid attribute}`, so
//! it changes whenever anything in the description changes and the binary (which recomputes
//! it at instantiation) always agrees with a description generated from the same source.

use crate::core::hash::token_of;
use crate::core::model::{CoSimModel, ModelInfo};
use crate::core::vars::{Causality, Initial, Layout, Value, VarKind, Variables};
use crate::describe::{self, non_empty};
use rijke_fmi_schema::fmi2 as schema;
use rijke_fmi_schema::{common::List, XsBool, XsDouble};

fn build<M: CoSimModel>(guid: Option<String>) -> schema::ModelDescription {
    let info: &ModelInfo = &M::INFO;
    let layout = Layout::new(M::Vars::declarations());
    let mut variables = Vec::new();
    let mut outputs = Vec::new();
    let mut initial_unknowns = Vec::new();
    for (di, d) in layout.decls.iter().enumerate() {
        let first = layout.first_vr(di);
        let init = d.effective_initial();
        let show_initial = d.initial.is_some() && init.is_some();
        for e in 0..d.len() {
            let vr = first + e;
            let start = d.start.as_ref().map(|s| s.element(e as usize));
            let mut sv = schema::ScalarVariable {
                name: d.element_name(e),
                value_reference: vr,
                description: d.description.map(str::to_string),
                causality: Some(describe::causality(d.causality)),
                variability: Some(describe::variability(d.effective_variability())),
                initial: if show_initial {
                    init.map(describe::initial)
                } else {
                    None
                },
                ..Default::default()
            };
            match d.kind {
                VarKind::Real => {
                    sv.real = Some(schema::RealType {
                        unit: d.unit.map(str::to_string),
                        min: d.min.map(XsDouble),
                        max: d.max.map(XsDouble),
                        start: match start {
                            Some(Value::Real(x)) => Some(XsDouble(x)),
                            _ => None,
                        },
                        ..Default::default()
                    })
                }
                VarKind::Integer => {
                    sv.integer = Some(schema::IntegerType {
                        min: d.min.map(|v| v as i32),
                        max: d.max.map(|v| v as i32),
                        start: match start {
                            Some(Value::Integer(x)) => Some(x),
                            _ => None,
                        },
                        ..Default::default()
                    })
                }
                VarKind::Boolean => {
                    sv.boolean = Some(schema::BooleanType {
                        start: match start {
                            Some(Value::Boolean(x)) => Some(XsBool(x)),
                            _ => None,
                        },
                        ..Default::default()
                    })
                }
                VarKind::String => {
                    sv.string = Some(schema::StringType {
                        start: match start {
                            Some(Value::String(x)) => Some(x),
                            _ => None,
                        },
                        ..Default::default()
                    })
                }
            }
            variables.push(sv);
            let index = vr + 1;
            if d.causality == Causality::Output {
                let dependencies = d.depends_on.map(|deps| {
                    let mut idx: Vec<u32> = Vec::new();
                    for dep in deps {
                        if let Some(pos) = layout.decls.iter().position(|x| x.name == *dep) {
                            let f = layout.first_vr(pos);
                            idx.extend((0..layout.decls[pos].len()).map(|k| f + k + 1));
                        }
                    }
                    idx.sort_unstable();
                    idx.dedup();
                    List(idx)
                });
                outputs.push(schema::Unknown {
                    index,
                    dependencies,
                });
                if matches!(init, Some(Initial::Approx) | Some(Initial::Calculated)) {
                    initial_unknowns.push(schema::Unknown {
                        index,
                        dependencies: None,
                    });
                }
            } else if d.causality == Causality::CalculatedParameter {
                initial_unknowns.push(schema::Unknown {
                    index,
                    dependencies: None,
                });
            }
        }
    }
    schema::ModelDescription {
        fmi_version: "2.0".to_string(),
        model_name: info.model_name.to_string(),
        guid,
        description: non_empty(info.description),
        author: non_empty(info.author),
        version: non_empty(info.version),
        copyright: non_empty(info.copyright),
        license: non_empty(info.license),
        generation_tool: Some(format!("rijke-fmi-export {}", env!("CARGO_PKG_VERSION"))),
        variable_naming_convention: Some("structured".to_string()),
        number_of_event_indicators: Some(0),
        co_simulation: Some(schema::CoSimulation {
            model_identifier: info.model_identifier.to_string(),
            needs_execution_tool: info.needs_execution_tool.then_some(XsBool(true)),
            can_handle_variable_communication_step_size: Some(XsBool(true)),
            can_interpolate_inputs: Some(XsBool(false)),
            max_output_derivative_order: Some(0),
            can_run_asynchronuously: Some(XsBool(false)),
            can_be_instantiated_only_once_per_process: info
                .can_be_instantiated_only_once_per_process
                .then_some(XsBool(true)),
            can_not_use_memory_management_functions: Some(XsBool(true)),
            can_get_and_set_fmu_state: Some(XsBool(true)),
            can_serialize_fmu_state: Some(XsBool(true)),
            provides_directional_derivative: Some(XsBool(false)),
        }),
        unit_definitions: describe::unit_definitions(info),
        log_categories: Some(describe::log_categories(info, super::LOG_CATEGORIES)),
        default_experiment: describe::default_experiment(info),
        model_variables: schema::ModelVariables { variables },
        model_structure: schema::ModelStructure {
            outputs: (!outputs.is_empty()).then_some(schema::Unknowns { unknowns: outputs }),
            derivatives: None,
            initial_unknowns: (!initial_unknowns.is_empty()).then_some(schema::Unknowns {
                unknowns: initial_unknowns,
            }),
        },
    }
}

/// The GUID: `{8-4-4-4-12}` hex of the FNV-1a-128 of the description without guid.
pub fn guid<M: CoSimModel>() -> String {
    token_of(&build::<M>(None).to_xml())
}

/// The complete FMI 2.0 model description of `M`.
///
/// # Panics
/// If the declarations are inconsistent (see [`check_model`](crate::check_model)); this is
/// a programming error of the model crate, reported when the description is generated at
/// build/packaging time.
pub fn model_description<M: CoSimModel>() -> schema::ModelDescription {
    if let Err(errs) = crate::check_model::<M>() {
        panic!(
            "invalid model '{}':\n  {}",
            M::INFO.model_identifier,
            errs.join("\n  ")
        );
    }
    build::<M>(Some(guid::<M>()))
}

/// The complete `modelDescription.xml` (FMI 2.0).
pub fn model_description_xml<M: CoSimModel>() -> String {
    model_description::<M>().to_xml()
}
