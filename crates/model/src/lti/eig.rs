//! Eigenvalues and eigenvectors of real matrices, through faer (nalgebra has no
//! non-symmetric eigenvectors and is slow on the 976-state matrix).

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

fn to_faer(a: &DMatrix<f64>) -> faer::Mat<f64> {
    faer::Mat::from_fn(a.nrows(), a.ncols(), |i, j| a[(i, j)])
}

/// All eigenvalues of `a`.
pub fn eigenvalues(a: &DMatrix<f64>) -> Result<Vec<Complex64>, String> {
    if a.nrows() == 0 {
        return Ok(vec![]);
    }
    let ev = to_faer(a)
        .eigenvalues()
        .map_err(|e| format!("eigenvalue iteration failed: {e:?}"))?;
    Ok(ev.into_iter().map(|z| Complex64::new(z.re, z.im)).collect())
}

/// Eigenvalues and right eigenvectors (columns of the returned matrix).
pub fn eigen(a: &DMatrix<f64>) -> Result<(Vec<Complex64>, DMatrix<Complex64>), String> {
    let n = a.nrows();
    let e = to_faer(a)
        .eigen()
        .map_err(|e| format!("eigen decomposition failed: {e:?}"))?;
    let s = e.S().column_vector();
    let u = e.U();
    let vals = (0..n).map(|i| Complex64::new(s[i].re, s[i].im)).collect();
    let vecs = DMatrix::from_fn(n, n, |i, j| Complex64::new(u[(i, j)].re, u[(i, j)].im));
    Ok((vals, vecs))
}

fn to_faer_c(a: &DMatrix<Complex64>) -> faer::Mat<faer::c64> {
    faer::Mat::from_fn(a.nrows(), a.ncols(), |i, j| {
        let z = a[(i, j)];
        faer::c64::new(z.re, z.im)
    })
}

/// Singular values of a complex matrix (faer: nalgebra's complex SVD takes seconds on the
/// 500-state units of an asymmetric rig).
pub fn singular_values_c(a: &DMatrix<Complex64>) -> Result<Vec<f64>, String> {
    if a.nrows() == 0 || a.ncols() == 0 {
        return Ok(vec![]);
    }
    to_faer_c(a)
        .singular_values()
        .map_err(|e| format!("singular value iteration failed: {e:?}"))
}

/// Inverse of a square complex matrix (LU with partial pivoting); `None` if it is singular
/// to working precision (a non-finite entry).
pub fn inverse_c(a: &DMatrix<Complex64>) -> Option<DMatrix<Complex64>> {
    use faer::linalg::solvers::DenseSolveCore;
    let n = a.nrows();
    let inv = to_faer_c(a).partial_piv_lu().inverse();
    let out = DMatrix::from_fn(n, n, |i, j| {
        let z = inv[(i, j)];
        Complex64::new(z.re, z.im)
    });
    out.iter()
        .all(|z| z.re.is_finite() && z.im.is_finite())
        .then_some(out)
}

/// Sorts eigenvalues by imaginary part then real part (a stable, readable order).
pub fn sort_by_frequency(ev: &mut [Complex64]) {
    ev.sort_by(|a, b| {
        a.im.partial_cmp(&b.im)
            .unwrap()
            .then(a.re.partial_cmp(&b.re).unwrap())
    });
}

/// Largest real part (the spectral abscissa) among eigenvalues not excluded by `skip`.
pub fn spectral_abscissa(ev: &[Complex64], skip: impl Fn(&Complex64) -> bool) -> f64 {
    ev.iter()
        .filter(|z| !skip(z))
        .map(|z| z.re)
        .fold(f64::NEG_INFINITY, f64::max)
}

/// Converts a real vector to complex.
pub fn complexify(v: &DVector<f64>) -> DVector<Complex64> {
    v.map(|x| Complex64::new(x, 0.0))
}
