//! Azimuthal modal bases of the microphones and speakers (paper Eqs. 13-16, spec section 5).

use super::params::{RigParams, N_SPEAKERS, N_TUBES};
use nalgebra::DVector;
use serde::{Deserialize, Serialize};
use std::fmt;

/// Cosine or sine azimuthal dependence.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize, PartialOrd, Ord)]
pub enum Trig {
    Cos,
    Sin,
}

impl Trig {
    pub fn eval(self, x: f64) -> f64 {
        match self {
            Trig::Cos => x.cos(),
            Trig::Sin => x.sin(),
        }
    }
}

/// An azimuthal pattern `cos(m phi)` or `sin(m phi)`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize, PartialOrd, Ord)]
pub struct Azimuthal {
    pub m: usize,
    pub trig: Trig,
}

impl Azimuthal {
    pub const fn cos(m: usize) -> Self {
        Azimuthal { m, trig: Trig::Cos }
    }
    pub const fn sin(m: usize) -> Self {
        Azimuthal { m, trig: Trig::Sin }
    }
    pub fn eval(&self, phi: f64) -> f64 {
        self.trig.eval(self.m as f64 * phi)
    }
    /// Short label: `5c`, `5s`, `6c`.
    pub fn label(&self) -> String {
        format!(
            "{}{}",
            self.m,
            if self.trig == Trig::Cos { "c" } else { "s" }
        )
    }
}

impl fmt::Display for Azimuthal {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        let t = if self.trig == Trig::Cos { "cos" } else { "sin" };
        write!(f, "{t} m={}", self.m)
    }
}

/// The modes the paper controls.
pub const CONTROLLED: [Azimuthal; 3] = [Azimuthal::cos(5), Azimuthal::sin(5), Azimuthal::cos(6)];

/// The twelve orthonormal microphone (tube) patterns: cos 0, cos/sin 1..5, cos 6.
pub fn tube_patterns() -> Vec<Azimuthal> {
    let mut v = vec![Azimuthal::cos(0)];
    for m in 1..6 {
        v.push(Azimuthal::cos(m));
        v.push(Azimuthal::sin(m));
    }
    v.push(Azimuthal::cos(6));
    v
}

/// Microphone base vector `e_mic = [trig(m theta_k)] / l_m` (orthonormal over 12 tubes).
pub fn mic_basis(az: Azimuthal) -> DVector<f64> {
    normalised(DVector::from_fn(N_TUBES, |k, _| {
        az.eval(RigParams::tube_angle(k))
    }))
}

/// Speaker base vector `e_act = [trig(m phi_j)] / l_m` (orthonormal over 6 speakers).
pub fn act_basis(az: Azimuthal) -> DVector<f64> {
    normalised(DVector::from_fn(N_SPEAKERS, |j, _| {
        az.eval(RigParams::speaker_angle(j))
    }))
}

/// Divides by `l_m`: the norm, which is `sqrt(N)` or `sqrt(N/2)` (spec section 5); a pattern
/// that vanishes on every point (sin 6 on the tubes) stays zero.
fn normalised(v: DVector<f64>) -> DVector<f64> {
    let n = v.len() as f64;
    let norm2 = v.norm_squared();
    if norm2 < 1e-20 {
        return v * 0.0;
    }
    let l = if (norm2 - n).abs() < 1e-9 {
        n.sqrt()
    } else {
        (n / 2.0).sqrt()
    };
    v / l
}
