//! The annular duct by modal expansion (Sect. 3.1, Eqs. 1-3): modes
//! `psi = trig(m phi) cos(k_l x)`, rigid upstream wall, pressure release at the outlet.

use super::modal::{Azimuthal, Trig};
use super::params::{Gas, RigParams};
use crate::lti::StateSpace;
use nalgebra::DMatrix;
use std::f64::consts::PI;

/// One acoustic mode of the annulus.
#[derive(Clone, Debug, PartialEq)]
pub struct Mode {
    pub az: Azimuthal,
    pub l: usize,
    /// Axial wavenumber (1/m).
    pub k: f64,
    /// Natural frequency (rad/s) and damping `alpha_ml` (1/s).
    pub omega: f64,
    pub damping: f64,
    /// Norm `int psi^2 dV`.
    pub lambda: f64,
}

impl Mode {
    pub fn shape(&self, x: f64, phi: f64) -> f64 {
        self.az.eval(phi) * (self.k * x).cos()
    }
}

/// All modes kept: m = 0..=m_max (cos, and sin for m > 0), l = 0..n_axial.
pub fn modes(p: &RigParams) -> Vec<Mode> {
    let a = &p.annulus;
    let c = sound_speed(p);
    let la = a.la + a.end_correction;
    let rm = a.mean_radius();
    let mut out = Vec::new();
    for m in 0..=a.m_max {
        let trigs: &[Trig] = if m == 0 {
            &[Trig::Cos]
        } else {
            &[Trig::Cos, Trig::Sin]
        };
        for &trig in trigs {
            for l in 0..a.n_axial {
                let k = (2 * l + 1) as f64 * PI / (2.0 * la);
                let omega = c * (k * k + (m as f64 / rm).powi(2)).sqrt();
                let lambda = a.area() * a.la / 2.0 * if m == 0 { 1.0 } else { 0.5 };
                out.push(Mode {
                    az: Azimuthal { m, trig },
                    l,
                    k,
                    omega,
                    damping: a.alpha * omega,
                    lambda,
                });
            }
        }
    }
    out
}

/// Sound speed of the annulus gas.
pub fn sound_speed(p: &RigParams) -> f64 {
    Gas::sound_speed(&p.gas, p.annulus.temperature)
}

/// A port of the annulus: a weighted set of points `(angle, weight)` at axial position `x`,
/// through an opening of area `area`. A tube exit is one point with weight 1; a modal
/// combination of tubes (the symmetry blocks) is a weighted set.
#[derive(Clone, Debug)]
pub struct Port {
    pub name: String,
    pub x: f64,
    pub area: f64,
    pub points: Vec<(f64, f64)>,
}

impl Port {
    pub fn coupling(&self, mode: &Mode) -> f64 {
        self.points
            .iter()
            .map(|&(phi, w)| w * mode.shape(self.x, phi))
            .sum()
    }
}

/// State space of the given modes: two states per mode,
/// `x' = [[0, w], [-w, -alpha]] x + [0; sum_k A_k psi_k u_k / Lambda]`, `pt_j = c psi_j x_2`.
/// Inputs: velocities at `inputs`; outputs: `pt` at `outputs`.
pub fn annulus_ss(p: &RigParams, modes: &[Mode], inputs: &[Port], outputs: &[Port]) -> StateSpace {
    let c = sound_speed(p);
    let n = 2 * modes.len();
    let mut a = DMatrix::zeros(n, n);
    let mut b = DMatrix::zeros(n, inputs.len());
    let mut cm = DMatrix::zeros(outputs.len(), n);
    for (i, mode) in modes.iter().enumerate() {
        let (r1, r2) = (2 * i, 2 * i + 1);
        a[(r1, r2)] = mode.omega;
        a[(r2, r1)] = -mode.omega;
        a[(r2, r2)] = -mode.damping;
        for (j, port) in inputs.iter().enumerate() {
            b[(r2, j)] = port.area * port.coupling(mode) / mode.lambda;
        }
        for (j, port) in outputs.iter().enumerate() {
            cm[(j, r2)] = c * port.coupling(mode);
        }
    }
    StateSpace::new(
        a,
        b,
        cm,
        DMatrix::zeros(outputs.len(), inputs.len()),
        inputs.iter().map(|q| q.name.clone()).collect(),
        outputs.iter().map(|q| q.name.clone()).collect(),
    )
}
