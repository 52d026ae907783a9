//! Deterministic Gaussian white noise, one independent stream value per tube per sample.

use rand_distr::{Distribution, StandardNormal};
use rand_xoshiro::rand_core::SeedableRng;
use rand_xoshiro::Xoshiro256PlusPlus;
use serde::{Deserialize, Serialize};

/// The noise generator and the sample it currently holds.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Noise {
    rng: Xoshiro256PlusPlus,
    rms: f64,
    /// Index of the held sample (`floor(t / noise_dt)`), `None` before the first.
    index: Option<u64>,
    pub value: Vec<f64>,
}

impl Noise {
    pub fn new(seed: u64, rms: f64, channels: usize) -> Self {
        Noise {
            rng: Xoshiro256PlusPlus::seed_from_u64(seed),
            rms,
            index: None,
            value: vec![0.0; channels],
        }
    }

    /// Becomes a copy of `other` without reallocating (for per-step snapshots).
    pub fn copy_from(&mut self, other: &Noise) {
        self.rng = other.rng.clone();
        self.rms = other.rms;
        self.index = other.index;
        self.value.clone_from(&other.value);
    }

    pub fn set_rms(&mut self, rms: f64) {
        self.rms = rms;
    }

    /// Makes `value` the sample with index `k`, drawing every sample up to it in order so that
    /// the sequence does not depend on how time was stepped.
    pub fn advance_to(&mut self, k: u64) {
        loop {
            match self.index {
                Some(i) if i >= k => return,
                _ => {}
            }
            for v in self.value.iter_mut() {
                let z: f64 = StandardNormal.sample(&mut self.rng);
                *v = self.rms * z;
            }
            self.index = Some(self.index.map_or(0, |i| i + 1));
        }
    }
}
