//! Fast exact propagation of the rig's linear network: per symmetry block, in modal
//! coordinates. (Per-tube parameters couple tube patterns; their common closure is then one
//! unit, propagated the same way.)
//!
//! In the symmetry coordinates of [`super::exact`] (a real DFT over the tubes and over the
//! speakers) each tube pattern `b` couples only to its annulus modes and, feed-forward, to
//! the states of the speaker pattern that excites those modes. A *unit* is the smallest set
//! of states whose dynamics depend only on themselves and the inputs: tube pattern `b`, its
//! annulus modes and a private copy of the feeding speaker-pattern states. Duplicating a
//! feed-forward subsystem is exact (each copy sees the same input), so every unit evolves on
//! its own. Inputs and outputs are transformed into patterns too (`n_b = e_b^T n`,
//! `d_b = e_b^T d`, `v_a = e_a^T v`; `u_us_k = sum_b e_b[k] u_us_b`), so a unit sees at most
//! three inputs and owns two outputs.
//!
//! Each unit is diagonalised, `A = V diag(lambda) V^-1`, and propagated exactly (zero-order
//! hold) in modal coordinates `q = V^-1 x`: `q <- exp(lambda h) q + phi(lambda h) h V^-1 B u`
//! with `phi(z) = (e^z - 1) / z` (`phi(0) = 1`, the structural zero mode). Complex modes are
//! stored once per conjugate pair (`x = sum 2 Re(v q)` over the pair representatives plus the
//! real modes). A unit whose eigenvector matrix is badly conditioned falls back to the dense
//! matrix exponential.
//!
//! The parts: `partition` splits the network's states into units, `unit` builds them
//! (`modal` and `dense` coefficients), `schedule` packs the units of one shape into
//! lane groups and plans the pass, `build` puts it together and discretises a step size;
//! `patterns` and `inputs` carry values between the physical channels and the patterns,
//! `pass` is the step, `state` the state's forms and `cost` a step's operation and
//! byte counts.

#![allow(clippy::needless_range_loop)]

use super::kernel;
use super::simd::{Isa, Packed, Token};
use crate::lti::eig::eigen;
use crate::lti::sparse::Sparse;
use crate::rig::params::{N_SPEAKERS, N_TUBES};
use nalgebra::{DMatrix, DMatrixView};
use num_complex::Complex64;
use serde::Serialize;

mod build;
mod cost;
mod dense;
mod inputs;
mod modal;
mod partition;
mod pass;
mod patterns;
mod schedule;
mod state;
#[cfg(test)]
mod tests;
mod unit;

use patterns::Feedthrough;
use schedule::{Group, Task};
use unit::{Kind, Unit};

/// Relative size below which a transformed matrix entry is round-off of an exact zero.
const COUPLING_TOL: f64 = 1e-11;
/// Eigenvector matrices with a larger 1-norm condition number use the dense fallback.
pub const MAX_COND: f64 = 1e6;
/// Discretisations kept per unit (the nominal step first).
const CACHE: usize = 4;

/// Pattern input channels: `v_a` (6 speaker patterns), `n_b`, `d_b` (12 tube patterns each).
const PIN_V: usize = 0;
const PIN_N: usize = N_SPEAKERS;
const PIN_D: usize = N_SPEAKERS + N_TUBES;
const N_PIN: usize = N_SPEAKERS + 2 * N_TUBES;
// A unit sees at most every pattern input: the kernel's generic loop holds them all.
const _: () = assert!(N_PIN <= kernel::MAX_GENERIC_IN);
/// Pattern outputs: `p_b`, then `u_us_b`.
const POUT_U: usize = N_TUBES;
const N_POUT: usize = 2 * N_TUBES;

/// Per-unit numbers for reports.
#[derive(Clone, Debug, Serialize)]
pub struct UnitInfo {
    pub states: usize,
    pub inputs: usize,
    pub outputs: usize,
    /// Real modes and conjugate pairs (0, 0 for a dense unit).
    pub real_modes: usize,
    pub complex_pairs: usize,
    /// 1-norm condition number `|V|_1 |V^-1|_1` of the (unit-column, packed real)
    /// eigenvector matrix, the one a dense fallback is decided on ([`MAX_COND`]).
    pub cond: f64,
    /// `||A V - V Lambda||_F / (||A||_F ||V||_F)` over the unit's own states (`NaN` if a
    /// dense unit's matrix has no decomposition at all).
    pub residual: f64,
    pub dense: bool,
}

/// The unit that owns a pattern output, as the initial state reads it.
pub(crate) struct OutputUnit<'a> {
    /// Its index among the units (the outputs of one unit share its modes).
    pub(crate) index: usize,
    /// Its own states (symmetry-basis columns, without the feeder's: an eigenvector of the
    /// unit's own block is zero there, as the feeder does not depend on the unit) and their
    /// state matrix.
    pub(crate) states: &'a [usize],
    pub(crate) a: DMatrixView<'a, f64>,
    /// Its microphone-pattern output rows over those states, and the row of the output
    /// among them.
    pub(crate) rows: DMatrix<f64>,
    pub(crate) at: usize,
    /// If it is modal, the decomposition its propagation uses: eigenvalues (real ones and
    /// the pair representatives, `Im > 0`) and their right eigenvectors over its states.
    pub(crate) modes: Option<(&'a [Complex64], &'a DMatrix<Complex64>)>,
}

/// The fast propagator with its state and the cached pattern outputs of that state.
#[derive(Clone, Debug)]
pub struct FastPropagator {
    units: Vec<Unit>,
    /// Units stepped together in the lanes.
    groups: Vec<Group>,
    /// The units as the step's pass reads them, and their input and output channels.
    tasks: Vec<Task>,
    io: Vec<usize>,
    /// A unit's inputs (scratch of the step).
    u_unit: [f64; N_PIN],
    /// Doubles of a step's coefficients.
    coef_len: usize,
    /// Per step length (the nominal one first, at most [`CACHE`]), the packed coefficients
    /// of every unit, one block after the other (one stream for the step's pass).
    steps: Vec<(f64, Packed)>,
    /// The index in `steps` of the last step length used.
    last: usize,
    /// Every unit's state (modal coordinates, or a dense unit's padded state), packed one
    /// block after the other, and the state before the last step (the step writes out of
    /// place, so that it can be undone by swapping back).
    q: Packed,
    q_prev: Packed,
    /// `y_pat` before the last step.
    y_prev: [f64; N_POUT],
    /// A unit's outputs (scratch of the step).
    y_unit: Vec<f64>,
    /// `x_T = T^T x` (orthogonal symmetry basis, by its columns).
    basis: Sparse<f64>,
    /// `e_sp[j][a]`.
    e_sp: [[f64; N_SPEAKERS]; N_SPEAKERS],
    /// Packed columns (each padded to whole vectors): `e_tube[k][.]` per tube `k` (physical
    /// to tube patterns) and `e_pat[b][.]` per pattern `b` (`e_pat[b][k] = e_tube[k][b]`,
    /// patterns to physical).
    tube_cols: Packed,
    pat_cols: Packed,
    /// Physical inputs `[v (6), n (12), d (12)]` and their patterns.
    u_phys: [f64; N_PIN],
    /// (and a zero, schedule's `NO_CHANNEL`).
    u_pat: [f64; N_PIN + 1],
    /// Pattern outputs of the current state (no feedthrough).
    y_pat: [f64; N_POUT],
    /// Direct feedthrough of `p` and of `u_us` ([`feedthrough`](patterns::feedthrough)).
    feed: Feedthrough,
    /// Which unit owns pattern output `o` and its row there.
    owner: [(usize, usize); N_POUT],
    /// Whether the previous buffers hold the state before the last step.
    undoable: bool,
    /// The dense units that own outputs (none in the symmetric rig).
    dense_owners: Vec<usize>,
    /// Units before this index include every feeder; the step passes over them first, then
    /// over the rest in alternating directions (see [`step`](Self::step)).
    fed_from: usize,
    /// Whether the next step passes over the units after `fed_from` backwards.
    backwards: bool,
    /// The nominal step (the one the groups' noise gains are 1 at).
    dt: f64,
    /// The instruction set of the kernels.
    simd: Token,
    /// Whether `u_us` has feedthrough from the voltages.
    u_us_reads_v: bool,
    /// Whether the inputs the last [`prepare`](Self::prepare) set still hold (nothing it
    /// reads changed since; the plant then does not prepare them again).
    prepared: bool,
}

impl FastPropagator {
    /// The instruction set the modal units run with.
    pub fn isa(&self) -> Isa {
        self.simd.isa()
    }

    /// Per-unit sizes, conditioning and kind.
    pub fn unit_info(&self) -> Vec<UnitInfo> {
        self.units
            .iter()
            .map(|u| {
                let (real, pairs, dense) = match &u.kind {
                    Kind::Modal(m) => {
                        let r = m.lam.iter().filter(|l| l.im == 0.0).count();
                        (r, m.lam.len() - r, false)
                    }
                    Kind::Dense(_) => (0, 0, true),
                };
                UnitInfo {
                    states: u.states.len(),
                    inputs: u.inputs.len(),
                    outputs: u.outputs.len(),
                    real_modes: real,
                    complex_pairs: pairs,
                    cond: u.cond,
                    residual: u.residual().unwrap_or(f64::NAN),
                    dense,
                }
            })
            .collect()
    }

    pub fn unit_sizes(&self) -> Vec<usize> {
        self.units.iter().map(|u| u.states.len()).collect()
    }

    /// The unit owning pattern output `o` ([`OutputUnit`]).
    pub(crate) fn output_unit(&self, o: usize) -> OutputUnit<'_> {
        let index = self.owner[o].0;
        let u = &self.units[index];
        let nr = u.states.len();
        let rows: Vec<usize> = (0..u.outputs.len())
            .filter(|&r| u.outputs[r] < POUT_U)
            .collect();
        let at = rows.iter().position(|&r| u.outputs[r] == o).unwrap_or(0);
        OutputUnit {
            index,
            states: &u.states,
            a: u.a.view((0, 0), (nr, nr)),
            rows: u.c.select_rows(&rows).columns(0, nr).into_owned(),
            at,
            modes: match &u.kind {
                Kind::Modal(m) => Some((&m.lam, &m.v)),
                Kind::Dense(_) => None,
            },
        }
    }

    /// The modes with `lo_hz <= Im lambda / 2 pi <= hi_hz`, each with its eigenvector's
    /// (unit 2-norm) complex amplitude in every tube pattern's pressure `e_b^T p_mic`, in
    /// the order of `tube_patterns()`: from the units' own decompositions (a dense unit is
    /// decomposed here).
    pub fn modes_in_band(
        &self,
        lo_hz: f64,
        hi_hz: f64,
    ) -> Result<Vec<(Complex64, [Complex64; N_TUBES])>, String> {
        let in_band = |l: &Complex64| {
            let f = l.im / (2.0 * std::f64::consts::PI);
            f >= lo_hz && f <= hi_hz
        };
        let mut out = Vec::new();
        for u in &self.units {
            let dense;
            let (lam, v): (&[Complex64], &DMatrix<Complex64>) = match &u.kind {
                Kind::Modal(m) => (&m.lam, &m.v),
                Kind::Dense(_) => {
                    dense = eigen(&u.a)?;
                    (&dense.0, &dense.1)
                }
            };
            for (j, l) in lam.iter().enumerate() {
                if !in_band(l) {
                    continue;
                }
                let mut amp = [Complex64::new(0.0, 0.0); N_TUBES];
                for (r, &o) in u.outputs.iter().enumerate() {
                    if o < POUT_U {
                        amp[o] = (0..v.nrows()).map(|i| v[(i, j)] * u.c[(r, i)]).sum();
                    }
                }
                out.push((*l, amp));
            }
        }
        Ok(out)
    }

    /// Number of states in the symmetry basis.
    pub(crate) fn order(&self) -> usize {
        self.basis.nrows()
    }
}
