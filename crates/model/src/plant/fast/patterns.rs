//! The pattern transforms between the physical inputs and outputs and the symmetry
//! patterns, and the direct feedthrough.

use super::{N_PIN, N_POUT, PIN_D, PIN_N, PIN_V, POUT_U};
use crate::lti::StateSpace;
use crate::plant::channels::Channels;
use crate::plant::exact::speaker_patterns;
use crate::plant::simd::Isa;
use crate::rig::modal::{act_basis, mic_basis, tube_patterns};
use crate::rig::params::{N_SPEAKERS, N_TUBES};
use nalgebra::DMatrix;

/// Doubles per packed column of a pattern transform (12 padded to whole vectors).
pub(super) fn transform_rows(isa: Isa) -> usize {
    N_TUBES.div_ceil(isa.lanes()) * isa.lanes()
}

/// The pattern bases: `e_tube[k][b]` (tube k in tube pattern b), `e_sp[j][a]` (speaker j in
/// speaker pattern a).
pub(super) fn pattern_bases() -> ([[f64; N_TUBES]; N_TUBES], [[f64; N_SPEAKERS]; N_SPEAKERS]) {
    let mut e_tube = [[0.0; N_TUBES]; N_TUBES];
    for (b, pat) in tube_patterns().into_iter().enumerate() {
        let e = mic_basis(pat);
        for k in 0..N_TUBES {
            e_tube[k][b] = e[k];
        }
    }
    let mut e_sp = [[0.0; N_SPEAKERS]; N_SPEAKERS];
    for (a, pat) in speaker_patterns().into_iter().enumerate() {
        let e = act_basis(pat);
        for j in 0..N_SPEAKERS {
            e_sp[j][a] = e[j];
        }
    }
    (e_tube, e_sp)
}

/// The network's physical channel indices in the pattern layout: inputs `[v, n, d]`,
/// outputs `[p, u_us]` (the network must have these channels and no others).
pub(super) fn channel_indices(
    ss: &StateSpace,
) -> Result<([usize; N_PIN], [usize; N_POUT]), String> {
    let c = Channels::of(ss)?;
    let mut in_idx = [0usize; N_PIN];
    let mut out_idx = [0usize; N_POUT];
    in_idx[PIN_V..PIN_N].copy_from_slice(&c.v_act);
    in_idx[PIN_N..PIN_D].copy_from_slice(&c.noise);
    in_idx[PIN_D..].copy_from_slice(&c.excess);
    out_idx[..POUT_U].copy_from_slice(&c.p_mic);
    out_idx[POUT_U..].copy_from_slice(&c.u_us);
    if in_idx.len() != ss.n_inputs() || out_idx.len() != ss.n_outputs() {
        return Err("unexpected network channels".into());
    }
    Ok((in_idx, out_idx))
}

/// Input columns and output rows of the pattern channels in the symmetry basis.
pub(super) fn pattern_matrices(
    (bt, ct): (&DMatrix<f64>, &DMatrix<f64>),
    (in_idx, out_idx): (&[usize; N_PIN], &[usize; N_POUT]),
    e_tube: &[[f64; N_TUBES]; N_TUBES],
    e_sp: &[[f64; N_SPEAKERS]; N_SPEAKERS],
) -> (DMatrix<f64>, DMatrix<f64>) {
    let n = bt.nrows();
    let mut b_pat = DMatrix::<f64>::zeros(n, N_PIN);
    let mut c_pat = DMatrix::<f64>::zeros(N_POUT, n);
    for a in 0..N_SPEAKERS {
        for j in 0..N_SPEAKERS {
            let col = bt.column(in_idx[PIN_V + j]) * e_sp[j][a];
            b_pat.column_mut(PIN_V + a).axpy(1.0, &col, 1.0);
        }
    }
    for b in 0..N_TUBES {
        for k in 0..N_TUBES {
            let e = e_tube[k][b];
            for base in [PIN_N, PIN_D] {
                let col = bt.column(in_idx[base + k]) * e;
                b_pat.column_mut(base + b).axpy(1.0, &col, 1.0);
            }
            for base in [0, POUT_U] {
                for j in 0..n {
                    c_pat[(base + b, j)] += e * ct[(out_idx[base + k], j)];
                }
            }
        }
    }
    (b_pat, c_pat)
}

/// The direct feedthrough of `p` and of `u_us`: per output kind, `(tube, input, gain)` in
/// the order of the tubes (one flat list each: nested lists cost a pointer chase per output
/// in the step), or one gain per tube when that is its shape ([`DirectFeed`]).
pub(super) fn feedthrough(
    ss: &StateSpace,
    in_idx: &[usize; N_PIN],
    out_idx: &[usize; N_POUT],
) -> Result<Feedthrough, String> {
    let mut feed = [Vec::new(), Vec::new()];
    for (o, &oi) in out_idx.iter().enumerate() {
        let (kind, tube) = (o / N_TUBES, o % N_TUBES);
        for (i, &ii) in in_idx.iter().enumerate() {
            let v = ss.d[(oi, ii)];
            if v != 0.0 {
                if o >= POUT_U && i >= PIN_D {
                    return Err("u_us has direct feedthrough from the dead-zone input".into());
                }
                feed[kind].push((tube, i, v));
            }
        }
    }
    Ok(feed.map(DirectFeed::from_list))
}

/// [`feedthrough`]: `[p, u_us]`.
pub(super) type Feedthrough = [DirectFeed; 2];

/// One output kind's direct feedthrough `y_k += sum_i D_ki u_i`.
#[derive(Clone, Debug, PartialEq)]
pub(super) enum DirectFeed {
    /// Tube `k` from input `base + k` alone, for every tube (the symmetric rig: the noise,
    /// 4e-14 into `p`, -1e-16 into `u_us`): element-wise over whole arrays, which
    /// vectorises (as a list, 24 scalar multiply-adds with two bounds checks each took 216
    /// instructions per step).
    Diagonal { base: usize, gain: [f64; N_TUBES] },
    /// Any other pattern: `(tube, input, gain)` in tube order.
    List(Vec<(usize, usize, f64)>),
}

impl DirectFeed {
    pub(super) fn from_list(list: Vec<(usize, usize, f64)>) -> DirectFeed {
        let base = list.first().map_or(0, |&(_, i, _)| i);
        let diagonal = list.len() == N_TUBES
            && base + N_TUBES <= N_PIN
            && list
                .iter()
                .enumerate()
                .all(|(k, &(t, i, _))| t == k && i == base + k);
        if diagonal {
            DirectFeed::Diagonal {
                base,
                gain: std::array::from_fn(|k| list[k].2),
            }
        } else {
            DirectFeed::List(list)
        }
    }

    /// Whether some output reads one of the `inputs`.
    pub(super) fn reads(&self, inputs: std::ops::Range<usize>) -> bool {
        match self {
            DirectFeed::Diagonal { base, .. } => {
                inputs.start < base + N_TUBES && *base < inputs.end
            }
            DirectFeed::List(l) => l.iter().any(|&(_, i, _)| inputs.contains(&i)),
        }
    }

    /// Adds the feedthrough of the physical inputs `u` to `y` (each output's terms in input
    /// order, as products then sums: the same bits in either shape).
    #[inline(always)]
    pub(super) fn add_to(&self, u: &[f64; N_PIN], y: &mut [f64; N_TUBES]) {
        match self {
            DirectFeed::Diagonal { base, gain } => {
                let u = u[*base..]
                    .first_chunk::<N_TUBES>()
                    .expect("checked at construction");
                for k in 0..N_TUBES {
                    y[k] += gain[k] * u[k];
                }
            }
            DirectFeed::List(l) => {
                for &(k, i, v) in l {
                    y[k] += v * u[i];
                }
            }
        }
    }
}
