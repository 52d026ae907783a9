//! Builds the plant of a general asymmetric rig (all 12 tubes differ, as in the perf
//! bench's row) N times, for profilers: `perf record target/profiling/examples/asym_build 5`.

use rijke::experiment::rigs::general_asymmetry;
use rijke_model::plant::{Plant, PlantConfig};

fn main() -> Result<(), String> {
    let n: usize = match std::env::args().nth(1) {
        Some(s) => s
            .parse()
            .map_err(|e| format!("count = '{s}' is not a count: {e}"))?,
        None => 3,
    };
    let cfg = PlantConfig {
        rig: general_asymmetry(),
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
