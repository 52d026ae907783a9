//! The qualitative sequence of the paper's Fig. 13 and the > 60 dB peak reduction of
//! Figs. 13-15, as measured criteria over time windows of a run (same coupling semantics
//! as the FMUs under a fixed-step master; `tests/cosim.rs` checks that the FMU run through
//! the master reproduces it).

use rijke::experiment::analysis::{peak, phase_lag_deg, Trace};
use rijke::experiment::report::summarise;
use rijke::experiment::scenario::{run_in_process, Scenario};
use rijke_model::control::design::{design, Design};
use rijke_model::rig::RigParams;
use std::sync::OnceLock;

fn nominal() -> &'static Design {
    static D: OnceLock<Design> = OnceLock::new();
    D.get_or_init(|| design(&RigParams::hot()).unwrap())
}

fn fig13() -> &'static Trace {
    static T: OnceLock<Trace> = OnceLock::new();
    T.get_or_init(|| run_in_process(&Scenario::simulation(), nominal()).unwrap())
}

const C5: usize = 0;
const S5: usize = 1;
const C6: usize = 2;

fn pk(tr: &Trace, i: usize, a: f64, b: f64) -> f64 {
    peak(&tr.modal[i], tr.window(a, b))
}

#[test]
fn without_control_all_three_grow_then_cos6_saturates_and_holds_m5_down() {
    let tr = fig13();
    for i in [C5, S5, C6] {
        let (early, later) = (pk(tr, i, 0.0, 0.5), pk(tr, i, 1.5, 2.5));
        assert!(later > 1.2 * early, "mode {i} grows: {early} -> {later}");
    }
    let lc = pk(tr, C6, 3.5, 4.0);
    assert!(lc > 300.0, "cos 6 limit cycle amplitude {lc} Pa");
    let growth = lc / pk(tr, C6, 3.0, 3.5);
    assert!(
        growth < (0.45f64 * 0.5).exp() * 0.97,
        "cos 6 levels off (ratio {growth})"
    );
    for i in [C5, S5] {
        let (a, b) = (pk(tr, i, 2.5, 3.0), pk(tr, i, 3.5, 4.0));
        assert!(
            b < a,
            "m=5 ({i}) held down by the cos 6 limit cycle: {a} -> {b}"
        );
    }
}

#[test]
fn after_cos6_control_the_m5_pair_spins_up() {
    let tr = fig13();
    assert!(
        pk(tr, C6, 5.0, 6.0) < 1e-2 * pk(tr, C6, 3.0, 4.0),
        "cos 6 decays"
    );
    let (c, s) = (pk(tr, C5, 8.0, 9.0), pk(tr, S5, 8.0, 9.0));
    assert!(
        c > pk(tr, C5, 5.0, 6.0) && s > pk(tr, S5, 5.0, 6.0),
        "m=5 grows again"
    );
    assert!(
        (0.7..1.4).contains(&(s / c)),
        "cos and sin of similar amplitude: {c} {s}"
    );
    let w = tr.window(8.0, 9.0);
    let lag = phase_lag_deg(&tr.modal[C5][w.clone()], &tr.modal[S5][w], tr.dt());
    assert!(
        (lag.abs() - 90.0).abs() < 20.0,
        "a quarter period apart: {lag} deg"
    );
}

#[test]
fn after_cos5_control_a_standing_sin5_remains_then_everything_decays() {
    let tr = fig13();
    let (c, s) = (pk(tr, C5, 10.0, 11.0), pk(tr, S5, 10.0, 11.0));
    assert!(
        s > 100.0 && c < 1e-2 * s,
        "only sin 5 remains: cos {c}, sin {s}"
    );
    let lc = peak(&tr.p3, tr.window(3.0, 4.0));
    for i in [C5, S5, C6] {
        let last = pk(tr, i, 13.0, 15.0);
        assert!(last < 1e-3 * lc, "mode {i} at the noise level: {last} Pa");
    }
}

#[test]
fn simulation_reduces_the_spectral_peak_by_more_than_60_db() {
    let sc = Scenario::simulation();
    let s = summarise(&sc, fig13(), false);
    println!("{s}");
    assert!(
        (555.0..565.0).contains(&s.spectra.uncontrolled_peak_hz),
        "{s}"
    );
    assert!(s.spectra.reduction_db > 60.0, "{s}");
    assert_eq!(s.decays.len(), 3);
    assert!(
        s.decays
            .iter()
            .all(|d| d.decay_rate_per_s.is_some_and(|r| r < -5.0)),
        "{s}"
    );
}

#[test]
fn experiment_reduces_the_spectral_peak_by_more_than_60_db() {
    let sc = Scenario::experiment();
    let tr = run_in_process(&sc, nominal()).unwrap();
    let s = summarise(&sc, &tr, true);
    println!("{s}");
    assert!(
        s.uncontrolled_peak_p_mic3_pa > 100.0,
        "starts in the limit cycle: {s}"
    );
    assert!(
        s.uncontrolled_peak_modal_pa[0] > 300.0 && s.uncontrolled_peak_modal_pa[1] > 300.0,
        "spinning m=5: {s}"
    );
    let rate = |k: usize| s.decays[k].decay_rate_per_s.unwrap_or(0.0);
    assert!(rate(0) < -5.0 && rate(1) < -5.0, "{s}");
    assert!(s.spectra.reduction_db > 60.0, "{s}");
}
