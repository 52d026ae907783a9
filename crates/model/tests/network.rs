//! The complete network model against the paper's numbers and independent computations.

use num_complex::Complex64;
use rijke_model::lti::eig::eigenvalues;
use rijke_model::rig::analysis::{eigen_rows, frequency_response, half_wave_family};
use rijke_model::rig::modal::{act_basis, mic_basis, Azimuthal};
use rijke_model::rig::symmetry::{eigenvalues_by_symmetry, Origin, STRUCTURAL_ZERO_TOL};
use rijke_model::rig::{exact, network, RigParams};
use std::f64::consts::PI;

#[test]
fn order_is_976_with_the_papers_element_orders() {
    let net = network::build(&RigParams::hot(), 400.0).unwrap();
    let o = &net.orders;
    assert_eq!(
        (
            o.open_ends,
            o.mic_to_grid,
            o.grids,
            o.grid_to_annulus,
            o.annulus,
            o.speakers
        ),
        (84, 96, 12, 192, 550, 42)
    );
    assert_eq!(net.ss.order(), 976);
    assert_eq!(net.ss.n_inputs(), 6 + 12 + 12);
    assert_eq!(net.ss.n_outputs(), 12 + 12);
}

fn family(p: &RigParams) -> Vec<(Azimuthal, f64, f64)> {
    half_wave_family(&eigen_rows(p).unwrap())
        .into_iter()
        .map(|r| {
            let az = if r.trig == Some("cos") {
                Azimuthal::cos(r.m.unwrap())
            } else {
                Azimuthal::sin(r.m.unwrap())
            };
            (az, r.freq_hz, r.growth_rate)
        })
        .collect()
}

#[test]
fn hot_unstable_set_and_frequencies_match_the_paper() {
    let p = RigParams::hot();
    let ev = eigenvalues_by_symmetry(&p).unwrap();
    let zeros = ev.iter().filter(|e| e.structural_zero).count();
    assert_eq!(zeros, 12, "one structural zero per tube");
    let mut unstable: Vec<Azimuthal> = ev
        .iter()
        .filter(|e| !e.structural_zero && e.value.re > 0.0 && e.value.im > 0.0)
        .map(|e| match e.origin {
            Origin::Acoustic(az) => az,
            o => panic!("unstable non-acoustic eigenvalue {o:?}"),
        })
        .collect();
    unstable.sort();
    assert_eq!(
        unstable,
        vec![Azimuthal::cos(5), Azimuthal::sin(5), Azimuthal::cos(6)]
    );
    // No real unstable eigenvalue either.
    assert!(ev
        .iter()
        .all(|e| e.structural_zero || e.value.re < 0.0 || e.value.im > 0.0 || e.value.im < 0.0));

    let fam = family(&p);
    let get = |az: Azimuthal| fam.iter().find(|f| f.0 == az).copied().unwrap();
    for (az, f_paper, tol) in [
        (Azimuthal::cos(2), 370.0, 3.0),
        (Azimuthal::cos(4), 547.0, 3.0),
        (Azimuthal::cos(5), 558.0, 3.0),
        (Azimuthal::cos(6), 561.0, 3.0),
        (Azimuthal::cos(0), 162.0, 15.0),
        (Azimuthal::cos(1), 234.0, 15.0),
    ] {
        let (_, f, _) = get(az);
        assert!((f - f_paper).abs() < tol, "{az}: {f} Hz vs paper {f_paper}");
    }
    assert!(get(Azimuthal::cos(4)).2 < 0.0, "m=4 stable");
    for az in [Azimuthal::cos(5), Azimuthal::sin(5), Azimuthal::cos(6)] {
        let g = get(az).2;
        assert!(g > 0.01 && g < 1.0, "{az}: growth {g}");
    }
}

#[test]
fn cold_is_stable_and_modal_peaks_match_the_paper() {
    let p = RigParams::cold();
    let ev = eigenvalues_by_symmetry(&p).unwrap();
    assert_eq!(ev.iter().filter(|e| e.structural_zero).count(), 12);
    let worst = ev
        .iter()
        .filter(|e| !e.structural_zero)
        .map(|e| e.value.re)
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(worst < 0.0, "cold spectral abscissa {worst}");

    let net = network::build(&p, 400.0).unwrap();
    let f: Vec<f64> = (0..=3000).map(|k| 450.0 + 0.05 * k as f64).collect();
    for (label, paper) in [("5c", 522.0), ("6c", 525.0)] {
        let h = frequency_response(
            &net,
            &format!("v_act[{label}]"),
            &format!("p_mic[{label}]"),
            &f,
        )
        .unwrap();
        let (k, _) = h
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.norm().partial_cmp(&b.1.norm()).unwrap())
            .unwrap();
        assert!(
            (f[k] - paper).abs() < 6.0,
            "cold {label} peak at {} Hz, paper {paper}",
            f[k]
        );
    }
}

#[test]
fn state_space_matches_exact_delay_solve() {
    let p = RigParams::hot();
    let net = network::build(&p, 400.0).unwrap();
    let f: Vec<f64> = (0..=180).map(|k| 100.0 + 5.0 * k as f64).collect();
    let pairs: [(&str, &str); 3] = [
        ("v_act[1]", "p_mic[2]"),
        ("v_act[5c]", "p_mic[5c]"),
        ("v_act[6c]", "p_mic[6c]"),
    ];
    for (inp, out) in pairs {
        let h = frequency_response(&net, inp, out, &f).unwrap();
        for (k, &fk) in f.iter().enumerate() {
            let full = exact::response_hz(&p, 400.0, fk).unwrap();
            let he = match (inp, out) {
                ("v_act[1]", "p_mic[2]") => full[(1, 0)],
                _ => {
                    let az = if inp.contains('5') {
                        Azimuthal::cos(5)
                    } else {
                        Azimuthal::cos(6)
                    };
                    let (em, ea) = (mic_basis(az), act_basis(az));
                    let mut s = Complex64::new(0.0, 0.0);
                    for i in 0..12 {
                        for j in 0..6 {
                            s += em[i] * full[(i, j)] * ea[j];
                        }
                    }
                    s
                }
            };
            let rel = (h[k].norm() - he.norm()).abs() / he.norm();
            let dphi = (h[k] / he).arg().to_degrees().abs();
            assert!(
                rel < 0.02,
                "{out}/{inp} at {fk} Hz: |H| off by {:.2} %",
                100.0 * rel
            );
            assert!(
                dphi < 5.0,
                "{out}/{inp} at {fk} Hz: phase off by {dphi:.2} deg"
            );
        }
    }
}

#[test]
fn symmetry_blocks_reproduce_the_full_spectrum() {
    for p in [RigParams::hot(), RigParams::cold()] {
        let full = eigenvalues(&network::build(&p, 400.0).unwrap().ss.a).unwrap();
        let blocks = eigenvalues_by_symmetry(&p).unwrap();
        assert_eq!(full.len(), blocks.len());
        // Greedy one-to-one matching: each block eigenvalue takes its nearest unused one.
        let mut used = vec![false; full.len()];
        for b in &blocks {
            let (k, d) = full
                .iter()
                .enumerate()
                .filter(|(k, _)| !used[*k])
                .map(|(k, z)| (k, (z - b.value).norm()))
                .min_by(|a, b| a.1.partial_cmp(&b.1).unwrap())
                .unwrap();
            used[k] = true;
            let scale = b.value.norm().max(1.0);
            if b.value.norm() < STRUCTURAL_ZERO_TOL {
                assert!(d < STRUCTURAL_ZERO_TOL);
            } else {
                assert!(
                    d / scale < 1e-6,
                    "{:?}: mismatch {:.2e}",
                    b.value,
                    d / scale
                );
            }
        }
    }
}

#[test]
fn annulus_m0_is_the_pole_expansion_of_tanh() {
    // Many axial modes, no damping, m = 0 only: the modal sum converges to
    // (12 At / A_ann) tanh(s La / c) for all 12 tubes driven together.
    let mut p = RigParams::cold();
    p.annulus.m_max = 0;
    p.annulus.n_axial = 4000;
    p.annulus.alpha = 0.0;
    let ms = rijke_model::rig::annulus::modes(&p);
    let port = rijke_model::rig::annulus::Port {
        name: "all".into(),
        x: 0.0,
        area: p.tubes[0].area(),
        points: (0..12).map(|k| (RigParams::tube_angle(k), 1.0)).collect(),
    };
    let out = rijke_model::rig::annulus::Port {
        name: "one".into(),
        points: vec![(0.0, 1.0)],
        ..port.clone()
    };
    let ss = rijke_model::rig::annulus::annulus_ss(&p, &ms, &[port], &[out]);
    let c = rijke_model::rig::annulus::sound_speed(&p);
    for f in [60.0, 97.0, 250.0, 410.0] {
        let s = Complex64::new(0.0, 2.0 * PI * f);
        // modal sum evaluated per mode (block diagonal, exact)
        let mut h = Complex64::new(0.0, 0.0);
        for i in 0..ms.len() {
            let b = ss.b[(2 * i + 1, 0)];
            let cc = ss.c[(0, 2 * i + 1)];
            let w = ss.a[(2 * i, 2 * i + 1)];
            h += cc * b * s / (s * s + w * w);
        }
        let expected = 12.0 * p.tubes[0].area() / p.annulus.area() * (s * p.annulus.la / c).tanh();
        let rel = (h - expected).norm() / expected.norm();
        assert!(rel < 2e-3, "{f} Hz: modal sum off by {rel:.2e}");
    }
}

#[test]
fn isolated_cold_tube_has_half_wave_resonances() {
    // One cold tube, no annulus modes (pressure release at the exit) and a vanishing
    // radiation impedance (pressure release at the inlet): resonances at n c / (2 Lt).
    let mut p = RigParams::cold();
    p.radiation.end_factor = 1e-4;
    let tube = rijke_model::rig::network::TubeSpec {
        label: "1".into(),
        tube: &p.tubes[0],
        points: vec![(0.0, 1.0)],
    };
    let net = rijke_model::rig::network::assemble(&p, &[tube], &[], &[], 1.0).unwrap();
    assert_eq!(net.ss.order(), 32);
    let mut freqs: Vec<f64> = eigenvalues(&net.ss.a)
        .unwrap()
        .into_iter()
        .filter(|z| z.im > 1.0 && z.re > -50.0)
        .map(|z| z.im / (2.0 * PI))
        .collect();
    freqs.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let c = p.gas.sound_speed(p.tubes[0].t_us);
    for n in 1..=2 {
        let exact = n as f64 * c / (2.0 * p.tubes[0].lt);
        let nearest = freqs
            .iter()
            .copied()
            .min_by(|a, b| (a - exact).abs().partial_cmp(&(b - exact).abs()).unwrap())
            .unwrap();
        assert!(
            (nearest - exact).abs() / exact < 5e-4,
            "n={n}: {nearest} vs {exact}"
        );
    }
}

#[test]
fn heating_grid_satisfies_its_jump_conditions_at_dc() {
    let t = RigParams::hot().tubes[0].clone();
    let g = rijke_model::rig::elements::heating_grid(&t);
    let dc = rijke_model::lti::connect::dc_gain(&g).unwrap();
    // Drive f_us = 1, g_ds = 0.3 (n = d = 0): check pt and u on both sides.
    let u = nalgebra::DVector::from_vec(vec![1.0, 0.3, 0.0, 0.0]);
    let y = &dc * &u; // g_us, f_ds, u_us
    let (f_us, g_ds) = (1.0, 0.3);
    let (g_us, f_ds) = (y[0], y[1]);
    let (pt_us, u_us) = (f_us + g_us, f_us - g_us);
    let (pt_ds, u_ds) = (f_ds + g_ds, f_ds - g_ds);
    let ratio = t.t_ds / t.t_us;
    assert!((pt_ds - ratio.sqrt() * pt_us).abs() < 1e-12);
    assert!((u_ds - (1.0 + (ratio - 1.0) * t.heat_gain) * u_us).abs() < 1e-12);
    assert!((y[2] - u_us).abs() < 1e-12);
}

#[test]
fn open_end_matches_radiation_reflection_and_delay() {
    let p = RigParams::hot();
    let t = &p.tubes[0];
    let oe = rijke_model::rig::elements::open_end(&p.radiation, t, &p.gas, 6);
    let c = p.gas.sound_speed(t.t_us);
    let (m, rr) = (0.6133 * t.rt / c, 4.0 * 0.6133f64.powi(2));
    for f in [0.0, 200.0, 560.0, 1000.0] {
        let s = Complex64::new(0.0, 2.0 * PI * f);
        let z = m * s * rr / (m * s + rr);
        let expected = (z - 1.0) / (z + 1.0) * (-s * 2.0 * t.xm / c).exp();
        let h = rijke_model::lti::freq::eval(&oe, s)[(0, 0)];
        assert!((h - expected).norm() < 1e-6, "{f} Hz: {h} vs {expected}");
    }
}
