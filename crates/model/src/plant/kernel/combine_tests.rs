use super::*;
use crate::plant::simd::Kernel;

struct Combine<'a>(&'a [f64], &'a [f64], &'a [f64], &'a mut [f64]);
impl Kernel for Combine<'_> {
    type Output = ();
    fn run<O: Ops>(self, o: O) {
        combine_with(o, self.0, self.1, self.2, self.3)
    }
}

/// Each element of a combination of columns is the sum over the even columns plus the
/// sum over the odd ones, each in column order with the level's multiply-add, bit for
/// bit, for short and long columns; padding rows stay zero.
#[test]
fn combine_sums_even_and_odd_columns_in_order_on_every_level() {
    for isa in Isa::available() {
        let l = isa.lanes();
        let sizes = [
            (1usize, 1, 0),
            (7, 7, 1),
            (12, 12, 0),
            (9, 3, 4),
            (0, 2, 2),
            (45, 40, 3),
        ];
        for (n, nw, nw2) in sizes {
            let rows = n.div_ceil(l) * l;
            let mut cols = Packed::zeros(rows * (nw + nw2));
            for j in 0..nw + nw2 {
                for i in 0..n {
                    cols.as_mut_slice()[j * rows + i] = ((i * 7 + j * 3) % 11) as f64 / 3.0 - 1.7;
                }
            }
            let w: Vec<f64> = (0..nw).map(|j| 0.3 * j as f64 - 0.77).collect();
            let w2: Vec<f64> = (0..nw2).map(|j| 1.1 - 0.29 * j as f64).collect();
            let mut out = Packed::zeros(rows);
            out.as_mut_slice().fill(f64::NAN);
            let token = isa.token().unwrap();
            token.run(Combine(cols.as_slice(), &w, &w2, out.as_mut_slice()));
            for i in 0..rows {
                let mut e = [0.0f64; 2];
                for (j, &wj) in w.iter().chain(&w2).enumerate() {
                    let a = cols.as_slice()[j * rows + i];
                    let s = &mut e[j % 2];
                    *s = if isa.fused() {
                        a.mul_add(wj, *s)
                    } else {
                        a * wj + *s
                    };
                }
                let e = e[0] + e[1];
                let got = out.as_slice()[i];
                assert_eq!(got.to_bits(), e.to_bits(), "{isa:?} n {n} row {i}");
                if i >= n {
                    assert_eq!(got, 0.0, "padding");
                }
            }
        }
    }
}
