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

#![allow(clippy::needless_range_loop)]

use super::exact::{speaker_patterns, tube_pattern_columns, Transformed};
use super::kernel;
use super::simd::{HalfToken, Isa, Kernel, Ops, Packed, Token};
use crate::lti::c2d::c2d_zoh;
use crate::lti::eig::{condition_1, eigen, eigen_packed, inverse, packed_columns, sign_similarity};
use crate::lti::sparse::{sparse_left, sparse_right, Sparse};
use crate::lti::StateSpace;
use crate::rig::modal::{act_basis, mic_basis, tube_patterns};
use crate::rig::network::{self, Network};
use crate::rig::params::{N_SPEAKERS, N_TUBES};
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;
use serde::Serialize;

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

fn find_index(names: &[String], name: &str) -> Result<usize, String> {
    names
        .iter()
        .position(|s| s == name)
        .ok_or(format!("network has no signal {name}"))
}

/// `phi(z) h` with `phi(z) = (e^z - 1) / z`, `z = lambda h`, accurate for small `|z|`.
fn zoh_factor(lam: Complex64, h: f64) -> Complex64 {
    if lam == Complex64::new(0.0, 0.0) {
        return Complex64::new(h, 0.0);
    }
    let (a, b) = (lam.re * h, lam.im * h);
    let s = (0.5 * b).sin();
    let em1 = Complex64::new(a.exp_m1() * b.cos() - 2.0 * s * s, a.exp() * b.sin());
    em1 / lam
}

/// The feeder's states of a modal unit taken from symmetry-basis coordinates.
fn feeder_state(m: &Modal, xt: &DVector<f64>) -> DVector<f64> {
    match &m.feed {
        Some(f) => DVector::from_iterator(f.states.len(), f.states.iter().map(|&s| xt[s])),
        None => DVector::zeros(0),
    }
}

/// A feed-forward subsystem (another unit, dense) that drives a modal unit.
#[derive(Clone, Debug)]
struct ModalFeed {
    unit: usize,
    /// Its states (symmetry-basis columns).
    states: Vec<usize>,
    /// `q = V^-1 x_R - ytil x_F` (representatives x feeder states).
    ytil: DMatrix<Complex64>,
    /// The feeder's contribution to the outputs, `C_R Y`, per output row packed like the
    /// feeder's state (`kernel::Feed`).
    c_feed: Packed,
    /// Where a copy of `c_feed` starts in each step's coefficient stream (after the unit's
    /// own coefficients).
    c_at: usize,
}

#[derive(Clone, Debug)]
struct Modal {
    /// Real eigenvalues and conjugate-pair representatives (`Im > 0`).
    lam: Vec<Complex64>,
    /// Right eigenvectors of the representatives (unit columns), `n x modes`.
    v: DMatrix<Complex64>,
    /// Rows of `V^-1` of the representatives, `modes x n`.
    vinv: DMatrix<Complex64>,
    /// `V^-1 B` rows of the representatives, `modes x inputs`.
    vinv_b: DMatrix<Complex64>,
    /// 1 for real modes, 2 for pairs.
    weight: Vec<f64>,
    /// Output rows in modal coordinates (weight folded in): `y = sum c_re q_re + c_imn q_im`.
    c_re: Vec<Vec<f64>>,
    c_imn: Vec<Vec<f64>>,
    feed: Option<ModalFeed>,
    /// The modal coordinates are `q / scale` (1, or a group member's noise gain at the
    /// nominal step, [`Modal::scale_noise_gain`]); `vinv_b`, `c_re`, `c_imn` and the feed's
    /// `ytil` are those of the scaled coordinates, `v` and `vinv` unit-column eigenvectors.
    scale: Vec<Complex64>,
    shape: kernel::Shape,
    /// Where its coefficients and its modal coordinates start in the propagator's packed
    /// buffers (doubles): its own, or its group's when it is lane `lane.0` of a group of
    /// `lane.1` lanes.
    coef_at: usize,
    q_at: usize,
    lane: Option<(usize, usize)>,
}

/// A modal unit's coefficients per mode: `mu` and per input `g` (re, im).
type ModeCoefficients = ((Vec<f64>, Vec<f64>), (Vec<Vec<f64>>, Vec<Vec<f64>>));

impl Modal {
    /// Its packed coefficients for the step `dt`.
    fn coefficients(&self, dt: f64) -> Packed {
        let ((mu_re, mu_im), (g_re, g_im)) = self.mode_coefficients(dt);
        kernel::pack(
            self.shape,
            (&mu_re, &mu_im),
            (&g_re, &g_im),
            (&self.c_re, &self.c_imn),
        )
    }

    /// Its coefficients per mode for the step `dt`.
    fn mode_coefficients(&self, dt: f64) -> ModeCoefficients {
        let m = self.lam.len();
        let ni = self.vinv_b.ncols();
        let (mut mu_re, mut mu_im) = (vec![0.0; m], vec![0.0; m]);
        let (mut g_re, mut g_im) = (vec![vec![0.0; m]; ni], vec![vec![0.0; m]; ni]);
        for (j, &lam) in self.lam.iter().enumerate() {
            let mu = (lam * dt).exp();
            let f = zoh_factor(lam, dt);
            let real = lam.im == 0.0;
            mu_re[j] = mu.re;
            mu_im[j] = if real { 0.0 } else { mu.im };
            for i in 0..ni {
                let g = f * self.vinv_b[(j, i)];
                g_re[i][j] = g.re;
                g_im[i][j] = if real { 0.0 } else { g.im };
            }
        }
        ((mu_re, mu_im), (g_re, g_im))
    }

    /// Where mode `j`'s real part is in the propagator's state buffer (its imaginary part
    /// is a vector further): in its own chunks, lane `j % lanes` of chunk `j / lanes`, or
    /// in its group's, its lane of row `j`.
    fn mode_at(&self, j: usize) -> usize {
        let l = self.shape.lanes;
        match self.lane {
            None => self.q_at + 2 * (j / l) * l + j % l,
            Some((lane, width)) => self.q_at + 2 * j * width + lane,
        }
    }

    /// Doubles from a mode's real part to its imaginary part.
    fn im_offset(&self) -> usize {
        self.lane.map_or(self.shape.lanes, |(_, width)| width)
    }

    /// Its modes in order: (re, im).
    fn modes<'a>(&'a self, q: &'a [f64]) -> impl Iterator<Item = (f64, f64)> + 'a {
        let l = self.im_offset();
        (0..self.lam.len()).map(move |j| (q[self.mode_at(j)], q[self.mode_at(j) + l]))
    }

    fn set_mode(&self, q: &mut [f64], j: usize, re: f64, im: f64) {
        let at = self.mode_at(j);
        q[at] = re;
        q[at + self.im_offset()] = im;
    }

    /// Block-diagonal union of modal blocks without inputs, outputs and feeders.
    fn merge(parts: Vec<Modal>) -> Modal {
        let n: usize = parts.iter().map(|m| m.v.nrows()).sum();
        let m: usize = parts.iter().map(|m| m.lam.len()).sum();
        let zero = Complex64::new(0.0, 0.0);
        let mut v = DMatrix::from_element(n, m, zero);
        let mut vinv = DMatrix::from_element(m, n, zero);
        let (mut r, mut c) = (0, 0);
        for p in &parts {
            let (pn, pm) = (p.v.nrows(), p.lam.len());
            v.view_mut((r, c), (pn, pm)).copy_from(&p.v);
            vinv.view_mut((c, r), (pm, pn)).copy_from(&p.vinv);
            r += pn;
            c += pm;
        }
        let shape = kernel::Shape::with_lanes(m, 0, 0, parts[0].shape.lanes);
        Modal {
            lam: parts.iter().flat_map(|p| p.lam.clone()).collect(),
            v,
            vinv,
            vinv_b: DMatrix::from_element(m, 0, zero),
            weight: parts.iter().flat_map(|p| p.weight.clone()).collect(),
            c_re: Vec::new(),
            c_imn: Vec::new(),
            feed: None,
            scale: vec![Complex64::new(1.0, 0.0); m],
            shape,
            coef_at: 0,
            q_at: 0,
            lane: None,
        }
    }

    /// `Y~_j x_F` for mode `j`.
    fn feed_term(&self, j: usize, xf: &DVector<f64>) -> Complex64 {
        match &self.feed {
            Some(f) => (0..xf.len()).map(|i| f.ytil[(j, i)] * xf[i]).sum(),
            None => Complex64::new(0.0, 0.0),
        }
    }

    /// Real states of the unit from the modal coordinates in `q` (and the feeder's states).
    fn physical(&self, q: &[f64], xf: &DVector<f64>) -> DVector<f64> {
        let n = self.v.nrows();
        let mut x = DVector::zeros(n);
        for (j, (re, im)) in self.modes(q).enumerate() {
            let q = (Complex64::new(re, im) + self.feed_term(j, xf)) * self.scale[j];
            for i in 0..n {
                x[i] += self.weight[j] * (self.v[(i, j)] * q).re;
            }
        }
        x
    }

    /// Writes the modal coordinates of the states `x` (and the feeder's `xf`) into `q`
    /// (whose padding the caller zeroes).
    fn set_physical(&self, q: &mut [f64], x: &DVector<f64>, xf: &DVector<f64>) {
        for j in 0..self.lam.len() {
            let z: Complex64 = (0..x.len())
                .map(|i| self.vinv[(j, i)] * x[i])
                .sum::<Complex64>()
                / self.scale[j]
                - self.feed_term(j, xf);
            let im = if self.lam[j].im == 0.0 { 0.0 } else { z.im };
            self.set_mode(q, j, z.re, im);
        }
    }

    /// The gains of input `k` at the step `dt` (its [`mode_coefficients`](Self::mode_coefficients)),
    /// if every one is finite and nonzero.
    fn noise_gains(&self, k: usize, dt: f64) -> Option<Vec<Complex64>> {
        let (_, (g_re, g_im)) = self.mode_coefficients(dt);
        let gains: Vec<Complex64> = g_re[k]
            .iter()
            .zip(&g_im[k])
            .map(|(&re, &im)| Complex64::new(re, im))
            .collect();
        gains
            .iter()
            .all(|g| g.is_finite() && g.norm() > 0.0)
            .then_some(gains)
    }

    /// Rescales the modal coordinates by `scale` (`q~ = q / scale`): the input rows divided
    /// by it, the output rows and the feeder term multiplied, so that the states, inputs
    /// and outputs mean what they meant.
    fn scale_noise_gain(&mut self, scale: Vec<Complex64>) {
        for (j, &s) in scale.iter().enumerate() {
            for i in 0..self.vinv_b.ncols() {
                self.vinv_b[(j, i)] /= s;
            }
            if let Some(f) = &mut self.feed {
                for i in 0..f.ytil.ncols() {
                    f.ytil[(j, i)] /= s;
                }
            }
            // y = Re(c q) with c = c_re - i c_imn: c~ = c s.
            for r in 0..self.c_re.len() {
                let c = Complex64::new(self.c_re[r][j], -self.c_imn[r][j]) * s;
                self.c_re[r][j] = c.re;
                self.c_imn[r][j] = -c.im;
            }
        }
        self.scale = scale;
    }
}

/// Gives the members of `g` unit noise gains at the step `dt` when all of theirs are
/// finite and nonzero (then its step adds the noise input instead of reading its gains,
/// a fifth of the coefficients a mode reads in the linear regime); returns whether it did.
fn scale_noise_gains(units: &mut [Unit], g: &Group, dt: f64) -> bool {
    let gains: Option<Vec<Vec<Complex64>>> = g
        .members
        .iter()
        .zip(&g.slots)
        .map(|(&ui, slots)| match (&units[ui].kind, slots[1]) {
            (Kind::Modal(m), Some(k)) => m.noise_gains(k, dt),
            _ => None,
        })
        .collect();
    let Some(gains) = gains else { return false };
    for (&ui, s) in g.members.iter().zip(gains) {
        if let Kind::Modal(m) = &mut units[ui].kind {
            m.scale_noise_gain(s);
        }
    }
    true
}

/// An input slot no channel feeds: the pattern input kept zero after the others.
const NO_CHANNEL: usize = N_PIN;
/// An output lane no unit owns.
const NO_OUTPUT: usize = usize::MAX;

/// Same-shape modal units (the rig's tube units) stepped together, one unit per lane of the
/// vectors and one row of vectors per mode ([`kernel::step_lanes`]): one pass over the rows
/// for all of them, their output sums in the lanes (no sum across the lanes per unit), and
/// their dense feeders stepped in the same lanes ([`kernel::lane_feeders`]).
#[derive(Clone, Debug)]
struct Group {
    /// The member units, in lane order.
    members: Vec<usize>,
    /// Per member, the position among its inputs of each input slot's channel (the slots
    /// by kind: voltage, noise and excess pattern, so that an input that is zero in every
    /// unit, as the voltage and the excess often are, is skipped for the group).
    slots: Vec<[Option<usize>; kernel::LANE_IN]>,
    /// Per member, the dense unit feeding it. The group steps these feeders itself, in its
    /// lanes ([`kernel::lane_feeders`]): a feeder of two members is stepped twice, with the
    /// same arithmetic, so both copies hold its bits.
    feeders: Vec<Option<usize>>,
    modes: usize,
    /// Feeder states (of every member's feeder).
    nf: usize,
    /// Its width: the kernels' lanes, or their half width ([`Isa::half_lanes`]) for a group
    /// that would fill only half of them.
    lanes: usize,
    /// Whether its members' noise gains are 1 at the nominal step ([`scale_noise_gains`]).
    unit_noise: bool,
    coef_at: usize,
    q_at: usize,
}

impl Group {
    fn empty(lanes: usize) -> Group {
        Group {
            members: Vec::new(),
            slots: Vec::new(),
            feeders: Vec::new(),
            modes: 0,
            nf: 0,
            lanes,
            unit_noise: false,
            coef_at: 0,
            q_at: 0,
        }
    }

    /// Doubles of its coefficients: the rows' ([`kernel::lane_vectors`]), then the
    /// feeders' ([`kernel::lane_feeder_vectors`]).
    fn coef_len(&self) -> usize {
        self.rows_len() + kernel::lane_feeder_vectors(self.nf) * self.lanes
    }
    fn rows_len(&self) -> usize {
        kernel::lane_vectors(self.modes, self.nf) * self.lanes
    }
    /// Doubles of its state: the modes' rows (re, im), then the feeders' states.
    fn state_len(&self) -> usize {
        self.modes_len() + self.nf * self.lanes
    }
    fn modes_len(&self) -> usize {
        2 * self.modes * self.lanes
    }

    /// Writes its coefficients for the step `dt` into the step's stream `data` (`dense`:
    /// each dense unit's columns of `[Phi Gamma]` for `dt`, [`Dense::coefficients`]).
    fn pack(&self, units: &[Unit], dense: &[Option<Vec<f64>>], dt: f64, data: &mut [f64]) {
        let (modes, nf, lanes) = (self.modes, self.nf, self.lanes);
        let data = &mut data[self.coef_at..self.coef_at + self.coef_len()];
        for (l, (&ui, slots)) in self.members.iter().zip(&self.slots).enumerate() {
            let Kind::Modal(m) = &units[ui].kind else {
                unreachable!("groups are modal")
            };
            let ((mu_re, mu_im), (g_re, g_im)) = m.mode_coefficients(dt);
            for j in 0..m.lam.len() {
                let mut put = |slot: usize, v: f64| {
                    data[kernel::lane_slot(modes, j, slot) * lanes + l] = v;
                };
                put(0, mu_re[j]);
                put(1, mu_im[j]);
                for (sl, k) in slots.iter().enumerate() {
                    if let Some(k) = *k {
                        put(2 + 2 * sl, g_re[k][j]);
                        put(3 + 2 * sl, g_im[k][j]);
                    }
                }
                for r in 0..kernel::LANE_OUT {
                    put(2 + 2 * kernel::LANE_IN + 2 * r, m.c_re[r][j]);
                    put(3 + 2 * kernel::LANE_IN + 2 * r, m.c_imn[r][j]);
                }
            }
            let Some(f) = &m.feed else { continue };
            let rows_f = f.c_feed.len() / kernel::LANE_OUT;
            for r in 0..kernel::LANE_OUT {
                for i in 0..f.states.len() {
                    let at = kernel::lane_feed_slot(modes, nf, r, i);
                    data[at * lanes + l] = f.c_feed.as_slice()[r * rows_f + i];
                }
            }
            // The feeder's columns of `[Phi Gamma]`, entry (i, j) at vector `j nf + i`.
            let (Kind::Dense(d), Some(cols)) = (&units[f.unit].kind, &dense[f.unit]) else {
                unreachable!("feeders are dense")
            };
            let (rows, at) = (d.rows(), self.rows_len());
            for j in 0..=nf {
                for i in 0..nf {
                    data[at + (j * nf + i) * lanes + l] = cols[j * rows + i];
                }
            }
        }
    }
}

/// The input slot (by kind) of pattern input channel `c`.
fn input_slot(c: usize) -> usize {
    if c < PIN_N {
        0
    } else if c < PIN_D {
        1
    } else {
        2
    }
}

/// Groups of up to `lanes` modal units with two outputs and at most one input of each kind,
/// in unit order, each fed by nothing or by a dense unit with one input and no outputs (of
/// one size in a group: the group steps them in its lanes). A group's rows are its longest
/// member's modes: a shorter member's extra rows, and the lanes of a group not filled, have
/// zero coefficients (their states stay zero and add zero). A last group less than half
/// full is not formed (its padding would cost more than its units' own passes); one that
/// fits in `half` lanes (the kernels' narrower width, if they have one) has that width:
/// twelve tube patterns in 8 + 4 lanes, not in 8 + 8 (a third more coefficients to read).
fn lane_groups(units: &[Unit], lanes: usize, half: Option<usize>) -> Vec<Group> {
    let mut groups = Vec::new();
    let mut open = Group::empty(lanes);
    for (i, u) in units.iter().enumerate() {
        let Kind::Modal(m) = &u.kind else { continue };
        let nf = m.feed.as_ref().map_or(0, |f| f.states.len());
        let feeder = m.feed.as_ref().map(|f| f.unit);
        let feeder_fits = feeder.is_none_or(|f| {
            let fu = &units[f];
            matches!(fu.kind, Kind::Dense(_))
                && fu.inputs.len() == 1
                && fu.outputs.is_empty()
                && (open.nf == 0 || open.nf == nf)
        });
        let mut slots = [None; kernel::LANE_IN];
        let mut fits =
            feeder_fits && u.inputs.len() <= kernel::LANE_IN && u.outputs.len() == kernel::LANE_OUT;
        for (k, &c) in u.inputs.iter().enumerate() {
            let s = input_slot(c);
            fits &= slots[s].is_none();
            slots[s] = Some(k);
        }
        if !fits {
            continue;
        }
        open.members.push(i);
        open.slots.push(slots);
        open.feeders.push(feeder);
        open.modes = open.modes.max(m.lam.len());
        open.nf = open.nf.max(nf);
        if open.members.len() == lanes {
            groups.push(std::mem::replace(&mut open, Group::empty(lanes)));
        }
    }
    let r = open.members.len();
    if let Some(h) = half.filter(|&h| r <= h && 2 * r >= h) {
        open.lanes = h;
        groups.push(open);
    } else if 2 * r >= lanes {
        groups.push(open);
    }
    groups
}

/// A unit's part of the step's pass, as offsets into the propagator's buffers. The pass
/// reads these instead of the units: once the coefficient stream has evicted the units from
/// the L1 cache, each pointer followed from a unit to its box, feeder and index vectors was
/// a cache miss of its own (a dependent chain per unit).
#[derive(Clone, Copy, Debug)]
struct Task {
    /// Its pattern input channels and the pattern outputs it owns: ranges of `io`.
    inputs: (usize, usize),
    outputs: (usize, usize),
    /// Where its coefficients start in the step's stream and its state in the state buffer.
    coef_at: usize,
    q_at: usize,
    kind: TaskKind,
}

#[derive(Clone, Copy, Debug)]
enum TaskKind {
    Modal {
        shape: kernel::Shape,
        feed: Option<FeedAt>,
    },
    /// A dense unit stepped on its own (it has outputs, or feeds a unit outside the groups).
    Dense { n: usize, rows: usize },
    /// A group: its inputs are `LANE_IN` x lanes channels (slot-major, [`NO_CHANNEL`] where
    /// a member has none), then with feeders (`nf > 0`) the lanes' feeder inputs; its
    /// outputs `LANE_OUT` x lanes ([`NO_OUTPUT`] in a lane without a member). `runs[s]`:
    /// the first channel of slot `s` where its lanes read consecutive channels (the noise
    /// and excess patterns of full groups), which the step copies as one vector;
    /// `out_runs[r]` the same for output row `r` (the pattern outputs of full groups).
    Group {
        modes: usize,
        nf: usize,
        lanes: usize,
        runs: [Option<usize>; kernel::LANE_IN],
        out_runs: [Option<usize>; kernel::LANE_OUT],
        /// Its members' noise gains are 1 at the nominal step ([`scale_noise_gains`]).
        unit_noise: bool,
    },
}

/// A modal unit's feeder term: its coefficients in the stream and the feeder's state
/// (earlier in the state buffer than the unit's own: feeders come first).
#[derive(Clone, Copy, Debug)]
struct FeedAt {
    c_at: usize,
    c_len: usize,
    x_at: usize,
    x_len: usize,
}

impl Task {
    /// A group's output channels and runs (`None` for a unit outside the groups).
    fn lane_outputs<'a>(&'a self, io: &'a [usize]) -> Option<LaneOutputs<'a>> {
        match &self.kind {
            TaskKind::Group { out_runs, .. } => Some(LaneOutputs {
                chans: &io[self.outputs.0..][..self.outputs.1],
                runs: out_runs,
            }),
            _ => None,
        }
    }

    /// The feeder term from the coefficient stream and the states `head` before the unit's.
    fn feed<'a>(&self, coef: &'a [f64], head: &'a [f64]) -> Option<kernel::Feed<'a>> {
        match self.kind {
            TaskKind::Modal { feed: Some(f), .. } => Some(kernel::Feed {
                c: &coef[f.c_at..f.c_at + f.c_len],
                x: &head[f.x_at..f.x_at + f.x_len],
            }),
            _ => None,
        }
    }
}

/// A unit's input and output channels appended to `io`: their ranges.
fn unit_io(io: &mut Vec<usize>, u: &Unit) -> ((usize, usize), (usize, usize)) {
    let inputs = (io.len(), u.inputs.len());
    io.extend(&u.inputs);
    let outputs = (io.len(), u.outputs.len());
    io.extend(&u.outputs);
    (inputs, outputs)
}

/// The first of `chans` if they are consecutive channels below `end` (a run the step copies
/// as one vector).
fn run_from(chans: &[usize], end: usize) -> Option<usize> {
    let c0 = chans[0];
    // The bound first: a lane without a member has NO_OUTPUT (usize::MAX), and `c0 + l`
    // must not overflow.
    let below = c0.checked_add(chans.len()).is_some_and(|e| e <= end);
    let run = below && chans.iter().enumerate().all(|(l, &c)| c == c0 + l);
    run.then_some(c0)
}

/// The units' tasks and their input and output channels (laid out already; a group's task
/// in the place of its first member).
fn schedule(units: &[Unit], groups: &[Group]) -> (Vec<Task>, Vec<usize>) {
    let mut io = Vec::new();
    let mut tasks = Vec::new();
    // A unit outside the groups reads its feeder's own state, which comes first.
    let feeder_x = |m: &Modal| {
        m.feed.as_ref().map(|f| {
            let Kind::Dense(d) = &units[f.unit].kind else {
                unreachable!("feeders are dense")
            };
            let at = d
                .x_at
                .expect("a feeder outside the groups has its own state");
            assert!(at + d.rows() <= m.q_at, "feeders come first");
            (at, d.rows())
        })
    };
    // A lane without a member has no channels.
    let pad = |io: &mut Vec<usize>, g: &Group, none: usize| {
        io.extend(std::iter::repeat_n(none, g.lanes - g.members.len()))
    };
    for (i, u) in units.iter().enumerate() {
        let in_group = groups.iter().find(|g| g.members.contains(&i));
        let task = match (&u.kind, in_group) {
            (Kind::Modal(_), Some(g)) if g.members[0] != i => continue,
            (Kind::Modal(_), Some(g)) => {
                let at = io.len();
                for s in 0..kernel::LANE_IN {
                    for (&ui, slots) in g.members.iter().zip(&g.slots) {
                        io.push(slots[s].map_or(NO_CHANNEL, |k| units[ui].inputs[k]));
                    }
                    pad(&mut io, g, NO_CHANNEL);
                }
                if g.nf > 0 {
                    for f in &g.feeders {
                        io.push(f.map_or(NO_CHANNEL, |f| units[f].inputs[0]));
                    }
                    pad(&mut io, g, NO_CHANNEL);
                }
                let inputs = (at, io.len() - at);
                let runs = std::array::from_fn(|s| {
                    run_from(&io[at + s * g.lanes..][..g.lanes], N_PIN + 1)
                });
                let at = io.len();
                for r in 0..kernel::LANE_OUT {
                    io.extend(g.members.iter().map(|&ui| units[ui].outputs[r]));
                    pad(&mut io, g, NO_OUTPUT);
                }
                let outputs = (at, kernel::LANE_OUT * g.lanes);
                let out_runs =
                    std::array::from_fn(|r| run_from(&io[at + r * g.lanes..][..g.lanes], N_POUT));
                Task {
                    inputs,
                    outputs,
                    coef_at: g.coef_at,
                    q_at: g.q_at,
                    kind: TaskKind::Group {
                        modes: g.modes,
                        nf: g.nf,
                        lanes: g.lanes,
                        runs,
                        out_runs,
                        unit_noise: g.unit_noise,
                    },
                }
            }
            (Kind::Modal(m), None) => {
                let feed = m.feed.as_ref().map(|f| {
                    let (x_at, x_len) = feeder_x(m).expect("fed");
                    FeedAt {
                        c_at: f.c_at,
                        c_len: f.c_feed.len(),
                        x_at,
                        x_len,
                    }
                });
                let (inputs, outputs) = unit_io(&mut io, u);
                Task {
                    inputs,
                    outputs,
                    coef_at: m.coef_at,
                    q_at: m.q_at,
                    kind: TaskKind::Modal {
                        shape: m.shape,
                        feed,
                    },
                }
            }
            // Stepped only in the groups' lanes.
            (Kind::Dense(d), _) if d.x_at.is_none() => continue,
            (Kind::Dense(d), _) => {
                let (inputs, outputs) = unit_io(&mut io, u);
                Task {
                    inputs,
                    outputs,
                    coef_at: d.coef_at,
                    q_at: d.x_at.expect("its own state"),
                    kind: TaskKind::Dense {
                        n: d.n(),
                        rows: d.rows(),
                    },
                }
            }
        };
        tasks.push(task);
    }
    (tasks, io)
}

/// Twelve doubles and their padding in vector-aligned storage (a transform's result, or a
/// group's inputs in the lanes).
#[repr(C, align(64))]
struct Row([f64; 16]);

impl Row {
    fn zero() -> Row {
        Row([0.0; 16])
    }
}

#[derive(Clone, Debug)]
struct Dense {
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    c: DMatrix<f64>,
    lanes: usize,
    /// Where its own state (padded like a column: the padding stays zero, as do Phi's
    /// padding rows) and its columns of `[Phi Gamma]` start in the propagator's packed
    /// buffers (doubles), beside the modal units' (so the step's buffer swap covers it too),
    /// if it is stepped on its own: it has outputs, or feeds a unit outside the groups.
    x_at: Option<usize>,
    coef_at: usize,
    /// Where each copy of its state stepped in a group's lanes starts and that group's
    /// lanes (state `i` at `start + i lanes`), one per member it feeds.
    copies: Vec<(usize, usize)>,
}

impl Dense {
    fn new(a: DMatrix<f64>, b: DMatrix<f64>, c: DMatrix<f64>, isa: Isa) -> Dense {
        Dense {
            a,
            b,
            c,
            lanes: isa.lanes(),
            x_at: None,
            coef_at: 0,
            copies: Vec::new(),
        }
    }

    fn n(&self) -> usize {
        self.a.nrows()
    }

    /// Doubles of its padded state (and of each of its columns).
    fn rows(&self) -> usize {
        self.n().div_ceil(self.lanes) * self.lanes
    }

    /// Doubles of its columns of `[Phi Gamma]`.
    fn coef_len(&self) -> usize {
        self.rows() * (self.n() + self.b.ncols())
    }

    /// Its state in the propagator's state buffer (without the padding): its own, or its
    /// first copy in a group's lanes (the copies are equal).
    fn x<'a>(&self, q: &'a [f64]) -> impl Iterator<Item = f64> + 'a {
        let (at, stride) = match self.x_at {
            Some(at) => (at, 1),
            None => self.copies[0],
        };
        (0..self.n()).map(move |i| q[at + i * stride])
    }

    fn set_x(&self, q: &mut [f64], x: &[f64]) {
        let n = self.n();
        if let Some(at) = self.x_at {
            let xp = &mut q[at..at + self.rows()];
            xp.fill(0.0);
            xp[..n].copy_from_slice(x);
        }
        for &(c, lanes) in &self.copies {
            for (i, &v) in x.iter().enumerate() {
                q[c + i * lanes] = v;
            }
        }
    }

    /// Its columns of `[Phi Gamma]` for the step `dt`, each padded to whole vectors.
    fn coefficients(&self, dt: f64) -> Vec<f64> {
        let n = self.n();
        let sys = StateSpace::unnamed(
            self.a.clone(),
            self.b.clone(),
            DMatrix::zeros(0, n),
            DMatrix::zeros(0, self.b.ncols()),
        );
        let d = c2d_zoh(&sys, dt);
        let rows = self.rows();
        let mut cols = vec![0.0; self.coef_len()];
        for (j, col) in d.a.column_iter().chain(d.b.column_iter()).enumerate() {
            cols[j * rows..j * rows + n].copy_from_slice(col.as_slice());
        }
        cols
    }
}

#[derive(Clone, Debug)]
enum Kind {
    Modal(Box<Modal>),
    Dense(Box<Dense>),
}

/// What a unit is built from: its span (own states, then the feeder's), the inputs reaching
/// the span, the outputs it owns, and the span's matrices.
struct UnitSpec {
    span: Vec<usize>,
    nr: usize,
    feeder: Option<usize>,
    inputs: Vec<usize>,
    outputs: Vec<usize>,
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    c: DMatrix<f64>,
    force_dense: bool,
}

/// One independently propagated unit.
#[derive(Clone, Debug)]
struct Unit {
    /// Its states as columns of the symmetry basis.
    states: Vec<usize>,
    /// Pattern input channels reaching it, and the pattern outputs it owns.
    inputs: Vec<usize>,
    outputs: Vec<usize>,
    a: DMatrix<f64>,
    /// Its output rows over its states.
    c: DMatrix<f64>,
    cond: f64,
    residual: f64,
    kind: Kind,
}

impl Unit {
    fn state_len(&self) -> usize {
        match &self.kind {
            Kind::Modal(m) => 2 * m.lam.len(),
            Kind::Dense(d) => d.n(),
        }
    }

    /// A modal unit that nothing drives and nothing reads (an annulus mode no tube pattern
    /// couples to): only its own decay.
    fn is_isolated(&self) -> bool {
        self.inputs.is_empty()
            && self.outputs.is_empty()
            && matches!(&self.kind, Kind::Modal(m) if m.feed.is_none())
    }

    /// One unit of isolated units (block-diagonal), so that they cost one kernel call per
    /// step instead of one each.
    fn merge_isolated(parts: Vec<Unit>) -> Unit {
        let states: Vec<usize> = parts.iter().flat_map(|u| u.states.clone()).collect();
        let n = states.len();
        let mut a = DMatrix::zeros(n, n);
        let mut off = 0;
        let mut modals = Vec::new();
        let (mut cond, mut residual) = (0.0f64, 0.0f64);
        for u in parts {
            let k = u.states.len();
            a.view_mut((off, off), (k, k)).copy_from(&u.a);
            off += k;
            cond = cond.max(u.cond);
            residual = residual.max(u.residual);
            if let Kind::Modal(m) = u.kind {
                modals.push(*m);
            }
        }
        Unit {
            states,
            inputs: Vec::new(),
            outputs: Vec::new(),
            a,
            c: DMatrix::zeros(0, n),
            cond,
            residual,
            kind: Kind::Modal(Box::new(Modal::merge(modals))),
        }
    }
}

/// A unit block's eigenvalues and (unscaled) packed eigenvectors, kept while the units are
/// built.
struct Decomposition {
    a: DMatrix<f64>,
    vals: Vec<Complex64>,
    u: DMatrix<f64>,
}

/// Blocks smaller than this are decomposed without looking for a sign-similar one.
const SHARE_MIN: usize = 16;

/// Relative entry tolerance of a sign-similar block (the rig's cos / sin pattern pairs differ
/// by about 1e-15 of their largest entry).
const SHARE_TOL: f64 = 1e-13;

/// `eigen_packed(a)`, or a decomposition already computed for a block `b` with
/// `a = S b S` (a cos pattern's for its sin partner, [`sign_similarity`]): its eigenvalues
/// and `S u`. Each unit's residual `A U - U Lambda` is still its own (computed from `a`).
fn decompose(
    a: &DMatrix<f64>,
    known: &mut Vec<Decomposition>,
) -> Result<(Vec<Complex64>, DMatrix<f64>), String> {
    if a.nrows() < SHARE_MIN {
        return eigen_packed(a);
    }
    for d in known.iter() {
        if let Some(s) = sign_similarity(&d.a, a, SHARE_TOL) {
            let mut u = d.u.clone();
            for (i, &si) in s.iter().enumerate() {
                u.row_mut(i).scale_mut(si);
            }
            return Ok((d.vals.clone(), u));
        }
    }
    let (vals, u) = eigen_packed(a)?;
    known.push(Decomposition {
        a: a.clone(),
        vals: vals.clone(),
        u: u.clone(),
    });
    Ok((vals, u))
}

/// Replaces the isolated units by one (placed last) and renumbers the references to units.
fn merge_isolated_units(units: Vec<Unit>, owner: &mut [(usize, usize)]) -> Vec<Unit> {
    if units.iter().filter(|u| u.is_isolated()).count() < 2 {
        return units;
    }
    let mut keep = Vec::new();
    let mut isolated = Vec::new();
    let mut new_index = vec![usize::MAX; units.len()];
    for (i, u) in units.into_iter().enumerate() {
        if u.is_isolated() {
            isolated.push(u);
        } else {
            new_index[i] = keep.len();
            keep.push(u);
        }
    }
    for o in owner.iter_mut() {
        o.0 = new_index[o.0];
    }
    for u in &mut keep {
        if let Kind::Modal(m) = &mut u.kind {
            if let Some(f) = &mut m.feed {
                f.unit = new_index[f.unit];
            }
        }
    }
    keep.push(Unit::merge_isolated(isolated));
    keep
}

/// Per-unit numbers for reports.
#[derive(Clone, Debug, Serialize)]
pub struct UnitInfo {
    pub states: usize,
    pub inputs: usize,
    pub outputs: usize,
    /// Real modes and conjugate pairs (0, 0 for a dense unit).
    pub real_modes: usize,
    pub complex_pairs: usize,
    /// 2-norm condition number of the (unit-column) eigenvector matrix.
    pub cond: f64,
    /// `||A V - V Lambda||_F / (||A||_F ||V||_F)`.
    pub residual: f64,
    pub dense: bool,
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
    /// (and a zero, [`NO_CHANNEL`]).
    u_pat: [f64; N_PIN + 1],
    /// Pattern outputs of the current state (no feedthrough).
    y_pat: [f64; N_POUT],
    /// Direct feedthrough of `p` and of `u_us` ([`feedthrough`]).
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

/// Doubles per packed column of a pattern transform (12 padded to whole vectors).
fn transform_rows(isa: Isa) -> usize {
    N_TUBES.div_ceil(isa.lanes()) * isa.lanes()
}

/// The pattern bases: `e_tube[k][b]` (tube k in tube pattern b), `e_sp[j][a]` (speaker j in
/// speaker pattern a).
fn pattern_bases() -> ([[f64; N_TUBES]; N_TUBES], [[f64; N_SPEAKERS]; N_SPEAKERS]) {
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

/// The network's physical channel indices: inputs `[v, n, d]`, outputs `[p, u_us]`.
fn channel_indices(ss: &StateSpace) -> Result<([usize; N_PIN], [usize; N_POUT]), String> {
    let mut in_idx = [0usize; N_PIN];
    let mut out_idx = [0usize; N_POUT];
    for j in 0..N_SPEAKERS {
        in_idx[PIN_V + j] = find_index(&ss.inputs, &network::v_act(&(j + 1).to_string()))?;
    }
    for k in 0..N_TUBES {
        let l = (k + 1).to_string();
        in_idx[PIN_N + k] = find_index(&ss.inputs, &network::noise(&l))?;
        in_idx[PIN_D + k] = find_index(&ss.inputs, &network::excess(&l))?;
        out_idx[k] = find_index(&ss.outputs, &network::p_mic(&l))?;
        out_idx[POUT_U + k] = find_index(&ss.outputs, &network::u_us(&l))?;
    }
    if in_idx.len() != ss.n_inputs() || out_idx.len() != ss.n_outputs() {
        return Err("unexpected network channels".into());
    }
    Ok((in_idx, out_idx))
}

/// Input columns and output rows of the pattern channels in the symmetry basis.
fn pattern_matrices(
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
fn feedthrough(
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
type Feedthrough = [DirectFeed; 2];

/// One output kind's direct feedthrough `y_k += sum_i D_ki u_i`.
#[derive(Clone, Debug, PartialEq)]
enum DirectFeed {
    /// Tube `k` from input `base + k` alone, for every tube (the symmetric rig: the noise,
    /// 4e-14 into `p`, -1e-16 into `u_us`): element-wise over whole arrays, which
    /// vectorises (as a list, 24 scalar multiply-adds with two bounds checks each took 216
    /// instructions per step).
    Diagonal { base: usize, gain: [f64; N_TUBES] },
    /// Any other pattern: `(tube, input, gain)` in tube order.
    List(Vec<(usize, usize, f64)>),
}

impl DirectFeed {
    fn from_list(list: Vec<(usize, usize, f64)>) -> DirectFeed {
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
    fn reads(&self, inputs: std::ops::Range<usize>) -> bool {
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
    fn add_to(&self, u: &[f64; N_PIN], y: &mut [f64; N_TUBES]) {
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

/// The partition of the states into units: the feeders (state sets that drive units but do
/// not depend on them: the speaker-pattern states) and, per unit, its own states with the
/// feeder it reads (if any). Units are the closures of the tube patterns under "depends
/// on" (an asymmetric rig couples patterns: their common closure is one unit), then the
/// closures of what is left.
type Partition = (Vec<Vec<usize>>, Vec<(Vec<usize>, Option<usize>)>);

/// The states reachable from `seed` (itself included) along `edges[i]` (i to each listed j).
fn reachable(seed: &[usize], edges: &[Vec<usize>]) -> Vec<bool> {
    let mut inside = vec![false; edges.len()];
    let mut stack = seed.to_vec();
    for &s in seed {
        inside[s] = true;
    }
    while let Some(i) = stack.pop() {
        for &j in &edges[i] {
            if !inside[j] {
                inside[j] = true;
                stack.push(j);
            }
        }
    }
    inside
}

/// For each pattern output, the unit computing it and its row there.
type Owners = [(usize, usize); N_POUT];

/// `at[s, s]` (rows and columns in the order of `s`), dense.
fn block(at: &Sparse<f64>, s: &[usize]) -> DMatrix<f64> {
    let mut local = vec![usize::MAX; at.nrows()];
    for (k, &i) in s.iter().enumerate() {
        local[i] = k;
    }
    let mut a = DMatrix::zeros(s.len(), s.len());
    for (j, &sj) in s.iter().enumerate() {
        for &(i, v) in at.column(sj) {
            if local[i] != usize::MAX {
                a[(local[i], j)] = v;
            }
        }
    }
    a
}

fn unit_partition(net: &Network, at: &Sparse<f64>) -> Result<Partition, String> {
    let n = at.nrows();
    let amax = at.amax();
    // Down the columns (the storage order): each row's list still ascends.
    let mut deps: Vec<Vec<usize>> = vec![Vec::new(); n];
    for j in 0..n {
        for &(i, v) in at.column(j) {
            if i != j && v.abs() > COUPLING_TOL * amax {
                deps[i].push(j);
            }
        }
    }
    let mut dependents: Vec<Vec<usize>> = vec![Vec::new(); n];
    for (i, d) in deps.iter().enumerate() {
        for &j in d {
            dependents[j].push(i);
        }
    }
    let closure = |seed: &[usize]| -> Vec<usize> {
        let inside = reachable(seed, &deps);
        (0..n).filter(|&i| inside[i]).collect()
    };
    // Tube pattern b: its closure S_b splits into the feeder F_b (states that do not
    // depend on the pattern: the speaker-pattern states) and the rest R_b.
    let mut feeders: Vec<Vec<usize>> = Vec::new();
    let mut specs: Vec<(Vec<usize>, Option<usize>)> = Vec::new();
    let mut covered = vec![false; n];
    let mut closures: Vec<Vec<usize>> = Vec::new();
    for seed in tube_pattern_columns(net) {
        let s = closure(&seed);
        if closures.contains(&s) {
            continue;
        }
        closures.push(s.clone());
        // The states that reach the pattern (itself included): one search backwards along
        // "depends on" from the seed (not a closure per state: quadratic in a coupled unit).
        let reaches = reachable(&seed, &dependents);
        let (r, f): (Vec<usize>, Vec<usize>) = s.iter().partition(|&&i| reaches[i]);
        for &i in &s {
            covered[i] = true;
        }
        let fi = if f.is_empty() {
            None
        } else if let Some(k) = feeders.iter().position(|x| *x == f) {
            Some(k)
        } else {
            feeders.push(f);
            Some(feeders.len() - 1)
        };
        specs.push((r, fi));
    }
    for i in 0..n {
        if !covered[i] {
            let s = closure(&[i]);
            for &j in &s {
                covered[j] = true;
            }
            specs.push((s, None));
        }
    }
    let total: usize = feeders.iter().map(|s| s.len()).sum::<usize>()
        + specs.iter().map(|s| s.0.len()).sum::<usize>();
    if total > n + n / 2 {
        return Err(format!(
            "the units overlap too much ({total} states for {n}): not a symmetric rig"
        ));
    }
    Ok((feeders, specs))
}

/// One group's step, in the lanes of the operations it runs with (its width).
struct GroupStep<'a> {
    modes: usize,
    nf: usize,
    /// Its input channels (slot-major, then the feeders'), and its output channels.
    chans: &'a [usize],
    /// Slots whose lanes read consecutive channels, from their first ([`TaskKind::Group`]).
    runs: [Option<usize>; kernel::LANE_IN],
    /// Whether the noise slot's gains are 1 in this step (the nominal one of a group with
    /// [`TaskKind::Group::unit_noise`]): added, not read.
    unit_noise: bool,
    outs: LaneOutputs<'a>,
    u_pat: &'a [f64; N_PIN + 1],
    /// Its coefficients and its state before the step (from their starts on), its new state.
    coef: &'a [f64],
    q0: &'a [f64],
    q: &'a mut [f64],
    y_pat: &'a mut [f64; N_POUT],
}

impl Kernel for GroupStep<'_> {
    type Output = ();
    #[inline(always)]
    fn run<O: Ops>(self, o: O) {
        let (modes, nf, lanes) = (self.modes, self.nf, O::LANES);
        let mut lane = Row::zero();
        // The inputs per slot in the lanes; a slot is skipped if it is zero in every lane.
        let (mut u, mut mask) = ([o.splat(0.0); kernel::LANE_IN], 0);
        // Slices of constant lengths (the loops unroll).
        let chans = &self.chans[..kernel::LANE_IN * lanes];
        for (s, chans) in chans.chunks_exact(lanes).enumerate() {
            let lane = &mut lane.0[..lanes];
            match self.runs[s] {
                // One copy (a vector load and store) instead of a load and store per lane.
                Some(c0) => lane.copy_from_slice(&self.u_pat[c0..c0 + lanes]),
                None => {
                    for (v, &c) in lane.iter_mut().zip(chans) {
                        *v = self.u_pat[c];
                    }
                }
            }
            // Nonzero (NaN too) in some lane: the bits without the sign, or-ed.
            let any = lane.iter().fold(0, |a, v| a | (v.to_bits() << 1)) != 0;
            if any {
                mask |= 1 << s;
                u[s] = O::vectors(lane)[0];
            }
        }
        let n = kernel::lane_vectors(modes, nf) * lanes;
        let (len, lf) = (2 * modes * lanes, nf * lanes);
        let (coef, q0) = (self.coef, &self.q0[..len + lf]);
        let (q, x) = self.q[..len + lf].split_at_mut(len);
        // The feeders first (the rows' output sums read their new state).
        if nf > 0 {
            let feeder_chans = &self.chans[kernel::LANE_IN * lanes..][..lanes];
            for (v, &c) in lane.0.iter_mut().zip(feeder_chans) {
                *v = self.u_pat[c];
            }
            let uf = O::vectors(&lane.0[..lanes])[0];
            let cols = &coef[n..n + kernel::lane_feeder_vectors(nf) * lanes];
            let (cols, x0) = (O::vectors(cols), O::vectors(&q0[len..]));
            kernel::lane_feeders(o, cols, x0, uf, O::vectors_mut(x));
        }
        let y = kernel::step_lanes(
            o,
            modes,
            &coef[..n],
            (&u, mask, self.unit_noise),
            &q0[..len],
            q,
            O::vectors(x),
        );
        scatter_lanes::<O>(&y, self.outs, self.y_pat);
    }
}

/// A group's output channels (`LANE_OUT` x lanes) and the rows that are runs
/// ([`TaskKind::Group`]'s `out_runs`).
#[derive(Clone, Copy)]
struct LaneOutputs<'a> {
    chans: &'a [usize],
    /// By reference: read only after the group's rows (by value, it took registers from
    /// the rows' loop, which then reloaded a pointer from the stack in every row).
    runs: &'a [Option<usize>; kernel::LANE_OUT],
}

/// A group's output rows in the lanes into the pattern outputs (a lane without a member has
/// none). A row whose lanes go to consecutive outputs is stored as one vector: lane by lane,
/// with a check of the channel and of its bound, the stores took 225 instructions per step
/// (AVX2), against the rows' 2,500.
#[inline(always)]
fn scatter_lanes<O: Ops>(
    y: &[O::V; kernel::LANE_OUT],
    outs: LaneOutputs,
    y_pat: &mut [f64; N_POUT],
) {
    // An index loop over the constant `LANE_OUT` (it unrolls; a zip of the rows, channels
    // and runs was kept as an iterator in memory).
    for r in 0..kernel::LANE_OUT {
        let y = O::lanes(&y[r]);
        match outs.runs[r] {
            Some(c0) => y_pat[c0..c0 + O::LANES].copy_from_slice(y),
            None => {
                for (&v, &c) in y.iter().zip(&outs.chans[r * O::LANES..][..O::LANES]) {
                    if c != NO_OUTPUT {
                        y_pat[c] = v;
                    }
                }
            }
        }
    }
}

/// Runs a group's kernel at the group's width: the level's own, or its half width (a
/// call into that level's context, [`HalfToken`]).
#[inline(always)]
fn at_width<O: Ops, K: Kernel<Output = ()>>(o: O, lanes: usize, half: Option<HalfToken>, k: K) {
    if lanes == O::LANES {
        k.run(o);
    } else {
        half.expect("a level with a half width").run(k);
    }
}

/// One group's outputs from its state, in the lanes of the operations it runs with.
struct GroupOutputs<'a> {
    modes: usize,
    nf: usize,
    outs: LaneOutputs<'a>,
    coef: &'a [f64],
    q: &'a [f64],
    y_pat: &'a mut [f64; N_POUT],
}

impl Kernel for GroupOutputs<'_> {
    type Output = ();
    #[inline(always)]
    fn run<O: Ops>(self, o: O) {
        let (modes, nf, lanes) = (self.modes, self.nf, O::LANES);
        let len = 2 * modes * lanes;
        let x = O::vectors(&self.q[len..len + nf * lanes]);
        let n = kernel::lane_vectors(modes, nf) * lanes;
        let y = kernel::outputs_lanes(o, modes, &self.coef[..n], &self.q[..len], x);
        scatter_lanes::<O>(&y, self.outs, self.y_pat);
    }
}

impl FastPropagator {
    /// Decomposes the network and prepares the step `dt`, for this process's instruction
    /// set ([`Isa::selected`]).
    pub fn new(net: &Network, dt: f64) -> Result<Self, String> {
        Self::with_isa(net, dt, Isa::selected())
    }

    /// Like [`new`](Self::new) with a given instruction set (for comparisons between sets:
    /// results differ between them in the last bits); an error if the CPU lacks it.
    pub fn with_isa(net: &Network, dt: f64, isa: Isa) -> Result<Self, String> {
        let simd = isa
            .token()
            .ok_or(format!("this CPU does not run {}", isa.name()))?;
        let ss = &net.ss;
        let Transformed { t, at, bt, ct } = Transformed::of(net);
        let (e_tube, e_sp) = pattern_bases();
        let (in_idx, out_idx) = channel_indices(ss)?;
        let (b_pat, c_pat) = pattern_matrices((&bt, &ct), (&in_idx, &out_idx), &e_tube, &e_sp);
        let feed = feedthrough(ss, &in_idx, &out_idx)?;
        let (feeders, specs) = unit_partition(net, &at)?;
        let (mut units, owner) = Self::units(&at, &b_pat, &c_pat, feeders, specs, simd)?;
        // The units' places in the packed buffers (in unit order: feeders first), a group's
        // where its first member is.
        let mut groups = lane_groups(&units, isa.lanes(), isa.half_lanes());
        for g in &mut groups {
            g.unit_noise = scale_noise_gains(&mut units, g, dt);
        }
        // A dense unit is stepped on its own unless it only feeds group members (which step
        // it in their lanes) and has no outputs.
        let grouped = |k: usize| groups.iter().any(|g| g.members.contains(&k));
        let feeds = |i: usize, k: usize| matches!(&units[k].kind, Kind::Modal(m) if m.feed.as_ref().is_some_and(|f| f.unit == i));
        let own: Vec<bool> = (0..units.len())
            .map(|i| {
                let mut fed = (0..units.len()).filter(|&k| feeds(i, k)).peekable();
                !units[i].outputs.is_empty() || fed.peek().is_none() || !fed.all(grouped)
            })
            .collect();
        let (mut coef_len, mut q_len, mut max_out) = (0, 0, 0);
        for (i, u) in units.iter_mut().enumerate() {
            let member = groups
                .iter_mut()
                .find_map(|g| g.members.iter().position(|&m| m == i).map(|l| (g, l)));
            match &mut u.kind {
                Kind::Modal(m) if member.is_some() => {
                    let (g, lane) = member.expect("a member");
                    if lane == 0 {
                        g.coef_at = coef_len;
                        g.q_at = q_len;
                        coef_len += g.coef_len();
                        q_len += g.state_len();
                    }
                    m.coef_at = g.coef_at;
                    m.q_at = g.q_at;
                    m.lane = Some((lane, g.lanes));
                }
                Kind::Modal(m) => {
                    m.coef_at = coef_len;
                    m.q_at = q_len;
                    coef_len += m.shape.coef_len();
                    q_len += m.shape.state_len();
                    if let Some(f) = &mut m.feed {
                        f.c_at = coef_len;
                        coef_len += f.c_feed.len();
                    }
                }
                Kind::Dense(d) if own[i] => {
                    d.coef_at = coef_len;
                    d.x_at = Some(q_len);
                    coef_len += d.coef_len();
                    q_len += d.rows();
                }
                Kind::Dense(_) => {}
            }
            max_out = max_out.max(u.outputs.len());
        }
        for g in &groups {
            for (l, f) in g.feeders.iter().enumerate() {
                if let Some(f) = *f {
                    if let Kind::Dense(d) = &mut units[f].kind {
                        d.copies.push((g.q_at + g.modes_len() + l, g.lanes));
                    }
                }
            }
        }
        let (tasks, io) = schedule(&units, &groups);
        let rows = transform_rows(isa);
        let mut tube_cols = Packed::zeros(N_TUBES * rows);
        let mut pat_cols = Packed::zeros(N_TUBES * rows);
        for k in 0..N_TUBES {
            for b in 0..N_TUBES {
                tube_cols.as_mut_slice()[k * rows + b] = e_tube[k][b];
                pat_cols.as_mut_slice()[b * rows + k] = e_tube[k][b];
            }
        }
        // The dense tasks (feeders among them) come first.
        let fed_from = tasks
            .iter()
            .rposition(|t| matches!(t.kind, TaskKind::Dense { .. }))
            .map_or(0, |t| t + 1);
        let u_us_reads_v = feed[1].reads(PIN_V..PIN_N);
        let dense_owners = (0..units.len())
            .filter(|&i| matches!(units[i].kind, Kind::Dense(_)) && !units[i].outputs.is_empty())
            .collect();
        let mut p = FastPropagator {
            units,
            groups,
            tasks,
            io,
            u_unit: [0.0; N_PIN],
            coef_len,
            steps: Vec::new(),
            last: 0,
            q: Packed::zeros(q_len),
            q_prev: Packed::zeros(q_len),
            y_prev: [0.0; N_POUT],
            y_unit: vec![0.0; max_out],
            basis: t,
            e_sp,
            tube_cols,
            pat_cols,
            u_phys: [0.0; N_PIN],
            u_pat: [0.0; N_PIN + 1],
            y_pat: [0.0; N_POUT],
            feed,
            owner,
            undoable: false,
            dense_owners,
            fed_from,
            backwards: false,
            dt,
            simd,
            u_us_reads_v,
            prepared: false,
        };
        p.discretised(dt);
        p.refresh_outputs();
        Ok(p)
    }

    /// The units of a partition, each with its inputs and the outputs it owns (every
    /// pattern output lies inside exactly one unit), isolated ones merged into one.
    fn units(
        at: &Sparse<f64>,
        b_pat: &DMatrix<f64>,
        c_pat: &DMatrix<f64>,
        feeders: Vec<Vec<usize>>,
        specs: Vec<(Vec<usize>, Option<usize>)>,
        simd: Token,
    ) -> Result<(Vec<Unit>, Owners), String> {
        let n = at.nrows();
        let bmax = b_pat.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let cmax = c_pat.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let mut owner = [(usize::MAX, 0usize); N_POUT];
        let mut units: Vec<Unit> = Vec::new();
        let n_feed = feeders.len();
        let all: Vec<(Vec<usize>, Option<usize>, bool)> = feeders
            .into_iter()
            .map(|f| (f, None, true))
            .chain(specs.into_iter().map(|(r, f)| (r, f, false)))
            .collect();
        let feeder_states: Vec<Vec<usize>> = all[..n_feed].iter().map(|x| x.0.clone()).collect();
        let mut known = Vec::new();
        for (ui, (r, fi, is_feeder)) in all.into_iter().enumerate() {
            let nr = r.len();
            let mut s = r;
            if let Some(f) = fi {
                s.extend(&feeder_states[f]);
            }
            let a = block(at, &s);
            let bs = b_pat.select_rows(&s);
            let inputs: Vec<usize> = (0..N_PIN)
                .filter(|&j| bs.column(j).iter().any(|v| v.abs() > COUPLING_TOL * bmax))
                .collect();
            let b = bs.select_columns(&inputs);
            let mut inside = vec![false; n];
            for &i in &s[..nr] {
                inside[i] = true;
            }
            let mut outputs = Vec::new();
            for o in 0..N_POUT {
                if owner[o].0 != usize::MAX {
                    continue;
                }
                let support: Vec<usize> = (0..n)
                    .filter(|&j| c_pat[(o, j)].abs() > COUPLING_TOL * cmax)
                    .collect();
                if !support.is_empty() && support.iter().all(|&j| inside[j]) {
                    owner[o] = (ui, outputs.len());
                    outputs.push(o);
                }
            }
            let c = c_pat.select_rows(&outputs).select_columns(&s);
            let spec = UnitSpec {
                span: s,
                nr,
                feeder: fi,
                inputs,
                outputs,
                a,
                b,
                c,
                force_dense: is_feeder,
            };
            units.push(Self::unit(spec, simd, &mut known)?);
        }
        if let Some(o) = owner.iter().position(|o| o.0 == usize::MAX) {
            return Err(format!("pattern output {o} is not inside one unit"));
        }
        let units = merge_isolated_units(units, &mut owner);
        Ok((units, owner))
    }

    fn unit(spec: UnitSpec, simd: Token, known: &mut Vec<Decomposition>) -> Result<Unit, String> {
        let UnitSpec {
            span,
            nr,
            feeder,
            inputs,
            outputs,
            a,
            b,
            c,
            force_dense,
        } = spec;
        let arr = a.view((0, 0), (nr, nr)).into_owned();
        // Real arithmetic on the packed eigenvectors throughout: the inverse, the residual
        // and the condition number cost a quarter of their complex counterparts.
        let (vals, mut u) = decompose(&arr, known)?;
        let cols = packed_columns(&vals);
        for &(j, pair) in &cols {
            let nrm = match pair {
                None => u.column(j).norm(),
                Some(k) => u.column(j).norm().hypot(u.column(k).norm()),
            };
            if nrm > 0.0 {
                u.column_mut(j).unscale_mut(nrm);
                if let Some(k) = pair {
                    u.column_mut(k).unscale_mut(nrm);
                }
            }
        }
        let w = inverse(&u);
        let cond = w.as_ref().map_or(f64::INFINITY, |w| condition_1(&u, w));
        // A U - U Lambda_R, the pairs' 2x2 blocks [a b; -b a] applied column-wise (A is
        // sparse: a few percent of a coupled unit's entries).
        let mut r = sparse_left(&arr, &u);
        for &(j, pair) in &cols {
            let l = vals[j];
            match pair {
                None => r.column_mut(j).axpy(-l.re, &u.column(j), 1.0),
                Some(k) => {
                    r.column_mut(j).axpy(-l.re, &u.column(j), 1.0);
                    r.column_mut(j).axpy(l.im, &u.column(k), 1.0);
                    r.column_mut(k).axpy(-l.im, &u.column(j), 1.0);
                    r.column_mut(k).axpy(-l.re, &u.column(k), 1.0);
                }
            }
        }
        let resid = r.norm() / (arr.norm() * u.norm());
        let real_ok = cols
            .iter()
            .all(|&(j, pair)| pair.is_some() || vals[j].im == 0.0);
        let w = w.filter(|_| !force_dense && cond <= MAX_COND && real_ok);
        let cplx = |m: DMatrix<f64>| m.map(|x| Complex64::new(x, 0.0));
        let modal = w.and_then(|w| {
            // The representative of a pair is the member with Im > 0: with s = sign(Im
            // lambda_j), v = u_j + i s u_k and its row of V^-1 is (w_j - i s w_k) / 2, so
            // that x = sum_real u q + sum_pairs 2 Re(v q).
            let m = cols.len();
            let mut lam = Vec::with_capacity(m);
            let mut v = DMatrix::zeros(nr, m);
            let mut vinv = DMatrix::zeros(m, nr);
            for (r, &(j, pair)) in cols.iter().enumerate() {
                match pair {
                    None => {
                        lam.push(vals[j]);
                        for i in 0..nr {
                            v[(i, r)] = Complex64::new(u[(i, j)], 0.0);
                            vinv[(r, i)] = Complex64::new(w[(j, i)], 0.0);
                        }
                    }
                    Some(k) => {
                        let sg = vals[j].im.signum();
                        lam.push(Complex64::new(vals[j].re, vals[j].im.abs()));
                        for i in 0..nr {
                            v[(i, r)] = Complex64::new(u[(i, j)], sg * u[(i, k)]);
                            vinv[(r, i)] = Complex64::new(0.5 * w[(j, i)], -0.5 * sg * w[(k, i)]);
                        }
                    }
                }
            }
            let weight: Vec<f64> = lam
                .iter()
                .map(|l| if l.im == 0.0 { 1.0 } else { 2.0 })
                .collect();
            let nf = span.len() - nr;
            let mut vinv_b = sparse_right(&vinv, &b.rows(0, nr));
            let cv = sparse_left(&c.columns(0, nr), &v);
            let mut feed = None;
            if let Some(fu) = feeder {
                // Sylvester: q = V^-1 x_R - Y~ x_F decouples R from F when
                // Y~_j (lambda_j I - A_FF) = -(V^-1 A_RF)_j.
                let aff = cplx(a.view((nr, nr), (nf, nf)).into_owned());
                let rhs = sparse_right(&vinv, &a.view((0, nr), (nr, nf)));
                let mut ytil = DMatrix::zeros(m, nf);
                for j in 0..m {
                    let mt = (DMatrix::identity(nf, nf) * lam[j] - &aff).transpose();
                    let r = -rhs.row(j).transpose();
                    let y = mt.lu().solve(&r)?;
                    ytil.row_mut(j).copy_from(&y.transpose());
                }
                vinv_b -= sparse_right(&ytil, &b.rows(nr, nf));
                let rows_f = nf.div_ceil(simd.isa().lanes()) * simd.isa().lanes();
                let mut c_feed = Packed::zeros(outputs.len() * rows_f);
                for o in 0..outputs.len() {
                    for i in 0..nf {
                        c_feed.as_mut_slice()[o * rows_f + i] = (0..m)
                            .map(|j| weight[j] * (cv[(o, j)] * ytil[(j, i)]).re)
                            .sum();
                    }
                }
                feed = Some(ModalFeed {
                    unit: fu,
                    states: span[nr..].to_vec(),
                    ytil,
                    c_feed,
                    c_at: 0,
                });
            }
            let c_re = (0..outputs.len())
                .map(|o| (0..m).map(|j| weight[j] * cv[(o, j)].re).collect())
                .collect();
            let c_imn = (0..outputs.len())
                .map(|o| {
                    (0..m)
                        .map(|j| {
                            if lam[j].im == 0.0 {
                                0.0
                            } else {
                                -weight[j] * cv[(o, j)].im
                            }
                        })
                        .collect()
                })
                .collect();
            let shape = kernel::Shape::new(m, vinv_b.ncols(), outputs.len(), simd.isa());
            let md = Modal {
                scale: vec![Complex64::new(1.0, 0.0); lam.len()],
                lam,
                v,
                vinv,
                vinv_b,
                weight,
                c_re,
                c_imn,
                feed,
                shape,
                coef_at: 0,
                q_at: 0,
                lane: None,
            };
            Some(md)
        });
        let (states, kind) = match modal {
            Some(md) => (span[..nr].to_vec(), Kind::Modal(Box::new(md))),
            None => {
                // Dense over the whole span (its own copy of any feeder states).
                let d = Dense::new(a.clone(), b.clone(), c.clone(), simd.isa());
                (span.clone(), Kind::Dense(Box::new(d)))
            }
        };
        Ok(Unit {
            states,
            inputs,
            outputs,
            a,
            c,
            cond,
            residual: resid,
            kind,
        })
    }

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
                    residual: u.residual,
                    dense,
                }
            })
            .collect()
    }

    pub fn unit_sizes(&self) -> Vec<usize> {
        self.units.iter().map(|u| u.states.len()).collect()
    }

    /// Speaker voltages, held until changed.
    pub fn set_voltages(&mut self, v: &[f64; N_SPEAKERS]) {
        let old = &self.u_phys[PIN_V..PIN_V + N_SPEAKERS];
        if old.iter().zip(v).all(|(a, b)| a.to_bits() == b.to_bits()) {
            return;
        }
        if self.u_us_reads_v {
            self.prepared = false;
        }
        self.u_phys[PIN_V..PIN_V + N_SPEAKERS].copy_from_slice(v);
        for a in 0..N_SPEAKERS {
            self.u_pat[PIN_V + a] = (0..N_SPEAKERS).map(|j| self.e_sp[j][a] * v[j]).sum();
        }
    }

    /// Tube-pattern inputs from physical ones: `x_b = sum_k e_tube[k][b] x_k`.
    #[inline(always)]
    fn set_tube_inputs_with<O: Ops>(&mut self, o: O, base: usize, x: &[f64; N_TUBES]) {
        self.u_phys[base..base + N_TUBES].copy_from_slice(x);
        let mut acc = Row::zero();
        if x.iter().any(|&v| v != 0.0) {
            let rows = self.tube_cols.len() / N_TUBES;
            kernel::combine_with(o, self.tube_cols.as_slice(), x, &[], &mut acc.0[..rows]);
        }
        self.u_pat[base..base + N_TUBES].copy_from_slice(&acc.0[..N_TUBES]);
    }

    /// Physical outputs (`base` 0: `p_mic`, `POUT_U`: `u_us`) with feedthrough:
    /// `y_k = sum_b e_pat[b][k] y_b + D u`.
    #[inline(always)]
    fn outputs_with<O: Ops>(&self, o: O, base: usize, y: &mut [f64; N_TUBES]) {
        let mut acc = Row::zero();
        let rows = self.pat_cols.len() / N_TUBES;
        let yb = &self.y_pat[base..base + N_TUBES];
        kernel::combine_with(o, self.pat_cols.as_slice(), yb, &[], &mut acc.0[..rows]);
        y.copy_from_slice(&acc.0[..N_TUBES]);
        self.feed[usize::from(base == POUT_U)].add_to(&self.u_phys, y);
    }

    /// Sets the noise, computes `u_us` (with zero excess) and sets the dead-zone excess.
    pub fn prepare(&mut self, noise: &[f64], u_sat: f64, u_us: &mut [f64; N_TUBES]) {
        let noise = noise
            .first_chunk::<N_TUBES>()
            .expect("a noise value per tube");
        struct Run<'a> {
            p: &'a mut FastPropagator,
            noise: &'a [f64; N_TUBES],
            u_sat: f64,
            u_us: &'a mut [f64; N_TUBES],
        }
        impl Kernel for Run<'_> {
            type Output = ();
            #[inline(always)]
            fn run<O: Ops>(self, o: O) {
                self.p.set_tube_inputs_with(o, PIN_N, self.noise);
                // u_us has no feedthrough from the excess (checked at construction), so the
                // previous excess may stay set while u_us is evaluated.
                self.p.outputs_with(o, POUT_U, self.u_us);
                let s = self.u_sat;
                let d = self.u_us.map(|uu| uu - uu.clamp(-s, s));
                self.p.set_tube_inputs_with(o, PIN_D, &d);
            }
        }
        let simd = self.simd;
        simd.run(Run {
            p: self,
            noise,
            u_sat,
            u_us,
        });
        self.prepared = true;
    }

    /// Whether the inputs [`prepare`](Self::prepare) set still hold (nothing they depend
    /// on changed since).
    pub fn is_prepared(&self) -> bool {
        self.prepared
    }

    /// Microphone pressures with the current inputs.
    pub fn p_mic(&self, p: &mut [f64; N_TUBES]) {
        struct Run<'a>(&'a FastPropagator, &'a mut [f64; N_TUBES]);
        impl Kernel for Run<'_> {
            type Output = ();
            #[inline(always)]
            fn run<O: Ops>(self, o: O) {
                self.0.outputs_with(o, 0, self.1)
            }
        }
        self.simd.run(Run(self, p));
    }

    /// The discretisation index of `dt` (computed for every unit if new).
    fn discretised(&mut self, dt: f64) -> usize {
        if self.steps.get(self.last).is_some_and(|s| s.0 == dt) {
            return self.last;
        }
        if let Some(k) = self.steps.iter().position(|s| s.0 == dt) {
            self.last = k;
            return k;
        }
        let mut coef = Packed::zeros(self.coef_len);
        let data = coef.as_mut_slice();
        // Each dense unit's columns once, whether it is stepped on its own or in the lanes
        // of the members it feeds (or both).
        let dense: Vec<Option<Vec<f64>>> = self
            .units
            .iter()
            .map(|u| match &u.kind {
                Kind::Dense(d) => Some(d.coefficients(dt)),
                Kind::Modal(_) => None,
            })
            .collect();
        for g in &self.groups {
            g.pack(&self.units, &dense, dt, data);
        }
        for (u, cols) in self.units.iter().zip(&dense) {
            match &u.kind {
                Kind::Modal(m) if m.lane.is_some() => {}
                Kind::Modal(m) => {
                    let c = m.coefficients(dt);
                    data[m.coef_at..m.coef_at + c.len()].copy_from_slice(c.as_slice());
                    if let Some(f) = &m.feed {
                        let c = f.c_feed.as_slice();
                        data[f.c_at..f.c_at + c.len()].copy_from_slice(c);
                    }
                }
                // A feeder stepped only in the lanes is in its groups' coefficients.
                Kind::Dense(d) if d.x_at.is_none() => {}
                Kind::Dense(d) => {
                    let c = cols.as_ref().expect("a dense unit's columns");
                    data[d.coef_at..d.coef_at + c.len()].copy_from_slice(c);
                }
            }
        }
        if self.steps.len() >= CACHE {
            self.steps.truncate(CACHE - 1);
        }
        self.steps.push((dt, coef));
        self.last = self.steps.len() - 1;
        self.last
    }

    /// Exact step over `dt` with the inputs held. Returns whether the new state is finite
    /// (from the outputs: a non-finite mode makes every output sum it enters non-finite, so
    /// only units without outputs are checked directly).
    pub fn step(&mut self, dt: f64) -> bool {
        let k = self.discretised(dt);
        std::mem::swap(&mut self.q, &mut self.q_prev);
        self.y_prev = self.y_pat;
        // Every unit in one pass over one stream of coefficients, in one SIMD context (a
        // call per unit costs more than the smaller units' arithmetic). The feeders first
        // (the units they feed read their new state), the others forwards and backwards on
        // alternate steps: the pass touches a little more than the L1 cache holds, and a
        // pass that starts where the last one ended finds its first units still cached.
        // Each unit's arithmetic is the same in either order, so are the bits.
        struct Run<'a> {
            tasks: &'a [Task],
            io: &'a [usize],
            u_pat: &'a [f64; N_PIN + 1],
            u_unit: &'a mut [f64; N_PIN],
            coef: &'a [f64],
            q0: &'a [f64],
            q: &'a mut [f64],
            y_pat: &'a mut [f64; N_POUT],
            y_unit: &'a mut [f64],
            fed_from: usize,
            backwards: bool,
            half: Option<HalfToken>,
            /// Whether this is the nominal step (groups with unit noise gains add the noise).
            nominal: bool,
        }
        impl Kernel for Run<'_> {
            /// Whether the states that reach no output stayed finite.
            type Output = bool;
            #[inline(always)]
            fn run<O: Ops>(self, o: O) -> bool {
                // `x * 0` summed in the lanes: zero while every value is finite, NaN after
                // an infinite or NaN one (a vector operation per vector of state).
                let mut nan = o.splat(0.0);
                let n = self.tasks.len();
                for t in 0..n {
                    let i = if self.backwards && t >= self.fed_from {
                        n - 1 - (t - self.fed_from)
                    } else {
                        t
                    };
                    let task = &self.tasks[i];
                    let (at, ni) = task.inputs;
                    // A unit's inputs (a group gathers its own).
                    let u = &mut self.u_unit[..ni.min(N_PIN)];
                    if !matches!(task.kind, TaskKind::Group { .. }) {
                        for (u, &c) in u.iter_mut().zip(&self.io[at..at + ni]) {
                            *u = self.u_pat[c];
                        }
                    }
                    // The states before the unit's own (its feeder's among them), and its own.
                    let (head, q) = self.q.split_at_mut(task.q_at);
                    match task.kind {
                        TaskKind::Modal { shape, .. } => {
                            let y = &mut self.y_unit[..shape.outputs];
                            let q = &mut q[..shape.state_len()];
                            kernel::step_with(
                                o,
                                shape,
                                &self.coef[task.coef_at..task.coef_at + shape.coef_len()],
                                u,
                                &self.q0[task.q_at..task.q_at + shape.state_len()],
                                q,
                                task.feed(self.coef, head),
                                y,
                            );
                            let (at, no) = task.outputs;
                            for (&c, &v) in self.io[at..at + no].iter().zip(y.iter()) {
                                self.y_pat[c] = v;
                            }
                            if no == 0 {
                                nan = kernel::add_times_zero(o, q, nan);
                            }
                        }
                        TaskKind::Dense { n, rows } => {
                            // `x <- Phi x + Gamma u`, column by column.
                            let cols = (n + ni) * rows;
                            let x = &mut q[..rows];
                            kernel::combine_with(
                                o,
                                &self.coef[task.coef_at..task.coef_at + cols],
                                &self.q0[task.q_at..task.q_at + n],
                                u,
                                x,
                            );
                            nan = kernel::add_times_zero(o, x, nan);
                        }
                        TaskKind::Group {
                            modes,
                            nf,
                            lanes,
                            runs,
                            unit_noise,
                            ..
                        } => {
                            let group = GroupStep {
                                modes,
                                nf,
                                chans: &self.io[at..at + ni],
                                runs,
                                unit_noise: unit_noise && self.nominal,
                                outs: task.lane_outputs(self.io).expect("a group"),
                                u_pat: self.u_pat,
                                coef: &self.coef[task.coef_at..],
                                q0: &self.q0[task.q_at..],
                                q,
                                y_pat: self.y_pat,
                            };
                            at_width(o, lanes, self.half, group);
                        }
                    }
                }
                o.sum(nan) == 0.0
            }
        }
        let rest_finite = self.simd.run(Run {
            tasks: &self.tasks,
            io: &self.io,
            u_pat: &self.u_pat,
            u_unit: &mut self.u_unit,
            coef: self.steps[k].1.as_slice(),
            q0: self.q_prev.as_slice(),
            q: self.q.as_mut_slice(),
            y_pat: &mut self.y_pat,
            y_unit: &mut self.y_unit,
            fed_from: self.fed_from,
            backwards: self.backwards,
            half: self.simd.half(),
            nominal: self.steps[k].0 == self.dt,
        });
        self.backwards = !self.backwards;
        self.dense_outputs();
        self.undoable = true;
        self.prepared = false;
        // A non-finite mode makes every output sum it enters non-finite.
        rest_finite && self.y_pat.iter().all(|v| v.is_finite())
    }

    /// Undoes the last [`step`](Self::step) (O(1): back to the previous buffers). Returns
    /// false, changing nothing, when the state was set since.
    pub fn undo(&mut self) -> bool {
        if !self.undoable {
            return false;
        }
        std::mem::swap(&mut self.q, &mut self.q_prev);
        self.y_pat = self.y_prev;
        self.undoable = false;
        self.prepared = false;
        true
    }

    /// The pattern outputs of the dense units (`C x`; none in the symmetric rig).
    fn dense_outputs(&mut self) {
        for &i in &self.dense_owners {
            let unit = &self.units[i];
            if let Kind::Dense(d) = &unit.kind {
                for (r, &o) in unit.outputs.iter().enumerate() {
                    let row = d.c.row(r);
                    let x = d.x(self.q.as_slice());
                    self.y_pat[o] = row.iter().zip(x).map(|(a, b)| a * b).sum();
                }
            }
        }
    }

    /// All pattern outputs from the state (after it was set), in the order the step sums
    /// them.
    fn refresh_outputs(&mut self) {
        struct Run<'a> {
            tasks: &'a [Task],
            io: &'a [usize],
            coef: &'a [f64],
            q: &'a [f64],
            y_pat: &'a mut [f64; N_POUT],
            y_unit: &'a mut [f64],
            half: Option<HalfToken>,
        }
        impl Kernel for Run<'_> {
            type Output = ();
            #[inline(always)]
            fn run<O: Ops>(self, o: O) {
                for task in self.tasks {
                    let (head, q) = self.q.split_at(task.q_at);
                    let (at, no) = task.outputs;
                    match task.kind {
                        TaskKind::Modal { shape, .. } => {
                            let y = &mut self.y_unit[..shape.outputs];
                            let coef = &self.coef[task.coef_at..task.coef_at + shape.coef_len()];
                            let feed = task.feed(self.coef, head);
                            kernel::outputs_with(o, shape, coef, &q[..shape.state_len()], feed, y);
                            for (&c, &v) in self.io[at..at + no].iter().zip(y.iter()) {
                                self.y_pat[c] = v;
                            }
                        }
                        TaskKind::Group {
                            modes, nf, lanes, ..
                        } => {
                            let group = GroupOutputs {
                                modes,
                                nf,
                                outs: task.lane_outputs(self.io).expect("a group"),
                                coef: &self.coef[task.coef_at..],
                                q,
                                y_pat: self.y_pat,
                            };
                            at_width(o, lanes, self.half, group);
                        }
                        TaskKind::Dense { .. } => {}
                    }
                }
            }
        }
        // Every step length has the same output rows.
        self.simd.run(Run {
            tasks: &self.tasks,
            io: &self.io,
            coef: self.steps[0].1.as_slice(),
            q: self.q.as_slice(),
            y_pat: &mut self.y_pat,
            y_unit: &mut self.y_unit,
            half: self.simd.half(),
        });
        self.dense_outputs();
    }

    /// The state as a flat vector (modal coordinates as re, im pairs; dense units as is).
    pub fn state(&self) -> Vec<f64> {
        let mut s = Vec::with_capacity(self.state_len());
        self.state_into(&mut s);
        s
    }

    /// Writes the state into `s`, reusing its allocation (for per-step snapshots).
    pub fn state_into(&self, s: &mut Vec<f64>) {
        s.clear();
        for u in &self.units {
            match &u.kind {
                Kind::Modal(m) => {
                    for (re, im) in m.modes(self.q.as_slice()) {
                        s.push(re);
                        s.push(im);
                    }
                }
                Kind::Dense(d) => s.extend(d.x(self.q.as_slice())),
            }
        }
    }

    /// Whether every state is finite.
    pub fn is_finite(&self) -> bool {
        kernel::is_finite(self.q.as_slice())
    }

    pub fn state_len(&self) -> usize {
        self.units.iter().map(|u| u.state_len()).sum()
    }

    pub fn set_state(&mut self, s: &[f64]) -> Result<(), String> {
        if s.len() != self.state_len() {
            return Err(format!(
                "state has {} entries, the fast plant {}",
                s.len(),
                self.state_len()
            ));
        }
        self.undoable = false;
        self.prepared = false;
        // Zero the padding too (a non-finite input of a failed step reaches it).
        self.q.as_mut_slice().fill(0.0);
        let mut off = 0;
        for u in &self.units {
            match &u.kind {
                Kind::Modal(m) => {
                    let q = self.q.as_mut_slice();
                    for j in 0..m.lam.len() {
                        m.set_mode(q, j, s[off + 2 * j], s[off + 2 * j + 1]);
                    }
                    off += 2 * m.lam.len();
                }
                Kind::Dense(d) => {
                    let n = d.n();
                    d.set_x(self.q.as_mut_slice(), &s[off..off + n]);
                    off += n;
                }
            }
        }
        self.refresh_outputs();
        Ok(())
    }

    /// The state in the network's own coordinates (duplicated speaker states taken from the
    /// first unit holding them).
    pub fn physical_state(&self) -> DVector<f64> {
        let n = self.basis.nrows();
        let mut xt = DVector::zeros(n);
        let mut done = vec![false; n];
        // Feeders come first, so their states are in `xt` when a modal unit needs them.
        for u in &self.units {
            let x = match &u.kind {
                Kind::Modal(m) => m.physical(self.q.as_slice(), &feeder_state(m, &xt)),
                Kind::Dense(d) => DVector::from_iterator(d.n(), d.x(self.q.as_slice())),
            };
            for (i, &s) in u.states.iter().enumerate() {
                if !done[s] {
                    xt[s] = x[i];
                    done[s] = true;
                }
            }
        }
        self.basis.mul_vector(&xt)
    }

    /// Sets the state from the network's own coordinates.
    pub fn set_physical_state(&mut self, x: &DVector<f64>) -> Result<(), String> {
        if x.len() != self.basis.nrows() {
            return Err(format!(
                "state has {} entries, the network {}",
                x.len(),
                self.basis.nrows()
            ));
        }
        let xt = self.basis.tr_mul_vector(x);
        self.set_symmetry_state(&xt);
        Ok(())
    }

    /// The unit owning pattern output `o`: its own states (symmetry-basis columns, without
    /// the feeder's: an eigenvector of the unit's own block is zero there, as the feeder does
    /// not depend on the unit), their state matrix and microphone-pattern output rows.
    /// Also the row of `o` among those rows.
    pub(crate) fn output_unit(&self, o: usize) -> (&[usize], DMatrix<f64>, DMatrix<f64>, usize) {
        let u = &self.units[self.owner[o].0];
        let nr = u.states.len();
        let rows: Vec<usize> = (0..u.outputs.len())
            .filter(|&r| u.outputs[r] < POUT_U)
            .collect();
        let at = rows.iter().position(|&r| u.outputs[r] == o).unwrap_or(0);
        let a = u.a.view((0, 0), (nr, nr)).into_owned();
        let c = u.c.select_rows(&rows).columns(0, nr).into_owned();
        (&u.states, a, c, at)
    }

    /// The modes of the unit that owns pattern output `o`, if it is modal: eigenvalues
    /// (real ones and the pair representatives, `Im > 0`) and their right eigenvectors over
    /// the unit's states, the decomposition its propagation uses.
    pub(crate) fn output_unit_modes(
        &self,
        o: usize,
    ) -> Option<(&[Complex64], &DMatrix<Complex64>)> {
        match &self.units[self.owner[o].0].kind {
            Kind::Modal(m) => Some((&m.lam, &m.v)),
            Kind::Dense(_) => None,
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

    /// Sets the state from symmetry-basis coordinates `x_T = T^T x`.
    pub(crate) fn set_symmetry_state(&mut self, xt: &DVector<f64>) {
        self.undoable = false;
        self.prepared = false;
        // Zero the padding (a non-finite input of a failed step reaches it).
        self.q.as_mut_slice().fill(0.0);
        for u in &mut self.units {
            let xs = DVector::from_iterator(u.states.len(), u.states.iter().map(|&s| xt[s]));
            match &mut u.kind {
                Kind::Modal(m) => {
                    let xf = feeder_state(m, xt);
                    m.set_physical(self.q.as_mut_slice(), &xs, &xf)
                }
                Kind::Dense(d) => d.set_x(self.q.as_mut_slice(), xs.as_slice()),
            }
        }
        self.refresh_outputs();
    }

    /// Bytes one internal step reads with the excess and the voltages active or zero, as
    /// [`flops_per_step`](Self::flops_per_step) counts its operations: the step's coefficient
    /// stream (a group skips the block of an input slot that is zero in every lane, so in
    /// the linear regime it reads only its noise slot's; the other units read all of theirs),
    /// the state buffer, the dense units' output rows and the pattern transforms.
    pub fn bytes_per_step(&self, with_excess: bool, with_voltage: bool) -> usize {
        let active = [with_voltage, true, with_excess];
        let skipped: usize = self
            .groups
            .iter()
            .map(|g| {
                (0..kernel::LANE_IN)
                    .filter(|&s| {
                        !active[s]
                            || g.slots.iter().all(|k| k[s].is_none())
                            || (s == 1 && g.unit_noise)
                    })
                    .count()
                    * 2
                    * g.modes
                    * g.lanes
            })
            .sum();
        let dense_c: usize = self
            .units
            .iter()
            .map(|u| match &u.kind {
                Kind::Modal(_) => 0,
                Kind::Dense(d) => d.c.len(),
            })
            .sum();
        let transforms = self.tube_cols.len() + self.pat_cols.len();
        8 * (self.coef_len - skipped + self.q.len() + dense_c + transforms)
    }

    /// Bytes one internal step writes: the new state (the packed state buffer, the other
    /// of the two; its reads are in [`bytes_per_step`](Self::bytes_per_step)).
    pub fn state_bytes(&self) -> usize {
        8 * self.q.len()
    }

    /// Operation count of one step with `active` inputs per unit among those it has: the
    /// minimum floating-point operations of this formulation (a group member's unit noise
    /// gain costs one addition per mode).
    pub fn flops_per_step(&self, with_excess: bool, with_voltage: bool) -> usize {
        let mut f = 0;
        for (ui, u) in self.units.iter().enumerate() {
            let unit_noise = self
                .groups
                .iter()
                .any(|g| g.unit_noise && g.members.contains(&ui));
            let active = u
                .inputs
                .iter()
                .filter(|&&i| {
                    (PIN_N..PIN_D).contains(&i)
                        || (with_excess && i >= PIN_D)
                        || (with_voltage && i < PIN_N)
                })
                .count();
            match &u.kind {
                Kind::Modal(m) => {
                    let pairs = m.lam.iter().filter(|l| l.im != 0.0).count();
                    let real = m.lam.len() - pairs;
                    // pair: 6 (mu q), 4 per input, 4 per output; real: 1, 2, 2; a unit
                    // noise gain 1 instead of 4 or 2.
                    f += pairs * (6 + 4 * active + 4 * u.outputs.len());
                    f += real * (1 + 2 * active + 2 * u.outputs.len());
                    if unit_noise {
                        f -= pairs * 3 + real;
                    }
                    if let Some(fd) = &m.feed {
                        f += 2 * fd.states.len() * u.outputs.len();
                    }
                }
                Kind::Dense(d) => {
                    let n = d.n();
                    f += 2 * n * (n + active) + 2 * n * u.outputs.len();
                }
            }
        }
        // Pattern transforms: noise (and excess) in, u_us and p out (12 x 12 each).
        let transforms = 2 + 1 + usize::from(with_excess);
        f + transforms * 2 * N_TUBES * N_TUBES + usize::from(with_voltage) * 72
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The symmetric rig's fast propagator on every level this CPU runs.
    fn symmetric_on_every_level() -> Vec<(Isa, FastPropagator)> {
        let cfg = crate::plant::PlantConfig::default();
        let net = network::build(&cfg.rig, cfg.rig.speakers.gain).unwrap();
        Isa::available()
            .into_iter()
            .map(|isa| {
                let p = FastPropagator::with_isa(&net, cfg.internal_dt(), isa).unwrap();
                (isa, p)
            })
            .collect()
    }

    #[test]
    fn a_pattern_pairs_units_share_their_eigenvalues_with_their_own_residuals() {
        // The cos and sin patterns of m = 1..5 have blocks equal up to the signs of their
        // basis vectors: the sin unit reuses its partner's decomposition (sign_similarity).
        // Five pairs: the eleven 76-state pattern units carry six distinct spectra, bit for
        // bit, and every unit's own residual A U - U Lambda stays at rounding level.
        let (_, p) = symmetric_on_every_level().remove(0);
        let mut spectra: Vec<Vec<(u64, u64)>> = Vec::new();
        let mut large = 0;
        for u in &p.units {
            assert!(u.residual < 1e-13, "residual {:.1e}", u.residual);
            let Kind::Modal(m) = &u.kind else { continue };
            if u.states.len() != 76 {
                continue;
            }
            large += 1;
            let bits: Vec<(u64, u64)> = m
                .lam
                .iter()
                .map(|l| (l.re.to_bits(), l.im.to_bits()))
                .collect();
            if !spectra.contains(&bits) {
                spectra.push(bits);
            }
        }
        assert_eq!((large, spectra.len()), (11, 6));
    }

    #[test]
    fn the_twelve_tube_patterns_fill_their_groups_lanes_on_every_level() {
        // Each group is as wide as the kernels' vectors or their half width, and the
        // symmetric rig's twelve pattern units fill the lanes (8 + 4 with AVX-512, not 8 + 8:
        // padded lanes cost their coefficients' bytes in every step).
        for (isa, p) in symmetric_on_every_level() {
            let widths: Vec<usize> = p.groups.iter().map(|g| g.lanes).collect();
            // Every member's noise gains are nonzero: each group steps with unit gains.
            assert!(p.groups.iter().all(|g| g.unit_noise), "{isa:?}");
            let members: usize = p.groups.iter().map(|g| g.members.len()).sum();
            assert_eq!(members, N_TUBES, "{isa:?}");
            assert_eq!(widths.iter().sum::<usize>(), N_TUBES, "{isa:?}: {widths:?}");
            for &w in &widths {
                assert!(
                    w == isa.lanes() || Some(w) == isa.half_lanes(),
                    "{isa:?}: {w}"
                );
            }
        }
    }

    #[test]
    fn a_slot_or_output_row_copied_as_one_vector_has_its_lanes_own_channels() {
        // The step copies a slot whose lanes read consecutive channels in one piece: the
        // noise and excess patterns of every group of the symmetric rig (the voltage slot
        // only where its members' speaker patterns are consecutive: members without one
        // are gathered lane by lane).
        for (isa, p) in symmetric_on_every_level() {
            let mut groups = 0;
            for t in &p.tasks {
                let TaskKind::Group {
                    lanes,
                    runs,
                    out_runs,
                    ..
                } = t.kind
                else {
                    continue;
                };
                groups += 1;
                let chans = &p.io[t.inputs.0..][..kernel::LANE_IN * lanes];
                for (s, chans) in chans.chunks_exact(lanes).enumerate() {
                    if let Some(c0) = runs[s] {
                        assert_eq!(chans, &(c0..c0 + lanes).collect::<Vec<_>>()[..]);
                    }
                }
                assert!(runs[1].is_some() && runs[2].is_some(), "{isa:?}: {runs:?}");
                // The output rows likewise: every row of the rig's groups is a run.
                let outs = &p.io[t.outputs.0..][..t.outputs.1];
                for (r, chans) in outs.chunks_exact(lanes).enumerate() {
                    let c0 = out_runs[r].unwrap_or_else(|| panic!("{isa:?}: {outs:?}"));
                    assert_eq!(chans, &(c0..c0 + lanes).collect::<Vec<_>>()[..]);
                }
            }
            assert_eq!(groups, p.groups.len());
        }
    }

    /// A feedthrough with one input per tube in a block is applied element-wise, with the
    /// bits of the list it came from; any other list stays a list.
    #[test]
    fn a_diagonal_feedthrough_adds_what_its_list_adds() {
        let gains: Vec<f64> = (0..N_TUBES).map(|k| 0.1 + 0.37 * k as f64).collect();
        let list: Vec<_> = (0..N_TUBES).map(|k| (k, PIN_N + k, gains[k])).collect();
        let diag = DirectFeed::from_list(list.clone());
        assert!(matches!(diag, DirectFeed::Diagonal { base: PIN_N, .. }));
        let u: [f64; N_PIN] = std::array::from_fn(|i| (i as f64 * 0.77).sin() * 1e-3);
        let y0: [f64; N_TUBES] = std::array::from_fn(|k| (k as f64).cos());
        let (mut a, mut b) = (y0, y0);
        diag.add_to(&u, &mut a);
        DirectFeed::List(list.clone()).add_to(&u, &mut b);
        for k in 0..N_TUBES {
            // Against the plain sum, by value (not only against the list's code path).
            assert_eq!(a[k].to_bits(), (y0[k] + gains[k] * u[PIN_N + k]).to_bits());
        }
        assert_eq!(a.map(f64::to_bits), b.map(f64::to_bits));
        assert!(diag.reads(PIN_N + 11..PIN_N + 12) && !diag.reads(PIN_V..PIN_N));
        // Tubes out of order, a missing tube, a second input of one tube: lists.
        let mut swapped = list.clone();
        swapped.swap(3, 4);
        let mut short = list.clone();
        short.pop();
        let mut crossed = list.clone();
        crossed[5].1 = PIN_D + 5;
        for l in [swapped, short, crossed] {
            assert!(matches!(DirectFeed::from_list(l), DirectFeed::List(_)));
        }
        // The symmetric rig's are diagonal (its noise feedthrough), and read no voltage.
        for (isa, p) in symmetric_on_every_level() {
            for f in &p.feed {
                assert!(
                    matches!(f, DirectFeed::Diagonal { base: PIN_N, .. }),
                    "{isa:?}"
                );
                assert!(!f.reads(PIN_V..PIN_N));
            }
        }
    }
}
