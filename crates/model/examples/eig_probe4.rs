use nalgebra::DMatrix;
use rijke_model::plant::exact::Propagator;
use rijke_model::rig::{network, RigParams};
use std::time::Instant;
fn main() {
    let mut one = RigParams::hot();
    one.tubes[0].lt *= 1.01;
    let mut two = one.clone();
    two.tubes[7].xg *= 0.98;
    let net = network::build(&two, two.speakers.gain).unwrap();
    let p = Propagator::undiscretised(&net);
    let (_, a, own) = p.components().next().unwrap();
    let sub: DMatrix<f64> = a.select_rows(own).select_columns(own);
    for (name, m) in [("890 own", sub), ("932", a.clone())] {
        let t = Instant::now();
        let s = nalgebra::linalg::Schur::try_new(
            m.clone(),
            1e-15 * 0.0 + f64::EPSILON,
            100 * m.nrows(),
        );
        eprintln!(
            "{name}: nalgebra schur (Q,T) {:?} ok={}",
            t.elapsed(),
            s.is_some()
        );
        let t = Instant::now();
        let e = m
            .clone()
            .try_schur(f64::EPSILON, 100 * m.nrows())
            .map(|s| s.complex_eigenvalues());
        eprintln!(
            "{name}: nalgebra eigenvalues {:?} ok={}",
            t.elapsed(),
            e.is_some()
        );
    }
}
