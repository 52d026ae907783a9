//! Analytic checks of the LTI core: interconnection, Pade realisations, frequency response.

use nalgebra::DMatrix;
use num_complex::Complex64;
use rijke_model::lti::connect::{append, connect, series, Link};
use rijke_model::lti::freq::{eval, HessenbergEvaluator};
use rijke_model::lti::pade::{denominator_coefficients, pade_delay, phase_error_deg};
use rijke_model::lti::StateSpace;

fn first_order(a: f64, b: f64, input: &str, output: &str) -> StateSpace {
    // b / (s + a)
    StateSpace::new(
        DMatrix::from_element(1, 1, -a),
        DMatrix::from_element(1, 1, b),
        DMatrix::from_element(1, 1, 1.0),
        DMatrix::zeros(1, 1),
        vec![input.into()],
        vec![output.into()],
    )
}

fn gain(k: f64, input: &str, output: &str) -> StateSpace {
    StateSpace::gain(
        DMatrix::from_element(1, 1, k),
        vec![input.into()],
        vec![output.into()],
    )
}

#[test]
fn series_multiplies_transfer_functions() {
    let g1 = first_order(2.0, 3.0, "u", "y1");
    let g2 = first_order(5.0, 7.0, "y1", "y");
    let g = series(&g1, &g2);
    for w in [0.0, 1.0, 10.0] {
        let s = Complex64::new(0.1, w);
        let expected = 3.0 / (s + 2.0) * 7.0 / (s + 5.0);
        assert!((eval(&g, s)[(0, 0)] - expected).norm() < 1e-12);
    }
}

#[test]
fn append_is_block_diagonal() {
    let g = append(&[first_order(1.0, 1.0, "a", "x"), gain(4.0, "b", "y")]);
    let h = eval(&g, Complex64::new(0.0, 1.0));
    assert!((h[(0, 0)] - 1.0 / Complex64::new(1.0, 1.0)).norm() < 1e-12);
    assert_eq!(h[(0, 1)], Complex64::new(0.0, 0.0));
    assert!((h[(1, 1)] - 4.0).norm() < 1e-12);
}

#[test]
fn connect_closes_feedback_and_algebraic_loops() {
    // r -> (+) -> e -> G = 1/(s+1) -> y, with y fed back through k1 and an algebraic loop
    // between two static gains: z = a e + b z.
    let g = first_order(1.0, 1.0, "e_g", "y");
    let sum = StateSpace::gain(
        DMatrix::from_row_slice(1, 2, &[1.0, -1.0]),
        vec!["r".into(), "fb".into()],
        vec!["e".into()],
    );
    let k1 = gain(2.0, "y_k", "yk");
    let ga = gain(0.5, "e_a", "za");
    let gb = gain(0.25, "z_b", "zb");
    let za_plus_zb = StateSpace::gain(
        DMatrix::from_row_slice(1, 2, &[1.0, 1.0]),
        vec!["za_in".into(), "zb_in".into()],
        vec!["z".into()],
    );
    let links = [
        Link::new("e", "e_g"),
        Link::new("y", "y_k"),
        Link::new("yk", "fb"),
        Link::new("e", "e_a"),
        Link::new("za", "za_in"),
        Link::new("zb", "zb_in"),
        Link::new("z", "z_b"),
    ];
    let cl = connect(
        &[g, sum, k1, ga, gb, za_plus_zb],
        &links,
        &["r".into()],
        &["y".into(), "z".into(), "e_g".into()],
    )
    .unwrap();
    for w in [0.0, 0.7, 3.0] {
        let s = Complex64::new(0.0, w);
        let y = 1.0 / (s + 1.0 + 2.0);
        let e = (s + 1.0) * y;
        let z = 0.5 * e / (1.0 - 0.25);
        let h = eval(&cl, s);
        assert!((h[(0, 0)] - y).norm() < 1e-12);
        assert!((h[(1, 0)] - z).norm() < 1e-12);
        assert!(
            (h[(2, 0)] - e).norm() < 1e-12,
            "an input signal is observable"
        );
    }
}

#[test]
fn connect_reports_unknown_and_undriven_signals() {
    let g = first_order(1.0, 1.0, "u", "y");
    let err = connect(
        std::slice::from_ref(&g),
        &[Link::new("nope", "u")],
        &[],
        &["y".into()],
    )
    .unwrap_err();
    assert!(err.contains("nope"), "{err}");
    let err = connect(&[g], &[], &[], &["y".into()]).unwrap_err();
    assert!(err.contains("'u'"), "{err}");
}

#[test]
fn pade_is_all_pass_matches_its_rational_form_and_is_well_conditioned() {
    for n in 1..=8 {
        let tau = 0.5e-3;
        let sys = pade_delay(tau, n);
        assert_eq!(sys.order(), n);
        let q = denominator_coefficients(n);
        for f in [10.0, 300.0, 1000.0, 3000.0] {
            let s = Complex64::new(0.0, 2.0 * std::f64::consts::PI * f);
            let h = eval(&sys, s)[(0, 0)];
            assert!((h.norm() - 1.0).abs() < 1e-10, "n={n}: all-pass");
            // Rational form Q(-s tau) / Q(s tau).
            let sig = s * tau;
            let num: Complex64 = q
                .iter()
                .enumerate()
                .map(|(k, c)| c * (-sig).powu(k as u32))
                .sum();
            let den: Complex64 = q
                .iter()
                .enumerate()
                .map(|(k, c)| c * sig.powu(k as u32))
                .sum();
            assert!((h - num / den).norm() < 1e-9, "n={n} f={f}");
        }
        let max_entry = sys
            .a
            .iter()
            .chain(sys.b.iter())
            .chain(sys.c.iter())
            .fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(
            max_entry * tau < 6.0 * n as f64,
            "n={n}: entries {max_entry:e}"
        );
        // Low frequencies: the approximant is a delay.
        assert!(phase_error_deg(tau, n, 10.0).abs() < 1e-3);
    }
    // Known: the [1/1] approximant (1 - s tau/2)/(1 + s tau/2) has phase -2 atan(w tau / 2).
    let (tau, f) = (1e-3, 1000.0);
    let w = 2.0 * std::f64::consts::PI * f;
    let expected = (-2.0 * (w * tau / 2.0).atan() + w * tau).to_degrees();
    assert!((phase_error_deg(tau, 1, f) - expected).abs() < 1e-9);
}

#[test]
fn hessenberg_evaluator_matches_dense_solve() {
    // A fixed pseudo-random 40-state system.
    let mut seed = 12345u64;
    let mut rnd = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5
    };
    let n = 40;
    let a = DMatrix::from_fn(n, n, |i, j| rnd() + if i == j { -3.0 } else { 0.0 });
    let b = DMatrix::from_fn(n, 2, |_, _| rnd());
    let c = DMatrix::from_fn(3, n, |_, _| rnd());
    let d = DMatrix::from_fn(3, 2, |_, _| rnd());
    let sys = StateSpace::unnamed(a, b, c, d);
    let ev = HessenbergEvaluator::new(&sys);
    for w in [0.0, 0.5, 2.0, 20.0] {
        let s = Complex64::new(0.0, w);
        let dense = eval(&sys, s);
        for j in 0..2 {
            let col = ev.eval_column(s, j);
            for i in 0..3 {
                assert!((col[i] - dense[(i, j)]).norm() < 1e-10 * (1.0 + dense[(i, j)].norm()));
            }
        }
    }
}
