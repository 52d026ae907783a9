//! Builds the plant of a general asymmetric rig (all 12 tubes differ, as in the perf
//! bench's row) N times, for profilers: `perf record target/profiling/examples/asym_build 5`.

use rijke_model::plant::{Plant, PlantConfig};
use rijke_model::rig::RigParams;

fn main() -> Result<(), String> {
    let n: usize = match std::env::args().nth(1) {
        Some(s) => s
            .parse()
            .map_err(|e| format!("count = '{s}' is not a count: {e}"))?,
        None => 3,
    };
    let mut rig = RigParams::hot();
    for (k, t) in rig.tubes.iter_mut().enumerate() {
        t.heat_gain *= 1.0 + 0.005 * ((k as f64 + 1.0) * 2.1).sin();
        t.lt *= 1.0 + 0.003 * ((k as f64 + 1.0) * 1.3).cos();
    }
    let cfg = PlantConfig {
        rig,
        ..PlantConfig::default()
    };
    for _ in 0..n {
        let t = std::time::Instant::now();
        let p = Plant::new(cfg.clone())?;
        println!(
            "built in {:.1} ms, components {:?}",
            t.elapsed().as_secs_f64() * 1e3,
            p.component_sizes()
        );
    }
    Ok(())
}
