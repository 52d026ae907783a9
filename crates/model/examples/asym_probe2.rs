use rijke_model::plant::{Plant, PlantConfig};
use rijke_model::rig::RigParams;
use std::time::Instant;
fn main() {
    let s: f64 = std::env::args().nth(1).unwrap().parse().unwrap();
    let seed: u64 = std::env::args()
        .nth(2)
        .map(|x| x.parse().unwrap())
        .unwrap_or(1);
    let mut st = seed.wrapping_mul(0x9E3779B97F4A7C15) | 1;
    let mut rnd = || {
        st ^= st << 13;
        st ^= st >> 7;
        st ^= st << 17;
        (st >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    let mut rig = RigParams::hot();
    for t in rig.tubes.iter_mut() {
        t.heat_gain *= 1.0 + s * rnd();
    }
    let t0 = Instant::now();
    let p = Plant::new(PlantConfig {
        rig,
        ..PlantConfig::default()
    })
    .unwrap();
    println!(
        "spread {s:e} seed {seed}: build {:.0} ms {:?} {:?}",
        t0.elapsed().as_secs_f64() * 1e3,
        p.propagation(),
        p.component_sizes()
    );
}
