//! What a step reads, writes and computes (for the bench's limit).

use super::unit::Kind;
use super::{FastPropagator, PIN_D, PIN_N};
use crate::plant::kernel;
use crate::rig::params::N_TUBES;

impl FastPropagator {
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
