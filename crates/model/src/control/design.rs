//! The complete design pipeline (model -> three sampled controllers) and its serialisable
//! result, the `Design` the runtime and the `rijke design` command use.

use super::discrete::{EstimatorForm, Method};
use super::modal::{minimal_model, staircase_order, symmetry_model};
use super::synth::{synthesise_with, ContinuousDesign, Weights};
use crate::lti::freq::eval;
use crate::lti::StateSpace;
use crate::rig::modal::{act_basis, mic_basis, Azimuthal, CONTROLLED};
use crate::rig::network;
use crate::rig::params::RigParams;
use nalgebra::DMatrix;
use num_complex::Complex64;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Controller sample rate (paper Sect. 2).
pub const SAMPLE_RATE_HZ: f64 = 8192.0;
/// Speaker gain of the plant at run time (m/(s V)); synthesis uses 1, so the modal
/// actuation is divided by this to give volts.
pub const ACTUATION_SCALE: f64 = 400.0;
/// Speaker gain used for synthesis (paper Sect. 4: all variables of similar size).
pub const DESIGN_SPEAKER_GAIN: f64 = 1.0;
/// Chosen discretisation (see the crate README / `rijke design` output for the comparison).
pub const METHOD: Method = Method::Tustin;

/// Everything a design can be asked for; the defaults are the paper's.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct DesignOptions {
    pub weights: Weights,
    /// Controller sample rate (Hz).
    pub sample_rate_hz: f64,
    pub method: Method,
}

impl Default for DesignOptions {
    fn default() -> Self {
        DesignOptions {
            weights: Weights::default(),
            sample_rate_hz: SAMPLE_RATE_HZ,
            method: METHOD,
        }
    }
}

/// Lowest sample rate accepted (Hz): above twice the highest controlled frequency.
pub const MIN_SAMPLE_RATE_HZ: f64 = 1200.0;

impl DesignOptions {
    /// The message names the bad value and its valid range.
    pub fn validate(&self) -> Result<(), String> {
        self.weights.validate()?;
        let f = self.sample_rate_hz;
        if !(f.is_finite() && (MIN_SAMPLE_RATE_HZ..=1e6).contains(&f)) {
            return Err(format!(
                "sample rate {f} Hz: must lie in [{MIN_SAMPLE_RATE_HZ}, 1e6] Hz (above twice the 560 Hz of the controlled modes)"
            ));
        }
        Ok(())
    }
}

/// State orders along the pipeline.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Orders {
    /// The projection of the complete model (Eq. 17).
    pub projection: usize,
    /// The symmetry block with its modal speaker (projection path: the truncated model).
    pub symmetry_block: usize,
    /// Structural zero removed.
    pub minimal: usize,
    /// Staircase `minreal` on the symmetry block (cross-check; must equal `minimal`); 0 on
    /// the projection path (not computed: the staircase is O(n^4)).
    pub staircase_minreal: usize,
    pub reduced: usize,
    pub n_unstable: usize,
    /// Asymmetric rigs (projection path): acoustic modes kept and dropped by the modal
    /// truncation (`control::projection`); absent for the symmetry-block path.
    #[serde(default)]
    pub truncation: Option<(usize, usize)>,
}

/// One controlled mode.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ModeDesign {
    pub pattern: Azimuthal,
    /// `5c`, `5s`, `6c`.
    pub label: String,
    /// Microphone base vector (12).
    pub e_mic: Vec<f64>,
    /// Speaker base vector (6).
    pub e_act: Vec<f64>,
    pub orders: Orders,
    /// The continuous design on the reduced model (shared by cos and sin m = 5).
    pub continuous: ContinuousDesign,
    /// The sampled controller (runtime form).
    pub controller: EstimatorForm,
}

/// Everything the runtime needs, plus the provenance of the design.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Design {
    pub sample_rate_hz: f64,
    /// Runtime divides the modal actuation by this (volts = e_act v_m / scale).
    pub actuation_scale: f64,
    /// Runtime divides the modal pressure (Pa) by this before it enters a controller: the
    /// controllers were designed for `p / (rho c)_us` (see `modal::symmetry_model`).
    pub measurement_scale: f64,
    pub method: Method,
    /// Reduced order and weights (absent in files of older versions: the paper's).
    #[serde(default)]
    pub weights: Weights,
    /// The rig the design was made for.
    pub params: RigParams,
    /// FNV-1a 64 (hex) of the f64 bytes of A, B, C, D of the complete model at the runtime
    /// speaker gain: identifies the plant the controllers were designed for.
    pub plant_hash: String,
    /// Largest relative difference between the cos and sin m = 5 modal frequency responses
    /// (they share one controller; symmetry makes them equal up to round-off).
    pub sin_cos_mismatch: f64,
    /// Asymmetric rigs: largest relative difference over 100..1000 Hz between a truncated
    /// modal model and the complete projection it comes from (0 for the symmetry blocks).
    #[serde(default)]
    pub truncation_error: f64,
    pub modes: Vec<ModeDesign>,
}

/// FNV-1a 64 (the `fnv` crate) over the little-endian bytes of the matrices (column-major).
pub fn fnv1a64(mats: &[&DMatrix<f64>]) -> String {
    use std::hash::Hasher;
    let mut h = fnv::FnvHasher::default();
    for m in mats {
        for x in m.iter() {
            h.write(&x.to_le_bytes());
        }
    }
    format!("{:016x}", h.finish())
}

/// Hash of the complete model of `p` at the runtime speaker gain.
pub fn plant_hash(p: &RigParams) -> Result<String, String> {
    let net = network::build(p, ACTUATION_SCALE)?;
    Ok(fnv1a64(&[&net.ss.a, &net.ss.b, &net.ss.c, &net.ss.d]))
}

/// Largest `|G1 - G2| / max |G1|` over 100..1000 Hz (step 5 Hz).
pub fn response_mismatch(g1: &StateSpace, g2: &StateSpace) -> f64 {
    let mut num: f64 = 0.0;
    let mut den: f64 = 0.0;
    for k in 0..=180 {
        let s = Complex64::new(0.0, 2.0 * PI * (100.0 + 5.0 * k as f64));
        let (a, b) = (eval(g1, s)[(0, 0)], eval(g2, s)[(0, 0)]);
        num = num.max((a - b).norm());
        den = den.max(a.norm());
    }
    num / den
}

/// Full pipeline with the paper's choices.
pub fn design(p: &RigParams) -> Result<Design, String> {
    design_with_options(p, &DesignOptions::default())
}

/// Full pipeline with the paper's weights and another discretisation.
pub fn design_with(p: &RigParams, method: Method) -> Result<Design, String> {
    design_with_options(
        p,
        &DesignOptions {
            method,
            ..DesignOptions::default()
        },
    )
}

/// Full pipeline: modal models through the symmetry blocks, minimal realisation, balanced
/// truncation, LQG synthesis (once for m = 5, shared by cos and sin), sampling. An
/// asymmetric rig has no symmetry blocks: its modal models come from the projection of the
/// complete network, modally truncated (`control::projection`), one design per pattern.
pub fn design_with_options(p: &RigParams, o: &DesignOptions) -> Result<Design, String> {
    o.validate()?;
    if !p.is_symmetric() {
        return design_by_projection(p, o);
    }
    let method = o.method;
    let h = 1.0 / o.sample_rate_hz;
    let g = DESIGN_SPEAKER_GAIN;
    let [c5, s5, c6] = CONTROLLED;
    let sin_cos_mismatch =
        response_mismatch(&symmetry_model(p, c5, g)?, &symmetry_model(p, s5, g)?);
    if sin_cos_mismatch > 1e-6 {
        return Err(format!(
            "cos and sin m = 5 modal models differ ({sin_cos_mismatch:e}): asymmetric rig?"
        ));
    }
    let mut modes = Vec::new();
    let mut shared: Option<(Orders, ContinuousDesign, EstimatorForm)> = None;
    for az in [c5, s5, c6] {
        let (orders, cont, ctrl) = match (&shared, az.m) {
            (Some(x), 5) => x.clone(),
            _ => {
                let block = symmetry_model(p, az, g)?;
                let min = minimal_model(p, az, g)?;
                let cont = synthesise_with(&min.sys, &o.weights)?;
                let ctrl = EstimatorForm::new(&cont.reduced, &cont.k, &cont.l, h, method)?;
                let orders = Orders {
                    projection: network::build(p, g)?.ss.order(),
                    symmetry_block: block.order(),
                    minimal: min.sys.order(),
                    staircase_minreal: staircase_order(p, az, g)?,
                    reduced: cont.reduced.order(),
                    n_unstable: cont.n_unstable,
                    truncation: None,
                };
                let x = (orders, cont, ctrl);
                if az.m == 5 {
                    shared = Some(x.clone());
                }
                x
            }
        };
        modes.push(ModeDesign::new(az, orders, cont, ctrl));
    }
    Design::assemble(p, o, modes, sin_cos_mismatch, 0.0)
}

/// Largest `|G1 - G2| / max |G1|` over 100..1000 Hz, `G1` through its Hessenberg form (the
/// 900-state projection: a dense solve per frequency would take minutes).
fn response_mismatch_large(g1: &StateSpace, g2: &StateSpace) -> f64 {
    let h1 = crate::lti::freq::HessenbergEvaluator::new(g1);
    let mut num: f64 = 0.0;
    let mut den: f64 = 0.0;
    for k in 0..=180 {
        let s = Complex64::new(0.0, 2.0 * PI * (100.0 + 5.0 * k as f64));
        let (a, b) = (h1.eval_column(s, 0)[0], eval(g2, s)[(0, 0)]);
        num = num.max((a - b).norm());
        den = den.max(a.norm());
    }
    num / den
}

/// The projection path (see [`design_with_options`]): any rig, the only one for an asymmetric rig.
pub fn design_by_projection(p: &RigParams, o: &DesignOptions) -> Result<Design, String> {
    use super::modal::remove_structural_zeros;
    use super::projection::{projections, truncate};
    let h = 1.0 / o.sample_rate_hz;
    let g = DESIGN_SPEAKER_GAIN;
    let mut modes = Vec::new();
    let mut truncation_error: f64 = 0.0;
    let mut m5 = Vec::new();
    let all = projections(p, g)?;
    for (az, full) in &all {
        let az = *az;
        let t = truncate(&all, az)?;
        truncation_error = truncation_error.max(response_mismatch_large(full, &t.passive));
        let (model, kept, dropped) = (t.model, t.kept, t.dropped);
        let min = remove_structural_zeros(&model)?;
        let cont =
            synthesise_with(&min.sys, &o.weights).map_err(|e| format!("{}: {e}", az.label()))?;
        let ctrl = EstimatorForm::new(&cont.reduced, &cont.k, &cont.l, h, o.method)?;
        if az.m == 5 {
            m5.push(model.clone());
        }
        let orders = Orders {
            projection: full.order(),
            symmetry_block: model.order(),
            minimal: min.sys.order(),
            staircase_minreal: 0,
            reduced: cont.reduced.order(),
            n_unstable: cont.n_unstable,
            truncation: Some((kept, dropped)),
        };
        modes.push(ModeDesign::new(az, orders, cont, ctrl));
    }
    let sin_cos_mismatch = response_mismatch(&m5[0], &m5[1]);
    Design::assemble(p, o, modes, sin_cos_mismatch, truncation_error)
}

impl ModeDesign {
    fn new(
        az: Azimuthal,
        orders: Orders,
        continuous: ContinuousDesign,
        controller: EstimatorForm,
    ) -> ModeDesign {
        ModeDesign {
            pattern: az,
            label: az.label(),
            e_mic: mic_basis(az).iter().copied().collect(),
            e_act: act_basis(az).iter().copied().collect(),
            orders,
            continuous,
            controller,
        }
    }
}

impl Design {
    /// The design of rig `p` with options `o` from its three mode designs.
    fn assemble(
        p: &RigParams,
        o: &DesignOptions,
        modes: Vec<ModeDesign>,
        sin_cos_mismatch: f64,
        truncation_error: f64,
    ) -> Result<Design, String> {
        Ok(Design {
            sample_rate_hz: o.sample_rate_hz,
            weights: o.weights,
            actuation_scale: ACTUATION_SCALE,
            measurement_scale: super::modal::measurement_scale(p),
            method: o.method,
            params: p.clone(),
            plant_hash: plant_hash(p)?,
            sin_cos_mismatch,
            truncation_error,
            modes,
        })
    }
}
