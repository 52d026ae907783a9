//! FMI 3.0 face: repeated instantiate/free (and full initialize) cycles do not grow the
//! resident memory. One test per binary so that no other test allocates meanwhile.
#![cfg(all(target_os = "linux", target_arch = "x86_64"))]

use rijke_fmi_export::{Layout, Variables};
use rijke_fmi_test_support::fmi3::own_so;
use rijke_fmi_test_support::fmi3::suite::{self, Subject};
use rijke_fmu_models::controller::{ControllerVars, ModalLqg};

#[test]
fn fmi3_no_growth_of_resident_memory() {
    let layout: &'static Layout = Box::leak(Box::new(Layout::new(ControllerVars::declarations())));
    let dir = std::env::temp_dir().join(format!("rijke-fmi3-ctl-mem-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let d = rijke_model::control::design::design(&rijke_model::rig::RigParams::hot()).unwrap();
    std::fs::write(dir.join("design.json"), serde_json::to_vec(&d).unwrap()).unwrap();
    let s = Subject::new(
        "ModalLQG",
        own_so(env!("CARGO_PKG_NAME"), "ModalLQG"),
        rijke_fmi_export::fmi3::instantiation_token::<ModalLqg>(),
        rijke_fmi_export::fmi2::guid::<ModalLqg>(),
        layout,
        Some(dir.clone()),
        1.0 / 8192.0,
        &["p_mic"],
        |k| vec![10.0 * (k as f64).sin(); 12],
        &["v_act"],
    );
    for row in suite::cycles_and_rss(&s, 3_000, 300) {
        println!("{row}");
    }
    std::fs::remove_dir_all(&dir).ok();
}
