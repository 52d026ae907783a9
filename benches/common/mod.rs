//! Helpers shared by the bench binaries (and the fmpy test): each binary uses a part.
#![allow(dead_code)]

use std::time::{Duration, Instant};

/// Median wall time of `runs` calls of `f`.
pub fn median<F: FnMut()>(runs: usize, mut f: F) -> Duration {
    let mut t: Vec<Duration> = (0..runs)
        .map(|_| {
            let s = Instant::now();
            f();
            s.elapsed()
        })
        .collect();
    t.sort();
    t[runs / 2]
}

/// The Python with numpy, scipy and fmpy: `RIJKE_PYTHON`, else the project's `.venv`
/// (`scripts/python-env.sh`), else `python3`.
pub fn python() -> String {
    if let Ok(p) = std::env::var("RIJKE_PYTHON") {
        return p;
    }
    let venv = concat!(env!("CARGO_MANIFEST_DIR"), "/.venv/bin/python");
    if std::path::Path::new(venv).exists() {
        venv.into()
    } else {
        "python3".into()
    }
}
