//! The time-domain plant against the eigenvalues, its own refinement, and its contracts.

use nalgebra::DVector;
use rijke_model::plant::simd::Isa;
use rijke_model::plant::{Plant, PlantConfig};
use rijke_model::rig::analysis::{eigen_rows, half_wave_family};
use rijke_model::rig::modal::{mic_basis, Azimuthal};
use rijke_model::rig::symmetry::block;
use rijke_model::rig::RigParams;

const H: f64 = 1.0 / 8192.0;

fn modal(p: &Plant, az: Azimuthal) -> f64 {
    mic_basis(az).dot(&DVector::from_row_slice(p.p_mic()))
}

/// Least-squares slope of ln(RMS) over consecutive windows.
fn growth_rate(samples: &[f64], dt: f64, window: usize) -> f64 {
    let pts: Vec<(f64, f64)> = samples
        .chunks(window)
        .filter(|c| c.len() == window)
        .enumerate()
        .map(|(k, c)| {
            let rms = (c.iter().map(|v| v * v).sum::<f64>() / window as f64).sqrt();
            ((k as f64 + 0.5) * window as f64 * dt, rms.ln())
        })
        .collect();
    let n = pts.len() as f64;
    let (sx, sy) = pts.iter().fold((0.0, 0.0), |(a, b), p| (a + p.0, b + p.1));
    let (mx, my) = (sx / n, sy / n);
    let num: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let den: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    num / den
}

#[test]
fn unsaturated_growth_rates_equal_the_eigenvalues() {
    let cfg = PlantConfig {
        u_sat: 1e6,
        noise_rms: 1e-3,
        a0: [0.0; 3],
        ..PlantConfig::default()
    };
    let mut plant = Plant::new(cfg.clone()).unwrap();
    let pats = [
        Azimuthal::cos(4),
        Azimuthal::cos(5),
        Azimuthal::sin(5),
        Azimuthal::cos(6),
    ];
    let mut series: Vec<Vec<f64>> = vec![Vec::new(); pats.len()];
    let steps = (6.0 / H) as usize;
    for k in 0..steps {
        if k == (0.3 / H) as usize {
            plant.set_noise_rms(0.0);
        }
        plant.step(&[0.0; 6], H).unwrap();
        if plant.time() >= 2.0 {
            for (s, &az) in series.iter_mut().zip(&pats) {
                s.push(modal(&plant, az));
            }
        }
    }
    let fam = half_wave_family(&eigen_rows(&cfg.rig).unwrap());
    for (s, az) in series.iter().zip(pats) {
        let fitted = growth_rate(s, H, 1024);
        let eig = fam
            .iter()
            .find(|r| {
                r.m == Some(az.m)
                    && r.trig
                        == Some(if az.m == 5 && az == Azimuthal::sin(5) {
                            "sin"
                        } else {
                            "cos"
                        })
            })
            .unwrap()
            .growth_rate;
        println!("{az}: fitted {fitted:.4} 1/s, eigenvalue {eig:.4} 1/s");
        assert!(
            (fitted - eig).abs() < 0.02,
            "{az}: fitted {fitted} vs eigenvalue {eig}"
        );
    }
}

fn run(cfg: &PlantConfig, seconds: f64) -> Vec<[f64; 3]> {
    let mut plant = Plant::new(cfg.clone()).unwrap();
    (0..(seconds / H) as usize)
        .map(|_| {
            plant.step(&[0.0; 6], H).unwrap();
            plant.modal_pressures()
        })
        .collect()
}

/// Mean frequency from the zero crossings (linear interpolation) of component `i`.
fn frequency(x: &[[f64; 3]], i: usize, from: usize) -> f64 {
    let mut crossings = Vec::new();
    for k in from + 1..x.len() {
        let (a, b) = (x[k - 1][i], x[k][i]);
        if a <= 0.0 && b > 0.0 {
            crossings.push((k - 1) as f64 + a / (a - b));
        }
    }
    let n = crossings.len() - 1;
    n as f64 / ((crossings[n] - crossings[0]) * H)
}

fn envelope(x: &[[f64; 3]], i: usize, from: usize) -> f64 {
    x[from..].iter().map(|m| m[i].abs()).fold(0.0, f64::max)
}

#[test]
fn saturated_regime_converges_with_finer_internal_steps() {
    // Into the cos 6 limit cycle (saturated from about 3 s on).
    let secs = 6.0;
    let runs: Vec<Vec<[f64; 3]>> = [1, 4, 16]
        .iter()
        .map(|&s| {
            run(
                &PlantConfig {
                    substeps: s,
                    ..PlantConfig::default()
                },
                secs,
            )
        })
        .collect();
    let from = ((secs - 1.0) / H) as usize;
    let amp: Vec<f64> = runs.iter().map(|r| envelope(r, 2, from)).collect();
    let err = |a: &Vec<[f64; 3]>, b: &Vec<[f64; 3]>| {
        a[from..]
            .iter()
            .zip(&b[from..])
            .map(|(x, y)| (x[2] - y[2]).abs())
            .fold(0.0, f64::max)
    };
    let (e1, e4) = (err(&runs[0], &runs[2]), err(&runs[1], &runs[2]));
    let freq: Vec<f64> = runs.iter().map(|r| frequency(r, 2, from)).collect();
    println!(
        "limit cycle cos6: {:.3} / {:.3} / {:.3} Pa, {:.4} / {:.4} / {:.4} Hz (1 / 4 / 16 substeps); \
         max deviation from 16 substeps over the last second: {e1:.3} Pa (1), {e4:.3} Pa (4)",
        amp[0], amp[1], amp[2], freq[0], freq[1], freq[2]
    );
    assert!(
        amp[2] > 300.0,
        "the cos 6 mode saturates into a limit cycle"
    );
    assert!(
        (amp[0] - amp[2]).abs() / amp[2] < 0.01,
        "amplitude within 1 %"
    );
    assert!((freq[0] - freq[2]).abs() < 0.05, "frequency within 0.05 Hz");
    assert!(
        e4 < 0.5 * e1,
        "the hold error shrinks with the internal step"
    );
}

/// On every instruction set: a plant restored from a snapshot (through JSON) continues bit
/// for bit like the uninterrupted one, outputs and state (the outputs recomputed after the
/// restore equal the step's sums). An odd number of steps before the snapshot: the
/// continued plant then passes over its units in the other direction than the fresh one.
#[test]
fn state_restore_continues_bit_identically() {
    for isa in Isa::available() {
        let mut a = Plant::with_isa(PlantConfig::default(), isa).unwrap();
        assert_eq!(a.isa(), Some(isa));
        for _ in 0..2001 {
            a.step(&[0.1, -0.2, 0.0, 0.3, 0.0, 0.05], H).unwrap();
        }
        let snap = a.state();
        let json = serde_json::to_string(&snap).unwrap();
        let mut b = Plant::with_isa(PlantConfig::default(), isa).unwrap();
        b.restore(&serde_json::from_str(&json).unwrap()).unwrap();
        assert_eq!(a.p_mic().map(f64::to_bits), b.p_mic().map(f64::to_bits));
        assert_eq!(a.u_us().map(f64::to_bits), b.u_us().map(f64::to_bits));
        for k in 0..500 {
            let v = [0.01 * k as f64, 0.0, 0.0, 0.0, -0.2, 0.0];
            a.step(&v, H).unwrap();
            b.step(&v, H).unwrap();
            assert_eq!(
                a.p_mic().map(f64::to_bits),
                b.p_mic().map(f64::to_bits),
                "{isa:?}"
            );
        }
        assert_eq!(a.state(), b.state(), "{isa:?}");
    }
}

/// The selected instruction set is the best available one unless `RIJKE_SIMD` asks for
/// another, and every plant of the process uses it (checked in child processes of this test
/// binary, as the choice is made once per process).
#[test]
fn rijke_simd_selects_the_instruction_set_of_every_plant() {
    const NAME: &str = "rijke_simd_selects_the_instruction_set_of_every_plant";
    if let Ok(expect) = std::env::var("RIJKE_SIMD_EXPECT") {
        assert_eq!(Isa::selected().name(), expect);
        let p = Plant::new(PlantConfig::default()).unwrap();
        assert_eq!(p.isa().map(Isa::name), Some(expect.as_str()));
        return;
    }
    if std::env::var("RIJKE_SIMD").is_err() {
        assert_eq!(Isa::selected(), Isa::best());
    }
    for request in [
        None,
        Some("sse2"),
        Some("avx2"),
        Some("AVX512"),
        Some("bogus"),
    ] {
        let expect = Isa::choose(request);
        let mut cmd = std::process::Command::new(std::env::current_exe().unwrap());
        cmd.args(["--exact", NAME, "--test-threads=1"])
            .env("RIJKE_SIMD_EXPECT", expect.name());
        match request {
            Some(r) => cmd.env("RIJKE_SIMD", r),
            None => cmd.env_remove("RIJKE_SIMD"),
        };
        let out = cmd.output().unwrap();
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert!(
            out.status.success() && stdout.contains("1 passed"),
            "{request:?} -> {expect:?}: {stdout}{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
}

#[test]
fn stepping_is_independent_of_the_communication_grid() {
    let mut a = Plant::new(PlantConfig::default()).unwrap();
    let mut b = Plant::new(PlantConfig::default()).unwrap();
    for _ in 0..300 {
        a.step(&[0.2; 6], 3.0 * H).unwrap();
        for _ in 0..3 {
            b.step(&[0.2; 6], H).unwrap();
        }
    }
    assert_eq!(a.p_mic().map(f64::to_bits), b.p_mic().map(f64::to_bits));
    // Alternating step lengths (the plant keeps the split of the last one): the same
    // internal steps as steps of H, bit for bit.
    let mut d = Plant::new(PlantConfig::default()).unwrap();
    let mut e = Plant::new(PlantConfig::default()).unwrap();
    for k in 0..200 {
        let n = [1, 3, 2][k % 3];
        d.step(&[0.2; 6], n as f64 * H).unwrap();
        for _ in 0..n {
            e.step(&[0.2; 6], H).unwrap();
        }
    }
    assert_eq!(d.time().to_bits(), e.time().to_bits());
    assert_eq!(d.p_mic().map(f64::to_bits), e.p_mic().map(f64::to_bits));
    // A step that is not a multiple of the internal step is accepted and stays close.
    let mut c = Plant::new(PlantConfig::default()).unwrap();
    let h = 1e-4;
    for _ in 0..1000 {
        c.step(&[0.2; 6], h).unwrap();
    }
    assert!((c.time() - 0.1).abs() < 1e-12);
    assert!(c.p_mic().iter().all(|v| v.is_finite()));
    // The internal steps a step takes (what the FMU bounds): whole internal steps, and a
    // remainder as one more. H is 1 internal step at the default, 4 at substeps = 4.
    for (h, n) in [(H, 1.0), (3.0 * H, 3.0), (2.5 * H, 3.0), (h, 1.0)] {
        assert_eq!(c.internal_steps(h), n, "h = {h}");
    }
    let mut f = Plant::new(PlantConfig {
        substeps: 4,
        ..PlantConfig::default()
    })
    .unwrap();
    for (h, n) in [(H, 4.0), (0.5 * H, 2.0), (0.3 * H, 2.0), (1.0, 32768.0)] {
        assert_eq!(f.internal_steps(h), n, "substeps 4, h = {h}");
    }
    assert_eq!(f.internal_steps(f64::MAX), f64::INFINITY);
}

#[test]
fn noise_is_deterministic_and_has_the_set_rms() {
    let cfg = PlantConfig {
        a0: [0.0; 3],
        noise_rms: 1e-3,
        ..PlantConfig::default()
    };
    let x = run(&cfg, 0.2);
    let y = run(&cfg, 0.2);
    assert_eq!(x, y);
    let z = run(
        &PlantConfig {
            noise_seed: 2,
            ..cfg.clone()
        },
        0.2,
    );
    assert_ne!(x, z);
    let mut n = rijke_model::plant::noise::Noise::new(7, 0.5, 12);
    let mut sum2 = 0.0;
    let count = 20_000;
    for k in 0..count {
        n.advance_to(k);
        sum2 += n.value.iter().map(|v| v * v).sum::<f64>();
    }
    let rms = (sum2 / (12 * count) as f64).sqrt();
    assert!((rms - 0.5).abs() < 0.01, "rms {rms}");
}

#[test]
fn structural_zero_modes_are_not_excited_by_any_input() {
    let p = RigParams::hot();
    for az in [Azimuthal::cos(0), Azimuthal::cos(5), Azimuthal::cos(6)] {
        let b = block(&p, az, Some(az), 400.0).unwrap();
        let svd = b.ss.a.clone().svd(true, false);
        let (k, smin) = svd
            .singular_values
            .iter()
            .enumerate()
            .min_by(|a, b| a.1.partial_cmp(b.1).unwrap())
            .unwrap();
        let smax = svd.singular_values.max();
        assert!(smin / smax < 1e-12, "{az}: a zero eigenvalue");
        let w = svd.u.as_ref().unwrap().column(k); // left null vector
        for (j, name) in b.ss.inputs.iter().enumerate() {
            let col = b.ss.b.column(j);
            let proj = w.dot(&col).abs() / col.norm();
            assert!(
                proj < 1e-9,
                "{az}: input {name} excites the slug mode ({proj:e})"
            );
        }
    }
}

#[test]
fn bad_configuration_and_inputs_are_reported() {
    let err = Plant::new(PlantConfig {
        u_sat: 0.0,
        ..PlantConfig::default()
    })
    .unwrap_err();
    assert!(err.contains("u_sat"), "{err}");
    let mut rig = RigParams::hot();
    rig.tubes[3].xg = 0.5;
    let err = Plant::new(PlantConfig {
        rig,
        ..PlantConfig::default()
    })
    .unwrap_err();
    assert!(err.contains("xg"), "{err}");
    let mut p = Plant::new(PlantConfig::default()).unwrap();
    let before = p.state();
    let err = p.step(&[f64::NAN, 0.0, 0.0, 0.0, 0.0, 0.0], H).unwrap_err();
    assert!(err.contains("v_act[1]"), "{err}");
    assert_eq!(p.state(), before, "a rejected step changes nothing");
    assert!(p.step(&[0.0; 6], -1.0).is_err());
}

/// A step whose state overflows fails and leaves the plant exactly as before (time, noise,
/// state, outputs, held voltages), whether it is one internal step (undone in place), several
/// internal steps (restored from a snapshot) or the reference propagation.
#[test]
fn a_failed_step_leaves_the_plant_unchanged() {
    let mut cases = vec![(Propagation::Reference, H, Isa::selected())];
    for isa in Isa::available() {
        for h in [H, 3.0 * H, 1.5 * H] {
            cases.push((Propagation::Fast, h, isa));
        }
    }
    for (propagation, h, isa) in cases {
        let cfg = PlantConfig {
            propagation,
            noise_rms: 0.01,
            ..PlantConfig::default()
        };
        let mut p = Plant::with_isa(cfg.clone(), isa).unwrap();
        let v1 = [0.1, -0.2, 0.3, 0.0, 0.05, -0.1];
        for _ in 0..10 {
            p.step(&v1, H).unwrap();
        }
        // Finite but so large that the next step overflows.
        let mut huge = p.state();
        huge.z.iter_mut().for_each(|z| *z = 1e307);
        p.restore(&huge).unwrap();
        // Bits, so that NaN outputs (of overflowing sums) compare equal to themselves.
        let bits = |p: &Plant| {
            let b = |x: &[f64; 12]| x.map(f64::to_bits);
            (p.state(), b(p.p_mic()), b(p.u_us()), p.time())
        };
        let before = bits(&p);
        let err = p.step(&[1.0; 6], h).unwrap_err();
        assert!(err.contains("not finite"), "{err}");
        let after = bits(&p);
        assert_eq!(
            after, before,
            "{propagation:?} {isa:?}, h = {h}: the failed step changed the plant"
        );
        // Back to a normal state: it continues like a plant that never failed.
        let mut normal = Plant::with_isa(cfg, isa).unwrap();
        for _ in 0..10 {
            normal.step(&v1, H).unwrap();
        }
        p.restore(&normal.state()).unwrap();
        for _ in 0..5 {
            p.step(&v1, h).unwrap();
            normal.step(&v1, h).unwrap();
        }
        assert_eq!(
            p.state(),
            normal.state(),
            "{propagation:?} {isa:?}, h = {h}"
        );
        assert_eq!(p.p_mic(), normal.p_mic());
    }
}

use rijke_model::lti::eig::eigenvalues;
use rijke_model::plant::Propagation;
use rijke_model::rig::network;

fn reference(cfg: &PlantConfig) -> PlantConfig {
    PlantConfig {
        propagation: Propagation::Reference,
        ..cfg.clone()
    }
}

/// Max |p_fast - p_ref| / max |p_ref| over `steps` steps with the voltages `v(k)`.
fn fast_vs_reference(
    fast: &mut Plant,
    refp: &mut Plant,
    steps: usize,
    v: impl Fn(usize) -> [f64; 6],
) -> (f64, usize) {
    let (mut err, mut scale, mut saturated) = (0.0f64, 0.0f64, 0);
    let u_sat = fast.config().u_sat;
    for k in 0..steps {
        fast.step(&v(k), H).unwrap();
        refp.step(&v(k), H).unwrap();
        for (a, b) in fast.p_mic().iter().zip(refp.p_mic()) {
            err = err.max((a - b).abs());
            scale = scale.max(b.abs());
        }
        if refp.u_us().iter().any(|u| u.abs() > u_sat) {
            saturated += 1;
        }
    }
    (err / scale, saturated)
}

#[test]
fn fast_propagation_matches_the_reference_in_the_linear_regime() {
    let cfg = PlantConfig {
        u_sat: 1e6,
        noise_rms: 1e-3,
        ..PlantConfig::default()
    };
    let fast = Plant::new(cfg.clone()).unwrap();
    let refp0 = Plant::new(reference(&cfg)).unwrap();
    assert_eq!(fast.propagation(), Propagation::Fast);
    assert_eq!(refp0.propagation(), Propagation::Reference);
    let infos = fast.unit_info();
    let worst = infos
        .iter()
        .filter(|u| !u.dense)
        .map(|u| u.cond)
        .fold(0.0, f64::max);
    println!(
        "units {:?}, worst modal cond(V) {worst:.3e}",
        fast.component_sizes()
    );
    assert!(worst < 1e5, "modal units are well conditioned");
    let volts = |k: usize| {
        let t = k as f64 * H;
        [0.0, 1.0, 2.0, 3.0, 4.0, 5.0]
            .map(|j| 0.002 * (2.0 * std::f64::consts::PI * 500.0 * t + j).sin())
    };
    for isa in Isa::available() {
        let mut fast = Plant::with_isa(cfg.clone(), isa).unwrap();
        let mut refp = refp0.clone();
        let (rel, sat) = fast_vs_reference(&mut fast, &mut refp, (1.0 / H) as usize, volts);
        println!(
            "{}: linear, 1 s with noise and voltages: max |p_fast - p_ref| / max |p_ref| = {rel:.6e}",
            isa.name()
        );
        assert_eq!(sat, 0, "the run stays linear");
        assert!(rel < 1e-9, "{isa:?}: relative deviation {rel:e}");
    }
}

/// The instruction sets differ only by rounding (FMA, lane count): 4 s with voltages, into
/// the saturated limit cycle, every level against SSE2.
#[test]
fn instruction_sets_agree_to_rounding() {
    let volts = |k: usize| {
        let t = k as f64 * H;
        [0.0, 1.0, 2.0, 3.0, 4.0, 5.0]
            .map(|j| 0.01 * (2.0 * std::f64::consts::PI * 530.0 * t + j).sin())
    };
    let run = |isa: Isa| {
        let mut p = Plant::with_isa(PlantConfig::default(), isa).unwrap();
        (0..(4.0 / H) as usize)
            .map(|k| {
                p.step(&volts(k), H).unwrap();
                *p.p_mic()
            })
            .collect::<Vec<_>>()
    };
    let base = run(Isa::Sse2);
    let scale = base.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(scale > 100.0, "into the limit cycle");
    for isa in Isa::available() {
        let p = run(isa);
        let worst = p
            .iter()
            .flatten()
            .zip(base.iter().flatten())
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        println!(
            "{}: max |p - p_sse2| / max |p| over 4 s = {:.3e}",
            isa.name(),
            worst / scale
        );
        assert!(worst / scale < 1e-12, "{isa:?}: {:e}", worst / scale);
        if isa == Isa::Sse2 {
            assert_eq!(worst, 0.0, "deterministic");
        }
    }
}

#[test]
fn fast_propagation_matches_the_reference_when_saturated() {
    // Reference into the cos 6 limit cycle, then both continue from the same state.
    let cfg = PlantConfig::default();
    let mut refp = Plant::new(reference(&cfg)).unwrap();
    for _ in 0..(4.0 / H) as usize {
        refp.step(&[0.0; 6], H).unwrap();
    }
    let refp0 = refp;
    for isa in Isa::available() {
        let mut refp = refp0.clone();
        let mut fast = Plant::with_isa(cfg.clone(), isa).unwrap();
        fast.import(&refp).unwrap();
        let start = fast
            .p_mic()
            .iter()
            .zip(refp.p_mic())
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        let (rel, sat) = fast_vs_reference(&mut fast, &mut refp, (0.2 / H) as usize, |_| [0.0; 6]);
        println!(
            "{}: saturated, 0.2 s from t = 4 s: {sat} saturated steps, import deviation \
             {start:.2e} Pa, max |p_fast - p_ref| / max |p_ref| = {rel:.6e}",
            isa.name()
        );
        assert!(sat > 100, "the excess feedback is active");
        assert!(rel < 1e-7, "{isa:?}: relative deviation {rel:e}");
    }
}

/// Every state, also those no output sees (annulus modes no tube pattern couples to): from
/// an arbitrary state, the fast propagation's full physical state follows the reference's.
#[test]
fn fast_propagation_matches_the_reference_in_every_state() {
    let cfg = PlantConfig {
        u_sat: 1e6,
        noise_rms: 0.0,
        a0: [0.0; 3],
        ..PlantConfig::default()
    };
    let mut refp = Plant::new(reference(&cfg)).unwrap();
    let mut s = refp.state();
    let mut seed = 12345u64;
    for z in s.z.iter_mut() {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        *z = (seed >> 11) as f64 / (1u64 << 52) as f64 - 1.0;
    }
    refp.restore(&s).unwrap();
    let refp0 = refp;
    for isa in Isa::available() {
        let mut refp = refp0.clone();
        let mut fast = Plant::with_isa(cfg.clone(), isa).unwrap();
        fast.import(&refp).unwrap();
        let x0 = refp.physical_state();
        let rel = |a: &DVector<f64>, b: &DVector<f64>| (a - b).norm() / b.norm();
        assert!(rel(&fast.physical_state(), &x0) < 1e-10, "round trip");
        for _ in 0..200 {
            refp.step(&[0.0; 6], H).unwrap();
            fast.step(&[0.0; 6], H).unwrap();
        }
        let (xf, xr) = (fast.physical_state(), refp.physical_state());
        assert!(rel(&xr, &x0) > 1e-3, "the state moved");
        let worst = rel(&xf, &xr);
        println!(
            "{}: 200 steps from a random state: |x_fast - x_ref| / |x_ref| = {worst:.6e}",
            isa.name()
        );
        assert!(worst < 1e-8, "{isa:?}: relative deviation {worst:e}");
        // Steps shorter than the internal one (each a step of another length, whose
        // coefficients the fast propagation computes apart from the nominal ones).
        let (mut refp, mut fast2) = (refp0.clone(), Plant::with_isa(cfg.clone(), isa).unwrap());
        fast2.import(&refp).unwrap();
        for _ in 0..200 {
            refp.step(&[0.0; 6], 1e-4).unwrap();
            fast2.step(&[0.0; 6], 1e-4).unwrap();
        }
        let worst = rel(&fast2.physical_state(), &refp.physical_state());
        println!("{}: 200 steps of 1e-4 s: {worst:.6e}", isa.name());
        assert!(
            worst < 1e-8,
            "{isa:?}: relative deviation {worst:e} (steps of 1e-4 s)"
        );
    }
}

#[test]
fn asymmetric_rig_grows_at_its_eigenvalues() {
    let mut rig = RigParams::hot();
    rig.tubes[0].lt *= 1.01;
    assert!(!rig.is_symmetric());
    let cfg = PlantConfig {
        rig: rig.clone(),
        u_sat: 1e6,
        noise_rms: 1e-3,
        a0: [0.0; 3],
        ..PlantConfig::default()
    };
    let mut plant = Plant::new(cfg.clone()).unwrap();
    assert_eq!(plant.propagation(), Propagation::Fast);
    let net = network::build(&rig, rig.speakers.gain).unwrap();
    let ev = eigenvalues(&net.ss.a).unwrap();
    // The growing patterns (a decaying one is swamped by what the asymmetry mixes in).
    let pats = [Azimuthal::cos(5), Azimuthal::sin(5), Azimuthal::cos(6)];
    let mut series: Vec<Vec<f64>> = vec![Vec::new(); pats.len()];
    for k in 0..(6.0 / H) as usize {
        if k == (0.3 / H) as usize {
            plant.set_noise_rms(0.0);
        }
        plant.step(&[0.0; 6], H).unwrap();
        if plant.time() >= 2.0 {
            for (s, &az) in series.iter_mut().zip(&pats) {
                s.push(modal(&plant, az));
            }
        }
    }
    // Each pattern grows at the eigenvalues near its frequency (the symmetric rig's): the
    // asymmetry splits the m = 5 pair, whose patterns then see a mixture of the two.
    let fam = half_wave_family(&eigen_rows(&RigParams::hot()).unwrap());
    for (s, az) in series.iter().zip(pats) {
        let f0 = fam.iter().find(|r| r.m == Some(az.m)).unwrap().freq_hz;
        let near: Vec<f64> = ev
            .iter()
            .filter(|l| l.im > 0.0 && (l.im / (2.0 * std::f64::consts::PI) - f0).abs() < 3.0)
            .map(|l| l.re)
            .collect();
        let fitted = growth_rate(s, H, 1024);
        println!(
            "asymmetric {az}: fitted {fitted:.4} 1/s, eigenvalues near {f0:.1} Hz: {near:.4?} 1/s"
        );
        let closest = near
            .iter()
            .map(|g| (g - fitted).abs())
            .fold(f64::INFINITY, f64::min);
        assert!(closest < 0.01, "{az}: fitted {fitted} vs {near:?}");
    }
}

/// Per-tube parameters couple the tube patterns: the fast propagation then works on the
/// coupled units and must still follow the exact reference, in the saturated regime with
/// noise and voltages, outputs and full state. Tube 1 alone (on the mirror axis) keeps cos and
/// sin patterns apart (a unit of 510 states); tube 8 as well couples everything (890; the
/// reference's 932-state component also exercises the initial state without speaker states,
/// on which faer's eigen solver stalled with them).
#[test]
fn asymmetric_rig_fast_propagation_matches_the_reference() {
    let mut one = RigParams::hot();
    one.tubes[0].lt *= 1.01;
    let mut two = one.clone();
    two.tubes[7].xg *= 0.98;
    for (rig, unit) in [(one, 510), (two, 890)] {
        let cfg = PlantConfig {
            rig,
            noise_rms: 1e-3,
            ..PlantConfig::default()
        };
        let mut fast = Plant::new(cfg.clone()).unwrap();
        assert_eq!(fast.propagation(), Propagation::Fast);
        assert!(
            fast.component_sizes().contains(&unit),
            "{:?}",
            fast.component_sizes()
        );
        let mut refp = Plant::new(reference(&cfg)).unwrap();
        let volts = |k: usize| {
            let t = k as f64 * H;
            [0.0, 1.0, 2.0, 3.0, 4.0, 5.0]
                .map(|j| 0.01 * (2.0 * std::f64::consts::PI * 560.0 * t + j).sin())
        };
        // Into saturation first (the limit cycle builds up within 3 s), then compared.
        for k in 0..(3.0 / H) as usize {
            fast.step(&volts(k), H).unwrap();
            refp.step(&volts(k), H).unwrap();
        }
        let (rel, sat) = fast_vs_reference(&mut fast, &mut refp, (0.5 / H) as usize, volts);
        let dx =
            (fast.physical_state() - refp.physical_state()).norm() / refp.physical_state().norm();
        println!(
            "asymmetric rig (unit {unit}), 3 to 3.5 s: {sat} saturated steps, \
             max |dp| / max |p| = {rel:.2e}, state {dx:.2e}"
        );
        assert!(sat > 100, "the excess feedback is active");
        assert!(rel < 1e-7, "relative deviation {rel:e}");
        assert!(dx < 1e-7, "state deviation {dx:e}");
    }
}

#[test]
fn old_configurations_without_propagation_still_load() {
    let mut v = serde_json::to_value(PlantConfig::default()).unwrap();
    v.as_object_mut().unwrap().remove("propagation");
    let cfg: PlantConfig = serde_json::from_value(v).unwrap();
    assert_eq!(cfg, PlantConfig::default());
    // A fast state does not restore into a reference plant.
    let fast = Plant::new(PlantConfig::default()).unwrap();
    let mut refp = Plant::new(reference(&PlantConfig::default())).unwrap();
    assert!(refp.restore(&fast.state()).is_err());
}

/// The step reports a non-finite state whichever unit holds it: an infinity planted in one
/// unit at a time (the units that reach no output among them: the speaker units and the
/// unobservable sin 6 annulus unit, which the step checks directly), on every instruction set.
#[test]
fn a_non_finite_state_is_found_in_every_unit() {
    use rijke_model::plant::fast::FastPropagator;
    let rig = RigParams::hot();
    let net = rijke_model::rig::network::build(&rig, rig.speakers.gain).unwrap();
    for isa in Isa::available() {
        let mut f = FastPropagator::with_isa(&net, H, isa).unwrap();
        let units = f.unit_info();
        assert!(
            units.iter().any(|u| u.outputs == 0 && !u.dense),
            "a modal unit without outputs"
        );
        assert!(units.iter().any(|u| u.dense), "dense units");
        let len = f.state_len();
        let mut off = 0;
        for (k, u) in units.iter().enumerate() {
            let entries = if u.dense {
                u.states
            } else {
                2 * (u.real_modes + u.complex_pairs)
            };
            let mut s = vec![0.0; len];
            s[off] = f64::INFINITY;
            f.set_state(&s).unwrap();
            assert!(
                !f.step(H),
                "{isa:?}: infinity in unit {k} ({u:?}) not reported"
            );
            f.set_state(&vec![0.0; len]).unwrap();
            assert!(f.step(H), "{isa:?}: a zero state reported non-finite");
            off += entries;
        }
        assert_eq!(off, len);
    }
}
