//! The controller design as a study dimension: `design_with_options` (the weights, the
//! reduced order and the sample rate of `rijke design`) and `rijke package --design FILE`.
//! A design other than the paper's (4096 Hz, order 10, Qn = 1000) is stable in the complete
//! sampled loop (eigenvalues, the library's independent check), and the packaged controller
//! FMU runs it at its own rate and stabilises the plant FMU through our master.

use rijke::experiment::scenario::Scenario;
use rijke::experiment::through_master;
use rijke_model::control::report::complete_loop;
use rijke_model::control::synth::Weights;
use rijke_model::control::{design_with_options, DesignOptions};
use rijke_model::rig::RigParams;
use std::process::Command;

fn options() -> DesignOptions {
    DesignOptions {
        weights: Weights {
            order: 10,
            qn: 1000.0,
            ..Weights::default()
        },
        sample_rate_hz: 4096.0,
        ..DesignOptions::default()
    }
}

#[test]
fn another_design_is_carried_by_the_controller_fmu() {
    let p = RigParams::hot();
    let d = design_with_options(&p, &options()).unwrap();
    assert_eq!(d.sample_rate_hz, 4096.0);
    assert!(d.modes.iter().all(|m| m.controller.n == 10));
    let check = complete_loop(&p, &d).unwrap();
    println!(
        "sampled loop at 4096 Hz: growth {:.3} 1/s",
        check.sampled.max_growth_rate
    );
    assert!(check.sampled.max_growth_rate < 0.0, "{check:?}");

    let dir = rijke::package::target_dir().join("fmu-test-design");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("design-4096.json");
    std::fs::write(&file, serde_json::to_vec(&d).unwrap()).unwrap();
    let fmus = rijke::package::package_with_design(&dir.join("fmu"), Some(&file)).unwrap();
    let (plant, ctrl) = (&fmus.fmi2[0], &fmus.fmi2[1]);

    // All controllers on from the start: the modes (50/50/100 Pa) decay.
    let sc = Scenario {
        t_on: [Some(0.0); 3],
        stop: 1.0,
        ..Scenario::simulation()
    };
    let tr = through_master::run(&sc, plant, ctrl, None).unwrap();
    let late = tr.window(0.9, 1.0);
    let peak = |i: usize| {
        tr.modal[i][late.clone()]
            .iter()
            .fold(0.0f64, |m, x| m.max(x.abs()))
    };
    for i in 0..3 {
        assert!(peak(i) < 0.5, "mode {i}: {} Pa after 0.9 s", peak(i));
    }

    // The FMU samples at 4096 Hz: its sample period, and a command held over two steps.
    let csv = dir.join("u.csv");
    let out = Command::new(env!("CARGO_BIN_EXE_rijke"))
        .args(["cosim"])
        .arg(plant)
        .arg(ctrl)
        .args(["--stop", "0.015625", "--step", "1.220703125e-4"])
        .args([
            "--record",
            "ModalLQG.sample_period",
            "--record",
            "ModalLQG.u_m6c",
        ])
        .arg("--out")
        .arg(&csv)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    let rows: Vec<Vec<f64>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert!(rows.iter().all(|r| r[1] == 1.0 / 4096.0), "{text}");
    let u: Vec<f64> = rows.iter().map(|r| r[2]).collect();
    let changes: Vec<usize> = (1..u.len()).filter(|&k| u[k] != u[k - 1]).collect();
    assert!(changes.len() > 10, "{u:?}");
    assert!(
        changes.windows(2).all(|w| (w[1] - w[0]) % 2 == 0),
        "{changes:?}"
    );

    // A file that is no design is refused before anything is built, naming the file.
    let bad = dir.join("not-a-design.json");
    std::fs::write(&bad, "{}").unwrap();
    let e = rijke::package::package_with_design(&dir.join("bad"), Some(&bad)).unwrap_err();
    assert!(
        e.contains("not-a-design.json") && e.contains("malformed"),
        "{e}"
    );
}
