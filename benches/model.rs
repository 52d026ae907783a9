//! Model build and eigenvalue timings, with numpy.linalg.eigvals on the same exported matrix
//! run from this process as the baseline. Run: `cargo bench --bench model`.

use rijke_model::lti::eig::eigenvalues;
use rijke_model::rig::symmetry::eigenvalues_by_symmetry;
use rijke_model::rig::{network, RigParams};
use std::io::Write;
use std::process::Command;
use std::time::Duration;
mod common;
use common::{median, python};

fn main() {
    let p = RigParams::hot();
    let build = median(21, || {
        network::build(&p, 400.0).unwrap();
    });
    let net = network::build(&p, 400.0).unwrap();
    let blocks = median(11, || {
        eigenvalues_by_symmetry(&p).unwrap();
    });
    let full = median(5, || {
        eigenvalues(&net.ss.a).unwrap();
    });

    // The same matrix for numpy, as raw little-endian f64, row-major.
    let dir = std::env::temp_dir().join(format!("rijke-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("a.f64");
    let mut f = std::fs::File::create(&path).unwrap();
    let n = net.ss.order();
    for i in 0..n {
        for j in 0..n {
            f.write_all(&net.ss.a[(i, j)].to_le_bytes()).unwrap();
        }
    }
    drop(f);
    let script = format!(
        "import numpy as np, time\na = np.fromfile(r'{}', dtype='<f8').reshape({n}, {n})\n\
         ts = []\nfor _ in range(5):\n    t = time.perf_counter(); np.linalg.eigvals(a); ts.append(time.perf_counter() - t)\n\
         print(sorted(ts)[2])",
        path.display()
    );
    // The machine sets OPENBLAS_CORETYPE/L2_SIZE for old OpenBLAS builds; they slow a current
    // numpy, so the baseline runs without them (its best case).
    let out = Command::new(python())
        .arg("-c")
        .arg(&script)
        .env_remove("OPENBLAS_CORETYPE")
        .env_remove("OPENBLAS_L2_SIZE")
        .output();
    let numpy = match out {
        Ok(o) if o.status.success() => String::from_utf8_lossy(&o.stdout)
            .trim()
            .parse::<f64>()
            .ok(),
        _ => None,
    };
    std::fs::remove_dir_all(&dir).ok();

    println!(
        "{:<44} {:>12} {:>14}",
        "task (median)", "time", "vs numpy eig"
    );
    let row = |name: &str, d: Duration| {
        let ratio = numpy
            .map(|t| format!("{:.1}x faster", t / d.as_secs_f64()))
            .unwrap_or("-".into());
        println!("{name:<44} {:>10.2} ms {ratio:>14}", d.as_secs_f64() * 1e3);
    };
    row("build the 976-state model", build);
    row("976 eigenvalues via the 12 symmetry blocks", blocks);
    row("976 eigenvalues of the full matrix (faer)", full);
    match numpy {
        Some(t) => println!(
            "{:<44} {:>10.2} ms {:>14}",
            "numpy.linalg.eigvals, same matrix",
            t * 1e3,
            "1.0x"
        ),
        None => println!("numpy baseline unavailable (run scripts/python-env.sh)"),
    }
}
