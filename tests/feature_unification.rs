//! Packaging the FMUs (`cargo build --release -p annular-rijke-fmu -p modal-lqg-fmu`) must not
//! compile the dependency tree a second time: every crate the FMUs share with the CLI's
//! build (`cargo run --release`) and the test build (`cargo test --workspace --release`) must
//! get the same features, which `crates/unify-features` arranges. This compares the three
//! resolutions with `cargo tree` (a dependency update that adds a feature fails it, naming
//! the crate and the features to add there).

use std::collections::{BTreeMap, BTreeSet};
use std::process::Command;

type Features = BTreeMap<String, BTreeSet<String>>;

fn tree(args: &[&str]) -> Features {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let out = Command::new(cargo)
        .args(["tree", "--prefix", "none", "-f", "{p}|{f}"])
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("cargo tree");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let mut m = Features::new();
    for line in String::from_utf8_lossy(&out.stdout).lines() {
        let Some((p, f)) = line.split_once('|') else {
            continue;
        };
        // "name vX.Y.Z (path) (*)" -> "name vX.Y.Z"
        let key: String = p.split_whitespace().take(2).collect::<Vec<_>>().join(" ");
        let f = f.trim_end_matches(" (*)");
        m.entry(key)
            .or_default()
            .extend(f.split(',').filter(|s| !s.is_empty()).map(String::from));
    }
    m
}

#[test]
fn fmu_packaging_reuses_the_cli_and_test_builds() {
    let cli = tree(&["-p", "rijke", "-e", "normal,build"]);
    let fmu = tree(&[
        "-p",
        "annular-rijke-fmu",
        "-p",
        "modal-lqg-fmu",
        "-e",
        "normal,build",
    ]);
    let all = tree(&["--workspace", "-e", "normal,build,dev"]);
    assert!(
        fmu.len() > 50 && cli.len() > fmu.len(),
        "{} {}",
        fmu.len(),
        cli.len()
    );
    let mut problems = Vec::new();
    for (name, (set, other)) in [("FMU packaging", (&fmu, &all)), ("cargo run", (&cli, &all))] {
        for (k, f) in set {
            let full = &other[k];
            if f != full {
                problems.push(format!(
                    "{name}: {k} lacks {:?} (add them in crates/unify-features)",
                    full.difference(f).collect::<Vec<_>>()
                ));
            }
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}
