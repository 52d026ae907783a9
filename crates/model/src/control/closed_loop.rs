//! The complete 976-state plant closed with the modal controllers (continuous and sampled):
//! modal decomposition of the 12 microphones (Eq. 15), one controller per mode, modal
//! recombination on the 6 speakers (Eq. 16) divided by the speaker-gain scaling.

use super::discrete::EstimatorForm;
use crate::lti::c2d::{c2d_zoh, DiscreteSs};
use crate::lti::StateSpace;
use crate::rig::modal::{act_basis, mic_basis, Azimuthal};
use crate::rig::network::{self, Network};
use crate::rig::symmetry::STRUCTURAL_ZERO_TOL;
use nalgebra::DMatrix;
use num_complex::Complex64;
use serde::Serialize;

/// The plant from the six speaker voltages to the twelve microphone pressures.
pub fn speaker_to_mics(net: &Network) -> Result<StateSpace, String> {
    let ins: Vec<String> = (1..=6).map(|j| network::v_act(&j.to_string())).collect();
    let outs: Vec<String> = (1..=12).map(|k| network::p_mic(&k.to_string())).collect();
    let ins: Vec<&str> = ins.iter().map(|s| s.as_str()).collect();
    let outs: Vec<&str> = outs.iter().map(|s| s.as_str()).collect();
    let sys = net.ss.select(&ins, &outs)?;
    if sys.d.amax() != 0.0 {
        return Err("speaker-to-microphone model has a direct feedthrough".into());
    }
    Ok(sys)
}

/// The ZOH-sampled plant (speaker voltages held over each sample).
pub fn sampled_plant(net: &Network, h: f64) -> Result<DiscreteSs, String> {
    Ok(c2d_zoh(&speaker_to_mics(net)?, h))
}

/// The run-time scalings between the plant and the controllers.
#[derive(Clone, Copy, Debug)]
pub struct Scales {
    /// Volts = modal actuation / actuation.
    pub actuation: f64,
    /// Controller input = modal pressure (Pa) / measurement.
    pub measurement: f64,
}

impl Scales {
    pub fn of(d: &super::design::Design) -> Self {
        Scales {
            actuation: d.actuation_scale,
            measurement: d.measurement_scale,
        }
    }
}

/// `[A, B; C, D]` of one controller in the loop, with its mode.
struct Block {
    az: Azimuthal,
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    c: DMatrix<f64>,
    d: f64,
}

fn assemble(
    ap: &DMatrix<f64>,
    bp: &DMatrix<f64>,
    cp: &DMatrix<f64>,
    blocks: &[Block],
    scale: Scales,
) -> DMatrix<f64> {
    let np = ap.nrows();
    let nc: usize = blocks.iter().map(|b| b.a.nrows()).sum();
    let mut a = DMatrix::zeros(np + nc, np + nc);
    a.view_mut((0, 0), (np, np)).copy_from(ap);
    let mut off = np;
    for blk in blocks {
        let n = blk.a.nrows();
        // y_m = e_mic^T Cp x ; v = e_act u_m / scale
        let ym = mic_basis(blk.az).transpose() * cp / scale.measurement; // 1 x np
        let bv = bp * act_basis(blk.az) / scale.actuation; // np x 1
        let mut top = a.view_mut((0, 0), (np, np));
        top += &bv * &ym * blk.d;
        a.view_mut((0, off), (np, n)).copy_from(&(&bv * &blk.c));
        a.view_mut((off, 0), (n, np)).copy_from(&(&blk.b * &ym));
        a.view_mut((off, off), (n, n)).copy_from(&blk.a);
        off += n;
    }
    a
}

/// Continuous closed loop: the complete plant (built with the run-time speaker gain) and
/// the continuous controllers `(mode, controller y -> u)`. Controllers not listed are off.
pub fn continuous(
    plant: &StateSpace,
    controllers: &[(Azimuthal, &StateSpace)],
    scale: Scales,
) -> DMatrix<f64> {
    let blocks: Vec<Block> = controllers
        .iter()
        .map(|(az, c)| Block {
            az: *az,
            a: c.a.clone(),
            b: c.b.clone(),
            c: c.c.clone(),
            d: c.d[(0, 0)],
        })
        .collect();
    assemble(&plant.a, &plant.b, &plant.c, &blocks, scale)
}

/// Sampled closed loop: the ZOH plant and the sampled controllers `(mode, controller,
/// active)`. An inactive controller keeps its estimator running on the measured modal
/// pressure with zero applied input and contributes nothing to the speakers.
pub fn discrete(
    plant: &DiscreteSs,
    controllers: &[(Azimuthal, &EstimatorForm, bool)],
    scale: Scales,
) -> DMatrix<f64> {
    let blocks: Vec<Block> = controllers
        .iter()
        .map(|(az, f, active)| {
            if *active {
                let (a, b, c, d) = f.closed_form();
                Block {
                    az: *az,
                    a,
                    b,
                    c,
                    d,
                }
            } else {
                Block {
                    az: *az,
                    a: f.ad_matrix(),
                    b: DMatrix::from_column_slice(f.n, 1, &f.by),
                    c: DMatrix::zeros(1, f.n),
                    d: 0.0,
                }
            }
        })
        .collect();
    assemble(&plant.a, &plant.b, &plant.c, &blocks, scale)
}

/// Stability summary of a closed-loop spectrum, structural zeros excluded.
#[derive(Clone, Debug, Serialize)]
pub struct Summary {
    pub n: usize,
    pub structural_zeros: usize,
    /// Largest real part (continuous, 1/s) or `ln |z| / h` (discrete), zeros excluded.
    pub max_growth_rate: f64,
    /// The least damped eigenvalues as `s` (1/s; discrete ones mapped by `ln(z)/h`), at
    /// most 8, with `Im s >= 0`, least stable first.
    pub least_damped: Vec<Complex64>,
}

/// A discrete eigenvalue `z` is a structural zero if `|z - 1| < 1e-6` (`s = ln z / h` with
/// `|s| < ~1e-3` at 8192 Hz, matching the continuous threshold).
pub const DISCRETE_ZERO_TOL: f64 = 1e-6;

/// Summarises eigenvalues; `h = None` for continuous ones.
pub fn summarise(ev: &[Complex64], h: Option<f64>) -> Summary {
    let is_zero = |z: &Complex64| match h {
        None => z.norm() < STRUCTURAL_ZERO_TOL,
        Some(_) => (z - 1.0).norm() < DISCRETE_ZERO_TOL,
    };
    let to_s = |z: &Complex64| match h {
        None => *z,
        Some(h) => z.ln() / h,
    };
    let mut s: Vec<Complex64> = ev.iter().filter(|z| !is_zero(z)).map(to_s).collect();
    let max_growth_rate = s.iter().map(|z| z.re).fold(f64::NEG_INFINITY, f64::max);
    s.retain(|z| z.im >= 0.0);
    s.sort_by(|a, b| b.re.partial_cmp(&a.re).unwrap_or(std::cmp::Ordering::Equal));
    s.truncate(8);
    Summary {
        n: ev.len(),
        structural_zeros: ev.iter().filter(|z| is_zero(z)).count(),
        max_growth_rate,
        least_damped: s,
    }
}
