//! The modal model of an asymmetric rig, where the symmetry blocks do not exist: the paper's
//! projection of the complete network (Eq. 17: speaker pattern `e_act` in, microphone
//! pattern `e_mic^T p_mic / (rho c)` out), cut exactly to the states structurally reachable
//! from the input and reaching the output, then reduced by **modal truncation** of its
//! acoustic part before the usual pipeline (structural zeros, balanced truncation to 12).
//!
//! The acoustic part `R` (the largest irreducible block: tubes and annulus, about 930
//! states) is fed by the speaker states `S` (and, through the delays' feedthrough, by the
//! input) and not the other way round, so `x_R = U z` in its (packed real) eigenvector basis
//! decouples it into modes, each fed through `W (A_RS x_S + B_R u)` (`W = U^-1`) and read
//! through `C_R U`; the speaker states stay exact. A mode's share of the response is bounded by
//! `|C_R u_j| |(W [A_RS B_R])_j| / |Re lambda_j|` (its peak gain for unit drives);
//! modes are dropped, smallest first, while the dropped shares sum to less than
//! [`TRUNCATION_TOL`] of the kept ones. An unstable mode is kept by the pattern that sees it
//! most in the microphones (modal control: one controller per mode) and dropped by the
//! others; the structural zeros
//! (slug flow, neither controllable nor observable) always dropped. The result is checked
//! against the untruncated projection over 100..1000 Hz (`Design::truncation_error`).

use super::modal::measurement_scale;
use crate::lti::eig::{eigen_packed, inverse, packed_columns};
use crate::lti::StateSpace;
use crate::rig::modal::{act_basis, mic_basis, Azimuthal, CONTROLLED};
use crate::rig::network;
use crate::rig::params::{RigParams, N_SPEAKERS, N_TUBES};
use crate::rig::symmetry::STRUCTURAL_ZERO_TOL;
use nalgebra::DMatrix;

/// Relative share of the response the dropped modes may carry together.
pub const TRUNCATION_TOL: f64 = 1e-5;

/// Relative size below which an entry of the projection in the symmetry basis is the
/// round-off of the DFT's orthogonality (an exact zero).
const ROUND_OFF: f64 = 1e-13;

/// The projection of the complete network for `pattern` (SISO, all 976 states), in the
/// rig's symmetry basis (real DFT over tubes and speakers, `x = T z`, orthogonal: the same
/// transfer function): there the six identical speakers driven by one speaker pattern
/// excite only that pattern's 7 states (six copies of a defective double pole would stall
/// a Schur form), and entries below `ROUND_OFF` (1e-13 of the largest) are set to the zeros
/// they stand for.
pub fn projection(
    p: &RigParams,
    pattern: Azimuthal,
    speaker_gain: f64,
) -> Result<StateSpace, String> {
    let net = network::build(p, speaker_gain)?;
    let t = crate::plant::exact::symmetry_basis(&net);
    let a = clean(t.transpose() * &net.ss.a * &t);
    project(p, &net, &t, &a, pattern)
}

/// [`projection`] of every controlled pattern, from one network and one transform of `A`.
pub fn projections(
    p: &RigParams,
    speaker_gain: f64,
) -> Result<Vec<(Azimuthal, StateSpace)>, String> {
    let net = network::build(p, speaker_gain)?;
    let t = crate::plant::exact::symmetry_basis(&net);
    let a = clean(t.transpose() * &net.ss.a * &t);
    CONTROLLED
        .iter()
        .map(|&az| Ok((az, project(p, &net, &t, &a, az)?)))
        .collect()
}

/// Entries below [`ROUND_OFF`] of the largest set to the zeros they stand for.
fn clean(mut m: DMatrix<f64>) -> DMatrix<f64> {
    let top = m.amax();
    m.iter_mut().for_each(|x| {
        if x.abs() <= ROUND_OFF * top {
            *x = 0.0
        }
    });
    m
}

/// The projection for `pattern` given the network, its symmetry basis `t` and `A` in that
/// basis (`a`, cleaned).
fn project(
    p: &RigParams,
    net: &network::Network,
    t: &DMatrix<f64>,
    a: &DMatrix<f64>,
    pattern: Azimuthal,
) -> Result<StateSpace, String> {
    let ss = &net.ss;
    let (ea, em) = (act_basis(pattern), mic_basis(pattern));
    let n = ss.order();
    let mut b = DMatrix::zeros(n, 1);
    for j in 0..N_SPEAKERS {
        let i = ss
            .input_index(&network::v_act(&(j + 1).to_string()))
            .ok_or("network has no speaker input")?;
        b += ss.b.column(i) * ea[j];
    }
    let scale = measurement_scale(p);
    let mut c = DMatrix::zeros(1, n);
    let mut d = 0.0;
    for k in 0..N_TUBES {
        let o = ss
            .output_index(&network::p_mic(&(k + 1).to_string()))
            .ok_or("network has no microphone output")?;
        c += ss.c.row(o) * (em[k] / scale);
        for j in 0..N_SPEAKERS {
            let i = ss
                .input_index(&network::v_act(&(j + 1).to_string()))
                .unwrap();
            d += ss.d[(o, i)] * em[k] * ea[j] / scale;
        }
    }
    let l = pattern.label();
    Ok(StateSpace::new(
        a.clone(),
        clean(t.transpose() * b),
        clean(c * t),
        DMatrix::from_element(1, 1, d),
        vec![network::v_act(&l)],
        vec![network::p_mic(&l)],
    ))
}

/// States reachable from the input and reaching the output through nonzero entries of A:
/// the others cannot appear in the transfer function (exact).
fn structural_core(sys: &StateSpace) -> Vec<usize> {
    let n = sys.order();
    let walk = |start: Vec<usize>, forward: bool| {
        let mut seen = vec![false; n];
        let mut stack = start;
        while let Some(j) = stack.pop() {
            if seen[j] {
                continue;
            }
            seen[j] = true;
            for (i, &done) in seen.iter().enumerate() {
                let e = if forward {
                    sys.a[(i, j)]
                } else {
                    sys.a[(j, i)]
                };
                if e != 0.0 && !done {
                    stack.push(i);
                }
            }
        }
        seen
    };
    let from_b = walk((0..n).filter(|&i| sys.b[(i, 0)] != 0.0).collect(), true);
    let to_c = walk((0..n).filter(|&i| sys.c[(0, i)] != 0.0).collect(), false);
    (0..n).filter(|&i| from_b[i] && to_c[i]).collect()
}

/// The projection cut to its structural core and modally truncated, with the number of
/// acoustic modes kept and dropped.
pub fn truncated_model(
    p: &RigParams,
    pattern: Azimuthal,
    speaker_gain: f64,
) -> Result<(StateSpace, usize, usize), String> {
    let t = truncate(&projections(p, speaker_gain)?, pattern)?;
    Ok((t.model, t.kept, t.dropped))
}

/// A truncation and what it is measured against.
pub struct Truncated {
    /// The model the controller is designed on.
    pub model: StateSpace,
    /// The same truncation with the unstable modes handed to other patterns kept: the
    /// passive truncation alone, against which the untruncated projection measures the
    /// truncation error (the handed-over modes are dropped on purpose, not as small).
    pub passive: StateSpace,
    pub kept: usize,
    pub dropped: usize,
}

/// [`truncated_model`] with its passive reference, from the projections of every
/// controlled pattern ([`projections`]).
pub fn truncate(all: &[(Azimuthal, StateSpace)], pattern: Azimuthal) -> Result<Truncated, String> {
    let full = &all
        .iter()
        .find(|(az, _)| *az == pattern)
        .ok_or("truncate: pattern not among the projections")?
        .1;
    if full.d[(0, 0)] != 0.0 {
        return Err("projection: direct feedthrough from the speakers to the microphones".into());
    }
    let core = structural_core(full);
    let a = full.a.select_rows(&core).select_columns(&core);
    let b = full.b.select_rows(&core);
    let c = full.c.select_columns(&core);
    // The acoustic part: the largest irreducible block; the rest (speakers) feeds it.
    let blocks = crate::lti::eig::irreducible_blocks(&a);
    let r = blocks
        .iter()
        .max_by_key(|b| b.len())
        .ok_or("empty model")?
        .clone();
    let s: Vec<usize> = (0..core.len()).filter(|i| !r.contains(i)).collect();
    let (arr, ars, asr) = (
        a.select_rows(&r).select_columns(&r),
        a.select_rows(&r).select_columns(&s),
        a.select_rows(&s).select_columns(&r),
    );
    if asr.iter().any(|&x| x != 0.0) {
        return Err("projection: the acoustic part feeds back into the speakers".into());
    }
    if c.select_columns(&s).iter().any(|&x| x != 0.0) {
        return Err("projection: a microphone reads a speaker state".into());
    }
    let (vals, u) = eigen_packed(&arr)?;
    let w = inverse(&u).ok_or("projection: singular eigenvector matrix")?;
    let cu = c.select_columns(&r) * &u;
    // What drives the modes: the speaker states and (the delays' direct feedthrough) the
    // input itself.
    let wa = &w * &ars;
    let wb = &w * b.select_rows(&r);
    // Per mode (a pair counts once): its columns, its share, whether it must stay.
    let modes: Vec<(Vec<usize>, f64, bool)> = packed_columns(&vals)
        .into_iter()
        .filter(|&(j, _)| vals[j].norm() >= STRUCTURAL_ZERO_TOL)
        .map(|(j, pair)| {
            let cols: Vec<usize> = std::iter::once(j).chain(pair).collect();
            let cn: f64 = cols.iter().map(|&k| cu[(0, k)].powi(2)).sum::<f64>().sqrt();
            let bn: f64 = cols
                .iter()
                .map(|&k| wa.row(k).norm_squared() + wb[(k, 0)].powi(2))
                .sum::<f64>()
                .sqrt();
            (
                cols,
                cn * bn / vals[j].re.abs().max(f64::MIN_POSITIVE),
                vals[j].re >= 0.0,
            )
        })
        .collect();
    // An unstable mode seen more strongly by another controlled pattern belongs to that
    // pattern's controller (an asymmetry mixes the unstable modes into every pattern): kept
    // here it would be a second, nearly unobservable copy of the same dynamics, on which
    // the LQG gains blow up.
    let rows: Vec<(Azimuthal, DMatrix<f64>)> = all
        .iter()
        .map(|(az, m)| (*az, m.c.select_columns(&core).select_columns(&r) * &u))
        .collect();
    let modes: Vec<(Vec<usize>, f64, bool, bool)> = modes
        .into_iter()
        .map(|(cols, share, unstable)| {
            let seen = |m: &DMatrix<f64>| cols.iter().map(|&k| m[(0, k)].powi(2)).sum::<f64>();
            let mine = rows
                .iter()
                .find(|(az, _)| *az == pattern)
                .map_or(0.0, |(_, m)| seen(m));
            let own = !unstable || rows.iter().all(|(_, m)| seen(m) <= mine);
            (
                cols,
                if own { share } else { 0.0 },
                unstable && own,
                unstable && !own,
            )
        })
        .collect();
    let mut order: Vec<usize> = (0..modes.len()).collect();
    order.sort_by(|&x, &y| modes[x].1.total_cmp(&modes[y].1));
    let total: f64 = modes.iter().map(|m| m.1).sum();
    let mut dropped = vec![false; modes.len()];
    let mut sum = 0.0;
    for &m in &order {
        if modes[m].2 {
            continue;
        }
        if sum + modes[m].1 > TRUNCATION_TOL * total {
            break;
        }
        sum += modes[m].1;
        dropped[m] = true;
    }
    let assemble = |keep_handed_over: bool| {
        let keep: Vec<usize> = modes
            .iter()
            .zip(&dropped)
            .filter(|(m, d)| if m.3 { keep_handed_over } else { !**d })
            .flat_map(|(m, _)| m.0.clone())
            .collect();
        let (nk, ns) = (keep.len(), s.len());
        // Modal coordinates of the kept modes: W A U restricted (block diagonal up to the
        // eigenvectors' round-off, which is kept: computed, not assumed), fed by W A_RS.
        let ak = w.select_rows(&keep) * &arr * u.select_columns(&keep);
        let mut am = DMatrix::zeros(nk + ns, nk + ns);
        am.view_mut((0, 0), (nk, nk)).copy_from(&ak);
        am.view_mut((0, nk), (nk, ns))
            .copy_from(&wa.select_rows(&keep));
        am.view_mut((nk, nk), (ns, ns))
            .copy_from(&a.select_rows(&s).select_columns(&s));
        let mut bm = DMatrix::zeros(nk + ns, 1);
        bm.view_mut((0, 0), (nk, 1))
            .copy_from(&wb.select_rows(&keep));
        bm.view_mut((nk, 0), (ns, 1)).copy_from(&b.select_rows(&s));
        let mut cm = DMatrix::zeros(1, nk + ns);
        cm.view_mut((0, 0), (1, nk))
            .copy_from(&cu.select_columns(&keep));
        StateSpace::new(
            am,
            bm,
            cm,
            full.d.clone(),
            full.inputs.clone(),
            full.outputs.clone(),
        )
    };
    let n_dropped = dropped
        .iter()
        .zip(&modes)
        .filter(|(d, m)| **d || m.3)
        .count();
    Ok(Truncated {
        model: assemble(false),
        passive: assemble(true),
        kept: modes.len() - n_dropped,
        dropped: n_dropped,
    })
}
