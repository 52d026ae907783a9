//! The annular Rijke tube: parameters, network elements, the complete network model, its
//! symmetry blocks, modal bases, and an independent exact-delay frequency-domain solve.

pub mod analysis;
pub mod annulus;
pub mod elements;
pub mod exact;
pub mod modal;
pub mod network;
pub mod params;
pub mod symmetry;

pub use params::RigParams;
