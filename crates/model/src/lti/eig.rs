//! Eigenvalues and eigenvectors of real matrices, through faer (nalgebra has no
//! non-symmetric eigenvectors and is slow on the 976-state matrix), bounded in time.
//!
//! Every matrix is first **balanced**: an exact power-of-two diagonal similarity (LAPACK's
//! `gebal` scaling) evens out row and column norms. The rig's matrices mix entries over 30
//! orders of magnitude; unbalanced, faer's QR did not finish on a 932-state unit with its
//! speaker states (balanced: 0.4 s).
//!
//! **Eigenvalues alone** come from the irreducible diagonal blocks of the matrix's
//! block-triangular form (strongly connected components of its sparsity graph: identical
//! decoupled subsystems, such as the six speakers, are solved apart), each through faer's
//! small-bulge double-shift QR (`lahqr`, LAPACK's cap of `30 max(10, n)` iterations). That
//! path has no aggressive early deflation, whose eigenvalue sorting in faer 0.24 does not end
//! when a 2x2 block fails to swap (`real_schur::aggressive_early_deflation`: the sorting
//! window is not shrunk past the failed pair), so its cost is bounded.
//!
//! **Eigenvectors** of matrices up to [`MULTISHIFT_MIN`] take the same bounded path; larger
//! ones (the coupled unit of an asymmetric rig, 890 states) faer's multishift QR, 2.3x faster
//! (0.8 s against 1.8 s), on the balanced matrix; an error there falls back to the bounded
//! path. From order 590 to 999 it takes fewer shifts and a smaller deflation window than
//! faer's defaults (32 and 48, against 64 and 96).

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::evd::{self, ComputeEigenvectors, EvdParams};
use faer::{Auto, Mat, Par, Spec};
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

/// Order from which eigenvectors use faer's multishift QR.
pub const MULTISHIFT_MIN: usize = 300;

/// Orders for which the multishift QR takes [`SHIFTS`] shifts and a deflation window of
/// [`WINDOW`], where faer (with LAPACK's `iparmq`) takes 64 and 96 from order 590.
const FEW_SHIFTS: std::ops::Range<usize> = 590..1000;
/// LAPACK's shift count below order 590, and its window rule for large orders (`3 NS / 2`).
/// The 890-state unit of a general asymmetric rig: its whole plant builds about 10 % faster
/// (median 526 -> 467 ms, 8 interleaved runs, Zen 5), its decomposition in 9 % fewer
/// instructions (callgrind, AVX2: 7.97 G -> 7.26-7.40 G for 16 to 32 shifts).
const SHIFTS: usize = 32;
const WINDOW: usize = 48;

extern "C" fn shift_count(dim: usize, active: usize) -> usize {
    if FEW_SHIFTS.contains(&dim) {
        SHIFTS
    } else {
        (<evd::schur::SchurParams as Auto<f64>>::auto().recommended_shift_count)(dim, active)
    }
}

extern "C" fn deflation_window(dim: usize, active: usize) -> usize {
    if FEW_SHIFTS.contains(&dim) {
        WINDOW
    } else {
        (<evd::schur::SchurParams as Auto<f64>>::auto().recommended_deflation_window)(dim, active)
    }
}

/// Most balancing sweeps (LAPACK's loop ends on its own; this is a guard).
const MAX_BALANCE_SWEEPS: usize = 100;

/// The QR variant of faer's real Schur decomposition.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Qr {
    /// Small-bulge double-shift QR only (bounded iterations, no early deflation).
    SmallBulge,
    /// faer's default: multishift QR with aggressive early deflation above 75.
    Multishift,
}

fn to_faer(a: &DMatrix<f64>) -> Mat<f64> {
    Mat::from_fn(a.nrows(), a.ncols(), |i, j| a[(i, j)])
}

/// `B = D^-1 A D` with `D = diag(d)`, powers of two (exact), and `d`.
pub fn balance(a: &DMatrix<f64>) -> (DMatrix<f64>, Vec<f64>) {
    let n = a.nrows();
    let mut b = a.clone();
    let mut d = vec![1.0; n];
    for _ in 0..MAX_BALANCE_SWEEPS {
        let mut done = true;
        for i in 0..n {
            let (mut c, mut r) = (0.0, 0.0);
            for j in 0..n {
                if j != i {
                    c += b[(j, i)].abs();
                    r += b[(i, j)].abs();
                }
            }
            if c == 0.0 || r == 0.0 || !(c + r).is_finite() {
                continue;
            }
            let (mut cs, mut rs, mut f) = (c, r, 1.0);
            while cs < rs / 2.0 {
                cs *= 2.0;
                rs /= 2.0;
                f *= 2.0;
            }
            while cs >= rs * 2.0 {
                cs /= 2.0;
                rs *= 2.0;
                f /= 2.0;
            }
            if cs + rs < 0.95 * (c + r) {
                done = false;
                d[i] *= f;
                for j in 0..n {
                    b[(i, j)] /= f;
                    b[(j, i)] *= f;
                }
            }
        }
        if done {
            break;
        }
    }
    (b, d)
}

/// The strongly connected components of the sparsity graph of `a` (edge `i -> j` where
/// `a[(i, j)] != 0`): the irreducible diagonal blocks of its block-triangular form.
pub fn irreducible_blocks(a: &DMatrix<f64>) -> Vec<Vec<usize>> {
    let n = a.nrows();
    let adj: Vec<Vec<usize>> = (0..n)
        .map(|i| (0..n).filter(|&j| j != i && a[(i, j)] != 0.0).collect())
        .collect();
    // Tarjan's algorithm, iterative (no recursion depth limit).
    let mut index = vec![usize::MAX; n];
    let mut low = vec![0usize; n];
    let mut on_stack = vec![false; n];
    let mut stack = Vec::new();
    let mut comps = Vec::new();
    let mut next = 0;
    for root in 0..n {
        if index[root] != usize::MAX {
            continue;
        }
        let mut work: Vec<(usize, usize)> = vec![(root, 0)];
        index[root] = next;
        low[root] = next;
        next += 1;
        stack.push(root);
        on_stack[root] = true;
        while let Some(&mut (v, ref mut k)) = work.last_mut() {
            if *k < adj[v].len() {
                let w = adj[v][*k];
                *k += 1;
                if index[w] == usize::MAX {
                    index[w] = next;
                    low[w] = next;
                    next += 1;
                    stack.push(w);
                    on_stack[w] = true;
                    work.push((w, 0));
                } else if on_stack[w] {
                    low[v] = low[v].min(index[w]);
                }
            } else {
                work.pop();
                if let Some(&(u, _)) = work.last() {
                    low[u] = low[u].min(low[v]);
                }
                if low[v] == index[v] {
                    let mut c = Vec::new();
                    while let Some(w) = stack.pop() {
                        on_stack[w] = false;
                        c.push(w);
                        if w == v {
                            break;
                        }
                    }
                    c.sort_unstable();
                    comps.push(c);
                }
            }
        }
    }
    comps
}

/// faer's real eigendecomposition: eigenvalues, and with `vectors` the right eigenvectors
/// in LAPACK's packed real form: a real eigenvalue's vector is its column; for a conjugate
/// pair `lambda_j, lambda_j+1 = conj(lambda_j)` columns `j`, `j + 1` hold the real and the
/// imaginary part of `lambda_j`'s vector.
fn real_evd(
    a: &DMatrix<f64>,
    qr: Qr,
    vectors: bool,
) -> Result<(Vec<Complex64>, Option<DMatrix<f64>>), String> {
    let n = a.nrows();
    if n == 0 {
        return Ok((vec![], vectors.then(|| DMatrix::zeros(0, 0))));
    }
    let mut params: EvdParams = <EvdParams as Auto<f64>>::auto();
    match qr {
        Qr::SmallBulge => params.schur.blocking_threshold = usize::MAX,
        Qr::Multishift => {
            params.schur.recommended_shift_count = shift_count;
            params.schur.recommended_deflation_window = deflation_window;
        }
    }
    let spec: Spec<EvdParams, f64> = Spec::new(params);
    let want = if vectors {
        ComputeEigenvectors::Yes
    } else {
        ComputeEigenvectors::No
    };
    let mut buf = MemBuffer::new(evd::evd_scratch::<f64>(
        n,
        ComputeEigenvectors::No,
        want,
        Par::Seq,
        spec,
    ));
    let mut s_re = faer::diag::Diag::<f64>::zeros(n);
    let mut s_im = faer::diag::Diag::<f64>::zeros(n);
    let m = if vectors { n } else { 0 };
    let mut u = Mat::<f64>::zeros(m, m);
    evd::evd_real(
        to_faer(a).as_ref(),
        s_re.as_mut(),
        s_im.as_mut(),
        None,
        vectors.then(|| u.as_mut()),
        Par::Seq,
        MemStack::new(&mut buf),
        spec,
    )
    .map_err(|e| format!("eigenvalue iteration failed: {e:?}"))?;
    let (re, im) = (s_re.column_vector(), s_im.column_vector());
    let vals: Vec<Complex64> = (0..n).map(|i| Complex64::new(re[i], im[i])).collect();
    Ok((
        vals,
        vectors.then(|| DMatrix::from_fn(n, n, |i, j| u[(i, j)])),
    ))
}

/// The pairs of a packed eigenvector matrix: `(j, Some(j + 1))` for a conjugate pair,
/// `(j, None)` for a real eigenvalue.
pub fn packed_columns(vals: &[Complex64]) -> Vec<(usize, Option<usize>)> {
    let mut out = Vec::with_capacity(vals.len());
    let mut j = 0;
    while j < vals.len() {
        if vals[j].im != 0.0 && j + 1 < vals.len() {
            out.push((j, Some(j + 1)));
            j += 2;
        } else {
            out.push((j, None));
            j += 1;
        }
    }
    out
}

/// Eigenvalues and right eigenvectors in the packed real form of [`packed_columns`]
/// (`A U = U Lambda_R` with 2x2 blocks `[a b; -b a]` for `a + i b`), balancing undone.
pub fn eigen_packed(a: &DMatrix<f64>) -> Result<(Vec<Complex64>, DMatrix<f64>), String> {
    if let Some(bad) = a.iter().find(|x| !x.is_finite()) {
        return Err(format!("matrix has a non-finite entry ({bad})"));
    }
    let (b, d) = balance(a);
    let (vals, u) = if a.nrows() >= MULTISHIFT_MIN {
        real_evd(&b, Qr::Multishift, true).or_else(|_| real_evd(&b, Qr::SmallBulge, true))?
    } else {
        real_evd(&b, Qr::SmallBulge, true)?
    };
    let mut u = u.expect("eigenvectors requested");
    for (i, &di) in d.iter().enumerate() {
        u.row_mut(i).scale_mut(di);
    }
    Ok((vals, u))
}

/// The signs `s` (each +1 or -1) with `b = S a S`, `S = diag(s)`, entry by entry within
/// `tol` times the largest entry of `a`, if there are any. Such a pair shares its eigenvalues,
/// and `S u` are `b`'s eigenvectors when `u` are `a`'s: the rig's cos and sin patterns of one
/// order differ only so (their basis vectors' signs), up to rounding.
pub fn sign_similarity(a: &DMatrix<f64>, b: &DMatrix<f64>, tol: f64) -> Option<Vec<f64>> {
    let n = a.nrows();
    if a.shape() != b.shape() || a.ncols() != n {
        return None;
    }
    let eps = tol * a.amax();
    // Each coupling a_ij fixes s_j from s_i; states no coupling reaches keep +1.
    let mut s = vec![0.0; n];
    let mut queue = Vec::new();
    for start in 0..n {
        if s[start] != 0.0 {
            continue;
        }
        s[start] = 1.0;
        queue.push(start);
        while let Some(i) = queue.pop() {
            for j in 0..n {
                if s[j] != 0.0 {
                    continue;
                }
                // The larger of the two couplings between i and j (either direction).
                let (x, y) = if a[(i, j)].abs() >= a[(j, i)].abs() {
                    (a[(i, j)], b[(i, j)])
                } else {
                    (a[(j, i)], b[(j, i)])
                };
                if x.abs() > eps {
                    s[j] = s[i] * (x * y).signum();
                    queue.push(j);
                }
            }
        }
    }
    let fits = (0..n).all(|j| (0..n).all(|i| (b[(i, j)] - s[i] * s[j] * a[(i, j)]).abs() <= eps));
    fits.then_some(s)
}

/// All eigenvalues of `a` (bounded: see the module documentation).
pub fn eigenvalues(a: &DMatrix<f64>) -> Result<Vec<Complex64>, String> {
    if let Some(bad) = a.iter().find(|x| !x.is_finite()) {
        return Err(format!("matrix has a non-finite entry ({bad})"));
    }
    let mut out = Vec::with_capacity(a.nrows());
    for blk in irreducible_blocks(a) {
        if blk.len() == 1 {
            out.push(Complex64::new(a[(blk[0], blk[0])], 0.0));
            continue;
        }
        let (b, _) = balance(&a.select_rows(&blk).select_columns(&blk));
        out.extend(real_evd(&b, Qr::SmallBulge, false)?.0);
    }
    Ok(out)
}

/// Eigenvalues and right eigenvectors (columns of the returned matrix, unit 2-norm).
pub fn eigen(a: &DMatrix<f64>) -> Result<(Vec<Complex64>, DMatrix<Complex64>), String> {
    let (vals, u) = eigen_packed(a)?;
    let n = vals.len();
    let mut v = DMatrix::zeros(n, n);
    for (j, pair) in packed_columns(&vals) {
        match pair {
            None => {
                for i in 0..n {
                    v[(i, j)] = Complex64::new(u[(i, j)], 0.0);
                }
            }
            Some(k) => {
                for i in 0..n {
                    let z = Complex64::new(u[(i, j)], u[(i, k)]);
                    v[(i, j)] = z;
                    v[(i, k)] = z.conj();
                }
            }
        }
    }
    for mut c in v.column_iter_mut() {
        let nrm = c.norm();
        if nrm > 0.0 {
            c.unscale_mut(nrm);
        }
    }
    Ok((vals, v))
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

/// Inverse of a square real matrix (LU with partial pivoting); `None` if it is singular to
/// working precision (a non-finite entry).
pub fn inverse(a: &DMatrix<f64>) -> Option<DMatrix<f64>> {
    use faer::linalg::solvers::DenseSolveCore;
    let n = a.nrows();
    let inv = to_faer(a).partial_piv_lu().inverse();
    let out = DMatrix::from_fn(n, n, |i, j| inv[(i, j)]);
    out.iter().all(|x| x.is_finite()).then_some(out)
}

/// The 1-norm condition number `|V|_1 |V^-1|_1` (within a factor n of the 2-norm one, at
/// the cost of two column sums instead of an SVD).
pub fn condition_1(v: &DMatrix<f64>, vinv: &DMatrix<f64>) -> f64 {
    let norm1 = |m: &DMatrix<f64>| {
        m.column_iter()
            .map(|c| c.iter().map(|x| x.abs()).sum::<f64>())
            .fold(0.0, f64::max)
    };
    norm1(v) * norm1(vinv)
}

/// Sorts eigenvalues by imaginary part then real part (a stable, readable order).
pub fn sort_by_frequency(ev: &mut [Complex64]) {
    ev.sort_by(|a, b| a.im.total_cmp(&b.im).then(a.re.total_cmp(&b.re)));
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sign_similarity_finds_the_signs_of_s_a_s_and_nothing_else() {
        // Two coupled blocks (the second reached only through column entries of the first
        // row's couplings) and an uncoupled state, entries from a fixed recurrence.
        let n = 9;
        let mut x = 0.3f64;
        let mut next = || {
            x = (x * 3.7 + 0.11).fract();
            x - 0.5
        };
        let mut a = DMatrix::zeros(n, n);
        for i in 0..n - 1 {
            for j in 0..n - 1 {
                if (i < 4) == (j < 4) && (i + 2 * j) % 3 != 1 {
                    a[(i, j)] = next();
                }
            }
        }
        a[(n - 1, n - 1)] = -2.0;
        let signs = [1.0, -1.0, -1.0, 1.0, -1.0, 1.0, -1.0, -1.0, 1.0];
        let s = DMatrix::from_diagonal(&DVector::from_row_slice(&signs));
        let b = &s * &a * &s;
        let found = sign_similarity(&a, &b, 1e-13).expect("b = S a S");
        let sf = DMatrix::from_diagonal(&DVector::from_vec(found));
        assert_eq!(&sf * &a * &sf, b, "the signs found reproduce b exactly");
        // A matrix of the same magnitudes that no sign similarity reaches: one entry's sign
        // flipped on one side only (b_01 negated, b_10 kept).
        let (i, j) = (0..n)
            .flat_map(|i| (0..n).map(move |j| (i, j)))
            .find(|&(i, j)| i != j && a[(i, j)] != 0.0 && a[(j, i)] != 0.0)
            .expect("a pair coupled both ways");
        let mut c = b.clone();
        c[(i, j)] = -c[(i, j)];
        assert!(sign_similarity(&a, &c, 1e-13).is_none());
        // One entry off by more than the tolerance.
        let mut d = b.clone();
        d[(2, 2)] += 1e-9;
        assert!(sign_similarity(&a, &d, 1e-13).is_none());
        assert!(sign_similarity(&a, &d, 1e-6).is_some());
        // Other shapes.
        assert!(sign_similarity(&a, &DMatrix::zeros(n - 1, n - 1), 1e-13).is_none());
    }

    #[test]
    fn balancing_is_an_exact_similarity() {
        let a = DMatrix::from_row_slice(3, 3, &[1.0, 1e6, 0.0, 1e-6, 2.0, 3e5, 0.0, 1e-5, 3.0]);
        let (b, d) = balance(&a);
        for i in 0..3 {
            assert!(d[i].log2().fract() == 0.0, "power of two: {}", d[i]);
            for j in 0..3 {
                assert_eq!(b[(i, j)], a[(i, j)] * d[j] / d[i], "exact entry ({i}, {j})");
            }
        }
        assert!(b.norm() < 1e-3 * a.norm(), "{} vs {}", b.norm(), a.norm());
    }

    #[test]
    fn blocks_of_a_block_triangular_matrix() {
        // 0 <-> 1 form a cycle, 2 feeds 0, 3 is alone.
        let mut a = DMatrix::zeros(4, 4);
        a[(0, 1)] = 1.0;
        a[(1, 0)] = -1.0;
        a[(0, 2)] = 5.0;
        a[(2, 2)] = -3.0;
        a[(3, 3)] = 7.0;
        let mut b = irreducible_blocks(&a);
        b.sort();
        assert_eq!(b, vec![vec![0, 1], vec![2], vec![3]]);
        let mut ev = eigenvalues(&a).unwrap();
        sort_by_frequency(&mut ev);
        let want = [(0.0, -1.0), (-3.0, 0.0), (7.0, 0.0), (0.0, 1.0)];
        for (z, (re, im)) in ev.iter().zip(want) {
            assert!(
                (z.re - re).abs() < 1e-14 && (z.im - im).abs() < 1e-14,
                "{ev:?}"
            );
        }
    }

    /// Eigenvectors of a badly scaled matrix satisfy `A v = lambda v` with a small residual
    /// relative to |A| (both QR paths).
    #[test]
    fn eigenvectors_of_a_badly_scaled_matrix() {
        for n in [40, MULTISHIFT_MIN + 10] {
            let a = DMatrix::from_fn(n, n, |i, j| {
                let x = ((i * 7 + j * 13) % 17) as f64 - 8.0;
                x * 10f64.powi((i as i32 % 9) - (j as i32 % 9))
            });
            let (vals, v) = eigen(&a).unwrap();
            let ac = a.map(|x| Complex64::new(x, 0.0));
            let (b, _) = balance(&a);
            for (j, &l) in vals.iter().enumerate() {
                let r = &ac * v.column(j) - v.column(j) * l;
                // relative to the balanced norm (the similarity is exact, D cancels)
                assert!(r.norm() < 1e-10 * b.norm(), "n = {n}, {j}: {}", r.norm());
            }
            let ev = eigenvalues(&a).unwrap();
            assert_eq!(ev.len(), n);
        }
    }
}
