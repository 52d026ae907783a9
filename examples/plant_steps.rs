//! A loop of plant steps for profilers (the linear regime of the perf bench's doStep row:
//! the open-loop plant is unstable and saturates within seconds, so it restarts from its
//! initial state every simulated second):
//! `cargo build --profile profiling --example plant_steps`, then for example
//! `RIJKE_SIMD=avx2 valgrind --tool=callgrind target/profiling/examples/plant_steps 10000`
//! (instructions per step, the same on a loaded host; valgrind runs no AVX-512) or
//! `perf record target/profiling/examples/plant_steps 1000000`.

use rijke_model::plant::{Plant, PlantConfig};

fn main() -> Result<(), String> {
    let steps: usize = match std::env::args().nth(1) {
        Some(s) => s
            .parse()
            .map_err(|e| format!("steps = '{s}' is not a count: {e}"))?,
        None => 20_000,
    };
    let mut plant = Plant::new(PlantConfig {
        u_sat: 1e6, // no saturation: the linear regime
        ..PlantConfig::default()
    })?;
    let start = plant.state();
    let t = std::time::Instant::now();
    for k in 0..steps {
        if k % 8192 == 8191 {
            plant.restore(&start)?;
        }
        plant.step(&[0.0; 6], 1.0 / 8192.0)?;
    }
    println!(
        "{steps} steps, {:.3} us per step ({:?} kernels)",
        t.elapsed().as_secs_f64() * 1e6 / steps as f64,
        plant.isa()
    );
    Ok(())
}
