//! The step's plan: the lane groups of units of one shape and the tasks of the pass, as
//! offsets into the propagator's buffers.

use super::modal::Modal;
use super::pass::LaneOutputs;
use super::unit::{Kind, Unit};
use super::{N_PIN, N_POUT, PIN_D, PIN_N};
use crate::plant::kernel;
use num_complex::Complex64;

/// Gives the members of `g` unit noise gains at the step `dt` when all of theirs are
/// finite and nonzero (then its step adds the noise input instead of reading its gains,
/// a fifth of the coefficients a mode reads in the linear regime); returns whether it did.
pub(super) fn scale_noise_gains(units: &mut [Unit], g: &Group, dt: f64) -> bool {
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
pub(super) const NO_OUTPUT: usize = usize::MAX;

/// Same-shape modal units (the rig's tube units) stepped together, one unit per lane of the
/// vectors and one row of vectors per mode ([`kernel::step_lanes`]): one pass over the rows
/// for all of them, their output sums in the lanes (no sum across the lanes per unit), and
/// their dense feeders stepped in the same lanes ([`kernel::lane_feeders`]).
#[derive(Clone, Debug)]
pub(super) struct Group {
    /// The member units, in lane order.
    pub(super) members: Vec<usize>,
    /// Per member, the position among its inputs of each input slot's channel (the slots
    /// by kind: voltage, noise and excess pattern, so that an input that is zero in every
    /// unit, as the voltage and the excess often are, is skipped for the group).
    pub(super) slots: Vec<[Option<usize>; kernel::LANE_IN]>,
    /// Per member, the dense unit feeding it. The group steps these feeders itself, in its
    /// lanes ([`kernel::lane_feeders`]): a feeder of two members is stepped twice, with the
    /// same arithmetic, so both copies hold its bits.
    pub(super) feeders: Vec<Option<usize>>,
    pub(super) modes: usize,
    /// Feeder states (of every member's feeder).
    nf: usize,
    /// Its width: the kernels' lanes, or their half width ([`Isa::half_lanes`](crate::plant::simd::Isa::half_lanes)) for a group
    /// that would fill only half of them.
    pub(super) lanes: usize,
    /// Whether its members' noise gains are 1 at the nominal step ([`scale_noise_gains`]).
    pub(super) unit_noise: bool,
    pub(super) coef_at: usize,
    pub(super) q_at: usize,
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
    pub(super) fn coef_len(&self) -> usize {
        self.rows_len() + kernel::lane_feeder_vectors(self.nf) * self.lanes
    }
    fn rows_len(&self) -> usize {
        kernel::lane_vectors(self.modes, self.nf) * self.lanes
    }
    /// Doubles of its state: the modes' rows (re, im), then the feeders' states.
    pub(super) fn state_len(&self) -> usize {
        self.modes_len() + self.nf * self.lanes
    }
    pub(super) fn modes_len(&self) -> usize {
        2 * self.modes * self.lanes
    }

    /// Writes its coefficients for the step `dt` into the step's stream `data` (`dense`:
    /// each dense unit's columns of `[Phi Gamma]` for `dt`, [`Dense::coefficients`](super::dense::Dense::coefficients)).
    pub(super) fn pack(
        &self,
        units: &[Unit],
        dense: &[Option<Vec<f64>>],
        dt: f64,
        data: &mut [f64],
    ) {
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
pub(super) fn lane_groups(units: &[Unit], lanes: usize, half: Option<usize>) -> Vec<Group> {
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
pub(super) struct Task {
    /// Its pattern input channels and the pattern outputs it owns: ranges of `io`.
    pub(super) inputs: (usize, usize),
    pub(super) outputs: (usize, usize),
    /// Where its coefficients start in the step's stream and its state in the state buffer.
    pub(super) coef_at: usize,
    pub(super) q_at: usize,
    pub(super) kind: TaskKind,
}

#[derive(Clone, Copy, Debug)]
pub(super) enum TaskKind {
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
pub(super) struct FeedAt {
    c_at: usize,
    c_len: usize,
    x_at: usize,
    x_len: usize,
}

impl Task {
    /// A group's output channels and runs (`None` for a unit outside the groups).
    pub(super) fn lane_outputs<'a>(&'a self, io: &'a [usize]) -> Option<LaneOutputs<'a>> {
        match &self.kind {
            TaskKind::Group { out_runs, .. } => Some(LaneOutputs {
                chans: &io[self.outputs.0..][..self.outputs.1],
                runs: out_runs,
            }),
            _ => None,
        }
    }

    /// The feeder term from the coefficient stream and the states `head` before the unit's.
    pub(super) fn feed<'a>(&self, coef: &'a [f64], head: &'a [f64]) -> Option<kernel::Feed<'a>> {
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
pub(super) fn schedule(units: &[Unit], groups: &[Group]) -> (Vec<Task>, Vec<usize>) {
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
