//! Inputs and outputs: the physical values into patterns and back, and the preparation
//! of a step's inputs (noise, excess).

use super::dense::Row;
use super::{FastPropagator, PIN_D, PIN_N, PIN_V, POUT_U};
use crate::plant::kernel;
use crate::plant::simd::{Kernel, Ops};
use crate::rig::params::{N_SPEAKERS, N_TUBES};

impl FastPropagator {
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
}
