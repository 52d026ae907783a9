//! The SSP package `AnnularRijkeLoop.ssp`: the closed loop of the FMI 2.0 plant and
//! controller as an SSP 1.0 system (SSP 1.0 covers FMI 1.0 and 2.0 only, and fmpy's
//! `simulate_ssp` loads FMI 2.0 FMUs only). It holds both FMUs under `resources/`, their
//! connections (every input of each FMU from the output of the same name of the other: 18)
//! between connectors typed `ssc:Real` with units, the default experiment (Fig. 13's 0 to
//! 15 s; the step 1/8192 s in a `rijke.Experiment` annotation, as SSP 1.0 has no step size)
//! and the paper's runs as parameter sets (`resources/Fig13.ssv`, `resources/Fig14.ssv`)
//! with their time spans in the same annotation.
//!
//! Both sets are bound to the system, Fig. 14 first: bindings apply in order and the later
//! takes priority, so an SSP tool runs Fig. 13 (the default experiment's run) unless told to
//! apply Fig. 14 (`rijke cosim --parameter-set Fig14`, fmpy's `parameter_set`).

use crate::experiment::scenario::{Scenario, STEP};
use crate::experiment::through_master;
use rijke_fmi_schema::common::XsDouble;
use rijke_fmi_schema::fmi2;
use rijke_fmi_schema::ssp::ssc::{Annotations, ExperimentAnnotation, Unit, Units};
use rijke_fmi_schema::ssp::ssd::{
    Component, Connection, Connections, Connector, ConnectorKind, Connectors, DefaultExperiment,
    Element, Elements, ParameterBinding, ParameterBindings, System, SystemStructureDescription,
};
use rijke_fmi_schema::ssp::ssv::{Parameter, ParameterSet, ParameterValue};
use rijke_fmi_schema::ssp::SSD_FILE;
use rijke_master::{connections_by_name, Causality, ModelDescription, VarRef, VarType};
use std::collections::BTreeSet;
use std::fs::File;
use std::io::{Read, Write};
use std::path::{Path, PathBuf};

/// The package's file name (written next to the FMUs' version folders).
pub const SSP_FILE: &str = "AnnularRijkeLoop.ssp";
/// The system's name.
pub const SYSTEM: &str = "AnnularRijkeLoop";
/// Component names: the model identifiers, as `rijke cosim` names instances of FMU files,
/// so that start values read the same both ways.
pub const PLANT: &str = "AnnularRijke";
pub const CONTROLLER: &str = "ModalLQG";
/// Outputs declared as connectors without a connection, because fmpy's `simulate_ssp`
/// records connectors only: the plant's modal pressures show what each controller does, the
/// controller's measured modal pressures what it sampled.
const OBSERVED: [(&str, &str); 6] = [
    (PLANT, "p_m5c"),
    (PLANT, "p_m5s"),
    (PLANT, "p_m6c"),
    (CONTROLLER, "y_m5c"),
    (CONTROLLER, "y_m5s"),
    (CONTROLLER, "y_m6c"),
];

/// One of the paper's runs as a parameter set.
#[derive(Debug, Clone)]
pub struct Run {
    /// The set's name and file stem (`resources/<name>.ssv`).
    pub name: &'static str,
    pub scenario: Scenario,
}

impl Run {
    /// Its path in the package.
    pub fn source(&self) -> String {
        format!("resources/{}.ssv", self.name)
    }

    /// What it runs, from the scenario itself.
    pub fn description(&self) -> String {
        let sc = &self.scenario;
        let a = sc.plant.a0;
        let on = |t: Option<f64>| t.map_or("never".to_string(), |t| format!("{t} s"));
        format!(
            "{}: plant from {}/{}/{} Pa along cos5/sin5/cos6; controllers on: cos6 at {}, \
             cos5 at {}, sin5 at {}; {} to {} s, step 1/8192 s",
            self.name,
            a[0],
            a[1],
            a[2],
            on(sc.t_on[2]),
            on(sc.t_on[0]),
            on(sc.t_on[1]),
            sc.start,
            sc.stop
        )
    }
}

/// The paper's runs in binding order (the last one is in force by default).
pub fn runs() -> [Run; 2] {
    [
        Run {
            name: "Fig14",
            scenario: Scenario::experiment(),
        },
        Run {
            name: "Fig13",
            scenario: Scenario::simulation(),
        },
    ]
}

/// An FMU file with its description (variables) and unit definitions.
struct Packed {
    bytes: Vec<u8>,
    md: ModelDescription,
    units: Vec<rijke_fmi_schema::Unit>,
}

impl Packed {
    fn read(path: &Path) -> Result<Packed, String> {
        let err = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
        let bytes = std::fs::read(path).map_err(|e| err(&e))?;
        let mut zip = zip::ZipArchive::new(std::io::Cursor::new(&bytes)).map_err(|e| err(&e))?;
        let mut xml = String::new();
        zip.by_name("modelDescription.xml")
            .map_err(|e| err(&e))?
            .read_to_string(&mut xml)
            .map_err(|e| err(&e))?;
        let md = ModelDescription::parse(&xml).map_err(|e| err(&e))?;
        let units = fmi2::ModelDescription::from_xml(&xml)
            .map_err(|e| err(&e))?
            .unit_definitions
            .map(|u| u.units)
            .unwrap_or_default();
        Ok(Packed { bytes, md, units })
    }
}

/// SSP unit definitions of `names`, from the FMUs' own definitions.
fn units(names: &BTreeSet<String>, fmus: &[&Packed]) -> Result<Units, String> {
    let mut out = Vec::new();
    for n in names {
        let def = fmus
            .iter()
            .flat_map(|f| &f.units)
            .find(|u| &u.name == n)
            .ok_or_else(|| format!("unit {n} has no definition in the FMUs"))?;
        out.push(Unit {
            name: n.clone(),
            base_unit: def.base.clone().unwrap_or_default(),
        });
    }
    Ok(Units { units: out })
}

fn experiment(start: f64, stop: f64) -> ExperimentAnnotation {
    ExperimentAnnotation::new(Some(start), Some(stop), Some(STEP))
}

/// The run's start values (those `rijke simulate` gives the FMUs) as a parameter set.
fn parameter_set(run: &Run, fmus: &[(&str, &Packed)]) -> Result<ParameterSet, String> {
    let mut params = Vec::new();
    let mut used = BTreeSet::new();
    for sv in through_master::start_values(&run.scenario) {
        let what = format!("{}: start value {sv}", run.name);
        let r = VarRef::split(&sv.variable).ok_or_else(|| format!("{what}: not A.x"))?;
        let (_, f) = fmus
            .iter()
            .find(|(n, _)| *n == r.instance)
            .ok_or_else(|| format!("{what}: no component {}", r.instance))?;
        let v =
            f.md.variable(&r.name)
                .ok_or_else(|| format!("{what}: no variable {}", r.name))?;
        let bad = || format!("{what}: not a {:?} value", v.var_type);
        let value = match v.var_type {
            VarType::Real => {
                used.extend(v.unit.clone());
                ParameterValue::Real {
                    value: sv.value.parse().map_err(|_| bad())?,
                    unit: v.unit.clone(),
                }
            }
            VarType::Integer => ParameterValue::Integer(sv.value.parse().map_err(|_| bad())?),
            VarType::Boolean => ParameterValue::Boolean(
                rijke_fmi_schema::common::parse_bool(&sv.value).ok_or_else(bad)?,
            ),
            t => return Err(format!("{what}: {t:?} parameters are not written")),
        };
        params.push(Parameter::new(&sv.variable, value));
    }
    let mut set = ParameterSet::new(run.name, params);
    set.description = Some(run.description());
    set.generation_tool = Some(generation_tool());
    let packed: Vec<&Packed> = fmus.iter().map(|(_, f)| *f).collect();
    set.units = Some(units(&used, &packed)?);
    let sc = &run.scenario;
    set.annotations = Some(Annotations::experiment(experiment(sc.start, sc.stop)));
    Ok(set)
}

fn generation_tool() -> String {
    format!("rijke {}", env!("CARGO_PKG_VERSION"))
}

/// The system: both components with the connectors their connections use (and the
/// observed plant outputs), the connections, the bindings of `runs`, units, default
/// experiment.
fn system_description(plant: &Packed, ctrl: &Packed) -> Result<SystemStructureDescription, String> {
    let models = [(PLANT, &plant.md), (CONTROLLER, &ctrl.md)];
    let links = connections_by_name(&models, &[]).map_err(|e| e.to_string())?;
    let inputs = plant.md.inputs().count() + ctrl.md.inputs().count();
    if links.len() != inputs {
        return Err(format!(
            "{} connections by name for {inputs} inputs: every input must be connected",
            links.len()
        ));
    }
    let mut used_units = BTreeSet::new();
    let mut component = |name: &str, md: &ModelDescription| -> Result<Element, String> {
        let linked = |v: &str| {
            links.iter().any(|c| {
                (c.from.instance == name && c.from.name == v)
                    || (c.to.instance == name && c.to.name == v)
            })
        };
        let mut connectors = Vec::new();
        for v in &md.variables {
            if !(linked(&v.name) || OBSERVED.contains(&(name, v.name.as_str()))) {
                continue;
            }
            let kind = match v.causality {
                Causality::Input => ConnectorKind::Input,
                Causality::Output => ConnectorKind::Output,
                c => return Err(format!("{name}.{}: causality {c} as a connector", v.name)),
            };
            if v.var_type != VarType::Real {
                return Err(format!(
                    "{name}.{}: only Real connectors are written",
                    v.name
                ));
            }
            used_units.extend(v.unit.clone());
            connectors.push(Connector::real(&v.name, kind, v.unit.as_deref()));
        }
        Ok(Element::Component(Component {
            name: name.to_string(),
            source: format!("resources/{name}.fmu"),
            implementation: Some("CoSimulation".to_string()),
            description: md.description.clone(),
            connectors: Some(Connectors { connectors }),
            ..Component::default()
        }))
    };
    let elements = vec![
        component(PLANT, &plant.md)?,
        component(CONTROLLER, &ctrl.md)?,
    ];
    let connections = links
        .iter()
        .map(|c| Connection {
            start_element: Some(c.from.instance.clone()),
            start_connector: c.from.name.clone(),
            end_element: Some(c.to.instance.clone()),
            end_connector: c.to.name.clone(),
            ..Connection::default()
        })
        .collect();
    let bindings = runs()
        .iter()
        .map(|r| ParameterBinding {
            source: Some(r.source()),
            description: Some(r.description()),
            ..ParameterBinding::default()
        })
        .collect();
    let system = System {
        name: SYSTEM.to_string(),
        description: Some(
            "The annular Rijke tube's plant (976 states) in closed loop with the modal LQG \
             controllers: 12 microphone pressures to the controller, 6 speaker voltages back"
                .to_string(),
        ),
        parameter_bindings: Some(ParameterBindings { bindings }),
        elements: Some(Elements { elements }),
        connections: Some(Connections { connections }),
        ..System::default()
    };
    let mut ssd = SystemStructureDescription::new(SYSTEM, system);
    ssd.generation_tool = Some(generation_tool());
    ssd.license = Some("MIT".to_string());
    ssd.units = Some(units(&used_units, &[plant, ctrl])?);
    let fig13 = Scenario::simulation();
    ssd.default_experiment = Some(DefaultExperiment {
        start_time: Some(XsDouble(fig13.start)),
        stop_time: Some(XsDouble(fig13.stop)),
        annotations: Some(Annotations::experiment(ExperimentAnnotation::new(
            None,
            None,
            Some(STEP),
        ))),
    });
    Ok(ssd)
}

/// Writes `<out_dir>/AnnularRijkeLoop.ssp` from the FMI 2.0 plant and controller and checks
/// it by opening it with the master's SSP reader.
pub fn write_ssp(out_dir: &Path, fmi2: &[PathBuf; 2]) -> Result<PathBuf, String> {
    let plant = Packed::read(&fmi2[0])?;
    let ctrl = Packed::read(&fmi2[1])?;
    let ssd = system_description(&plant, &ctrl)?;
    let fmus = [(PLANT, &plant), (CONTROLLER, &ctrl)];
    let mut files: Vec<(String, Vec<u8>)> = vec![(SSD_FILE.to_string(), ssd.to_xml().into_bytes())];
    for run in runs() {
        files.push((
            run.source(),
            parameter_set(&run, &fmus)?.to_xml().into_bytes(),
        ));
    }
    let out = out_dir.join(SSP_FILE);
    let err = |e: &dyn std::fmt::Display| format!("cannot write {}: {e}", out.display());
    std::fs::create_dir_all(out_dir).map_err(|e| err(&e))?;
    let mut z = zip::ZipWriter::new(File::create(&out).map_err(|e| err(&e))?);
    let deflated = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .unix_permissions(0o644);
    // The FMUs are zip archives already.
    let stored = deflated.compression_method(zip::CompressionMethod::Stored);
    let mut add = |name: &str, data: &[u8], opts| -> Result<(), String> {
        z.start_file(name, opts).map_err(|e| err(&e))?;
        z.write_all(data).map_err(|e| err(&e))
    };
    add(SSD_FILE, &files[0].1, deflated)?;
    for (name, f) in fmus {
        add(&format!("resources/{name}.fmu"), &f.bytes, stored)?;
    }
    for (name, data) in &files[1..] {
        add(name, data, deflated)?;
    }
    z.finish().map_err(|e| err(&e))?;
    rijke_master::Ssp::open(&out)
        .map_err(|e| format!("the written package does not read back: {e}"))?;
    Ok(out)
}
