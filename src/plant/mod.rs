//! The time-domain plant: the exact linear network plus heat-release saturation and noise.

pub mod config;
pub mod exact;
pub mod initial;
pub mod noise;
pub mod sim;

pub use config::PlantConfig;
pub use sim::{Plant, PlantState};
