//! `modelDescription.xml` generation (serde + quick-xml), FMI 2.0 Co-Simulation.
//!
//! Elements and attributes are emitted in the order of `fmi2ModelDescription.xsd`. The GUID
//! is `{FNV-1a-128 of the description serialized without the guid attribute}`, so it changes
//! whenever anything in the description changes and the binary (which recomputes it at
//! instantiation) always agrees with a description generated from the same source.

use crate::model::{CoSimModel, ModelInfo, UnitDef, LAYER_LOG_CATEGORIES};
use crate::state::fnv1a128;
use crate::vars::{Causality, Initial, Layout, Start, VarKind, Variables};
use serde::Serialize;

fn is_false(b: &bool) -> bool {
    !*b
}
fn is_zero(v: &i32) -> bool {
    *v == 0
}

/// xs:double text: shortest round-trip representation.
fn num(v: f64) -> String {
    format!("{v:?}")
}

#[derive(Serialize)]
#[serde(rename = "fmiModelDescription")]
struct ModelDescription {
    #[serde(rename = "@fmiVersion")]
    fmi_version: &'static str,
    #[serde(rename = "@modelName")]
    model_name: String,
    #[serde(rename = "@guid", skip_serializing_if = "Option::is_none")]
    guid: Option<String>,
    #[serde(rename = "@description", skip_serializing_if = "Option::is_none")]
    description: Option<String>,
    #[serde(rename = "@author", skip_serializing_if = "Option::is_none")]
    author: Option<String>,
    #[serde(rename = "@version", skip_serializing_if = "Option::is_none")]
    version: Option<String>,
    #[serde(rename = "@copyright", skip_serializing_if = "Option::is_none")]
    copyright: Option<String>,
    #[serde(rename = "@license", skip_serializing_if = "Option::is_none")]
    license: Option<String>,
    #[serde(rename = "@generationTool")]
    generation_tool: String,
    #[serde(rename = "@variableNamingConvention")]
    variable_naming_convention: &'static str,
    #[serde(rename = "@numberOfEventIndicators")]
    number_of_event_indicators: u32,
    #[serde(rename = "CoSimulation")]
    co_simulation: CoSimulation,
    #[serde(rename = "UnitDefinitions", skip_serializing_if = "Option::is_none")]
    unit_definitions: Option<UnitDefinitions>,
    #[serde(rename = "LogCategories")]
    log_categories: LogCategories,
    #[serde(rename = "DefaultExperiment", skip_serializing_if = "Option::is_none")]
    default_experiment: Option<DefaultExperimentXml>,
    #[serde(rename = "ModelVariables")]
    model_variables: ModelVariables,
    #[serde(rename = "ModelStructure")]
    model_structure: ModelStructure,
}

#[derive(Serialize)]
struct CoSimulation {
    #[serde(rename = "@modelIdentifier")]
    model_identifier: String,
    #[serde(rename = "@needsExecutionTool", skip_serializing_if = "is_false")]
    needs_execution_tool: bool,
    #[serde(rename = "@canHandleVariableCommunicationStepSize")]
    can_handle_variable_communication_step_size: bool,
    #[serde(rename = "@canInterpolateInputs")]
    can_interpolate_inputs: bool,
    #[serde(rename = "@maxOutputDerivativeOrder")]
    max_output_derivative_order: u32,
    #[serde(rename = "@canRunAsynchronuously")]
    can_run_asynchronuously: bool,
    #[serde(
        rename = "@canBeInstantiatedOnlyOncePerProcess",
        skip_serializing_if = "is_false"
    )]
    can_be_instantiated_only_once_per_process: bool,
    #[serde(rename = "@canNotUseMemoryManagementFunctions")]
    can_not_use_memory_management_functions: bool,
    #[serde(rename = "@canGetAndSetFMUstate")]
    can_get_and_set_fmu_state: bool,
    #[serde(rename = "@canSerializeFMUstate")]
    can_serialize_fmu_state: bool,
    #[serde(rename = "@providesDirectionalDerivative")]
    provides_directional_derivative: bool,
}

#[derive(Serialize)]
struct UnitDefinitions {
    #[serde(rename = "Unit")]
    units: Vec<UnitXml>,
}

#[derive(Serialize)]
struct UnitXml {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "BaseUnit")]
    base: BaseUnitXml,
}

#[derive(Serialize)]
struct BaseUnitXml {
    #[serde(rename = "@kg", skip_serializing_if = "is_zero")]
    kg: i32,
    #[serde(rename = "@m", skip_serializing_if = "is_zero")]
    m: i32,
    #[serde(rename = "@s", skip_serializing_if = "is_zero")]
    s: i32,
    #[serde(rename = "@A", skip_serializing_if = "is_zero")]
    a: i32,
    #[serde(rename = "@K", skip_serializing_if = "is_zero")]
    k: i32,
    #[serde(rename = "@mol", skip_serializing_if = "is_zero")]
    mol: i32,
    #[serde(rename = "@cd", skip_serializing_if = "is_zero")]
    cd: i32,
    #[serde(rename = "@rad", skip_serializing_if = "is_zero")]
    rad: i32,
    #[serde(rename = "@factor", skip_serializing_if = "Option::is_none")]
    factor: Option<String>,
    #[serde(rename = "@offset", skip_serializing_if = "Option::is_none")]
    offset: Option<String>,
}

#[derive(Serialize)]
struct LogCategories {
    #[serde(rename = "Category")]
    categories: Vec<CategoryXml>,
}

#[derive(Serialize)]
struct CategoryXml {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "@description")]
    description: String,
}

#[derive(Serialize)]
struct DefaultExperimentXml {
    #[serde(rename = "@startTime", skip_serializing_if = "Option::is_none")]
    start_time: Option<String>,
    #[serde(rename = "@stopTime", skip_serializing_if = "Option::is_none")]
    stop_time: Option<String>,
    #[serde(rename = "@tolerance", skip_serializing_if = "Option::is_none")]
    tolerance: Option<String>,
    #[serde(rename = "@stepSize", skip_serializing_if = "Option::is_none")]
    step_size: Option<String>,
}

#[derive(Serialize)]
struct ModelVariables {
    #[serde(rename = "ScalarVariable")]
    variables: Vec<ScalarVariable>,
}

#[derive(Serialize)]
struct ScalarVariable {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "@valueReference")]
    value_reference: u32,
    #[serde(rename = "@description", skip_serializing_if = "Option::is_none")]
    description: Option<String>,
    #[serde(rename = "@causality")]
    causality: &'static str,
    #[serde(rename = "@variability")]
    variability: &'static str,
    #[serde(rename = "@initial", skip_serializing_if = "Option::is_none")]
    initial: Option<&'static str>,
    #[serde(rename = "Real", skip_serializing_if = "Option::is_none")]
    real: Option<TypeAttrs>,
    #[serde(rename = "Integer", skip_serializing_if = "Option::is_none")]
    integer: Option<TypeAttrs>,
    #[serde(rename = "Boolean", skip_serializing_if = "Option::is_none")]
    boolean: Option<TypeAttrs>,
    #[serde(rename = "String", skip_serializing_if = "Option::is_none")]
    string: Option<TypeAttrs>,
}

/// Attributes of the type element (`unit` only on Real, `min`/`max` on Real/Integer).
#[derive(Serialize, Default)]
struct TypeAttrs {
    #[serde(rename = "@unit", skip_serializing_if = "Option::is_none")]
    unit: Option<String>,
    #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
    min: Option<String>,
    #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
    max: Option<String>,
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    start: Option<String>,
}

#[derive(Serialize)]
struct ModelStructure {
    #[serde(rename = "Outputs", skip_serializing_if = "Option::is_none")]
    outputs: Option<Unknowns>,
    #[serde(rename = "InitialUnknowns", skip_serializing_if = "Option::is_none")]
    initial_unknowns: Option<Unknowns>,
}

#[derive(Serialize)]
struct Unknowns {
    #[serde(rename = "Unknown")]
    unknowns: Vec<Unknown>,
}

#[derive(Serialize)]
struct Unknown {
    #[serde(rename = "@index")]
    index: u32,
    #[serde(rename = "@dependencies", skip_serializing_if = "Option::is_none")]
    dependencies: Option<String>,
}

fn non_empty(s: &str) -> Option<String> {
    (!s.is_empty()).then(|| s.to_string())
}

fn unit_xml(u: &UnitDef) -> UnitXml {
    let b = &u.base;
    UnitXml {
        name: u.name.to_string(),
        base: BaseUnitXml {
            kg: b.kg,
            m: b.m,
            s: b.s,
            a: b.a,
            k: b.k,
            mol: b.mol,
            cd: b.cd,
            rad: b.rad,
            factor: (b.factor != 1.0).then(|| num(b.factor)),
            offset: (b.offset != 0.0).then(|| num(b.offset)),
        },
    }
}

fn start_text(s: &Start, i: usize) -> String {
    match s.element(i) {
        crate::Value::Real(x) => num(x),
        crate::Value::Integer(x) => x.to_string(),
        crate::Value::Boolean(x) => x.to_string(),
        crate::Value::String(x) => x,
    }
}

/// Consistency checks of the declarations together with the model info (units declared,
/// log categories unique, identifier usable as a file name). Returns every problem.
pub fn check_model<M: CoSimModel>() -> Result<(), Vec<String>> {
    let layout = Layout::new(M::Vars::declarations());
    let mut errs = layout.check().err().unwrap_or_default();
    let info: &ModelInfo = &M::INFO;
    let id = info.model_identifier;
    if id.is_empty() || !id.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
        errs.push(format!(
            "modelIdentifier '{id}' must be non-empty and use only [A-Za-z0-9_]"
        ));
    }
    for d in &layout.decls {
        if let Some(u) = d.unit {
            if !info.units.iter().any(|x| x.name == u) {
                errs.push(format!(
                    "variable '{}': unit '{u}' is not in ModelInfo::units",
                    d.name
                ));
            }
        }
    }
    let mut cats: Vec<&str> = LAYER_LOG_CATEGORIES.iter().map(|c| c.0).collect();
    for (c, _) in info.log_categories {
        if cats.contains(c) {
            errs.push(format!("log category '{c}' declared twice"));
        }
        cats.push(c);
    }
    if errs.is_empty() {
        Ok(())
    } else {
        Err(errs)
    }
}

fn build<M: CoSimModel>(guid: Option<String>) -> ModelDescription {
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
            let mut attrs = TypeAttrs {
                unit: d.unit.map(str::to_string),
                start: d.start.as_ref().map(|s| start_text(s, e as usize)),
                ..TypeAttrs::default()
            };
            let fmt_bound = |v: f64| {
                if d.kind == VarKind::Integer {
                    (v as i64).to_string()
                } else {
                    num(v)
                }
            };
            attrs.min = d.min.map(fmt_bound);
            attrs.max = d.max.map(fmt_bound);
            let mut sv = ScalarVariable {
                name: d.element_name(e),
                value_reference: vr,
                description: d.description.map(str::to_string),
                causality: d.causality.xml(),
                variability: d.effective_variability().xml(),
                initial: if show_initial {
                    init.map(Initial::xml)
                } else {
                    None
                },
                real: None,
                integer: None,
                boolean: None,
                string: None,
            };
            match d.kind {
                VarKind::Real => sv.real = Some(attrs),
                VarKind::Integer => sv.integer = Some(attrs),
                VarKind::Boolean => sv.boolean = Some(attrs),
                VarKind::String => sv.string = Some(attrs),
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
                    idx.iter().map(u32::to_string).collect::<Vec<_>>().join(" ")
                });
                outputs.push(Unknown {
                    index,
                    dependencies,
                });
                if matches!(init, Some(Initial::Approx) | Some(Initial::Calculated)) {
                    initial_unknowns.push(Unknown {
                        index,
                        dependencies: None,
                    });
                }
            } else if d.causality == Causality::CalculatedParameter {
                initial_unknowns.push(Unknown {
                    index,
                    dependencies: None,
                });
            }
        }
    }
    let mut cats: Vec<CategoryXml> = LAYER_LOG_CATEGORIES
        .iter()
        .chain(info.log_categories.iter())
        .map(|(n, d)| CategoryXml {
            name: n.to_string(),
            description: d.to_string(),
        })
        .collect();
    cats.dedup_by(|a, b| a.name == b.name);
    ModelDescription {
        fmi_version: "2.0",
        model_name: info.model_name.to_string(),
        guid,
        description: non_empty(info.description),
        author: non_empty(info.author),
        version: non_empty(info.version),
        copyright: non_empty(info.copyright),
        license: non_empty(info.license),
        generation_tool: format!("rijke-fmi2 {}", env!("CARGO_PKG_VERSION")),
        variable_naming_convention: "structured",
        number_of_event_indicators: 0,
        co_simulation: CoSimulation {
            model_identifier: info.model_identifier.to_string(),
            needs_execution_tool: info.needs_execution_tool,
            can_handle_variable_communication_step_size: true,
            can_interpolate_inputs: false,
            max_output_derivative_order: 0,
            can_run_asynchronuously: false,
            can_be_instantiated_only_once_per_process: info
                .can_be_instantiated_only_once_per_process,
            can_not_use_memory_management_functions: true,
            can_get_and_set_fmu_state: true,
            can_serialize_fmu_state: true,
            provides_directional_derivative: false,
        },
        unit_definitions: (!info.units.is_empty()).then(|| UnitDefinitions {
            units: info.units.iter().map(unit_xml).collect(),
        }),
        log_categories: LogCategories { categories: cats },
        default_experiment: info.default_experiment.map(|x| DefaultExperimentXml {
            start_time: x.start_time.map(num),
            stop_time: x.stop_time.map(num),
            tolerance: x.tolerance.map(num),
            step_size: x.step_size.map(num),
        }),
        model_variables: ModelVariables { variables },
        model_structure: ModelStructure {
            outputs: (!outputs.is_empty()).then_some(Unknowns { unknowns: outputs }),
            initial_unknowns: (!initial_unknowns.is_empty()).then_some(Unknowns {
                unknowns: initial_unknowns,
            }),
        },
    }
}

fn to_xml(md: &ModelDescription) -> String {
    let mut out = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let mut ser = quick_xml::se::Serializer::new(&mut out);
    ser.indent(' ', 2);
    md.serialize(ser)
        .expect("model description serialization cannot fail for these types");
    out.push('\n');
    out
}

/// The GUID: `{8-4-4-4-12}` hex of the FNV-1a-128 of the description without guid.
pub fn guid<M: CoSimModel>() -> String {
    let h = fnv1a128(to_xml(&build::<M>(None)).as_bytes());
    let x = format!("{h:032x}");
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &x[0..8],
        &x[8..12],
        &x[12..16],
        &x[16..20],
        &x[20..32]
    )
}

/// The complete `modelDescription.xml`.
///
/// # Panics
/// If the declarations are inconsistent (see [`check_model`]); this is a programming error
/// of the model crate, reported when the description is generated at build/packaging time.
pub fn model_description_xml<M: CoSimModel>() -> String {
    if let Err(errs) = check_model::<M>() {
        panic!(
            "invalid model '{}':\n  {}",
            M::INFO.model_identifier,
            errs.join("\n  ")
        );
    }
    to_xml(&build::<M>(Some(guid::<M>())))
}
