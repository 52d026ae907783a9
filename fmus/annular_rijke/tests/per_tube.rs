//! Per-tube parameters of the AnnularRijke FMU through its C ABI: the documented rule (tube
//! k's value = all-tube parameter x `tube_Q[k]` / default), FMI 2.0 scalars `tube_Q[k]` and
//! FMI 3.0 arrays `tube_Q` giving the library's plant of the same rig bit for bit, and the
//! per-tube checks at ExitInitializationMode naming the tube and the variables.
#![cfg(all(target_os = "linux", target_arch = "x86_64"))]

use rijke_fmi_export::{Layout, Variables};
use rijke_fmi_test_support::build::own_so;
use rijke_fmi_test_support::{fmi2, fmi3};
use rijke_fmu_models::plant::{AnnularRijke, PlantVars};
use rijke_model::plant::{Plant, PlantConfig};
use rijke_model::rig::params::Tube;
use rijke_model::rig::RigParams;
use std::sync::OnceLock;

const H: f64 = 1.0 / 8192.0;
const STEPS: usize = 64;

fn layout() -> &'static Layout {
    static L: OnceLock<Layout> = OnceLock::new();
    L.get_or_init(|| Layout::new(PlantVars::declarations()))
}

fn so() -> std::path::PathBuf {
    own_so(env!("CARGO_PKG_NAME"), "AnnularRijke")
}

fn fmu2() -> fmi2::Fmu {
    fmi2::Fmu::new(
        fmi2::api_of(&so()),
        &rijke_fmi_export::fmi2::guid::<AnnularRijke>(),
        None,
    )
}

fn fmu3() -> fmi3::Fmu {
    fmi3::Fmu::new(
        fmi3::api_of(&so()),
        &rijke_fmi_export::fmi3::instantiation_token::<AnnularRijke>(),
        None,
        layout(),
    )
}

fn input(k: usize) -> [f64; 6] {
    std::array::from_fn(|j| 0.05 * ((k * (j + 1)) as f64 * 0.37).sin())
}

/// A general asymmetry: every tube different in heat gain, two tubes in length and grid
/// position, one in temperature; and an all-tube length that scales every tube.
struct Case {
    all_lt: f64,
    heat_gain: [f64; 12],
    lt: [f64; 12],
    xg: [f64; 12],
    t_ds: [f64; 12],
}

fn case() -> Case {
    let n = Tube::default();
    let mut c = Case {
        all_lt: 0.295,
        heat_gain: std::array::from_fn(|k| n.heat_gain * (1.0 + 0.01 * ((k as f64) * 1.3).sin())),
        lt: [n.lt; 12],
        xg: [n.xg; 12],
        t_ds: [n.t_ds; 12],
    };
    c.lt[2] = 0.287;
    c.xg[7] = 0.0885;
    c.t_ds[10] = 380.0;
    c
}

/// The rig by the documented rule, written out independently of the FMU's code.
fn library_rig(c: &Case) -> RigParams {
    let n = Tube::default();
    let mut rig = RigParams::hot();
    for (k, t) in rig.tubes.iter_mut().enumerate() {
        t.heat_gain = c.heat_gain[k];
        t.lt = c.lt[k] * (c.all_lt / n.lt);
        t.xg = c.xg[k];
        t.t_ds = c.t_ds[k];
    }
    rig
}

fn library_run(c: &Case) -> Vec<u64> {
    let mut p = Plant::new(PlantConfig {
        rig: library_rig(c),
        ..PlantConfig::default()
    })
    .unwrap();
    let mut bits = Vec::new();
    for k in 0..STEPS {
        p.step(&input(k), H).unwrap();
        bits.extend(p.p_mic().iter().map(|x| x.to_bits()));
    }
    bits
}

fn vr2(name: &str) -> u32 {
    fmi2::vr_in(layout(), name)
}

fn elements(name: &str) -> Vec<u32> {
    (1..=12).map(|k| vr2(&format!("{name}[{k}]"))).collect()
}

/// Sets `c` through the FMI 2.0 face: `Lt`, then 12 scalars per quantity.
fn set_case2(f: &fmi2::Fmu, c: &Case) {
    assert_eq!(f.set_real(&[vr2("Lt")], &[c.all_lt]), fmi2::OK);
    for (name, vals) in [
        ("tube_heat_gain", &c.heat_gain),
        ("tube_Lt", &c.lt),
        ("tube_xg", &c.xg),
        ("tube_T_ds", &c.t_ds),
    ] {
        assert_eq!(f.set_real(&elements(name), vals), fmi2::OK, "{name}");
    }
}

/// Sets `c` through the FMI 3.0 face: `Lt`, then one array value reference per quantity.
fn set_case3(f: &fmi3::Fmu, c: &Case) {
    assert_eq!(f.set_f64(&[f.vr("Lt")], &[c.all_lt]), fmi3::OK);
    let vrs = [
        f.vr("tube_heat_gain"),
        f.vr("tube_Lt"),
        f.vr("tube_xg"),
        f.vr("tube_T_ds"),
    ];
    let vals: Vec<f64> = [c.heat_gain, c.lt, c.xg, c.t_ds].concat();
    assert_eq!(f.set_f64(&vrs, &vals), fmi3::OK, "{}", f.rec.dump());
}

#[test]
fn fmi2_per_tube_scalars_give_the_library_plant() {
    let c = case();
    let f = fmu2();
    assert_eq!(f.setup(0.0, None), fmi2::OK);
    assert_eq!(f.enter(), fmi2::OK);
    set_case2(&f, &c);
    assert_eq!(f.exit(), fmi2::OK, "{}", f.rec.dump());
    let v_act: Vec<u32> = (1..=6).map(|j| vr2(&format!("v_act[{j}]"))).collect();
    let p_mic = elements("p_mic");
    let mut bits = Vec::new();
    for k in 0..STEPS {
        assert_eq!(f.set_real(&v_act, &input(k)), fmi2::OK);
        assert_eq!(f.step(k as f64 * H, H), fmi2::OK, "{}", f.rec.dump());
        bits.extend(f.get_real(&p_mic).unwrap().iter().map(|x| x.to_bits()));
    }
    assert_eq!(bits, library_run(&c), "FMI 2.0 face vs library");
}

#[test]
fn fmi3_per_tube_arrays_give_the_library_plant() {
    let c = case();
    let f = fmu3();
    assert_eq!(f.enter(), fmi3::OK);
    set_case3(&f, &c);
    assert_eq!(f.get_f64(&[f.vr("tube_xg")]).unwrap(), c.xg.to_vec());
    assert_eq!(f.exit(), fmi3::OK, "{}", f.rec.dump());
    let (v_act, p_mic) = (f.vr("v_act"), f.vr("p_mic"));
    let mut bits = Vec::new();
    for k in 0..STEPS {
        assert_eq!(f.set_f64(&[v_act], &input(k)), fmi3::OK);
        assert_eq!(f.step(k as f64 * H, H), fmi3::OK, "{}", f.rec.dump());
        bits.extend(f.get_f64(&[p_mic]).unwrap().iter().map(|x| x.to_bits()));
    }
    assert_eq!(bits, library_run(&c), "FMI 3.0 face vs library");
}

/// (variable, value, all-tube value set first, what the message must say)
type Refused = (
    &'static str,
    f64,
    Option<(&'static str, f64)>,
    &'static [&'static str],
);

/// A tube whose own values break xm < xg < Lt or leave an all-tube variable's range is
/// refused at ExitInitializationMode with a message naming the tube and the variables; the
/// instance stays in Initialization Mode (FMI 2.0) and runs once the value is fixed.
#[test]
fn fmi2_per_tube_checks_name_the_tube() {
    let cases: [Refused; 5] = [
        (
            "tube_xm[5]",
            0.095,
            None,
            &[
                "tube 5",
                "'tube_xm[5]' = 0.095",
                "must be smaller than xg = 0.09",
            ],
        ),
        (
            "tube_xg[9]",
            0.3,
            None,
            &[
                "tube 9",
                "'tube_xg[9]' = 0.3",
                "must be smaller than Lt = 0.29",
            ],
        ),
        (
            "tube_Lt[2]",
            0.08,
            None,
            &["tube 2", "xg = 0.09", "Lt = 0.08", "'tube_Lt[2]' = 0.08"],
        ),
        (
            "tube_heat_gain[12]",
            10.0,
            Some(("heat_gain", 1.0)),
            &[
                "tube 12",
                "heat_gain = 20",
                "outside [0, 10]",
                "'heat_gain' = 1 x",
            ],
        ),
        (
            "tube_T_us[1]",
            100.0,
            Some(("T_us", 200.0)),
            &[
                "tube 1",
                "T_us = 67.5",
                "outside [100, 2000]",
                "'tube_T_us[1]' = 100",
            ],
        ),
    ];
    let f = fmu2();
    for (name, x, all, needles) in cases {
        assert_eq!(f.reset(), fmi2::OK);
        assert_eq!(f.setup(0.0, None), fmi2::OK);
        assert_eq!(f.enter(), fmi2::OK);
        let restore = all.map(|(a, y)| {
            let v = vr2(a);
            let before = f.get_real(&[v]).unwrap()[0];
            assert_eq!(f.set_real(&[v], &[y]), fmi2::OK);
            (v, before)
        });
        let v = vr2(name);
        let good = f.get_real(&[v]).unwrap()[0];
        assert_eq!(
            f.set_real(&[v], &[x]),
            fmi2::OK,
            "{name} is in its own range"
        );
        f.rec.clear();
        assert_eq!(f.exit(), fmi2::ERROR, "{name} = {x} must be refused");
        let log = f.rec.dump();
        for n in needles {
            assert!(log.contains(n), "{name} = {x}: '{n}' missing in {log}");
        }
        assert_eq!(f.set_real(&[v], &[good]), fmi2::OK);
        if let Some((a, before)) = restore {
            assert_eq!(f.set_real(&[a], &[before]), fmi2::OK);
        }
        assert_eq!(f.exit(), fmi2::OK, "{name} fixed: {}", f.rec.dump());
        assert_eq!(f.step(0.0, H), fmi2::OK);
    }
}

/// The FMI 3.0 face refuses the same tube (as an array element) and recovers by Reset.
#[test]
fn fmi3_per_tube_checks_name_the_tube() {
    let f = fmu3();
    let n = Tube::default();
    let mut xm = [n.xm; 12];
    xm[3] = 0.1;
    assert_eq!(f.enter(), fmi3::OK);
    assert_eq!(f.set_f64(&[f.vr("tube_xm")], &xm), fmi3::OK);
    f.rec.clear();
    assert_eq!(f.exit(), fmi3::ERROR);
    let log = f.rec.dump();
    for n in ["tube 4", "'tube_xm[4]' = 0.1", "xg = 0.09"] {
        assert!(log.contains(n), "'{n}' missing in {log}");
    }
    assert_eq!(f.reset(), fmi3::OK);
    f.init();
    assert_eq!(f.step(0.0, H), fmi3::OK, "{}", f.rec.dump());
}

/// The FMI 2.0 `eig_*` calculated parameters of an instance set to `c` (or the nominal rig).
fn fmi2_modes(c: Option<&Case>) -> (i32, String, [Vec<f64>; 5]) {
    let f = fmu2();
    assert_eq!(f.setup(0.0, None), fmi2::OK);
    assert_eq!(f.enter(), fmi2::OK);
    if let Some(c) = c {
        set_case2(&f, c);
    }
    assert_eq!(f.exit(), fmi2::OK, "{}", f.rec.dump());
    let n = f.get_integer(&[vr2("eig_count")]).unwrap()[0];
    let labels = f.get_string(&[vr2("eig_labels")]).unwrap().remove(0);
    let arr = |name: &str| {
        let vrs: Vec<u32> = (1..=rijke_fmu_models::plant::EIG_SLOTS)
            .map(|k| vr2(&format!("{name}[{k}]")))
            .collect();
        f.get_real(&vrs).unwrap()
    };
    let vals = [
        "eig_freq",
        "eig_growth_rate",
        "eig_fraction_m5c",
        "eig_fraction_m5s",
        "eig_fraction_m6c",
    ]
    .map(arr);
    (n, labels, vals)
}

/// The nominal rig's eigenvalues near the unstable modes, read from the FMU after
/// initialization: the paper's m = 5 pair at 557 Hz and cos 6 at 560 Hz, growing at 0.31 and
/// 0.45 1/s (Fig. 12), the pair degenerate.
#[test]
fn fmi2_eigenvalues_of_the_nominal_rig_are_the_papers() {
    let (n, labels, [freq, growth, f5c, f5s, f6c]) = fmi2_modes(None);
    let labels: Vec<&str> = labels.split(',').collect();
    assert_eq!(labels.len(), n as usize);
    let at = |l: &str| {
        labels
            .iter()
            .position(|x| *x == l)
            .unwrap_or_else(|| panic!("{l}: {labels:?}"))
    };
    let (a, b, c6) = (at("m5a"), at("m5b"), at("m6"));
    assert!(
        (freq[a] - 557.3).abs() < 0.1 && (freq[c6] - 560.2).abs() < 0.1,
        "{freq:?}"
    );
    assert!(
        (growth[a] - 0.31).abs() < 0.01 && (growth[c6] - 0.45).abs() < 0.01,
        "{growth:?}"
    );
    assert!((freq[b] - freq[a]).abs() < 1e-9);
    assert!(f5c[a] + f5s[a] > 0.999 && f6c[c6] > 0.999);
    // Slots beyond the count are zero.
    assert!(freq[n as usize..].iter().all(|&x| x == 0.0));
}

/// A general asymmetry: the FMU's eigenvalues are the full 976-state matrix's (an
/// independent dense solve) in the band, and equal the library's `unstable_modes` of the
/// same rig; the FMI 3.0 arrays hold the same values.
#[test]
fn eigenvalues_of_an_asymmetric_rig_are_the_full_matrixs() {
    use rijke_model::plant::modes::{unstable_modes, BAND_HZ, MIN_GROWTH};
    let c = case();
    let (n, labels, [freq, growth, f5c, f5s, f6c]) = fmi2_modes(Some(&c));
    let rig = library_rig(&c);
    let lib = unstable_modes(&rig).unwrap();
    assert_eq!(n as usize, lib.len());
    let lib_labels: Vec<&str> = lib.iter().map(|m| m.label.as_str()).collect();
    assert_eq!(labels, lib_labels.join(","));
    for (k, m) in lib.iter().enumerate() {
        assert_eq!(
            [freq[k], growth[k], f5c[k], f5s[k], f6c[k]],
            [
                m.freq_hz,
                m.growth_rate,
                m.fraction[0],
                m.fraction[1],
                m.fraction[2]
            ]
        );
    }
    let net = rijke_model::rig::network::build(&rig, rig.speakers.gain).unwrap();
    let full = rijke_model::lti::eig::eigenvalues(&net.ss.a).unwrap();
    let two_pi = 2.0 * std::f64::consts::PI;
    let in_band: Vec<_> = full
        .iter()
        .filter(|l| {
            let f = l.im / two_pi;
            f >= BAND_HZ.0 && f <= BAND_HZ.1 && l.re > MIN_GROWTH
        })
        .collect();
    assert_eq!(in_band.len(), n as usize, "{in_band:?}");
    for k in 0..n as usize {
        let (re, im) = (growth[k], two_pi * freq[k]);
        let d = in_band
            .iter()
            .map(|w| (w.re - re).hypot(w.im - im))
            .fold(f64::INFINITY, f64::min);
        assert!(
            d < 1e-8 * im,
            "mode {k} ({re} + {im} i) vs the full matrix: {d:e}"
        );
    }
    // The pair splits.
    let f = |l: &str| freq[labels.split(',').position(|x| x == l).unwrap()];
    assert!(f("m5b") - f("m5a") > 1e-3, "{labels} {freq:?}");

    let f3 = fmu3();
    assert_eq!(f3.enter(), fmi3::OK);
    set_case3(&f3, &c);
    assert_eq!(f3.exit(), fmi3::OK, "{}", f3.rec.dump());
    assert_eq!(f3.get_i32(&[f3.vr("eig_count")]).unwrap(), vec![n]);
    assert_eq!(
        f3.get_string(&[f3.vr("eig_labels")]).unwrap(),
        vec![labels.clone()]
    );
    assert_eq!(f3.get_f64(&[f3.vr("eig_freq")]).unwrap(), freq);
    assert_eq!(f3.get_f64(&[f3.vr("eig_growth_rate")]).unwrap(), growth);
}

/// In Initialization Mode a Get of the eigenvalues or of an output computes them from the
/// parameters set so far: the nominal rig's, then the asymmetric rig's once it is set, the
/// values ExitInitializationMode then keeps (bit for bit). A Get of a parameter never
/// needs that; invalid parameters refuse the Get of a computed value, naming the tube, and
/// a corrected value computes again.
#[test]
fn fmi2_calculated_values_in_initialization_mode_follow_the_parameters() {
    let c = case();
    let f = fmu2();
    assert_eq!(f.setup(0.0, None), fmi2::OK);
    assert_eq!(f.enter(), fmi2::OK);
    let freq: Vec<u32> = (1..=3).map(|k| vr2(&format!("eig_freq[{k}]"))).collect();
    let (p_mic, count) = (elements("p_mic"), vr2("eig_count"));
    let nominal = f.get_real(&freq).unwrap();
    let (want_n, _, [want_freq, ..]) = fmi2_modes(None);
    assert_eq!(nominal, want_freq[..3].to_vec());
    assert_eq!(f.get_integer(&[count]).unwrap(), vec![want_n]);
    set_case2(&f, &c);
    let in_init = f.get_real(&freq).unwrap();
    let p_in_init = f.get_real(&p_mic).unwrap();
    assert_ne!(in_init, nominal, "the values follow the parameters");
    assert!(p_in_init.iter().any(|&p| p != 0.0), "{p_in_init:?}");
    assert_eq!(f.exit(), fmi2::OK, "{}", f.rec.dump());
    let bits = |v: Vec<f64>| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(f.get_real(&freq).unwrap()), bits(in_init));
    assert_eq!(bits(f.get_real(&p_mic).unwrap()), bits(p_in_init));

    assert_eq!(f.reset(), fmi2::OK);
    assert_eq!(f.setup(0.0, None), fmi2::OK);
    assert_eq!(f.enter(), fmi2::OK);
    assert_eq!(f.set_real(&[vr2("tube_xg[4]")], &[0.3]), fmi2::OK);
    assert_eq!(f.get_real(&[vr2("tube_xg[4]")]).unwrap(), vec![0.3]);
    f.rec.clear();
    assert!(f.get_real(&freq).is_err(), "invalid parameters");
    let log = f.rec.dump();
    assert!(
        log.contains("tube 4") && log.contains("invalid parameters"),
        "{log}"
    );
    assert_eq!(f.set_real(&[vr2("tube_xg[4]")], &[0.0885]), fmi2::OK);
    assert!(f.get_real(&freq).is_ok(), "{}", f.rec.dump());
    assert_eq!(f.exit(), fmi2::OK);
}
