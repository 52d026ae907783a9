//! Frequency responses `H(s) = C (sI - A)^-1 B + D`.

use super::ss::StateSpace;
use nalgebra::DMatrix;
use num_complex::Complex64;
use std::f64::consts::PI;

/// Evaluates `H(s)` at one complex frequency by a dense complex LU (small systems).
pub fn eval(sys: &StateSpace, s: Complex64) -> DMatrix<Complex64> {
    let n = sys.order();
    let a = sys.a.map(|x| Complex64::new(x, 0.0));
    let m = DMatrix::<Complex64>::identity(n, n) * s - a;
    let b = sys.b.map(|x| Complex64::new(x, 0.0));
    let x = m.lu().solve(&b).expect("sI - A singular");
    sys.c.map(|x| Complex64::new(x, 0.0)) * x + sys.d.map(|x| Complex64::new(x, 0.0))
}

/// `H(j 2 pi f)` for each frequency in Hz, by dense LU.
pub fn freqresp(sys: &StateSpace, f_hz: &[f64]) -> Vec<DMatrix<Complex64>> {
    f_hz.iter()
        .map(|&f| eval(sys, Complex64::new(0.0, 2.0 * PI * f)))
        .collect()
}

/// Frequency response of a large system through a Hessenberg reduction (Laub 1981):
/// `A = Q H Q^T` once, then each frequency solves `(sI - H) x = Q^T B` in `O(n^2)` by
/// Gaussian elimination with adjacent-row pivoting. Unlike an eigendecomposition it does
/// not suffer from ill-conditioned eigenvectors (the 12 structural zeros of the network).
pub struct HessenbergEvaluator {
    h: DMatrix<f64>,
    qb: DMatrix<f64>,
    cq: DMatrix<f64>,
    d: DMatrix<f64>,
}

impl HessenbergEvaluator {
    pub fn new(sys: &StateSpace) -> Self {
        let hess = sys.a.clone().hessenberg();
        let q = hess.q();
        let h = hess.h();
        HessenbergEvaluator {
            qb: q.transpose() * &sys.b,
            cq: &sys.c * &q,
            h,
            d: sys.d.clone(),
        }
    }

    /// `H(s)` column `j` (all outputs).
    pub fn eval_column(&self, s: Complex64, j: usize) -> Vec<Complex64> {
        let n = self.h.nrows();
        let mut m: Vec<Vec<Complex64>> = (0..n)
            .map(|i| {
                let lo = i.saturating_sub(1);
                (0..n)
                    .map(|k| {
                        if k < lo {
                            Complex64::new(0.0, 0.0)
                        } else {
                            let diag = if i == k { s } else { Complex64::new(0.0, 0.0) };
                            diag - self.h[(i, k)]
                        }
                    })
                    .collect()
            })
            .collect();
        let mut x: Vec<Complex64> = (0..n)
            .map(|i| Complex64::new(self.qb[(i, j)], 0.0))
            .collect();
        for k in 0..n.saturating_sub(1) {
            if m[k + 1][k].norm() > m[k][k].norm() {
                m.swap(k, k + 1);
                x.swap(k, k + 1);
            }
            let piv = m[k][k];
            let f = m[k + 1][k] / piv;
            if f != Complex64::new(0.0, 0.0) {
                let (top, bottom) = m.split_at_mut(k + 1);
                let (rk, rk1) = (&top[k], &mut bottom[0]);
                for c in k..n {
                    rk1[c] -= f * rk[c];
                }
                let xk = x[k];
                x[k + 1] -= f * xk;
            }
        }
        for k in (0..n).rev() {
            let mut acc = x[k];
            for c in k + 1..n {
                acc -= m[k][c] * x[c];
            }
            x[k] = acc / m[k][k];
        }
        (0..self.cq.nrows())
            .map(|i| {
                let mut y = Complex64::new(self.d[(i, j)], 0.0);
                for (k, xk) in x.iter().enumerate() {
                    y += self.cq[(i, k)] * xk;
                }
                y
            })
            .collect()
    }

    /// `H(s)[i, j]`.
    pub fn eval_ij(&self, s: Complex64, i: usize, j: usize) -> Complex64 {
        self.eval_column(s, j)[i]
    }

    /// `H(j 2 pi f)[i, j]` for each frequency in Hz.
    pub fn freqresp_ij(&self, f_hz: &[f64], i: usize, j: usize) -> Vec<Complex64> {
        f_hz.iter()
            .map(|&f| self.eval_ij(Complex64::new(0.0, 2.0 * PI * f), i, j))
            .collect()
    }
}

/// Magnitude in dB and phase in degrees, unwrapped along the frequency axis.
pub fn bode(h: &[Complex64]) -> (Vec<f64>, Vec<f64>) {
    let mag = h.iter().map(|z| 20.0 * z.norm().log10()).collect();
    let mut phase = Vec::with_capacity(h.len());
    let mut prev = 0.0;
    for (k, z) in h.iter().enumerate() {
        let mut p = z.arg().to_degrees();
        if k > 0 {
            while p - prev > 180.0 {
                p -= 360.0;
            }
            while p - prev < -180.0 {
                p += 360.0;
            }
        }
        phase.push(p);
        prev = p;
    }
    (mag, phase)
}

/// `n` frequencies evenly spaced from `fmin` to `fmax` inclusive.
pub fn linspace(fmin: f64, fmax: f64, n: usize) -> Vec<f64> {
    if n == 1 {
        return vec![fmin];
    }
    (0..n)
        .map(|k| fmin + (fmax - fmin) * k as f64 / (n - 1) as f64)
        .collect()
}
