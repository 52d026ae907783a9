//! Reliability of the ModalLQG FMU through its C ABI (issue 6): resources, misuse, NULL and
//! bad references, bad inputs, corrupted FMU states, threads, memory, bounded fuzzing.
//!
//! `cargo test --release -p modal-lqg-fmu -- --nocapture` prints the tables of outcomes.
#![cfg(all(target_os = "linux", target_arch = "x86_64"))]

use rijke_fmi_export::Layout;
use rijke_fmi_export::Variables;
use rijke_fmi_test_support::fmi2::*;
use rijke_fmu_models::controller::{ControllerVars, ModalLqg};
use std::ffi::c_int;
use std::path::{Path, PathBuf};
use std::ptr;
use std::sync::OnceLock;

const H: f64 = 1.0 / 8192.0;

fn layout() -> &'static Layout {
    static L: OnceLock<Layout> = OnceLock::new();
    L.get_or_init(|| Layout::new(ControllerVars::declarations()))
}

fn vr(name: &str) -> u32 {
    vr_in(layout(), name)
}

fn guid() -> String {
    rijke_fmi_export::fmi2::guid::<ModalLqg>()
}

fn api() -> Api {
    api_of(&own_so(env!("CARGO_PKG_NAME"), "ModalLQG"))
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rijke-rel-ctl-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The design JSON of the hot rig (computed once per process).
fn design_json() -> &'static Vec<u8> {
    static J: OnceLock<Vec<u8>> = OnceLock::new();
    J.get_or_init(|| {
        let d = rijke_model::control::design::design(&rijke_model::rig::RigParams::hot()).unwrap();
        serde_json::to_vec(&d).unwrap()
    })
}

/// A resources directory with a valid design.json.
fn resources() -> &'static Path {
    static R: OnceLock<PathBuf> = OnceLock::new();
    R.get_or_init(|| {
        let d = tmp("good");
        std::fs::write(d.join("design.json"), design_json()).unwrap();
        d
    })
}

fn fmu() -> Fmu {
    Fmu::new(api(), &guid(), Some(&file_uri(resources())))
}

fn p_mic() -> Vec<u32> {
    (1..=12).map(|k| vr(&format!("p_mic[{k}]"))).collect()
}

fn outputs() -> Vec<u32> {
    let mut v: Vec<u32> = (1..=6).map(|k| vr(&format!("v_act[{k}]"))).collect();
    v.extend(["y_m5c", "y_m5s", "y_m6c", "u_m5c", "u_m5s", "u_m6c"].map(vr));
    v
}

/// Microphone pressures at step k (a spinning m = 5 and a standing m = 6 wave).
fn input(k: usize) -> Vec<f64> {
    let t = k as f64 * H;
    (0..12)
        .map(|i| {
            let th = i as f64 * std::f64::consts::PI / 6.0;
            let w = 2.0 * std::f64::consts::PI * 557.0 * t;
            80.0 * (5.0 * th - w).cos() + 50.0 * (6.0 * th).cos() * (w * 1.005).sin()
        })
        .collect()
}

fn run(f: &Fmu, t0: f64, k0: usize, n: usize) -> (Vec<u64>, f64) {
    f.run_bits(&p_mic(), input, &outputs(), (t0, H), k0, n)
}

fn reference(n: usize) -> Vec<u64> {
    static R: OnceLock<Vec<u64>> = OnceLock::new();
    let r = R.get_or_init(|| {
        let f = fmu();
        f.init();
        run(&f, 0.0, 0, 40).0
    });
    r[..n * 12].to_vec()
}

fn check_normal_run(f: &Fmu, what: &str) {
    f.init();
    assert_eq!(run(f, 0.0, 0, 20).0, reference(20), "{what}");
}

fn craft(
    blob: &[u8],
    edit: impl FnOnce(&mut rijke_fmi_export::core::snapshot::Snapshot),
) -> Vec<u8> {
    let mut s = rijke_fmi_export::core::snapshot::deserialize(
        blob,
        rijke_fmi_export::core::snapshot::MAGIC_FMI2,
        &guid(),
        layout(),
    )
    .expect("valid blob");
    edit(&mut s);
    rijke_fmi_export::core::snapshot::serialize(
        &s,
        rijke_fmi_export::core::snapshot::MAGIC_FMI2,
        &guid(),
    )
}

fn load_blob(f: &Fmu, blob: &[u8]) -> c_int {
    let mut s: fmi2FMUstate = ptr::null_mut();
    let d = f.deserialize(blob, &mut s);
    if d != OK {
        return d;
    }
    let r = f.set_state(s);
    assert_eq!(f.free_state(&mut s), OK);
    r
}

/// Item 7: resources problems make Instantiate return NULL with a message naming the file
/// and the problem.
#[test]
fn resources_problems() {
    let a = api();
    let missing_dir = std::env::temp_dir().join("rijke-rel-does-not-exist/resources");
    let no_file = tmp("nofile");
    let malformed = tmp("malformed");
    std::fs::write(malformed.join("design.json"), b"{\"modes\": [1, 2,").unwrap();
    let wrong = tmp("wrong");
    std::fs::write(wrong.join("design.json"), b"{\"hello\": \"world\"}").unwrap();
    let two = tmp("two");
    let mut v: serde_json::Value = serde_json::from_slice(design_json()).unwrap();
    v["modes"].as_array_mut().unwrap().pop();
    std::fs::write(two.join("design.json"), serde_json::to_vec(&v).unwrap()).unwrap();
    let rate = tmp("rate");
    let mut v: serde_json::Value = serde_json::from_slice(design_json()).unwrap();
    v["sample_rate_hz"] = serde_json::json!(4096.0);
    std::fs::write(rate.join("design.json"), serde_json::to_vec(&v).unwrap()).unwrap();
    let dims = tmp("dims");
    let mut v: serde_json::Value = serde_json::from_slice(design_json()).unwrap();
    v["modes"][0]["e_mic"].as_array_mut().unwrap().pop();
    std::fs::write(dims.join("design.json"), serde_json::to_vec(&v).unwrap()).unwrap();
    let empty = tmp("empty");
    std::fs::write(empty.join("design.json"), b"").unwrap();
    let cases: Vec<(&str, Option<String>, Vec<&str>)> = vec![
        ("no fmuResourceLocation", None, vec!["design.json"]),
        (
            "http URI",
            Some("http://example.com/resources".into()),
            vec!["design.json"],
        ),
        (
            "missing resources dir",
            Some(file_uri(&missing_dir)),
            vec![
                "cannot read design file",
                "rijke-rel-does-not-exist/resources/design.json",
            ],
        ),
        (
            "missing design.json",
            Some(file_uri(&no_file)),
            vec![
                "cannot read design file",
                "nofile/design.json",
                "No such file",
            ],
        ),
        (
            "empty design.json",
            Some(file_uri(&empty)),
            vec![
                "malformed/design.json".replace("malformed", "empty").leak(),
                "is malformed",
            ],
        ),
        (
            "malformed JSON",
            Some(file_uri(&malformed)),
            vec!["malformed/design.json", "is malformed", "line 1"],
        ),
        (
            "wrong structure",
            Some(file_uri(&wrong)),
            vec!["wrong/design.json", "is malformed", "missing field"],
        ),
        (
            "2 modes instead of 3",
            Some(file_uri(&two)),
            vec!["two/design.json", "expected 3 controlled modes"],
        ),
        (
            "sample rate 4096 Hz for controllers sampled at 8192 Hz",
            Some(file_uri(&rate)),
            vec!["rate/design.json", "sample rate 4096", "sampled at 8192 Hz"],
        ),
        (
            "inconsistent dimensions",
            Some(file_uri(&dims)),
            vec!["dims/design.json", "inconsistent dimensions"],
        ),
    ];
    for (what, uri, needles) in cases {
        let (c, rec, _cb) = instantiate_raw(&a, &guid(), uri.as_deref(), false);
        assert!(c.is_null(), "{what}: Instantiate must return NULL");
        let errs = rec.errors();
        let m = errs
            .iter()
            .find(|m| m.contains("fmi2Instantiate") && needles.iter().all(|n| m.contains(n)))
            .unwrap_or_else(|| panic!("{what}: no message with {needles:?}: {errs:#?}"));
        println!("| {what} | NULL | {m} |");
    }
    // The valid one works.
    let f = fmu();
    check_normal_run(&f, "valid resources");
}

/// Item 1 (controller): illegal calls in each reachable state; recovery by Reset.
/// StepFailed is reached with the controller's only discard, a step of more than 2^24 samples.
#[test]
fn misuse_and_recovery() {
    let f = fmu();
    let a = f.api;
    let mut rows = Vec::new();
    // Error state: a model state the controller rejects (checksum recomputed).
    f.init();
    let good = f.snapshot_bytes();
    let bad_model = craft(&good, |s| s.model.truncate(5));
    for st in [
        "Instantiated",
        "InitializationMode",
        "StepComplete",
        "StepFailed",
        "Terminated",
        "Error",
    ] {
        assert_eq!(f.reset(), OK);
        let t = match st {
            "Instantiated" => 0.0,
            "InitializationMode" => {
                assert_eq!(f.setup(0.0, None), OK);
                assert_eq!(f.enter(), OK);
                0.0
            }
            "StepComplete" => {
                f.init();
                run(&f, 0.0, 0, 2).1
            }
            "Terminated" => {
                f.init();
                let t = run(&f, 0.0, 0, 2).1;
                assert_eq!(f.terminate(), OK);
                t
            }
            "StepFailed" => {
                // the only discard of the controller: a step spanning > 2^24 samples
                f.init();
                let t = run(&f, 0.0, 0, 2).1;
                assert_eq!(f.step(t, 1e7), DISCARD);
                t
            }
            _ => {
                f.init();
                assert_eq!(load_blob(&f, &bad_model), ERROR);
                assert!(
                    f.rec
                        .contains(&["model state rejected", "controller state"]),
                    "{}",
                    f.rec.dump()
                );
                0.0
            }
        };
        let c = f.c;
        let mut x = [0.0];
        // SAFETY: valid arguments.
        let calls: Vec<(&str, c_int, bool)> = unsafe {
            vec![
                (
                    "fmi2SetupExperiment",
                    (a.setup_experiment)(c, 0, 0.0, 0.0, 0, 0.0),
                    st == "Instantiated",
                ),
                (
                    "fmi2EnterInitializationMode",
                    (a.enter_initialization_mode)(c),
                    st == "Instantiated",
                ),
                ("fmi2DoStep", (a.do_step)(c, t, H, 0), st == "StepComplete"),
                (
                    "fmi2GetReal",
                    (a.get_real)(c, [vr("v_act[1]")].as_ptr(), 1, x.as_mut_ptr()),
                    !matches!(st, "Instantiated" | "Error"),
                ),
                (
                    "fmi2SetReal",
                    (a.set_real)(c, [vr("p_mic[1]")].as_ptr(), 1, [1.0].as_ptr()),
                    matches!(st, "Instantiated" | "InitializationMode" | "StepComplete"),
                ),
                ("fmi2Terminate", (a.terminate)(c), st == "StepComplete"),
                (
                    "fmi2ExitInitializationMode",
                    (a.exit_initialization_mode)(c),
                    st == "InitializationMode",
                ),
            ]
        };
        for (func, s, legal) in calls {
            let illegal_logged = f
                .rec
                .contains(&[func, &format!("illegal call in state {st}")]);
            if legal {
                assert!(!illegal_logged, "{func} in {st}");
            } else {
                assert_eq!(s, ERROR, "{func} in {st}");
                assert!(illegal_logged, "{func} in {st}: {}", f.rec.dump());
            }
            rows.push(format!(
                "| {st} | {func} | {} | {} |",
                if legal { "legal" } else { "illegal" },
                status_name(s)
            ));
            if legal {
                break; // the state changed; the rest of the row is covered by the plant's matrix
            }
        }
        f.rec.clear();
        assert_eq!(f.reset(), OK, "Reset from {st}");
        check_normal_run(&f, &format!("Reset from {st}"));
    }
    // SetFMUstate recovers from Error.
    f.reset();
    f.init();
    let (_, t) = run(&f, 0.0, 0, 5);
    let mut s: fmi2FMUstate = ptr::null_mut();
    assert_eq!(f.get_state(&mut s), OK);
    let (cont, _) = run(&f, t, 5, 5);
    assert_eq!(load_blob(&f, &bad_model), ERROR);
    assert_eq!(f.set_state(s), OK);
    assert_eq!(run(&f, t, 5, 5).0, cont);
    assert_eq!(f.free_state(&mut s), OK);
    for r in rows {
        println!("{r}");
    }
}

/// Item 3 (controller): NaN/Inf pressures rejected at SetReal, not stored; redo identical.
#[test]
fn bad_inputs_while_stepping() {
    let f = fmu();
    f.init();
    let (_, t) = run(&f, 0.0, 0, 10);
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 2e7, -1e300] {
        let mut p = input(10);
        p[7] = bad;
        f.rec.clear();
        assert_eq!(f.set_real(&p_mic(), &p), ERROR, "p_mic[8] = {bad}");
        assert!(
            f.rec
                .contains(&["fmi2SetReal", "'p_mic[8]'", "valid range"]),
            "{}",
            f.rec.dump()
        );
        assert_eq!(
            f.get_real(&p_mic()).unwrap(),
            input(9),
            "rejected SetReal stored values"
        );
        println!(
            "| SetReal p_mic[8] = {bad} | fmi2Error | {} |",
            f.rec.errors()[0]
        );
    }
    let (bits, mut t) = run(&f, t, 10, 10);
    assert_eq!(bits, reference(20)[10 * 12..].to_vec());
    // Extreme legal pressures for 2 s: outputs stay finite.
    let mut max: f64 = 0.0;
    for k in 0..16384 {
        let p: Vec<f64> = (0..12)
            .map(|i| if (i + k) % 2 == 0 { 1e7 } else { -1e7 })
            .collect();
        assert_eq!(f.set_real(&p_mic(), &p), OK);
        assert_eq!(f.step(t, H), OK);
        t += H;
        let y = f.get_real(&outputs()).unwrap();
        assert!(
            y.iter().all(|x| x.is_finite()),
            "non-finite output at t = {t}"
        );
        max = max.max(y.iter().fold(0.0, |m, x| m.max(x.abs())));
    }
    println!("| p_mic = +-1e7 Pa for 2 s | outputs finite, max |output| = {max:.3e} |");
}

/// Item 4 (controller): round trips bit-exact; corrupted blobs and corrupted model states.
#[test]
fn fmu_state() {
    let f = fmu();
    f.init();
    let (_, t) = run(&f, 0.0, 0, 7);
    let blob = f.snapshot_bytes();
    let (cont, _) = run(&f, t, 7, 13);
    let g = fmu(); // fresh instance
    assert_eq!(load_blob(&g, &blob), OK, "{}", g.rec.dump());
    assert_eq!(
        run(&g, t, 7, 13).0,
        cont,
        "deserialized into a fresh instance"
    );
    let mut st: fmi2FMUstate = ptr::null_mut();
    let mut rejected = 0;
    for n in (0..blob.len()).step_by(13) {
        assert_eq!(g.deserialize(&blob[..n], &mut st), ERROR, "truncated {n}");
        rejected += 1;
    }
    for i in 0..blob.len() {
        let mut b = blob.clone();
        b[i] ^= 0x01;
        assert_eq!(g.deserialize(&b, &mut st), ERROR, "flip at {i}");
        rejected += 1;
    }
    assert!(st.is_null());
    println!("| {rejected} truncated / bit-flipped controller blobs | all fmi2Error |");
    // Well-formed blobs (checksum recomputed) with corrupted content.
    let nvals = layout().scalars.len();
    let cases: Vec<(&str, Vec<u8>, c_int, &str)> = vec![
        (
            "output v_act[1] = NaN",
            craft(&blob, |s| {
                s.values[vr("v_act[1]") as usize] = rijke_fmi_export::Value::Real(f64::NAN)
            }),
            ERROR,
            "not finite",
        ),
        (
            "input p_mic[1] = Inf",
            craft(&blob, |s| {
                s.values[vr("p_mic[1]") as usize] = rijke_fmi_export::Value::Real(f64::INFINITY)
            }),
            ERROR,
            "not finite",
        ),
        (
            "model start time NaN",
            craft(&blob, |s| {
                s.model[..8].copy_from_slice(&f64::NAN.to_le_bytes())
            }),
            ERROR,
            "start time NaN",
        ),
        (
            "model start time -1e300",
            craft(&blob, |s| {
                s.model[..8].copy_from_slice(&(-1e300f64).to_le_bytes())
            }),
            OK,
            "",
        ),
        (
            "model held value NaN",
            craft(&blob, |s| {
                s.model[16..24].copy_from_slice(&f64::NAN.to_le_bytes())
            }),
            ERROR,
            "not finite",
        ),
        (
            "model bytes empty",
            craft(&blob, |s| s.model.clear()),
            ERROR,
            "bytes",
        ),
        (
            "model bytes + 1",
            craft(&blob, |s| s.model.push(0)),
            ERROR,
            "bytes",
        ),
        ("empty blob", Vec::new(), ERROR, "too short"),
    ];
    let _ = nvals;
    for (what, b, expect, needle) in cases {
        let h = fmu();
        h.init();
        h.rec.clear();
        let s = load_blob(&h, &b);
        assert_eq!(s, expect, "{what}: {}", h.rec.dump());
        assert!(
            needle.is_empty() || h.rec.contains(&[needle]),
            "{what}: {}",
            h.rec.dump()
        );
        let mut outcome = status_name(s).to_string();
        if s == OK {
            // a restored clock far behind the FMU time must not hang DoStep
            let t0 = std::time::Instant::now();
            let s2 = h.step(t, H);
            assert!(t0.elapsed().as_secs_f64() < 1.0, "{what}: DoStep hung");
            assert_eq!(s2, ERROR, "{what}");
            assert!(
                h.rec.contains(&["fmi2DoStep", "sample clock"]),
                "{}",
                h.rec.dump()
            );
            outcome = format!(
                "SetFMUstate OK, DoStep fmi2Error ({})",
                h.rec.errors().last().unwrap()
            );
        }
        println!(
            "| {what} | {outcome} | {} |",
            h.rec.errors().first().cloned().unwrap_or_default()
        );
        assert_eq!(h.reset(), OK);
        check_normal_run(&h, what);
    }
}

/// Item 5 (controller): 8 threads match sequential runs; instantiate/free cycles.
#[test]
fn threads_and_cycles() {
    let seq = |k: usize| {
        let f = fmu();
        f.init();
        run(&f, 0.0, k, 200).0
    };
    let sequential: Vec<Vec<u64>> = (0..8).map(seq).collect();
    let threaded: Vec<Vec<u64>> = std::thread::scope(|s| {
        let hs: Vec<_> = (0..8).map(|k| s.spawn(move || seq(k))).collect();
        hs.into_iter().map(|h| h.join().unwrap()).collect()
    });
    assert_eq!(threaded, sequential);
}

/// Item 6 (controller): bounded fuzzing.
#[test]
fn fuzz_calls() {
    let n: usize = std::env::var("RIJKE_FUZZ_CALLS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(20000);
    let mut rng = Rng(0xc0ff_ee00_1234_5678);
    let f = fmu();
    let a = f.api;
    let c = f.c;
    let nvars = layout().scalars.len() as u32;
    let mut states: Vec<fmi2FMUstate> = Vec::new();
    let mut blobs: Vec<Vec<u8>> = vec![Vec::new()];
    let mut counts = [0usize; 5];
    let mut t = 0.0;
    let mut steps_ok = 0;
    for _ in 0..n {
        let nvr = rng.pick(&[0usize, 1, 2, 12]);
        let vrs: Vec<u32> = (0..nvr)
            .map(|_| {
                if rng.chance(0.1) {
                    rng.pick(&[nvars, 9999, u32::MAX])
                } else {
                    rng.below(nvars as u64) as u32
                }
            })
            .collect();
        let reals: Vec<f64> = (0..nvr)
            .map(|_| if rng.chance(0.3) { rng.real() } else { 10.0 })
            .collect();
        let ints: Vec<c_int> = (0..nvr)
            .map(|_| rng.pick(&[0, 1, -1, c_int::MAX]))
            .collect();
        let vp = if rng.chance(0.05) {
            ptr::null()
        } else {
            vrs.as_ptr()
        };
        let mut out_r = vec![0.0; nvr];
        let mut out_i = vec![0 as c_int; nvr];
        let func = rng.below(18);
        // SAFETY: every non-NULL pointer is valid for its length.
        let s = unsafe {
            match func {
                0 | 1 => (a.set_real)(c, vp, nvr, reals.as_ptr()),
                2 => (a.get_real)(c, vp, nvr, out_r.as_mut_ptr()),
                3 => (a.set_boolean)(c, vp, nvr, ints.as_ptr()),
                4 => (a.get_boolean)(c, vp, nvr, out_i.as_mut_ptr()),
                5 => (a.setup_experiment)(
                    c,
                    0,
                    0.0,
                    if rng.chance(0.8) { 0.0 } else { rng.real() },
                    rng.below(2) as c_int,
                    rng.real().abs(),
                ),
                6 => (a.enter_initialization_mode)(c),
                7 => {
                    let s = (a.exit_initialization_mode)(c);
                    if s == OK {
                        let mut tm = 0.0;
                        (a.get_real_status)(c, 2, &mut tm);
                        t = tm;
                    }
                    s
                }
                8..=10 => {
                    let h = match rng.below(5) {
                        0 => rng.real(),
                        1 => -H,
                        _ => H * (1 + rng.below(4)) as f64 * 0.5,
                    };
                    let h = if h.abs() > 1.0 { 1.0 } else { h }; // long steps are slow, not wrong
                    let tt = if rng.chance(0.95) { t } else { rng.real() };
                    let s = (a.do_step)(c, tt, h, 0);
                    if s == OK {
                        t = tt + h;
                        steps_ok += 1;
                    }
                    s
                }
                11 => (a.terminate)(c),
                12 => {
                    let mut st: fmi2FMUstate = ptr::null_mut();
                    let s = (a.get_fmu_state)(c, &mut st);
                    if s == OK {
                        states.push(st);
                        if states.len() > 4 {
                            let mut old = states.remove(0);
                            (a.free_fmu_state)(c, &mut old);
                        }
                    }
                    s
                }
                13 => {
                    let st = if states.is_empty() {
                        ptr::null_mut()
                    } else {
                        rng.pick(&states)
                    };
                    let s = (a.set_fmu_state)(c, st);
                    if s == OK {
                        let mut tm = 0.0;
                        if (a.get_real_status)(c, 2, &mut tm) == OK {
                            t = tm;
                        }
                    }
                    s
                }
                14 => {
                    if let Some(&st) = states.last() {
                        let mut size = 0;
                        let s = (a.serialized_fmu_state_size)(c, st, &mut size);
                        if s == OK {
                            let mut b = vec![0u8; size];
                            let s2 = (a.serialize_fmu_state)(c, st, b.as_mut_ptr().cast(), size);
                            blobs.push(b);
                            if blobs.len() > 6 {
                                blobs.remove(1);
                            }
                            s2
                        } else {
                            s
                        }
                    } else {
                        (a.serialized_fmu_state_size)(c, ptr::null_mut(), &mut 0)
                    }
                }
                16 | 17 => {
                    // a whole initialization, so that stepping gets exercised
                    (a.reset)(c);
                    (a.setup_experiment)(c, 0, 0.0, 0.0, 0, 0.0);
                    (a.enter_initialization_mode)(c);
                    t = 0.0;
                    (a.exit_initialization_mode)(c)
                }
                _ => {
                    let mut b = rng
                        .pick(&blobs.iter().map(|b| b.as_slice()).collect::<Vec<_>>())
                        .to_vec();
                    if !b.is_empty() && rng.chance(0.7) {
                        let i = rng.below(b.len() as u64) as usize;
                        b[i] = rng.next() as u8;
                    }
                    let mut st: fmi2FMUstate = ptr::null_mut();
                    let s = (a.deserialize_fmu_state)(c, b.as_ptr().cast(), b.len(), &mut st);
                    if s == OK {
                        states.push(st);
                    }
                    s
                }
            }
        };
        assert!(
            (0..=3).contains(&s),
            "call {func}: status {s}: {}",
            f.rec.dump()
        );
        counts[s as usize] += 1;
        if func == 2 && s == OK {
            assert!(
                out_r.iter().all(|x| x.is_finite()),
                "GetReal handed out {out_r:?}"
            );
        }
        if s == ERROR && rng.chance(0.3) {
            assert_eq!(f.reset(), OK, "Reset after error: {}", f.rec.dump());
            t = 0.0;
        }
        f.rec.clear();
    }
    assert_eq!(f.reset(), OK);
    check_normal_run(&f, "after fuzzing");
    for mut s in states {
        assert_eq!(f.free_state(&mut s), OK);
    }
    println!(
        "| fuzz | {n} calls: OK {}, Warning {}, Discard {}, Error {}, Fatal {}; {steps_ok} accepted steps |",
        counts[0], counts[1], counts[2], counts[3], counts[4]
    );
}

/// An enormous communication step must not hang the controller: fmi2Discard.
#[test]
fn enormous_step_is_discarded() {
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let f = fmu();
        f.init();
        let (_, t) = run(&f, 0.0, 0, 2);
        let mut rows = Vec::new();
        for h in [1e300, f64::MAX, 1e7] {
            f.rec.clear();
            let s = f.step(t, h);
            let msg: Vec<String> = f.rec.take().into_iter().map(|e| e.msg).collect();
            rows.push(format!(
                "| DoStep h = {h:e} | {} | {} |",
                status_name(s),
                msg.join(" / ")
            ));
            assert_eq!(s, DISCARD, "h = {h}");
            assert_eq!(f.reset(), OK);
            f.init();
            run(&f, 0.0, 0, 2);
        }
        assert_eq!(f.step(t, 10.0), OK, "{}", f.rec.dump());
        tx.send(rows).unwrap();
    });
    let rows = rx
        .recv_timeout(std::time::Duration::from_secs(60))
        .expect("DoStep with an enormous step hangs");
    for r in rows {
        println!("{r}");
    }
}

/// Corrupted controller internals (checksum recomputed): a NaN/Inf in an estimator state or
/// a switch-on time is rejected at DeSerializeFMUstate with a message naming it; the
/// instance keeps its state (before, the state was accepted and the estimator silently
/// reset to zero on the next step).
#[test]
fn nonfinite_controller_internals_rejected() {
    // model bytes: start, sample counter, 3 held pressures, 3 held commands, then per mode
    // `enabled` (1 byte), `t_on`, the estimator state
    let t_on0 = 16 + 48 + 1;
    let z0 = t_on0 + 8;
    let f = fmu();
    f.init();
    let (_, t) = run(&f, 0.0, 0, 7);
    let good = f.snapshot_bytes();
    let (cont, _) = run(&f, t, 7, 5);
    assert_eq!(load_blob(&f, &good), OK);
    let cases: [(&str, usize, f64, &str); 3] = [
        ("estimator state NaN", z0, f64::NAN, "z[0]"),
        ("estimator state Inf", z0 + 16, f64::INFINITY, "z[2]"),
        ("switch-on time -Inf", t_on0, f64::NEG_INFINITY, "t_on"),
    ];
    for (what, at, x, needle) in cases {
        let b = craft(&good, |s| {
            s.model[at..at + 8].copy_from_slice(&x.to_le_bytes())
        });
        f.rec.clear();
        let mut st: fmi2FMUstate = ptr::null_mut();
        assert_eq!(f.deserialize(&b, &mut st), ERROR, "{what}");
        assert!(st.is_null());
        assert!(
            f.rec.contains(&[
                "fmi2DeSerializeFMUstate",
                "model state rejected",
                needle,
                "not finite"
            ]),
            "{what}: {}",
            f.rec.dump()
        );
        println!("| {what} | fmi2Error | {} |", f.rec.errors().join(" / "));
        // FMI 2.0: the rejected call changed nothing
        assert_eq!(run(&f, t, 7, 5).0, cont, "{what}");
        assert_eq!(load_blob(&f, &good), OK);
    }
}
