//! Initial state along the unstable eigenvectors (spec section 7):
//! `x0 = Re sum_k a_k e^{i phi_k} w_k`, `w_k` the eigenvector of cos 5, sin 5, cos 6, each
//! scaled to 1 Pa of its own modal pressure. Built from eigenvectors, so the structural zero
//! modes are not excited.

use super::config::PlantConfig;
use super::exact::Propagator;
use super::fast::FastPropagator;
use crate::lti::eig::eigen;
use crate::rig::modal::{mic_basis, tube_patterns, CONTROLLED};
use crate::rig::network::{self, Network};
use crate::rig::params::N_TUBES;
use nalgebra::DVector;
use num_complex::Complex64;
use std::f64::consts::PI;

/// The eigenvector chosen for a pattern must put at least this fraction of its microphone
/// pressure vector's norm into that pattern.
const MIN_PATTERN_FRACTION: f64 = 0.5;

/// Initial state in the propagator's coordinates.
pub fn initial_state(
    cfg: &PlantConfig,
    net: &Network,
    prop: &Propagator,
) -> Result<DVector<f64>, String> {
    let n = net.ss.order();
    let mut z = DVector::zeros(n);
    if cfg.a0.iter().all(|&a| a == 0.0) {
        return Ok(z);
    }
    // Microphone output rows in z coordinates.
    let rows: Vec<DVector<f64>> = (0..N_TUBES)
        .map(|k| {
            let i = net
                .ss
                .output_index(&network::p_mic(&(k + 1).to_string()))
                .expect("p_mic output");
            prop.output_row_dense(i, n)
        })
        .collect();
    // Each component without its speaker states (feed-forward: zero in the eigenvectors of
    // the other modes; their defective double poles also stall faer's eigen solver).
    let comps: Vec<(Vec<usize>, nalgebra::DMatrix<f64>)> = prop
        .components()
        .map(|(off, a, own)| {
            let idx = own.iter().map(|&p| off + p).collect();
            (idx, a.select_rows(own).select_columns(own))
        })
        .collect();
    let mut eig_cache: Vec<Option<(Vec<Complex64>, nalgebra::DMatrix<Complex64>)>> =
        vec![None; comps.len()];
    for (target, (&a, &phi)) in CONTROLLED.iter().zip(cfg.a0.iter().zip(cfg.phase0.iter())) {
        if a == 0.0 {
            continue;
        }
        let e = mic_basis(*target);
        let r: DVector<f64> = rows
            .iter()
            .enumerate()
            .fold(DVector::zeros(n), |acc, (k, row)| acc + row * e[k]);
        let mut best: Option<(f64, usize, DVector<Complex64>)> = None;
        for (ci, (idx, ac)) in comps.iter().enumerate() {
            let nc = ac.nrows();
            if idx.iter().all(|&z| r[z] == 0.0) {
                continue;
            }
            if eig_cache[ci].is_none() {
                eig_cache[ci] = Some(eigen(ac)?);
            }
            let (vals, vecs) = eig_cache[ci].as_ref().unwrap();
            for (j, lam) in vals.iter().enumerate() {
                if lam.im < 2.0 * PI * 50.0 {
                    continue;
                }
                let w = vecs.column(j);
                let pt: Complex64 = (0..nc).map(|i| w[i] * r[idx[i]]).sum();
                let all: f64 = rows
                    .iter()
                    .map(|row| {
                        (0..nc)
                            .map(|i| w[i] * row[idx[i]])
                            .sum::<Complex64>()
                            .norm_sqr()
                    })
                    .sum::<f64>()
                    .sqrt();
                if all == 0.0 || pt.norm() < MIN_PATTERN_FRACTION * all {
                    continue;
                }
                if best.as_ref().is_none_or(|(re, _, _)| lam.re > *re) {
                    let mut full = DVector::from_element(n, Complex64::new(0.0, 0.0));
                    for i in 0..nc {
                        full[idx[i]] = w[i] / pt;
                    }
                    best = Some((lam.re, ci, full));
                }
            }
        }
        let (_, _, w) = best.ok_or(format!("no eigenvector dominated by the {target} pattern"))?;
        let c = Complex64::from_polar(a, phi);
        z += w.map(|v| (c * v).re);
    }
    Ok(z)
}

/// The same initial state for the fast propagator (set into it): the chosen eigenvector is
/// taken from the unit that owns the target's modal pressure.
pub fn initial_state_fast(cfg: &PlantConfig, fast: &mut FastPropagator) -> Result<(), String> {
    let mut xt = DVector::zeros(fast.order());
    let pats = tube_patterns();
    for (target, (&a, &phi)) in CONTROLLED.iter().zip(cfg.a0.iter().zip(cfg.phase0.iter())) {
        if a == 0.0 {
            continue;
        }
        let o = pats
            .iter()
            .position(|p| p == target)
            .ok_or("target is no tube pattern")?;
        let (states, ac, rows, at) = fast.output_unit(o);
        let nc = ac.nrows();
        // The unit's own decomposition where it has one (an asymmetric rig's unit has 890
        // states: a second decomposition per target would triple the build).
        let owned;
        let (vals, vecs) = match fast.output_unit_modes(o) {
            Some(m) => m,
            None => {
                owned = eigen(&ac)?;
                (owned.0.as_slice(), &owned.1)
            }
        };
        let mut best: Option<(f64, DVector<Complex64>)> = None;
        for (j, lam) in vals.iter().enumerate() {
            if lam.im < 2.0 * PI * 50.0 {
                continue;
            }
            let w = vecs.column(j);
            let proj = |r: usize| -> Complex64 { (0..nc).map(|i| w[i] * rows[(r, i)]).sum() };
            let pt = proj(at);
            let all: f64 = (0..rows.nrows())
                .map(|r| proj(r).norm_sqr())
                .sum::<f64>()
                .sqrt();
            if all == 0.0 || pt.norm() < MIN_PATTERN_FRACTION * all {
                continue;
            }
            if best.as_ref().is_none_or(|(re, _)| lam.re > *re) {
                best = Some((lam.re, w.map(|v| v / pt)));
            }
        }
        let (_, w) = best.ok_or(format!("no eigenvector dominated by the {target} pattern"))?;
        let c = Complex64::from_polar(a, phi);
        for (i, &s) in states.iter().enumerate() {
            xt[s] += (c * w[i]).re;
        }
    }
    fast.set_symmetry_state(&xt);
    Ok(())
}
