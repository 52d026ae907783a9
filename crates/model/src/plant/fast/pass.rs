//! The step: every unit in one pass over one stream of coefficients, in one SIMD context;
//! the groups' kernels; undo; the outputs from a set state.

use super::dense::Row;
use super::schedule::{Task, TaskKind, NO_OUTPUT};
use super::unit::Kind;
use super::{FastPropagator, N_PIN, N_POUT};
use crate::plant::kernel;
use crate::plant::simd::{HalfToken, Kernel, Ops};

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
pub(super) struct LaneOutputs<'a> {
    pub(super) chans: &'a [usize],
    /// By reference: read only after the group's rows (by value, it took registers from
    /// the rows' loop, which then reloaded a pointer from the stack in every row).
    pub(super) runs: &'a [Option<usize>; kernel::LANE_OUT],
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
    pub(super) fn refresh_outputs(&mut self) {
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
}
