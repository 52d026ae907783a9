//! FMI 3.0 face: repeated instantiate/free (and full initialize) cycles do not grow the
//! resident memory. One test per binary so that no other test allocates meanwhile.
#![cfg(all(target_os = "linux", target_arch = "x86_64"))]

use rijke_fmi_export::{Layout, Variables};
use rijke_fmi_test_support::fmi3::own_so;
use rijke_fmi_test_support::fmi3::suite::{self, Subject};
use rijke_fmu_models::plant::{AnnularRijke, PlantVars};

#[test]
fn fmi3_no_growth_of_resident_memory() {
    let layout: &'static Layout = Box::leak(Box::new(Layout::new(PlantVars::declarations())));
    let s = Subject::new(
        "AnnularRijke",
        own_so(env!("CARGO_PKG_NAME"), "AnnularRijke"),
        rijke_fmi_export::fmi3::instantiation_token::<AnnularRijke>(),
        rijke_fmi_export::fmi2::guid::<AnnularRijke>(),
        layout,
        None,
        1.0 / 8192.0,
        &["v_act"],
        |k| vec![0.1 * (k as f64).sin(); 6],
        &["p_mic"],
    );
    for row in suite::cycles_and_rss(&s, 10_000, 100) {
        println!("{row}");
    }
}
