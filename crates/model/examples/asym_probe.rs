use rijke_model::plant::{Plant, PlantConfig};
use rijke_model::rig::RigParams;
use std::time::Instant;
fn main() {
    let h = 1.0 / 8192.0;
    let mut rig = RigParams::hot();
    for (k, t) in rig.tubes.iter_mut().enumerate() {
        t.heat_gain *= 1.0 + 0.005 * ((k as f64 * 1.7).sin());
    }
    for (name, rig) in [("sym", RigParams::hot()), ("asym", rig)] {
        let cfg = PlantConfig {
            rig,
            noise_rms: 1e-3,
            ..PlantConfig::default()
        };
        let t0 = Instant::now();
        let mut p = Plant::new(cfg).unwrap();
        let b = t0.elapsed();
        let n = 8192;
        let t1 = Instant::now();
        for _ in 0..n {
            p.step(&[0.01; 6], h).unwrap();
        }
        let s = t1.elapsed().as_secs_f64() / n as f64 * 1e6;
        println!(
            "{name}: build {:.0} ms, step {s:.2} us, comps {:?}",
            b.as_secs_f64() * 1e3,
            p.component_sizes()
        );
        for u in p.unit_info() {
            println!("  {:?}", u);
        }
    }
}
