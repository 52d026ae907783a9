use super::tests::{mul_add, numbers};
use super::*;
use crate::plant::simd::Kernel;

fn packed(v: &[f64]) -> Packed {
    let mut p = Packed::zeros(v.len());
    p.as_mut_slice().copy_from_slice(v);
    p
}

/// Runs `step_lanes` and `outputs_lanes` on flat data: (new state, step's outputs,
/// outputs of the new state), outputs as `[row][lane]`.
struct Lanes<'a> {
    modes: usize,
    coef: &'a [f64],
    u: &'a [Vec<f64>; LANE_IN],
    unit_noise: bool,
    q0: &'a [f64],
    x: &'a [f64],
}
type Result = (Vec<f64>, Vec<Vec<f64>>, Vec<Vec<f64>>);
impl Kernel for Lanes<'_> {
    type Output = Result;
    fn run<O: Ops>(self, o: O) -> Result {
        let mut mask = 0;
        let mut u = [o.splat(0.0); LANE_IN];
        for (s, us) in self.u.iter().enumerate() {
            if us.iter().any(|&v| v != 0.0) {
                mask |= 1 << s;
                u[s] = O::vectors(&packed(us).as_slice()[..O::LANES])[0];
            }
        }
        let mut q = Packed::zeros(self.q0.len());
        let (q0, x) = (packed(self.q0), packed(self.x));
        let y = step_lanes(
            o,
            self.modes,
            packed(self.coef).as_slice(),
            (&u, mask, self.unit_noise),
            q0.as_slice(),
            q.as_mut_slice(),
            O::vectors(x.as_slice()),
        );
        let y2 = outputs_lanes(
            o,
            self.modes,
            packed(self.coef).as_slice(),
            q.as_slice(),
            O::vectors(x.as_slice()),
        );
        let rows = |y: [O::V; LANE_OUT]| y.iter().map(|v| O::lanes(v).to_vec()).collect();
        (q.as_slice().to_vec(), rows(y), rows(y2))
    }
}

/// Each lane of [`lane_feeders`] gives the bits that [`combine_with`] gives for that
/// lane's feeder alone (its own packed columns of `[Phi Gamma]`, its state and input), on
/// every level this CPU runs.
#[test]
fn lane_feeders_step_each_lane_as_its_own_dense_unit() {
    struct Feeders<'a>(&'a [f64], &'a [f64], &'a [f64], usize);
    impl Kernel for Feeders<'_> {
        type Output = Vec<f64>;
        fn run<O: Ops>(self, o: O) -> Vec<f64> {
            let Feeders(cols, x0, u, nf) = self;
            let mut x = Packed::zeros(nf * O::LANES);
            let (cols, x0, u) = (packed(cols), packed(x0), packed(u));
            let u = O::vectors(&u.as_slice()[..O::LANES])[0];
            let (cols, x0) = (O::vectors(cols.as_slice()), O::vectors(x0.as_slice()));
            lane_feeders(o, cols, x0, u, O::vectors_mut(x.as_mut_slice()));
            x.as_slice().to_vec()
        }
    }
    struct Alone<'a>(&'a [f64], &'a [f64], f64);
    impl Kernel for Alone<'_> {
        type Output = Vec<f64>;
        fn run<O: Ops>(self, o: O) -> Vec<f64> {
            let rows = self.0.len() / (self.1.len() + 1);
            let mut out = Packed::zeros(rows);
            let cols = packed(self.0);
            combine_with(o, cols.as_slice(), self.1, &[self.2], out.as_mut_slice());
            out.as_slice()[..self.1.len()].to_vec()
        }
    }
    for isa in Isa::available() {
        let (l, simd) = (isa.lanes(), isa.token().expect("available"));
        for nf in [1, 2, 7, 8, 9] {
            let cols = numbers(lane_feeder_vectors(nf) * l, 5 + nf as u64);
            let x0 = numbers(nf * l, 7);
            let mut u = numbers(l, 9);
            u[0] = 0.0;
            let x = simd.run(Feeders(&cols, &x0, &u, nf));
            let rows = nf.div_ceil(l) * l;
            for lane in 0..l {
                // The lane's unit packed on its own: column j of `[Phi Gamma]`, padded.
                let mut own = vec![0.0; rows * (nf + 1)];
                for j in 0..=nf {
                    for i in 0..nf {
                        own[j * rows + i] = cols[(j * nf + i) * l + lane];
                    }
                }
                let x0_lane: Vec<f64> = (0..nf).map(|i| x0[i * l + lane]).collect();
                let alone = simd.run(Alone(&own, &x0_lane, u[lane]));
                for (i, v) in alone.iter().enumerate() {
                    assert_eq!(x[i * l + lane].to_bits(), v.to_bits(), "{isa:?} nf {nf}");
                }
            }
        }
    }
}

/// A group in the lanes, on every level this CPU runs: each lane's new state and
/// outputs equal, bit for bit, the scalar expressions of that unit alone (mu q0 + g u for
/// the slots active in some lane, the output sum over the modes in order, then the
/// feeder terms), lanes whose input is zero take the same expressions, and the outputs of
/// the new state reproduce the step's. With unit noise gains, the step that adds the
/// noise without reading its gains gives the bits of the one that reads them.
#[test]
fn lane_group_steps_each_lane_as_its_own_unit() {
    for isa in Isa::available() {
        let l = isa.lanes();
        let simd = isa.token().expect("available");
        for ((m, nf), unit_noise) in [(1, 0), (5, 3), (39, 7)]
            .into_iter()
            .flat_map(|s| [(s, false), (s, true)])
        {
            let n = lane_vectors(m, nf) * l;
            let mut coef = numbers(n, 3 + m as u64);
            if unit_noise {
                for j in 0..m {
                    for lane in 0..l {
                        coef[lane_slot(m, j, 4) * l + lane] = 1.0;
                        coef[lane_slot(m, j, 5) * l + lane] = 0.0;
                    }
                }
            }
            let q0 = numbers(2 * m * l, 11);
            let x = numbers(nf * l, 13);
            // Slot 0 zero in every lane (skipped), slot 1 all lanes, slot 2 only lane 1.
            let mut u: [Vec<f64>; LANE_IN] = [vec![0.0; 8], numbers(8, 17), vec![0.0; 8]];
            u[2][1] = 0.25;
            let (q, y, y2) = simd.run(Lanes {
                modes: m,
                coef: &coef,
                u: &u,
                unit_noise,
                q0: &q0,
                x: &x,
            });
            for lane in 0..l {
                let k = |j: usize, slot: usize| coef[lane_slot(m, j, slot) * l + lane];
                let mut acc = [0.0; LANE_OUT];
                for j in 0..m {
                    let (xr, xi) = (q0[2 * j * l + lane], q0[(2 * j + 1) * l + lane]);
                    let (mr, mi) = (k(j, 0), k(j, 1));
                    let mut re = mul_add(isa, -mi, xi, mr * xr);
                    let mut im = mul_add(isa, mr, xi, mi * xr);
                    for (s, us) in u.iter().enumerate().skip(1) {
                        re = mul_add(isa, k(j, 2 + 2 * s), us[lane], re);
                        im = mul_add(isa, k(j, 3 + 2 * s), us[lane], im);
                    }
                    assert_eq!(q[2 * j * l + lane].to_bits(), re.to_bits(), "{isa:?}");
                    assert_eq!(q[(2 * j + 1) * l + lane].to_bits(), im.to_bits());
                    for (r, a) in acc.iter_mut().enumerate() {
                        let c = 2 + 2 * LANE_IN + 2 * r;
                        *a += mul_add(isa, k(j, c), re, k(j, c + 1) * im);
                    }
                }
                for (r, a) in acc.iter_mut().enumerate() {
                    for i in 0..nf {
                        let c = coef[lane_feed_slot(m, nf, r, i) * l + lane];
                        *a = mul_add(isa, c, x[i * l + lane], *a);
                    }
                    assert_eq!(y[r][lane].to_bits(), a.to_bits(), "{isa:?} m {m}");
                    assert_eq!(y2[r][lane].to_bits(), a.to_bits());
                }
            }
        }
    }
}
