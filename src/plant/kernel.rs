//! The inner loop of the fast plant: one exact step of a block of decoupled modes and the
//! block's outputs, in one pass over the modes.
//!
//! Per mode `j` (complex, stored as re/im; real modes have `mu_im = g_im = 0`):
//! `q_j = mu_j q0_j + sum_i g_ij u_i` and, per output row `o`,
//! `y_o = sum_j c_re_oj Re q_j + c_imn_oj Im q_j`.
//!
//! The output sums run in [`LANES`] interleaved accumulators (mode `j` in lane `j % LANES`,
//! the remainder in a tail), so the loop vectorises and its summation order, and with it
//! every bit of the result, is fixed: [`output_sum`] computes exactly what the fused step
//! computes, so outputs recomputed after a restore equal those of an uninterrupted run.
//! The chunks run as `wide` SIMD vectors: element-wise IEEE operations, so every lane gives
//! the bits of the scalar expression whatever the vector width of the machine.

use wide::f64x4;

/// Interleaved accumulators of the output sums.
pub const LANES: usize = 4;

/// Most inputs and outputs per block with a specialised loop (the rig's units have up to 3
/// and 2); larger blocks take the generic loop, which computes the same sums.
const MAX_FIXED_IN: usize = 3;
const MAX_FIXED_OUT: usize = 2;

/// One output row in modal coordinates.
#[derive(Clone, Copy)]
pub struct Row<'a> {
    pub re: &'a [f64],
    pub imn: &'a [f64],
}

/// One input column in modal coordinates, with the input's value.
#[derive(Clone, Copy)]
struct Input<'a> {
    re: &'a [f64],
    im: &'a [f64],
    u: f64,
}

/// A block of `m` modes: its discretisation, its input columns and output rows.
pub struct Block<'a> {
    pub mu_re: &'a [f64],
    pub mu_im: &'a [f64],
    /// Per input `i`: the modal input vector (`g_re[i]`, `g_im[i]`).
    pub g_re: &'a [Vec<f64>],
    pub g_im: &'a [Vec<f64>],
    /// Per output row `o`: `c_re[o]`, `c_imn[o]`.
    pub c_re: &'a [Vec<f64>],
    pub c_imn: &'a [Vec<f64>],
}

/// `y = sum_j c_re_j q_re_j + c_imn_j q_im_j` in the kernel's summation order.
pub fn output_sum(c: Row, q_re: &[f64], q_im: &[f64]) -> f64 {
    let m = q_re.len();
    let (cr, ci, qi) = (&c.re[..m], &c.imn[..m], &q_im[..m]);
    let mut acc = [0.0f64; LANES];
    let full = m - m % LANES;
    for j0 in (0..full).step_by(LANES) {
        for l in 0..LANES {
            let j = j0 + l;
            acc[l] += cr[j] * q_re[j] + ci[j] * qi[j];
        }
    }
    let mut tail = 0.0;
    for j in full..m {
        tail += cr[j] * q_re[j] + ci[j] * qi[j];
    }
    finish(acc, tail)
}

#[inline(always)]
fn finish(acc: [f64; LANES], tail: f64) -> f64 {
    (acc[0] + acc[1]) + (acc[2] + acc[3]) + tail
}

/// Steps the block from `q0` into `q` with the inputs `u` held and writes its outputs into
/// `y` (one per row). Inputs that are zero are skipped (the excess is zero until a grid
/// saturates).
pub fn step(
    b: &Block,
    u: &[f64],
    q0: (&[f64], &[f64]),
    q: (&mut [f64], &mut [f64]),
    y: &mut [f64],
) {
    debug_assert_eq!(b.c_re.len(), y.len());
    let mut active = [0usize; MAX_FIXED_IN];
    let mut n = 0;
    for (i, &ui) in u.iter().enumerate() {
        if ui != 0.0 {
            if n < MAX_FIXED_IN {
                active[n] = i;
            }
            n += 1;
        }
    }
    macro_rules! fixed {
        ($($ni:literal, $no:literal);*) => {
            match (n, b.c_re.len()) {
                $(($ni, $no) => {
                    let inputs: [Input; $ni] = std::array::from_fn(|k| {
                        let i = active[k];
                        Input { re: &b.g_re[i], im: &b.g_im[i], u: u[i] }
                    });
                    let rows: [Row; $no] = std::array::from_fn(|o| Row {
                        re: &b.c_re[o],
                        imn: &b.c_imn[o],
                    });
                    let out: &mut [f64; $no] = y.try_into().expect("length matched");
                    step_fixed::<$ni, $no>(b, &inputs, &rows, q0, q, out)
                })*
                _ => step_generic(b, u, q0, q, y),
            }
        };
    }
    const _: () = assert!(MAX_FIXED_IN == 3 && MAX_FIXED_OUT == 2);
    fixed!(0, 0; 1, 0; 2, 0; 3, 0; 0, 1; 1, 1; 2, 1; 3, 1; 0, 2; 1, 2; 2, 2; 3, 2)
}

/// One mode: the stepped state.
#[inline(always)]
fn advance(mu: (&[f64], &[f64]), q0: (&[f64], &[f64]), inputs: &[Input], j: usize) -> (f64, f64) {
    let (xr, xi) = (q0.0[j], q0.1[j]);
    let (mr, mi) = (mu.0[j], mu.1[j]);
    let mut nr = mr * xr - mi * xi;
    let mut ni = mr * xi + mi * xr;
    for inp in inputs {
        nr += inp.re[j] * inp.u;
        ni += inp.im[j] * inp.u;
    }
    (nr, ni)
}

#[inline(always)]
fn load(s: &[f64], j: usize) -> f64x4 {
    let a: [f64; LANES] = s[j..j + LANES].try_into().expect("a full chunk");
    f64x4::from(a)
}

#[inline(always)]
fn store(s: &mut [f64], j: usize, v: f64x4) {
    s[j..j + LANES].copy_from_slice(&v.to_array());
}

/// The fixed-shape loop: chunks of [`LANES`] modes as SIMD vectors (lane `l` of a chunk is
/// mode `j0 + l`, each lane computing exactly the scalar expressions of [`advance`] and
/// [`output_sum`]), then the remainder mode by mode.
#[inline(always)]
fn step_fixed<const NI: usize, const NO: usize>(
    b: &Block,
    inputs: &[Input; NI],
    rows: &[Row; NO],
    q0: (&[f64], &[f64]),
    q: (&mut [f64], &mut [f64]),
    y: &mut [f64; NO],
) {
    let (q_re, q_im) = q;
    let m = q_re.len();
    let mu = (&b.mu_re[..m], &b.mu_im[..m]);
    let q0 = (&q0.0[..m], &q0.1[..m]);
    let q_im = &mut q_im[..m];
    let inputs: [Input; NI] = inputs.map(|i| Input {
        re: &i.re[..m],
        im: &i.im[..m],
        u: i.u,
    });
    let rows: [Row; NO] = rows.map(|r| Row {
        re: &r.re[..m],
        imn: &r.imn[..m],
    });
    let us: [f64x4; NI] = inputs.map(|i| f64x4::splat(i.u));
    let mut acc = [f64x4::ZERO; NO];
    let full = m - m % LANES;
    for j in (0..full).step_by(LANES) {
        let (xr, xi) = (load(q0.0, j), load(q0.1, j));
        let (mr, mi) = (load(mu.0, j), load(mu.1, j));
        let mut nr = mr * xr - mi * xi;
        let mut ni = mr * xi + mi * xr;
        for (inp, &u) in inputs.iter().zip(&us) {
            nr += load(inp.re, j) * u;
            ni += load(inp.im, j) * u;
        }
        store(q_re, j, nr);
        store(q_im, j, ni);
        for (a, r) in acc.iter_mut().zip(&rows) {
            *a += load(r.re, j) * nr + load(r.imn, j) * ni;
        }
    }
    let mut tail = [0.0f64; NO];
    for j in full..m {
        let (nr, ni) = advance(mu, q0, &inputs, j);
        q_re[j] = nr;
        q_im[j] = ni;
        for (t, r) in tail.iter_mut().zip(&rows) {
            *t += r.re[j] * nr + r.imn[j] * ni;
        }
    }
    for o in 0..NO {
        y[o] = finish(acc[o].to_array(), tail[o]);
    }
}

/// Any number of inputs and outputs: the state first, then the output sums.
fn step_generic(
    b: &Block,
    u: &[f64],
    q0: (&[f64], &[f64]),
    q: (&mut [f64], &mut [f64]),
    y: &mut [f64],
) {
    let inputs: Vec<Input> = u
        .iter()
        .enumerate()
        .filter(|(_, &ui)| ui != 0.0)
        .map(|(i, &ui)| Input {
            re: &b.g_re[i],
            im: &b.g_im[i],
            u: ui,
        })
        .collect();
    let (q_re, q_im) = q;
    for j in 0..q_re.len() {
        let (nr, ni) = advance((b.mu_re, b.mu_im), q0, &inputs, j);
        q_re[j] = nr;
        q_im[j] = ni;
    }
    for (o, yo) in y.iter_mut().enumerate() {
        let r = Row {
            re: &b.c_re[o],
            imn: &b.c_imn[o],
        };
        *yo = output_sum(r, q_re, q_im);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Deterministic pseudo-random numbers in [-1, 1).
    fn numbers(n: usize, seed: u64) -> Vec<f64> {
        let mut s = seed;
        (0..n)
            .map(|_| {
                s = s
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                (s >> 11) as f64 / (1u64 << 52) as f64 - 1.0
            })
            .collect()
    }

    /// The fused step against the plain complex formula, and its outputs bit-identical to
    /// `output_sum` of the new state, for every specialised and the generic shape.
    #[test]
    fn fused_step_matches_the_formula_and_output_sum() {
        for m in [0, 1, 3, 4, 5, 39, 40] {
            for ni in 0..=4 {
                for no in 0..=3 {
                    let v = |k: u64| numbers(m, 100 * k + 7);
                    let (mu_re, mu_im, q0_re, q0_im) = (v(1), v(2), v(3), v(4));
                    let g: Vec<(Vec<f64>, Vec<f64>)> = (0..ni)
                        .map(|i| (v(10 + i as u64), v(20 + i as u64)))
                        .collect();
                    let c: Vec<(Vec<f64>, Vec<f64>)> = (0..no)
                        .map(|o| (v(30 + o as u64), v(40 + o as u64)))
                        .collect();
                    let u = numbers(ni, 99);
                    let unzip = |x: &[(Vec<f64>, Vec<f64>)]| -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
                        x.iter().cloned().unzip()
                    };
                    let ((g_re, g_im), (c_re, c_imn)) = (unzip(&g), unzip(&c));
                    let b = Block {
                        mu_re: &mu_re,
                        mu_im: &mu_im,
                        g_re: &g_re,
                        g_im: &g_im,
                        c_re: &c_re,
                        c_imn: &c_imn,
                    };
                    let (mut qr, mut qi, mut y) = (vec![0.0; m], vec![0.0; m], vec![0.0; no]);
                    step(&b, &u, (&q0_re, &q0_im), (&mut qr, &mut qi), &mut y);
                    let rows: Vec<Row> = c.iter().map(|(re, imn)| Row { re, imn }).collect();
                    for j in 0..m {
                        let mut z = num_complex::Complex64::new(mu_re[j], mu_im[j])
                            * num_complex::Complex64::new(q0_re[j], q0_im[j]);
                        for (i, (re, im)) in g.iter().enumerate() {
                            z += num_complex::Complex64::new(re[j], im[j]) * u[i];
                        }
                        assert!((z.re - qr[j]).abs() < 1e-14 && (z.im - qi[j]).abs() < 1e-14);
                    }
                    for (o, r) in rows.iter().enumerate() {
                        let direct: f64 = (0..m).map(|j| r.re[j] * qr[j] + r.imn[j] * qi[j]).sum();
                        assert!((direct - y[o]).abs() < 1e-12 * (1.0 + m as f64));
                        assert_eq!(y[o].to_bits(), output_sum(*r, &qr, &qi).to_bits());
                    }
                }
            }
        }
    }
}
