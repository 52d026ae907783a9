//! Discretisation of continuous-time state-space systems (zero-order hold, Tustin).

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use super::expm::expm;
use super::ss::StateSpace;

/// A discrete-time system `x[k+1] = A x[k] + B u[k]`, `y[k] = C x[k] + D u[k]` with sample
/// time `h` (seconds) and the signal names of the continuous system it came from.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct DiscreteSs {
    pub a: DMatrix<f64>,
    pub b: DMatrix<f64>,
    pub c: DMatrix<f64>,
    pub d: DMatrix<f64>,
    pub h: f64,
    pub inputs: Vec<String>,
    pub outputs: Vec<String>,
}

impl DiscreteSs {
    pub fn order(&self) -> usize {
        self.a.nrows()
    }

    /// One sample: returns `y = C x + D u` (computed from the current state), then updates
    /// `x <- A x + B u`. This is the order a sampled controller runs in: output from the
    /// present state and input, then advance.
    pub fn step(&self, x: &mut DVector<f64>, u: &DVector<f64>) -> DVector<f64> {
        let y = &self.c * &*x + &self.d * u;
        let xn = &self.a * &*x + &self.b * u;
        *x = xn;
        y
    }
}

/// Zero-order-hold discretisation with sample time `h`: `[[Ad, Bd],[0, I]] =
/// expm([[A, B],[0, 0]] h)`, `Cd = C`, `Dd = D`. Exact for piecewise-constant inputs, which
/// is what a sampled controller feeding a DAC applies.
pub fn c2d_zoh(sys: &StateSpace, h: f64) -> DiscreteSs {
    let n = sys.order();
    let m = sys.n_inputs();
    let mut aug = DMatrix::zeros(n + m, n + m);
    aug.view_mut((0, 0), (n, n)).copy_from(&(&sys.a * h));
    aug.view_mut((0, n), (n, m)).copy_from(&(&sys.b * h));
    let e = expm(&aug);
    DiscreteSs {
        a: e.view((0, 0), (n, n)).into_owned(),
        b: e.view((0, n), (n, m)).into_owned(),
        c: sys.c.clone(),
        d: sys.d.clone(),
        h,
        inputs: sys.inputs.clone(),
        outputs: sys.outputs.clone(),
    }
}

/// Tustin (bilinear) discretisation `s = (2/h) (z-1)/(z+1)` without prewarping.
///
/// With `W = (I - A h/2)^{-1}`: `Ad = W (I + A h/2)`, `Bd = h W B`, `Cd = C W`,
/// `Dd = D + (h/2) C W B`, so that `Gd(z) = G((2/h)(z-1)/(z+1))` exactly. Fails if
/// `I - A h/2` is singular (a pole at `s = 2/h`).
pub fn c2d_tustin(sys: &StateSpace, h: f64) -> Result<DiscreteSs, String> {
    bilinear(sys, h, h)
}

/// Tustin discretisation prewarped at `w_p` rad/s: `s = (w_p / tan(w_p h/2)) (z-1)/(z+1)`, so
/// the discrete frequency response equals the continuous one exactly at `w_p` (useful to
/// keep a controlled acoustic mode at its true frequency). Requires `0 < w_p h < pi`.
pub fn c2d_tustin_prewarp(sys: &StateSpace, h: f64, w_p: f64) -> Result<DiscreteSs, String> {
    if !(w_p > 0.0 && w_p * h < std::f64::consts::PI) {
        return Err(format!(
            "prewarp frequency {w_p} rad/s must satisfy 0 < w_p h < pi (h = {h})"
        ));
    }
    let alpha = w_p / (w_p * h / 2.0).tan();
    bilinear(sys, h, 2.0 / alpha)
}

/// Bilinear map with "effective" step `he` (= h without prewarp), sample time `h`.
fn bilinear(sys: &StateSpace, h: f64, he: f64) -> Result<DiscreteSs, String> {
    if h <= 0.0 || !h.is_finite() {
        return Err(format!("sample time must be positive, got {h}"));
    }
    let n = sys.order();
    let eye = DMatrix::<f64>::identity(n, n);
    let m = &eye - &sys.a * (he / 2.0);
    let lu = m.lu();
    // W = M^{-1}; we need W (I + A he/2), W B, C W.
    let w = lu
        .try_inverse()
        .ok_or_else(|| "Tustin: I - A h/2 is singular (pole at s = 2/h)".to_string())?;
    let ad = &w * (&eye + &sys.a * (he / 2.0));
    let wb = &w * &sys.b;
    let cw = &sys.c * &w;
    let dd = &sys.d + &sys.c * &wb * (he / 2.0);
    Ok(DiscreteSs {
        a: ad,
        b: wb * he,
        c: cw,
        d: dd,
        h,
        inputs: sys.inputs.clone(),
        outputs: sys.outputs.clone(),
    })
}

#[cfg(test)]
mod tests {
    use super::super::expm::test_support::{cmax, eval_tf, Rng};
    use super::*;
    use num_complex::Complex64;

    fn first_order(tau: f64) -> StateSpace {
        StateSpace::unnamed(
            DMatrix::from_element(1, 1, -1.0 / tau),
            DMatrix::from_element(1, 1, 1.0 / tau),
            DMatrix::from_element(1, 1, 1.0),
            DMatrix::zeros(1, 1),
        )
    }

    #[test]
    fn zoh_first_order_analytic() {
        for &(tau, h) in &[(1.0, 0.1), (1e-3, 1e-4), (2.5e-5, 1e-4)] {
            let d = c2d_zoh(&first_order(tau), h);
            let e = (-h / tau).exp();
            assert!((d.a[(0, 0)] - e).abs() < 1e-14, "{} vs {e}", d.a[(0, 0)]);
            assert!((d.b[(0, 0)] - (1.0 - e)).abs() < 1e-14);
            assert_eq!(d.c[(0, 0)], 1.0);
            assert_eq!(d.h, h);
        }
    }

    #[test]
    fn zoh_double_integrator() {
        let h = 0.3;
        let sys = StateSpace::unnamed(
            DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]),
            DMatrix::from_row_slice(2, 1, &[0.0, 1.0]),
            DMatrix::from_row_slice(1, 2, &[1.0, 0.0]),
            DMatrix::zeros(1, 1),
        );
        let d = c2d_zoh(&sys, h);
        let a = DMatrix::from_row_slice(2, 2, &[1.0, h, 0.0, 1.0]);
        let b = DMatrix::from_row_slice(2, 1, &[h * h / 2.0, h]);
        assert!((&d.a - a).amax() < 1e-15);
        assert!((&d.b - b).amax() < 1e-15);
    }

    #[test]
    fn step_simulation_matches_exact_response() {
        // Unit step into 1/(tau s + 1): y[k] = 1 - exp(-k h / tau), y computed before update.
        let (tau, h) = (0.02, 1e-3);
        let d = c2d_zoh(&first_order(tau), h);
        let mut x = DVector::zeros(1);
        let u = DVector::from_element(1, 1.0);
        for k in 0..200 {
            let y = d.step(&mut x, &u);
            let want = 1.0 - (-(k as f64) * h / tau).exp();
            assert!((y[0] - want).abs() < 1e-12, "k={k}: {} vs {want}", y[0]);
        }
    }

    #[test]
    fn tustin_pole_map() {
        let h = 1e-3;
        for &s in &[-1.0, -300.0, -5000.0] {
            let sys = StateSpace::unnamed(
                DMatrix::from_element(1, 1, s),
                DMatrix::from_element(1, 1, 1.0),
                DMatrix::from_element(1, 1, 1.0),
                DMatrix::zeros(1, 1),
            );
            let d = c2d_tustin(&sys, h).unwrap();
            let z = (1.0 + s * h / 2.0) / (1.0 - s * h / 2.0);
            assert!((d.a[(0, 0)] - z).abs() < 1e-15);
            assert!(d.a[(0, 0)].abs() < 1.0);
            // and it is close to exp(s h) for |s h| small
            if (s * h).abs() < 0.01 {
                assert!((z - (s * h).exp()).abs() < 1e-7);
            }
        }
    }

    #[test]
    fn tustin_transfer_function_identity() {
        // Gd(z) == G((2/h)(z-1)/(z+1)) at arbitrary complex z, for a random 4x2x3 system.
        let mut rng = Rng::new(11);
        let a = rng.matrix(4, 4) - DMatrix::identity(4, 4) * 3.0;
        let sys = StateSpace::unnamed(a, rng.matrix(4, 2), rng.matrix(3, 4), rng.matrix(3, 2));
        let h = 0.05;
        let d = c2d_tustin(&sys, h).unwrap();
        for &z in &[
            Complex64::new(0.3, 0.8),
            Complex64::new(-0.5, 0.1),
            Complex64::new(2.0, -1.0),
        ] {
            let s = (z - 1.0) / (z + 1.0) * (2.0 / h);
            let gc = eval_tf(&sys.a, &sys.b, &sys.c, &sys.d, s);
            let gd = eval_tf(&d.a, &d.b, &d.c, &d.d, z);
            assert!(cmax(&(&gd - &gc)) < 1e-12 * cmax(&gc), "z={z}");
        }
    }

    #[test]
    fn tustin_prewarp_exact_at_wp() {
        // Lightly damped mode at 4000 rad/s sampled at 10 kHz: prewarped response at w_p is
        // exact; without prewarp it is not.
        let w0 = 4000.0;
        let a = DMatrix::from_row_slice(2, 2, &[-10.0, w0, -w0, -10.0]);
        let sys = StateSpace::unnamed(
            a,
            DMatrix::from_row_slice(2, 1, &[0.0, 1.0]),
            DMatrix::from_row_slice(1, 2, &[1.0, 0.0]),
            DMatrix::zeros(1, 1),
        );
        let h = 1e-4;
        let d = c2d_tustin_prewarp(&sys, h, w0).unwrap();
        let z = Complex64::new(0.0, w0 * h).exp();
        let gc = eval_tf(&sys.a, &sys.b, &sys.c, &sys.d, Complex64::new(0.0, w0));
        let gd = eval_tf(&d.a, &d.b, &d.c, &d.d, z);
        assert!(cmax(&(&gd - &gc)) < 1e-9 * cmax(&gc));
        let d0 = c2d_tustin(&sys, h).unwrap();
        let gd0 = eval_tf(&d0.a, &d0.b, &d0.c, &d0.d, z);
        assert!(cmax(&(&gd0 - &gc)) > 1e-3 * cmax(&gc));
        assert!(c2d_tustin_prewarp(&sys, h, 1e5).is_err());
    }
}
