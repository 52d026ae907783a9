//! The paper's scenario through the co-simulation master and the packaged FMUs reproduces
//! the in-process run bit for bit (so the criteria of tests/experiment.rs hold for it), with
//! FMI 2.0 FMUs, FMI 3.0 FMUs and mixed pairs alike.

use rijke::experiment::analysis::Trace;
use rijke::experiment::scenario::{run_in_process, Scenario};
use rijke::experiment::through_master;
use rijke_model::control::design::design;
use rijke_model::rig::RigParams;

fn assert_same(a: &Trace, b: &Trace, what: &str) {
    assert_eq!(a.t.len(), b.t.len(), "{what}");
    assert_eq!(a.t, b.t, "{what}");
    for k in 0..a.t.len() {
        assert_eq!(
            a.p3[k].to_bits(),
            b.p3[k].to_bits(),
            "{what}: p_mic[3] at t = {}",
            a.t[k]
        );
        for i in 0..3 {
            assert_eq!(
                a.modal[i][k].to_bits(),
                b.modal[i][k].to_bits(),
                "{what}: mode {i} at t = {}",
                a.t[k]
            );
        }
    }
}

#[test]
fn master_run_of_the_fmus_equals_the_in_process_run() {
    let dir = rijke::package::target_dir().join("fmu-test-cosim");
    let files = rijke::package::package_all(&dir).expect("packaging the FMUs");
    // Fig. 13 switch times compressed so that every controller acts within 1.5 s.
    let sc = Scenario {
        t_on: [Some(0.6), Some(1.0), Some(0.2)],
        stop: 1.5,
        ..Scenario::simulation()
    };
    let b = run_in_process(&sc, &design(&RigParams::hot()).unwrap()).unwrap();
    let (p2, c2) = (&files.fmi2[0], &files.fmi2[1]);
    let (p3, c3) = (&files.fmi3[0], &files.fmi3[1]);
    for (plant, ctrl, what) in [
        (p2, c2, "FMI 2 pair"),
        (p3, c3, "FMI 3 pair"),
        (p3, c2, "FMI 3 plant + FMI 2 controller"),
        (p2, c3, "FMI 2 plant + FMI 3 controller"),
    ] {
        let a = through_master::run(&sc, plant, ctrl, None).unwrap();
        assert_same(&a, &b, what);
    }
}
