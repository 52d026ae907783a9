//! Matrix exponential by scaling and squaring with Padé approximants.
//!
//! Higham, "The scaling and squaring method for the matrix exponential revisited",
//! SIAM J. Matrix Anal. Appl. 26 (2005). The degree m in {3, 5, 7, 9, 13} is the lowest
//! one whose backward-error bound `theta_m` covers `||A||_1`; beyond `theta_13` the matrix
//! is scaled by `2^-s` and the [13/13] approximant is squared `s` times.

use nalgebra::DMatrix;

/// `||A||_1` (maximum absolute column sum), the norm the `theta_m` thresholds refer to.
pub(crate) fn norm1(a: &DMatrix<f64>) -> f64 {
    a.column_iter()
        .map(|c| c.iter().map(|x| x.abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

// Values as printed in Higham (2005), Table 2.3.
#[allow(clippy::excessive_precision)]
const THETA: [(usize, f64); 4] = [
    (3, 1.495585217958292e-2),
    (5, 2.539398330063230e-1),
    (7, 9.504178996162932e-1),
    (9, 2.097847961257068e0),
];
const THETA_13: f64 = 5.371920351148152e0;

fn pade_coeffs(m: usize) -> &'static [f64] {
    match m {
        3 => &[120.0, 60.0, 12.0, 1.0],
        5 => &[30240.0, 15120.0, 3360.0, 420.0, 30.0, 1.0],
        7 => &[
            17297280.0, 8648640.0, 1995840.0, 277200.0, 25200.0, 1512.0, 56.0, 1.0,
        ],
        9 => &[
            17643225600.0,
            8821612800.0,
            2075673600.0,
            302702400.0,
            30270240.0,
            2162160.0,
            110880.0,
            3960.0,
            90.0,
            1.0,
        ],
        _ => &[
            64764752532480000.0,
            32382376266240000.0,
            7771770303897600.0,
            1187353796428800.0,
            129060195264000.0,
            10559470521600.0,
            670442572800.0,
            33522128640.0,
            1323241920.0,
            40840800.0,
            960960.0,
            16380.0,
            182.0,
            1.0,
        ],
    }
}

/// Solves `(V - U) X = V + U`, i.e. evaluates the [m/m] Padé approximant `r_m(A)`.
fn pade_solve(u: DMatrix<f64>, v: DMatrix<f64>) -> DMatrix<f64> {
    let p = &v + &u;
    let q = &v - &u;
    // q is well conditioned for ||A||_1 <= theta_m (Higham 2005, Sec. 2); fall back to the
    // fully pivoted LU only if partial pivoting reports singularity (cannot happen in exact
    // arithmetic).
    match q.clone().lu().solve(&p) {
        Some(x) => x,
        None => q.full_piv_lu().solve(&p).unwrap_or(p),
    }
}

/// The matrix exponential `e^A` (Higham 2005 scaling and squaring, Padé degree 3..13).
///
/// Used for zero-order-hold discretisation, where accuracy for stiff, lightly damped
/// acoustic modes (large `||A|| h`) matters; the scaling keeps the Padé step within its
/// backward-error bound and squaring restores `e^A`.
pub fn expm(a: &DMatrix<f64>) -> DMatrix<f64> {
    let n = a.nrows();
    assert_eq!(a.ncols(), n, "expm needs a square matrix");
    if n == 0 {
        return DMatrix::zeros(0, 0);
    }
    if a.iter().any(|x| !x.is_finite()) {
        return DMatrix::from_element(n, n, f64::NAN);
    }
    let eye = DMatrix::<f64>::identity(n, n);
    let nrm = norm1(a);
    let a2 = a * a;
    for &(m, theta) in THETA.iter() {
        if nrm <= theta {
            let b = pade_coeffs(m);
            // U = A * sum_k b_{2k+1} A^{2k}, V = sum_k b_{2k} A^{2k}
            let mut pow = eye.clone();
            let mut u = DMatrix::<f64>::zeros(n, n);
            let mut v = DMatrix::<f64>::zeros(n, n);
            for k in 0..=(m / 2) {
                if k > 0 {
                    pow = &pow * &a2;
                }
                u += &pow * b[2 * k + 1];
                v += &pow * b[2 * k];
            }
            let u = a * u;
            return pade_solve(u, v);
        }
    }
    // Degree 13 with scaling A <- A / 2^s.
    let s = if nrm > THETA_13 {
        (nrm / THETA_13).log2().ceil().max(0.0) as i32
    } else {
        0
    };
    let scale = 2f64.powi(-s);
    let a1 = a * scale;
    let a2 = &a2 * (scale * scale);
    let a4 = &a2 * &a2;
    let a6 = &a4 * &a2;
    let b = pade_coeffs(13);
    let u_inner = &a6 * (&a6 * b[13] + &a4 * b[11] + &a2 * b[9])
        + &a6 * b[7]
        + &a4 * b[5]
        + &a2 * b[3]
        + &eye * b[1];
    let u = &a1 * u_inner;
    let v = &a6 * (&a6 * b[12] + &a4 * b[10] + &a2 * b[8])
        + &a6 * b[6]
        + &a4 * b[4]
        + &a2 * b[2]
        + &eye * b[0];
    let mut x = pade_solve(u, v);
    for _ in 0..s {
        x = &x * &x;
    }
    x
}

/// Helpers shared by the tests of the `lti` numerical modules (random matrices, a local
/// frequency response), kept here so the tests do not depend on other modules in progress.
#[cfg(test)]
pub(crate) mod test_support {
    use nalgebra::{DMatrix, DVector};
    use num_complex::Complex64;

    /// xorshift64* generator: deterministic, dependency-free test data.
    pub struct Rng(u64);
    impl Rng {
        pub fn new(seed: u64) -> Self {
            Rng(seed.wrapping_mul(0x9E3779B97F4A7C15) | 1)
        }
        /// Uniform in [0, 1).
        pub fn uniform(&mut self) -> f64 {
            self.0 ^= self.0 >> 12;
            self.0 ^= self.0 << 25;
            self.0 ^= self.0 >> 27;
            let r = self.0.wrapping_mul(0x2545F4914F6CDD1D);
            (r >> 11) as f64 / (1u64 << 53) as f64
        }
        /// Standard normal (Box-Muller).
        pub fn normal(&mut self) -> f64 {
            let u1 = self.uniform().max(1e-300);
            let u2 = self.uniform();
            (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
        }
        pub fn matrix(&mut self, r: usize, c: usize) -> DMatrix<f64> {
            DMatrix::from_fn(r, c, |_, _| self.normal())
        }
        /// A random orthogonal matrix (Q factor of a Gaussian matrix).
        pub fn orthogonal(&mut self, n: usize) -> DMatrix<f64> {
            self.matrix(n, n).qr().q()
        }
    }

    /// `C (jw I - A)^{-1} B + D` by complex LU (independent of the project's `freq.rs`).
    pub fn freqresp(
        a: &DMatrix<f64>,
        b: &DMatrix<f64>,
        c: &DMatrix<f64>,
        d: &DMatrix<f64>,
        w: f64,
    ) -> DMatrix<Complex64> {
        eval_tf(a, b, c, d, Complex64::new(0.0, w))
    }

    /// `C (s I - A)^{-1} B + D` at a complex point `s`.
    pub fn eval_tf(
        a: &DMatrix<f64>,
        b: &DMatrix<f64>,
        c: &DMatrix<f64>,
        d: &DMatrix<f64>,
        s: Complex64,
    ) -> DMatrix<Complex64> {
        let n = a.nrows();
        let dc = d.map(|x| Complex64::new(x, 0.0));
        if n == 0 {
            return dc;
        }
        let m = DMatrix::<Complex64>::from_fn(n, n, |i, j| {
            let v = Complex64::new(-a[(i, j)], 0.0);
            if i == j {
                v + s
            } else {
                v
            }
        });
        let bc = b.map(|x| Complex64::new(x, 0.0));
        let cc = c.map(|x| Complex64::new(x, 0.0));
        let x = m.lu().solve(&bc).expect("s is an eigenvalue of A");
        cc * x + dc
    }

    /// Largest elementwise modulus of a complex matrix.
    pub fn cmax(m: &DMatrix<Complex64>) -> f64 {
        m.iter().map(|z| z.norm()).fold(0.0, f64::max)
    }

    /// Log-spaced frequencies from `w0` to `w1` (rad/s).
    pub fn logspace(w0: f64, w1: f64, n: usize) -> DVector<f64> {
        DVector::from_fn(n, |i, _| {
            let t = i as f64 / (n - 1) as f64;
            (w0.ln() + t * (w1.ln() - w0.ln())).exp()
        })
    }
}

#[cfg(test)]
mod tests {
    use super::test_support::Rng;
    use super::*;

    fn rel_err(x: &DMatrix<f64>, y: &DMatrix<f64>) -> f64 {
        (x - y).norm() / y.norm()
    }

    #[test]
    fn diagonal() {
        // Norms straddling every degree threshold and the scaling branch.
        for &lam in &[1e-3, -0.2, 0.9, 2.0, -5.0, 30.0, -400.0] {
            let a =
                DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![lam, -lam / 3.0, 0.0]));
            let e = expm(&a);
            let want = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![
                lam.exp(),
                (-lam / 3.0).exp(),
                1.0,
            ]));
            assert!(rel_err(&e, &want) < 1e-13, "lam={lam}: {e} vs {want}");
            // off-diagonal entries stay exactly zero? Only approximately: check tiny.
            assert!(e[(0, 1)].abs() < 1e-14 * e.norm());
        }
    }

    #[test]
    fn nilpotent_exact_polynomial() {
        // Strictly upper triangular N (N^4 = 0): e^N = I + N + N^2/2 + N^3/6.
        let mut rng = Rng::new(7);
        for &scale in &[0.01, 1.0, 50.0] {
            let n = DMatrix::from_fn(4, 4, |i, j| if j > i { scale * rng.normal() } else { 0.0 });
            let n2 = &n * &n;
            let n3 = &n2 * &n;
            let want = DMatrix::identity(4, 4) + &n + &n2 / 2.0 + &n3 / 6.0;
            let e = expm(&n);
            assert!(
                rel_err(&e, &want) < 1e-12,
                "scale {scale}: {}",
                rel_err(&e, &want)
            );
        }
    }

    #[test]
    fn rotation_generator() {
        for &(w, t) in &[
            (1.0, 0.3),
            (2.0 * std::f64::consts::PI * 600.0, 1e-4),
            (4000.0, 0.05),
        ] {
            let a = DMatrix::from_row_slice(2, 2, &[0.0, w * t, -w * t, 0.0]);
            let e = expm(&a);
            let (s, c) = (w * t).sin_cos();
            let want = DMatrix::from_row_slice(2, 2, &[c, s, -s, c]);
            // error grows like eps * ||A|| through squaring
            let tol = 1e-14 * (1.0 + w * t);
            assert!((&e - &want).amax() < tol, "w t = {}: {e} vs {want}", w * t);
        }
    }

    #[test]
    fn acoustic_scale_similarity() {
        // A = V diag-blocks V^-1 with a lightly damped mode at 4000 rad/s and a fast pole at
        // -1e5, times h = 1e-4 (||A h|| ~ 10): compare with the exact block exponential.
        let h = 1e-4;
        let (sig, w, fast) = (-20.0, 4000.0, -1e5);
        let mut j = DMatrix::zeros(3, 3);
        j[(0, 0)] = sig;
        j[(0, 1)] = w;
        j[(1, 0)] = -w;
        j[(1, 1)] = sig;
        j[(2, 2)] = fast;
        let mut rng = Rng::new(3);
        let v = DMatrix::identity(3, 3) + rng.matrix(3, 3) * 0.3;
        let vinv = v.clone().try_inverse().unwrap();
        let a = &v * &j * &vinv * h;
        let (s, c) = (w * h).sin_cos();
        let g = (sig * h).exp();
        let mut ej = DMatrix::zeros(3, 3);
        ej[(0, 0)] = g * c;
        ej[(0, 1)] = g * s;
        ej[(1, 0)] = -g * s;
        ej[(1, 1)] = g * c;
        ej[(2, 2)] = (fast * h).exp();
        let want = &v * ej * &vinv;
        let e = expm(&a);
        assert!(rel_err(&e, &want) < 1e-12, "{}", rel_err(&e, &want));
        // and e^{A} e^{-A} = I
        let prod = &e * expm(&(-&a));
        assert!((prod - DMatrix::identity(3, 3)).amax() < 1e-9);
    }
}
