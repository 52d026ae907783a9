//! Balanced truncation for possibly unstable systems (like MATLAB `balred`).
//!
//! The system is first split additively, `G = G_s + G_u`, into its stable and
//! anti-stable parts (matrix sign function -> orthonormal basis of the unstable invariant
//! subspace -> block-triangular form -> Sylvester decoupling). The stable part is reduced by
//! square-root balanced truncation (Lyapunov gramians by Bartels-Stewart, symmetric square
//! roots, SVD); the unstable part is kept exactly. For the stable part this gives the
//! classical bound `||G - G_r||_inf <= 2 * sum of the discarded Hankel singular values`.

use nalgebra::{DMatrix, DVector};

use super::lyap::{eigvals, lyap, lyap_residual, sylvester};
use super::riccati::matrix_sign;
use super::ss::StateSpace;

/// Result of [`balred`].
#[derive(Clone, Debug)]
pub struct BalredResult {
    /// Reduced system: reduced stable part (states first) then the exact unstable part.
    pub sys: StateSpace,
    /// Hankel singular values of the stable part, descending (the unstable modes have none;
    /// MATLAB would list them as `Inf`).
    pub hankel_sv: Vec<f64>,
    /// Number of unstable (Re > 0) states, all kept.
    pub n_unstable: usize,
    /// Relative residuals of the controllability and observability gramian equations.
    pub lyap_residuals: (f64, f64),
}

/// Diagonal balancing (Parlett & Reinsch, as in LAPACK `gebal` without permutation):
/// returns `d` (powers of two) such that `D^{-1} A D` has rows and columns of comparable
/// norm. Exact in floating point; it removes the effect of arbitrary state scaling before
/// the sign-function and Lyapunov computations.
pub fn balance_diag(a: &DMatrix<f64>) -> DVector<f64> {
    let n = a.nrows();
    let mut m = a.clone();
    let mut d = DVector::from_element(n, 1.0);
    let radix = 2.0f64;
    let mut converged = false;
    let mut sweeps = 0;
    while !converged && sweeps < 100 {
        converged = true;
        sweeps += 1;
        for i in 0..n {
            let mut c = 0.0;
            let mut r = 0.0;
            for j in 0..n {
                if j != i {
                    c += m[(j, i)].abs();
                    r += m[(i, j)].abs();
                }
            }
            if c == 0.0 || r == 0.0 {
                continue;
            }
            let s = c + r;
            let mut f = 1.0;
            let (mut cc, mut rr) = (c, r);
            while cc < rr / radix {
                cc *= radix;
                rr /= radix;
                f *= radix;
            }
            while cc >= rr * radix {
                cc /= radix;
                rr *= radix;
                f /= radix;
            }
            if (cc + rr) < 0.95 * s {
                converged = false;
                d[i] *= f;
                // A <- D^{-1} A D for D = diag(.., f, ..): column i times f, row i over f.
                for j in 0..n {
                    m[(j, i)] *= f;
                    m[(i, j)] /= f;
                }
            }
        }
    }
    d
}

fn scale_sys(sys: &StateSpace, d: &DVector<f64>) -> StateSpace {
    let n = sys.order();
    let a = DMatrix::from_fn(n, n, |i, j| sys.a[(i, j)] * d[j] / d[i]);
    let b = DMatrix::from_fn(n, sys.n_inputs(), |i, j| sys.b[(i, j)] / d[i]);
    let c = DMatrix::from_fn(sys.n_outputs(), n, |i, j| sys.c[(i, j)] * d[j]);
    StateSpace::new(
        a,
        b,
        c,
        sys.d.clone(),
        sys.inputs.clone(),
        sys.outputs.clone(),
    )
}

fn empty_like(sys: &StateSpace, d: DMatrix<f64>) -> StateSpace {
    StateSpace::new(
        DMatrix::zeros(0, 0),
        DMatrix::zeros(0, sys.n_inputs()),
        DMatrix::zeros(sys.n_outputs(), 0),
        d,
        sys.inputs.clone(),
        sys.outputs.clone(),
    )
}

/// Additive decomposition `G = G_s + G_u`: `G_s` has all poles in Re < 0 and carries the
/// feedthrough `D`; `G_u` has all poles in Re > 0 and `D = 0`. Errors if `A` has
/// eigenvalues on (or numerically indistinguishable from) the imaginary axis.
///
/// The state coordinates of the parts are new (orthogonal and diagonal transformations of
/// the original ones); only the input-output behaviour is preserved.
///
/// Method: diagonal balancing; `S = sign(A)`; `n_u = (n + tr S)/2`; the leading left
/// singular vectors of `(I + S)/2` are an orthonormal basis of the unstable invariant
/// subspace, completing it orthogonally gives `[[A_u, A_us], [0, A_s]]`; the Sylvester
/// equation `A_u Z - Z A_s + A_us = 0` removes the coupling.
pub fn stable_unstable_split(sys: &StateSpace) -> Result<(StateSpace, StateSpace), String> {
    let n = sys.order();
    if n == 0 {
        return Ok((
            sys.clone(),
            empty_like(sys, DMatrix::zeros(sys.n_outputs(), sys.n_inputs())),
        ));
    }
    let bal = scale_sys(sys, &balance_diag(&sys.a));
    let a = &bal.a;
    let s = matrix_sign(a)?;
    let nu_f = 0.5 * (n as f64 + s.trace());
    let n_u = nu_f.round();
    if (nu_f - n_u).abs() > 1e-3 || n_u < 0.0 || n_u > n as f64 {
        return Err(format!(
            "stable_unstable_split: sign function trace gives non-integer unstable count {nu_f}"
        ));
    }
    let n_u = n_u as usize;
    let zero_d = DMatrix::zeros(sys.n_outputs(), sys.n_inputs());
    if n_u == 0 {
        return Ok((bal, empty_like(sys, zero_d)));
    }
    if n_u == n {
        let mut u = bal;
        let d = std::mem::replace(&mut u.d, zero_d);
        return Ok((empty_like(sys, d), u));
    }
    let n_s = n - n_u;
    let pu = (DMatrix::identity(n, n) + &s) * 0.5;
    let svd = pu.svd(true, false);
    let mut v = svd.u.ok_or("stable_unstable_split: SVD failed")?;
    let mut t = v.transpose() * a * &v;
    let mut leak = t.view((n_u, 0), (n_s, n_u)).norm() / t.norm();
    // Refine the invariant subspace (the sign function is only accurate to about
    // eps * cond): span(V_u + V_s Y) with T22 Y - Y T11 + E = 0 (linearised), then
    // re-orthonormalise [V_u + V_s Y, V_s] by QR.
    for _ in 0..3 {
        if leak < 1e-15 {
            break;
        }
        let e = t.view((n_u, 0), (n_s, n_u)).into_owned();
        let t11 = t.view((0, 0), (n_u, n_u)).into_owned();
        let t22 = t.view((n_u, n_u), (n_s, n_s)).into_owned();
        let y = match sylvester(&t22, &(-t11), &e) {
            Ok(y) => y,
            Err(_) => break,
        };
        let mut w = v.clone();
        let wu = v.columns(0, n_u) + v.columns(n_u, n_s) * &y;
        w.columns_mut(0, n_u).copy_from(&wu);
        let v2 = w.qr().q();
        let t2 = v2.transpose() * a * &v2;
        let leak2 = t2.view((n_u, 0), (n_s, n_u)).norm() / t2.norm();
        if leak2 < leak {
            v = v2;
            t = t2;
            leak = leak2;
        } else {
            break;
        }
    }
    let a_uu = t.view((0, 0), (n_u, n_u)).into_owned();
    let a_us = t.view((0, n_u), (n_u, n_s)).into_owned();
    let a_ss = t.view((n_u, n_u), (n_s, n_s)).into_owned();
    if leak > 1e-8 {
        return Err(format!(
            "stable_unstable_split: unstable subspace not invariant to working accuracy \
             (relative leak {leak:e}); eigenvalues too close to the imaginary axis?"
        ));
    }
    let z = sylvester(&a_uu, &(-&a_ss), &a_us)?;
    let bt = v.transpose() * &bal.b;
    let ct = &bal.c * &v;
    let b_u = bt.rows(0, n_u) - &z * bt.rows(n_u, n_s);
    let b_s = bt.rows(n_u, n_s).into_owned();
    let c_u = ct.columns(0, n_u).into_owned();
    let c_s = &c_u * &z + ct.columns(n_u, n_s);
    let stable = StateSpace::new(
        a_ss,
        b_s,
        c_s,
        sys.d.clone(),
        sys.inputs.clone(),
        sys.outputs.clone(),
    );
    let unstable = StateSpace::new(
        a_uu,
        b_u,
        c_u,
        zero_d,
        sys.inputs.clone(),
        sys.outputs.clone(),
    );
    for (part, want_neg) in [(&stable.a, true), (&unstable.a, false)] {
        if let Ok(ev) = eigvals(part) {
            if ev.iter().any(|z| (z.re < 0.0) != want_neg) {
                return Err(
                    "stable_unstable_split: parts have eigenvalues of the wrong sign \
                            (spectrum too close to the imaginary axis)"
                        .into(),
                );
            }
        }
    }
    Ok((stable, unstable))
}

/// `L` with `L L^T = X` for symmetric positive semidefinite `X` (eigen-decomposition,
/// negative rounding-level eigenvalues clipped to zero). Works where Cholesky fails for
/// numerically singular gramians.
fn psd_factor(x: &DMatrix<f64>) -> DMatrix<f64> {
    let e = ((x + x.transpose()) * 0.5).symmetric_eigen();
    let mut l = e.eigenvectors;
    for (j, &lam) in e.eigenvalues.iter().enumerate() {
        let s = lam.max(0.0).sqrt();
        l.column_mut(j).scale_mut(s);
    }
    l
}

struct Balanced {
    hsv: Vec<f64>,
    lp: DMatrix<f64>,
    lq: DMatrix<f64>,
    u: DMatrix<f64>,
    w: DMatrix<f64>,
    residuals: (f64, f64),
}

fn balance_stable(sys: &StateSpace) -> Result<Balanced, String> {
    let (a, b, c) = (&sys.a, &sys.b, &sys.c);
    let qb = b * b.transpose();
    let qc = c.transpose() * c;
    let at = a.transpose();
    let p = lyap(a, &qb)?;
    let q = lyap(&at, &qc)?;
    let residuals = (lyap_residual(a, &qb, &p), lyap_residual(&at, &qc, &q));
    let lp = psd_factor(&p);
    let lq = psd_factor(&q);
    let svd = (lq.transpose() * &lp).svd(true, true);
    let hsv = svd.singular_values.iter().copied().collect();
    Ok(Balanced {
        hsv,
        lp,
        lq,
        u: svd.u.ok_or("balred: SVD failed")?,
        w: svd.v_t.ok_or("balred: SVD failed")?.transpose(),
        residuals,
    })
}

/// Hankel singular values (descending) of a stable system. Errors if `A` is not Hurwitz.
pub fn hankel_singular_values(sys: &StateSpace) -> Result<Vec<f64>, String> {
    if sys.order() == 0 {
        return Ok(Vec::new());
    }
    if eigvals(&sys.a)?.iter().any(|z| z.re >= 0.0) {
        return Err("hankel_singular_values: system is not stable".into());
    }
    let bal = scale_sys(sys, &balance_diag(&sys.a));
    Ok(balance_stable(&bal)?.hsv)
}

/// Reduces `sys` to `order` states (MATLAB `balred` with truncation): the unstable part is
/// kept exactly, the stable part is reduced to `order - n_unstable` states by square-root
/// balanced truncation. Errors if `order < n_unstable` or the split fails. If the stable
/// part's gramian product has numerical rank below the requested order (HSVs below
/// `1e-15 sigma_1`), the reduced order is lowered to that rank (those states are
/// uncontrollable or unobservable to working precision). `order >= n` returns the split
/// system without truncation.
pub fn balred(sys: &StateSpace, order: usize) -> Result<BalredResult, String> {
    let (gs, gu) = stable_unstable_split(sys)?;
    let n_u = gu.order();
    if order < n_u {
        return Err(format!(
            "balred: requested order {order} is below the number of unstable states {n_u}"
        ));
    }
    let n_s = gs.order();
    let (gsr, hsv, residuals) = if n_s == 0 {
        (gs, Vec::new(), (0.0, 0.0))
    } else {
        let bal = balance_stable(&gs)?;
        let mut r = (order - n_u).min(n_s);
        let s1 = bal.hsv[0];
        let rank = bal.hsv.iter().filter(|&&s| s > 1e-15 * s1).count();
        if r >= n_s {
            (gs, bal.hsv, bal.residuals)
        } else {
            r = r.min(rank);
            let sig_isqrt =
                DMatrix::from_diagonal(&DVector::from_fn(r, |i, _| 1.0 / bal.hsv[i].sqrt()));
            let tl = &sig_isqrt * bal.u.columns(0, r).transpose() * bal.lq.transpose();
            let tr = &bal.lp * bal.w.columns(0, r) * &sig_isqrt;
            let red = StateSpace::new(
                &tl * &gs.a * &tr,
                &tl * &gs.b,
                &gs.c * &tr,
                gs.d.clone(),
                gs.inputs.clone(),
                gs.outputs.clone(),
            );
            (red, bal.hsv, bal.residuals)
        }
    };
    let (ns, nu) = (gsr.order(), n_u);
    let nt = ns + nu;
    let mut a = DMatrix::zeros(nt, nt);
    a.view_mut((0, 0), (ns, ns)).copy_from(&gsr.a);
    a.view_mut((ns, ns), (nu, nu)).copy_from(&gu.a);
    let mut b = DMatrix::zeros(nt, sys.n_inputs());
    b.rows_mut(0, ns).copy_from(&gsr.b);
    b.rows_mut(ns, nu).copy_from(&gu.b);
    let mut c = DMatrix::zeros(sys.n_outputs(), nt);
    c.columns_mut(0, ns).copy_from(&gsr.c);
    c.columns_mut(ns, nu).copy_from(&gu.c);
    Ok(BalredResult {
        sys: StateSpace::new(
            a,
            b,
            c,
            gsr.d.clone(),
            sys.inputs.clone(),
            sys.outputs.clone(),
        ),
        hankel_sv: hsv,
        n_unstable: n_u,
        lyap_residuals: residuals,
    })
}

#[cfg(test)]
mod tests {
    use super::super::expm::test_support::{cmax, freqresp, logspace, Rng};
    use super::*;

    /// Block-diagonal modal matrix from (sigma, omega) pairs (omega = 0: real pole) mixed
    /// by a random well-conditioned similarity and an arbitrary diagonal state scaling.
    fn modal_system(
        rng: &mut Rng,
        modes: &[(f64, f64)],
        m: usize,
        p: usize,
        state_scale: f64,
    ) -> StateSpace {
        let mut blocks = Vec::new();
        for &(s, w) in modes {
            if w == 0.0 {
                blocks.push(DMatrix::from_element(1, 1, s));
            } else {
                blocks.push(DMatrix::from_row_slice(2, 2, &[s, w, -w, s]));
            }
        }
        let n: usize = blocks.iter().map(|b| b.nrows()).sum();
        let mut a = DMatrix::zeros(n, n);
        let mut k = 0;
        for blk in &blocks {
            let r = blk.nrows();
            a.view_mut((k, k), (r, r)).copy_from(blk);
            k += r;
        }
        let v = DMatrix::identity(n, n) + rng.matrix(n, n) * (0.3 / (n as f64).sqrt());
        let vi = v.clone().try_inverse().unwrap();
        let sc = DVector::from_fn(n, |i, _| {
            state_scale.powf((i as f64 / n as f64) * 2.0 - 1.0)
        });
        let dm = DMatrix::from_diagonal(&sc);
        let dmi = DMatrix::from_diagonal(&sc.map(|x| 1.0 / x));
        let t = &v * &dm;
        let ti = &dmi * &vi;
        StateSpace::unnamed(
            &ti * a * &t,
            &ti * rng.matrix(n, m),
            rng.matrix(p, n) * &t,
            rng.matrix(p, m) * 0.1,
        )
    }

    fn max_rel_diff(g: &StateSpace, h: &StateSpace, ws: &DVector<f64>) -> f64 {
        let mut num: f64 = 0.0;
        let mut den: f64 = 0.0;
        for &w in ws.iter() {
            let a = freqresp(&g.a, &g.b, &g.c, &g.d, w);
            let b = freqresp(&h.a, &h.b, &h.c, &h.d, w);
            num = num.max(cmax(&(&a - &b)));
            den = den.max(cmax(&a));
        }
        num / den
    }

    /// Largest singular value of G(jw) - H(jw) over the grid (H-inf estimate).
    fn hinf_diff(g: &StateSpace, h: &StateSpace, ws: &DVector<f64>) -> f64 {
        ws.iter()
            .map(|&w| {
                let e = freqresp(&g.a, &g.b, &g.c, &g.d, w) - freqresp(&h.a, &h.b, &h.c, &h.d, w);
                e.svd(false, false).singular_values[0]
            })
            .fold(0.0, f64::max)
    }

    fn sum_sys(g: &StateSpace, h: &StateSpace) -> StateSpace {
        let (n1, n2) = (g.order(), h.order());
        let mut a = DMatrix::zeros(n1 + n2, n1 + n2);
        a.view_mut((0, 0), (n1, n1)).copy_from(&g.a);
        a.view_mut((n1, n1), (n2, n2)).copy_from(&h.a);
        let mut b = DMatrix::zeros(n1 + n2, g.n_inputs());
        b.rows_mut(0, n1).copy_from(&g.b);
        b.rows_mut(n1, n2).copy_from(&h.b);
        let mut c = DMatrix::zeros(g.n_outputs(), n1 + n2);
        c.columns_mut(0, n1).copy_from(&g.c);
        c.columns_mut(n1, n2).copy_from(&h.c);
        StateSpace::unnamed(a, b, c, &g.d + &h.d)
    }

    #[test]
    fn first_order_hsv() {
        // G = b c / (s - a), a < 0: P = b^2 / (2|a|), Q = c^2 / (2|a|), sigma = |b c| / (2|a|)
        let sys = StateSpace::unnamed(
            DMatrix::from_element(1, 1, -2.0),
            DMatrix::from_element(1, 1, 3.0),
            DMatrix::from_element(1, 1, 5.0),
            DMatrix::zeros(1, 1),
        );
        let h = hankel_singular_values(&sys).unwrap();
        assert!((h[0] - 15.0 / 4.0).abs() < 1e-14, "{h:?}");
        let r = balred(&sys, 1).unwrap();
        assert_eq!(r.n_unstable, 0);
        assert!((r.hankel_sv[0] - 3.75).abs() < 1e-14);
    }

    #[test]
    fn stable_truncation_error_bound() {
        let mut rng = Rng::new(99);
        let modes = [
            (-1.0, 10.0),
            (-3.0, 100.0),
            (-20.0, 700.0),
            (-5.0, 2000.0),
            (-400.0, 4000.0),
            (-50.0, 0.0),
            (-1e4, 0.0),
            (-1e5, 0.0),
        ];
        let sys = modal_system(&mut rng, &modes, 2, 2, 1e3);
        let n = sys.order();
        let ws = logspace(1e-1, 1e6, 2500);
        for r in [2usize, 5, 8] {
            let res = balred(&sys, r).unwrap();
            assert_eq!(res.sys.order(), r);
            let bound: f64 = 2.0 * res.hankel_sv[r..].iter().sum::<f64>();
            let err = hinf_diff(&sys, &res.sys, &ws);
            eprintln!(
                "balred {n}->{r}: grid Hinf error {err:.3e}, bound {bound:.3e}, gramian residuals {:.1e} {:.1e}",
                res.lyap_residuals.0, res.lyap_residuals.1
            );
            assert!(err <= bound * (1.0 + 1e-6), "r={r}: {err} > {bound}");
            // the error cannot be below sigma_{r+1} somewhere; the grid should see a good part
            assert!(
                err >= 0.3 * res.hankel_sv[r],
                "r={r}: {err} vs sigma {}",
                res.hankel_sv[r]
            );
            assert!(eigvals(&res.sys.a).unwrap().iter().all(|z| z.re < 0.0));
            assert!(res.lyap_residuals.0 < 1e-12 && res.lyap_residuals.1 < 1e-12);
        }
        // HSVs are descending and invariant under state scaling
        let hs = hankel_singular_values(&sys).unwrap();
        assert!(hs.windows(2).all(|w| w[0] >= w[1]));
        let d = DVector::from_fn(n, |i, _| 10f64.powi(i as i32 - 4));
        let hs2 = hankel_singular_values(&scale_sys(&sys, &d)).unwrap();
        for (x, y) in hs.iter().zip(hs2.iter()).take(8) {
            assert!((x - y).abs() < 1e-8 * hs[0], "{x} vs {y}");
        }
    }

    #[test]
    fn split_is_exact() {
        let mut rng = Rng::new(1234);
        let gs0 = modal_system(
            &mut rng,
            &[(-2.0, 30.0), (-100.0, 4000.0), (-7.0, 0.0)],
            2,
            3,
            1.0,
        );
        let mut gu0 = modal_system(&mut rng, &[(3.0, 500.0), (40.0, 0.0)], 2, 3, 1.0);
        gu0.d = DMatrix::zeros(3, 2);
        let g = sum_sys(&gs0, &gu0);
        // mix all states with a random similarity and a wild state scaling
        let n = g.order();
        let t = rng.matrix(n, n) + DMatrix::identity(n, n) * 3.0;
        let t = t * DMatrix::from_diagonal(&DVector::from_fn(n, |i, _| 10f64.powi(i as i32 - 3)));
        let ti = t.clone().try_inverse().unwrap();
        let g = g.similarity(&t, &ti);
        let (gs, gu) = stable_unstable_split(&g).unwrap();
        assert_eq!((gs.order(), gu.order()), (5, 3));
        assert!(eigvals(&gs.a).unwrap().iter().all(|z| z.re < 0.0));
        assert!(eigvals(&gu.a).unwrap().iter().all(|z| z.re > 0.0));
        let ws = logspace(1e-1, 1e5, 600);
        let e_sum = max_rel_diff(&g, &sum_sys(&gs, &gu), &ws);
        // the additive decomposition is unique (D in the stable part), so each part matches
        let e_u = max_rel_diff(&gu0, &gu, &ws);
        let e_s = max_rel_diff(&gs0, &gs, &ws);
        eprintln!("split errors: sum {e_sum:.1e}, unstable part {e_u:.1e}, stable part {e_s:.1e}");
        assert!(e_sum < 1e-9, "{e_sum}");
        assert!(e_u < 1e-8 && e_s < 1e-8, "{e_u} {e_s}");
    }

    #[test]
    fn acoustic_like_unstable_reduction() {
        // Eigenvalues with |Im| ~ 4000 rad/s, real parts -1 .. -1e5, two growing modes, state
        // scaling over 6 decades: keep the unstable modes, truncate the stable part.
        let mut rng = Rng::new(7);
        let modes = [
            (5.0, 4000.0),
            (12.0, 3800.0),
            (-1.0, 4100.0),
            (-30.0, 1200.0),
            (-300.0, 8000.0),
            (-2000.0, 4000.0),
            (-1e5, 0.0),
            (-3e4, 0.0),
            (-800.0, 0.0),
        ];
        let sys = modal_system(&mut rng, &modes, 1, 2, 1e3);
        let (gs, gu) = stable_unstable_split(&sys).unwrap();
        assert_eq!(gu.order(), 4);
        let ws = logspace(1.0, 1e6, 3000);
        let e_sum = max_rel_diff(&sys, &sum_sys(&gs, &gu), &ws);
        eprintln!("acoustic-like split error {e_sum:.1e}");
        assert!(e_sum < 1e-9, "{e_sum}");
        let res = balred(&sys, 8).unwrap();
        assert_eq!(res.n_unstable, 4);
        assert_eq!(res.sys.order(), 8);
        let bound: f64 = 2.0 * res.hankel_sv[4..].iter().sum::<f64>();
        let err = hinf_diff(&sys, &res.sys, &ws);
        eprintln!("acoustic-like balred 14->8: error {err:.3e} bound {bound:.3e}");
        assert!(err <= bound * (1.0 + 1e-6));
        let n_unst = eigvals(&res.sys.a)
            .unwrap()
            .iter()
            .filter(|z| z.re > 0.0)
            .count();
        assert_eq!(n_unst, 4);
        assert!(balred(&sys, 3).is_err());
    }

    #[test]
    fn larger_acoustic_pipeline() {
        // ~60 states: reduce, then design LQR / Kalman gains on full and reduced models.
        use super::super::riccati::{care_residual, kalman, lqry};
        let mut rng = Rng::new(31);
        let mut modes = vec![(8.0, 4000.0), (3.0, 4200.0)];
        for k in 0..22 {
            let w = 300.0 * (k + 1) as f64;
            modes.push((-(1.0 + 20.0 * rng.uniform()) * (1.0 + k as f64), w));
        }
        for k in 0..12 {
            modes.push((-1e3 * 10f64.powf(2.0 * k as f64 / 11.0), 0.0));
        }
        let sys = modal_system(&mut rng, &modes, 2, 4, 1e4);
        let n = sys.order();
        let t0 = std::time::Instant::now();
        let res = balred(&sys, 24).unwrap();
        let t_red = t0.elapsed();
        assert_eq!(res.n_unstable, 4);
        let ws = logspace(1.0, 1e6, 2000);
        let bound: f64 = 2.0 * res.hankel_sv[20..].iter().sum::<f64>();
        let err = hinf_diff(&sys, &res.sys, &ws);
        eprintln!(
            "balred {n}->24 in {t_red:?}: error {err:.3e} bound {bound:.3e}, residuals {:.1e} {:.1e}",
            res.lyap_residuals.0, res.lyap_residuals.1
        );
        assert!(err <= bound * (1.0 + 1e-6));
        for g in [&sys, &res.sys] {
            // D = 0 so that the CARE below is exactly the one lqry solves
            let mut g = g.clone();
            g.d.fill(0.0);
            let g = &g;
            let t0 = std::time::Instant::now();
            let q = DMatrix::identity(4, 4);
            let r = DMatrix::identity(2, 2);
            let (k, x) = lqry(g, &q, &r).unwrap();
            let qx = g.c.transpose() * &g.c;
            let rel = care_residual(&g.a, &g.b, &qx, &r, &x);
            let (l, p) = kalman(
                g,
                &DMatrix::identity(2, 2),
                &(DMatrix::identity(4, 4) * 1e-2),
            )
            .unwrap();
            let relk = care_residual(
                &g.a.transpose(),
                &g.c.transpose(),
                &(&g.b * g.b.transpose()),
                &(DMatrix::identity(4, 4) * 1e-2),
                &p,
            );
            eprintln!(
                "LQR/Kalman on {} states in {:?}: CARE residuals {rel:.1e} {relk:.1e}",
                g.order(),
                t0.elapsed()
            );
            assert!(rel < 1e-10 && relk < 1e-10);
            assert!(eigvals(&(&g.a - &g.b * &k))
                .unwrap()
                .iter()
                .all(|z| z.re < 0.0));
            assert!(eigvals(&(&g.a - &l * &g.c))
                .unwrap()
                .iter()
                .all(|z| z.re < 0.0));
        }
    }

    #[test]
    fn degenerate_cases() {
        let mut rng = Rng::new(5);
        // purely unstable: the stable part is a static gain carrying D
        let gu = modal_system(&mut rng, &[(2.0, 10.0), (1.0, 0.0)], 1, 1, 1.0);
        let (s, u) = stable_unstable_split(&gu).unwrap();
        assert_eq!((s.order(), u.order()), (0, 3));
        assert_eq!(s.d, gu.d);
        assert!(u.d.amax() == 0.0);
        let ws = logspace(1e-1, 1e3, 200);
        assert!(max_rel_diff(&gu, &sum_sys(&s, &u), &ws) < 1e-12);
        let r = balred(&gu, 3).unwrap();
        assert_eq!((r.sys.order(), r.n_unstable, r.hankel_sv.len()), (3, 3, 0));
        assert!(balred(&gu, 2).is_err());
        // order >= n: no truncation, same response
        let g = modal_system(
            &mut rng,
            &[(-2.0, 10.0), (-1.0, 0.0), (3.0, 0.0)],
            2,
            2,
            10.0,
        );
        let r = balred(&g, 10).unwrap();
        assert_eq!(r.sys.order(), 4);
        assert!(max_rel_diff(&g, &r.sys, &ws) < 1e-12);
        // eigenvalue on the imaginary axis: the split must refuse
        let osc = StateSpace::unnamed(
            DMatrix::from_row_slice(2, 2, &[0.0, 5.0, -5.0, 0.0]),
            DMatrix::from_element(2, 1, 1.0),
            DMatrix::from_element(1, 2, 1.0),
            DMatrix::zeros(1, 1),
        );
        assert!(stable_unstable_split(&osc).is_err());
    }
}
