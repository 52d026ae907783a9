use rijke_model::control::design::design;
use rijke_model::control::report::complete_loop;
use rijke_model::lti::eig::{eigen, eigenvalues};
use rijke_model::rig::{network, RigParams};
use std::time::Instant;
fn main() {
    let seed: u64 = std::env::args()
        .nth(1)
        .map(|s| s.parse().unwrap())
        .unwrap_or(1);
    let mut s = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    let mut rnd = || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((s >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    };
    let nominal = RigParams::hot();
    let t = Instant::now();
    let d = design(&nominal).unwrap();
    eprintln!("design {:?}", t.elapsed());
    let mut rig = nominal.clone();
    for t in rig.tubes.iter_mut() {
        t.heat_gain *= 1.0 + 0.005 * rnd();
        t.lt *= 1.0 + 0.005 * rnd();
    }
    let net = network::build(&rig, rig.speakers.gain).unwrap();
    let t = Instant::now();
    let ev = eigenvalues(&net.ss.a).unwrap();
    eprintln!("eigenvalues 976: {:?} ({})", t.elapsed(), ev.len());
    let t = Instant::now();
    let _ = eigen(&net.ss.a).unwrap();
    eprintln!("eigen 976: {:?}", t.elapsed());
    let t = Instant::now();
    let l = complete_loop(&rig, &d).unwrap();
    eprintln!(
        "complete loop: {:?} {:?}",
        t.elapsed(),
        l.sampled.max_growth_rate
    );
}
