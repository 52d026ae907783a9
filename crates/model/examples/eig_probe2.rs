use nalgebra::DMatrix;
use rijke_model::lti::eig::eigenvalues;
use rijke_model::plant::exact::Propagator;
use rijke_model::rig::{network, RigParams};
use std::time::Instant;
fn balance(a: &DMatrix<f64>) -> DMatrix<f64> {
    let n = a.nrows();
    let mut b = a.clone();
    let mut converged = false;
    while !converged {
        converged = true;
        for i in 0..n {
            let mut c = 0.0;
            let mut r = 0.0;
            for j in 0..n {
                if j != i {
                    c += b[(j, i)].abs();
                    r += b[(i, j)].abs();
                }
            }
            if c == 0.0 || r == 0.0 {
                continue;
            }
            let s = c + r;
            let mut f = 1.0;
            let (mut cc, mut rr) = (c, r);
            while cc < rr / 2.0 {
                cc *= 2.0;
                rr /= 2.0;
                f *= 2.0;
            }
            while cc >= rr * 2.0 {
                cc /= 2.0;
                rr *= 2.0;
                f /= 2.0;
            }
            if (cc + rr) < 0.95 * s {
                converged = false;
                for j in 0..n {
                    b[(i, j)] /= f;
                    b[(j, i)] *= f;
                }
            }
        }
    }
    b
}
fn main() {
    let mut one = RigParams::hot();
    one.tubes[0].lt *= 1.01;
    let mut two = one.clone();
    two.tubes[7].xg *= 0.98;
    let net = network::build(&two, two.speakers.gain).unwrap();
    let p = Propagator::undiscretised(&net);
    for (off, a, own) in p.components() {
        eprintln!("comp at {off}: {} states, own {}", a.nrows(), own.len());
        if a.nrows() > 500 {
            let t = Instant::now();
            let b = balance(a);
            eprintln!(
                "  balance: {:?} norm {:.3e} -> {:.3e}",
                t.elapsed(),
                a.norm(),
                b.norm()
            );
            let t = Instant::now();
            let r = eigenvalues(&b);
            eprintln!("  eigenvalues balanced: {:?} ok={}", t.elapsed(), r.is_ok());
        }
    }
}
