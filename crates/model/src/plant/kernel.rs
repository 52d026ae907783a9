//! The inner loop of the fast plant: one exact step of a block of decoupled modes and the
//! block's outputs, in one pass over the modes.
//!
//! Per mode `j` (complex, stored as re/im; real modes have `mu_im = g_im = 0`):
//! `q_j = mu_j q0_j + sum_i g_ij u_i` and, per output row `o`,
//! `y_o = sum_j c_re_oj Re q_j + c_imn_oj Im q_j`.
//!
//! Memory layout: the modes are packed in chunks of [`LANES`], each coefficient of a chunk
//! one SIMD vector (lane `l` is mode `LANES c + l`), the chunk's coefficients contiguous
//! (`mu_re, mu_im, g_re[0], g_im[0], .., c_re[0], c_imn[0], ..`), so that a step reads one
//! stream of coefficients and one of states. The last chunk is padded with modes whose
//! coefficients are zero: they stay zero and add zero to every sum.
//!
//! The output sums run in the lanes and are combined in a fixed order at the end, so the
//! result does not depend on the machine's vector width (element-wise IEEE operations), and
//! [`outputs`] computes exactly what the fused [`step`] computes: outputs recomputed after a
//! restore equal those of an uninterrupted run, bit for bit.

use wide::f64x4;

/// Modes per chunk.
pub const LANES: usize = 4;

/// Most active inputs and outputs per block with a specialised loop (the rig's units have up
/// to 3 and 2); other shapes take the generic loop, which computes the same expressions.
const MAX_FIXED_IN: usize = 3;

/// The shape of a packed block.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shape {
    pub modes: usize,
    pub inputs: usize,
    pub outputs: usize,
}

impl Shape {
    pub fn chunks(&self) -> usize {
        self.modes.div_ceil(LANES)
    }
    /// Coefficient vectors per chunk.
    pub fn stride(&self) -> usize {
        2 + 2 * self.inputs + 2 * self.outputs
    }
    /// State vectors (re, im per chunk).
    pub fn state_len(&self) -> usize {
        2 * self.chunks()
    }
    fn g(&self, i: usize) -> usize {
        2 + 2 * i
    }
    fn c(&self, o: usize) -> usize {
        2 + 2 * self.inputs + 2 * o
    }
}

/// The coefficients of a block (per mode `mu`, per input `g_re[i]`, `g_im[i]`, per output
/// row `c_re[o]`, `c_imn[o]`), packed.
pub fn pack(
    shape: Shape,
    mu: (&[f64], &[f64]),
    g: (&[Vec<f64>], &[Vec<f64>]),
    c: (&[Vec<f64>], &[Vec<f64>]),
) -> Vec<f64x4> {
    let mut out = vec![f64x4::ZERO; shape.chunks() * shape.stride()];
    let mut put = |slot: usize, src: &[f64]| {
        for (j, &v) in src.iter().enumerate().take(shape.modes) {
            out[(j / LANES) * shape.stride() + slot].as_mut_array()[j % LANES] = v;
        }
    };
    put(0, mu.0);
    put(1, mu.1);
    for i in 0..shape.inputs {
        put(shape.g(i), &g.0[i]);
        put(shape.g(i) + 1, &g.1[i]);
    }
    for o in 0..shape.outputs {
        put(shape.c(o), &c.0[o]);
        put(shape.c(o) + 1, &c.1[o]);
    }
    out
}

/// Mode `j` of a packed state: (re, im).
pub fn get(q: &[f64x4], j: usize) -> (f64, f64) {
    let (c, l) = (j / LANES, j % LANES);
    (q[2 * c].as_array()[l], q[2 * c + 1].as_array()[l])
}

/// Sets mode `j` of a packed state.
pub fn set(q: &mut [f64x4], j: usize, re: f64, im: f64) {
    let (c, l) = (j / LANES, j % LANES);
    q[2 * c].as_mut_array()[l] = re;
    q[2 * c + 1].as_mut_array()[l] = im;
}

#[inline(always)]
fn finish(acc: f64x4) -> f64 {
    let a = acc.to_array();
    (a[0] + a[1]) + (a[2] + a[3])
}

/// The outputs of the packed state `q`, in the order [`step`] sums them.
pub fn outputs(shape: Shape, coef: &[f64x4], q: &[f64x4], y: &mut [f64]) {
    let s = shape.stride();
    for (o, yo) in y.iter_mut().enumerate().take(shape.outputs) {
        let mut acc = f64x4::ZERO;
        for (k, x) in coef.chunks_exact(s).zip(q.chunks_exact(2)) {
            acc += k[shape.c(o)] * x[0] + k[shape.c(o) + 1] * x[1];
        }
        *yo = finish(acc);
    }
}

/// Steps the block from `q0` into `q` with the inputs `u` held and writes its outputs into
/// `y`. Inputs that are zero are skipped (the excess is zero until a grid saturates).
pub fn step(shape: Shape, coef: &[f64x4], u: &[f64], q0: &[f64x4], q: &mut [f64x4], y: &mut [f64]) {
    debug_assert_eq!(u.len(), shape.inputs);
    debug_assert_eq!(y.len(), shape.outputs);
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
        ($($na:literal, $no:literal);*) => {
            match (n, shape.outputs) {
                $(($na, $no) => {
                    let g: [(usize, f64x4); $na] =
                        std::array::from_fn(|t| (shape.g(active[t]), f64x4::splat(u[active[t]])));
                    let out: &mut [f64; $no] = y.try_into().expect("length matched");
                    step_fixed::<$na, $no>(shape, coef, &g, q0, q, out)
                })*
                _ => step_generic(shape, coef, u, q0, q, y),
            }
        };
    }
    const _: () = assert!(MAX_FIXED_IN == 3);
    fixed!(0, 0; 1, 0; 2, 0; 3, 0; 0, 1; 1, 1; 2, 1; 3, 1; 0, 2; 1, 2; 2, 2; 3, 2)
}

/// One chunk: the stepped state.
#[inline(always)]
fn advance(k: &[f64x4], x: &[f64x4], g: &[(usize, f64x4)]) -> (f64x4, f64x4) {
    let (xr, xi) = (x[0], x[1]);
    let (mr, mi) = (k[0], k[1]);
    let mut nr = mr * xr - mi * xi;
    let mut ni = mr * xi + mi * xr;
    for &(slot, u) in g {
        nr += k[slot] * u;
        ni += k[slot + 1] * u;
    }
    (nr, ni)
}

#[inline(always)]
fn step_fixed<const NA: usize, const NO: usize>(
    shape: Shape,
    coef: &[f64x4],
    g: &[(usize, f64x4); NA],
    q0: &[f64x4],
    q: &mut [f64x4],
    y: &mut [f64; NO],
) {
    let c: [usize; NO] = std::array::from_fn(|o| shape.c(o));
    let mut acc = [f64x4::ZERO; NO];
    for ((k, x), z) in coef
        .chunks_exact(shape.stride())
        .zip(q0.chunks_exact(2))
        .zip(q.chunks_exact_mut(2))
    {
        let (nr, ni) = advance(k, x, g);
        z[0] = nr;
        z[1] = ni;
        for (a, &co) in acc.iter_mut().zip(&c) {
            *a += k[co] * nr + k[co + 1] * ni;
        }
    }
    for o in 0..NO {
        y[o] = finish(acc[o]);
    }
}

/// Most outputs of the generic fused loop (the rig has 24 pattern outputs); beyond it, the
/// outputs are summed in a second pass (same expressions, same bits).
const MAX_GENERIC_OUT: usize = 32;

/// Any number of inputs and outputs: the same expressions, in loops of run-time length.
fn step_generic(
    shape: Shape,
    coef: &[f64x4],
    u: &[f64],
    q0: &[f64x4],
    q: &mut [f64x4],
    y: &mut [f64],
) {
    let g: Vec<(usize, f64x4)> = (0..shape.inputs)
        .filter(|&i| u[i] != 0.0)
        .map(|i| (shape.g(i), f64x4::splat(u[i])))
        .collect();
    let fused = shape.outputs <= MAX_GENERIC_OUT;
    let mut acc = [f64x4::ZERO; MAX_GENERIC_OUT];
    let acc = &mut acc[..shape.outputs.min(MAX_GENERIC_OUT)];
    let c0 = shape.c(0);
    for ((k, x), z) in coef
        .chunks_exact(shape.stride())
        .zip(q0.chunks_exact(2))
        .zip(q.chunks_exact_mut(2))
    {
        let (nr, ni) = advance(k, x, &g);
        z[0] = nr;
        z[1] = ni;
        if fused {
            for (a, c) in acc.iter_mut().zip(k[c0..].chunks_exact(2)) {
                *a += c[0] * nr + c[1] * ni;
            }
        }
    }
    if fused {
        for (yo, a) in y.iter_mut().zip(acc.iter()) {
            *yo = finish(*a);
        }
    } else {
        outputs(shape, coef, q, y);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_complex::Complex64;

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
    /// `outputs` of the new state, for every specialised shape, the generic one, zero inputs
    /// and partial chunks.
    #[test]
    fn fused_step_matches_the_formula_and_the_output_sums() {
        for m in [0, 1, 3, 4, 5, 39, 40] {
            for ni in 0..=4 {
                for no in [0, 1, 2, 3, 33] {
                    for zero_first in [false, true] {
                        let v = |k: u64| numbers(m, 100 * k + 7);
                        let (mu_re, mu_im, q0_re, q0_im) = (v(1), v(2), v(3), v(4));
                        let g_re: Vec<Vec<f64>> = (0..ni).map(|i| v(10 + i as u64)).collect();
                        let g_im: Vec<Vec<f64>> = (0..ni).map(|i| v(20 + i as u64)).collect();
                        let c_re: Vec<Vec<f64>> = (0..no).map(|o| v(30 + o as u64)).collect();
                        let c_imn: Vec<Vec<f64>> = (0..no).map(|o| v(40 + o as u64)).collect();
                        let mut u = numbers(ni, 99);
                        if zero_first && ni > 0 {
                            u[0] = 0.0;
                        }
                        let shape = Shape {
                            modes: m,
                            inputs: ni,
                            outputs: no,
                        };
                        let coef = pack(shape, (&mu_re, &mu_im), (&g_re, &g_im), (&c_re, &c_imn));
                        let mut q0 = vec![f64x4::ZERO; shape.state_len()];
                        for j in 0..m {
                            set(&mut q0, j, q0_re[j], q0_im[j]);
                        }
                        let mut q = vec![f64x4::ZERO; shape.state_len()];
                        let mut y = vec![0.0; no];
                        step(shape, &coef, &u, &q0, &mut q, &mut y);
                        for j in 0..m {
                            let mut z = Complex64::new(mu_re[j], mu_im[j])
                                * Complex64::new(q0_re[j], q0_im[j]);
                            for i in 0..ni {
                                z += Complex64::new(g_re[i][j], g_im[i][j]) * u[i];
                            }
                            let (re, im) = get(&q, j);
                            assert!((z.re - re).abs() < 1e-14 && (z.im - im).abs() < 1e-14);
                        }
                        for j in m..LANES * shape.chunks() {
                            assert_eq!(get(&q, j), (0.0, 0.0), "padding stays zero");
                        }
                        let mut y2 = vec![0.0; no];
                        outputs(shape, &coef, &q, &mut y2);
                        for o in 0..no {
                            let direct: f64 = (0..m)
                                .map(|j| {
                                    let (re, im) = get(&q, j);
                                    c_re[o][j] * re + c_imn[o][j] * im
                                })
                                .sum();
                            assert!((direct - y[o]).abs() < 1e-12 * (1.0 + m as f64));
                            assert_eq!(y[o].to_bits(), y2[o].to_bits());
                        }
                    }
                }
            }
        }
    }
}
