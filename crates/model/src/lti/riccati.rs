//! Continuous algebraic Riccati equations, LQR / LQRY / Kalman gains and the LQG controller.
//!
//! The CARE `A^T X + X A - X G X + Q = 0`, `G = B R^{-1} B^T`, is solved through the matrix
//! sign function of the Hamiltonian `H = [[A, -G], [-Q, -A^T]]` (Newton iteration with
//! determinant scaling, Byers 1987), the stabilising solution then follows from an
//! overdetermined linear system (Gardiner & Laub 1986). A few Newton-Kleinman correction
//! steps (one Lyapunov solve each) polish the result to a residual near machine precision.

use nalgebra::DMatrix;

use super::lyap::{eigvals, lyap};
use super::ss::StateSpace;

/// The matrix sign function `sign(Z)` by the scaled Newton iteration
/// `Z <- (c Z + (c Z)^{-1}) / 2`, `c = |det Z|^{-1/N}` (scaling switched off near
/// convergence). Its `+1` / `-1` eigenspaces are the invariant subspaces of `Z` for the
/// right / left half plane; it fails when `Z` has (numerically) imaginary-axis eigenvalues.
pub fn matrix_sign(z0: &DMatrix<f64>) -> Result<DMatrix<f64>, String> {
    let nn = z0.nrows();
    if z0.ncols() != nn {
        return Err("matrix_sign: matrix must be square".into());
    }
    if nn == 0 {
        return Ok(DMatrix::zeros(0, 0));
    }
    let tol = 10.0 * nn as f64 * f64::EPSILON;
    let mut z = z0.clone();
    let mut prev = f64::INFINITY;
    let mut scaling = true;
    for _ in 0..100 {
        let lu = z.clone().lu();
        let u = lu.u();
        let mut logdet = 0.0;
        for i in 0..nn {
            logdet += u[(i, i)].abs().ln();
        }
        let zinv = lu
            .try_inverse()
            .ok_or("matrix_sign: singular iterate (eigenvalue on the imaginary axis?)")?;
        let c = if scaling && logdet.is_finite() {
            (-logdet / nn as f64).exp()
        } else {
            1.0
        };
        let znew = (&z * c + zinv / c) * 0.5;
        if znew.iter().any(|v| !v.is_finite()) {
            return Err("matrix_sign: iteration diverged".into());
        }
        let rel = (&znew - &z).norm() / znew.norm();
        z = znew;
        if rel < 1e-2 {
            scaling = false;
        }
        if rel <= tol || (rel < 1e-8 && rel >= prev) {
            return Ok(z);
        }
        prev = rel;
    }
    Err(
        "matrix_sign: Newton iteration did not converge in 100 steps \
         (eigenvalues close to the imaginary axis?)"
            .into(),
    )
}

/// `R^{-1} M` for symmetric positive definite `R` (Cholesky); errors if `R` is not SPD.
fn spd_solve(r: &DMatrix<f64>, m: &DMatrix<f64>) -> Result<DMatrix<f64>, String> {
    let rs = (r + r.transpose()) * 0.5;
    let ch = rs
        .cholesky()
        .ok_or("R must be symmetric positive definite")?;
    Ok(ch.solve(m))
}

/// Relative residual of the CARE, normalised by the sizes of its terms:
/// `||A^T X + X A - X G X + Q||_F / (||A^T X||_F + ||X A||_F + ||X G X||_F + ||Q||_F)`,
/// `G = B R^{-1} B^T`. (The cruder `2||A|| ||X|| + ||G|| ||X||^2 + ||Q||` normalisation
/// looks far too optimistic when the states are badly scaled.)
pub fn care_residual(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    x: &DMatrix<f64>,
) -> f64 {
    let g = match spd_solve(r, &b.transpose()) {
        Ok(rb) => b * rb,
        Err(_) => return f64::NAN,
    };
    let atx = a.transpose() * x;
    let xa = x * a;
    let xgx = x * &g * x;
    let res = &atx + &xa - &xgx + q;
    let den = atx.norm() + xa.norm() + xgx.norm() + q.norm();
    if den == 0.0 {
        res.norm()
    } else {
        res.norm() / den
    }
}

/// Symmetric stabilising solution `X` of `A^T X + X A - X B R^{-1} B^T X + Q = 0`
/// (`A - B R^{-1} B^T X` Hurwitz). Needs `R` SPD, `Q` symmetric, `(A, B)` stabilisable and
/// no unobservable modes of `(Q, A)` on the imaginary axis; errors otherwise.
pub fn care(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> Result<DMatrix<f64>, String> {
    let n = a.nrows();
    let m = b.ncols();
    if a.ncols() != n || b.nrows() != n || q.shape() != (n, n) || r.shape() != (m, m) {
        return Err(format!(
            "care: shapes A {:?}, B {:?}, Q {:?}, R {:?} do not agree",
            a.shape(),
            b.shape(),
            q.shape(),
            r.shape()
        ));
    }
    if n == 0 {
        return Ok(DMatrix::zeros(0, 0));
    }
    let q = (q + q.transpose()) * 0.5;
    let g = b * spd_solve(r, &b.transpose())?;
    let g = (&g + g.transpose()) * 0.5;
    let mut h = DMatrix::zeros(2 * n, 2 * n);
    h.view_mut((0, 0), (n, n)).copy_from(a);
    h.view_mut((0, n), (n, n)).copy_from(&(-&g));
    h.view_mut((n, 0), (n, n)).copy_from(&(-&q));
    h.view_mut((n, n), (n, n)).copy_from(&(-a.transpose()));
    let w = matrix_sign(&h)?;
    // (W + I) [I; X] = 0  =>  [W12; W22 + I] X = -[W11 + I; W21]
    let eye = DMatrix::<f64>::identity(n, n);
    let mut lhs = DMatrix::zeros(2 * n, n);
    lhs.view_mut((0, 0), (n, n))
        .copy_from(&w.view((0, n), (n, n)));
    lhs.view_mut((n, 0), (n, n))
        .copy_from(&(w.view((n, n), (n, n)) + &eye));
    let mut rhs = DMatrix::zeros(2 * n, n);
    rhs.view_mut((0, 0), (n, n))
        .copy_from(&(-(w.view((0, 0), (n, n)) + &eye)));
    rhs.view_mut((n, 0), (n, n))
        .copy_from(&(-w.view((n, 0), (n, n))));
    let qr = lhs.qr();
    let qty = qr.q().transpose() * rhs;
    let mut x = qr
        .r()
        .solve_upper_triangular(&qty)
        .ok_or("care: no stabilising solution (rank-deficient sign-function system)")?;
    x = (&x + x.transpose()) * 0.5;

    // Newton-Kleinman polishing: (A - G X)^T D + D (A - G X) + Res(X) = 0.
    let resid = |x: &DMatrix<f64>| a.transpose() * x + x * a - x * &g * x + &q;
    let mut rn = resid(&x).norm();
    for _ in 0..4 {
        let ac = a - &g * &x;
        let d = match lyap(&ac.transpose(), &resid(&x)) {
            Ok(d) => d,
            Err(_) => break,
        };
        let xn = &x + d;
        let xn = (&xn + xn.transpose()) * 0.5;
        let rnew = resid(&xn).norm();
        if rnew < rn {
            x = xn;
            let done = rnew > 0.5 * rn;
            rn = rnew;
            if done {
                break;
            }
        } else {
            break;
        }
    }
    if x.iter().any(|v| !v.is_finite()) {
        return Err("care: solution is not finite".into());
    }
    let ac = a - &g * &x;
    let worst = eigvals(&ac)?
        .iter()
        .map(|z| z.re)
        .fold(f64::NEG_INFINITY, f64::max);
    if worst >= 0.0 {
        return Err(format!(
            "care: solution is not stabilising (closed-loop eigenvalue with Re = {worst:e})"
        ));
    }
    Ok(x)
}

/// LQR state feedback `u = -K x` minimising `int x'Qx + u'Ru dt`: returns `(K, X)` with
/// `K = R^{-1} B^T X` and `X` the stabilising CARE solution.
pub fn lqr(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> Result<(DMatrix<f64>, DMatrix<f64>), String> {
    let x = care(a, b, q, r)?;
    let k = spd_solve(r, &(b.transpose() * &x))?;
    Ok((k, x))
}

/// LQR with a cross term, cost `int x'Qx + u'Ru + 2 x'N u dt`: the substitution
/// `A~ = A - B R^{-1} N^T`, `Q~ = Q - N R^{-1} N^T` gives a plain CARE, and
/// `K = R^{-1} (B^T X + N^T)`. Returns `(K, X)`.
pub fn lqr_cross(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    n: &DMatrix<f64>,
) -> Result<(DMatrix<f64>, DMatrix<f64>), String> {
    if n.shape() != b.shape() {
        return Err(format!(
            "lqr_cross: N {:?} must be shaped like B",
            n.shape()
        ));
    }
    let rinv_nt = spd_solve(r, &n.transpose())?;
    let at = a - b * &rinv_nt;
    let qt = q - n * &rinv_nt;
    let x = care(&at, b, &qt, r)?;
    let k = spd_solve(r, &(b.transpose() * &x + n.transpose()))?;
    Ok((k, x))
}

/// Output-weighted LQR (MATLAB `lqry`): minimises `int y'Qy + u'Ru dt` with `y = Cx + Du`,
/// i.e. state weight `C'QC`, input weight `R + D'QD` and cross term `C'QD`. Returns `(K, X)`
/// for `u = -K x`.
pub fn lqry(
    sys: &StateSpace,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> Result<(DMatrix<f64>, DMatrix<f64>), String> {
    let p = sys.n_outputs();
    if q.shape() != (p, p) || r.shape() != (sys.n_inputs(), sys.n_inputs()) {
        return Err(format!(
            "lqry: Q {:?} must be {p}x{p} and R {:?} must be m x m",
            q.shape(),
            r.shape()
        ));
    }
    let (c, d) = (&sys.c, &sys.d);
    let qe = c.transpose() * q * c;
    let re = r + d.transpose() * q * d;
    let ne = c.transpose() * q * d;
    if d.amax() == 0.0 {
        lqr(&sys.a, &sys.b, &qe, &re)
    } else {
        lqr_cross(&sys.a, &sys.b, &qe, &re, &ne)
    }
}

/// Continuous-time Kalman filter for `x' = A x + B u + B w`, `y = C x + D u + v` with
/// `E[w w'] = Qn`, `E[v v'] = Rn` (process noise at the plant input, uncorrelated with the
/// measurement noise). Returns `(L, P)`: the estimator
/// `x_hat' = A x_hat + B u + L (y - C x_hat - D u)` with `L = P C' Rn^{-1}`, `P` the
/// stationary error covariance (`A P + P A' - P C' Rn^{-1} C P + B Qn B' = 0`).
pub fn kalman(
    sys: &StateSpace,
    qn: &DMatrix<f64>,
    rn: &DMatrix<f64>,
) -> Result<(DMatrix<f64>, DMatrix<f64>), String> {
    let (m, p) = (sys.n_inputs(), sys.n_outputs());
    if qn.shape() != (m, m) || rn.shape() != (p, p) {
        return Err(format!(
            "kalman: Qn {:?} must be {m}x{m}, Rn {:?} must be {p}x{p}",
            qn.shape(),
            rn.shape()
        ));
    }
    let gq = &sys.b * qn * sys.b.transpose();
    let pm = care(&sys.a.transpose(), &sys.c.transpose(), &gq, rn)?;
    let l = spd_solve(rn, &(&sys.c * &pm))?.transpose();
    Ok((l, pm))
}

/// The LQG (observer-based) controller from measured outputs `y` to plant inputs `u`:
/// `x_hat' = (A - B K - L C + L D K) x_hat + L y`, `u = -K x_hat`, assuming its output is fed
/// back to the plant (so `u` in the estimator is `-K x_hat`). Inputs are named after the
/// plant outputs, outputs after the plant inputs.
pub fn lqg_controller(
    sys: &StateSpace,
    k: &DMatrix<f64>,
    l: &DMatrix<f64>,
) -> Result<StateSpace, String> {
    let (n, m, p) = (sys.order(), sys.n_inputs(), sys.n_outputs());
    if k.shape() != (m, n) || l.shape() != (n, p) {
        return Err(format!(
            "lqg_controller: K {:?} must be {m}x{n}, L {:?} must be {n}x{p}",
            k.shape(),
            l.shape()
        ));
    }
    let ac = &sys.a - &sys.b * k - l * &sys.c + l * &sys.d * k;
    Ok(StateSpace::new(
        ac,
        l.clone(),
        -k,
        DMatrix::zeros(m, p),
        sys.outputs.clone(),
        sys.inputs.clone(),
    ))
}

#[cfg(test)]
mod tests {
    use super::super::expm::test_support::Rng;
    use super::*;
    fn max_re(a: &DMatrix<f64>) -> f64 {
        eigvals(a)
            .unwrap()
            .iter()
            .map(|z| z.re)
            .fold(f64::NEG_INFINITY, f64::max)
    }

    #[test]
    fn scalar_analytic() {
        for &(a, b, q, r) in &[
            (2.0, 3.0, 4.0, 5.0),
            (-1.0, 0.5, 1.0, 1e-2),
            (1e3, 1.0, 1.0, 1.0),
        ] {
            let x = care(
                &DMatrix::from_element(1, 1, a),
                &DMatrix::from_element(1, 1, b),
                &DMatrix::from_element(1, 1, q),
                &DMatrix::from_element(1, 1, r),
            )
            .unwrap()[(0, 0)];
            let want = (a + (a * a + b * b * q / r).sqrt()) * r / (b * b);
            assert!((x - want).abs() < 1e-12 * want.abs(), "{x} vs {want}");
        }
    }

    #[test]
    fn double_integrator_lqr() {
        // Q = I, R = 1: X = [[sqrt3, 1], [1, sqrt3]], K = [1, sqrt3].
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
        let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
        let (k, x) = lqr(&a, &b, &DMatrix::identity(2, 2), &DMatrix::identity(1, 1)).unwrap();
        let s3 = 3f64.sqrt();
        let xw = DMatrix::from_row_slice(2, 2, &[s3, 1.0, 1.0, s3]);
        assert!((&x - xw).amax() < 1e-13, "{x}");
        assert!((k[(0, 0)] - 1.0).abs() < 1e-13 && (k[(0, 1)] - s3).abs() < 1e-13);
    }

    /// Random Gaussian A shifted left so that only a few eigenvalues stay unstable (with all
    /// ~n/2 unstable and one input, X has norm ~1e12 and the problem is hopeless in double
    /// precision for any method).
    fn random_unstable(seed: u64, n: usize) -> StateSpace {
        let mut rng = Rng::new(seed);
        let a = rng.matrix(n, n) - DMatrix::identity(n, n) * (0.7 * (n as f64).sqrt());
        StateSpace::unnamed(a, rng.matrix(n, 1), rng.matrix(1, n), DMatrix::zeros(1, 1))
    }

    #[test]
    fn random_unstable_24_lqr_and_kalman() {
        let sys = random_unstable(17, 24);
        let n_unstable = eigvals(&sys.a)
            .unwrap()
            .iter()
            .filter(|z| z.re > 0.0)
            .count();
        eprintln!("24-state test system: {n_unstable} unstable eigenvalues");
        assert!(n_unstable >= 2, "test system should be unstable");
        let q = sys.c.transpose() * &sys.c + DMatrix::identity(24, 24) * 1e-2;
        let r = DMatrix::identity(1, 1);
        let (k, x) = lqr(&sys.a, &sys.b, &q, &r).unwrap();
        let res = care_residual(&sys.a, &sys.b, &q, &r, &x);
        eprintln!("CARE 24-state relative residual {res:.2e}");
        assert!(res < 1e-10, "residual {res}");
        assert!((&x - x.transpose()).amax() == 0.0);
        assert!(max_re(&(&sys.a - &sys.b * &k)) < 0.0);
        // X is positive definite for Q > 0
        assert!(x.clone().symmetric_eigen().eigenvalues.min() > 0.0);

        let (l, p) = kalman(
            &sys,
            &DMatrix::identity(1, 1),
            &DMatrix::from_element(1, 1, 0.1),
        )
        .unwrap();
        // dual residual: A P + P A' - P C' Rn^-1 C P + B Qn B' = 0
        let resk = care_residual(
            &sys.a.transpose(),
            &sys.c.transpose(),
            &(&sys.b * sys.b.transpose()),
            &DMatrix::from_element(1, 1, 0.1),
            &p,
        );
        eprintln!("Kalman 24-state relative residual {resk:.2e}");
        assert!(resk < 1e-10);
        assert!(max_re(&(&sys.a - &l * &sys.c)) < 0.0);
    }

    #[test]
    fn lqry_matches_care_when_d_is_zero() {
        let sys = random_unstable(3, 6);
        let qy = DMatrix::from_element(1, 1, 2.5);
        let r = DMatrix::from_element(1, 1, 0.3);
        let (k, x) = lqry(&sys, &qy, &r).unwrap();
        let x2 = care(&sys.a, &sys.b, &(sys.c.transpose() * &qy * &sys.c), &r).unwrap();
        assert!((&x - &x2).amax() < 1e-10 * x2.amax());
        let k2 = sys.b.transpose() * &x2 / 0.3;
        assert!((&k - k2).amax() < 1e-10 * k.amax());
    }

    #[test]
    fn lqry_with_feedthrough_satisfies_cross_term_care() {
        let mut sys = random_unstable(8, 5);
        sys.d = DMatrix::from_element(1, 1, 0.7);
        let qy = DMatrix::from_element(1, 1, 2.0);
        let r = DMatrix::from_element(1, 1, 0.5);
        let (k, x) = lqry(&sys, &qy, &r).unwrap();
        // A'X + XA - (XB + N) Re^{-1} (B'X + N') + Qe = 0
        let (a, b, c, d) = (&sys.a, &sys.b, &sys.c, &sys.d);
        let qe = c.transpose() * &qy * c;
        let re = &r + d.transpose() * &qy * d;
        let ne = c.transpose() * &qy * d;
        let xbn = &x * b + &ne;
        let res = a.transpose() * &x + &x * a
            - &xbn * re.clone().try_inverse().unwrap() * xbn.transpose()
            + &qe;
        assert!(res.amax() < 1e-9 * (x.amax() * a.amax()), "{}", res.amax());
        let kw = re.try_inverse().unwrap() * xbn.transpose();
        assert!((&k - kw).amax() < 1e-12 * k.amax());
        assert!(max_re(&(a - b * &k)) < 0.0);
    }

    #[test]
    fn lqg_closed_loop_separation() {
        // Closed loop of plant and controller has the eigenvalues of A - BK and A - LC.
        let mut sys = random_unstable(21, 8);
        sys.d = DMatrix::from_element(1, 1, 0.2);
        let (k, _) = lqry(&sys, &DMatrix::identity(1, 1), &DMatrix::identity(1, 1)).unwrap();
        let (l, _) = kalman(&sys, &DMatrix::identity(1, 1), &DMatrix::identity(1, 1)).unwrap();
        let ctrl = lqg_controller(&sys, &k, &l).unwrap();
        assert_eq!(ctrl.inputs, sys.outputs);
        let n = 8;
        // u = Cc xc (Dc = 0), y = C x + D u
        let mut acl = DMatrix::zeros(2 * n, 2 * n);
        acl.view_mut((0, 0), (n, n)).copy_from(&sys.a);
        acl.view_mut((0, n), (n, n)).copy_from(&(&sys.b * &ctrl.c));
        acl.view_mut((n, 0), (n, n)).copy_from(&(&ctrl.b * &sys.c));
        acl.view_mut((n, n), (n, n))
            .copy_from(&(&ctrl.a + &ctrl.b * &sys.d * &ctrl.c));
        let got = eigvals(&acl).unwrap();
        let mut want = eigvals(&(&sys.a - &sys.b * &k)).unwrap();
        want.extend(eigvals(&(&sys.a - &l * &sys.c)).unwrap());
        assert_eq!(got.len(), want.len());
        // greedy nearest matching
        let mut used = vec![false; got.len()];
        for w in &want {
            let (j, dist) = got
                .iter()
                .enumerate()
                .filter(|(j, _)| !used[*j])
                .map(|(j, g)| (j, (g - w).norm()))
                .fold((usize::MAX, f64::INFINITY), |acc, x| {
                    if x.1 < acc.1 {
                        x
                    } else {
                        acc
                    }
                });
            used[j] = true;
            assert!(
                dist < 1e-5 * (1.0 + w.norm()),
                "{w}: nearest at distance {dist}"
            );
            assert!(got[j].re < 0.0);
        }
    }

    #[test]
    fn sign_function_of_diagonalisable() {
        let mut rng = Rng::new(2);
        let v = DMatrix::identity(4, 4) + rng.matrix(4, 4) * 0.2;
        let vi = v.clone().try_inverse().unwrap();
        let d = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![-3.0, 1e-2, 5e4, -1e3]));
        let s = matrix_sign(&(&v * d * &vi)).unwrap();
        let sd = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![-1.0, 1.0, 1.0, -1.0]));
        assert!((s - &v * sd * &vi).amax() < 1e-10);
    }

    #[test]
    fn failures_are_reported() {
        let a = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, -1.0]);
        let q = DMatrix::identity(2, 2);
        // unstable mode not reachable from the input: no stabilising solution
        let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
        assert!(care(&a, &b, &q, &DMatrix::identity(1, 1)).is_err());
        // R must be positive definite
        let b = DMatrix::from_row_slice(2, 1, &[1.0, 1.0]);
        assert!(care(&a, &b, &q, &DMatrix::from_element(1, 1, -1.0)).is_err());
        // shape mismatch
        assert!(care(&a, &b, &DMatrix::identity(3, 3), &DMatrix::identity(1, 1)).is_err());
    }
}
