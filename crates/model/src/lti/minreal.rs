//! Minimal realisation by orthogonal staircase reductions (Kalman decomposition).
//!
//! The controllability staircase (Van Dooren 1981, Varga 1981) applies orthogonal
//! similarities built from SVD rank decisions so that `(A, B)` becomes
//! `[[A_c, *], [0, A_uc]]`, `[B_c; 0]`; the observability staircase is the same algorithm on
//! the dual `(A^T, C^T)`. Only orthogonal transformations are used, so the kept part is a
//! backward-stable computation of the controllable / observable subsystem.

use nalgebra::DMatrix;

use super::ss::StateSpace;

/// Default relative rank tolerance (as MATLAB's `minreal`): `sqrt(eps)`.
pub const DEFAULT_TOL: f64 = 1.490_116_119_384_765_6e-8;

/// Controllability staircase of `(A, B, C)`. Returns the transformed `(A, B, C)` and the
/// dimension `nc` of the controllable subspace (leading states). Singular values below
/// `tol * max(||A||_F, ||B||_F)` count as zero.
fn staircase(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    c: &DMatrix<f64>,
    tol: f64,
) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>, usize) {
    let n = a.nrows();
    let tol = if tol > 0.0 { tol } else { DEFAULT_TOL };
    let thr = tol * a.norm().max(b.norm());
    let (mut at, mut bt, mut ct) = (a.clone(), b.clone(), c.clone());
    let mut k = 0;
    let mut prev: Option<(usize, usize)> = None;
    while k < n {
        let blk = match prev {
            None => bt.rows(k, n - k).into_owned(),
            Some((pk, pw)) => at.view((k, pk), (n - k, pw)).into_owned(),
        };
        let (nr, ncol) = blk.shape();
        if ncol == 0 {
            break;
        }
        // SVD of [M, 0] gives a full nr x nr orthogonal U (nalgebra returns the thin U).
        let mut aug = DMatrix::zeros(nr, ncol + nr);
        aug.columns_mut(0, ncol).copy_from(&blk);
        let svd = aug.svd(true, false);
        let u = match svd.u {
            Some(u) => u,
            None => break,
        };
        let rank = svd.singular_values.iter().filter(|&&s| s > thr).count();
        if rank == 0 {
            break;
        }
        // similarity blkdiag(I_k, U)
        let rows = u.transpose() * at.rows(k, nr);
        at.rows_mut(k, nr).copy_from(&rows);
        let cols = at.columns(k, nr) * &u;
        at.columns_mut(k, nr).copy_from(&cols);
        let br = u.transpose() * bt.rows(k, nr);
        bt.rows_mut(k, nr).copy_from(&br);
        let cc = ct.columns(k, nr) * &u;
        ct.columns_mut(k, nr).copy_from(&cc);
        // the rank decision: what lies below the leading `rank` rows is zero
        match prev {
            None => bt.rows_mut(k + rank, nr - rank).fill(0.0),
            Some((pk, pw)) => at.view_mut((k + rank, pk), (nr - rank, pw)).fill(0.0),
        }
        prev = Some((k, rank));
        k += rank;
    }
    (at, bt, ct, k)
}

fn check(sys: &StateSpace) -> Result<(), String> {
    if sys
        .a
        .iter()
        .chain(sys.b.iter())
        .chain(sys.c.iter())
        .any(|x| !x.is_finite())
    {
        return Err("minreal: system has non-finite entries".into());
    }
    Ok(())
}

/// The controllable subsystem of `sys` (orthogonal staircase on `(A, B)`): same transfer
/// function, `nc` states. `tol` is the relative rank tolerance (`<= 0` selects
/// [`DEFAULT_TOL`]).
pub fn controllable_part(sys: &StateSpace, tol: f64) -> Result<StateSpace, String> {
    check(sys)?;
    let (at, bt, ct, nc) = staircase(&sys.a, &sys.b, &sys.c, tol);
    Ok(StateSpace::new(
        at.view((0, 0), (nc, nc)).into_owned(),
        bt.rows(0, nc).into_owned(),
        ct.columns(0, nc).into_owned(),
        sys.d.clone(),
        sys.inputs.clone(),
        sys.outputs.clone(),
    ))
}

/// The observable subsystem of `sys` (staircase on the dual `(A^T, C^T)`): same transfer
/// function, `no` states.
pub fn observable_part(sys: &StateSpace, tol: f64) -> Result<StateSpace, String> {
    check(sys)?;
    let (at, bt, ct, no) = staircase(
        &sys.a.transpose(),
        &sys.c.transpose(),
        &sys.b.transpose(),
        tol,
    );
    Ok(StateSpace::new(
        at.view((0, 0), (no, no)).transpose(),
        ct.columns(0, no).transpose(),
        bt.rows(0, no).transpose(),
        sys.d.clone(),
        sys.inputs.clone(),
        sys.outputs.clone(),
    ))
}

/// Minimal realisation: removes uncontrollable, then unobservable states (this yields the
/// controllable-and-observable block of the Kalman decomposition, hence cancels pole-zero
/// pairs). `tol` is the relative rank tolerance (`<= 0`: `sqrt(eps)`); larger values also
/// remove nearly uncontrollable / unobservable states.
pub fn minreal(sys: &StateSpace, tol: f64) -> Result<StateSpace, String> {
    observable_part(&controllable_part(sys, tol)?, tol)
}

#[cfg(test)]
mod tests {
    use super::super::expm::test_support::{cmax, freqresp, logspace, Rng};
    use super::super::lyap::eigvals;
    use super::*;

    fn max_rel_diff(g: &StateSpace, h: &StateSpace) -> f64 {
        let (mut num, mut den) = (0.0f64, 0.0f64);
        for &w in logspace(1e-2, 1e3, 300).iter() {
            let a = freqresp(&g.a, &g.b, &g.c, &g.d, w);
            let b = freqresp(&h.a, &h.b, &h.c, &h.d, w);
            num = num.max(cmax(&(&a - &b)));
            den = den.max(cmax(&a));
        }
        num / den
    }

    fn sorted_eigs(a: &DMatrix<f64>) -> Vec<(f64, f64)> {
        let mut v: Vec<(f64, f64)> = eigvals(a).unwrap().iter().map(|z| (z.re, z.im)).collect();
        v.sort_by(|x, y| x.partial_cmp(y).unwrap());
        v
    }

    #[test]
    fn kalman_decomposition_reduces_to_minimal() {
        let mut rng = Rng::new(2024);
        // minimal part: eigenvalues -1, -2 +- 3j, 2 inputs, 2 outputs
        let am = DMatrix::from_row_slice(3, 3, &[-1.0, 0.0, 0.0, 0.0, -2.0, 3.0, 0.0, -3.0, -2.0]);
        let bm = rng.matrix(3, 2);
        let cm = rng.matrix(2, 3);
        let d = rng.matrix(2, 2);
        let minimal = StateSpace::unnamed(am.clone(), bm.clone(), cm.clone(), d.clone());
        // states [uo (2) | m (3) | uc (2)], A upper block triangular with couplings
        let auo = DMatrix::from_row_slice(2, 2, &[-4.0, 1.0, -1.0, -4.0]);
        let auc = DMatrix::from_row_slice(2, 2, &[-5.0, 0.0, 0.0, -7.0]);
        let mut a = DMatrix::zeros(7, 7);
        a.view_mut((0, 0), (2, 2)).copy_from(&auo);
        a.view_mut((2, 2), (3, 3)).copy_from(&am);
        a.view_mut((5, 5), (2, 2)).copy_from(&auc);
        a.view_mut((0, 2), (2, 5)).copy_from(&rng.matrix(2, 5));
        a.view_mut((2, 5), (3, 2)).copy_from(&rng.matrix(3, 2));
        let mut b = DMatrix::zeros(7, 2);
        b.rows_mut(0, 2).copy_from(&rng.matrix(2, 2));
        b.rows_mut(2, 3).copy_from(&bm);
        let mut c = DMatrix::zeros(2, 7);
        c.columns_mut(2, 3).copy_from(&cm);
        c.columns_mut(5, 2).copy_from(&rng.matrix(2, 2));
        let q = rng.orthogonal(7);
        let full = StateSpace::unnamed(a, b, c, d).similarity(&q, &q.transpose());
        assert!(max_rel_diff(&minimal, &full) < 1e-12);

        assert_eq!(controllable_part(&full, 0.0).unwrap().order(), 5);
        assert_eq!(observable_part(&full, 0.0).unwrap().order(), 5);
        let r = minreal(&full, 0.0).unwrap();
        assert_eq!(r.order(), 3);
        let e = max_rel_diff(&minimal, &r);
        eprintln!("minreal 7->3 frequency-response error {e:.1e}");
        assert!(e < 1e-9, "{e}");
        for (x, y) in sorted_eigs(&r.a).iter().zip(sorted_eigs(&am).iter()) {
            assert!(
                (x.0 - y.0).abs() < 1e-9 && (x.1 - y.1).abs() < 1e-9,
                "{x:?} vs {y:?}"
            );
        }
    }

    #[test]
    fn pole_zero_cancellation() {
        // (s + 1) / ((s + 1)(s + 2)) in controllable canonical form -> 1 / (s + 2)
        let sys = StateSpace::unnamed(
            DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -2.0, -3.0]),
            DMatrix::from_row_slice(2, 1, &[0.0, 1.0]),
            DMatrix::from_row_slice(1, 2, &[1.0, 1.0]),
            DMatrix::zeros(1, 1),
        );
        let r = minreal(&sys, 0.0).unwrap();
        assert_eq!(r.order(), 1);
        assert!((r.a[(0, 0)] + 2.0).abs() < 1e-12);
        assert!((r.c[(0, 0)] * r.b[(0, 0)] - 1.0).abs() < 1e-12);
        let want = StateSpace::unnamed(
            DMatrix::from_element(1, 1, -2.0),
            DMatrix::from_element(1, 1, 1.0),
            DMatrix::from_element(1, 1, 1.0),
            DMatrix::zeros(1, 1),
        );
        assert!(max_rel_diff(&want, &r) < 1e-12);
        // controllable (canonical form) but not observable
        assert_eq!(controllable_part(&sys, 0.0).unwrap().order(), 2);
        assert_eq!(observable_part(&sys, 0.0).unwrap().order(), 1);
    }

    #[test]
    fn minimal_system_is_kept() {
        let mut rng = Rng::new(77);
        let sys = StateSpace::unnamed(
            rng.matrix(5, 5) - DMatrix::identity(5, 5) * 3.0,
            rng.matrix(5, 1),
            rng.matrix(1, 5),
            DMatrix::zeros(1, 1),
        );
        let r = minreal(&sys, 0.0).unwrap();
        assert_eq!(r.order(), 5);
        assert!(max_rel_diff(&sys, &r) < 1e-10);
        // an empty / zero-input system has no controllable states
        let z = StateSpace::unnamed(
            sys.a.clone(),
            DMatrix::zeros(5, 1),
            sys.c.clone(),
            DMatrix::zeros(1, 1),
        );
        assert_eq!(minreal(&z, 0.0).unwrap().order(), 0);
    }
}
