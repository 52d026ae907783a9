//! An independent frequency-domain solve of the same network with exact delays: each tube
//! is a chain of 2x2 wave transfer matrices (no Pade approximant), the annulus its exact
//! modal sum, the speakers `K (s/(s+wc))^2 e^{-s tau}`. Used to check the state-space model.

use super::annulus::{modes, sound_speed, Mode};
use super::params::{RigParams, N_SPEAKERS, N_TUBES};
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;
use std::f64::consts::PI;

type C = Complex64;

/// Per-tube wave amplitudes, per unit upstream-running wave `g0` at the open end.
struct TubeResponse {
    /// Pressure `pt` and velocity `u` at the exit.
    pt_exit: C,
    u_exit: C,
    /// Pressure at the microphone, Pa.
    p_mic: C,
}

fn tube_response(p: &RigParams, k: usize, s: C) -> TubeResponse {
    let t = &p.tubes[k];
    let gas = &p.gas;
    let c_us = gas.sound_speed(t.t_us);
    let c_ds = gas.sound_speed(t.t_ds);
    // Radiation reflection R = (Z - 1)/(Z + 1), Z = M s Rr / (M s + Rr).
    let ef = p.radiation.end_factor;
    let m = ef * t.rt / c_us;
    let rr = 4.0 * ef * ef;
    let z = m * s * rr / (m * s + rr);
    let refl = (z - 1.0) / (z + 1.0);
    // Open end -> microphone: f travels downstream, g arrives from downstream.
    let tau1 = t.xm / c_us;
    let f_m = refl * (-s * tau1).exp();
    let g_m = (s * tau1).exp();
    // Microphone -> grid (upstream side).
    let tau2 = (t.xg - t.xm) / c_us;
    let f_g = f_m * (-s * tau2).exp();
    let g_g = g_m * (s * tau2).exp();
    // Grid: pt_ds = xi pt_us, u_ds = (1 + beta F) u_us.
    let ratio = t.t_ds / t.t_us;
    let xi = ratio.sqrt();
    let beta = ratio - 1.0;
    let f_heat = t.heat_gain / (1.0 + s * t.ct);
    let pt_ds = xi * (f_g + g_g);
    let u_ds = (1.0 + beta * f_heat) * (f_g - g_g);
    let f_d = 0.5 * (pt_ds + u_ds);
    let g_d = 0.5 * (pt_ds - u_ds);
    // Grid -> exit.
    let tau3 = (t.lt - t.xg) / c_ds;
    let f_e = f_d * (-s * tau3).exp();
    let g_e = g_d * (s * tau3).exp();
    TubeResponse {
        pt_exit: f_e + g_e,
        u_exit: f_e - g_e,
        p_mic: gas.impedance(t.t_us) * (f_m + g_m),
    }
}

/// Annulus transfer `pt(x_j, phi_j) / u(x_k, phi_k)` summed over the modes.
fn annulus_entry(p: &RigParams, ms: &[Mode], s: C, out: (f64, f64), inp: (f64, f64, f64)) -> C {
    let c = sound_speed(p);
    let (xo, po) = out;
    let (xi, pi_, area) = inp;
    ms.iter()
        .map(|m| {
            let g = c * m.shape(xo, po) * area * m.shape(xi, pi_) / m.lambda;
            g * s / (s * s + m.damping * s + m.omega * m.omega)
        })
        .sum()
}

/// Speaker `K (s/(s+wc))^2 e^{-s tau}` with the exact delay.
pub fn speaker_response(p: &RigParams, gain: f64, s: C) -> C {
    let wc = 2.0 * PI * p.speakers.corner_hz;
    let hp = s / (s + wc);
    gain * hp * hp * (-s * p.speakers.delay).exp()
}

/// `p_mic / v_act` (12 x 6, Pa/V) at the complex frequency `s`.
pub fn response(p: &RigParams, speaker_gain: f64, s: C) -> Result<DMatrix<C>, String> {
    p.validate()?;
    let ms = modes(p);
    let tubes: Vec<TubeResponse> = (0..N_TUBES).map(|k| tube_response(p, k, s)).collect();
    let tube_pt = |k: usize| (0.0, RigParams::tube_angle(k));
    // (diag(pt_exit) - H_tt diag(u_exit)) g0 = H_ts G v
    let mut lhs = DMatrix::<C>::zeros(N_TUBES, N_TUBES);
    for j in 0..N_TUBES {
        for k in 0..N_TUBES {
            let area = p.tubes[k].area();
            let (x, phi) = tube_pt(k);
            let h = annulus_entry(p, &ms, s, tube_pt(j), (x, phi, area));
            lhs[(j, k)] = -h * tubes[k].u_exit;
        }
        lhs[(j, j)] += tubes[j].pt_exit;
    }
    let g_sp = speaker_response(p, speaker_gain, s);
    let mut rhs = DMatrix::<C>::zeros(N_TUBES, N_SPEAKERS);
    for j in 0..N_TUBES {
        for i in 0..N_SPEAKERS {
            let inp = (
                p.speakers.xsp,
                RigParams::speaker_angle(i),
                p.speakers.hole_area(),
            );
            rhs[(j, i)] = annulus_entry(p, &ms, s, tube_pt(j), inp) * g_sp;
        }
    }
    let g0 = lhs.lu().solve(&rhs).ok_or("singular network matrix")?;
    let pm = DVector::from_iterator(N_TUBES, tubes.iter().map(|t| t.p_mic));
    Ok(DMatrix::from_fn(N_TUBES, N_SPEAKERS, |j, i| {
        pm[j] * g0[(j, i)]
    }))
}

/// Response at `f` Hz.
pub fn response_hz(p: &RigParams, speaker_gain: f64, f: f64) -> Result<DMatrix<C>, String> {
    response(p, speaker_gain, C::new(0.0, 2.0 * PI * f))
}
