//! The paper's scenarios and an in-process runner with exactly the coupling semantics of the
//! two FMUs under a fixed-step master (controller samples at `t_k`, its command applies from
//! `t_k + Ts`), used for fast checks; `rijke simulate` runs the same through the FMUs.

use super::analysis::Trace;
use rijke_model::control::design::Design;
use rijke_model::control::runtime::ModalController;
use rijke_model::plant::{Plant, PlantConfig};

/// Initial amplitudes of the experiment's warm-up (cos 5, sin 5, cos 6; Pa).
pub const EXPERIMENT_A0: [f64; 3] = [50.0, 50.0, 1.0];

/// Controller sample period and communication step (s).
pub const STEP: f64 = 1.0 / 8192.0;

/// A closed-loop run: when each controller switches on (`None`: never), from and to when.
#[derive(Clone, Debug, PartialEq)]
pub struct Scenario {
    pub name: &'static str,
    /// Switch-on times of cos 5, sin 5, cos 6 (s).
    pub t_on: [Option<f64>; 3],
    /// Start of the run (s); negative for a warm-up before the recorded part.
    pub start: f64,
    pub stop: f64,
    pub plant: PlantConfig,
}

impl Scenario {
    /// Sect. 6.1 (Fig. 13): no control at first; cos 6 on at 4.0 s, cos 5 at 9.0 s, sin 5 at
    /// 11.0 s; 0 to 15 s.
    pub fn simulation() -> Self {
        Scenario {
            name: "fig13",
            t_on: [Some(9.0), Some(11.0), Some(4.0)],
            start: 0.0,
            stop: 15.0,
            plant: PlantConfig::default(),
        }
    }

    /// Sect. 6.2 (Figs. 14, 15): the plant starts in its limit cycle (a 10 s warm-up without
    /// control, from -10 s to 0), then cos 5 on at 11.2 s, sin 5 at 21.4 s, cos 6 at 30.8 s;
    /// stop at 35 s. The warm-up starts mostly along m = 5 (cos 6 at 1 Pa), so the run
    /// begins in the spinning m = 5 limit cycle, which then holds cos 6 down until the m = 5
    /// controllers release it: each controller has something to suppress, as in the paper's
    /// Fig. 14 (the model has no coupling that would give the experiment's mixed cycle).
    pub fn experiment() -> Self {
        Scenario {
            name: "fig14",
            t_on: [Some(11.2), Some(21.4), Some(30.8)],
            start: -10.0,
            stop: 35.0,
            plant: PlantConfig {
                a0: EXPERIMENT_A0,
                ..PlantConfig::default()
            },
        }
    }

    /// The earliest switch-on time.
    pub fn first_switch(&self) -> Option<f64> {
        self.t_on.iter().flatten().copied().reduce(f64::min)
    }

    /// Number of communication steps.
    pub fn steps(&self) -> usize {
        ((self.stop - self.start) / STEP).round() as usize
    }
}

/// Runs the scenario in process (library plant and runtime controller); records from t = 0.
pub fn run_in_process(sc: &Scenario, design: &Design) -> Result<Trace, String> {
    let mut plant = Plant::new(sc.plant.clone())?;
    let mut ctl = ModalController::new(design)?;
    for (i, t) in sc.t_on.iter().enumerate() {
        ctl.set(i, t.is_some(), t.unwrap_or(f64::INFINITY));
    }
    let mut v = [0.0; 6];
    let mut tr = Trace::default();
    for k in 0..sc.steps() {
        let t = sc.start + k as f64 * STEP;
        let p = *plant.p_mic();
        if t >= -1e-12 {
            tr.push(t, p[2], plant.modal_pressures());
        }
        let next = ctl.step(t, &p);
        plant.step(&v, STEP)?;
        v = next;
    }
    Ok(tr)
}
