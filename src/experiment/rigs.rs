//! Rigs that the bench and the profiling examples share.

use rijke_model::rig::params::N_TUBES;
use rijke_model::rig::RigParams;

/// The general asymmetry's relative per-tube deviations (tube k's value is
/// `nominal (1 + d[k])`): heat-release gain +-0.5 %, length +-0.3 %. In this form a study
/// sample (`rijke sample`'s `deviations`) takes them.
pub fn general_deviations() -> ([f64; N_TUBES], [f64; N_TUBES]) {
    let at = |k: usize| k as f64 + 1.0;
    (
        std::array::from_fn(|k| 0.005 * (at(k) * 2.1).sin()),
        std::array::from_fn(|k| 0.003 * (at(k) * 1.3).cos()),
    )
}

/// A general asymmetry: all 12 tubes differ ([`general_deviations`]), so no symmetry splits
/// the network (its plant has one 890-state unit).
pub fn general_asymmetry() -> RigParams {
    let (heat_gain, lt) = general_deviations();
    let mut rig = RigParams::hot();
    for (k, t) in rig.tubes.iter_mut().enumerate() {
        t.heat_gain *= 1.0 + heat_gain[k];
        t.lt *= 1.0 + lt[k];
    }
    rig
}
