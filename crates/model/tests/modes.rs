//! The eigenvalues near the unstable modes (`plant::modes`), against independent
//! computations: the symmetry blocks for the symmetric rig (and the paper's numbers), the
//! full 976-state matrix for asymmetric rigs.

use num_complex::Complex64;
use rijke_model::lti::eig::eigenvalues;
use rijke_model::plant::modes::{m5_split_hz, unstable_modes, BAND_HZ, MIN_GROWTH};
use rijke_model::rig::modal::Azimuthal;
use rijke_model::rig::symmetry::{eigenvalues_by_symmetry, Origin};
use rijke_model::rig::{network, RigParams};
use std::f64::consts::PI;

fn near(list: &[Complex64], z: Complex64) -> f64 {
    list.iter()
        .map(|w| (w - z).norm())
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn symmetric_rig_gives_the_block_eigenvalues_with_their_labels() {
    let p = RigParams::hot();
    let modes = unstable_modes(&p).unwrap();
    let blocks = eigenvalues_by_symmetry(&p).unwrap();
    let of = |az: Azimuthal| -> Vec<Complex64> {
        blocks
            .iter()
            .filter(|e| e.origin == Origin::Acoustic(az) && e.value.im > 0.0)
            .map(|e| e.value)
            .collect()
    };
    for m in &modes {
        println!("{m:?}");
    }
    let get = |l: &str| {
        modes
            .iter()
            .find(|m| m.label == l)
            .unwrap_or_else(|| panic!("{l}: {modes:?}"))
    };
    let (a, b, c6) = (get("m5a"), get("m5b"), get("m6"));
    for (m, az) in [
        (a, Azimuthal::cos(5)),
        (b, Azimuthal::cos(5)),
        (c6, Azimuthal::cos(6)),
    ] {
        let z = Complex64::new(m.growth_rate, 2.0 * PI * m.freq_hz);
        let d = near(&of(az), z);
        assert!(d < 1e-8 * z.norm(), "{m:?} vs the {az} block: {d:e}");
    }
    // The paper's Fig. 12 family: 557 / 560 Hz, both growing.
    assert!((a.freq_hz - 557.3).abs() < 0.1 && (c6.freq_hz - 560.2).abs() < 0.1);
    assert!((a.growth_rate - 0.31).abs() < 0.01 && (c6.growth_rate - 0.45).abs() < 0.01);
    // A degenerate pair: the split is round-off; each member is one pattern or a mixture
    // of the two, never cos 6.
    assert!(m5_split_hz(&modes).unwrap().abs() < 1e-9);
    assert!(a.fraction[0] + a.fraction[1] > 0.999 && a.fraction[2] < 1e-12);
    assert!(c6.fraction[2] > 0.999);
}

/// Every tube's heat-release gain different (0.5 % spread): the pair splits; the modes are
/// the full matrix's eigenvalues in the band.
#[test]
fn asymmetric_rig_splits_the_pair() {
    let mut p = RigParams::hot();
    for (k, t) in p.tubes.iter_mut().enumerate() {
        t.heat_gain *= 1.0 + 0.005 * ((k as f64) * 2.1).sin();
    }
    let t0 = std::time::Instant::now();
    let modes = unstable_modes(&p).unwrap();
    println!("{:.0} ms", t0.elapsed().as_secs_f64() * 1e3);
    for m in &modes {
        println!("{m:?}");
    }
    let full = eigenvalues(&network::build(&p, p.speakers.gain).unwrap().ss.a).unwrap();
    let in_band: Vec<Complex64> = full
        .iter()
        .copied()
        .filter(|l| {
            let f = l.im / (2.0 * PI);
            f >= BAND_HZ.0 && f <= BAND_HZ.1 && l.re > MIN_GROWTH
        })
        .collect();
    assert_eq!(modes.len(), in_band.len(), "{in_band:?}");
    for m in &modes {
        let z = Complex64::new(m.growth_rate, 2.0 * PI * m.freq_hz);
        assert!(near(&in_band, z) < 1e-7 * z.norm(), "{m:?}");
        assert!(m.fraction.iter().sum::<f64>() <= 1.0 + 1e-12);
    }
    let labels: Vec<&str> = modes.iter().map(|m| m.label.as_str()).collect();
    for l in ["m5a", "m5b", "m6"] {
        assert_eq!(labels.iter().filter(|x| **x == l).count(), 1, "{labels:?}");
    }
    let split = m5_split_hz(&modes).unwrap();
    assert!(split > 1e-4, "split {split} Hz");
}
