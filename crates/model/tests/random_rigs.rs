//! No rig hangs: 200 random asymmetric rigs (every per-tube quantity drawn with a random
//! spread from 1e-6 to 5 %, plus rigs with structure: one tube changed, two identical
//! tubes, mirror symmetry) each build their fast plant, the initial state along the unstable
//! eigenvectors included, within a time limit; every tenth also its modes near the unstable
//! ones. A build that does not finish fails the test with the rig that caused it. Two halves
//! run as two tests (in parallel under the test harness).

use rijke_model::plant::modes::unstable_modes;
use rijke_model::plant::{Plant, PlantConfig, Propagation};
use rijke_model::rig::RigParams;
use std::sync::mpsc;
use std::time::{Duration, Instant};

const RIGS: usize = 200;
/// Far above the typical build (about 1 s) and far below a stall.
const LIMIT: Duration = Duration::from_secs(30);

/// xorshift64*: deterministic draws without a dependency.
struct Rng(u64);
impl Rng {
    fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn normal(&mut self) -> f64 {
        let (u, v) = (self.uniform().max(1e-300), self.uniform());
        (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
    }
}

fn rig(i: usize, rng: &mut Rng) -> RigParams {
    let mut p = RigParams::hot();
    let spread = 10f64.powf(-6.0 + 4.7 * rng.uniform());
    let jitter = |x: &mut f64, rng: &mut Rng| *x *= 1.0 + spread * rng.normal().clamp(-3.0, 3.0);
    match i % 10 {
        // one tube only (a mirror axis through it)
        0 => jitter(&mut p.tubes[i % 12].heat_gain, rng),
        // tubes 1 and 7 identical, the rest random
        1 => {
            for t in p.tubes.iter_mut() {
                jitter(&mut t.lt, rng);
            }
            p.tubes[6] = p.tubes[0].clone();
        }
        // mirror-symmetric: tube k = tube 12 - k
        2 => {
            for k in 0..=6 {
                jitter(&mut p.tubes[k].xg, rng);
                jitter(&mut p.tubes[k].ct, rng);
            }
            for k in 7..12 {
                p.tubes[k] = p.tubes[12 - k].clone();
            }
        }
        // every quantity of every tube
        _ => {
            for t in p.tubes.iter_mut() {
                for x in [
                    &mut t.lt,
                    &mut t.xg,
                    &mut t.xm,
                    &mut t.rt,
                    &mut t.t_us,
                    &mut t.t_ds,
                    &mut t.ct,
                    &mut t.heat_gain,
                ] {
                    jitter(x, rng);
                }
            }
        }
    }
    p
}

fn build_rigs(range: std::ops::Range<usize>) {
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let mut times = Vec::with_capacity(range.len());
    let mut reference = 0;
    let mut most_modes = 0;
    for i in 0..range.end {
        let p = rig(i, &mut rng);
        if i < range.start {
            continue;
        }
        assert!(p.validate().is_ok(), "rig {i} is valid");
        let (tx, rx) = mpsc::channel();
        let q = p.clone();
        std::thread::spawn(move || {
            let i = i;
            let t0 = Instant::now();
            let plant = Plant::new(PlantConfig {
                rig: q.clone(),
                ..PlantConfig::default()
            });
            // What the plant FMU's ExitInitializationMode computes: the plant and its
            // eigenvalues near the unstable modes; every 10th rig also by a new decomposition.
            let modes = plant.as_ref().map_err(|e| e.clone()).and_then(|p| {
                let m = p.modes_near_unstable()?;
                if i % 10 == 0 {
                    assert_eq!(unstable_modes(&q)?, m, "rig {i}");
                }
                Ok(m)
            });
            let _ = tx.send((t0.elapsed(), plant.map(|p| p.propagation()), modes));
        });
        let (dt, prop, modes) = rx.recv_timeout(LIMIT).unwrap_or_else(|_| {
            panic!(
                "rig {i} did not build within {LIMIT:?}: {}",
                serde_json::to_string(&p).unwrap()
            )
        });
        let prop = prop.unwrap_or_else(|e| panic!("rig {i}: {e}"));
        if prop == Propagation::Reference {
            reference += 1;
        }
        let modes = modes.unwrap_or_else(|e| panic!("rig {i}: {e}"));
        // (A 5 % spread can move every mode of the band to decay: no count is asserted.)
        assert!(
            modes.iter().all(|m| m.growth_rate.is_finite()),
            "rig {i}: {modes:?}"
        );
        most_modes = most_modes.max(modes.len());
        times.push(dt.as_secs_f64());
    }
    times.sort_by(f64::total_cmp);
    let n = times.len();
    println!(
        "rigs {range:?}: built in median {:.2} s, max {:.2} s; {reference} fell back to the reference propagation; at most {most_modes} modes near the unstable ones",
        times[n / 2],
        times[n - 1]
    );
    assert_eq!(reference, 0, "every rig propagates fast");
}

#[test]
fn random_asymmetric_rigs_build_within_the_limit_first_half() {
    build_rigs(0..RIGS / 2);
}

#[test]
fn random_asymmetric_rigs_build_within_the_limit_second_half() {
    build_rigs(RIGS / 2..RIGS);
}
