//! Products with sparse matrices held in dense storage (the network's and the symmetry
//! basis's: a fifth and a hundredth of their entries are nonzero).
//!
//! Each entry of a product sums its terms in ascending order of the inner index, as the
//! dense product column by column (`axpy` per column) does, and rounds each term as `axpy`
//! does; the skipped terms are exact zeros. So these products give the dense products'
//! bits, in time proportional to the nonzero terms and without transposed copies.

use nalgebra::{ComplexField, DMatrix, DVector, Dyn, Matrix, RawStorage, U1};

/// The nonzeros of a matrix by column (or, [`Sparse::transposed`], by row): per line,
/// (index, value) with the index ascending.
#[derive(Clone, Debug)]
pub struct Sparse<T> {
    /// Rows (columns of a transposed one) and lines.
    len: usize,
    start: Vec<usize>,
    at: Vec<(usize, T)>,
}

/// Entries scanned at a time: their nonzero mask is one vector comparison.
const BLOCK: usize = 8;

/// Bit `k` set where entry `k` of a block (at most [`BLOCK`] entries) is nonzero.
#[inline(always)]
fn nonzero_mask<T: ComplexField<RealField = f64>>(block: &[T]) -> u32 {
    let mut mask = 0u32;
    for (k, v) in block.iter().enumerate() {
        mask |= u32::from(!v.is_zero()) << k;
    }
    mask
}

/// A column's blocks of [`BLOCK`] entries (a fixed length: the mask loop unrolls), each
/// with its first row and nonzero mask, then the rest.
fn nonzero_blocks<T: ComplexField<RealField = f64>>(
    col: &[T],
) -> impl Iterator<Item = (usize, u32, &[T])> {
    let (blocks, rest) = col.as_chunks::<BLOCK>();
    let whole = blocks
        .iter()
        .map(|b| (nonzero_mask(b.as_slice()), b.as_slice()));
    whole
        .chain(std::iter::once((nonzero_mask(rest), rest)))
        .enumerate()
        .map(|(b, (mask, block))| (b * BLOCK, mask, block))
}

/// Appends the nonzeros of a dense column to `at` as (row, value), the row ascending.
fn extend_nonzeros<T: ComplexField<RealField = f64>>(at: &mut Vec<(usize, T)>, col: &[T]) {
    for (base, mut mask, block) in nonzero_blocks(col) {
        while mask != 0 {
            let k = mask.trailing_zeros() as usize;
            at.push((base + k, block[k].clone()));
            mask &= mask - 1;
        }
    }
}

impl<T: ComplexField<RealField = f64>> Sparse<T> {
    /// The nonzeros of `m` by column, in one pass down its storage after one that counts
    /// them. A block of entries is tested at once and only its nonzeros visited: a network
    /// matrix's zeros fall in no pattern a per-entry branch could predict.
    pub fn columns<S: RawStorage<T, Dyn, Dyn, RStride = U1>>(m: &Matrix<T, Dyn, Dyn, S>) -> Self {
        let (rows, cols) = m.shape();
        let mut start = Vec::with_capacity(cols + 1);
        // Sized up front: grown by doubling, a network matrix's list (3 MB) is copied on
        // the way, with page faults at every new size. Both passes read each column as a
        // slice of fixed blocks: through nalgebra's strided iterator and indexing they took
        // 31 instructions per entry (30 M for the network's state matrix).
        let count = (0..cols)
            .map(|j| {
                let col = m.column(j);
                let ones = nonzero_blocks(col.as_slice()).map(|(_, mask, _)| mask.count_ones());
                ones.sum::<u32>() as usize
            })
            .sum();
        let mut at = Vec::with_capacity(count);
        start.push(0);
        for j in 0..cols {
            extend_nonzeros(&mut at, m.column(j).as_slice());
            start.push(at.len());
        }
        debug_assert_eq!(at.len(), count);
        Sparse {
            len: rows,
            start,
            at,
        }
    }

    /// A matrix of `len` rows from its columns' (row, value) lists, each ascending in the
    /// row; exact zeros are dropped, as [`Sparse::columns`] drops them.
    pub fn from_columns(len: usize, columns: impl IntoIterator<Item = Vec<(usize, T)>>) -> Self {
        let mut start = vec![0];
        let mut at = Vec::new();
        for col in columns {
            let mut next = 0;
            for (i, v) in col {
                assert!(
                    next <= i && i < len,
                    "row {i}: not ascending or beyond {len}"
                );
                next = i + 1;
                if !v.is_zero() {
                    at.push((i, v));
                }
            }
            start.push(at.len());
        }
        Sparse { len, start, at }
    }

    /// Rows (of the matrix by columns).
    pub fn nrows(&self) -> usize {
        self.len
    }

    /// Columns (of the matrix by columns).
    pub fn ncols(&self) -> usize {
        self.lines()
    }

    /// The nonzeros of column `j`: (row, value), the row ascending.
    pub fn column(&self, j: usize) -> &[(usize, T)] {
        self.line(j)
    }

    /// The largest modulus of an entry (0 for a zero matrix).
    pub fn amax(&self) -> f64 {
        self.at.iter().fold(0.0, |m, (_, v)| m.max(v.clone().abs()))
    }

    /// The dense matrix.
    pub fn to_dense(&self) -> DMatrix<T> {
        let mut m = DMatrix::zeros(self.len, self.lines());
        for j in 0..self.lines() {
            for (i, v) in self.line(j) {
                m[(*i, j)] = v.clone();
            }
        }
        m
    }

    /// The same nonzeros by row: the transpose's columns.
    pub fn transposed(&self) -> Self {
        let rows = self.len;
        let mut start = vec![0; rows + 1];
        for &(i, _) in &self.at {
            start[i + 1] += 1;
        }
        for l in 0..rows {
            start[l + 1] += start[l];
        }
        let mut next = start[..rows].to_vec();
        let mut at = vec![(0, T::zero()); self.at.len()];
        for j in 0..self.lines() {
            for (i, v) in self.line(j) {
                at[next[*i]] = (j, v.clone());
                next[*i] += 1;
            }
        }
        Sparse {
            len: self.lines(),
            start,
            at,
        }
    }

    fn lines(&self) -> usize {
        self.start.len() - 1
    }

    fn line(&self, l: usize) -> &[(usize, T)] {
        &self.at[self.start[l]..self.start[l + 1]]
    }
}

/// The nonzero entries of `x` (counted without a branch per entry).
fn nonzeros<T: ComplexField<RealField = f64>>(x: &DMatrix<T>) -> usize {
    x.as_slice().iter().map(|v| usize::from(!v.is_zero())).sum()
}

/// `o += v x` as `axpy` adds a scaled column (the same rounding).
#[inline(always)]
fn add_scaled<T: ComplexField<RealField = f64>>(o: &mut T, v: f64, x: &T) {
    *o = T::from_real(v) * x.clone() + o.clone();
}

/// `x * s` for a real sparse `s` (by its columns); `x` real or complex, dense or sparse.
pub fn right_product<T: ComplexField<RealField = f64>>(
    x: &DMatrix<T>,
    s: &Sparse<f64>,
) -> DMatrix<T> {
    assert_eq!(x.ncols(), s.len, "x * s: dimension mismatch");
    let mut out = DMatrix::zeros(x.nrows(), s.lines());
    // A sparse x by its nonzeros, a dense one (eigenvectors) by whole columns.
    let xs = (3 * nonzeros(x) < x.len()).then(|| Sparse::columns(x));
    for j in 0..s.lines() {
        let mut oc = out.column_mut(j);
        for &(r, v) in s.line(j) {
            match &xs {
                Some(xs) => {
                    for (i, xv) in xs.line(r) {
                        add_scaled(&mut oc[*i], v, xv);
                    }
                }
                None => oc.axpy(T::from_real(v), &x.column(r), T::one()),
            }
        }
    }
    out
}

/// `s * x` for a real sparse `s` (by its columns).
pub fn left_product<T: ComplexField<RealField = f64>>(
    s: &Sparse<f64>,
    x: &DMatrix<T>,
) -> DMatrix<T> {
    assert_eq!(s.lines(), x.nrows(), "s * x: dimension mismatch");
    if 3 * nonzeros(x) >= x.len() {
        // A dense x (eigenvectors): as (x^T s^T)^T, whose terms are whole contiguous
        // columns of x^T (vectorised), in the same order.
        return right_product(&x.transpose(), &s.transposed()).transpose();
    }
    let mut out = DMatrix::zeros(s.len, x.ncols());
    for j in 0..x.ncols() {
        left_column(s, x.column(j).iter(), out.column_mut(j).as_mut_slice());
    }
    out
}

/// `out = s x` for one column `x` (`out` zero on entry).
fn left_column<'a, T: ComplexField<RealField = f64>>(
    s: &Sparse<f64>,
    x: impl Iterator<Item = &'a T>,
    out: &mut [T],
) {
    for (r, xv) in x.enumerate() {
        if !xv.is_zero() {
            for &(i, v) in s.line(r) {
                add_scaled(&mut out[i], v, xv);
            }
        }
    }
}

impl Sparse<f64> {
    /// `s x` (the terms of each entry in ascending column order, as the dense product).
    pub fn mul_vector(&self, x: &DVector<f64>) -> DVector<f64> {
        assert_eq!(self.lines(), x.len(), "s * x: dimension mismatch");
        let mut out = DVector::zeros(self.len);
        left_column(self, x.iter(), out.as_mut_slice());
        out
    }

    /// `s^T x` (the terms of each entry in ascending row order).
    pub fn tr_mul_vector(&self, x: &DVector<f64>) -> DVector<f64> {
        assert_eq!(self.len, x.len(), "s^T * x: dimension mismatch");
        DVector::from_iterator(
            self.lines(),
            (0..self.lines()).map(|j| self.line(j).iter().map(|&(i, v)| v * x[i]).sum()),
        )
    }
}

/// `a += s x` for a real sparse `s` and a sparse `x`, column by column through one column of
/// scratch: the bits of `a + sparse_left(s, x)` (each entry of `s x` summed before it is
/// added, and the sum commutes) without the second `n x n` matrix.
pub fn add_left_product(a: &mut DMatrix<f64>, s: &Sparse<f64>, x: &DMatrix<f64>) {
    assert_eq!(s.lines(), x.nrows(), "s * x: dimension mismatch");
    assert_eq!(
        (a.nrows(), a.ncols()),
        (s.len, x.ncols()),
        "a + s x: dimension mismatch"
    );
    if 3 * nonzeros(x) >= x.len() {
        *a += left_product(s, x);
        return;
    }
    let mut col = vec![0.0; s.len];
    for j in 0..x.ncols() {
        left_column(s, x.column(j).iter(), &mut col);
        // As slices: nalgebra's strided iterator took 18 instructions per entry here.
        for (o, c) in a
            .column_mut(j)
            .as_mut_slice()
            .iter_mut()
            .zip(col.iter_mut())
        {
            *o += *c;
            *c = 0.0;
        }
    }
}

/// `x * s` for a real sparse `s` in dense storage.
pub fn sparse_right<T, S>(x: &DMatrix<T>, s: &Matrix<f64, Dyn, Dyn, S>) -> DMatrix<T>
where
    T: ComplexField<RealField = f64>,
    S: RawStorage<f64, Dyn, Dyn, RStride = U1>,
{
    right_product(x, &Sparse::columns(s))
}

/// `s * x` for a real sparse `s` in dense storage.
pub fn sparse_left<T, S>(s: &Matrix<f64, Dyn, Dyn, S>, x: &DMatrix<T>) -> DMatrix<T>
where
    T: ComplexField<RealField = f64>,
    S: RawStorage<f64, Dyn, Dyn, RStride = U1>,
{
    left_product(&Sparse::columns(s), x)
}

/// `t^T a t` for a real sparse `a` and `t` (`t` by its columns and rows), a column at a time
/// (`a t` is dense: it is never stored whole), by its nonzeros (the symmetry basis makes
/// it block-diagonal: a dense copy would be 7.6 MB of mostly zeros for the network). The
/// same bits as `sparse_left(t^T, sparse_right(a, t))`.
pub fn congruence(a: &DMatrix<f64>, t: &Sparse<f64>, t_rows: &Sparse<f64>) -> Sparse<f64> {
    assert_eq!(a.ncols(), t.len, "a * t: dimension mismatch");
    assert_eq!(a.nrows(), t.len, "t^T * a: dimension mismatch");
    let a_cols = Sparse::columns(a);
    let mut start = vec![0];
    // The transform keeps the nonzeros about as many as `a`'s (not more: it block-diagonalises).
    let mut nonzeros = Vec::with_capacity(a_cols.at.len());
    let mut at_j = vec![0.0; a.nrows()];
    let mut out_j = vec![0.0; t.lines()];
    for j in 0..t.lines() {
        at_j.fill(0.0);
        out_j.fill(0.0);
        for &(r, v) in t.line(j) {
            for (i, x) in a_cols.line(r) {
                add_scaled(&mut at_j[*i], v, x);
            }
        }
        left_column(t_rows, at_j.iter(), &mut out_j);
        extend_nonzeros(&mut nonzeros, &out_j);
        start.push(nonzeros.len());
    }
    Sparse {
        len: t.lines(),
        start,
        at: nonzeros,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_complex::Complex64;

    /// A matrix with about a third of its entries nonzero, deterministic.
    fn sparse_matrix(r: usize, c: usize, seed: u64) -> DMatrix<f64> {
        with_density(r, c, seed, 0.35)
    }

    fn with_density(r: usize, c: usize, seed: u64, density: f64) -> DMatrix<f64> {
        let mut s = seed;
        DMatrix::from_fn(r, c, |_, _| {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let u = (s >> 11) as f64 / (1u64 << 53) as f64;
            if u < density {
                2.0 * u / density - 0.9
            } else {
                0.0
            }
        })
    }

    /// The dense products by columns, `axpy` per term: the order the sparse ones keep.
    fn dense_right<T: ComplexField<RealField = f64>>(
        x: &DMatrix<T>,
        s: &DMatrix<f64>,
    ) -> DMatrix<T> {
        let mut out = DMatrix::zeros(x.nrows(), s.ncols());
        for j in 0..s.ncols() {
            for r in 0..s.nrows() {
                out.column_mut(j)
                    .axpy(T::from_real(s[(r, j)]), &x.column(r), T::one());
            }
        }
        out
    }

    #[test]
    fn products_have_the_dense_products_bits() {
        let s = sparse_matrix(37, 29, 1);
        let x = sparse_matrix(23, 37, 2);
        let dense_x = x.map(|v| v + 0.5);
        let y = sparse_matrix(29, 41, 3);
        assert_eq!(sparse_right(&x, &s), dense_right(&x, &s));
        assert_eq!(sparse_right(&dense_x, &s), dense_right(&dense_x, &s));
        // s * y as (y^T s^T)^T, the dense order.
        let sy = dense_right(&y.transpose(), &s.transpose()).transpose();
        assert_eq!(sparse_left(&s, &y), sy);
        // A sparse y takes the other path (its nonzeros scattered column by column).
        let y = with_density(29, 41, 8, 0.1);
        let sy = dense_right(&y.transpose(), &s.transpose()).transpose();
        assert_eq!(sparse_left(&s, &y), sy);
        let c = sparse_matrix(23, 37, 4).map(|v| Complex64::new(v, 0.5 * v));
        assert_eq!(sparse_right(&c, &s), dense_right(&c, &s));
        let t = sparse_matrix(37, 37, 5);
        let a = sparse_matrix(37, 37, 6);
        let ts = Sparse::columns(&t);
        let reference = dense_right(&dense_right(&a, &t).transpose(), &t).transpose();
        assert_eq!(congruence(&a, &ts, &ts.transposed()).to_dense(), reference);
    }

    #[test]
    fn a_matrix_by_its_columns_multiplies_as_the_dense_one() {
        let m = with_density(19, 11, 9, 0.2);
        let lists: Vec<Vec<(usize, f64)>> = (0..11)
            .map(|j| (0..19).map(|i| (i, m[(i, j)])).collect())
            .collect();
        let s = Sparse::from_columns(19, lists);
        assert_eq!(s.at, Sparse::columns(&m).at, "zeros dropped, order kept");
        assert_eq!(s.to_dense(), m);
        assert_eq!((s.nrows(), s.ncols()), (19, 11));
        assert_eq!(s.amax(), m.amax());
        let x = DVector::from_fn(11, |i, _| 0.3 + i as f64 * 0.7);
        let y = DVector::from_fn(19, |i, _| 1.1 - i as f64 * 0.3);
        let xt = DMatrix::from_row_slice(1, 11, x.as_slice());
        let sx = dense_right(&xt, &m.transpose());
        assert_eq!(s.mul_vector(&x).as_slice(), sx.as_slice());
        let tr = DVector::from_fn(11, |j, _| {
            (0..19).fold(-0.0, |acc, i| acc + m[(i, j)] * y[i])
        });
        assert_eq!(s.tr_mul_vector(&y), tr);
        // A sparse and a dense right factor: the bits of the sum with the separate product.
        let a = sparse_matrix(19, 23, 10);
        for x in [
            with_density(11, 23, 11, 0.1),
            sparse_matrix(11, 23, 12).map(|v| v + 0.5),
        ] {
            let mut sum = a.clone();
            add_left_product(&mut sum, &s, &x);
            assert_eq!(sum, &a + sparse_left(&m, &x));
        }
    }

    #[test]
    fn columns_lists_every_nonzero_whatever_the_rows_and_the_column_stride() {
        // Row counts below, at and around the scan's block of 8 (the tail after the whole
        // blocks), a column of zeros, a negative zero, and a view into a taller matrix (its
        // columns a stride apart): against an entry-by-entry scan.
        for (rows, seed) in [(1, 11), (7, 12), (8, 13), (9, 14), (17, 15), (24, 16)] {
            let mut m = with_density(rows, 5, seed, 0.4);
            m.column_mut(2).fill(0.0);
            m[(rows - 1, 4)] = -0.0;
            let tall = DMatrix::from_fn(rows + 6, 5, |i, j| {
                if (3..3 + rows).contains(&i) {
                    m[(i - 3, j)]
                } else {
                    1.0
                }
            });
            let view = tall.view((3, 0), (rows, 5));
            let scan: Vec<(usize, f64)> = (0..5)
                .flat_map(|j| (0..rows).map(move |i| (i, j)))
                .filter(|&(i, j)| m[(i, j)] != 0.0)
                .map(|(i, j)| (i, m[(i, j)]))
                .collect();
            for s in [Sparse::columns(&m), Sparse::columns(&view)] {
                assert_eq!(s.at, scan, "{rows} rows");
                assert_eq!(s.line(2), &[], "{rows} rows: the zero column");
                assert_eq!(s.to_dense(), m);
            }
        }
    }

    #[test]
    #[should_panic(expected = "not ascending")]
    fn a_column_list_out_of_order_is_refused() {
        Sparse::from_columns(3, [vec![(2, 1.0), (1, 1.0)]]);
    }

    #[test]
    fn transposed_lists_the_rows() {
        let s = sparse_matrix(13, 7, 7);
        let sc = Sparse::columns(&s);
        let sr = sc.transposed();
        assert_eq!(sc.at.len(), s.iter().filter(|v| **v != 0.0).count());
        for i in 0..13 {
            let row: Vec<(usize, f64)> = (0..7)
                .filter(|&j| s[(i, j)] != 0.0)
                .map(|j| (j, s[(i, j)]))
                .collect();
            assert_eq!(sr.line(i), &row[..]);
        }
    }
}
