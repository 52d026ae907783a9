use rijke_model::lti::eig::eigenvalues;
use rijke_model::plant::exact::Propagator;
use rijke_model::rig::{network, RigParams};
use std::time::Instant;
#[allow(deprecated)]
fn main() {
    let ftz = std::env::args().nth(1).is_some();
    if ftz {
        unsafe {
            use std::arch::x86_64::*;
            _mm_setcsr(_mm_getcsr() | 0x8040);
        }
    }
    let mut one = RigParams::hot();
    one.tubes[0].lt *= 1.01;
    let mut two = one.clone();
    two.tubes[7].xg *= 0.98;
    let net = network::build(&two, two.speakers.gain).unwrap();
    let p = Propagator::undiscretised(&net);
    let (_, a, _) = p.components().next().unwrap();
    let mut small = 0usize;
    let mut minabs = f64::INFINITY;
    for v in a.iter() {
        if *v != 0.0 {
            minabs = minabs.min(v.abs());
            if v.abs() < 1e-300 {
                small += 1;
            }
        }
    }
    eprintln!(
        "{} states; min |a| = {minabs:e}, subnormal-ish {small}, ftz {ftz}",
        a.nrows()
    );
    let t = Instant::now();
    let r = eigenvalues(a);
    eprintln!("  eigenvalues: {:?} ok={}", t.elapsed(), r.is_ok());
}
