//! Tests of the co-simulation master with the toy low-pass FMU (`fmus/toy_lowpass`):
//! `y' = (u - y)/tau`, integrated exactly over each step with `u` held.
//!
//! The toy's shared library is built on demand with `cargo build -p rijke-fmu-toy-lowpass`
//! (same cargo, same target directory) and packaged with `rijke_fmi_export::package::write_fmu`
//! and the checked-in `modelDescription.xml`.
#![cfg(target_os = "linux")]

use rijke_master::{
    Connection, CosimConfig, Error, Fmu, InstanceOptions, LogRecord, Simulation, StartValue, Value,
};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, OnceLock};

/// `target/<profile>` of this test binary.
fn profile_dir() -> PathBuf {
    let exe = std::env::current_exe().unwrap();
    exe.parent().unwrap().parent().unwrap().to_path_buf()
}

/// Build the toy FMU's shared library once and package it as `toy_lowpass.fmu`.
fn toy_fmu() -> &'static Path {
    static FMU: OnceLock<PathBuf> = OnceLock::new();
    FMU.get_or_init(|| {
        let profile = profile_dir();
        let target = profile.parent().unwrap();
        let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
        let mut cmd = std::process::Command::new(cargo);
        cmd.args(["build", "-p", "rijke-fmu-toy-lowpass", "--lib"])
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .env("CARGO_TARGET_DIR", target);
        if profile.file_name().unwrap() != "debug" {
            cmd.args(["--profile", profile.file_name().unwrap().to_str().unwrap()]);
        }
        let status = cmd.status().expect("run cargo build");
        assert!(
            status.success(),
            "cargo build -p rijke-fmu-toy-lowpass failed"
        );
        let so = profile.join("libtoy_lowpass.so");
        let xml = std::fs::read_to_string(
            Path::new(env!("CARGO_MANIFEST_DIR")).join("fmus/toy_lowpass/modelDescription.xml"),
        )
        .unwrap();
        let out = profile.join("master-tests").join("toy_lowpass.fmu");
        std::fs::create_dir_all(out.parent().unwrap()).unwrap();
        rijke_fmi_export::package::write_fmu(
            rijke_fmi_export::package::FmiVersion::V2,
            &out,
            "toy_lowpass",
            &xml,
            &so,
            &[("README.txt".into(), b"toy\n".to_vec())],
            "<html></html>",
        )
        .unwrap();
        out
    })
}

/// A copy of the toy FMU called `<name>.fmu` in `dir`.
fn toy_copy(dir: &Path, name: &str) -> PathBuf {
    let p = dir.join(format!("{name}.fmu"));
    std::fs::copy(toy_fmu(), &p).unwrap();
    p
}

fn starts(list: &[&str]) -> Vec<StartValue> {
    list.iter().map(|s| StartValue::parse(s).unwrap()).collect()
}

#[test]
fn single_fmu_matches_the_exact_solution() {
    let tau = 0.3;
    let h = 0.01;
    let mut cfg = CosimConfig::new(2.0, h);
    cfg.start_values = starts(&["u=1", &format!("toy_lowpass.tau={tau}")]);
    cfg.record = Some(vec!["y".into(), "toy_lowpass.steps".into()]);
    let mut sim = Simulation::from_files(&[toy_fmu()], cfg).unwrap();
    assert_eq!(sim.instances()[0].name(), "toy_lowpass");
    assert!(sim.connections().is_empty());
    let res = sim.run_to_results().unwrap();
    assert_eq!(res.names, ["y", "toy_lowpass.steps"]);
    assert_eq!(res.time.len(), 201);
    let y = res.column("y").unwrap();
    let steps = res.column("toy_lowpass.steps").unwrap();
    for (k, (&t, &yk)) in res.time.iter().zip(&y).enumerate() {
        assert!((t - k as f64 * h).abs() < 1e-12, "t[{k}] = {t}");
        let exact = 1.0 - (-t / tau).exp();
        assert!(
            (yk - exact).abs() < 1e-12,
            "t = {t}: y = {yk}, exact {exact}"
        );
        assert_eq!(steps[k], k as f64);
    }
    assert_eq!(*res.time.last().unwrap(), 2.0);
}

#[test]
fn two_fmus_chained_with_one_step_jacobi_delay() {
    let dir = tempfile::tempdir().unwrap();
    let a = toy_copy(dir.path(), "A");
    let b = toy_copy(dir.path(), "B");
    let (tau_a, tau_b, h, n) = (0.2, 0.5, 0.01, 150);
    let mut cfg = CosimConfig::new(n as f64 * h, h);
    cfg.start_values = starts(&[
        "A.u=1",
        &format!("A.tau={tau_a}"),
        &format!("B.tau={tau_b}"),
    ]);
    cfg.connections = vec![Connection::parse("A.y->B.u").unwrap()];
    cfg.record = Some(vec!["A.y".into(), "B.u".into(), "B.y".into()]);
    let mut sim = Simulation::from_files(&[a.as_path(), b.as_path()], cfg).unwrap();
    let names: Vec<&str> = sim.instances().iter().map(|i| i.name()).collect();
    assert_eq!(names, ["A", "B"], "identifiers clash: file stems");
    assert_eq!(
        sim.connections().len(),
        1,
        "no by-name match between the toys"
    );
    let res = sim.run_to_results().unwrap();
    assert_eq!(res.time.len(), n + 1);
    let (ya, ub, yb) = (
        res.column("A.y").unwrap(),
        res.column("B.u").unwrap(),
        res.column("B.y").unwrap(),
    );
    // Analytic discrete cascade: B sees A's output of the previous communication point.
    let (aa, ab) = ((-h / tau_a).exp(), (-h / tau_b).exp());
    let (mut ya_k, mut yb_k) = (0.0f64, 0.0f64);
    for k in 0..=n {
        assert!(
            (ya[k] - ya_k).abs() < 1e-12,
            "k = {k}: A.y {} vs {ya_k}",
            ya[k]
        );
        assert!(
            (yb[k] - yb_k).abs() < 1e-12,
            "k = {k}: B.y {} vs {yb_k}",
            yb[k]
        );
        assert_eq!(ub[k], ya[k], "B.u = A.y at the same communication point");
        let u_b = ya_k;
        ya_k = 1.0 + (ya_k - 1.0) * aa;
        yb_k = u_b + (yb_k - u_b) * ab;
    }
}

#[test]
fn out_of_range_start_value_names_fmu_function_and_message() {
    let mut cfg = CosimConfig::new(1.0, 0.1);
    cfg.start_values = starts(&["toy_lowpass.tau=-1"]);
    let mut sim = Simulation::from_files(&[toy_fmu()], cfg).unwrap();
    let e = sim.run_to_results().unwrap_err();
    let s = e.to_string();
    assert!(
        matches!(
            e,
            Error::Fmi {
                function: "fmi2SetReal",
                ..
            }
        ),
        "{s}"
    );
    assert!(
        s.starts_with("toy_lowpass: fmi2SetReal failed at t = 0: "),
        "{s}"
    );
    assert!(
        s.contains("tau"),
        "the FMU's message is part of the error: {s}"
    );
}

#[test]
fn do_step_failure_names_instance_and_time() {
    let dir = tempfile::tempdir().unwrap();
    let a = toy_copy(dir.path(), "A");
    let b = toy_copy(dir.path(), "B");
    // A.y_gain[2] = 2 A.y approaches 2e12; B rejects inputs above 1e12 in its DoStep.
    let (tau, h) = (0.1, 0.01);
    let mut cfg = CosimConfig::new(1.0, h);
    cfg.start_values = starts(&["A.u=1e12", &format!("A.tau={tau}")]);
    cfg.connections = vec![Connection::parse("A.y_gain[2]->B.u").unwrap()];
    let mut sim = Simulation::from_files(&[a.as_path(), b.as_path()], cfg).unwrap();
    let s = sim.run_to_results().unwrap_err().to_string();
    let k = (0..)
        .find(|&k| 2e12 * (1.0 - (-(k as f64) * h / tau).exp()) > 1e12)
        .unwrap();
    assert!(k > 1);
    let prefix = format!("B: fmi2DoStep failed at t = {}: ", k as f64 * h);
    assert!(s.starts_with(&prefix), "{s}\nexpected {prefix}");
    assert!(s.contains("outside the physical range"), "{s}");
}

#[test]
fn bad_arguments_are_named() {
    let dir = tempfile::tempdir().unwrap();
    let a = toy_copy(dir.path(), "A");
    let b = toy_copy(dir.path(), "B");
    let files = [a.as_path(), b.as_path()];
    let err = |f: &dyn Fn(&mut CosimConfig)| {
        let mut cfg = CosimConfig::new(1.0, 0.1);
        f(&mut cfg);
        Simulation::from_files(&files, cfg).unwrap_err().to_string()
    };
    let e = err(&|c| c.connections = vec![Connection::parse("A.q->B.u").unwrap()]);
    assert_eq!(e, "connection 'A.q->B.u': A has no variable q");
    let e = err(&|c| c.connections = vec![Connection::parse("C.y->B.u").unwrap()]);
    assert!(e.contains("no FMU instance C (instances: A, B)"), "{e}");
    let e = err(&|c| c.connections = vec![Connection::parse("A.u->B.u").unwrap()]);
    assert!(e.contains("A.u is not an output"), "{e}");
    let e = err(&|c| c.start_values = starts(&["tau=2"]));
    assert!(e.contains("ambiguous") && e.contains("A.tau, B.tau"), "{e}");
    let e = err(&|c| c.start_values = starts(&["A.tau=abc"]));
    assert!(e.contains("'abc' is not a Real value"), "{e}");
    let e = err(&|c| c.record = Some(vec!["A.label".into()]));
    assert!(e.contains("String variables cannot be recorded"), "{e}");
    let e = err(&|c| c.step = -0.5);
    assert!(e.contains("step size -0.5"), "{e}");
}

#[test]
fn archive_errors_are_clear_and_the_temp_dir_goes_away() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("missing.fmu");
    let e = Fmu::open(&missing).unwrap_err().to_string();
    assert!(
        e.contains("cannot open FMU") && e.contains("missing.fmu"),
        "{e}"
    );

    let garbage = dir.path().join("garbage.fmu");
    std::fs::write(&garbage, b"this is not a zip archive").unwrap();
    let e = Fmu::open(&garbage).unwrap_err().to_string();
    assert!(
        e.contains("garbage.fmu") && e.contains("not a valid FMU (zip) archive"),
        "{e}"
    );

    let write_zip = |path: &Path, entries: &[(&str, &[u8])]| {
        let mut z = zip::ZipWriter::new(std::fs::File::create(path).unwrap());
        for (name, data) in entries {
            z.start_file(*name, zip::write::SimpleFileOptions::default())
                .unwrap();
            z.write_all(data).unwrap();
        }
        z.finish().unwrap();
    };
    let no_md = dir.path().join("no_md.fmu");
    write_zip(&no_md, &[("resources/x.txt", b"x")]);
    let e = Fmu::open(&no_md).unwrap_err().to_string();
    assert!(
        e.contains("no_md.fmu") && e.contains("no modelDescription.xml"),
        "{e}"
    );

    let xml = std::fs::read(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("fmus/toy_lowpass/modelDescription.xml"),
    )
    .unwrap();
    let no_bin = dir.path().join("no_bin.fmu");
    write_zip(&no_bin, &[("modelDescription.xml", &xml)]);
    let e = Fmu::open(&no_bin).unwrap_err().to_string();
    assert!(e.contains("binaries/linux64/toy_lowpass.so"), "{e}");

    let bad_bin = dir.path().join("bad_bin.fmu");
    write_zip(
        &bad_bin,
        &[
            ("modelDescription.xml", &xml),
            ("binaries/linux64/toy_lowpass.so", b"not an ELF file"),
        ],
    );
    let e = Fmu::open(&bad_bin).unwrap_err().to_string();
    assert!(e.contains("cannot load the FMU's shared library"), "{e}");

    let bad_md = dir.path().join("bad_md.fmu");
    write_zip(
        &bad_md,
        &[(
            "modelDescription.xml",
            b"<fmiModelDescription fmiVersion=\"1.0\"/>",
        )],
    );
    let e = Fmu::open(&bad_md).unwrap_err().to_string();
    assert!(
        e.contains("bad_md.fmu") && e.contains("modelDescription.xml"),
        "{e}"
    );

    // The unpacked directory lives as long as the FMU or one of its instances.
    let fmu = Fmu::open(toy_fmu()).unwrap();
    let unpacked = fmu.archive().dir().to_path_buf();
    assert!(unpacked.join("modelDescription.xml").is_file());
    assert!(unpacked.join("resources/README.txt").is_file());
    let inst = fmu.instantiate("t", InstanceOptions::default()).unwrap();
    drop(fmu);
    assert!(unpacked.is_dir(), "the instance keeps the archive alive");
    drop(inst);
    assert!(!unpacked.exists(), "{} not removed", unpacked.display());
}

/// The binary is stored (every load unpacks it; inflating the plant's cost 22 ms of its
/// start-up), byte for byte the library built; the text entries are deflated.
#[test]
fn the_binary_is_stored_and_the_text_deflated() {
    use std::io::Read;
    let mut z = zip::ZipArchive::new(std::fs::File::open(toy_fmu()).unwrap()).unwrap();
    let mut bin = z.by_name("binaries/linux64/toy_lowpass.so").unwrap();
    assert_eq!(bin.compression(), zip::CompressionMethod::Stored);
    assert_eq!(bin.compressed_size(), bin.size());
    let mut data = Vec::new();
    bin.read_to_end(&mut data).unwrap();
    drop(bin);
    assert_eq!(
        data,
        std::fs::read(profile_dir().join("libtoy_lowpass.so")).unwrap()
    );
    for name in ["modelDescription.xml", "documentation/index.html"] {
        let e = z.by_name(name).unwrap();
        assert_eq!(e.compression(), zip::CompressionMethod::Deflated, "{name}");
    }
}

#[test]
fn logger_forwards_messages_with_the_resource_location() {
    let log: Arc<Mutex<Vec<LogRecord>>> = Arc::default();
    let sink_log = Arc::clone(&log);
    let fmu = Fmu::open(toy_fmu()).unwrap();
    let inst = fmu
        .instantiate(
            "logged",
            InstanceOptions {
                logging_on: true,
                sink: Some(Arc::new(move |r: &LogRecord| {
                    sink_log.lock().unwrap().push(r.clone())
                })),
            },
        )
        .unwrap();
    let resources = fmu.archive().resources_dir();
    drop(inst);
    {
        let log = log.lock().unwrap();
        let hit = log
            .iter()
            .find(|r| r.message.contains("instantiated, resources"))
            .unwrap_or_else(|| panic!("{log:#?}"));
        assert_eq!(hit.instance, "logged");
        assert_eq!(hit.category, "logModel");
        assert!(hit.message.contains(resources.to_str().unwrap()), "{hit:?}");
    }
    // A panicking sink must not unwind into the FMU.
    let fmu2 = Fmu::open(toy_fmu()).unwrap();
    let mut quiet = fmu2
        .instantiate(
            "panicky",
            InstanceOptions {
                logging_on: true,
                sink: Some(Arc::new(|_: &LogRecord| panic!("sink panics"))),
            },
        )
        .unwrap();
    quiet.setup_experiment(None, 0.0, None).unwrap();
    quiet.enter_initialization_mode().unwrap();
    quiet.exit_initialization_mode().unwrap();
    quiet.do_step(0.0, 0.1).unwrap();
}

#[test]
fn fmu_state_round_trip_through_the_master_api() {
    let fmu = Fmu::open(toy_fmu()).unwrap();
    let mut i = fmu.instantiate("s", InstanceOptions::default()).unwrap();
    i.setup_experiment(None, 0.0, None).unwrap();
    i.set("tau", &Value::Real(0.2)).unwrap();
    i.enter_initialization_mode().unwrap();
    i.exit_initialization_mode().unwrap();
    let y = i.variable("y").unwrap().value_reference;
    let u = i.variable("u").unwrap().value_reference;
    let h = 0.01;
    let run = |i: &mut rijke_master::Instance, k0: usize, n: usize| -> Vec<(f64, f64, i32)> {
        (k0..k0 + n)
            .map(|k| {
                let t = k as f64 * h;
                i.set_real(&[u], &[(7.0 * t).sin()]).unwrap();
                i.do_step(t, h).unwrap();
                let steps = match i.get("steps").unwrap() {
                    Value::Integer(s) => s,
                    v => panic!("{v:?}"),
                };
                (i.time(), i.get_real(&[y]).unwrap()[0], steps)
            })
            .collect()
    };
    run(&mut i, 0, 10);
    let s = i.get_state().unwrap();
    assert!((s.time().unwrap() - 10.0 * h).abs() < 1e-15);
    let first = run(&mut i, 10, 20);
    i.set_state(&s).unwrap();
    assert!((i.time() - 10.0 * h).abs() < 1e-15);
    let second = run(&mut i, 10, 20);
    assert_eq!(first, second);
    // Serialized and deserialized: the same again.
    let bytes = i.serialize_state(&s).unwrap();
    assert!(!bytes.is_empty());
    let s2 = i.deserialize_state(&bytes).unwrap();
    i.set_state(&s2).unwrap();
    let third = run(&mut i, 10, 20);
    assert_eq!(first, third);
    i.free_state(s).unwrap();
    i.free_state(s2).unwrap();
    // A corrupted blob is an error naming the function.
    let mut bad = bytes.clone();
    let last = bad.len() - 1;
    bad[last] ^= 0xff;
    let e = i.deserialize_state(&bad).unwrap_err().to_string();
    assert!(
        e.starts_with("s: fmi2DeSerializeFMUstate failed at t = "),
        "{e}"
    );
    // A state of another instance is refused.
    let mut other = fmu.instantiate("o", InstanceOptions::default()).unwrap();
    other.setup_experiment(None, 0.0, None).unwrap();
    other.enter_initialization_mode().unwrap();
    other.exit_initialization_mode().unwrap();
    let so = other.get_state().unwrap();
    assert!(i
        .set_state(&so)
        .unwrap_err()
        .to_string()
        .contains("another instance"));
}

#[test]
fn simulation_state_round_trip() {
    let dir = tempfile::tempdir().unwrap();
    let a = toy_copy(dir.path(), "A");
    let b = toy_copy(dir.path(), "B");
    let mut cfg = CosimConfig::new(1.0, 0.01);
    cfg.start_values = starts(&["A.u=1"]);
    cfg.connections = vec![Connection::parse("A.y->B.u").unwrap()];
    let mut sim = Simulation::from_files(&[a.as_path(), b.as_path()], cfg).unwrap();
    for _ in 0..30 {
        sim.step().unwrap();
    }
    let saved = sim.save_state().unwrap();
    let trace = |sim: &mut Simulation| {
        let mut rows = Vec::new();
        for _ in 0..40 {
            sim.step().unwrap();
            let mut row = Vec::new();
            sim.record_into(&mut row).unwrap();
            rows.push((sim.time(), row));
        }
        rows
    };
    let first = trace(&mut sim);
    sim.restore_state(&saved).unwrap();
    assert_eq!(sim.step_index(), 30);
    let second = trace(&mut sim);
    assert_eq!(first, second);
    sim.free_state(saved).unwrap();
}

#[test]
fn csv_has_a_time_header_and_one_row_per_communication_point() {
    let mut cfg = CosimConfig::new(0.5, 0.05);
    cfg.start_values = starts(&["u=2"]);
    let mut sim = Simulation::from_files(&[toy_fmu()], cfg).unwrap();
    let mut out = Vec::new();
    let mut seen = Vec::new();
    sim.run_to_csv(&mut out, Some(&mut |p| seen.push(p.step)))
        .unwrap();
    let text = String::from_utf8(out).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(
        lines[0],
        "time,toy_lowpass.y,toy_lowpass.steps,toy_lowpass.y_gain[1],toy_lowpass.y_gain[2]"
    );
    assert_eq!(lines.len(), 1 + 11);
    assert_eq!(seen, (0..=10).collect::<Vec<_>>());
    for (k, line) in lines[1..].iter().enumerate() {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        assert_eq!(v.len(), 5);
        assert!((v[0] - 0.05 * k as f64).abs() < 1e-12, "{line}");
        assert_eq!(v[2], k as f64);
        assert_eq!(v[3], v[1]);
        assert_eq!(v[4], 2.0 * v[1]);
    }
}

#[test]
fn cli_runs_and_reports_errors() {
    let dir = tempfile::tempdir().unwrap();
    let a = toy_copy(dir.path(), "A");
    let b = toy_copy(dir.path(), "B");
    let out = dir.path().join("res.csv");
    let run = |args: &[&str]| {
        std::process::Command::new(env!("CARGO_BIN_EXE_rijke"))
            .arg("cosim")
            .args(args)
            .output()
            .unwrap()
    };
    let (a, b, o) = (
        a.to_str().unwrap(),
        b.to_str().unwrap(),
        out.to_str().unwrap(),
    );
    let r = run(&[
        a,
        b,
        "--connect",
        "A.y->B.u",
        "--start",
        "A.u=1",
        "--stop",
        "0.1",
        "--step",
        "0.01",
        "--out",
        o,
        "--record",
        "A.y",
        "--record",
        "B.y",
    ]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let text = std::fs::read_to_string(&out).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], "time,A.y,B.y");
    assert_eq!(lines.len(), 12);
    assert!(lines[11].starts_with("0.1,"), "{}", lines[11]);

    let stderr = |args: &[&str]| {
        let r = run(args);
        assert!(!r.status.success());
        String::from_utf8_lossy(&r.stderr).into_owned()
    };
    let e = stderr(&[
        a,
        b,
        "--connect",
        "A.q->B.u",
        "--stop",
        "1",
        "--step",
        "0.1",
    ]);
    assert!(e.contains("'A.q->B.u': A has no variable q"), "{e}");
    let e = stderr(&[a, "--stop", "1", "--step", "-0.1"]);
    assert!(e.contains("--step '-0.1'"), "{e}");
    let e = stderr(&[a, "--stop", "x", "--step", "0.1"]);
    assert!(e.contains("--stop 'x'"), "{e}");
    let e = stderr(&[
        a,
        b,
        "--connect",
        "A.y_gain[2]->B.u",
        "--start",
        "A.u=1e12",
        "--start",
        "A.tau=0.1",
        "--stop",
        "1",
        "--step",
        "0.01",
        "--out",
        o,
    ]);
    assert!(e.contains("B: fmi2DoStep failed at t = 0.07: "), "{e}");
}

/// An input table drives `u` at every communication point: a row's value at its time, linear
/// interpolation between rows (the table here has rows at every other step), so the filter
/// sees u_k held over [t_k, t_k+1) and y follows y_(k+1) = u_k + (y_k - u_k) exp(-h/tau).
#[test]
fn an_input_table_drives_inputs_at_every_communication_point() {
    let (tau, h, n) = (0.3, 0.01, 100);
    let u = |t: f64| (7.0 * t).sin();
    let mut text = String::from("time,\"u\"\n");
    for k in (0..=n).step_by(2) {
        let t = k as f64 * h;
        text += &format!("{t},{}\n", u(t));
    }
    let table = rijke_master::InputTable::parse_csv(&text, "in.csv").unwrap();
    let mut cfg = CosimConfig::new(n as f64 * h, h);
    cfg.start_values = starts(&[&format!("tau={tau}")]);
    cfg.input = Some(table.clone());
    cfg.record = Some(vec!["y".into()]);
    let res = Simulation::from_files(&[toy_fmu()], cfg)
        .unwrap()
        .run_to_results()
        .unwrap();
    let y = res.column("y").unwrap();
    let mut expect = 0.0;
    let mut uk = [0.0];
    for (k, &yk) in y.iter().enumerate().take(n) {
        assert!(
            (yk - expect).abs() < 1e-12,
            "t = {}: {yk} vs {expect}",
            res.time[k],
        );
        table.values_at(res.time[k], &mut uk);
        if k % 2 == 0 {
            assert_eq!(uk[0], u(res.time[k]));
        }
        expect = uk[0] + (expect - uk[0]) * (-h / tau).exp();
    }

    // An input both in the table and connected is refused, naming it.
    let dir = tempfile::tempdir().unwrap();
    let a = toy_copy(dir.path(), "A");
    let b = toy_copy(dir.path(), "B");
    let mut cfg = CosimConfig::new(0.1, h);
    cfg.connections = vec![Connection::parse("A.y->B.u").unwrap()];
    cfg.input = Some(rijke_master::InputTable::parse_csv("time,B.u\n0,1\n", "in.csv").unwrap());
    let e = Simulation::from_files(&[&a, &b], cfg)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("input B.u is driven by the input file and connected by 'A.y->B.u'"),
        "{e}"
    );
    // A column that is not an input.
    let mut cfg = CosimConfig::new(0.1, h);
    cfg.input = Some(rijke_master::InputTable::parse_csv("time,y\n0,1\n", "in.csv").unwrap());
    let e = Simulation::from_files(&[toy_fmu()], cfg)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("input file column 'y': toy_lowpass.y is not an input"),
        "{e}"
    );
}
