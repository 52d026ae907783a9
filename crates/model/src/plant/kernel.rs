//! The inner loop of the fast plant: one exact step of a block of decoupled modes and the
//! block's outputs, in one pass over the modes.
//!
//! Per mode `j` (complex, stored as re/im; real modes have `mu_im = g_im = 0`):
//! `q_j = mu_j q0_j + sum_i g_ij u_i` and, per output row `o`,
//! `y_o = sum_j c_re_oj Re q_j + c_imn_oj Im q_j`.
//!
//! Memory layout: the modes are packed in chunks of `L` lanes (the SIMD width of the
//! instruction set, [`Isa::lanes`]), each coefficient of a chunk one SIMD vector (lane `l`
//! is mode `L c + l`), the chunk's coefficients contiguous (`mu_re, mu_im, g_re[0],
//! g_im[0], .., c_re[0], c_imn[0], ..`), so that a step reads one stream of coefficients and
//! one of states. The last chunk is padded with modes whose coefficients are zero: they stay
//! zero and add zero to every sum.
//!
//! The output sums run in the lanes and are combined in a fixed order at the end, and
//! [`outputs_with`] evaluates exactly the expressions of the fused [`step_with`] (with the same
//! fused or unfused multiply-adds), so outputs recomputed after a restore equal those of an
//! uninterrupted run, bit for bit, on every instruction set. Between instruction sets the
//! bits differ (lane count and FMA change the rounding); a process uses one (`simd`).
//!
//! A block fed by a dense subsystem adds that subsystem's contribution `c_feed x_F` to its
//! output sums in the lanes too (the feeder's state packed like a column of [`combine_with`]),
//! after the modes, in [`step_with`] and [`outputs_with`] alike.
//!
//! A group of blocks of one shape (the rig's tube units) is stepped in the lanes instead
//! ([`step_lanes`]): lane `l` is block `l`, one chunk per mode, so each lane's output sums
//! run over its modes in order and need no sum across the lanes; the input coefficients lie
//! in one block per input, so an input that is zero in every lane is not read at all. The
//! group steps its members' feeders in its lanes too ([`lane_feeders`]: vector `i` is state
//! `i` of each lane's feeder, with the expressions of [`combine_with`] for that feeder
//! alone), so the dense speaker units need no pass of their own and no copy into the lanes.
//! [`outputs_lanes`] evaluates the same expressions.
//!
//! [`combine_with`] is the other inner loop: a linear combination of packed columns (the
//! dense units' step `Phi x + Gamma u` and the pattern transforms), element-wise in the
//! lanes, so each element is summed column by column in a fixed order.

#[cfg(test)]
use super::simd::Token;
use super::simd::{Isa, Kernel, Ops, Packed};

/// Most inputs and outputs of a block with a specialised loop (the rig's units have up to 3
/// and 2); other shapes take the generic loop, which computes the same expressions.
const MAX_FIXED_IN: usize = 3;
const MAX_FIXED_OUT: usize = 2;

/// The shape of a packed block.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shape {
    pub modes: usize,
    pub inputs: usize,
    pub outputs: usize,
    /// Modes per chunk (the instruction set's lanes).
    pub lanes: usize,
    /// Chunks (kept: the step slices every unit's buffers by it, and a division per unit
    /// and step showed in its instruction count).
    chunks: usize,
}

impl Shape {
    pub fn new(modes: usize, inputs: usize, outputs: usize, isa: Isa) -> Shape {
        Shape::with_lanes(modes, inputs, outputs, isa.lanes())
    }
    pub fn with_lanes(modes: usize, inputs: usize, outputs: usize, lanes: usize) -> Shape {
        Shape {
            modes,
            inputs,
            outputs,
            lanes,
            chunks: modes.div_ceil(lanes),
        }
    }
    pub fn chunks(&self) -> usize {
        self.chunks
    }
    /// Coefficient vectors per chunk.
    pub fn stride(&self) -> usize {
        2 + 2 * self.inputs + 2 * self.outputs
    }
    /// Doubles of a packed state (re, im vector per chunk).
    pub fn state_len(&self) -> usize {
        2 * self.chunks() * self.lanes
    }
    /// Doubles of the packed coefficients.
    pub fn coef_len(&self) -> usize {
        self.chunks() * self.stride() * self.lanes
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
) -> Packed {
    let mut out = Packed::zeros(shape.coef_len());
    let data = out.as_mut_slice();
    let l = shape.lanes;
    let mut put = |slot: usize, src: &[f64]| {
        for (j, &v) in src.iter().enumerate().take(shape.modes) {
            data[((j / l) * shape.stride() + slot) * l + j % l] = v;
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

/// A zero packed state.
#[cfg(test)]
pub fn state(shape: Shape) -> Packed {
    Packed::zeros(shape.state_len())
}

/// Mode `j` of a packed state: (re, im).
#[cfg(test)]
pub fn get(shape: Shape, q: &Packed, j: usize) -> (f64, f64) {
    let (l, q) = (shape.lanes, q.as_slice());
    let at = 2 * (j / l) * l + j % l;
    (q[at], q[at + l])
}

/// The modes of a packed state in order: (re, im).
#[cfg(test)]
pub fn modes(shape: Shape, q: &[f64]) -> impl Iterator<Item = (f64, f64)> + '_ {
    let l = shape.lanes;
    q.chunks_exact(2 * l)
        .flat_map(move |c| (0..l).map(move |i| (c[i], c[l + i])))
        .take(shape.modes)
}

/// Sets mode `j` of a packed state.
#[cfg(test)]
pub fn set(shape: Shape, q: &mut [f64], j: usize, re: f64, im: f64) {
    let l = shape.lanes;
    let at = 2 * (j / l) * l + j % l;
    q[at] = re;
    q[at + l] = im;
}

/// Whether every value (the padding too) is finite (without an early exit, so it
/// vectorises).
pub fn is_finite(x: &[f64]) -> bool {
    x.iter().fold(true, |ok, v| ok & v.is_finite())
}

/// `acc + x * 0` in the lanes over the packed `x`: stays zero while every value of `x` is
/// finite and turns NaN at an infinite or NaN one (a finiteness check without a branch per
/// value).
#[inline(always)]
pub(crate) fn add_times_zero<O: Ops>(o: O, x: &[f64], mut acc: O::V) -> O::V {
    let zero = o.splat(0.0);
    for &v in O::vectors(x) {
        acc = o.mul_add(v, zero, acc);
    }
    acc
}

/// The contribution of a feeding dense subsystem to a block's outputs: its state `x`
/// packed (padded to whole vectors) and per output row the coefficients `c` laid out the
/// same way (rows after each other).
#[derive(Clone, Copy, Debug)]
pub struct Feed<'a> {
    pub c: &'a [f64],
    pub x: &'a [f64],
}

/// The outputs of the packed state `q`, in the order [`step`] sums them (the propagator
/// runs [`outputs_with`] inside its own pass).
#[cfg(test)]
pub fn outputs(
    simd: Token,
    shape: Shape,
    coef: &Packed,
    q: &Packed,
    feed: Option<Feed>,
    y: &mut [f64],
) {
    struct Run<'a> {
        shape: Shape,
        coef: &'a [f64],
        q: &'a [f64],
        feed: Option<Feed<'a>>,
        y: &'a mut [f64],
    }
    impl Kernel for Run<'_> {
        type Output = ();
        #[inline(always)]
        fn run<O: Ops>(self, o: O) {
            outputs_with(o, self.shape, self.coef, self.q, self.feed, self.y)
        }
    }
    check(simd, shape, coef, q);
    simd.run(Run {
        shape,
        coef: coef.as_slice(),
        q: q.as_slice(),
        feed,
        y,
    })
}

/// Steps the block from `q0` into `q` with the inputs `u` held and writes its outputs into
/// `y`. Inputs that are zero are skipped (the excess is zero until a grid saturates).
/// (The propagator runs [`step_with`] for all its units in one SIMD context.)
#[cfg(test)]
#[allow(clippy::too_many_arguments)]
pub fn step(
    simd: Token,
    shape: Shape,
    coef: &Packed,
    u: &[f64],
    q0: &Packed,
    q: &mut Packed,
    feed: Option<Feed>,
    y: &mut [f64],
) {
    /// [`step_with`]'s dispatch on the arguments.
    struct Dispatch<'a>(BlockStep<'a>);
    impl Kernel for Dispatch<'_> {
        type Output = ();
        #[inline(always)]
        fn run<O: Ops>(self, o: O) {
            let a = self.0;
            step_with(o, a.shape, a.coef, a.u, a.q0, a.q, a.feed, a.y)
        }
    }
    check(simd, shape, coef, q0);
    assert_eq!(q.len(), shape.state_len());
    simd.run(Dispatch(BlockStep {
        shape,
        coef: coef.as_slice(),
        u,
        q0: q0.as_slice(),
        q: q.as_mut_slice(),
        feed,
        y,
    }))
}

/// `out = sum_j w_j col_j` over the packed columns `cols` (each `out.len()` long, a whole
/// number of vectors) and the weights `w` then `w2` (a dense step: the state, then the
/// inputs). Each element is the sum over the even columns plus the sum over the odd ones
/// (each in column order): two dependency chains instead of one, as these combinations are
/// short and latency-bound. Runs in the caller's SIMD context.
#[inline(always)]
pub(crate) fn combine_with<O: Ops>(o: O, cols: &[f64], w: &[f64], w2: &[f64], out: &mut [f64]) {
    let rows = out.len() / O::LANES;
    let cols = O::vectors(cols);
    let out = O::vectors_mut(out);
    if (1..=4).contains(&rows) {
        // At most four vectors (the speaker units, the pattern transforms): one block, each
        // column a whole array.
        match rows {
            1 => combine_small::<O, 1>(o, cols, w, w2, out),
            2 => combine_small::<O, 2>(o, cols, w, w2, out),
            3 => combine_small::<O, 3>(o, cols, w, w2, out),
            _ => combine_small::<O, 4>(o, cols, w, w2, out),
        }
        return;
    }
    // Blocks of up to four vectors, their sums in registers.
    let mut r0 = 0;
    while r0 < rows {
        let n = (rows - r0).min(4);
        let z = &mut out[r0..r0 + n];
        match n {
            1 => combine_block::<O, 1>(o, cols, rows, r0, w, w2, z),
            2 => combine_block::<O, 2>(o, cols, rows, r0, w, w2, z),
            3 => combine_block::<O, 3>(o, cols, rows, r0, w, w2, z),
            _ => combine_block::<O, 4>(o, cols, rows, r0, w, w2, z),
        }
        r0 += n;
    }
}

/// A combination of `R` vectors per column (the whole of `out`): the same sums as
/// [`combine_block`], the columns as arrays (no bounds check per column).
#[inline(always)]
fn combine_small<O: Ops, const R: usize>(
    o: O,
    cols: &[O::V],
    w: &[f64],
    w2: &[f64],
    out: &mut [O::V],
) {
    let out: &mut [O::V; R] = out.try_into().expect("one block");
    let (mut even, mut odd) = ([o.splat(0.0); R], [o.splat(0.0); R]);
    // The columns with their weights, alternately into the two sums (the weights read in
    // place: copying them into one array cost two memcpy calls per combination).
    let mut terms = cols.as_chunks::<R>().0.iter().zip(w.iter().chain(w2));
    while let Some((col, &wv)) = terms.next() {
        let wj = o.splat(wv);
        for r in 0..R {
            even[r] = o.mul_add(col[r], wj, even[r]);
        }
        let Some((col, &wv)) = terms.next() else {
            break;
        };
        let wj = o.splat(wv);
        for r in 0..R {
            odd[r] = o.mul_add(col[r], wj, odd[r]);
        }
    }
    for r in 0..R {
        out[r] = o.add(even[r], odd[r]);
    }
}

/// Vectors `r0..r0 + R` of a combination.
#[inline(always)]
fn combine_block<O: Ops, const R: usize>(
    o: O,
    cols: &[O::V],
    rows: usize,
    r0: usize,
    w: &[f64],
    w2: &[f64],
    out: &mut [O::V],
) {
    // Two named accumulators, alternating (an indexed pair would live in memory); index
    // loops, as iterator adapters are not always inlined in a large pass.
    let (mut even, mut odd) = ([o.splat(0.0); R], [o.splat(0.0); R]);
    let nw = w.len() + w2.len();
    let weight = |j: usize| if j < w.len() { w[j] } else { w2[j - w.len()] };
    let mut j = 0;
    while j < nw {
        let (col, wj) = (&cols[j * rows + r0..], o.splat(weight(j)));
        for r in 0..R {
            even[r] = o.mul_add(col[r], wj, even[r]);
        }
        j += 1;
        if j == nw {
            break;
        }
        let (col, wj) = (&cols[j * rows + r0..], o.splat(weight(j)));
        for r in 0..R {
            odd[r] = o.mul_add(col[r], wj, odd[r]);
        }
        j += 1;
    }
    let acc = [even, odd];
    for ((z, &e), &d) in out.iter_mut().zip(&acc[0]).zip(&acc[1]) {
        *z = o.add(e, d);
    }
}

#[cfg(test)]
fn check(simd: Token, shape: Shape, coef: &Packed, q: &Packed) {
    assert_eq!(shape.lanes, simd.isa().lanes(), "packed for another width");
    assert_eq!(coef.len(), shape.coef_len());
    assert_eq!(q.len(), shape.state_len());
}

/// A block's outputs in the caller's SIMD context (the tests' `outputs` dispatches to it).
#[inline(always)]
pub(crate) fn outputs_with<O: Ops>(
    o: O,
    shape: Shape,
    coef: &[f64],
    q: &[f64],
    feed: Option<Feed>,
    y: &mut [f64],
) {
    debug_assert_eq!(shape.lanes, O::LANES);
    assert_eq!(y.len(), shape.outputs);
    let s = shape.stride();
    let (coef, q) = (O::vectors(coef), O::vectors(q));
    for (r, yr) in y.iter_mut().enumerate() {
        let c = shape.c(r);
        let mut acc = [o.splat(0.0)];
        for (k, x) in coef.chunks_exact(s).zip(q.chunks_exact(2)) {
            acc[0] = o.add(acc[0], row(o, k[c], k[c + 1], x[0], x[1]));
        }
        if let Some(f) = feed {
            let stride = f.x.len();
            add_feed(o, &mut acc, &f.c[r * stride..(r + 1) * stride], f.x);
        }
        *yr = o.sum(acc[0]);
    }
}

/// Adds each output row's feeder term `c_feed x_F` to its lane sums (`c` the rows of the
/// accumulators `acc`, one after the other).
#[inline(always)]
fn add_feed<O: Ops>(o: O, acc: &mut [O::V], c: &[f64], x: &[f64]) {
    add_feed_vectors(o, acc, O::vectors(c), O::vectors(x))
}

/// [`add_feed`] over vectors.
#[inline(always)]
fn add_feed_vectors<O: Ops>(o: O, acc: &mut [O::V], c: &[O::V], x: &[O::V]) {
    let nx = x.len();
    if nx == 0 {
        return;
    }
    // Each row by its own slice of the feeder's length: indexed as `c[r * nx + j]`, the
    // loop kept two bounds checks per multiply-add. The same sums in the same order (row
    // by row, each row's sum zipped with the state, made the group's rows spill).
    let rows = &c[..acc.len() * nx];
    for (j, &xj) in x.iter().enumerate() {
        for (a, row) in acc.iter_mut().zip(rows.chunks_exact(nx)) {
            *a = o.mul_add(row[j], xj, *a);
        }
    }
}

/// One chunk's term of an output row: `c_re Re q + c_imn Im q`.
#[inline(always)]
fn row<O: Ops>(o: O, c_re: O::V, c_imn: O::V, re: O::V, im: O::V) -> O::V {
    o.mul_add(c_re, re, o.mul(c_imn, im))
}

/// A block's step in the caller's SIMD context (the tests' `step` dispatches to it).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(crate) fn step_with<O: Ops>(
    o: O,
    shape: Shape,
    coef: &[f64],
    u: &[f64],
    q0: &[f64],
    q: &mut [f64],
    feed: Option<Feed>,
    y: &mut [f64],
) {
    debug_assert_eq!(shape.lanes, O::LANES);
    assert_eq!(u.len(), shape.inputs);
    assert_eq!(y.len(), shape.outputs);
    // The set of nonzero inputs, and the inputs as vectors.
    let mut mask = 0usize;
    let mut uv = [o.splat(0.0); MAX_FIXED_IN];
    for (i, &ui) in u.iter().enumerate().take(MAX_FIXED_IN) {
        if ui != 0.0 {
            mask |= 1 << i;
            uv[i] = o.splat(ui);
        }
    }
    // A loop per set of active inputs for the rig's shapes (up to 3 inputs, 2 outputs; no
    // inputs or outputs): every coefficient's place in a chunk is then a constant (no
    // bounds checks, immediate offsets), which halves the instructions of a chunk. (All
    // shapes up to 3 x 2 would make the propagator's pass too large to inline well.)
    // Other shapes take the generic loop in a call of its own ([`Ops::run_apart`]): inlined,
    // its stack arrays and the gather addresses of its output sums, which the compiler
    // computes once before the task loop, cost every step of the symmetric rig (which has
    // no such unit) a 6.9 kB frame and 21 vector stores, 5.8 % of its time (AVX-512).
    macro_rules! fixed {
        ($(($ni:literal, $no:literal, $s:literal, $m:literal)),*) => {
            match (shape.inputs, shape.outputs, mask) {
                $(($ni, $no, $m) => {
                    let out: &mut [f64; $no] = y.try_into().expect("length matched");
                    let (coef, q0, q) = (O::vectors(coef), O::vectors(q0), O::vectors_mut(q));
                    step_fixed::<O, $ni, $no, $s, $m>(o, coef, &uv, q0, q, feed, out)
                })*
                _ => o.run_apart(Generic(BlockStep { shape, coef, u, q0, q, feed, y })),
            }
        };
    }
    const _: () = assert!(MAX_FIXED_IN == 3 && MAX_FIXED_OUT == 2);
    fixed!(
        (0, 2, 6, 0),
        (1, 2, 8, 0),
        (1, 2, 8, 1),
        (2, 2, 10, 0),
        (2, 2, 10, 1),
        (2, 2, 10, 2),
        (2, 2, 10, 3),
        (3, 2, 12, 0),
        (3, 2, 12, 1),
        (3, 2, 12, 2),
        (3, 2, 12, 3),
        (3, 2, 12, 4),
        (3, 2, 12, 5),
        (3, 2, 12, 6),
        (3, 2, 12, 7),
        (0, 0, 2, 0)
    )
}

/// One chunk: the stepped state, `mu q0 + sum g u` (the inputs `g` as (slot, value)).
#[inline(always)]
fn advance<O: Ops>(o: O, k: &[O::V], x: &[O::V], g: &[(usize, O::V)]) -> (O::V, O::V) {
    let (xr, xi) = (x[0], x[1]);
    let (mr, mi) = (k[0], k[1]);
    let mut nr = o.neg_mul_add(mi, xi, o.mul(mr, xr));
    let mut ni = o.mul_add(mr, xi, o.mul(mi, xr));
    for &(slot, u) in g {
        nr = o.mul_add(k[slot], u, nr);
        ni = o.mul_add(k[slot + 1], u, ni);
    }
    (nr, ni)
}

/// A block of `NI` inputs (those in `MASK` active) and `NO` outputs: `S` coefficient vectors
/// per chunk. The same expressions as [`advance`] and [`row`].
#[inline(always)]
fn step_fixed<O: Ops, const NI: usize, const NO: usize, const S: usize, const MASK: usize>(
    o: O,
    coef: &[O::V],
    u: &[O::V; MAX_FIXED_IN],
    q0: &[O::V],
    q: &mut [O::V],
    feed: Option<Feed>,
    y: &mut [f64; NO],
) {
    let mut acc = step_rows::<O, NI, NO, S, MASK>(o, coef, u, q0, q);
    if let Some(f) = feed {
        add_feed(o, &mut acc, f.c, f.x);
    }
    for r in 0..NO {
        y[r] = o.sum(acc[r]);
    }
}

/// The chunk loop of [`step_fixed`] (and of [`step_lanes`], whose rows are modes): steps
/// the chunks and returns the output rows' sums in the lanes.
#[inline(always)]
fn step_rows<O: Ops, const NI: usize, const NO: usize, const S: usize, const MASK: usize>(
    o: O,
    coef: &[O::V],
    u: &[O::V; MAX_FIXED_IN],
    q0: &[O::V],
    q: &mut [O::V],
) -> [O::V; NO] {
    debug_assert_eq!(S, 2 + 2 * NI + 2 * NO);
    let mut acc = [o.splat(0.0); NO];
    // Index loops (iterator adapters are not always inlined in the propagator's large pass)
    // over arrays of one chunk each, all of the same length: no bounds check in the loop.
    let (q, _) = q.as_chunks_mut::<2>();
    let chunks = q.len();
    let (coef, q0) = (
        &coef.as_chunks::<S>().0[..chunks],
        &q0.as_chunks::<2>().0[..chunks],
    );
    for c in 0..chunks {
        let k = &coef[c];
        let (xr, xi) = (q0[c][0], q0[c][1]);
        let (mr, mi) = (k[0], k[1]);
        let mut nr = o.neg_mul_add(mi, xi, o.mul(mr, xr));
        let mut ni = o.mul_add(mr, xi, o.mul(mi, xr));
        for i in 0..NI {
            if MASK & (1 << i) != 0 {
                nr = o.mul_add(k[2 + 2 * i], u[i], nr);
                ni = o.mul_add(k[3 + 2 * i], u[i], ni);
            }
        }
        q[c] = [nr, ni];
        // An index loop: the iterator form was left out of line in the large pass.
        #[allow(clippy::needless_range_loop)]
        for r in 0..NO {
            let at = 2 + 2 * NI + 2 * r;
            acc[r] = o.add(acc[r], row(o, k[at], k[at + 1], nr, ni));
        }
    }
    acc
}

/// Inputs and outputs of a group in the lanes ([`step_lanes`]).
pub(crate) const LANE_IN: usize = 3;
pub(crate) const LANE_OUT: usize = 2;
/// A group's coefficient vectors per mode without the inputs': `mu`, then the output rows'
/// `c_re`, `c_imn`.
const LANE_BASE: usize = 2 + 2 * LANE_OUT;

/// Coefficient vectors of a group of `modes` rows and `nf` feeder states: a block of the
/// modes' [`LANE_BASE`] vectors, then one block per input slot (`g_re`, `g_im` per mode),
/// then the feeder rows (per output row one vector per feeder state). An input that is zero
/// in every lane skips its block, so the step does not read it at all (in the linear regime
/// only the noise slot is active: two thirds of the stream).
pub(crate) fn lane_vectors(modes: usize, nf: usize) -> usize {
    modes * (LANE_BASE + 2 * LANE_IN) + LANE_OUT * nf
}

/// Where coefficient `slot` of mode `j` is among a group's [`lane_vectors`]: slots 0, 1 are
/// `mu` (re, im), `2 + 2 i`, `3 + 2 i` input `i`'s `g` and `2 + 2 LANE_IN + 2 r`, `+ 1` output
/// row `r`'s `c`.
pub(crate) fn lane_slot(modes: usize, j: usize, slot: usize) -> usize {
    const C: usize = 2 + 2 * LANE_IN;
    match slot {
        0 | 1 => j * LANE_BASE + slot,
        s if s < C => modes * LANE_BASE + ((s - 2) / 2) * 2 * modes + 2 * j + s % 2,
        s => j * LANE_BASE + 2 + (s - C),
    }
}

/// The vector of output row `r`'s feeder coefficient for feeder state `i`.
pub(crate) fn lane_feed_slot(modes: usize, nf: usize, r: usize, i: usize) -> usize {
    modes * (LANE_BASE + 2 * LANE_IN) + r * nf + i
}

/// Coefficient vectors of a group's feeders in the lanes ([`lane_feeders`]): the columns of
/// `[Phi Gamma]` of `nf` states and one input, one vector per entry (lane `l` the entry of
/// member `l`'s feeder), column after column.
pub(crate) fn lane_feeder_vectors(nf: usize) -> usize {
    nf * (nf + 1)
}

/// Steps the feeders of a group in its lanes (lane `l` the dense unit feeding member `l`,
/// state `i` of every lane's feeder one vector): `x = Phi x0 + Gamma u` from the columns
/// `cols` ([`lane_feeder_vectors`]), each element the sum over the even columns plus the sum
/// over the odd ones, each in column order: the expressions of [`combine_with`] for that
/// unit alone, so a feeder stepped in the lanes has the bits it has stepped on its own.
#[inline(always)]
pub(crate) fn lane_feeders<O: Ops>(o: O, cols: &[O::V], x0: &[O::V], u: O::V, x: &mut [O::V]) {
    // A loop per size (the rig's feeders have 7 states): the columns as arrays, the state in
    // registers, no bounds checks in the loop.
    match x.len() {
        1 => feeders_fixed::<O, 1>(o, cols, x0, u, x),
        2 => feeders_fixed::<O, 2>(o, cols, x0, u, x),
        3 => feeders_fixed::<O, 3>(o, cols, x0, u, x),
        4 => feeders_fixed::<O, 4>(o, cols, x0, u, x),
        5 => feeders_fixed::<O, 5>(o, cols, x0, u, x),
        6 => feeders_fixed::<O, 6>(o, cols, x0, u, x),
        7 => feeders_fixed::<O, 7>(o, cols, x0, u, x),
        8 => feeders_fixed::<O, 8>(o, cols, x0, u, x),
        nf => {
            let (x0, cols) = (&x0[..nf], &cols[..lane_feeder_vectors(nf)]);
            for (i, x) in x.iter_mut().enumerate() {
                let (mut even, mut odd) = (o.splat(0.0), o.splat(0.0));
                for (j, &w) in x0.iter().chain([&u]).enumerate() {
                    if j % 2 == 0 {
                        even = o.mul_add(cols[j * nf + i], w, even);
                    } else {
                        odd = o.mul_add(cols[j * nf + i], w, odd);
                    }
                }
                *x = o.add(even, odd);
            }
        }
    }
}

/// [`lane_feeders`] for `NF` states.
#[inline(always)]
fn feeders_fixed<O: Ops, const NF: usize>(
    o: O,
    cols: &[O::V],
    x0: &[O::V],
    u: O::V,
    x: &mut [O::V],
) {
    let cols = &cols.as_chunks::<NF>().0[..NF + 1];
    let x0: &[O::V; NF] = x0[..NF].try_into().expect("NF states");
    let x: &mut [O::V; NF] = x.try_into().expect("NF states");
    // The columns in pairs (even, odd), then the input's column: even after an even number
    // of states, else odd beside the last state's.
    for i in 0..NF {
        let (mut even, mut odd) = (o.splat(0.0), o.splat(0.0));
        for j in 0..NF / 2 {
            even = o.mul_add(cols[2 * j][i], x0[2 * j], even);
            odd = o.mul_add(cols[2 * j + 1][i], x0[2 * j + 1], odd);
        }
        if NF % 2 == 1 {
            even = o.mul_add(cols[NF - 1][i], x0[NF - 1], even);
            odd = o.mul_add(cols[NF][i], u, odd);
        } else {
            even = o.mul_add(cols[NF][i], u, even);
        }
        x[i] = o.add(even, odd);
    }
}

/// Steps a group of units held in the lanes (lane `l` is unit `l`, one chunk per mode, so
/// each lane's output sums run over its modes in order and need no sum across the lanes):
/// the expressions of [`step_fixed`] with per-lane inputs `u` (those in `mask` active in
/// some lane; with `unit_noise`, the noise slot's gains are 1 and it is added, its gains not
/// read), then the feeder terms from the feeders' states in the lanes (`x`, one vector per
/// feeder state). Returns the output rows in the lanes.
#[inline(always)]
pub(crate) fn step_lanes<O: Ops>(
    o: O,
    modes: usize,
    coef: &[f64],
    (u, mask, unit_noise): (&[O::V; LANE_IN], usize, bool),
    q0: &[f64],
    q: &mut [f64],
    x: &[O::V],
) -> [O::V; LANE_OUT] {
    let coef = O::vectors(coef);
    let (base, rest) = coef.split_at(modes * LANE_BASE);
    let (g, c) = rest.split_at(modes * 2 * LANE_IN);
    let base = &base.as_chunks::<LANE_BASE>().0[..modes];
    let g = g.as_chunks::<2>().0;
    let g = [&g[..modes], &g[modes..2 * modes], &g[2 * modes..3 * modes]];
    let (q0, q) = (O::vectors(q0), O::vectors_mut(q));
    let mut acc = match (mask, unit_noise) {
        (0, _) => lane_rows::<O, 0, false>(o, base, g, u, q0, q),
        (1, _) => lane_rows::<O, 1, false>(o, base, g, u, q0, q),
        (2, false) => lane_rows::<O, 2, false>(o, base, g, u, q0, q),
        (2, true) => lane_rows::<O, 2, true>(o, base, g, u, q0, q),
        (3, false) => lane_rows::<O, 3, false>(o, base, g, u, q0, q),
        (3, true) => lane_rows::<O, 3, true>(o, base, g, u, q0, q),
        (4, _) => lane_rows::<O, 4, false>(o, base, g, u, q0, q),
        (5, _) => lane_rows::<O, 5, false>(o, base, g, u, q0, q),
        (6, false) => lane_rows::<O, 6, false>(o, base, g, u, q0, q),
        (6, true) => lane_rows::<O, 6, true>(o, base, g, u, q0, q),
        (_, false) => lane_rows::<O, 7, false>(o, base, g, u, q0, q),
        (_, true) => lane_rows::<O, 7, true>(o, base, g, u, q0, q),
    };
    add_feed_vectors(o, &mut acc, c, x);
    acc
}

/// The rows of [`step_lanes`] with the inputs in `MASK` active (with `UNIT`, the noise
/// slot's gains are 1: its input is added to the real part).
#[inline(always)]
fn lane_rows<O: Ops, const MASK: usize, const UNIT: bool>(
    o: O,
    base: &[[O::V; LANE_BASE]],
    g: [&[[O::V; 2]]; LANE_IN],
    u: &[O::V; LANE_IN],
    q0: &[O::V],
    q: &mut [O::V],
) -> [O::V; LANE_OUT] {
    let mut acc = [o.splat(0.0); LANE_OUT];
    // Index loops over arrays of one mode each, all of the same length: no bounds checks.
    let (q, _) = q.as_chunks_mut::<2>();
    let n = q.len().min(base.len());
    let (q, base, q0) = (&mut q[..n], &base[..n], &q0.as_chunks::<2>().0[..n]);
    // Each input's slice by its own name: indexed through the array, they left a bounds
    // check in the loop (and the pattern fails to compile if LANE_IN changes).
    let [g0, g1, g2] = g;
    let (g0, g1, g2) = (&g0[..n], &g1[..n], &g2[..n]);
    for j in 0..n {
        let k = &base[j];
        let (xr, xi) = (q0[j][0], q0[j][1]);
        let (mr, mi) = (k[0], k[1]);
        let mut nr = o.neg_mul_add(mi, xi, o.mul(mr, xr));
        let mut ni = o.mul_add(mr, xi, o.mul(mi, xr));
        let input = |g: &[[O::V; 2]], u: O::V, (nr, ni)| {
            (o.mul_add(g[j][0], u, nr), o.mul_add(g[j][1], u, ni))
        };
        if MASK & 1 != 0 {
            (nr, ni) = input(g0, u[0], (nr, ni));
        }
        if MASK & 2 != 0 {
            if UNIT {
                nr = o.add(nr, u[1]);
            } else {
                (nr, ni) = input(g1, u[1], (nr, ni));
            }
        }
        if MASK & 4 != 0 {
            (nr, ni) = input(g2, u[2], (nr, ni));
        }
        q[j] = [nr, ni];
        for r in 0..LANE_OUT {
            acc[r] = o.add(acc[r], row(o, k[2 + 2 * r], k[3 + 2 * r], nr, ni));
        }
    }
    acc
}

/// The output rows of a group in the lanes from its state `q` ([`step_lanes`]'s sums).
#[inline(always)]
pub(crate) fn outputs_lanes<O: Ops>(
    o: O,
    modes: usize,
    coef: &[f64],
    q: &[f64],
    x: &[O::V],
) -> [O::V; LANE_OUT] {
    let coef = O::vectors(coef);
    let (base, rest) = coef.split_at(modes * LANE_BASE);
    let c = &rest[modes * 2 * LANE_IN..];
    let base = &base.as_chunks::<LANE_BASE>().0[..modes];
    let q = &O::vectors(q).as_chunks::<2>().0[..modes];
    let nx = x.len();
    let mut out = [o.splat(0.0); LANE_OUT];
    for (r, out) in out.iter_mut().enumerate() {
        let mut acc = [o.splat(0.0)];
        for (k, x) in base.iter().zip(q) {
            acc[0] = o.add(acc[0], row(o, k[2 + 2 * r], k[3 + 2 * r], x[0], x[1]));
        }
        add_feed_vectors(o, &mut acc, &c[r * nx..(r + 1) * nx], x);
        *out = acc[0];
    }
    out
}

/// Most outputs of the generic fused loop (the rig has 24 pattern outputs); beyond it, the
/// outputs are summed in a second pass (same expressions, same bits).
const MAX_GENERIC_OUT: usize = 32;

/// Most inputs of the generic loop (the rig's general asymmetry: 6 voltage patterns and 12
/// noise and 12 excess patterns).
pub(crate) const MAX_GENERIC_IN: usize = 32;

/// A block's step arguments as flat slices, for a kernel run of its own.
struct BlockStep<'a> {
    shape: Shape,
    coef: &'a [f64],
    u: &'a [f64],
    q0: &'a [f64],
    q: &'a mut [f64],
    feed: Option<Feed<'a>>,
    y: &'a mut [f64],
}

/// [`step_generic`] on the arguments, for its own call ([`Ops::run_apart`]).
struct Generic<'a>(BlockStep<'a>);

impl Kernel for Generic<'_> {
    type Output = ();
    #[inline(always)]
    fn run<O: Ops>(self, o: O) {
        let a = self.0;
        let (coef, q0, q) = (O::vectors(a.coef), O::vectors(a.q0), O::vectors_mut(a.q));
        step_generic(o, a.shape, coef, a.u, q0, q, a.feed, a.y)
    }
}

/// Any number of inputs (up to [`MAX_GENERIC_IN`]) and outputs: the same expressions, in
/// loops of run-time length.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn step_generic<O: Ops>(
    o: O,
    shape: Shape,
    coef: &[O::V],
    u: &[f64],
    q0: &[O::V],
    q: &mut [O::V],
    feed: Option<Feed>,
    y: &mut [f64],
) {
    // The active inputs on the stack (no allocation per step; the rig has at most 30).
    let mut active = [(0, o.splat(0.0)); MAX_GENERIC_IN];
    let mut n = 0;
    for (i, &ui) in u.iter().enumerate() {
        if ui != 0.0 {
            debug_assert!(
                n < MAX_GENERIC_IN,
                "more than {MAX_GENERIC_IN} active inputs"
            );
            active[n] = (shape.g(i), o.splat(ui));
            n += 1;
        }
    }
    let g = &active[..n];
    let fused = shape.outputs <= MAX_GENERIC_OUT;
    let mut acc = [o.splat(0.0); MAX_GENERIC_OUT];
    let acc = &mut acc[..shape.outputs.min(MAX_GENERIC_OUT)];
    let c0 = shape.c(0);
    for ((k, x), z) in coef
        .chunks_exact(shape.stride())
        .zip(q0.chunks_exact(2))
        .zip(q.chunks_exact_mut(2))
    {
        let (nr, ni) = advance(o, k, x, g);
        z[0] = nr;
        z[1] = ni;
        if fused {
            for (a, c) in acc.iter_mut().zip(k[c0..].chunks_exact(2)) {
                *a = o.add(*a, row(o, c[0], c[1], nr, ni));
            }
        }
    }
    if fused {
        if let Some(f) = feed {
            add_feed(o, acc, f.c, f.x);
        }
        for (yo, a) in y.iter_mut().zip(acc.iter()) {
            *yo = o.sum(*a);
        }
    } else {
        outputs_with(o, shape, O::flat(coef), O::flat(q), feed, y);
    }
}

#[cfg(test)]
mod combine_tests;
#[cfg(test)]
mod lane_tests;
#[cfg(test)]
mod tests;
