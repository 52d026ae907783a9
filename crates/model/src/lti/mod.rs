//! A small linear time-invariant systems toolkit on nalgebra (faer for big eigenproblems).

pub mod balred;
pub mod c2d;
pub mod connect;
pub mod eig;
pub mod expm;
pub mod freq;
pub mod lyap;
pub mod minreal;
pub mod pade;
pub mod riccati;
pub mod sparse;
pub mod ss;

pub use ss::StateSpace;
