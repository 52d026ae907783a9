//! Runs a scenario through the co-simulation master with the two packaged FMUs.

use super::analysis::Trace;
use super::scenario::{Scenario, STEP};
use rijke_fmu_models::plant::EIG_SLOTS;
use rijke_master::{CosimConfig, Progress, Simulation, StartValue, Value};
use rijke_model::plant::modes::ModeNear;
use std::path::Path;

/// Instance names of the plant and controller FMUs (their model identifiers).
pub const PLANT: &str = "AnnularRijke";
pub const CONTROLLER: &str = "ModalLQG";
const MODES: [&str; 3] = ["m5c", "m5s", "m6c"];

/// `var = value` as a start value.
pub fn start(var: &str, value: impl ToString) -> StartValue {
    StartValue {
        variable: var.to_string(),
        value: value.to_string(),
    }
}

/// Start values that make the FMUs run `sc`.
pub fn start_values(sc: &Scenario) -> Vec<StartValue> {
    let p = &sc.plant;
    let mut v = vec![
        start(&format!("{PLANT}.noise_seed"), p.noise_seed),
        start(&format!("{PLANT}.noise_rms"), p.noise_rms),
        start(&format!("{PLANT}.substeps"), p.substeps),
        start(&format!("{PLANT}.u_sat"), p.u_sat),
    ];
    for (m, a) in MODES.iter().zip(p.a0) {
        v.push(start(&format!("{PLANT}.a0_{m}"), a));
    }
    for (m, t) in MODES.iter().zip(sc.t_on) {
        v.push(start(&format!("{CONTROLLER}.enable_{m}"), t.is_some()));
        v.push(start(&format!("{CONTROLLER}.t_on_{m}"), t.unwrap_or(0.0)));
    }
    v
}

/// Runs `sc` with the plant and controller FMUs (connected by equal names), recording
/// `p_mic[3]` and the plant's modal pressures from t = 0 on.
pub fn run(
    sc: &Scenario,
    plant_fmu: &Path,
    controller_fmu: &Path,
    progress: Option<&mut dyn FnMut(Progress)>,
) -> Result<Trace, String> {
    run_with(sc, &[], plant_fmu, controller_fmu, progress).map(|(tr, _)| tr)
}

/// [`run`] with further start values applied after the scenario's (per-tube parameters of a
/// study's rig, for instance); also returns the plant's eigenvalues near the unstable modes,
/// read from its calculated parameters after initialization.
pub fn run_with(
    sc: &Scenario,
    extra: &[StartValue],
    plant_fmu: &Path,
    controller_fmu: &Path,
    progress: Option<&mut dyn FnMut(Progress)>,
) -> Result<(Trace, Vec<ModeNear>), String> {
    let mut cfg = CosimConfig::new(sc.stop, STEP);
    cfg.start_time = sc.start;
    cfg.start_values = start_values(sc);
    cfg.start_values.extend_from_slice(extra);
    cfg.record = Some(
        ["p_mic[3]", "p_m5c", "p_m5s", "p_m6c"]
            .iter()
            .map(|v| format!("{PLANT}.{v}"))
            .collect(),
    );
    let mut sim =
        Simulation::from_files(&[plant_fmu, controller_fmu], cfg).map_err(|e| e.to_string())?;
    sim.initialize().map_err(|e| e.to_string())?;
    let modes = plant_modes(&mut sim)?;
    let mut tr = Trace::default();
    let mut on_row = |t: f64, row: &[f64]| {
        if t >= -1e-12 && t < sc.stop - 0.5 * STEP {
            tr.push(t, row[0], [row[1], row[2], row[3]]);
        }
        Ok(())
    };
    sim.run(&mut on_row, progress).map_err(|e| e.to_string())?;
    Ok((tr, modes))
}

/// The plant's eigenvalues near the unstable modes from its `eig_*` calculated parameters
/// (after initialization).
pub fn plant_modes(sim: &mut Simulation) -> Result<Vec<ModeNear>, String> {
    let plant = sim
        .instance_mut(PLANT)
        .ok_or_else(|| format!("no instance {PLANT}"))?;
    // An FMU packaged before the eigenvalues were calculated parameters lacks them.
    if plant.variable("eig_count").is_err() {
        return Err(
            "the plant FMU has no variable eig_count: it was packaged by an older \
                    rijke; package it again (`rijke package`)"
                .into(),
        );
    }
    let mut get = |name: String| plant.get(&name).map_err(|e| e.to_string());
    let count = match get("eig_count".into())? {
        Value::Integer(n) => n.max(0) as usize,
        v => return Err(format!("{PLANT}.eig_count is {v:?}, not an Integer")),
    };
    let labels = match get("eig_labels".into())? {
        Value::String(s) => s,
        v => return Err(format!("{PLANT}.eig_labels is {v:?}, not a String")),
    };
    let labels: Vec<&str> = labels.split(',').filter(|l| !l.is_empty()).collect();
    if labels.len() != count {
        return Err(format!(
            "{PLANT}: eig_count = {count} but eig_labels has {} labels",
            labels.len()
        ));
    }
    let mut modes = Vec::new();
    for (k, label) in labels.into_iter().enumerate().take(EIG_SLOTS) {
        let mut real = |var: &str| match get(format!("{var}[{}]", k + 1))? {
            Value::Real(x) => Ok(x),
            v => Err(format!("{PLANT}.{var}[{}] is {v:?}, not a Real", k + 1)),
        };
        modes.push(ModeNear {
            label: label.to_string(),
            freq_hz: real("eig_freq")?,
            growth_rate: real("eig_growth_rate")?,
            fraction: [
                real("eig_fraction_m5c")?,
                real("eig_fraction_m5s")?,
                real("eig_fraction_m6c")?,
            ],
        });
    }
    Ok(modes)
}
