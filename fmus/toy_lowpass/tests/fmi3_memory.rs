//! FMI 3.0 face: repeated instantiate/free (and full initialize) cycles do not grow the
//! resident memory. One test per binary so that no other test allocates meanwhile.
#![cfg(all(target_os = "linux", target_arch = "x86_64"))]

use rijke_fmi_export::{Layout, Variables};
use rijke_fmi_test_support::fmi3::suite::{self, Subject};
use toy_lowpass::{LowPass, LowPassVars};

#[test]
fn fmi3_no_growth_of_resident_memory() {
    let layout: &'static Layout = Box::leak(Box::new(Layout::new(LowPassVars::declarations())));
    let s = Subject::new(
        "toy_lowpass",
        rijke_fmi_test_support::so_path("toy_lowpass").expect("libtoy_lowpass.so"),
        rijke_fmi_export::fmi3::instantiation_token::<LowPass>(),
        rijke_fmi_export::fmi2::guid::<LowPass>(),
        layout,
        None,
        0.01,
        &["u"],
        |k| vec![(k as f64).sin()],
        &["y", "y_gain"],
    );
    for row in suite::cycles_and_rss(&s, 20_000, 2_000) {
        println!("{row}");
    }
}
