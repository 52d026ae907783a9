//! The SSP package `AnnularRijkeLoop.ssp` (`rijke package`): valid against the SSP 1.0
//! schemas of fmpy's wheel, run by our master bit for bit like the FMU pair with the same
//! start values, run by fmpy's `simulate_ssp` into the Fig. 13 sequence (>= 60 dB) with its
//! difference to our master measured and traced to its cause, bad packages rejected with
//! messages naming the element. Needs Python with fmpy (`scripts/test.sh` sets
//! `RIJKE_PYTHON`).

mod support;

use rijke::experiment::analysis::Trace;
use rijke::experiment::report::summarise;
use rijke::experiment::scenario::{Scenario, STEP};
use rijke::experiment::through_master;
use rijke_master::{Simulation, Ssp};
use std::collections::HashMap;
use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;
use support::{check, column, read_csv, rijke, s};

const PLANT_RECORD: [&str; 4] = ["p_mic[3]", "p_m5c", "p_m5s", "p_m6c"];

/// The FMI 2.0 pair and the SSP, packaged once per test binary.
fn files() -> &'static ([PathBuf; 2], PathBuf) {
    static FILES: OnceLock<([PathBuf; 2], PathBuf)> = OnceLock::new();
    FILES.get_or_init(|| {
        let (p, ssp) = support::package("fmu-test-ssp");
        (p.fmi2, ssp)
    })
}

fn ssp() -> &'static Path {
    &files().1
}

fn scratch(name: &str) -> PathBuf {
    let d = rijke::package::target_dir().join("ssp-scratch");
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

/// The last value of each start value's variable (bindings apply in order).
fn in_force(list: &[rijke_master::StartValue]) -> HashMap<String, String> {
    let norm = |v: &str| match v.parse::<f64>() {
        Ok(x) => format!("{x:?}"),
        Err(_) => v.to_string(),
    };
    list.iter()
        .map(|sv| (sv.variable.clone(), norm(&sv.value)))
        .collect()
}

#[test]
fn the_package_validates_against_the_ssp_1_0_schemas() {
    let v = check(&["validate", s(ssp())]);
    assert_eq!(
        v["validated"],
        serde_json::json!([
            "SystemStructure.ssd",
            "resources/Fig13.ssv",
            "resources/Fig14.ssv"
        ])
    );
    for f in ["resources/AnnularRijke.fmu", "resources/ModalLQG.fmu"] {
        assert!(
            v["entries"].as_array().unwrap().iter().any(|e| e == f),
            "{v}"
        );
    }
    assert_eq!(v["connections"], 18);
    assert_eq!(v["units"], serde_json::json!(["Pa", "V"]));
    assert_eq!(
        v["bindings"],
        serde_json::json!(["resources/Fig14.ssv", "resources/Fig13.ssv"])
    );
    assert_eq!(
        v["parameter_sets"],
        serde_json::json!({"resources/Fig14.ssv": "Fig14", "resources/Fig13.ssv": "Fig13"})
    );
}

#[test]
fn our_reader_sees_the_loop_the_paper_runs_and_the_default_experiment() {
    let p = Ssp::open(ssp()).unwrap();
    let names: Vec<&str> = p.components.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(names, ["AnnularRijke", "ModalLQG"]);
    // 12 pressures to the controller, 6 voltages back: the by-name rule of `rijke cosim`.
    let mut c: Vec<String> = p.connections.iter().map(|c| c.to_string()).collect();
    c.sort();
    let mut want: Vec<String> = (1..=12)
        .map(|k| format!("AnnularRijke.p_mic[{k}]->ModalLQG.p_mic[{k}]"))
        .chain((1..=6).map(|j| format!("ModalLQG.v_act[{j}]->AnnularRijke.v_act[{j}]")))
        .collect();
    want.sort();
    assert_eq!(c, want);
    // Without a chosen set the later binding (Fig. 13) is in force; with Fig14 chosen, its values.
    for (set, sc) in [
        (None, Scenario::simulation()),
        (Some("Fig14"), Scenario::experiment()),
    ] {
        let got = in_force(&p.start_values(set).unwrap());
        let want = in_force(&through_master::start_values(&sc));
        assert_eq!(got, want, "{set:?}");
        let e = p.experiment(set).unwrap();
        assert_eq!(
            (e.start_time, e.stop_time, e.step_size),
            (Some(sc.start), Some(sc.stop), Some(STEP)),
            "{set:?}"
        );
    }
}

/// `rijke cosim` of the SSP and of the two FMU files with the same start values: the same
/// CSV byte for byte (our CSV is shortest round-trip decimal, so the same bits).
fn cosim_both_ways(sc: &Scenario, set: &[&str], extra: &[&str], tag: &str) -> PathBuf {
    let record: Vec<String> = PLANT_RECORD
        .iter()
        .flat_map(|v| ["--record".to_string(), format!("AnnularRijke.{v}")])
        .collect();
    let rec: Vec<&str> = record.iter().map(String::as_str).collect();
    let from_ssp = scratch(&format!("{tag}-ssp.csv"));
    let mut args = vec!["cosim", s(ssp())];
    args.extend(set);
    args.extend(extra);
    args.extend(&rec);
    args.extend(["--out", s(&from_ssp)]);
    let out = rijke(&args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let starts: Vec<String> = through_master::start_values(sc)
        .iter()
        .flat_map(|sv| ["--start".to_string(), sv.to_string()])
        .collect();
    let from_fmus = scratch(&format!("{tag}-fmus.csv"));
    let (plant, ctrl) = (&files().0[0], &files().0[1]);
    let start = sc.start.to_string();
    let stop_default = sc.stop.to_string();
    let stop = extra
        .iter()
        .position(|a| *a == "--stop")
        .map_or(stop_default.as_str(), |i| extra[i + 1]);
    let mut args = vec![
        "cosim",
        s(plant),
        s(ctrl),
        "--start-time",
        &start,
        "--stop",
        stop,
    ];
    args.extend(starts.iter().map(String::as_str));
    args.extend(&rec);
    args.extend(["--out", s(&from_fmus)]);
    let out = rijke(&args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let (a, b) = (
        std::fs::read(&from_ssp).unwrap(),
        std::fs::read(&from_fmus).unwrap(),
    );
    assert!(a.len() > 1000);
    assert!(a == b, "{tag}: the SSP run and the FMU run differ");
    from_ssp
}

/// A recorded plant trace (`time` shifted by `dt`), t in [0, stop).
fn trace(csv: &(Vec<String>, Vec<Vec<f64>>), prefix: &str, dt: f64, stop: f64) -> Trace {
    let t = column(csv, "time");
    let cols: Vec<Vec<f64>> = PLANT_RECORD
        .iter()
        .map(|v| column(csv, &format!("{prefix}{v}")))
        .collect();
    let mut tr = Trace::default();
    for k in 0..t.len() {
        let tk = t[k] + dt;
        if tk >= -1e-12 && tk < stop - 0.5 * STEP {
            tr.push(tk, cols[0][k], [cols[1][k], cols[2][k], cols[3][k]]);
        }
    }
    tr
}

#[test]
fn our_master_runs_the_ssp_bit_for_bit_like_the_fmu_pair() {
    // Fig. 13 in full, by the SSD's bindings alone.
    let sc = Scenario::simulation();
    let csv = cosim_both_ways(&sc, &[], &[], "fig13");
    let sum = summarise(
        &sc,
        &trace(&read_csv(&csv), "AnnularRijke.", 0.0, sc.stop),
        false,
    );
    println!("{sum}");
    assert!(sum.spectra.reduction_db >= 60.0, "{sum}");
    // The Fig. 14 set with its time span from the set's annotation (warm-up start -10 s),
    // its first second.
    let sc = Scenario::experiment();
    cosim_both_ways(
        &sc,
        &["--parameter-set", "Fig14"],
        &["--stop", "-9"],
        "fig14",
    );
}

/// fmpy's `simulate_ssp` with the Fig. 13 parameter set, against our master's run of the
/// SSP: the Fig. 13 sequence (>= 60 dB at microphone 3) both ways, and the difference.
#[test]
fn fmpy_simulate_ssp_runs_fig13_and_differs_from_our_master_only_by_its_first_exchange() {
    let sc = Scenario::simulation();
    let out = scratch("fmpy-fig13.csv");
    let stop = sc.stop.to_string();
    check(&[
        "simulate",
        s(ssp()),
        "resources/Fig13.ssv",
        "0",
        &stop,
        s(&out),
    ]);
    let fmpy = read_csv(&out);
    // fmpy records each row after the step under the step's start time: shift by one step.
    let fmpy_trace = trace(&fmpy, "AnnularRijke.", STEP, sc.stop);
    let fsum = summarise(&sc, &fmpy_trace, false);
    println!("fmpy: {fsum}");
    assert!(fsum.spectra.reduction_db >= 60.0, "{fsum}");

    // Our master on the same package (its bindings give the same values as the set).
    let p = Ssp::open(ssp()).unwrap();
    let mut cfg = p.config(None).unwrap();
    let names: Vec<String> = PLANT_RECORD
        .iter()
        .map(|v| format!("AnnularRijke.{v}"))
        .chain(["ModalLQG.y_m5c".to_string()])
        .collect();
    cfg.record = Some(names.clone());
    let ours = Simulation::new(p.instances(), cfg)
        .unwrap()
        .run_to_results()
        .unwrap();
    let ours_csv = (
        std::iter::once("time".to_string())
            .chain(names.clone())
            .collect(),
        ours.time
            .iter()
            .zip(&ours.rows)
            .map(|(t, r)| std::iter::once(*t).chain(r.iter().copied()).collect())
            .collect(),
    );
    let osum = summarise(&sc, &trace(&ours_csv, "AnnularRijke.", 0.0, sc.stop), false);
    println!("ours: {osum}");

    // fmpy's row k holds the values at t_(k+1) under t_k.
    let ft = column(&fmpy, "time");
    assert_eq!(ft.len() + 1, ours.time.len());
    assert!(ft.iter().zip(&ours.time).all(|(a, b)| a == b));
    // The cause: every connector starts at 0.0 in fmpy, so the controller's first sample
    // (at t0) saw zero pressures; ours saw the plant's initial pressures (exchanged at t0).
    let y_fmpy = column(&fmpy, "ModalLQG.y_m5c");
    let y_ours = ours.column("ModalLQG.y_m5c").unwrap();
    assert_eq!(y_fmpy[0], 0.0);
    assert!(y_ours[1] > 40.0, "{}", y_ours[1]);
    // The estimators act on the plant only from the first switch-on (4.0 s): until then the
    // plant runs bit for bit the same; after it the estimator's first-sample difference has
    // decayed to rounding, and stays there.
    let t_on = sc.first_switch().unwrap();
    let mut max_diff = 0.0f64;
    let mut peak = 0.0f64;
    for v in PLANT_RECORD {
        let n = format!("AnnularRijke.{v}");
        let f = column(&fmpy, &n);
        let o = ours.column(&n).unwrap();
        for k in 0..f.len() {
            let t = ours.time[k + 1];
            if t <= t_on {
                assert_eq!(f[k].to_bits(), o[k + 1].to_bits(), "{n} at t = {t}");
            }
            max_diff = max_diff.max((f[k] - o[k + 1]).abs());
            peak = peak.max(o[k + 1].abs());
        }
    }
    println!(
        "fmpy vs our master: bit-identical until t = {t_on} s, then max |difference| \
         {max_diff:e} Pa (peak {peak:.1} Pa, {:e} of it); reduction {:.2} dB vs {:.2} dB",
        max_diff / peak,
        fsum.spectra.reduction_db,
        osum.spectra.reduction_db
    );
    assert!(max_diff <= 1e-10 * peak, "{max_diff:e} Pa");
    assert!((fsum.spectra.reduction_db - osum.spectra.reduction_db).abs() < 0.01);
}

/// fmpy's `simulate_ssp` ignores the SSD's parameter bindings: without a parameter set it
/// runs the FMUs' defaults, all controllers on from t = 0, where the bound Fig. 13 set keeps
/// them off until 4 s.
#[test]
fn fmpy_ignores_the_parameter_bindings() {
    let out = scratch("fmpy-no-set.csv");
    check(&["simulate", s(ssp()), "-", "0", "0.0625", s(&out)]);
    let fmpy = read_csv(&out);
    let v = column(&fmpy, "AnnularRijke.v_act[1]");
    assert!(v.iter().any(|x| *x != 0.0), "fmpy's controller stayed off");
    let p = Ssp::open(ssp()).unwrap();
    let mut cfg = p.config(None).unwrap();
    cfg.stop_time = 0.0625;
    cfg.record = Some(vec!["AnnularRijke.v_act[1]".into()]);
    let ours = Simulation::new(p.instances(), cfg)
        .unwrap()
        .run_to_results()
        .unwrap();
    assert!(
        ours.rows.iter().all(|r| r[0] == 0.0),
        "bound set: off until 4 s"
    );
}

/// A copy of the SSP called `name` with its files edited: `edit(name, bytes)` returns the
/// new bytes, or `None` to leave the file out.
fn edited(name: &str, edit: impl Fn(&str, Vec<u8>) -> Option<Vec<u8>>) -> PathBuf {
    let mut src = zip::ZipArchive::new(std::fs::File::open(ssp()).unwrap()).unwrap();
    let out = scratch(name);
    let mut z = zip::ZipWriter::new(std::fs::File::create(&out).unwrap());
    for i in 0..src.len() {
        let mut f = src.by_index(i).unwrap();
        let n = f.name().unwrap().to_string();
        let mut bytes = Vec::new();
        f.read_to_end(&mut bytes).unwrap();
        if let Some(b) = edit(&n, bytes) {
            z.start_file(n, zip::write::SimpleFileOptions::default())
                .unwrap();
            z.write_all(&b).unwrap();
        }
    }
    z.finish().unwrap();
    out
}

/// `text` with the first `from` after the first `anchor` replaced by `to`.
fn replace_after(text: &str, anchor: &str, from: &str, to: &str) -> String {
    let a = text
        .find(anchor)
        .unwrap_or_else(|| panic!("{anchor} not found"));
    let i = a + text[a..]
        .find(from)
        .unwrap_or_else(|| panic!("{from} not after {anchor}"));
    format!("{}{to}{}", &text[..i], &text[i + from.len()..])
}

/// A copy with one text file edited (`anchor`, `from`, `to` as for [`replace_after`]).
fn with_text(name: &str, file: &str, anchor: &str, from: &str, to: &str) -> PathBuf {
    edited(name, |n, b| {
        if n == file {
            let t = String::from_utf8(b).unwrap();
            Some(replace_after(&t, anchor, from, to).into_bytes())
        } else {
            Some(b)
        }
    })
}

/// `rijke cosim BAD.ssp` fails with a message holding every needle.
fn rejected(path: &Path, extra: &[&str], needles: &[&str]) -> String {
    let out_csv = scratch("never.csv");
    let mut args = vec!["cosim", s(path), "--stop", "0.001", "--out", s(&out_csv)];
    args.extend(extra);
    let out = rijke(&args);
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert!(!out.status.success(), "{path:?} ran");
    assert!(
        err.contains(s(path)),
        "the message names the package: {err}"
    );
    for n in needles {
        assert!(err.contains(n), "'{n}' not in: {err}");
    }
    println!("{err}");
    err
}

const SSD: &str = "SystemStructure.ssd";

#[test]
fn a_missing_fmu_is_named() {
    let bad = edited("no-controller.ssp", |n, b| {
        (n != "resources/ModalLQG.fmu").then_some(b)
    });
    rejected(
        &bad,
        &[],
        &["<ssd:Component name=\"ModalLQG\">: its FMU resources/ModalLQG.fmu is not in the package"],
    );
}

#[test]
fn a_connection_to_an_unknown_connector_is_named() {
    let bad = with_text(
        "unknown-connector.ssp",
        SSD,
        r#"startConnector="p_mic[3]""#,
        r#"endConnector="p_mic[3]""#,
        r#"endConnector="p_mic[13]""#,
    );
    rejected(
        &bad,
        &[],
        &[
            "<ssd:Connection> AnnularRijke.p_mic[3] -> ModalLQG.p_mic[13]",
            "component ModalLQG has no connector p_mic[13]",
        ],
    );
}

#[test]
fn type_and_causality_mismatches_are_named() {
    let anchor = r#"<ssd:Connector name="v_act[1]" kind="input">"#;
    let bad = with_text(
        "type.ssp",
        SSD,
        anchor,
        r#"<ssc:Real unit="V"/>"#,
        "<ssc:Integer/>",
    );
    rejected(
        &bad,
        &[],
        &[
            "<ssd:Component name=\"AnnularRijke\">: connector v_act[1]",
            "type mismatch: the connector is ssc:Integer, the FMU variable is Real",
        ],
    );
    let bad = with_text(
        "causality.ssp",
        SSD,
        anchor,
        r#"kind="input""#,
        r#"kind="output""#,
    );
    rejected(
        &bad,
        &[],
        &[
            "connector v_act[1]: causality mismatch",
            "kind=\"output\", the FMU variable has causality=\"input\"",
        ],
    );
    // A connection running backwards: from the controller's input to the plant's output.
    let bad = with_text(
        "backwards.ssp",
        SSD,
        r#"startElement="AnnularRijke" startConnector="p_mic[3]""#,
        r#"startElement="AnnularRijke" startConnector="p_mic[3]" endElement="ModalLQG" endConnector="p_mic[3]""#,
        r#"startElement="ModalLQG" startConnector="p_mic[3]" endElement="AnnularRijke" endConnector="p_mic[3]""#,
    );
    rejected(
        &bad,
        &[],
        &["causality mismatch: ModalLQG.p_mic[3] is kind=\"input\", a connection needs an output"],
    );
    // A parameter of the wrong type in a parameter set.
    let bad = with_text(
        "param-type.ssp",
        "resources/Fig13.ssv",
        r#"name="AnnularRijke.noise_seed""#,
        r#"<ssv:Integer value="1"/>"#,
        r#"<ssv:Real value="1.0"/>"#,
    );
    rejected(
        &bad,
        &[],
        &[
            "<ssd:ParameterBinding source=\"resources/Fig13.ssv\">: parameter AnnularRijke.noise_seed",
            "type mismatch: the value is ssv:Real, the variable is Integer",
        ],
    );
}

#[test]
fn schema_invalid_xml_is_named_with_its_line_and_lxml_agrees() {
    let cases = [
        (
            "misspelt-element.ssp",
            SSD,
            "<ssd:Connections>",
            "<ssd:Connection ",
            "<ssd:Conection ",
            "<ssd:Conection> is not allowed in <ssd:Connections>",
        ),
        (
            "bad-kind.ssp",
            SSD,
            r#"<ssd:Connector name="p_mic[1]" kind="output">"#,
            r#"kind="output""#,
            r#"kind="outlet""#,
            "<ssd:Connector> attribute kind=\"outlet\": expected one of input, output",
        ),
        (
            "unnamed-set.ssp",
            "resources/Fig13.ssv",
            "<ssv:ParameterSet",
            r#" name="Fig13""#,
            "",
            "resources/Fig13.ssv:2: <ssv:ParameterSet> lacks the required attribute name",
        ),
        (
            "not-well-formed.ssp",
            SSD,
            "</ssd:Elements>",
            "</ssd:Elements>",
            "</ssd:Element>",
            "not well-formed XML",
        ),
    ];
    for (name, file, anchor, from, to, needle) in cases {
        let bad = with_text(name, file, anchor, from, to);
        let err = rejected(&bad, &[], &[needle]);
        if file == SSD {
            assert!(
                err.contains("SystemStructure.ssd:"),
                "names the line: {err}"
            );
        }
        // The SSP 1.0 schemas reject it too.
        check(&["validate", s(&bad), "--expect-invalid"]);
    }
}

#[test]
fn an_unknown_parameter_set_and_a_non_zip_are_named() {
    rejected(
        ssp(),
        &["--parameter-set", "Fig99"],
        &["no parameter set 'Fig99' (the package has: Fig13 (resources/Fig13.ssv), Fig14 (resources/Fig14.ssv))"],
    );
    let junk = scratch("junk.ssp");
    std::fs::write(&junk, b"not a zip").unwrap();
    rejected(&junk, &[], &["not a valid SSP (zip) archive"]);
}
