//! Initial state along the unstable eigenvectors (spec section 7):
//! `x0 = Re sum_k a_k e^{i phi_k} w_k`, `w_k` the eigenvector of cos 5, sin 5, cos 6, each
//! scaled to 1 Pa of its own modal pressure. Built from eigenvectors, so the structural zero
//! modes are not excited.

use super::config::PlantConfig;
use super::exact::Propagator;
use super::fast::{FastPropagator, OutputUnit};
use crate::lti::eig::eigen;
use crate::rig::modal::{mic_basis, tube_patterns, CONTROLLED};
use crate::rig::network::{self, Network};
use crate::rig::params::N_TUBES;
use nalgebra::{DMatrix, DVector};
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
    // Each unit's modes projected once: an asymmetric rig's three targets share one unit of
    // 890 states (projecting its 445 modes again per target took a twentieth of its build).
    let mut seen: Vec<(usize, UnitModes)> = Vec::new();
    for (target, (&a, &phi)) in CONTROLLED.iter().zip(cfg.a0.iter().zip(cfg.phase0.iter())) {
        if a == 0.0 {
            continue;
        }
        let o = pats
            .iter()
            .position(|p| p == target)
            .ok_or("target is no tube pattern")?;
        let unit = fast.output_unit(o);
        let k = match seen.iter().position(|(i, _)| *i == unit.index) {
            Some(k) => k,
            None => {
                seen.push((unit.index, UnitModes::of(&unit)?));
                seen.len() - 1
            }
        };
        let modes = &seen[k].1;
        let (vals, vecs) = modes.decomposition();
        let mut best: Option<(f64, usize)> = None;
        for (j, lam) in vals.iter().enumerate() {
            if lam.im < 2.0 * PI * 50.0 {
                continue;
            }
            let proj = &modes.proj[j];
            let all: f64 = proj.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
            if all == 0.0 || proj[unit.at].norm() < MIN_PATTERN_FRACTION * all {
                continue;
            }
            if best.as_ref().is_none_or(|(re, _)| lam.re > *re) {
                best = Some((lam.re, j));
            }
        }
        let (_, j) = best.ok_or(format!("no eigenvector dominated by the {target} pattern"))?;
        let pt = modes.proj[j][unit.at];
        let c = Complex64::from_polar(a, phi);
        for (i, &s) in unit.states.iter().enumerate() {
            xt[s] += (c * (vecs[(i, j)] / pt)).re;
        }
    }
    fast.set_symmetry_state(&xt);
    Ok(())
}

/// A unit's modes and each one's projections on the unit's microphone-pattern rows
/// (`proj[j][r] = c_r^T w_j`, summed in state order).
struct UnitModes<'a> {
    modes: Modes<'a>,
    proj: Vec<Vec<Complex64>>,
}

/// A modal unit's own decomposition, or one computed for a dense unit.
enum Modes<'a> {
    Unit(&'a [Complex64], &'a DMatrix<Complex64>),
    Owned(Vec<Complex64>, DMatrix<Complex64>),
}

impl<'a> UnitModes<'a> {
    fn of(unit: &OutputUnit<'a>) -> Result<Self, String> {
        let modes = match unit.modes {
            Some((vals, vecs)) => Modes::Unit(vals, vecs),
            None => {
                let (vals, vecs) = eigen(&unit.a.into_owned())?;
                Modes::Owned(vals, vecs)
            }
        };
        let (vals, vecs) = match &modes {
            Modes::Unit(vals, vecs) => (*vals, *vecs),
            Modes::Owned(vals, vecs) => (vals.as_slice(), vecs),
        };
        // The rows contiguous, all of them summed in one pass down each eigenvector.
        let rows: Vec<Vec<f64>> = unit
            .rows
            .row_iter()
            .map(|r| r.iter().copied().collect())
            .collect();
        let zero = Complex64::new(0.0, 0.0);
        let proj = (0..vals.len())
            .map(|j| {
                let mut acc = vec![zero; rows.len()];
                for (i, &w) in vecs.column(j).iter().enumerate() {
                    for (s, row) in acc.iter_mut().zip(&rows) {
                        *s += w * row[i];
                    }
                }
                acc
            })
            .collect();
        Ok(UnitModes { modes, proj })
    }

    fn decomposition(&self) -> (&[Complex64], &DMatrix<Complex64>) {
        match &self.modes {
            Modes::Unit(vals, vecs) => (vals, vecs),
            Modes::Owned(vals, vecs) => (vals, vecs),
        }
    }
}
