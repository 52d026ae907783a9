//! Settings of the time-domain plant (spec section 7) with their defaults.

use crate::rig::RigParams;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// How the linear network is propagated over a step (both exact for held inputs).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Propagation {
    /// Per decoupled unit in modal coordinates (`super::fast`). On an asymmetric rig the
    /// coupled tube patterns form larger units; a rig whose units do not decouple from the
    /// speaker states uses `Reference`.
    #[default]
    Fast,
    /// Dense matrix exponentials of the decoupled components (`super::exact`).
    Reference,
}

/// Everything the nonlinear time-domain plant depends on.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct PlantConfig {
    pub rig: RigParams,
    /// Saturation of each grid's heat-release input `u_us` (m/s).
    pub u_sat: f64,
    /// RMS of the white noise added to each grid's downstream velocity (m/s).
    pub noise_rms: f64,
    /// Seed of the noise generator (deterministic).
    pub noise_seed: u64,
    /// Hold time of each noise sample (s): band-limited white noise, a new independent
    /// Gaussian value per tube every `noise_dt`.
    pub noise_dt: f64,
    /// Initial modal amplitudes (Pa) along the unstable eigenvectors of cos 5, sin 5, cos 6.
    pub a0: [f64; 3],
    /// Their phases (rad): `x0 = Re sum a_k e^{i phi_k} w_k`; sin 5 a quarter period behind
    /// cos 5 makes the m = 5 pair spin.
    pub phase0: [f64; 3],
    /// Internal steps per `noise_dt`: the dead-zone excess is held over one internal step.
    pub substeps: usize,
    /// The propagation scheme (absent in older configurations: `Fast`).
    #[serde(default)]
    pub propagation: Propagation,
}

impl Default for PlantConfig {
    fn default() -> Self {
        PlantConfig {
            rig: RigParams::hot(),
            u_sat: 0.25,
            noise_rms: 1e-5,
            noise_seed: 1,
            noise_dt: 1.0 / 8192.0,
            a0: [50.0, 50.0, 100.0],
            phase0: [0.0, -PI / 2.0, 0.0],
            substeps: 1,
            propagation: Propagation::default(),
        }
    }
}

impl PlantConfig {
    /// Checks every setting; the message names the offending one and its valid range.
    pub fn validate(&self) -> Result<(), String> {
        self.rig.validate()?;
        if !(self.u_sat.is_finite() && self.u_sat > 0.0) {
            return Err(format!(
                "u_sat = {} is invalid: must be finite and > 0",
                self.u_sat
            ));
        }
        if !(self.noise_rms.is_finite() && self.noise_rms >= 0.0) {
            return Err(format!(
                "noise_rms = {} is invalid: must be finite and >= 0",
                self.noise_rms
            ));
        }
        if !(self.noise_dt.is_finite() && self.noise_dt > 0.0) {
            return Err(format!(
                "noise_dt = {} is invalid: must be finite and > 0",
                self.noise_dt
            ));
        }
        for (name, a) in ["a0_m5c", "a0_m5s", "a0_m6c"].iter().zip(self.a0) {
            if !a.is_finite() {
                return Err(format!("{name} = {a} is invalid: must be finite"));
            }
        }
        if self.phase0.iter().any(|p| !p.is_finite()) {
            return Err("initial phases must be finite".into());
        }
        if self.substeps == 0 || self.substeps > 1024 {
            return Err(format!("substeps = {} must be in 1..=1024", self.substeps));
        }
        Ok(())
    }

    /// The internal step length (s).
    pub fn internal_dt(&self) -> f64 {
        self.noise_dt / self.substeps as f64
    }
}
