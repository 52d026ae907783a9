//! Runs a scenario through the co-simulation master with the two packaged FMUs.

use super::analysis::Trace;
use super::scenario::{Scenario, STEP};
use rijke_master::{CosimConfig, Progress, Simulation, StartValue};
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
    run_with(sc, &[], plant_fmu, controller_fmu, progress)
}

/// [`run`] with further start values applied after the scenario's (per-tube parameters of a
/// study's rig, for instance).
pub fn run_with(
    sc: &Scenario,
    extra: &[StartValue],
    plant_fmu: &Path,
    controller_fmu: &Path,
    progress: Option<&mut dyn FnMut(Progress)>,
) -> Result<Trace, String> {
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
    let mut tr = Trace::default();
    let mut on_row = |t: f64, row: &[f64]| {
        if t >= -1e-12 && t < sc.stop - 0.5 * STEP {
            tr.push(t, row[0], [row[1], row[2], row[3]]);
        }
        Ok(())
    };
    sim.run(&mut on_row, progress).map_err(|e| e.to_string())?;
    Ok(tr)
}
