//! Continuous Lyapunov and Sylvester equations by the Bartels-Stewart algorithm.
//!
//! Both matrices are reduced to real Schur form (orthogonal, so backward stable), the
//! transformed equation is solved block by block over the 1x1 / 2x2 diagonal blocks of the
//! quasi-triangular factors, and the solution is transformed back.

use nalgebra::{linalg::Schur, DMatrix};

/// A real Schur decomposition `A = Q T Q^T` with `T` upper quasi-triangular, plus the
/// diagonal blocks of `T` as `(start, size)` with size 1 (real eigenvalue) or 2.
pub(crate) struct RealSchur {
    pub q: DMatrix<f64>,
    pub t: DMatrix<f64>,
    pub blocks: Vec<(usize, usize)>,
}

/// Real Schur form via nalgebra, with an iteration cap (nalgebra's `Schur::new` would loop
/// forever on non-convergence) and negligible subdiagonal entries set to exact zeros so
/// that the block structure is unambiguous.
pub(crate) fn real_schur(a: &DMatrix<f64>) -> Result<RealSchur, String> {
    let n = a.nrows();
    if a.iter().any(|x| !x.is_finite()) {
        return Err("real Schur: matrix has non-finite entries".into());
    }
    let maxit = 200 * n.max(10);
    let (q, mut t) = match Schur::try_new(a.clone(), f64::EPSILON, maxit) {
        Some(s) => s.unpack(),
        None => {
            // nalgebra's Francis QR has no exceptional shifts and can stall (e.g. on cyclic
            // permutation matrices); an orthogonal similarity with a pseudo-random matrix
            // gives a different Hessenberg form, on which it converges.
            let mut found = None;
            for seed in 1..=3u64 {
                let q0 = pseudo_random_orthogonal(n, seed);
                let b = q0.transpose() * a * &q0;
                if let Some(s) = Schur::try_new(b, f64::EPSILON, maxit) {
                    let (q1, t) = s.unpack();
                    found = Some((q0 * q1, t));
                    break;
                }
            }
            match found {
                Some(x) => x,
                None => schur_from_eigenvectors(a).ok_or_else(|| {
                    format!("real Schur form of a {n}x{n} matrix did not converge")
                })?,
            }
        }
    };
    for j in 0..n {
        for i in (j + 2)..n {
            t[(i, j)] = 0.0;
        }
    }
    let mut blocks = Vec::new();
    let mut i = 0;
    while i < n {
        if i + 1 < n {
            let sub = t[(i + 1, i)].abs();
            let scale = t[(i, i)].abs() + t[(i + 1, i + 1)].abs();
            if sub > 0.0 && sub > f64::EPSILON * scale {
                blocks.push((i, 2));
                i += 2;
                continue;
            }
            t[(i + 1, i)] = 0.0;
        }
        blocks.push((i, 1));
        i += 1;
    }
    Ok(RealSchur { q, t, blocks })
}

/// A real Schur form from the (bounded, faer) packed real eigenvectors `A U = U Lambda_R`:
/// with `U = Q R`, `Q^T A Q = R Lambda_R R^-1` is upper quasi-triangular. `T` is computed
/// as the orthogonal similarity `Q^T A Q` itself; `None` if `A` is not diagonalisable to
/// working precision (the part below the blocks is not negligible).
fn schur_from_eigenvectors(a: &DMatrix<f64>) -> Option<(DMatrix<f64>, DMatrix<f64>)> {
    let n = a.nrows();
    let (vals, u) = super::eig::eigen_packed(a).ok()?;
    let q = u.qr().q();
    let mut t = q.transpose() * a * &q;
    let cols = super::eig::packed_columns(&vals);
    let mut first = vec![0usize; n];
    for &(j, pair) in &cols {
        first[j] = j;
        if let Some(k) = pair {
            first[k] = j;
        }
    }
    let tol = 1e-10 * a.norm();
    for j in 0..n {
        for i in (j + 1)..n {
            // inside a 2x2 block: (j + 1, j) with first[j + 1] == j
            if i == j + 1 && first[i] == j {
                continue;
            }
            if t[(i, j)].abs() > tol {
                return None;
            }
            t[(i, j)] = 0.0;
        }
    }
    Some((q, t))
}

/// A deterministic pseudo-random orthogonal matrix (Q factor of a xorshift-filled matrix).
fn pseudo_random_orthogonal(n: usize, seed: u64) -> DMatrix<f64> {
    let mut state = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
    let m = DMatrix::from_fn(n, n, |_, _| {
        state ^= state >> 12;
        state ^= state << 25;
        state ^= state >> 27;
        (state.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    });
    m.qr().q()
}

/// Eigenvalues of `A` read off its real Schur form (used to check stability of results).
pub(crate) fn eigvals(a: &DMatrix<f64>) -> Result<Vec<num_complex::Complex64>, String> {
    use num_complex::Complex64;
    let s = real_schur(a)?;
    let t = &s.t;
    let mut out = Vec::with_capacity(a.nrows());
    for &(i, p) in &s.blocks {
        if p == 1 {
            out.push(Complex64::new(t[(i, i)], 0.0));
        } else {
            let (a11, a12, a21, a22) = (t[(i, i)], t[(i, i + 1)], t[(i + 1, i)], t[(i + 1, i + 1)]);
            let half_tr = 0.5 * (a11 + a22);
            let disc = 0.25 * (a11 - a22) * (a11 - a22) + a12 * a21;
            if disc >= 0.0 {
                let r = disc.sqrt();
                out.push(Complex64::new(half_tr + r, 0.0));
                out.push(Complex64::new(half_tr - r, 0.0));
            } else {
                let r = (-disc).sqrt();
                out.push(Complex64::new(half_tr, r));
                out.push(Complex64::new(half_tr, -r));
            }
        }
    }
    Ok(out)
}

/// Solves the small `p x q` (p, q <= 2) equation `ta Y + Y tb = rhs` by its Kronecker form
/// `(I (x) ta + tb^T (x) I) vec Y = vec rhs`, with full pivoting. `gscale` (a norm of the
/// whole problem) sets the threshold below which a pivot counts as singular.
fn small_sylvester(
    ta: &DMatrix<f64>,
    tb: &DMatrix<f64>,
    rhs: &DMatrix<f64>,
    gscale: f64,
) -> Result<DMatrix<f64>, String> {
    let (p, q) = rhs.shape();
    let k = DMatrix::from_fn(p * q, p * q, |row, col| {
        let (r, c) = (row % p, row / p);
        let (r2, c2) = (col % p, col / p);
        let mut v = 0.0;
        if c == c2 {
            v += ta[(r, r2)];
        }
        if r == r2 {
            v += tb[(c2, c)];
        }
        v
    });
    let rv = DMatrix::from_column_slice(p * q, 1, rhs.as_slice());
    let lu = k.full_piv_lu();
    // The Kronecker matrix is singular iff some eigenvalue of ta equals minus one of tb.
    let min_piv = (0..p * q)
        .map(|i| lu.u()[(i, i)].abs())
        .fold(f64::INFINITY, f64::min);
    if min_piv.is_nan() || min_piv <= f64::EPSILON * gscale {
        return Err("Sylvester/Lyapunov equation is (nearly) singular: \
             eigenvalues of A and -B (or -A^T) coincide"
            .into());
    }
    let y = lu
        .solve(&rv)
        .ok_or_else(|| "singular block in Bartels-Stewart".to_string())?;
    Ok(DMatrix::from_column_slice(p, q, y.as_slice()))
}

/// Solves `A X + X B + C = 0` for `X` (Bartels-Stewart). Unique iff no eigenvalue of `A` is
/// the negative of an eigenvalue of `B`; used e.g. to decouple the stable and unstable parts
/// of a block-triangular state matrix. `A` is `n x n`, `B` is `m x m`, `C` is `n x m`.
pub fn sylvester(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    c: &DMatrix<f64>,
) -> Result<DMatrix<f64>, String> {
    let (n, m) = (a.nrows(), b.nrows());
    if a.ncols() != n || b.ncols() != m || c.shape() != (n, m) {
        return Err(format!(
            "sylvester: shapes A {:?}, B {:?}, C {:?} do not agree",
            a.shape(),
            b.shape(),
            c.shape()
        ));
    }
    if n == 0 || m == 0 {
        return Ok(DMatrix::zeros(n, m));
    }
    let sa = real_schur(a)?;
    let sb = real_schur(b)?;
    // T_A Y + Y T_B = F with Y = U^T X V, F = -U^T C V.
    let f = -(sa.q.transpose() * c * &sb.q);
    let (ta, tb) = (&sa.t, &sb.t);
    let gscale = ta.amax() + tb.amax();
    let mut y = DMatrix::<f64>::zeros(n, m);
    for &(i0, p) in sa.blocks.iter().rev() {
        let ie = i0 + p;
        for &(j0, q) in sb.blocks.iter() {
            let mut rhs = f.view((i0, j0), (p, q)).into_owned();
            if ie < n {
                rhs -= ta.view((i0, ie), (p, n - ie)) * y.view((ie, j0), (n - ie, q));
            }
            if j0 > 0 {
                rhs -= y.view((i0, 0), (p, j0)) * tb.view((0, j0), (j0, q));
            }
            let blk = small_sylvester(
                &ta.view((i0, i0), (p, p)).into_owned(),
                &tb.view((j0, j0), (q, q)).into_owned(),
                &rhs,
                gscale,
            )?;
            y.view_mut((i0, j0), (p, q)).copy_from(&blk);
        }
    }
    let x = &sa.q * y * sb.q.transpose();
    if x.iter().any(|v| !v.is_finite()) {
        return Err("sylvester: solution is not finite".into());
    }
    Ok(x)
}

/// Solves the continuous Lyapunov equation `A X + X A^T + Q = 0` (Bartels-Stewart on one
/// real Schur form of `A`, exploiting symmetry when `Q` is symmetric). For stable `A` and
/// `Q = B B^T` this is the controllability gramian; the observability gramian is
/// `lyap(&a.transpose(), &(c^T c))`.
pub fn lyap(a: &DMatrix<f64>, q: &DMatrix<f64>) -> Result<DMatrix<f64>, String> {
    let n = a.nrows();
    if a.ncols() != n || q.shape() != (n, n) {
        return Err(format!(
            "lyap: shapes A {:?}, Q {:?} do not agree",
            a.shape(),
            q.shape()
        ));
    }
    if n == 0 {
        return Ok(DMatrix::zeros(0, 0));
    }
    let asym = (q - q.transpose()).amax();
    if asym > 1e-14 * q.amax() {
        // Non-symmetric right-hand side: no symmetric solution, solve the general problem.
        return sylvester(a, &a.transpose(), q);
    }
    let s = real_schur(a)?;
    let t = &s.t;
    let gscale = 2.0 * t.amax();
    // T Y + Y T^T = F, F = -U^T Q U, Y symmetric: compute blocks (i, j) with j >= i from the
    // bottom-right corner up, mirroring each into (j, i).
    let f = -(s.q.transpose() * q * &s.q);
    let mut y = DMatrix::<f64>::zeros(n, n);
    let nb = s.blocks.len();
    for bi in (0..nb).rev() {
        let (i0, p) = s.blocks[bi];
        let ie = i0 + p;
        for bj in (bi..nb).rev() {
            let (j0, q) = s.blocks[bj];
            let je = j0 + q;
            let mut rhs = f.view((i0, j0), (p, q)).into_owned();
            if ie < n {
                rhs -= t.view((i0, ie), (p, n - ie)) * y.view((ie, j0), (n - ie, q));
            }
            if je < n {
                rhs -= y.view((i0, je), (p, n - je)) * t.view((j0, je), (q, n - je)).transpose();
            }
            let tii = t.view((i0, i0), (p, p)).into_owned();
            let tjj_t = t.view((j0, j0), (q, q)).transpose();
            let mut blk = small_sylvester(&tii, &tjj_t, &rhs, gscale)?;
            if bi == bj {
                blk = (&blk + blk.transpose()) * 0.5;
            }
            y.view_mut((i0, j0), (p, q)).copy_from(&blk);
            if bi != bj {
                y.view_mut((j0, i0), (q, p)).copy_from(&blk.transpose());
            }
        }
    }
    let x = &s.q * y * s.q.transpose();
    if x.iter().any(|v| !v.is_finite()) {
        return Err("lyap: solution is not finite".into());
    }
    Ok((&x + x.transpose()) * 0.5)
}

/// Relative residual `||A X + X A^T + Q||_F / (2 ||A||_F ||X||_F + ||Q||_F)` of a Lyapunov
/// solution: a normwise backward error, ~1e-16 for a backward-stable solve.
pub fn lyap_residual(a: &DMatrix<f64>, q: &DMatrix<f64>, x: &DMatrix<f64>) -> f64 {
    let r = a * x + x * a.transpose() + q;
    let den = 2.0 * a.norm() * x.norm() + q.norm();
    if den == 0.0 {
        r.norm()
    } else {
        r.norm() / den
    }
}

/// Relative residual `||A X + X B + C||_F / ((||A||_F + ||B||_F) ||X||_F + ||C||_F)`.
pub fn sylvester_residual(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    c: &DMatrix<f64>,
    x: &DMatrix<f64>,
) -> f64 {
    let r = a * x + x * b + c;
    let den = (a.norm() + b.norm()) * x.norm() + c.norm();
    if den == 0.0 {
        r.norm()
    } else {
        r.norm() / den
    }
}

#[cfg(test)]
mod tests {
    use super::super::expm::test_support::Rng;
    use super::*;

    #[test]
    fn scalar_analytic() {
        // 2 a x + q = 0  =>  x = -q / (2 a)
        let x = lyap(
            &DMatrix::from_element(1, 1, -2.0),
            &DMatrix::from_element(1, 1, 3.0),
        );
        assert!((x.unwrap()[(0, 0)] - 0.75).abs() < 1e-15);
        // Sylvester scalar: a x + x b + c = 0 => x = -c / (a + b)
        let x = sylvester(
            &DMatrix::from_element(1, 1, 3.0),
            &DMatrix::from_element(1, 1, -1.0),
            &DMatrix::from_element(1, 1, 4.0),
        )
        .unwrap();
        assert!((x[(0, 0)] + 2.0).abs() < 1e-15);
    }

    #[test]
    fn two_by_two_known_solution() {
        // Lightly damped oscillator (complex pair -> one 2x2 Schur block) and a chosen X.
        let a = DMatrix::from_row_slice(2, 2, &[-1.0, 50.0, -40.0, -3.0]);
        let x_true = DMatrix::from_row_slice(2, 2, &[2.0, 0.5, 0.5, 1.0]);
        let q = -(&a * &x_true + &x_true * a.transpose());
        let x = lyap(&a, &q).unwrap();
        assert!((&x - &x_true).amax() < 1e-13, "{x}");
        // Gramian of x' = -x + u: 1/2.
        let g = lyap(
            &DMatrix::from_element(1, 1, -1.0),
            &DMatrix::from_element(1, 1, 1.0),
        );
        assert!((g.unwrap()[(0, 0)] - 0.5).abs() < 1e-16);
    }

    fn random_stable(rng: &mut Rng, n: usize) -> DMatrix<f64> {
        // Random matrix shifted to be stable: the spectral abscissa of M is at most ||M||_2.
        let m = rng.matrix(n, n);
        let s = m.clone().svd(false, false).singular_values[0];
        m - DMatrix::identity(n, n) * (s * 0.6)
    }

    #[test]
    fn random_stable_40() {
        let mut rng = Rng::new(42);
        let n = 40;
        let mut a = random_stable(&mut rng, n);
        // make it genuinely stable (the 0.6 shift may leave a few unstable eigenvalues)
        let abscissa = a
            .clone()
            .complex_eigenvalues()
            .iter()
            .map(|z| z.re)
            .fold(f64::NEG_INFINITY, f64::max);
        if abscissa >= -0.1 {
            a -= DMatrix::identity(n, n) * (abscissa + 0.5);
        }
        let b = rng.matrix(n, 3);
        let q = &b * b.transpose();
        let x = lyap(&a, &q).unwrap();
        let res = lyap_residual(&a, &q, &x);
        eprintln!("lyap 40x40 relative residual {res:.2e}");
        assert!(res < 1e-12, "residual {res}");
        // Gramian of a stable system is positive semidefinite.
        let ev = x.clone().symmetric_eigen().eigenvalues;
        assert!(ev.min() > -1e-10 * ev.max());
        // compare with the general Sylvester path (independent block ordering)
        let x2 = sylvester(&a, &a.transpose(), &q).unwrap();
        assert!((&x - &x2).norm() < 1e-10 * x.norm());
    }

    #[test]
    fn sylvester_vs_kronecker() {
        // Independent check: dense Kronecker solve of (I (x) A + B^T (x) I) vec X = -vec C.
        let mut rng = Rng::new(5);
        let (n, m) = (6, 4);
        let a = rng.matrix(n, n) + DMatrix::identity(n, n) * 4.0;
        let b = rng.matrix(m, m) * 2.0;
        let c = rng.matrix(n, m);
        let x = sylvester(&a, &b, &c).unwrap();
        let eye_n = DMatrix::<f64>::identity(n, n);
        let eye_m = DMatrix::<f64>::identity(m, m);
        let k = eye_m.kronecker(&a) + b.transpose().kronecker(&eye_n);
        let vc = DMatrix::from_column_slice(n * m, 1, c.as_slice());
        let vx = k.lu().solve(&(-vc)).unwrap();
        let xk = DMatrix::from_column_slice(n, m, vx.as_slice());
        assert!(
            (&x - &xk).amax() < 1e-10 * xk.amax(),
            "{}",
            (&x - &xk).amax()
        );
        assert!(sylvester_residual(&a, &b, &c, &x) < 1e-14);
    }

    #[test]
    fn singular_equation_is_reported() {
        // A and -B share eigenvalue 1.
        let a = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 0.0, 3.0]);
        let b = DMatrix::from_row_slice(1, 1, &[-1.0]);
        assert!(sylvester(&a, &b, &DMatrix::from_element(2, 1, 1.0)).is_err());
    }

    #[test]
    fn schur_fallback_on_cyclic_permutation() {
        // nalgebra's Schur alone does not converge on the 8-cycle; the fallback must, and the
        // Lyapunov solve on P - 2I must then be accurate.
        for n in [3usize, 8, 12] {
            let p = DMatrix::from_fn(n, n, |i, j| if i == (j + 1) % n { 1.0 } else { 0.0 });
            let s = real_schur(&p).unwrap();
            assert!((&s.q * &s.t * s.q.transpose() - &p).amax() < 1e-13);
            let a = p - DMatrix::identity(n, n) * 2.0;
            let q = DMatrix::identity(n, n);
            let x = lyap(&a, &q).unwrap();
            assert!(lyap_residual(&a, &q, &x) < 1e-14);
            // eigenvalues are the n-th roots of unity
            for z in eigvals(&s.t).unwrap() {
                assert!((z.norm() - 1.0).abs() < 1e-12);
            }
        }
    }
}
