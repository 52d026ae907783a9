//! Designs for asymmetric rigs (`control::projection`): the projection of the complete
//! network, modally truncated, against the symmetry blocks it must reproduce for the
//! symmetric rig; and a design for a rig with 0.5 % heat-gain spread that stabilises the
//! complete sampled loop of that rig.

use rijke_model::control::design::{response_mismatch, DESIGN_SPEAKER_GAIN};
use rijke_model::control::modal::symmetry_model;
use rijke_model::control::projection::truncated_model;
use rijke_model::control::report::complete_loop;
use rijke_model::control::{design, design_with_options, DesignOptions};
use rijke_model::rig::modal::CONTROLLED;
use rijke_model::rig::RigParams;
use std::time::Instant;

#[test]
fn truncated_projection_reproduces_the_symmetry_blocks() {
    let p = RigParams::hot();
    for az in CONTROLLED {
        let t0 = Instant::now();
        let (m, kept, dropped) = truncated_model(&p, az, DESIGN_SPEAKER_GAIN).unwrap();
        let e = response_mismatch(&symmetry_model(&p, az, DESIGN_SPEAKER_GAIN).unwrap(), &m);
        println!(
            "{az}: {} states ({kept} modes kept, {dropped} dropped) in {:.2} s, mismatch {e:.1e}",
            m.order(),
            t0.elapsed().as_secs_f64()
        );
        assert!(e < 1e-4, "{az}: {e:e}");
    }
}

#[test]
fn a_design_for_an_asymmetric_rig_stabilises_it() {
    let mut p = RigParams::hot();
    for (k, t) in p.tubes.iter_mut().enumerate() {
        t.heat_gain *= 1.0 + 0.005 * ((k as f64) * 2.1).sin();
    }
    let t0 = Instant::now();
    let d = design_with_options(&p, &DesignOptions::default()).unwrap();
    let took = t0.elapsed().as_secs_f64();
    let own = complete_loop(&p, &d).unwrap();
    let nominal = complete_loop(&p, &design(&RigParams::hot()).unwrap()).unwrap();
    println!(
        "asymmetric design in {took:.1} s, truncation error {:.1e}, orders {:?}; sampled loop: own design {:.3} 1/s, nominal design {:.3} 1/s",
        d.truncation_error,
        d.modes.iter().map(|m| (m.orders.symmetry_block, m.orders.truncation)).collect::<Vec<_>>(),
        own.sampled.max_growth_rate,
        nominal.sampled.max_growth_rate
    );
    assert!(d.truncation_error < 1e-4, "{}", d.truncation_error);
    assert!(d.modes.iter().all(|m| m.controller.n == 12));
    assert!(own.sampled.max_growth_rate < 0.0, "{own:?}");
    assert!(own.continuous.max_growth_rate < 0.0, "{own:?}");
}
