//! Rigs that the bench and the profiling examples share.

use rijke_model::rig::RigParams;

/// A general asymmetry: all 12 tubes differ (heat-release gain +-0.5 %, length +-0.3 %), so
/// no symmetry splits the network (its plant has one 890-state unit).
pub fn general_asymmetry() -> RigParams {
    let mut rig = RigParams::hot();
    for (k, t) in rig.tubes.iter_mut().enumerate() {
        t.heat_gain *= 1.0 + 0.005 * ((k as f64 + 1.0) * 2.1).sin();
        t.lt *= 1.0 + 0.003 * ((k as f64 + 1.0) * 1.3).cos();
    }
    rig
}
