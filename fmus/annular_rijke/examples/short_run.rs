//! A short closed loop (plant + controller, 100 steps of 1/8192 s) through the C ABI of both
//! built FMU libraries, first through their FMI 2.0 face, then through their FMI 3.0 face
//! (whose trace must equal the FMI 2.0 one bit for bit), for valgrind / LeakSanitizer
//! (issue 6, item 5). Loading and calling go through `rijke-fmi-test-support`, i.e. through
//! `rijke_fmi_sys::{fmi2,fmi3}::Functions`.
//!
//! ```sh
//! export CARGO_TARGET_DIR=/work/target-rel
//! cargo build --release -p annular-rijke-fmu -p modal-lqg-fmu
//! cargo build --release -p annular-rijke-fmu --example short_run
//! $CARGO_TARGET_DIR/release/examples/short_run --write-design /tmp/rijke-res   # design.json
//! valgrind --leak-check=full --error-exitcode=1 \
//!     $CARGO_TARGET_DIR/release/examples/short_run /tmp/rijke-res
//! ```
//!
//! Each face also exercises FMU state get/serialize/deserialize/set/free, a corrupted blob,
//! Reset, an illegal call and a rejected set, and leaves one FMU state for FreeInstance to
//! free.
#![cfg(all(target_os = "linux", target_arch = "x86_64"))]

use rijke_fmi_export::{Layout, Variables};
use rijke_fmi_test_support::{fmi2, fmi3, profile_dir};
use rijke_fmu_models::controller::{ControllerVars, ModalLqg};
use rijke_fmu_models::plant::{AnnularRijke, PlantVars};
use std::path::{Path, PathBuf};
use std::ptr;
use std::sync::OnceLock;

const H: f64 = 1.0 / 8192.0;
const STEPS: usize = 100;

/// FMI 2.0: get, serialize, deserialize, set, a corrupted blob, free; one state left live
/// when `leave` is set.
fn round_trip2(f: &fmi2::Fmu, leave: bool) {
    let mut s: fmi2::fmi2FMUstate = ptr::null_mut();
    let mut d: fmi2::fmi2FMUstate = ptr::null_mut();
    assert_eq!(f.get_state(&mut s), fmi2::OK);
    let mut buf = f.serialize(s);
    assert_eq!(f.deserialize(&buf, &mut d), fmi2::OK);
    assert_eq!(f.set_state(d), fmi2::OK);
    let n = buf.len();
    buf[n / 2] ^= 1;
    let mut bad: fmi2::fmi2FMUstate = ptr::null_mut();
    assert_eq!(f.deserialize(&buf, &mut bad), fmi2::ERROR);
    assert_eq!(f.free_state(&mut d), fmi2::OK);
    if !leave {
        assert_eq!(f.free_state(&mut s), fmi2::OK);
    }
}

/// FMI 3.0: the same; the corrupted blob terminates the instance (every error does), the
/// state set afterwards brings it back.
fn round_trip3(f: &fmi3::Fmu, leave: bool) {
    let mut s: fmi3::fmi3FMUState = ptr::null_mut();
    let mut d: fmi3::fmi3FMUState = ptr::null_mut();
    assert_eq!(f.get_state(&mut s), fmi3::OK);
    let mut buf = f.serialize(s);
    assert_eq!(f.deserialize(&buf, &mut d), fmi3::OK);
    let n = buf.len();
    buf[n / 2] ^= 1;
    let mut bad: fmi3::fmi3FMUState = ptr::null_mut();
    assert_eq!(f.deserialize(&buf, &mut bad), fmi3::ERROR);
    assert_eq!(f.set_state(d), fmi3::OK);
    assert_eq!(f.free_state(&mut d), fmi3::OK);
    if !leave {
        assert_eq!(f.free_state(&mut s), fmi3::OK);
    }
}

/// The closed loop through the FMI 2.0 face; returns the bits of p_mic[1] per step.
fn run_fmi2(prof: &Path, res: &Path) -> Vec<u64> {
    let plant = fmi2::Fmu::new(
        fmi2::api_of(&prof.join("libAnnularRijke.so")),
        &rijke_fmi_export::fmi2::guid::<AnnularRijke>(),
        None,
    );
    let ctl = fmi2::Fmu::new(
        fmi2::api_of(&prof.join("libModalLQG.so")),
        &rijke_fmi_export::fmi2::guid::<ModalLqg>(),
        Some(&fmi2::file_uri(res)),
    );
    // an illegal call and a rejected set (error paths allocate messages)
    assert_eq!(plant.step(0.0, H), fmi2::ERROR);
    assert_eq!(plant.set_real(&[0], &[f64::NAN]), fmi2::ERROR);
    plant.rec.clear();
    plant.init_with_stop(Some(1.0));
    ctl.init_with_stop(Some(1.0));
    // plant: p_mic[1..12] are vrs 6..18, v_act[1..6] vrs 0..6; controller: p_mic 0..12, v_act 12..18
    let p_vrs: Vec<u32> = (6..18).collect();
    let v_plant: Vec<u32> = (0..6).collect();
    let c_in: Vec<u32> = (0..12).collect();
    let c_out: Vec<u32> = (12..18).collect();
    let mut t = 0.0;
    let mut trace = Vec::new();
    for k in 0..STEPS {
        let p = plant.get_real(&p_vrs).unwrap();
        let v = ctl.get_real(&c_out).unwrap();
        assert_eq!(ctl.set_real(&c_in, &p), fmi2::OK);
        assert_eq!(plant.set_real(&v_plant, &v), fmi2::OK);
        assert_eq!(plant.step(t, H), fmi2::OK);
        assert_eq!(ctl.step(t, H), fmi2::OK);
        t += H;
        if k == 50 {
            round_trip2(&plant, false);
            round_trip2(&ctl, true);
        }
        trace.push(p[0].to_bits());
    }
    assert_eq!(plant.terminate(), fmi2::OK);
    assert_eq!(ctl.terminate(), fmi2::OK);
    assert_eq!(ctl.reset(), fmi2::OK);
    round_trip2(&plant, true); // left live: FreeInstance frees it
    for f in [&plant, &ctl] {
        let e: Vec<String> = f
            .rec
            .errors()
            .into_iter()
            .filter(|m| !m.contains("DeSerializeFMUstate"))
            .collect();
        assert!(e.is_empty(), "unexpected errors: {e:#?}");
    }
    trace
}

/// The closed loop through the FMI 3.0 face; returns the bits of p_mic[1] per step.
fn run_fmi3(prof: &Path, res: &Path) -> Vec<u64> {
    // statics, not leaked boxes: valgrind reports them as reachable, not lost
    static PL: OnceLock<Layout> = OnceLock::new();
    static CL: OnceLock<Layout> = OnceLock::new();
    let pl = PL.get_or_init(|| Layout::new(PlantVars::declarations()));
    let cl = CL.get_or_init(|| Layout::new(ControllerVars::declarations()));
    let plant = fmi3::Fmu::new(
        fmi3::api_of(&prof.join("libAnnularRijke.so")),
        &rijke_fmi_export::fmi3::instantiation_token::<AnnularRijke>(),
        None,
        pl,
    );
    let ctl = fmi3::Fmu::new(
        fmi3::api_of(&prof.join("libModalLQG.so")),
        &rijke_fmi_export::fmi3::instantiation_token::<ModalLqg>(),
        Some(&fmi3::suite::resource_path(res)),
        cl,
    );
    // an illegal call and a rejected set (error paths allocate messages; each enters
    // Terminated, Reset leaves it)
    assert_eq!(plant.step(0.0, H), fmi3::ERROR);
    assert_eq!(plant.reset(), fmi3::OK);
    assert_eq!(
        plant.set_f64(&[plant.vr("v_act")], &[f64::NAN; 6]),
        fmi3::ERROR
    );
    assert_eq!(plant.reset(), fmi3::OK);
    plant.rec.clear();
    for f in [&plant, &ctl] {
        assert_eq!(f.enter_with(None, 0.0, Some(1.0)), fmi3::OK);
        assert_eq!(f.exit(), fmi3::OK);
    }
    let (p_mic, v_plant) = ([plant.vr("p_mic")], [plant.vr("v_act")]);
    let (c_in, c_out) = ([ctl.vr("p_mic")], [ctl.vr("v_act")]);
    let mut t = 0.0;
    let mut trace = Vec::new();
    for k in 0..STEPS {
        let p = plant.get_f64(&p_mic).unwrap();
        let v = ctl.get_f64(&c_out).unwrap();
        assert_eq!(ctl.set_f64(&c_in, &p), fmi3::OK);
        assert_eq!(plant.set_f64(&v_plant, &v), fmi3::OK);
        assert_eq!(plant.step(t, H), fmi3::OK);
        assert_eq!(ctl.step(t, H), fmi3::OK);
        t += H;
        if k == 50 {
            round_trip3(&plant, false);
            round_trip3(&ctl, true);
        }
        trace.push(p[0].to_bits());
    }
    assert_eq!(plant.terminate(), fmi3::OK);
    assert_eq!(ctl.terminate(), fmi3::OK);
    assert_eq!(ctl.reset(), fmi3::OK);
    round_trip3(&plant, true); // left live: FreeInstance frees it
    for f in [&plant, &ctl] {
        let e: Vec<String> = f
            .rec
            .errors()
            .into_iter()
            .filter(|m| !m.contains("DeserializeFMUState"))
            .collect();
        assert!(e.is_empty(), "unexpected errors: {e:#?}");
    }
    trace
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.get(1).map(String::as_str) == Some("--write-design") {
        let dir = PathBuf::from(args.get(2).expect("--write-design DIR"));
        std::fs::create_dir_all(&dir).unwrap();
        let d = rijke_model::control::design::design(&rijke_model::rig::RigParams::hot()).unwrap();
        std::fs::write(dir.join("design.json"), serde_json::to_vec(&d).unwrap()).unwrap();
        println!("wrote {}", dir.join("design.json").display());
        return;
    }
    let res = std::fs::canonicalize(PathBuf::from(
        args.get(1)
            .expect("usage: short_run RESOURCES_DIR | --write-design DIR"),
    ))
    .expect("resources directory");
    let prof = profile_dir();
    let t2 = run_fmi2(&prof, &res);
    let t3 = run_fmi3(&prof, &res);
    assert!(
        t2 == t3,
        "the FMI 3.0 closed loop differs from the FMI 2.0 one"
    );
    let last = f64::from_bits(*t2.last().unwrap());
    assert!(last.is_finite());
    println!(
        "closed loop, FMI 2.0 and FMI 3.0 (bit-identical): {STEPS} steps, p_mic[1] = {last:.6} Pa at t = {:.6} s",
        STEPS as f64 * H
    );
}
