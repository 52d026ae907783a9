//! Item 5 of issue 6: repeated instantiate/free (and full initialize) cycles do not grow the
//! resident memory. One test per binary so that no other test allocates meanwhile.
#![cfg(all(target_os = "linux", target_arch = "x86_64"))]

use rijke_fmi_test_support::fmi2::*;
use rijke_fmu_models::plant::AnnularRijke;
use std::ptr;

fn grow_kib(before: usize) -> i64 {
    (rss_pages_trimmed() as i64 - before as i64) * page_size() as i64 / 1024
}

#[test]
fn no_growth_of_resident_memory() {
    rijke_fmi_test_support::fix_mmap_threshold();
    let api = api_of(&own_so(env!("CARGO_PKG_NAME"), "AnnularRijke"));
    let guid = rijke_fmi_export::fmi2::guid::<AnnularRijke>();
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
    // A plant build allocates and frees some 10 MB (eigen and SVD workspaces), so the RSS
    // after one cycle varies by several MB with the heap's fragmentation (seen: -14 to +7
    // MB over 200 cycles). The floor of a window of cycles does not: a leak raises it.
    let n = 200;
    let window = 50;
    let t0 = std::time::Instant::now();
    let rss: Vec<usize> = (0..n)
        .map(|_| {
            full();
            rss_pages_trimmed()
        })
        .collect();
    let floor = |w: &[usize]| w.iter().copied().min().unwrap_or(0) as i64;
    let g2 = (floor(&rss[n - window..]) - floor(&rss[..window])) * page_size() as i64 / 1024;
    let spread = (rss.iter().max().unwrap() - rss.iter().min().unwrap()) * page_size() / 1024;
    println!(
        "| {n} instantiate/initialize/4 steps/state round trip/reset/free cycles ({:.1} s) | RSS floor growth {g2} KiB from the first to the last {window} cycles (spread {spread} KiB) |",
        t0.elapsed().as_secs_f64()
    );
    // A leak of 16 KiB per cycle would raise the floor by 2400 KiB.
    assert!(
        g2 < 1200,
        "the RSS floor grew by {g2} KiB over {n} full cycles"
    );
}
