//! Modal LQG design (paper Sect. 4) against the paper's numbers and independent computations.

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;
use rijke_model::control::closed_loop::{self, summarise};
use rijke_model::control::design::{design, Design};
use rijke_model::control::modal::{minimal_model, symmetry_model};
use rijke_model::control::runtime::ModalController;
use rijke_model::lti::c2d::c2d_zoh;
use rijke_model::lti::eig::eigenvalues;
use rijke_model::lti::freq::{eval, HessenbergEvaluator};
use rijke_model::rig::analysis::siso;
use rijke_model::rig::modal::{Azimuthal, CONTROLLED};
use rijke_model::rig::{network, RigParams};
use std::f64::consts::PI;
use std::sync::OnceLock;

fn nominal() -> &'static Design {
    static D: OnceLock<Design> = OnceLock::new();
    D.get_or_init(|| design(&RigParams::hot()).unwrap())
}

fn jw(f: f64) -> Complex64 {
    Complex64::new(0.0, 2.0 * PI * f)
}

#[test]
fn minimal_orders_through_symmetry_blocks_and_staircase_agree() {
    let d = nominal();
    for m in &d.modes {
        let o = &m.orders;
        let (block, min) = if m.pattern.m == 5 { (83, 82) } else { (61, 60) };
        assert_eq!(o.projection, 976);
        assert_eq!(o.symmetry_block, block, "{}", m.label);
        assert_eq!(o.minimal, min, "{}", m.label);
        assert_eq!(o.staircase_minreal, min, "{}: staircase minreal", m.label);
        assert_eq!((o.reduced, o.n_unstable), (12, 2), "{}", m.label);
    }
    for az in CONTROLLED {
        let mm = minimal_model(&RigParams::hot(), az, 1.0).unwrap();
        assert_eq!(mm.removed, 1, "one slug mode per block");
        assert!(
            mm.max_coupling < 1e-12,
            "slug mode coupling {}",
            mm.max_coupling
        );
    }
}

#[test]
fn cos_and_sin_m5_models_are_identical() {
    let p = RigParams::hot();
    let (c, s) = (
        symmetry_model(&p, Azimuthal::cos(5), 1.0).unwrap(),
        symmetry_model(&p, Azimuthal::sin(5), 1.0).unwrap(),
    );
    for f in [200.0, 557.0, 900.0, 2000.0] {
        let (a, b) = (eval(&c, jw(f))[(0, 0)], eval(&s, jw(f))[(0, 0)]);
        assert!((a - b).norm() < 1e-9 * a.norm(), "{f} Hz: {a} vs {b}");
    }
    assert!(nominal().sin_cos_mismatch < 1e-9);
}

#[test]
fn minimal_model_matches_the_976_state_projection() {
    let p = RigParams::hot();
    let net = network::build(&p, 1.0).unwrap();
    for az in [Azimuthal::cos(5), Azimuthal::sin(5), Azimuthal::cos(6)] {
        let l = az.label();
        let mut full = siso(&net, &format!("v_act[{l}]"), &format!("p_mic[{l}]")).unwrap();
        // The modal models are in units of p / (rho c)_us.
        full.c /= rijke_model::control::modal::measurement_scale(&p);
        let ev = HessenbergEvaluator::new(&full);
        let min = minimal_model(&p, az, 1.0).unwrap().sys;
        let mut worst: f64 = 0.0;
        for k in 0..=90 {
            let f = 100.0 + 10.0 * k as f64;
            let (a, b) = (ev.eval_ij(jw(f), 0, 0), eval(&min, jw(f))[(0, 0)]);
            worst = worst.max((a - b).norm() / a.norm());
        }
        assert!(worst < 1e-6, "{l}: relative difference {worst:e}");
    }
}

#[test]
fn residuals_small_and_reduced_loops_stable() {
    for m in &nominal().modes {
        let r = &m.continuous.residuals;
        assert!(r.lyap.0 < 1e-8 && r.lyap.1 < 1e-8, "{}: {:?}", m.label, r);
        assert!(
            r.care_lqr < 1e-8 && r.care_kalman < 1e-8,
            "{}: {:?}",
            m.label,
            r
        );
        // reduced model + its controller, built here from K and L independently of
        // lqg_controller: [[A, -B K], [L C, A - B K - L C]]
        let red = &m.continuous.reduced;
        let (k, l) = (&m.continuous.k, &m.continuous.l);
        let n = red.order();
        let mut a = DMatrix::zeros(2 * n, 2 * n);
        a.view_mut((0, 0), (n, n)).copy_from(&red.a);
        a.view_mut((0, n), (n, n)).copy_from(&(-&red.b * k));
        a.view_mut((n, 0), (n, n)).copy_from(&(l * &red.c));
        a.view_mut((n, n), (n, n))
            .copy_from(&(&red.a - &red.b * k - l * &red.c));
        let ev = eigenvalues(&a).unwrap();
        let re = ev.iter().map(|z| z.re).fold(f64::NEG_INFINITY, f64::max);
        assert!(re < 0.0, "{}: reduced closed loop max Re {re}", m.label);
    }
}

#[test]
fn sampled_reduced_loops_stable() {
    for m in &nominal().modes {
        let red = &m.continuous.reduced;
        let n = red.order();
        // Sampled: ZOH reduced plant with the runtime-form controller.
        let pd = c2d_zoh(red, m.controller.h);
        let (ac, bc, cc, dc) = m.controller.closed_form();
        let mut ad = DMatrix::zeros(2 * n, 2 * n);
        ad.view_mut((0, 0), (n, n))
            .copy_from(&(&pd.a + &pd.b * &pd.c * dc));
        ad.view_mut((0, n), (n, n)).copy_from(&(&pd.b * &cc));
        ad.view_mut((n, 0), (n, n)).copy_from(&(&bc * &pd.c));
        ad.view_mut((n, n), (n, n)).copy_from(&ac);
        let rho = eigenvalues(&ad)
            .unwrap()
            .iter()
            .map(|z| z.norm())
            .fold(0.0, f64::max);
        assert!(
            rho < 1.0,
            "{}: sampled reduced loop spectral radius {rho}",
            m.label
        );
    }
}

#[test]
fn reduced_models_close_to_the_full_modal_models() {
    let p = RigParams::hot();
    for m in &nominal().modes {
        let full = minimal_model(&p, m.pattern, 1.0).unwrap().sys;
        let red = &m.continuous.reduced;
        let f: Vec<f64> = (0..=600).map(|k| 300.0 + k as f64).collect();
        let g: Vec<Complex64> = f.iter().map(|&f| eval(&full, jw(f))[(0, 0)]).collect();
        let gr: Vec<Complex64> = f.iter().map(|&f| eval(red, jw(f))[(0, 0)]).collect();
        let pmax = g.iter().map(|z| z.norm()).fold(0.0, f64::max);
        let err = g
            .iter()
            .zip(&gr)
            .map(|(a, b)| (a - b).norm())
            .fold(0.0, f64::max);
        assert!(err / pmax < 0.01, "{}: {:.2e}", m.label, err / pmax);
        let ires = g
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.norm().partial_cmp(&b.1.norm()).unwrap())
            .unwrap()
            .0;
        let fres = f[ires];
        assert!((550.0..570.0).contains(&fres), "resonance at {fres}");
        for (i, &fi) in f.iter().enumerate() {
            if (fi - fres).abs() <= 60.0 {
                let dphi = (gr[i] / g[i]).arg().to_degrees().abs();
                assert!(dphi < 10.0, "{} at {fi} Hz: phase error {dphi}", m.label);
            }
        }
    }
}

/// Simulates the reduced m = 5 model (ZOH) under the runtime controller, all controllers
/// fed with the same modal pressure pattern: cos 5 only is excited.
#[test]
fn inactive_estimator_tracks_and_switch_on_is_bumpless() {
    let d = nominal();
    let m = &d.modes[0];
    let red = &m.continuous.reduced;
    let pd = c2d_zoh(red, m.controller.h);
    let mut ctl = ModalController::new(d).unwrap();
    let n_on = 4000usize; // ~0.49 s inactive, then on
    let t_on = n_on as f64 * m.controller.h;
    ctl.set(0, true, t_on);
    // A start with 1 Pa-ish modal pressure along the unstable part.
    let mut x = DVector::from_fn(red.order(), |i, _| if i >= 10 { 1e-2 } else { 0.0 });
    let e_mic = DVector::from_row_slice(&m.e_mic);
    let e_act = DVector::from_row_slice(&m.e_act);
    let mut first_err = None;
    let mut last_err = 0.0;
    let mut u_before = 0.0;
    let mut u_first = 0.0;
    for k in 0..n_on + 2000 {
        let t = k as f64 * m.controller.h;
        let y = (&red.c * &x)[(0, 0)];
        let p_mic: [f64; 12] = std::array::from_fn(|i| e_mic[i] * y * d.measurement_scale);
        let v = ctl.step(t, &p_mic);
        // modal actuation seen by the m = 5 cos plant (design gain 1): e_act^T v * scale
        let u: f64 = (0..6).map(|j| e_act[j] * v[j]).sum::<f64>() * d.actuation_scale;
        if k < n_on {
            assert!(u.abs() < 1e-12, "inactive controller applied {u}");
            // the command it would give: -K x_hat with the estimate before the update
            let xt = &ctl.modes[0].z;
            let cmd: f64 = (0..xt.len())
                .map(|j| m.controller.cz[j] * xt[j])
                .sum::<f64>()
                + m.controller.dy * y;
            u_before = cmd;
            let err = (0..x.len())
                .map(|j| (x[j] - xt[j]).powi(2))
                .sum::<f64>()
                .sqrt()
                / x.norm();
            first_err.get_or_insert(err);
            last_err = err;
        } else if k == n_on {
            u_first = u;
        }
        x = &pd.a * &x + &pd.b * u;
    }
    let first_err = first_err.unwrap();
    // The sampled estimator (Tustin of a much faster continuous estimator) does not
    // converge exactly against the ZOH plant; require a clear decay.
    assert!(
        last_err < 0.2 * first_err,
        "estimate error {first_err} -> {last_err}"
    );
    // Bumpless: the first applied command continues the inactive command sequence (one
    // sample of plant motion apart), not a jump from a stale estimate.
    assert!(
        (u_first - u_before).abs() < 0.2 * u_before.abs().max(1e-12),
        "jump at switch-on: {u_before} -> {u_first}"
    );
}

#[test]
fn runtime_state_roundtrip_and_bad_input() {
    let mut ctl = ModalController::new(nominal()).unwrap();
    for i in 0..3 {
        ctl.set(i, true, 0.0);
    }
    let p: [f64; 12] = std::array::from_fn(|k| (k as f64).sin());
    for k in 0..50 {
        ctl.step(k as f64 / 8192.0, &p);
    }
    let bytes = ctl.to_bytes();
    let saved = ctl.state();
    let mut other = ModalController::new(nominal()).unwrap();
    other.from_bytes(&bytes).unwrap();
    assert_eq!(other.state(), saved);
    let mut third = ModalController::new(nominal()).unwrap();
    third.restore(&saved).unwrap();
    let (a, b) = (ctl.step(1.0, &p), third.step(1.0, &p));
    assert_eq!(a, b);
    assert!(other.from_bytes(&bytes[..3]).is_err());
    let bad = [
        f64::NAN,
        f64::INFINITY,
        -f64::INFINITY,
        1e308,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ];
    for k in 0..100 {
        let v = ctl.step(k as f64, &bad);
        assert!(v.iter().all(|x| !x.is_nan()));
    }
    let json = serde_json::to_string(&ctl).unwrap();
    let mut back: ModalController = serde_json::from_str(&json).unwrap();
    back.step(0.0, &p);
    let djson = serde_json::to_string(nominal()).unwrap();
    let d2: Design = serde_json::from_str(&djson).unwrap();
    assert_eq!(d2.plant_hash, nominal().plant_hash);
}

/// Closed loops with the complete plant: which modes remain unstable.
fn unstable_modes_continuous(active: &[usize]) -> (usize, f64) {
    let d = nominal();
    let net = network::build(&d.params, d.actuation_scale).unwrap();
    let plant = closed_loop::speaker_to_mics(&net).unwrap();
    let ctrls: Vec<_> = active
        .iter()
        .map(|&i| (d.modes[i].pattern, d.modes[i].continuous.controller()))
        .collect();
    let refs: Vec<_> = ctrls.iter().map(|(a, c)| (*a, c)).collect();
    let ev = eigenvalues(&closed_loop::continuous(
        &plant,
        &refs,
        closed_loop::Scales::of(d),
    ))
    .unwrap();
    let s = summarise(&ev, None);
    println!("continuous {active:?}: {s:?}");
    let n_unstable = ev.iter().filter(|z| z.norm() >= 1e-3 && z.re > 0.0).count();
    (n_unstable, s.max_growth_rate)
}

#[test]
fn complete_continuous_loop_stable_with_all_three() {
    let (n, g) = unstable_modes_continuous(&[0, 1, 2]);
    assert_eq!(n, 0, "max growth rate {g}");
}

#[test]
fn complete_sampled_loop_stable_with_all_three() {
    let d = nominal();
    let net = network::build(&d.params, d.actuation_scale).unwrap();
    let pd = closed_loop::sampled_plant(&net, 1.0 / d.sample_rate_hz).unwrap();
    let c: Vec<_> = d
        .modes
        .iter()
        .map(|m| (m.pattern, &m.controller, true))
        .collect();
    let ev = eigenvalues(&closed_loop::discrete(&pd, &c, closed_loop::Scales::of(d))).unwrap();
    let s = summarise(&ev, Some(1.0 / d.sample_rate_hz));
    println!("{s:?}");
    assert_eq!(s.structural_zeros, 12);
    assert!(s.max_growth_rate < 0.0, "{s:?}");
}

/// Frequencies (Hz) of the unstable eigenvalues (Im > 0) of the complete sampled loop with
/// the controllers `active` switched on (the others run their estimators, output zero).
fn unstable_frequencies_sampled(active: &[usize]) -> Vec<f64> {
    let d = nominal();
    let h = 1.0 / d.sample_rate_hz;
    let net = network::build(&d.params, d.actuation_scale).unwrap();
    let pd = closed_loop::sampled_plant(&net, h).unwrap();
    let c: Vec<_> = d
        .modes
        .iter()
        .enumerate()
        .map(|(i, m)| (m.pattern, &m.controller, active.contains(&i)))
        .collect();
    let ev = eigenvalues(&closed_loop::discrete(&pd, &c, closed_loop::Scales::of(d))).unwrap();
    let mut f: Vec<f64> = ev
        .iter()
        .filter(|z| (*z - 1.0).norm() > 1e-6)
        .map(|z| z.ln() / h)
        .filter(|s| s.re > 0.0 && s.im > 0.0)
        .map(|s| s.im / (2.0 * std::f64::consts::PI))
        .collect();
    f.sort_by(|a, b| a.partial_cmp(b).unwrap());
    f
}

fn unstable_frequencies_continuous(active: &[usize]) -> Vec<f64> {
    let d = nominal();
    let net = network::build(&d.params, d.actuation_scale).unwrap();
    let plant = closed_loop::speaker_to_mics(&net).unwrap();
    let ctrls: Vec<_> = active
        .iter()
        .map(|&i| (d.modes[i].pattern, d.modes[i].continuous.controller()))
        .collect();
    let refs: Vec<_> = ctrls.iter().map(|(a, c)| (*a, c)).collect();
    let ev = eigenvalues(&closed_loop::continuous(
        &plant,
        &refs,
        closed_loop::Scales::of(d),
    ))
    .unwrap();
    let mut f: Vec<f64> = ev
        .iter()
        .filter(|z| z.norm() >= 1e-3 && z.re > 0.0 && z.im > 0.0)
        .map(|z| z.im / (2.0 * std::f64::consts::PI))
        .collect();
    f.sort_by(|a, b| a.partial_cmp(b).unwrap());
    f
}

/// The open-loop unstable frequencies of m = 5 and m = 6 (Hz), from the network model.
fn open_loop_unstable() -> (f64, f64) {
    let rows = rijke_model::rig::analysis::eigen_rows(&RigParams::hot()).unwrap();
    let f = |m: usize| {
        rows.iter()
            .find(|r| r.m == Some(m) && r.kind == "acoustic" && r.growth_rate > 0.0)
            .unwrap()
            .freq_hz
    };
    (f(5), f(6))
}

#[test]
fn each_controller_stabilises_only_its_own_mode() {
    // Paper Sect. 6.1: m = 6 alone leaves the m = 5 pair; the m = 5 pair alone leaves cos 6;
    // cos 6 + cos 5 leaves sin 5.
    let (f5, f6) = open_loop_unstable();
    let near = |f: &[f64], target: f64, n: usize| {
        f.len() == n && f.iter().all(|x| (x - target).abs() < 0.5)
    };
    for unstable in [
        unstable_frequencies_continuous,
        unstable_frequencies_sampled,
    ] {
        let only6 = unstable(&[2]);
        assert!(
            near(&only6, f5, 2),
            "m=6 only: unstable at {only6:?}, expected the m=5 pair at {f5}"
        );
        let only5 = unstable(&[0, 1]);
        assert!(
            near(&only5, f6, 1),
            "m=5 pair only: unstable at {only5:?}, expected cos 6 at {f6}"
        );
        let six_and_c5 = unstable(&[2, 0]);
        assert!(
            near(&six_and_c5, f5, 1),
            "cos6 + cos5: unstable at {six_and_c5:?}, expected sin 5 at {f5}"
        );
        assert!(unstable(&[0, 1, 2]).is_empty());
    }
}

#[test]
fn runtime_from_bytes_rejects_non_finite_internals() {
    let mut ctl = ModalController::new(nominal()).unwrap();
    let p: [f64; 12] = std::array::from_fn(|k| (k as f64).cos());
    for k in 0..20 {
        ctl.step(k as f64 / 8192.0, &p);
    }
    let bytes = ctl.to_bytes();
    let saved = ctl.state();
    // per mode: enabled (1 byte), t_on (8), z (8 each)
    let n0 = ctl.modes[0].z.len();
    let z1 = 1 + 8 + 8 * n0 + 1 + 8; // z[0] of the second mode
    for (at, x, needle) in [
        (1 + 8, f64::NAN, "z[0]"),
        (z1 + 8, f64::INFINITY, "z[1]"),
        (1, f64::NEG_INFINITY, "t_on"),
    ] {
        let mut b = bytes.clone();
        b[at..at + 8].copy_from_slice(&x.to_le_bytes());
        let mut other = ctl.clone();
        other.reset();
        let before = other.state();
        let e = other.from_bytes(&b).unwrap_err();
        assert!(e.contains(needle) && e.contains("not finite"), "{e}");
        assert_eq!(other.state(), before, "a rejected state changes nothing");
    }
    let mut other = ModalController::new(nominal()).unwrap();
    other.from_bytes(&bytes).unwrap();
    assert_eq!(other.state(), saved);
    assert_eq!(ctl.bytes_len(), bytes.len());
}
