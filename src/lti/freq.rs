//! Frequency responses `H(s) = C (sI - A)^-1 B + D`.

use super::eig::eigen;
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

/// Frequency response of a large system through its eigendecomposition: one `O(n^3)`
/// factorisation, then `O(n p m)` per frequency. Needs a diagonalisable `A` with a
/// reasonably conditioned eigenvector matrix (true of the acoustic network).
pub struct ModalEvaluator {
    poles: Vec<Complex64>,
    /// `C V` (p x n) and `V^-1 B` (n x m).
    cv: DMatrix<Complex64>,
    wb: DMatrix<Complex64>,
    d: DMatrix<Complex64>,
}

impl ModalEvaluator {
    pub fn new(sys: &StateSpace) -> Result<Self, String> {
        let (poles, v) = eigen(&sys.a)?;
        let b = sys.b.map(|x| Complex64::new(x, 0.0));
        let wb = v
            .clone()
            .lu()
            .solve(&b)
            .ok_or("eigenvector matrix is singular")?;
        let cv = sys.c.map(|x| Complex64::new(x, 0.0)) * v;
        Ok(ModalEvaluator {
            poles,
            cv,
            wb,
            d: sys.d.map(|x| Complex64::new(x, 0.0)),
        })
    }

    /// `H(s)[i, j]`.
    pub fn eval_ij(&self, s: Complex64, i: usize, j: usize) -> Complex64 {
        let mut h = self.d[(i, j)];
        for (k, &p) in self.poles.iter().enumerate() {
            h += self.cv[(i, k)] * self.wb[(k, j)] / (s - p);
        }
        h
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
