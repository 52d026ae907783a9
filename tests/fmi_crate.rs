//! The two packaged FMUs through an independent importer, the `fmi` crate (crates.io), with
//! a minimal fixed-step master written here: the paper's scenario reproduces the in-process
//! run bit for bit, as it does through the project's own master (tests/cosim.rs).
//!
//! Off by default (fmi-sys runs bindgen, which needs libclang):
//! `cargo test --release --features fmi-import --test fmi_crate`.
#![cfg(feature = "fmi-import")]

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::traits::FmiImport;
use rijke::experiment::scenario::{run_in_process, Scenario};
use rijke_model::control::design::design;
use rijke_model::rig::RigParams;

const H: f64 = 1.0 / 8192.0;
const MODES: [&str; 3] = ["m5c", "m5s", "m6c"];

/// Value references of `names` in the FMU's parsed model description.
fn vrs<S: AsRef<str>>(import: &Fmi2Import, names: &[S]) -> Vec<u32> {
    let md = import.model_description();
    names
        .iter()
        .map(|n| {
            md.model_variable_by_name(n.as_ref())
                .unwrap_or_else(|e| panic!("{}: {e:?}", n.as_ref()))
                .value_reference
        })
        .collect()
}

fn indexed(base: &str, n: usize) -> Vec<String> {
    (1..=n).map(|i| format!("{base}[{i}]")).collect()
}

/// Instantiates (logging off: no categories are ever passed to the FMU), sets `reals` and
/// `booleans`, and initialises at t = 0.
fn start(
    import: &Fmi2Import,
    name: &str,
    reals: &[(&str, f64)],
    booleans: &[(&str, bool)],
    stop: f64,
) -> InstanceCS {
    let mut i = import.instantiate_cs(name, false, false).unwrap();
    for (var, v) in reals {
        Common::set_real(&mut i, &vrs(import, &[var]), &[*v]).unwrap();
    }
    for (var, v) in booleans {
        Common::set_boolean(&mut i, &vrs(import, &[var]), &[*v as i32]).unwrap();
    }
    Common::setup_experiment(&mut i, None, 0.0, Some(stop)).unwrap();
    Common::enter_initialization_mode(&mut i).unwrap();
    Common::exit_initialization_mode(&mut i).unwrap();
    i
}

/// The recorded trace equals the in-process run of the scenario with `t_on` and `stop`, bit
/// for bit.
fn assert_equals_the_in_process_run(
    t_on: [f64; 3],
    stop: f64,
    t_rec: &[f64],
    p3: &[f64],
    modal: &[Vec<f64>; 3],
) {
    let sc = Scenario {
        t_on: t_on.map(Some),
        stop,
        ..Scenario::simulation()
    };
    let b = run_in_process(&sc, &design(&RigParams::hot()).unwrap()).unwrap();
    assert_eq!(t_rec, b.t);
    for k in 0..t_rec.len() {
        assert_eq!(
            p3[k].to_bits(),
            b.p3[k].to_bits(),
            "p_mic[3] at t = {}",
            t_rec[k]
        );
        for (i, (a, b)) in modal.iter().zip(&b.modal).enumerate() {
            assert_eq!(
                a[k].to_bits(),
                b[k].to_bits(),
                "mode {i} at t = {}",
                t_rec[k]
            );
        }
    }
}

#[test]
fn fmi_crate_run_of_the_fmus_equals_the_in_process_run() {
    let dir = rijke::package::target_dir().join("fmu-test-fmi");
    let files = rijke::package::package_all(&dir).expect("packaging the FMUs");
    let t_on = [0.6, 1.0, 0.2];
    let stop = 1.5;

    // The imports own the unpacked FMUs (binaries/, resources/): they outlive the instances.
    let plant_fmu: Fmi2Import = fmi::import::from_path(&files.fmi2[0]).unwrap();
    let ctl_fmu: Fmi2Import = fmi::import::from_path(&files.fmi2[1]).unwrap();

    let enable: Vec<String> = MODES.iter().map(|m| format!("enable_{m}")).collect();
    let ton: Vec<String> = MODES.iter().map(|m| format!("t_on_{m}")).collect();
    let booleans: Vec<(&str, bool)> = enable.iter().map(|s| (s.as_str(), true)).collect();
    let reals: Vec<(&str, f64)> = ton.iter().map(|s| s.as_str()).zip(t_on).collect();

    let mut plant = start(&plant_fmu, "plant", &[], &[], stop);
    let mut ctl = start(&ctl_fmu, "controller", &reals, &booleans, stop);

    let p_out = vrs(&plant_fmu, &indexed("p_mic", 12));
    let p_in = vrs(&ctl_fmu, &indexed("p_mic", 12));
    let v_out = vrs(&ctl_fmu, &indexed("v_act", 6));
    let v_in = vrs(&plant_fmu, &indexed("v_act", 6));
    let rec = vrs(&plant_fmu, &["p_mic[3]", "p_m5c", "p_m5s", "p_m6c"]);

    let n = (stop / H).round() as usize;
    let (mut t_rec, mut p3, mut modal) = (Vec::new(), Vec::new(), [vec![], vec![], vec![]]);
    let (mut p, mut v, mut r) = ([0.0; 12], [0.0; 6], [0.0; 4]);
    for k in 0..n {
        let t = k as f64 * H;
        Common::get_real(&mut plant, &rec, &mut r).unwrap();
        t_rec.push(t);
        p3.push(r[0]);
        for i in 0..3 {
            modal[i].push(r[1 + i]);
        }
        Common::get_real(&mut plant, &p_out, &mut p).unwrap();
        Common::set_real(&mut ctl, &p_in, &p).unwrap();
        Common::get_real(&mut ctl, &v_out, &mut v).unwrap();
        Common::set_real(&mut plant, &v_in, &v).unwrap();
        plant.do_step(t, H, true).unwrap();
        ctl.do_step(t, H, true).unwrap();
    }
    Common::terminate(&mut plant).unwrap();
    Common::terminate(&mut ctl).unwrap();
    drop((plant, ctl));

    assert_equals_the_in_process_run(t_on, stop, &t_rec, &p3, &modal);
}

/// The FMI 3.0 FMUs through the `fmi` crate's FMI 3 importer: arrays (`p_mic` Float64[12],
/// `v_act` Float64[6]) travel whole, the run reproduces the in-process one bit for bit.
#[test]
fn fmi_crate_fmi3_run_of_the_fmus_equals_the_in_process_run() {
    use fmi::fmi3::import::Fmi3Import;
    use fmi::fmi3::{CoSimulation as Cs3, Common as Common3, Fmi3Model, GetSet};

    let dir = rijke::package::target_dir().join("fmu-test-fmi3");
    let files = rijke::package::package_all(&dir).expect("packaging the FMUs");
    let t_on = [0.6, 1.0, 0.2];
    let stop = 1.5;
    let plant_fmu: Fmi3Import =
        fmi::import::from_path(lowercase_base_units(&files.fmi3[0])).unwrap();
    let ctl_fmu: Fmi3Import = fmi::import::from_path(lowercase_base_units(&files.fmi3[1])).unwrap();
    let vr = |import: &Fmi3Import, name: &str| -> u32 {
        import
            .model_description()
            .model_variables
            .find_by_name(name)
            .unwrap_or_else(|| panic!("no variable {name}"))
            .value_reference()
    };
    let mut plant = plant_fmu
        .instantiate_cs("plant", false, false, false, false, &[])
        .unwrap();
    let mut ctl = ctl_fmu
        .instantiate_cs("controller", false, false, false, false, &[])
        .unwrap();
    for (m, t) in MODES.iter().zip(t_on) {
        let e = vr(&ctl_fmu, &format!("enable_{m}"));
        GetSet::set_boolean(&mut ctl, &[e], &[true]).unwrap();
        let v = vr(&ctl_fmu, &format!("t_on_{m}"));
        GetSet::set_float64(&mut ctl, &[v], &[t]).unwrap();
    }
    for i in [&mut plant, &mut ctl] {
        Common3::enter_initialization_mode(i, None, 0.0, Some(stop)).unwrap();
        Common3::exit_initialization_mode(i).unwrap();
    }
    let (p_out, p_in) = (vr(&plant_fmu, "p_mic"), vr(&ctl_fmu, "p_mic"));
    let (v_out, v_in) = (vr(&ctl_fmu, "v_act"), vr(&plant_fmu, "v_act"));
    let modal_vrs: Vec<u32> = ["p_m5c", "p_m5s", "p_m6c"]
        .iter()
        .map(|n| vr(&plant_fmu, n))
        .collect();
    let n = (stop / H).round() as usize;
    let (mut t_rec, mut p3, mut modal) = (Vec::new(), Vec::new(), [vec![], vec![], vec![]]);
    let (mut p, mut v, mut m) = ([0.0; 12], [0.0; 6], [0.0; 3]);
    for k in 0..n {
        let t = k as f64 * H;
        GetSet::get_float64(&mut plant, &[p_out], &mut p).unwrap();
        GetSet::get_float64(&mut plant, &modal_vrs, &mut m).unwrap();
        t_rec.push(t);
        p3.push(p[2]);
        for i in 0..3 {
            modal[i].push(m[i]);
        }
        GetSet::set_float64(&mut ctl, &[p_in], &p).unwrap();
        GetSet::get_float64(&mut ctl, &[v_out], &mut v).unwrap();
        GetSet::set_float64(&mut plant, &[v_in], &v).unwrap();
        for i in [&mut plant, &mut ctl] {
            let (mut event, mut term, mut early, mut last) = (false, false, false, 0.0);
            Cs3::do_step(i, t, H, true, &mut event, &mut term, &mut early, &mut last).unwrap();
            assert!(!event && !term && !early && last == t + H);
        }
    }
    Common3::terminate(&mut plant).unwrap();
    Common3::terminate(&mut ctl).unwrap();
    drop((plant, ctl));

    assert_equals_the_in_process_run(t_on, stop, &t_rec, &p3, &modal);
}

/// A copy of the FMI 3.0 FMU `fmu` whose description fmi-schema 0.8 (the `fmi` crate's
/// parser, strict about unknown attributes) can read. Two of its gaps against the v3.0.2
/// XSD are worked around: it reads `<BaseUnit>` with lowercase `a`/`k` where `fmi3Unit.xsd`
/// names them `A` and `K`, and its Float64 lacks the `unit` attribute of
/// `fmi3RealVariableAttributes`. So `A`/`K` are spelled `a`/`k` and the variables' `unit`
/// attributes dropped; everything else (binary, resources, the instantiation token the
/// binary checks) is the original's.
fn lowercase_base_units(fmu: &std::path::Path) -> std::path::PathBuf {
    use std::io::{Read, Write};
    let mut zin = zip::ZipArchive::new(std::fs::File::open(fmu).unwrap()).unwrap();
    let out = fmu.with_extension("fmi-crate.fmu");
    let mut zout = zip::ZipWriter::new(std::fs::File::create(&out).unwrap());
    for i in 0..zin.len() {
        let mut f = zin.by_index(i).unwrap();
        let name = f.name().unwrap().to_string();
        let opts = zip::write::SimpleFileOptions::default()
            .unix_permissions(f.unix_mode().unwrap_or(0o644));
        if f.is_dir() {
            zout.add_directory(name, opts).unwrap();
            continue;
        }
        let mut data = Vec::new();
        f.read_to_end(&mut data).unwrap();
        if name == "modelDescription.xml" {
            let xml = String::from_utf8(data).unwrap();
            let fixed: Vec<String> = xml
                .lines()
                .map(|l| {
                    let t = l.trim_start();
                    if t.starts_with("<BaseUnit") {
                        l.replace(" A=\"", " a=\"").replace(" K=\"", " k=\"")
                    } else if t.starts_with("<Float64") {
                        match l.find(" unit=\"") {
                            Some(i) => {
                                let end = i + 7 + l[i + 7..].find('"').unwrap() + 1;
                                format!("{}{}", &l[..i], &l[end..])
                            }
                            None => l.to_string(),
                        }
                    } else {
                        l.to_string()
                    }
                })
                .collect();
            data = (fixed.join("\n") + "\n").into_bytes();
        }
        zout.start_file(name, opts).unwrap();
        zout.write_all(&data).unwrap();
    }
    zout.finish().unwrap();
    out
}
