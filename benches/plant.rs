//! Time-domain plant timings: microseconds per `Plant::step(h = 1/8192)` for the fast
//! (per symmetry block, modal) and the reference (dense exponentials) propagation, their
//! construction times, the asymmetric rig's step, and the achieved GFLOP/s against the
//! fast formulation's analytic operation count. Run: `cargo bench --bench plant`.

use rijke_model::plant::{Plant, PlantConfig, Propagation};
mod common;
use common::median;

const H: f64 = 1.0 / 8192.0;

/// Median over `runs` batches of `steps` steps, in microseconds per step.
fn us_per_step(plant: &mut Plant, steps: usize, runs: usize, v: [f64; 6]) -> f64 {
    let d = median(runs, || {
        for _ in 0..steps {
            plant.step(&v, H).unwrap();
        }
    });
    d.as_secs_f64() * 1e6 / steps as f64
}

fn main() {
    let fast_cfg = PlantConfig::default();
    let ref_cfg = PlantConfig {
        propagation: Propagation::Reference,
        ..PlantConfig::default()
    };
    let build_fast = median(5, || {
        Plant::new(fast_cfg.clone()).unwrap();
    });
    let build_ref = median(3, || {
        Plant::new(ref_cfg.clone()).unwrap();
    });
    println!(
        "construction: fast {:.1} ms, reference {:.1} ms",
        build_fast.as_secs_f64() * 1e3,
        build_ref.as_secs_f64() * 1e3
    );

    // Timed in the linear regime (no saturation); the saturated regime separately below.
    let linear = |c: &PlantConfig| PlantConfig {
        u_sat: 1e6,
        ..c.clone()
    };
    let mut fast = Plant::new(linear(&fast_cfg)).unwrap();
    assert_eq!(fast.propagation(), Propagation::Fast);
    println!("fast units (states / inputs / outputs / real + pairs / cond(V) / residual):");
    for u in fast.unit_info() {
        println!(
            "  {:3} / {} / {} / {:2} + {:2} / {:9.3e} / {:8.1e}{}",
            u.states,
            u.inputs,
            u.outputs,
            u.real_modes,
            u.complex_pairs,
            u.cond,
            u.residual,
            if u.dense { " (dense)" } else { "" }
        );
    }
    let mut reference = Plant::new(linear(&ref_cfg)).unwrap();
    let zero = [0.0; 6];
    let volts = [0.1, -0.2, 0.05, 0.3, -0.1, 0.2];
    // Linear regime (from t = 0), no control voltage.
    let tf = us_per_step(&mut fast, 8192, 9, zero);
    let tr = us_per_step(&mut reference, 1024, 5, zero);
    println!(
        "step, linear, v = 0: fast {tf:.2} us, reference {tr:.2} us, ratio {:.1}",
        tr / tf
    );
    let tfv = us_per_step(&mut fast, 8192, 9, volts);
    println!("step, linear, v != 0: fast {tfv:.2} us");
    // Saturated regime: into the limit cycle (from about 3 s on).
    let mut sat = Plant::new(fast_cfg.clone()).unwrap();
    for _ in 0..(4.0 / H) as usize {
        sat.step(&zero, H).unwrap();
    }
    let active = sat.u_us().iter().any(|u| u.abs() > fast_cfg.u_sat);
    let tfs = us_per_step(&mut sat, 8192, 9, volts);
    println!("step, saturated (excess active now: {active}), v != 0: fast {tfs:.2} us");

    let mut rig = fast_cfg.rig.clone();
    rig.tubes[0].lt *= 1.01;
    let asym_cfg = PlantConfig {
        rig,
        ..PlantConfig::default()
    };
    let build_asym = median(1, || {
        Plant::new(asym_cfg.clone()).unwrap();
    });
    let mut asym = Plant::new(asym_cfg).unwrap();
    let ta = us_per_step(&mut asym, 256, 3, zero);
    println!(
        "asymmetric rig (tube 1 Lt + 1 %, {:?}, components {:?}): build {:.0} ms, step {ta:.0} us",
        asym.propagation(),
        asym.component_sizes(),
        build_asym.as_secs_f64() * 1e3
    );

    let f_lin = fast.flops_per_step(false, false).unwrap();
    let f_v = fast.flops_per_step(false, true).unwrap();
    let f_all = fast.flops_per_step(true, true).unwrap();
    println!(
        "operation count per step (fast): {f_lin} flop (noise only), {f_v} (+ voltages), \
         {f_all} (+ excess)"
    );
    println!(
        "achieved: {:.2} GFLOP/s (noise only), {:.2} (+ voltages), {:.2} (saturated)",
        f_lin as f64 / tf * 1e-3,
        f_v as f64 / tfv * 1e-3,
        f_all as f64 / tfs * 1e-3
    );
    let sizes = reference.component_sizes();
    let dense: usize = sizes.iter().map(|n| 2 * n * n).sum();
    println!(
        "reference: {dense} flop for the Phi z products alone, {:.2} GFLOP/s",
        dense as f64 / tr * 1e-3
    );
}
