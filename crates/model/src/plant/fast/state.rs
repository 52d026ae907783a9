//! The state: as a flat vector, in physical and in symmetry coordinates.

use super::modal::feeder_state;
use super::unit::Kind;
use super::FastPropagator;
use crate::plant::kernel;
use nalgebra::DVector;

impl FastPropagator {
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
}
