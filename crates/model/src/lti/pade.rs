//! Pade approximants of a pure delay `e^{-s tau}` with a well-conditioned realisation.
//!
//! A companion form of a high-order Pade approximant has entries near `(2n)!/n! / tau^n`
//! (1e12 for the orders used here). The approximant is all-pass, so it factors into first-
//! and second-order all-pass sections built from the roots of its denominator; each section
//! has a balanced realisation with unit Gramians, and so does their cascade. Entries are then
//! of the size of the poles themselves.

use super::connect::series;
use super::ss::StateSpace;
use nalgebra::DMatrix;
use num_complex::Complex64;

/// Coefficients `q_0..q_n` (ascending powers of `sigma = s tau`) of the Pade denominator.
pub fn denominator_coefficients(n: usize) -> Vec<f64> {
    // q_k = (2n-k)! n! / ((2n)! k! (n-k)!), built by recurrence to avoid factorial overflow.
    let mut q = vec![1.0; n + 1];
    for k in 1..=n {
        q[k] = q[k - 1] * (n - k + 1) as f64 / (k as f64 * (2 * n - k + 1) as f64);
    }
    q
}

/// Roots of the Pade denominator in the normalised variable `sigma` (Aberth iteration,
/// polished by Newton); all lie in the open left half plane.
pub fn denominator_roots(n: usize) -> Vec<Complex64> {
    let q = denominator_coefficients(n);
    let eval = |z: Complex64| -> (Complex64, Complex64) {
        let mut p = Complex64::new(0.0, 0.0);
        let mut dp = Complex64::new(0.0, 0.0);
        for &c in q.iter().rev() {
            dp = dp * z + p;
            p = p * z + c;
        }
        (p, dp)
    };
    let radius = n as f64;
    let mut z: Vec<Complex64> = (0..n)
        .map(|k| {
            Complex64::from_polar(
                radius,
                0.4 + 2.0 * std::f64::consts::PI * k as f64 / n as f64,
            )
        })
        .collect();
    for _ in 0..200 {
        let mut max_step: f64 = 0.0;
        for i in 0..n {
            let (p, dp) = eval(z[i]);
            let ratio = p / dp;
            let mut sum = Complex64::new(0.0, 0.0);
            for j in 0..n {
                if j != i {
                    sum += 1.0 / (z[i] - z[j]);
                }
            }
            let step = ratio / (1.0 - ratio * sum);
            z[i] -= step;
            max_step = max_step.max(step.norm() / z[i].norm().max(1.0));
        }
        if max_step < 1e-12 {
            break;
        }
    }
    for zi in z.iter_mut() {
        for _ in 0..3 {
            let (p, dp) = eval(*zi);
            if dp.norm() > 0.0 {
                *zi -= p / dp;
            }
        }
    }
    z
}

/// Balanced all-pass realisation of the order-`n` Pade approximant of `e^{-s tau}`.
pub fn pade_delay(tau: f64, n: usize) -> StateSpace {
    assert!(tau > 0.0, "delay must be positive");
    let mut roots = denominator_roots(n);
    roots.sort_by(|a, b| a.norm().partial_cmp(&b.norm()).unwrap());
    let mut sections: Vec<StateSpace> = Vec::new();
    let mut used = vec![false; roots.len()];
    for i in 0..roots.len() {
        if used[i] {
            continue;
        }
        used[i] = true;
        let p = roots[i];
        if p.im.abs() < 1e-9 * p.norm() {
            // (r - sigma)/(r + sigma) = -1 + 2r/(sigma + r)
            let r = -p.re;
            let g = (2.0 * r).sqrt();
            sections.push(StateSpace::unnamed(
                DMatrix::from_element(1, 1, -r),
                DMatrix::from_element(1, 1, g),
                DMatrix::from_element(1, 1, g),
                DMatrix::from_element(1, 1, -1.0),
            ));
        } else {
            // Pair with the conjugate root.
            let j = (0..roots.len())
                .filter(|&j| !used[j])
                .min_by(|&a, &b| {
                    (roots[a] - p.conj())
                        .norm()
                        .partial_cmp(&(roots[b] - p.conj()).norm())
                        .unwrap()
                })
                .expect("complex root without conjugate");
            used[j] = true;
            let alpha = -p.re;
            let r = p.norm();
            let g = 2.0 * alpha.sqrt();
            sections.push(StateSpace::unnamed(
                DMatrix::from_row_slice(2, 2, &[-2.0 * alpha, -r, r, 0.0]),
                DMatrix::from_row_slice(2, 1, &[g, 0.0]),
                DMatrix::from_row_slice(1, 2, &[-g, 0.0]),
                DMatrix::from_element(1, 1, 1.0),
            ));
        }
    }
    let mut sys = sections
        .into_iter()
        .reduce(|acc, s| series(&acc, &s))
        .unwrap_or_else(|| StateSpace::gain(DMatrix::from_element(1, 1, 1.0), vec![], vec![]));
    // sigma = s tau: A = A_sigma / tau, B and C by 1/sqrt(tau) keeps unit Gramians.
    sys.a /= tau;
    sys.b /= tau.sqrt();
    sys.c /= tau.sqrt();
    sys.with_names(vec!["in".into()], vec!["out".into()])
}

/// Phase error (degrees) of the order-`n` approximant of `e^{-s tau}` at `f_hz`:
/// Pade phase minus the exact `-2 pi f tau`, both unwrapped from DC.
pub fn phase_error_deg(tau: f64, n: usize, f_hz: f64) -> f64 {
    // Each all-pass factor contributes a continuous phase; summing the per-root phases
    // (-sigma - p)/(sigma - p) unwraps exactly.
    let w = 2.0 * std::f64::consts::PI * f_hz * tau;
    let s = Complex64::new(0.0, w);
    let phase: f64 = denominator_roots(n)
        .iter()
        .map(|&p| {
            let num = -s - p;
            let den = s - p;
            // Continuous in w from 0 (where the factor is +1): arg(num) - arg(den) with
            // both arguments measured so they start from their DC values.
            (num / (-p)).arg() - (den / (-p)).arg()
        })
        .sum();
    (phase + w).to_degrees()
}
