//! The time-domain plant: the exact linear network plus heat-release saturation and noise.

mod channels;
pub mod config;
pub mod exact;
pub mod fast;
pub mod initial;
mod kernel;
pub mod modes;
pub mod noise;
pub mod sim;
pub mod simd;

pub use config::{PlantConfig, Propagation};
pub use sim::{Plant, PlantState};
