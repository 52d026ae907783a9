//! The modal units' coefficients: eigen-decomposition, zero-order-hold factors and the
//! feeders' terms.

use crate::plant::kernel;
use crate::plant::simd::Packed;
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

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
pub(super) fn feeder_state(m: &Modal, xt: &DVector<f64>) -> DVector<f64> {
    match &m.feed {
        Some(f) => DVector::from_iterator(f.states.len(), f.states.iter().map(|&s| xt[s])),
        None => DVector::zeros(0),
    }
}

/// A feed-forward subsystem (another unit, dense) that drives a modal unit.
#[derive(Clone, Debug)]
pub(super) struct ModalFeed {
    pub(super) unit: usize,
    /// Its states (symmetry-basis columns).
    pub(super) states: Vec<usize>,
    /// `q = V^-1 x_R - ytil x_F` (representatives x feeder states).
    pub(super) ytil: DMatrix<Complex64>,
    /// The feeder's contribution to the outputs, `C_R Y`, per output row packed like the
    /// feeder's state (`kernel::Feed`).
    pub(super) c_feed: Packed,
    /// Where a copy of `c_feed` starts in each step's coefficient stream (after the unit's
    /// own coefficients).
    pub(super) c_at: usize,
}

#[derive(Clone, Debug)]
pub(super) struct Modal {
    /// Real eigenvalues and conjugate-pair representatives (`Im > 0`).
    pub(super) lam: Vec<Complex64>,
    /// Right eigenvectors of the representatives (unit columns), `n x modes`.
    pub(super) v: DMatrix<Complex64>,
    /// Rows of `V^-1` of the representatives, `modes x n`.
    pub(super) vinv: DMatrix<Complex64>,
    /// `V^-1 B` rows of the representatives, `modes x inputs`.
    pub(super) vinv_b: DMatrix<Complex64>,
    /// 1 for real modes, 2 for pairs.
    pub(super) weight: Vec<f64>,
    /// Output rows in modal coordinates (weight folded in): `y = sum c_re q_re + c_imn q_im`.
    pub(super) c_re: Vec<Vec<f64>>,
    pub(super) c_imn: Vec<Vec<f64>>,
    pub(super) feed: Option<ModalFeed>,
    /// The modal coordinates are `q / scale` (1, or a group member's noise gain at the
    /// nominal step, [`Modal::scale_noise_gain`]); `vinv_b`, `c_re`, `c_imn` and the feed's
    /// `ytil` are those of the scaled coordinates, `v` and `vinv` unit-column eigenvectors.
    pub(super) scale: Vec<Complex64>,
    pub(super) shape: kernel::Shape,
    /// Where its coefficients and its modal coordinates start in the propagator's packed
    /// buffers (doubles): its own, or its group's when it is lane `lane.0` of a group of
    /// `lane.1` lanes.
    pub(super) coef_at: usize,
    pub(super) q_at: usize,
    pub(super) lane: Option<(usize, usize)>,
}

/// A modal unit's coefficients per mode: `mu` and per input `g` (re, im).
type ModeCoefficients = ((Vec<f64>, Vec<f64>), (Vec<Vec<f64>>, Vec<Vec<f64>>));

impl Modal {
    /// Its packed coefficients for the step `dt`.
    pub(super) fn coefficients(&self, dt: f64) -> Packed {
        let ((mu_re, mu_im), (g_re, g_im)) = self.mode_coefficients(dt);
        kernel::pack(
            self.shape,
            (&mu_re, &mu_im),
            (&g_re, &g_im),
            (&self.c_re, &self.c_imn),
        )
    }

    /// Its coefficients per mode for the step `dt`.
    pub(super) fn mode_coefficients(&self, dt: f64) -> ModeCoefficients {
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
    pub(super) fn modes<'a>(&'a self, q: &'a [f64]) -> impl Iterator<Item = (f64, f64)> + 'a {
        let l = self.im_offset();
        (0..self.lam.len()).map(move |j| (q[self.mode_at(j)], q[self.mode_at(j) + l]))
    }

    pub(super) fn set_mode(&self, q: &mut [f64], j: usize, re: f64, im: f64) {
        let at = self.mode_at(j);
        q[at] = re;
        q[at + self.im_offset()] = im;
    }

    /// Block-diagonal union of modal blocks without inputs, outputs and feeders.
    pub(super) fn merge(parts: Vec<Modal>) -> Modal {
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
    pub(super) fn physical(&self, q: &[f64], xf: &DVector<f64>) -> DVector<f64> {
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
    pub(super) fn set_physical(&self, q: &mut [f64], x: &DVector<f64>, xf: &DVector<f64>) {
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
    pub(super) fn noise_gains(&self, k: usize, dt: f64) -> Option<Vec<Complex64>> {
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
    pub(super) fn scale_noise_gain(&mut self, scale: Vec<Complex64>) {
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
