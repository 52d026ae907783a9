//! Two independent FMI tools from other projects check the FMUs: the FMU Compliance Checker
//! (FMI 2.0: 0 warnings and 0 errors on both FMUs) and Reference-FMUs' `fmusim` (all four
//! FMUs as Co-Simulation: the plant against the library plant, the controllers driven from
//! an input CSV of a closed loop against our master, and every FMU continued from a
//! serialized FMU state exactly as an uninterrupted run).
//!
//! The tools are found in `$RIJKE_FMI_PEERS`, `../shared/tools/fmi-peers/` or on `PATH`
//! (fmusim needs Debian's libxml2, libminizip1 and libsundials-cvode6). Where they are
//! missing the tests say so and pass, unless `RIJKE_REQUIRE_PEERS=1` (set by CI).

use rijke::package::Packaged;
use rijke_master::{CosimConfig, Simulation};
use rijke_model::plant::{Plant, PlantConfig};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

const H: f64 = 1.0 / 8192.0;

fn packaged() -> &'static Packaged {
    static FMUS: OnceLock<Packaged> = OnceLock::new();
    FMUS.get_or_init(|| {
        let dir = rijke::package::target_dir().join("fmu-test-peers");
        rijke::package::package_all(&dir).expect("packaging the FMUs")
    })
}

/// The tool `name`, or `None` (with a note) where it is not installed.
fn tool(name: &str) -> Option<PathBuf> {
    let mut dirs: Vec<PathBuf> = Vec::new();
    if let Some(d) = std::env::var_os("RIJKE_FMI_PEERS") {
        dirs.push(d.into());
    }
    dirs.push(Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/tools/fmi-peers"));
    if let Some(path) = std::env::var_os("PATH") {
        dirs.extend(std::env::split_paths(&path));
    }
    let found = dirs.into_iter().map(|d| d.join(name)).find(|p| p.is_file());
    if found.is_none() {
        let msg = format!("{name} not found ($RIJKE_FMI_PEERS, ../shared/tools/fmi-peers, PATH)");
        assert!(
            std::env::var_os("RIJKE_REQUIRE_PEERS").is_none(),
            "{msg}, and RIJKE_REQUIRE_PEERS is set"
        );
        eprintln!("skipped: {msg}");
    }
    found
}

fn run(cmd: &mut Command) -> (String, String) {
    let out = cmd.output().expect("run the tool");
    let (o, e) = (
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    );
    assert!(
        out.status.success(),
        "{cmd:?} failed ({}):\n{o}\n{e}",
        out.status
    );
    (o, e)
}

/// The number before `label` in the checker's summary ("0 Error(s)").
fn count_before(text: &str, label: &str) -> Option<usize> {
    let i = text.find(label)?;
    text[..i].split_whitespace().last()?.parse().ok()
}

#[test]
fn fmu_compliance_checker_reports_nothing_on_both_fmi2_fmus() {
    let Some(check) = tool("fmuCheck.linux64") else {
        return;
    };
    for fmu in &packaged().fmi2 {
        let (o, e) = run(Command::new(&check)
            .args(["-h", &H.to_string(), "-s", "0.5", "-o", "/dev/null"])
            .arg(fmu));
        let text = format!("{o}{e}");
        let summary = &text[text.find("Checker reported").expect("a summary")..];
        assert_eq!(
            count_before(summary, "Warning(s)"),
            Some(0),
            "{}: {summary}",
            fmu.display()
        );
        assert_eq!(
            count_before(summary, "Error(s)"),
            Some(0),
            "{}: {summary}",
            fmu.display()
        );
        println!("{}: {}", fmu.display(), summary.replace('\n', " "));
    }
}

/// One fmusim CSV: the header and the rows, each value split into its numbers (an FMI 3.0
/// array cell holds its elements separated by spaces).
struct Csv {
    header: Vec<String>,
    rows: Vec<Vec<Vec<f64>>>,
    text: Vec<String>,
}

fn read_csv(path: &Path) -> Csv {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines
        .next()
        .unwrap()
        .split(',')
        .map(|s| s.trim_matches('"').to_string())
        .collect();
    let mut rows = Vec::new();
    let mut raw = Vec::new();
    for l in lines {
        raw.push(l.to_string());
        rows.push(
            l.split(',')
                .map(|c| c.split_whitespace().map(|x| x.parse().unwrap()).collect())
                .collect(),
        );
    }
    Csv {
        header,
        rows,
        text: raw,
    }
}

impl Csv {
    /// Column `name` (FMI 2.0 `p_mic[3]`, FMI 3.0 element 2 of `p_mic`).
    fn column(&self, name: &str) -> Vec<f64> {
        if let Some(j) = self.header.iter().position(|h| h == name) {
            return self.rows.iter().map(|r| r[j][0]).collect();
        }
        let (base, idx) = name[..name.len() - 1].split_once('[').unwrap();
        let k: usize = idx.parse().unwrap();
        let j = self.header.iter().position(|h| h == base).unwrap();
        self.rows.iter().map(|r| r[j][k - 1]).collect()
    }
}

/// `%.16g` (fmusim's output format) keeps 16 significant digits.
fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-15 * a.abs().max(b.abs()) + 1e-300
}

fn fmusim(sim: &Path, fmu: &Path, args: &[&str], out: &Path) -> Csv {
    run(Command::new(sim)
        .args([
            "--interface-type",
            "cs",
            "--output-interval",
            &H.to_string(),
        ])
        .args(args)
        .arg("--output-file")
        .arg(out)
        .arg(fmu));
    read_csv(out)
}

fn scratch(name: &str) -> PathBuf {
    let d = rijke::package::target_dir().join("peers-scratch");
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

/// A 0.25 s run, the same from 0 to 0.125 s saving the FMU state, and the continuation from
/// that state: the continuation's rows equal the uninterrupted run's, text for text.
fn continues_from_a_serialized_state(sim: &Path, fmu: &Path, tag: &str, extra: &[&str]) {
    let state = scratch(&format!("{tag}.state"));
    let full = fmusim(
        sim,
        fmu,
        &[&["--stop-time", "0.25"], extra].concat(),
        &scratch(&format!("{tag}-full.csv")),
    );
    let st = state.to_str().unwrap();
    fmusim(
        sim,
        fmu,
        &[
            &["--stop-time", "0.125", "--final-fmu-state-file", st],
            extra,
        ]
        .concat(),
        &scratch(&format!("{tag}-first.csv")),
    );
    let rest = fmusim(
        sim,
        fmu,
        &[
            &[
                "--start-time",
                "0.125",
                "--stop-time",
                "0.25",
                "--initial-fmu-state-file",
                st,
            ],
            extra,
        ]
        .concat(),
        &scratch(&format!("{tag}-rest.csv")),
    );
    let offset = full.text.len() - rest.text.len();
    assert!(rest.text.len() > 1000, "{tag}: {} rows", rest.text.len());
    // The first row of the continuation is the restored state at 0.125 s.
    for (k, line) in rest.text.iter().enumerate() {
        assert_eq!(
            line,
            &full.text[offset + k],
            "{tag}: row {k} after the restore"
        );
    }
    println!(
        "{tag}: {} rows continued identically from the state file",
        rest.text.len()
    );
}

#[test]
fn fmusim_simulates_both_plants_like_the_library_and_continues_from_a_state() {
    let Some(sim) = tool("fmusim") else {
        return;
    };
    let mut lib = Plant::new(PlantConfig::default()).unwrap();
    let mut expect = vec![lib.p_mic()[2]];
    for _ in 0..2048 {
        lib.step(&[0.0; 6], H).unwrap();
        expect.push(lib.p_mic()[2]);
    }
    for (fmu, tag) in [
        (&packaged().fmi2[0], "plant2"),
        (&packaged().fmi3[0], "plant3"),
    ] {
        let csv = fmusim(
            &sim,
            fmu,
            &["--stop-time", "0.25"],
            &scratch(&format!("{tag}.csv")),
        );
        let p3 = csv.column("p_mic[3]");
        assert_eq!(p3.len(), expect.len(), "{tag}");
        for (k, (a, b)) in p3.iter().zip(&expect).enumerate() {
            assert!(
                close(*a, *b),
                "{tag}: p_mic[3] at row {k}: fmusim {a}, library {b}"
            );
        }
        continues_from_a_serialized_state(&sim, fmu, tag, &[]);
    }
}

#[test]
fn fmusim_drives_both_controllers_from_an_input_csv_like_our_master() {
    let Some(sim) = tool("fmusim") else {
        return;
    };
    // The closed loop through our master, every controller on from t = 0.
    let mut cfg = CosimConfig::new(0.25, H);
    let pm: Vec<String> = (1..=12).map(|k| format!("ModalLQG.p_mic[{k}]")).collect();
    let va: Vec<String> = (1..=6).map(|k| format!("ModalLQG.v_act[{k}]")).collect();
    cfg.record = Some(pm.iter().chain(&va).cloned().collect());
    let p = packaged();
    let mut s = Simulation::from_files(&[&p.fmi2[0], &p.fmi2[1]], cfg).unwrap();
    let res = s.run_to_results().unwrap();
    // Inputs of the controller as fmusim reads them (exact decimal forms).
    let write = |path: &Path, v3: bool| {
        let mut t = String::from("time");
        if v3 {
            t.push_str(",p_mic");
        } else {
            for k in 1..=12 {
                t.push_str(&format!(",p_mic[{k}]"));
            }
        }
        t.push('\n');
        for (time, row) in res.time.iter().zip(&res.rows) {
            t.push_str(&format!("{time:?}"));
            let cells: Vec<String> = row[..12].iter().map(|x| format!("{x:?}")).collect();
            if v3 {
                t.push_str(&format!(",{}", cells.join(" ")));
            } else {
                t.push_str(&format!(",{}", cells.join(",")));
            }
            t.push('\n');
        }
        std::fs::write(path, t).unwrap();
    };
    for (fmu, v3, tag) in [(&p.fmi2[1], false, "ctrl2"), (&p.fmi3[1], true, "ctrl3")] {
        let input = scratch(&format!("{tag}-in.csv"));
        write(&input, v3);
        let inp = input.to_str().unwrap();
        let csv = fmusim(
            &sim,
            fmu,
            &["--stop-time", "0.25", "--input-file", inp],
            &scratch(&format!("{tag}.csv")),
        );
        for j in 1..=6 {
            let got = csv.column(&format!("v_act[{j}]"));
            let want = res.column(&format!("ModalLQG.v_act[{j}]")).unwrap();
            assert_eq!(got.len(), want.len(), "{tag}");
            for (k, (a, b)) in got.iter().zip(&want).enumerate() {
                assert!(
                    close(*a, *b),
                    "{tag}: v_act[{j}] at row {k}: fmusim {a}, master {b}"
                );
            }
            assert!(
                want.iter().any(|x| x.abs() > 1e-5),
                "{tag}: the controller acts"
            );
        }
        continues_from_a_serialized_state(&sim, fmu, tag, &["--input-file", inp]);
    }
}
