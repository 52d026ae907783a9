use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::evd::{self, ComputeEigenvectors, EvdParams};
use faer::{Auto, Mat, Par, Spec};
use nalgebra::DMatrix;
use rijke_model::plant::exact::Propagator;
use rijke_model::rig::{network, RigParams};
use std::time::Instant;
fn run(a: &DMatrix<f64>, thr: usize, vecs: bool) -> bool {
    let n = a.nrows();
    let m = Mat::from_fn(n, n, |i, j| a[(i, j)]);
    let mut params: EvdParams = <EvdParams as Auto<f64>>::auto();
    params.schur.blocking_threshold = thr;
    let spec: Spec<EvdParams, f64> = Spec::new(params);
    let cv = if vecs {
        ComputeEigenvectors::Yes
    } else {
        ComputeEigenvectors::No
    };
    let mut buf = MemBuffer::new(evd::evd_scratch::<f64>(
        n,
        ComputeEigenvectors::No,
        cv,
        Par::Seq,
        spec,
    ));
    let stack = MemStack::new(&mut buf);
    let mut s_re = faer::diag::Diag::<f64>::zeros(n);
    let mut s_im = faer::diag::Diag::<f64>::zeros(n);
    let mut u = Mat::<f64>::zeros(n, n);
    let r = evd::evd_real(
        m.as_ref(),
        s_re.as_mut(),
        s_im.as_mut(),
        None,
        if vecs { Some(u.as_mut()) } else { None },
        Par::Seq,
        stack,
        spec,
    );
    r.is_ok()
}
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
    let which: String = std::env::args().nth(1).unwrap_or("890".into());
    let thr: usize = std::env::args()
        .nth(2)
        .map(|s| s.parse().unwrap())
        .unwrap_or(75);
    let mut one = RigParams::hot();
    one.tubes[0].lt *= 1.01;
    let mut two = one.clone();
    two.tubes[7].xg *= 0.98;
    let net = network::build(&two, two.speakers.gain).unwrap();
    let p = Propagator::undiscretised(&net);
    let (_, a, own) = p.components().next().unwrap();
    let m = if which == "890" {
        a.select_rows(own).select_columns(own)
    } else {
        a.clone()
    };
    let m = if std::env::var_os("BAL").is_some() {
        balance(&m)
    } else {
        m
    };
    if thr == 0 {
        for vecs in [false, true] {
            let t = Instant::now();
            let ok = run_c(&m, vecs);
            eprintln!("{which} complex vecs {vecs}: {:?} ok={ok}", t.elapsed());
        }
        return;
    }
    for vecs in [false, true] {
        let t = Instant::now();
        let ok = run(&m, thr, vecs);
        eprintln!("{which} thr {thr} vecs {vecs}: {:?} ok={ok}", t.elapsed());
    }
}
pub fn run_c(a: &DMatrix<f64>, vecs: bool) -> bool {
    use faer::c64;
    let n = a.nrows();
    let m = Mat::<c64>::from_fn(n, n, |i, j| c64::new(a[(i, j)], 0.0));
    let params: EvdParams = <EvdParams as Auto<c64>>::auto();
    let spec: Spec<EvdParams, c64> = Spec::new(params);
    let cv = if vecs {
        ComputeEigenvectors::Yes
    } else {
        ComputeEigenvectors::No
    };
    let mut buf = MemBuffer::new(evd::evd_scratch::<c64>(
        n,
        ComputeEigenvectors::No,
        cv,
        Par::Seq,
        spec,
    ));
    let stack = MemStack::new(&mut buf);
    let mut s = faer::diag::Diag::<c64>::zeros(n);
    let mut u = Mat::<c64>::zeros(n, n);
    evd::evd_cplx(
        m.as_ref(),
        s.as_mut(),
        None,
        if vecs { Some(u.as_mut()) } else { None },
        Par::Seq,
        stack,
        spec,
    )
    .is_ok()
}
