//! The network elements of the paper's Table 1, each a state-space system in wave variables
//! `f` (downstream-running) and `g` (upstream-running), `pt = f + g`, `u = f - g`, with
//! `pt = p' / (rho c)` scaled by the local impedance.

use super::params::{Gas, Radiation, Speakers, Tube};
use crate::lti::connect::series;
use crate::lti::pade::pade_delay;
use crate::lti::StateSpace;
use nalgebra::DMatrix;
use std::f64::consts::PI;

fn names(v: &[&str]) -> Vec<String> {
    v.iter().map(|s| s.to_string()).collect()
}

fn scalar(a: f64, b: f64, c: f64, d: f64) -> StateSpace {
    StateSpace::unnamed(
        DMatrix::from_element(1, 1, a),
        DMatrix::from_element(1, 1, b),
        DMatrix::from_element(1, 1, c),
        DMatrix::from_element(1, 1, d),
    )
}

/// Reflection coefficient `R = (Z - 1)/(Z + 1)` of the open end for the radiation impedance
/// `Z(s) = M s Rr / (M s + Rr)`: one state, `R(0) = -1` (pressure release).
pub fn radiation_reflection(rad: &Radiation, tube: &Tube, gas: &Gas) -> StateSpace {
    let c = gas.sound_speed(tube.t_us);
    let m = rad.end_factor * tube.rt / c;
    let rr = 4.0 * rad.end_factor * rad.end_factor;
    let pole = -rr / (m * (rr + 1.0));
    let residue = -2.0 * rr * rr / ((rr + 1.0).powi(2) * m);
    let g = residue.abs().sqrt();
    scalar(pole, g, residue.signum() * g, (rr - 1.0) / (rr + 1.0))
}

/// Open end to microphone, order `1 + n`: the upstream-running wave at the microphone is
/// reflected back with the radiation reflection and the round-trip delay `2 xm / c_us`.
/// Input `g`, output `f`, both at the microphone.
pub fn open_end(rad: &Radiation, tube: &Tube, gas: &Gas, pade_order: usize) -> StateSpace {
    let c = gas.sound_speed(tube.t_us);
    let delay = pade_delay(2.0 * tube.xm / c, pade_order);
    series(&radiation_reflection(rad, tube, gas), &delay).with_names(names(&["g"]), names(&["f"]))
}

/// A duct segment of delay `tau` in each direction, order `2 n`: inputs `f_in` (left end)
/// and `g_in` (right end), outputs `f_out` (right end) and `g_out` (left end).
pub fn segment(tau: f64, pade_order: usize) -> StateSpace {
    let fwd = pade_delay(tau, pade_order);
    let bwd = pade_delay(tau, pade_order);
    crate::lti::connect::append(&[fwd, bwd])
        .with_names(names(&["f_in", "g_in"]), names(&["f_out", "g_out"]))
}

/// Microphone to grid, cold gas, order `2 n`.
pub fn mic_to_grid(tube: &Tube, gas: &Gas, pade_order: usize) -> StateSpace {
    segment((tube.xg - tube.xm) / gas.sound_speed(tube.t_us), pade_order)
}

/// Grid to annulus, hot gas, order `2 n`.
pub fn grid_to_annulus(tube: &Tube, gas: &Gas, pade_order: usize) -> StateSpace {
    segment((tube.lt - tube.xg) / gas.sound_speed(tube.t_ds), pade_order)
}

/// Heating grid, order 1 (Sect. 3.3, Eq. 10): `pt_ds = xi pt_us` with `xi = sqrt(T_ds/T_us)`;
/// `u_ds = u_us + beta q + n`, `beta = T_ds/T_us - 1`; heat-release state
/// `q = F(s) (u_us - d)`, `F = gain / (1 + s ct)`.
///
/// Inputs: `f_us` (arriving from upstream), `g_ds` (arriving from downstream), `n` (velocity
/// noise source at the downstream side), `d` (dead-zone excess `u_us - sat(u_us)`, zero in the
/// linear model; the time-domain plant feeds it back). Outputs: `g_us`, `f_ds`, and `u_us`
/// (the heat-release input, which the saturation acts on).
pub fn heating_grid(tube: &Tube) -> StateSpace {
    let ratio = tube.t_ds / tube.t_us;
    let xi = ratio.sqrt();
    let beta = ratio - 1.0;
    let a1 = 1.0 / (xi + 1.0);
    // g_us = a1 (2 g_ds - (xi - 1) f_us + beta q + n)
    let g_us_q = a1 * beta;
    let g_us_in = [-(xi - 1.0) * a1, 2.0 * a1, a1, 0.0]; // f_us, g_ds, n, d
                                                         // u_us = f_us - g_us
    let u_us_q = -g_us_q;
    let u_us_in = [1.0 - g_us_in[0], -g_us_in[1], -g_us_in[2], -g_us_in[3]];
    // f_ds = xi (f_us + g_us) - g_ds
    let f_ds_q = xi * g_us_q;
    let f_ds_in = [
        xi * (1.0 + g_us_in[0]),
        xi * g_us_in[1] - 1.0,
        xi * g_us_in[2],
        xi * g_us_in[3],
    ];
    // q' = (F0 (u_us - d) - q) / ct
    let f0 = tube.heat_gain;
    let ct = tube.ct;
    let a = DMatrix::from_element(1, 1, (f0 * u_us_q - 1.0) / ct);
    let b = DMatrix::from_row_slice(
        1,
        4,
        &[
            f0 * u_us_in[0] / ct,
            f0 * u_us_in[1] / ct,
            f0 * u_us_in[2] / ct,
            f0 * (u_us_in[3] - 1.0) / ct,
        ],
    );
    let c = DMatrix::from_row_slice(3, 1, &[g_us_q, f_ds_q, u_us_q]);
    let mut d = DMatrix::zeros(3, 4);
    for j in 0..4 {
        d[(0, j)] = g_us_in[j];
        d[(1, j)] = f_ds_in[j];
        d[(2, j)] = u_us_in[j];
    }
    StateSpace::new(
        a,
        b,
        c,
        d,
        names(&["f_us", "g_ds", "n", "d"]),
        names(&["g_us", "f_ds", "u_us"]),
    )
}

/// Tube exit: pressure continuous with the annulus, the exit velocity drives the annulus.
/// Inputs `f` (arriving) and `pt` (annulus pressure at the exit); outputs `g = pt - f` and
/// `u = f - g` (into the annulus).
pub fn tube_exit() -> StateSpace {
    StateSpace::gain(
        DMatrix::from_row_slice(2, 2, &[-1.0, 1.0, 2.0, -1.0]),
        names(&["f", "pt"]),
        names(&["g", "u"]),
    )
}

/// Microphone: `p = (rho c)_us (f + g)` in Pa.
pub fn microphone(tube: &Tube, gas: &Gas) -> StateSpace {
    let z = gas.impedance(tube.t_us);
    StateSpace::gain(
        DMatrix::from_row_slice(1, 2, &[z, z]),
        names(&["f", "g"]),
        names(&["p"]),
    )
}

/// Loudspeaker, order `2 + n` (Sect. 3.4, Eq. 11): `G(s) = K (s/(s + 2 pi fc))^2 e^{-s tau}`.
/// Input voltage `v` (V), output velocity `u` in the hole (m/s, into the annulus).
pub fn speaker(sp: &Speakers, gain: f64, pade_order: usize) -> StateSpace {
    let wc = 2.0 * PI * sp.corner_hz;
    // s / (s + wc) = 1 - wc / (s + wc)
    let hp = scalar(-wc, wc.sqrt(), -wc.sqrt(), 1.0);
    let hp2 = series(&hp, &hp);
    let mut sys = series(&hp2, &pade_delay(sp.delay, pade_order));
    sys.c *= gain;
    sys.d *= gain;
    sys.with_names(names(&["v"]), names(&["u"]))
}
