//! The design's verification figures: eigenvalues of the complete 976-state loop with all
//! three controllers (continuous and sampled), and the frequency responses of the paper's
//! Figs. 9 (minimal vs reduced modal models) and 10 (plant, controller, closed loop).

use super::closed_loop::{
    continuous, discrete, sampled_plant, speaker_to_mics, summarise, Scales, Summary,
};
use super::design::Design;
use super::modal::minimal_model;
use crate::lti::eig::eigenvalues;
use crate::lti::freq::eval;
use crate::rig::{network, RigParams};
use num_complex::Complex64;

/// The complete loop of the plant with the design's controllers.
#[derive(Debug, Clone)]
pub struct LoopCheck {
    pub continuous: Summary,
    /// Sampled at the design's rate.
    pub sampled: Summary,
}

/// Eigenvalues of the complete loop, continuous and sampled.
pub fn complete_loop(p: &RigParams, d: &Design) -> Result<LoopCheck, String> {
    let net = network::build(p, d.actuation_scale)?;
    let plant = speaker_to_mics(&net)?;
    let ctrls: Vec<_> = d
        .modes
        .iter()
        .map(|m| (m.pattern, m.continuous.controller()))
        .collect();
    let refs: Vec<_> = ctrls.iter().map(|(a, c)| (*a, c)).collect();
    let ev = eigenvalues(&continuous(&plant, &refs, Scales::of(d)))?;
    let h = 1.0 / d.sample_rate_hz;
    let pd = sampled_plant(&net, h)?;
    let c: Vec<_> = d
        .modes
        .iter()
        .map(|m| (m.pattern, &m.controller, true))
        .collect();
    let evd = eigenvalues(&discrete(&pd, &c, Scales::of(d)))?;
    Ok(LoopCheck {
        continuous: summarise(&ev, None),
        sampled: summarise(&evd, Some(h)),
    })
}

/// Frequency responses of one controlled mode (single input, single output).
#[derive(Debug, Clone)]
pub struct ModeResponses {
    pub label: String,
    /// Order of the minimal modal model.
    pub minimal_order: usize,
    pub minimal: Vec<Complex64>,
    /// The order-12 balanced truncation.
    pub reduced: Vec<Complex64>,
    pub controller: Vec<Complex64>,
    /// Complementary sensitivity `L / (1 + L)` with `L = -C P` (the controllers' positive
    /// feedback convention, `u = -K x_hat`), the paper's Eq. 18.
    pub closed_loop: Vec<Complex64>,
}

/// Responses of the cos m = 5 and cos m = 6 designs at `freqs` (Hz), modal output in the
/// design's scaled pressure per unit modal input.
pub fn mode_responses(
    p: &RigParams,
    d: &Design,
    freqs: &[f64],
) -> Result<Vec<ModeResponses>, String> {
    let s = |f: f64| Complex64::new(0.0, 2.0 * std::f64::consts::PI * f);
    let mut out = Vec::new();
    for m in [&d.modes[0], &d.modes[2]] {
        let full = minimal_model(p, m.pattern, 1.0)?.sys;
        let red = &m.continuous.reduced;
        let ctl = m.continuous.controller();
        let g: Vec<Complex64> = freqs.iter().map(|&x| eval(&full, s(x))[(0, 0)]).collect();
        let gr: Vec<Complex64> = freqs.iter().map(|&x| eval(red, s(x))[(0, 0)]).collect();
        let gc: Vec<Complex64> = freqs.iter().map(|&x| eval(&ctl, s(x))[(0, 0)]).collect();
        let t = gr
            .iter()
            .zip(&gc)
            .map(|(p, c)| {
                let l = -c * p;
                l / (1.0 + l)
            })
            .collect();
        out.push(ModeResponses {
            label: if m.pattern.m == 5 {
                "cos/sin m=5".to_string()
            } else {
                "cos m=6".to_string()
            },
            minimal_order: full.order(),
            minimal: g,
            reduced: gr,
            controller: gc,
            closed_loop: t,
        });
    }
    Ok(out)
}

/// Poles of one mode's continuous design (1/s): the reduced plant's unstable ones, the
/// regulator's `A - B K` and the estimator's `A - L C`, least damped first.
#[derive(Debug, Clone)]
pub struct ModePoles {
    pub unstable: Vec<Complex64>,
    pub regulator: Vec<Complex64>,
    pub estimator: Vec<Complex64>,
}

/// The poles of `m`'s design (upper half plane only).
pub fn mode_poles(m: &super::design::ModeDesign) -> Result<ModePoles, String> {
    let c = &m.continuous;
    let r = &c.reduced;
    let sorted = |mut v: Vec<Complex64>| {
        v.retain(|z| z.im >= 0.0);
        v.sort_by(|a, b| b.re.total_cmp(&a.re));
        v
    };
    let plant = eigenvalues(&r.a)?;
    Ok(ModePoles {
        unstable: sorted(plant.into_iter().filter(|z| z.re > 0.0).collect()),
        regulator: sorted(eigenvalues(&(&r.a - &r.b * &c.k))?),
        estimator: sorted(eigenvalues(&(&r.a - &c.l * &r.c))?),
    })
}
