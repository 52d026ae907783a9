//! Item 5 of issue 6: repeated instantiate/free (and full initialize) cycles do not grow the
//! resident memory. One test per binary so that no other test allocates meanwhile.
#![cfg(all(target_os = "linux", target_arch = "x86_64"))]

#[path = "../../abi_common/mod.rs"]
mod common;

use common::*;
use rijke::fmu::plant::AnnularRijke;
use rijke_fmi2::types::*;
use std::ptr;

fn grow_kib(before: usize) -> i64 {
    (rss_pages_trimmed() as i64 - before as i64) * page_size() as i64 / 1024
}

#[test]
fn no_growth_of_resident_memory() {
    let api = api_of(&own_so("AnnularRijke"));
    let guid = rijke_fmi2::guid::<AnnularRijke>();
    let cycle = || {
        let f = Fmu::new(api, &guid, None);
        // exercise the cheap paths too: a set, an FMU state, a log message
        assert_eq!(f.set_real(&[0], &[0.5]), OK);
        let mut s: fmi2FMUstate = ptr::null_mut();
        assert_eq!(f.get_state(&mut s), OK);
        let _ = f.snapshot_bytes();
        // leave `s` live: FreeInstance must free it
        assert_eq!(f.step(0.0, 1e-4), ERROR);
    };
    for _ in 0..500 {
        cycle();
    }
    let before = rss_pages_trimmed();
    let n = 10_000;
    for _ in 0..n {
        cycle();
    }
    let g1 = grow_kib(before);
    println!("| {n} instantiate/set/GetFMUstate/serialize/illegal DoStep/free cycles | RSS growth {g1} KiB |");
    assert!(g1 < 1024, "RSS grew by {g1} KiB over {n} cycles");

    let full = || {
        let f = Fmu::new(api, &guid, None);
        f.init();
        for k in 0..4 {
            assert_eq!(f.step(k as f64 / 8192.0, 1.0 / 8192.0), OK);
        }
        let mut s: fmi2FMUstate = ptr::null_mut();
        assert_eq!(f.get_state(&mut s), OK);
        let b = f.serialize(s);
        let mut d: fmi2FMUstate = ptr::null_mut();
        assert_eq!(f.deserialize(&b, &mut d), OK);
        assert_eq!(f.set_state(d), OK);
        assert_eq!(f.reset(), OK);
    };
    for _ in 0..20 {
        full();
    }
    let before = rss_pages_trimmed();
    let n = 200;
    let t0 = std::time::Instant::now();
    for _ in 0..n {
        full();
    }
    let raw = (rss_pages() as i64 - before as i64) * page_size() as i64 / 1024;
    let g2 = grow_kib(before);
    println!(
        "| {n} instantiate/initialize/4 steps/state round trip/reset/free cycles ({:.1} s) | RSS growth {g2} KiB after malloc_trim ({raw} KiB before) |",
        t0.elapsed().as_secs_f64()
    );
    assert!(g2 < 4096, "RSS grew by {g2} KiB over {n} full cycles");
}
