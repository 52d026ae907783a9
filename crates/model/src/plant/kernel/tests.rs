use super::*;
use num_complex::Complex64;

/// Deterministic pseudo-random numbers in [-1, 1).
pub(super) fn numbers(n: usize, seed: u64) -> Vec<f64> {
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

/// `a b + c` as the level computes it: one rounding with FMA, two without.
pub(super) fn mul_add(isa: Isa, a: f64, b: f64, c: f64) -> f64 {
    if isa.fused() {
        a.mul_add(b, c)
    } else {
        a * b + c
    }
}

/// The sum of lanes in the level's fixed order.
fn lane_sum(isa: Isa, a: &[f64]) -> f64 {
    if isa == Isa::Sse2 {
        (a[0] + a[1]) + (a[2] + a[3])
    } else {
        // Written out, not through `fold_halves`, to check that too.
        let h: Vec<f64> = (0..a.len() / 2)
            .map(|i| a[i] + a[i + a.len() / 2])
            .collect();
        if h.len() == 4 {
            (h[0] + h[2]) + (h[1] + h[3])
        } else {
            h[0] + h[1]
        }
    }
}

/// On every level this CPU runs, for every specialised shape, the generic one, zero
/// inputs and partial chunks: the fused step equals, bit for bit, the scalar expressions
/// the module documents (fused where the level fuses, lane sums in the level's order),
/// it is close to the plain complex formula, the padding stays zero, and `outputs` of
/// the new state reproduces the step's outputs bit for bit.
#[test]
fn fused_step_matches_the_formula_and_the_output_sums_on_every_level() {
    let levels = Isa::available();
    assert!(levels.contains(&Isa::Sse2));
    for isa in levels {
        let simd = isa.token().expect("available");
        for m in [0, 1, 3, 4, 5, 8, 9, 39, 40] {
            for ni in 0..=4 {
                for no in [0, 1, 2, 3, 33] {
                    for zero_first in [false, true] {
                        for nf in [0, 3, 7, 9] {
                            check_block(isa, simd, m, (ni, no, nf), zero_first);
                        }
                    }
                }
            }
        }
    }
}

/// A block of `m` modes, `ni` inputs, `no` outputs and a feeder of `nf` states.
fn check_block(isa: Isa, simd: Token, m: usize, sizes: (usize, usize, usize), zero_first: bool) {
    let (ni, no, nf) = sizes;
    let lanes = isa.lanes();
    let rows_f = nf.div_ceil(lanes) * lanes;
    let mut xf = Packed::zeros(rows_f);
    xf.as_mut_slice()[..nf].copy_from_slice(&numbers(nf, 5));
    let mut cf = Packed::zeros(no * rows_f);
    for o in 0..no {
        cf.as_mut_slice()[o * rows_f..o * rows_f + nf].copy_from_slice(&numbers(nf, 50 + o as u64));
    }
    let feed = (nf > 0).then(|| Feed {
        c: cf.as_slice(),
        x: xf.as_slice(),
    });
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
    let shape = Shape::new(m, ni, no, isa);
    let coef = pack(shape, (&mu_re, &mu_im), (&g_re, &g_im), (&c_re, &c_imn));
    let mut q0 = state(shape);
    for j in 0..m {
        set(shape, q0.as_mut_slice(), j, q0_re[j], q0_im[j]);
    }
    let back: Vec<(f64, f64)> = modes(shape, q0.as_slice()).collect();
    assert_eq!(
        back,
        (0..m).map(|j| (q0_re[j], q0_im[j])).collect::<Vec<_>>()
    );
    let mut q = state(shape);
    let mut y = vec![0.0; no];
    step(simd, shape, &coef, &u, &q0, &mut q, feed, &mut y);
    let mut expected = Vec::new();
    for j in 0..m {
        let (mr, mi, xr, xi) = (mu_re[j], mu_im[j], q0_re[j], q0_im[j]);
        let mut re = mul_add(isa, -mi, xi, mr * xr);
        let mut im = mul_add(isa, mr, xi, mi * xr);
        let mut z = Complex64::new(mr, mi) * Complex64::new(xr, xi);
        for i in 0..ni {
            if u[i] != 0.0 {
                re = mul_add(isa, g_re[i][j], u[i], re);
                im = mul_add(isa, g_im[i][j], u[i], im);
            }
            z += Complex64::new(g_re[i][j], g_im[i][j]) * u[i];
        }
        let got = get(shape, &q, j);
        assert_eq!(
            (got.0.to_bits(), got.1.to_bits()),
            (re.to_bits(), im.to_bits())
        );
        assert!((z.re - re).abs() < 1e-14 && (z.im - im).abs() < 1e-14);
        expected.push((re, im));
    }
    for j in m..shape.lanes * shape.chunks() {
        assert_eq!(get(shape, &q, j), (0.0, 0.0), "padding stays zero");
    }
    let mut y2 = vec![0.0; no];
    outputs(simd, shape, &coef, &q, feed, &mut y2);
    for o in 0..no {
        let mut lanes = vec![0.0; shape.lanes];
        for (j, &(re, im)) in expected.iter().enumerate() {
            lanes[j % shape.lanes] += mul_add(isa, c_re[o][j], re, c_imn[o][j] * im);
        }
        let (c, x) = (&cf.as_slice()[o * rows_f..(o + 1) * rows_f], xf.as_slice());
        for i in 0..rows_f {
            lanes[i % shape.lanes] = mul_add(isa, c[i], x[i], lanes[i % shape.lanes]);
        }
        let sum = lane_sum(isa, &lanes);
        let direct: f64 = expected
            .iter()
            .enumerate()
            .map(|(j, &(re, im))| c_re[o][j] * re + c_imn[o][j] * im)
            .sum::<f64>()
            + (0..nf).map(|i| c[i] * x[i]).sum::<f64>();
        assert_eq!(
            y[o].to_bits(),
            sum.to_bits(),
            "{isa:?} m {m} in {ni} out {no}"
        );
        assert!((direct - y[o]).abs() < 1e-12 * (1.0 + m as f64));
        assert_eq!(y[o].to_bits(), y2[o].to_bits());
    }
}
