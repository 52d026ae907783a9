//! The instruction set of the plant's kernels, chosen once per process at run time.
//!
//! The FMU binaries are built for the x86-64 baseline (SSE2) so that one file runs on every
//! x86-64 machine; the kernels are compiled for every level here and dispatched through
//! `pulp` (no `unsafe` here): AVX-512 (pulp's `V4`, 8 lanes, FMA), AVX2 + FMA (`V3`, 4
//! lanes) or SSE2 (`wide::f64x4` as two SSE2 halves, separate multiply and add: the
//! portable path, also the only one on other architectures).
//!
//! Every plant of a process uses [`Isa::selected`]: the best level of the CPU, or the one
//! named by the environment variable `RIJKE_SIMD` (`sse2`, `avx2`, `avx512`; a level the
//! CPU lacks falls back to the best one below it). The choice is read once and cached.
//! Fused multiply-adds round differently from a multiply and an add, so results differ
//! between levels in the last bits; on one machine every process (an FMU in any importer,
//! the master, an in-process run) picks the same level and so computes the same bits.

use serde::Serialize;
use std::sync::OnceLock;
use wide::f64x8;

/// The environment variable that forces an instruction set.
pub const ENV: &str = "RIJKE_SIMD";

/// An instruction-set level of the kernels (ordered: a later one is wider).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
pub enum Isa {
    /// SSE2 (two 128-bit halves of a 4-lane vector, no FMA): every x86-64, and the
    /// portable fallback elsewhere.
    Sse2,
    /// AVX2 + FMA, 4 lanes.
    Avx2,
    /// AVX-512 (F, BW, CD, DQ, VL) + FMA, 8 lanes.
    Avx512,
}

impl Isa {
    /// Every level, narrowest first.
    pub const ALL: [Isa; 3] = [Isa::Sse2, Isa::Avx2, Isa::Avx512];

    /// The name `RIJKE_SIMD` accepts.
    pub fn name(self) -> &'static str {
        match self {
            Isa::Sse2 => "sse2",
            Isa::Avx2 => "avx2",
            Isa::Avx512 => "avx512",
        }
    }

    /// The level with this name (case-insensitive, surrounding blanks ignored).
    pub fn parse(s: &str) -> Option<Isa> {
        let s = s.trim();
        Isa::ALL
            .into_iter()
            .find(|i| i.name().eq_ignore_ascii_case(s))
    }

    /// Doubles per SIMD vector, which is also the packing width of the kernels' data (a lane
    /// group that would fill only half of them is packed at [`Isa::half_lanes`]).
    pub fn lanes(self) -> usize {
        match self {
            Isa::Sse2 | Isa::Avx2 => 4,
            Isa::Avx512 => 8,
        }
    }

    /// The narrower width this level also runs, with the same rounding (fused
    /// multiply-adds), for data that would fill only half its vectors: AVX-512's 4-lane
    /// (AVX2) vectors.
    pub fn half_lanes(self) -> Option<usize> {
        (self == Isa::Avx512).then_some(4)
    }

    /// Whether this level fuses multiply-adds (one rounding instead of two).
    pub fn fused(self) -> bool {
        self != Isa::Sse2
    }

    /// Whether this CPU (and this build's target) runs the level.
    pub fn is_available(self) -> bool {
        self.token().is_some()
    }

    /// The levels this CPU runs, narrowest first.
    pub fn available() -> Vec<Isa> {
        Isa::ALL.into_iter().filter(|i| i.is_available()).collect()
    }

    /// The widest level this CPU runs.
    pub fn best() -> Isa {
        Isa::choose(None)
    }

    /// The level of this process: `RIJKE_SIMD` if set, else the best (detected once).
    pub fn selected() -> Isa {
        static SELECTED: OnceLock<Isa> = OnceLock::new();
        *SELECTED.get_or_init(|| {
            let request = std::env::var(ENV).ok();
            if let Some(r) = &request {
                if Isa::parse(r).is_none() {
                    eprintln!(
                        "{ENV}={r:?} is not one of sse2, avx2, avx512: using {}",
                        Isa::best().name()
                    );
                }
            }
            Isa::choose(request.as_deref())
        })
    }

    /// The level for a request (a `RIJKE_SIMD` value): the requested one if available, else
    /// the best available one below it; the best without a (valid) request.
    pub fn choose(request: Option<&str>) -> Isa {
        let cap = request.and_then(Isa::parse).unwrap_or(Isa::Avx512);
        Isa::ALL
            .into_iter()
            .rev()
            .find(|&i| i <= cap && i.is_available())
            .unwrap_or(Isa::Sse2)
    }

    /// The proof that the CPU has the level, for the kernels' dispatch.
    pub(crate) fn token(self) -> Option<Token> {
        match self {
            Isa::Sse2 => Some(Token::Sse2),
            #[cfg(target_arch = "x86_64")]
            Isa::Avx2 => pulp::x86::V3::try_new().map(Token::V3),
            #[cfg(target_arch = "x86_64")]
            Isa::Avx512 => pulp::x86::V4::try_new().map(Token::V4),
            #[cfg(not(target_arch = "x86_64"))]
            _ => None,
        }
    }
}

/// A level that this CPU has been checked to run (detected once, then copied along).
#[derive(Clone, Copy, Debug)]
pub(crate) enum Token {
    Sse2,
    #[cfg(target_arch = "x86_64")]
    V3(pulp::x86::V3),
    #[cfg(target_arch = "x86_64")]
    V4(pulp::x86::V4),
}

impl Token {
    pub(crate) fn isa(self) -> Isa {
        match self {
            Token::Sse2 => Isa::Sse2,
            #[cfg(target_arch = "x86_64")]
            Token::V3(_) => Isa::Avx2,
            #[cfg(target_arch = "x86_64")]
            Token::V4(_) => Isa::Avx512,
        }
    }

    /// The level of [`Isa::half_lanes`]: AVX-512's AVX2 + FMA subset.
    pub(crate) fn half(self) -> Option<HalfToken> {
        match self {
            #[cfg(target_arch = "x86_64")]
            Token::V4(s) => Some(HalfToken(*s)),
            _ => None,
        }
    }

    /// Runs `op` with the level's vector operations (compiled for its target features).
    #[inline(always)]
    pub(crate) fn run<Op: Kernel>(self, op: Op) -> Op::Output {
        match self {
            Token::Sse2 => op.run(Sse2),
            #[cfg(target_arch = "x86_64")]
            Token::V3(s) => pulp::Simd::vectorize(s, Fma(op)),
            #[cfg(target_arch = "x86_64")]
            Token::V4(s) => pulp::Simd::vectorize(s, Fma(op)),
        }
    }
}

/// A level's half width ([`Token::half`]), for the few kernels whose data fill only half
/// its vectors. Its own call into its own target-feature context, not inlined operations in
/// the caller's: a second copy of a kernel inlined into the step's pass made the pass of
/// every level slower (callgrind, AVX2: 13 % more instructions per step).
#[derive(Clone, Copy, Debug)]
pub(crate) struct HalfToken(#[cfg(target_arch = "x86_64")] pulp::x86::V3);

impl HalfToken {
    pub(crate) fn run<Op: Kernel>(self, op: Op) -> Op::Output {
        #[cfg(target_arch = "x86_64")]
        return pulp::Simd::vectorize(self.0, Fma(op));
        #[cfg(not(target_arch = "x86_64"))]
        {
            drop(op);
            unreachable!("no half width on this architecture")
        }
    }
}

/// A computation written once over [`Ops`], run by [`Token::run`] for each level.
pub(crate) trait Kernel {
    type Output;
    fn run<O: Ops>(self, o: O) -> Self::Output;
}

/// pulp's entry point into a target-feature context, forwarding to the kernel.
struct Fma<K>(K);

impl<K: Kernel> pulp::WithSimd for Fma<K> {
    type Output = K::Output;
    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, simd: S) -> K::Output {
        self.0.run(Pulp(simd))
    }
}

/// The vector operations the kernels use. `mul_add(a, b, c)` is `a b + c` and
/// `neg_mul_add(a, b, c)` is `c - a b`: fused (one rounding) where the level has FMA, a
/// multiply then an add otherwise.
pub(crate) trait Ops: Copy {
    type V: Copy;
    const LANES: usize;
    fn splat(self, x: f64) -> Self::V;
    fn add(self, a: Self::V, b: Self::V) -> Self::V;
    fn mul(self, a: Self::V, b: Self::V) -> Self::V;
    fn mul_add(self, a: Self::V, b: Self::V, c: Self::V) -> Self::V;
    fn neg_mul_add(self, a: Self::V, b: Self::V, c: Self::V) -> Self::V;
    /// The packed data as vectors (`s.len()` a multiple of the lanes, `s` from [`Packed`]).
    fn vectors(s: &[f64]) -> &[Self::V];
    fn vectors_mut(s: &mut [f64]) -> &mut [Self::V];
    fn flat(v: &[Self::V]) -> &[f64];
    fn lanes(v: &Self::V) -> &[f64];

    /// The sum of the lanes in the level's fixed order, the same in every kernel that sums
    /// the same quantity: SSE2 `(a0 + a1) + (a2 + a3)` (each half, then the halves); the
    /// wider levels fold the upper half onto the lower one until one lane is left
    /// ([`fold_halves`]; in registers, no shuffles through memory).
    fn sum(self, v: Self::V) -> f64;

    /// Runs `k` at this level in a call of its own, not inlined into the caller (for paths
    /// a hot caller rarely or never takes, whose code would otherwise weigh on its frame).
    fn run_apart<K: Kernel>(self, k: K) -> K::Output;
}

/// `a0 + a2, a1 + a3`, then their sum (4 lanes); 8 lanes: `a_i + a_(i+4)` first.
#[inline(always)]
fn fold_halves(a: &[f64]) -> f64 {
    match *a {
        [a0, a1, a2, a3] => (a0 + a2) + (a1 + a3),
        [a0, a1, a2, a3, a4, a5, a6, a7] => {
            let (b0, b1, b2, b3) = (a0 + a4, a1 + a5, a2 + a6, a3 + a7);
            (b0 + b2) + (b1 + b3)
        }
        _ => unreachable!("4 or 8 lanes"),
    }
}

/// The baseline: `wide::f64x4` (two SSE2 halves on x86-64), no FMA.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Sse2;

impl Ops for Sse2 {
    type V = wide::f64x4;
    const LANES: usize = 4;
    #[inline(always)]
    fn splat(self, x: f64) -> Self::V {
        wide::f64x4::splat(x)
    }
    #[inline(always)]
    fn add(self, a: Self::V, b: Self::V) -> Self::V {
        a + b
    }
    #[inline(always)]
    fn mul(self, a: Self::V, b: Self::V) -> Self::V {
        a * b
    }
    #[inline(always)]
    fn mul_add(self, a: Self::V, b: Self::V, c: Self::V) -> Self::V {
        a * b + c
    }
    #[inline(always)]
    fn neg_mul_add(self, a: Self::V, b: Self::V, c: Self::V) -> Self::V {
        c - a * b
    }
    #[inline(always)]
    fn vectors(s: &[f64]) -> &[Self::V] {
        bytemuck::cast_slice(s)
    }
    #[inline(always)]
    fn vectors_mut(s: &mut [f64]) -> &mut [Self::V] {
        bytemuck::cast_slice_mut(s)
    }
    #[inline(always)]
    fn flat(v: &[Self::V]) -> &[f64] {
        bytemuck::cast_slice(v)
    }
    #[inline(always)]
    fn lanes(v: &Self::V) -> &[f64] {
        v.as_array()
    }
    #[inline(always)]
    fn sum(self, v: Self::V) -> f64 {
        let a = v.as_array();
        (a[0] + a[1]) + (a[2] + a[3])
    }
    #[inline(never)]
    fn run_apart<K: Kernel>(self, k: K) -> K::Output {
        k.run(self)
    }
}

/// A pulp level (AVX2 + FMA or AVX-512), inside its target-feature context.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Pulp<S>(S);

impl<S: pulp::Simd> Ops for Pulp<S> {
    type V = S::f64s;
    const LANES: usize = S::F64_LANES;
    #[inline(always)]
    fn splat(self, x: f64) -> Self::V {
        self.0.splat_f64s(x)
    }
    #[inline(always)]
    fn add(self, a: Self::V, b: Self::V) -> Self::V {
        self.0.add_f64s(a, b)
    }
    #[inline(always)]
    fn mul(self, a: Self::V, b: Self::V) -> Self::V {
        self.0.mul_f64s(a, b)
    }
    #[inline(always)]
    fn mul_add(self, a: Self::V, b: Self::V, c: Self::V) -> Self::V {
        self.0.mul_add_f64s(a, b, c)
    }
    #[inline(always)]
    fn neg_mul_add(self, a: Self::V, b: Self::V, c: Self::V) -> Self::V {
        self.0.negate_mul_add_f64s(a, b, c)
    }
    #[inline(always)]
    fn vectors(s: &[f64]) -> &[Self::V] {
        let (v, rest) = S::as_simd_f64s(s);
        debug_assert!(rest.is_empty());
        v
    }
    #[inline(always)]
    fn vectors_mut(s: &mut [f64]) -> &mut [Self::V] {
        let (v, rest) = S::as_mut_simd_f64s(s);
        debug_assert!(rest.is_empty());
        v
    }
    #[inline(always)]
    fn flat(v: &[Self::V]) -> &[f64] {
        bytemuck::cast_slice(v)
    }
    #[inline(always)]
    fn lanes(v: &Self::V) -> &[f64] {
        bytemuck::cast_slice(std::slice::from_ref(v))
    }
    #[inline(always)]
    fn sum(self, v: Self::V) -> f64 {
        fold_halves(Self::lanes(&v))
    }
    /// Enters the level's target-feature context anew, from a function without it (so
    /// the caller cannot inline it).
    #[inline(never)]
    fn run_apart<K: Kernel>(self, k: K) -> K::Output {
        pulp::Simd::vectorize(self.0, Fma(k))
    }
}

/// Doubles in 64-byte aligned storage (a cache line, one AVX-512 vector), so that no vector
/// load of the kernels straddles two cache lines.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct Packed {
    data: Vec<f64x8>,
    len: usize,
}

impl Packed {
    pub(crate) fn zeros(len: usize) -> Packed {
        Packed {
            data: vec![f64x8::ZERO; len.div_ceil(8)],
            len,
        }
    }
    pub(crate) fn len(&self) -> usize {
        self.len
    }
    pub(crate) fn as_slice(&self) -> &[f64] {
        &bytemuck::cast_slice::<f64x8, f64>(&self.data)[..self.len]
    }
    pub(crate) fn as_mut_slice(&mut self) -> &mut [f64] {
        &mut bytemuck::cast_slice_mut::<f64x8, f64>(&mut self.data)[..self.len]
    }
}

/// What a level sustains on this machine, measured with the vector operations the kernels
/// use (for the performance bench's limit: FMA where the kernels fuse, the same dispatch).
pub mod throughput {
    use super::{Isa, Kernel, Ops, Packed};
    use std::time::Instant;

    /// Multiply-add throughput with `C` independent chains, GFLOP/s (2 flop per lane and
    /// multiply-add, fused or not).
    struct MulAdd<const C: usize>(u64);

    impl<const C: usize> Kernel for MulAdd<C> {
        type Output = f64;
        #[inline(always)]
        fn run<O: Ops>(self, o: O) -> f64 {
            let n = self.0;
            let mut acc = [o.splat(1.0); C];
            let (m, a) = (o.splat(0.999_999_9), o.splat(1e-9));
            let t = Instant::now();
            for _ in 0..n {
                for x in acc.iter_mut() {
                    *x = o.mul_add(*x, m, a);
                }
            }
            let s: f64 = acc.iter().map(|x| o.sum(*x)).sum();
            std::hint::black_box(s);
            (n * (C * O::LANES * 2) as u64) as f64 / t.elapsed().as_secs_f64() * 1e-9
        }
    }

    /// The best multiply-add rate of a level over chain counts 4 to 16 (whether latency or
    /// throughput limits depends on the count) and `tries` repetitions, GFLOP/s; `None`
    /// if the CPU lacks the level.
    pub fn mul_add_gflops(isa: Isa, tries: usize) -> Option<f64> {
        let t = isa.token()?;
        let n = 10_000_000 / isa.lanes() as u64;
        let best = (0..tries)
            .flat_map(|_| {
                [
                    t.run(MulAdd::<4>(n)),
                    t.run(MulAdd::<6>(n)),
                    t.run(MulAdd::<8>(n)),
                    t.run(MulAdd::<12>(n)),
                    t.run(MulAdd::<16>(n)),
                ]
            })
            .fold(0.0, f64::max);
        Some(best)
    }

    /// Sums the vectors of `data` into `C` accumulators (a read of `data` that the compiler
    /// cannot drop), forwards or backwards; returns the vectors read.
    #[inline(always)]
    fn accumulate<O: Ops, const C: usize>(
        o: O,
        data: &Packed,
        backwards: bool,
        acc: &mut [O::V; C],
    ) -> usize {
        let v = O::vectors(std::hint::black_box(data).as_slice());
        if backwards {
            sum_into(o, v.chunks_exact(C).rev(), acc);
        } else {
            sum_into(o, v.chunks_exact(C), acc);
        }
        v.len() / C * C
    }

    /// Read bandwidth over a working set with `C` accumulators, in alternate directions as
    /// the step's passes run (a working set a little larger than the L1 cache, read
    /// forwards on every pass, misses on every line: each miss evicts the line read next),
    /// GB/s.
    struct Read<'a, const C: usize>(&'a Packed, usize);

    impl<const C: usize> Kernel for Read<'_, C> {
        type Output = f64;
        #[inline(always)]
        fn run<O: Ops>(self, o: O) -> f64 {
            let (data, reps) = (self.0, self.1);
            let mut acc = [o.splat(0.0); C];
            let t = Instant::now();
            let mut vectors = 0;
            for r in 0..reps {
                vectors += accumulate(o, data, r % 2 == 1, &mut acc);
            }
            let s: f64 = acc.iter().map(|x| o.sum(*x)).sum();
            std::hint::black_box(s);
            (vectors * O::LANES * 8) as f64 / t.elapsed().as_secs_f64() * 1e-9
        }
    }

    /// The best read bandwidth of a level over a working set of `bytes` (cache-resident
    /// like a step's data), with 4 or 8 accumulators and `tries` repetitions, GB/s.
    pub fn read_gbps(isa: Isa, bytes: usize, tries: usize) -> Option<f64> {
        let t = isa.token()?;
        let per = 8 * isa.lanes();
        let data = Packed::zeros(bytes.div_ceil(per).max(8) * isa.lanes());
        let reps = (2_000_000_000 / bytes.max(1)).max(1);
        let best = (0..tries)
            .flat_map(|_| [t.run(Read::<4>(&data, reps)), t.run(Read::<8>(&data, reps))])
            .fold(0.0, f64::max);
        Some(best)
    }

    /// A step's memory traffic without its arithmetic: one pass reading `coef` and a state
    /// buffer, writing the other (the buffers swapped each pass, as the step swaps its
    /// states), in alternate directions as the step's passes run (each pass starts on the
    /// lines the last one ended on, which are still cached). Returns seconds per pass.
    struct Traffic<'a, const C: usize> {
        coef: &'a Packed,
        states: [&'a mut Packed; 2],
        reps: usize,
    }

    impl<const C: usize> Kernel for Traffic<'_, C> {
        type Output = f64;
        #[inline(always)]
        fn run<O: Ops>(self, o: O) -> f64 {
            let [a, b] = self.states;
            let mut acc = [o.splat(0.0); C];
            let one = o.splat(1.0);
            let t = Instant::now();
            for r in 0..self.reps {
                let (src, dst) = if r % 2 == 0 {
                    (&*a, &mut *b)
                } else {
                    (&*b, &mut *a)
                };
                let dst = O::vectors_mut(std::hint::black_box(dst).as_mut_slice());
                let src = O::vectors(src.as_slice());
                if r % 2 == 0 {
                    accumulate(o, self.coef, false, &mut acc);
                    for (d, s) in dst.iter_mut().zip(src) {
                        *d = o.add(*s, one);
                    }
                } else {
                    for (d, s) in dst.iter_mut().zip(src).rev() {
                        *d = o.add(*s, one);
                    }
                    accumulate(o, self.coef, true, &mut acc);
                }
            }
            let s: f64 = acc.iter().map(|x| o.sum(*x)).sum();
            std::hint::black_box((s, &a, &b));
            t.elapsed().as_secs_f64() / self.reps as f64
        }
    }

    /// Adds chunks of `C` vectors into `C` accumulators.
    #[inline(always)]
    fn sum_into<'a, O: Ops + 'a, const C: usize>(
        o: O,
        chunks: impl Iterator<Item = &'a [O::V]>,
        acc: &mut [O::V; C],
    ) {
        for c in chunks {
            for (a, x) in acc.iter_mut().zip(c) {
                *a = o.add(*a, *x);
            }
        }
    }

    /// The least time of a level for a step's traffic: reading `read` bytes, of which
    /// `state` are the state, and writing `state` bytes into the other state buffer (the
    /// buffers swapped each pass), over `tries` repetitions; seconds. `None` if the CPU
    /// lacks the level.
    pub fn traffic_seconds(isa: Isa, read: usize, state: usize, tries: usize) -> Option<f64> {
        let t = isa.token()?;
        let per = 8 * isa.lanes();
        let vectors = |bytes: usize| bytes.div_ceil(per).max(4) * isa.lanes();
        let coef = Packed::zeros(vectors(read.saturating_sub(state)));
        let (mut a, mut b) = (Packed::zeros(vectors(state)), Packed::zeros(vectors(state)));
        let reps = (2_000_000_000 / (read + state).max(1)).max(2);
        let best = (0..tries)
            .map(|_| {
                let four = t.run(Traffic::<4> {
                    coef: &coef,
                    states: [&mut a, &mut b],
                    reps,
                });
                let eight = t.run(Traffic::<8> {
                    coef: &coef,
                    states: [&mut a, &mut b],
                    reps,
                });
                four.min(eight)
            })
            .fold(f64::INFINITY, f64::min);
        Some(best)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_parse_back_and_requests_fall_back_to_an_available_level() {
        for i in Isa::ALL {
            assert_eq!(Isa::parse(i.name()), Some(i));
            assert_eq!(
                Isa::parse(&format!(" {} ", i.name().to_uppercase())),
                Some(i)
            );
        }
        assert_eq!(Isa::parse("avx"), None);
        assert!(Isa::Sse2.is_available(), "the baseline always runs");
        let avail = Isa::available();
        let best = *avail.last().unwrap();
        assert_eq!(Isa::best(), best);
        assert_eq!(Isa::choose(None), best);
        assert_eq!(Isa::choose(Some("bogus")), best);
        for i in Isa::ALL {
            let c = Isa::choose(Some(i.name()));
            assert!(c.is_available() && c <= i);
            if i.is_available() {
                assert_eq!(c, i);
            }
        }
        for i in avail {
            assert_eq!(i.token().map(Token::isa), Some(i));
        }
    }

    #[test]
    fn packed_storage_is_aligned_for_every_level() {
        for n in [0, 1, 7, 8, 9, 100] {
            let mut p = Packed::zeros(n);
            assert_eq!(p.as_slice().len(), n);
            assert_eq!(p.as_slice().as_ptr() as usize % 64, 0);
            p.as_mut_slice().fill(1.5);
            assert!(p.as_slice().iter().all(|&v| v == 1.5));
        }
    }
}
