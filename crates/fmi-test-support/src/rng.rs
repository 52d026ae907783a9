//! The deterministic pseudo-random generator of the bounded fuzz tests.

/// xorshift64*.
pub struct Rng(pub u64);

#[allow(clippy::should_implement_trait)] // an endless generator, not an iterator
impl Rng {
    pub fn next(&mut self) -> u64 {
        let mut x = self.0;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.0 = x;
        x.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    pub fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }
    pub fn chance(&mut self, p: f64) -> bool {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64 * 1.0 < p
    }
    pub fn pick<T: Copy>(&mut self, xs: &[T]) -> T {
        xs[self.below(xs.len() as u64) as usize]
    }
    /// A "nasty" real: NaN, infinities, huge, tiny, negative, zero, plausible values.
    pub fn real(&mut self) -> f64 {
        match self.below(12) {
            0 => f64::NAN,
            1 => f64::INFINITY,
            2 => f64::NEG_INFINITY,
            3 => f64::MAX,
            4 => -1e300,
            5 => 0.0,
            6 => -0.0,
            7 => f64::MIN_POSITIVE,
            8 => (self.next() as i64) as f64 * 1e-15,
            9 => (self.below(2_000_000) as f64 - 1e6) * 1e-3,
            10 => f64::from_bits(self.next()),
            _ => self.below(1000) as f64 * 0.01,
        }
    }
}

/// The number of fuzz calls: `RIJKE_FUZZ_CALLS` if set, else `default`.
pub fn fuzz_calls(default: usize) -> usize {
    std::env::var("RIJKE_FUZZ_CALLS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}
