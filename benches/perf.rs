//! The performance table of issue 7, in one run on one machine:
//! `cargo bench --bench perf` (packages the FMUs from this tree into `target/bench-perf`
//! first; the Python rows need `.venv` with numpy, scipy and fmpy,
//! `bash scripts/python-env.sh`, or `RIJKE_PYTHON`).
//!
//! The plant's limit is measured with the instruction set its kernels run with (the best
//! the CPU has, or `RIJKE_SIMD`): its multiply-add peak (FMA where the kernels fuse) and its
//! read bandwidth, through the same dispatch (`rijke_model::plant::simd::throughput`). Each
//! available set's library step and its own limit are listed too. Times are medians of
//! several runs, the sets interleaved.

use rijke::experiment::rigs::{general_asymmetry, general_deviations};
use rijke::experiment::scenario::{run_in_process, Scenario, STEP};
use rijke::experiment::through_master;
use rijke_master::{Fmu, InstanceOptions, Value};
use rijke_model::control::design::design;
use rijke_model::lti::c2d::c2d_zoh;
use rijke_model::lti::eig::eigenvalues;
use rijke_model::plant::simd::{throughput, Isa};
use rijke_model::plant::{Plant, PlantConfig, Propagation};
use rijke_model::rig::symmetry::eigenvalues_by_symmetry;
use rijke_model::rig::{network, RigParams};
use std::io::Write;
use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};
use wide::f64x4;
mod common;
use common::python;

/// Runs of each timed plant stretch (the median is reported).
const RUNS: usize = 5;

/// The median of `d`, in microseconds per one of `per` steps.
fn median_us(mut d: Vec<Duration>, per: usize) -> f64 {
    d.sort();
    d[d.len() / 2].as_secs_f64() / per as f64 * 1e6
}

/// Runs a Python snippet (OpenBLAS tuning variables removed: numpy's best case); returns
/// its last stdout line.
fn py(script: &str, args: &[&str]) -> Option<String> {
    let out = Command::new(python())
        .arg("-c")
        .arg(script)
        .args(args)
        .env_remove("OPENBLAS_CORETYPE")
        .env_remove("OPENBLAS_L2_SIZE")
        .output()
        .ok()?;
    if !out.status.success() {
        eprintln!("python failed: {}", String::from_utf8_lossy(&out.stderr));
        return None;
    }
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .last()
        .map(|s| s.to_string())
}

fn write_f64(path: &Path, m: &nalgebra::DMatrix<f64>) {
    let mut f = std::io::BufWriter::new(std::fs::File::create(path).unwrap());
    for i in 0..m.nrows() {
        for j in 0..m.ncols() {
            f.write_all(&m[(i, j)].to_le_bytes()).unwrap();
        }
    }
}

fn rss_kib() -> f64 {
    let s = std::fs::read_to_string("/proc/self/statm").unwrap_or_default();
    let pages: f64 = s
        .split_whitespace()
        .nth(1)
        .and_then(|x| x.parse().ok())
        .unwrap_or(0.0);
    pages * 4.0
}

/// Multiply-add throughput of `wide::f64x4` (two SSE2 halves in this baseline build, no FMA:
/// the SSE2 level, measured the way the limit was before the kernels were dispatched) with
/// `C` independent chains, GFLOP/s.
fn mul_add_gflops<const C: usize>() -> f64 {
    let n = 10_000_000u64;
    let mut acc = [f64x4::splat(1.0); C];
    let (m, a) = (f64x4::splat(0.999_999_9), f64x4::splat(1e-9));
    let t = Instant::now();
    for _ in 0..n {
        for x in acc.iter_mut() {
            *x = *x * m + a;
        }
    }
    let s: f64 = acc.iter().map(|x| x.to_array().iter().sum::<f64>()).sum();
    std::hint::black_box(s);
    (n * C as u64 * 4 * 2) as f64 / t.elapsed().as_secs_f64() * 1e-9
}

/// The machine's best: the code generated for a chain count decides whether latency or
/// throughput limits it (measured here: 10 to 29 GFLOP/s), and the other core's load varies.
fn peak_gflops() -> f64 {
    (0..3)
        .flat_map(|_| {
            [
                mul_add_gflops::<4>(),
                mul_add_gflops::<6>(),
                mul_add_gflops::<8>(),
                mul_add_gflops::<12>(),
                mul_add_gflops::<16>(),
            ]
        })
        .fold(0.0, f64::max)
}

/// Read bandwidth over a working set of `bytes` (cache-resident like the step's) with `C`
/// accumulators, GB/s.
fn read_gbps_with<const C: usize>(bytes: usize) -> f64 {
    let v = vec![f64x4::splat(1.0); bytes.div_ceil(32).max(C)];
    let reps = (2_000_000_000 / bytes.max(1)).max(1);
    let t = Instant::now();
    let mut acc = [f64x4::ZERO; C];
    for _ in 0..reps {
        for c in std::hint::black_box(&v).chunks_exact(C) {
            for (a, x) in acc.iter_mut().zip(c) {
                *a += *x;
            }
        }
    }
    std::hint::black_box(acc);
    (reps * (v.len() / C) * C * 32) as f64 / t.elapsed().as_secs_f64() * 1e-9
}

fn read_gbps(bytes: usize) -> f64 {
    (0..3)
        .flat_map(|_| [read_gbps_with::<4>(bytes), read_gbps_with::<8>(bytes)])
        .fold(0.0, f64::max)
}

fn row(name: &str, value: String, ratio: String) {
    println!("{name:<58} {value:>16} {ratio:>22}");
}

fn main() {
    // Packaged anew from this tree every run (seconds when the FMU crates are built), so
    // that the rows never time FMUs left over from an older model.
    let fmu_dir = rijke::package::target_dir().join("bench-perf");
    let packaged = rijke::package::package_all(&fmu_dir).expect("packaging the FMUs");
    let (plant_fmu, ctrl_fmu) = (packaged.fmi2[0].clone(), packaged.fmi2[1].clone());
    println!("{:<58} {:>16} {:>22}", "quantity", "measured", "ratio");

    // 1. FMU instantiate + initialize, and the plant's doStep.
    let open = |p: &Path| Fmu::open(p).unwrap();
    let (pf, cf) = (open(&plant_fmu), open(&ctrl_fmu));
    // A silent instance in initialization mode.
    let entered = |f: &std::sync::Arc<Fmu>| {
        let mut i = f
            .instantiate(
                "bench",
                InstanceOptions {
                    logging_on: false,
                    sink: None,
                },
            )
            .unwrap();
        i.setup_experiment(None, 0.0, None).unwrap();
        i.enter_initialization_mode().unwrap();
        i
    };
    let init = |f: &std::sync::Arc<Fmu>| {
        let t = Instant::now();
        let mut i = entered(f);
        i.exit_initialization_mode().unwrap();
        (i, t.elapsed().as_secs_f64())
    };
    let (plant, t_plant) = init(&pf);
    let (mut ctrl, t_ctrl) = init(&cf);
    row(
        "AnnularRijke instantiate + initialize",
        format!("{:.1} ms", t_plant * 1e3),
        String::new(),
    );
    row(
        "ModalLQG instantiate + initialize",
        format!("{:.1} ms", t_ctrl * 1e3),
        String::new(),
    );
    let n = 8192;
    // 0 to 1 s from fresh instances (linear: the grids saturate from about 2 s on), and the
    // library plant per instruction set over the same 0 to 1 s, all interleaved run by run:
    // timed first in a stretch of its own, the doStep read 0.16-0.30 us above the library
    // step in 6 of 7 `cargo bench` runs and 0.03-0.07 us in 6 runs of this binary started
    // directly (the cause was not found), enough to move the doStep's ratio to its limit by
    // half.
    let isa = Isa::selected();
    let levels = Isa::available();
    let fresh: Vec<Plant> = levels
        .iter()
        .map(|&i| Plant::with_isa(PlantConfig::default(), i).unwrap())
        .collect();
    let mut runs = Vec::new();
    let mut per_level = vec![Vec::new(); levels.len()];
    let mut first = Some(plant);
    for _ in 0..RUNS {
        let mut inst = first.take().unwrap_or_else(|| init(&pf).0);
        let t = Instant::now();
        for k in 0..n {
            inst.do_step(k as f64 * STEP, STEP).unwrap();
        }
        runs.push(t.elapsed());
        for (p0, d) in fresh.iter().zip(per_level.iter_mut()) {
            let mut p = p0.clone();
            let t = Instant::now();
            for _ in 0..n {
                p.step(&[0.0; 6], STEP).unwrap();
            }
            d.push(t.elapsed());
        }
    }
    let us_step = median_us(runs, n);
    row(
        "AnnularRijke doStep, h = 1/8192 s (0-1 s: linear, v = 0)",
        format!("{us_step:.2} us"),
        format!("median of {RUNS}"),
    );
    let t = Instant::now();
    for k in 0..n {
        ctrl.do_step(k as f64 * STEP, STEP).unwrap();
    }
    let us_ctrl = t.elapsed().as_secs_f64() / n as f64 * 1e6;
    row(
        "ModalLQG doStep, h = 1/8192 s (all three active)",
        format!("{us_ctrl:.2} us"),
        String::new(),
    );
    let us_levels: Vec<f64> = per_level.into_iter().map(|d| median_us(d, n)).collect();
    let at = levels.iter().position(|&i| i == isa).unwrap();
    let us_lib = us_levels[at];
    let lib = &fresh[at];
    row(
        "  library Plant::step, same run (no FMI layer)",
        format!("{us_lib:.2} us"),
        format!("layer overhead {:.2} us", us_step - us_lib),
    );
    // The limit of the formulation on this machine: its operation count at the SIMD
    // multiply-add peak, or the bytes it must read at the cache bandwidth (over a working set
    // of that size), whichever is slower, for the kernels' instruction set. Per regime: the
    // doStep above is linear with the voltages zero (the groups then skip the voltage and
    // excess coefficients), the saturated step below has every input active.
    let flops = lib.flops_per_step(false, false).unwrap_or(0);
    let bytes = lib.bytes_per_step(false, false).unwrap_or(0);
    let (flops_sat, bytes_sat) = (
        lib.flops_per_step(true, true).unwrap_or(0),
        lib.bytes_per_step(true, true).unwrap_or(0),
    );
    let limit = |f: usize, b: usize, peak: f64, bw: f64| {
        (f as f64 / (peak * 1e3)).max(b as f64 / (bw * 1e3))
    };
    // Each level's own plant: its packing (lanes) sets the bytes it reads and the padding
    // lanes it computes.
    let machine: Vec<(f64, f64)> = levels
        .iter()
        .zip(&fresh)
        .map(|(&i, p)| {
            let peak = throughput::mul_add_gflops(i, 3).unwrap();
            let b = p.bytes_per_step(false, false).unwrap_or(0);
            let bw = throughput::read_gbps(i, b, 3).unwrap();
            (peak, bw)
        })
        .collect();
    let (peak, bw) = machine[at];
    let limit_us = limit(flops, bytes, peak, bw);
    row(
        "  minimum flops per step of the formulation (linear, v = 0)",
        format!("{flops}"),
        format!("{:.2} GFLOP/s achieved", flops as f64 / (us_step * 1e3)),
    );
    row(
        "  bytes read per step (coefficients, states, transforms)",
        format!("{:.1} kB", bytes as f64 / 1e3),
        format!("{:.1} GB/s achieved", bytes as f64 / (us_step * 1e3)),
    );
    row(
        &format!(
            "  machine: SIMD mul+add peak / read bandwidth (same size), {}",
            isa.name()
        ),
        format!("{peak:.1} GFLOP/s"),
        format!("{bw:.0} GB/s"),
    );
    row(
        "  limit per step = max(flops / peak, bytes / bandwidth)",
        format!("{limit_us:.2} us"),
        format!("doStep at {:.1}x the limit", us_step / limit_us),
    );
    // The limit with the writes too: the step's traffic (its reads, and the new state
    // written into the other buffer) timed without its arithmetic, its passes alternating
    // in direction as the step's do.
    let written = lib.state_bytes_per_step().unwrap_or(0);
    let traffic_us = throughput::traffic_seconds(isa, bytes, written, 3).unwrap() * 1e6;
    let limit_rw = (flops as f64 / (peak * 1e3)).max(traffic_us);
    row(
        "  limit with the writes = max(flops / peak, its traffic timed)",
        format!("{limit_rw:.2} us"),
        format!(
            "writes {:.1} kB; doStep at {:.1}x",
            written as f64 / 1e3,
            us_step / limit_rw
        ),
    );
    row(
        "  kernels' instruction set (RIJKE_SIMD=sse2|avx2|avx512)",
        isa.name().into(),
        format!(
            "CPU runs {}",
            levels
                .iter()
                .map(|i| i.name())
                .collect::<Vec<_>>()
                .join(" ")
        ),
    );
    for (((&i, &us), &(pk, b)), p) in levels.iter().zip(&us_levels).zip(&machine).zip(&fresh) {
        let (f, by) = (
            p.flops_per_step(false, false).unwrap_or(0),
            p.bytes_per_step(false, false).unwrap_or(0),
        );
        let own = limit(f, by, pk, b);
        row(
            &format!(
                "    {}: library step; {:.1} kB at {b:.0} GB/s, peak {pk:.0} GFLOP/s",
                i.name(),
                by as f64 / 1e3
            ),
            format!("{us:.2} us"),
            format!(
                "{:.1}x own, {:.1}x selected's limit",
                us / own,
                us / limit_us
            ),
        );
    }
    // The SSE2 measure of the limit (wide::f64x4 mul + add, the definition before the
    // dispatch), for comparison with earlier tables.
    let (peak_old, bw_old) = (peak_gflops(), read_gbps(bytes));
    let limit_old = limit(flops, bytes, peak_old, bw_old);
    row(
        "    limit as measured with wide::f64x4 (SSE2, before dispatch)",
        format!("{limit_old:.2} us"),
        format!(
            "{peak_old:.1} GFLOP/s, {bw_old:.0} GB/s; doStep {:.1}x",
            us_step / limit_old
        ),
    );
    // Every input active (saturated grids, voltages): its own operations and bytes.
    let volts = [0.1, -0.2, 0.05, 0.3, -0.1, 0.2];
    let mut sat0 = lib.clone();
    for _ in 0..3 * n {
        sat0.step(&volts, STEP).unwrap();
    }
    let mut runs = Vec::new();
    let mut saturated = 0;
    for _ in 0..RUNS {
        let mut p = sat0.clone();
        let t = Instant::now();
        for _ in 0..n {
            p.step(&volts, STEP).unwrap();
        }
        runs.push(t.elapsed());
        saturated = (0..200)
            .filter(|_| {
                p.step(&volts, STEP).unwrap();
                p.u_us().iter().any(|u| u.abs() > p.config().u_sat)
            })
            .count();
    }
    let us_sat = median_us(runs, n);
    let bw_sat = throughput::read_gbps(isa, bytes_sat, 3).unwrap();
    let limit_sat = limit(flops_sat, bytes_sat, peak, bw_sat);
    row(
        "  library step, saturated 3-4 s, v != 0 (all inputs active)",
        format!("{us_sat:.2} us"),
        format!("{saturated}/200 steps saturated"),
    );
    row(
        "    its flops / bytes; its limit (bandwidth at its size)",
        format!("{flops_sat} / {:.1} kB", bytes_sat as f64 / 1e3),
        format!(
            "{limit_sat:.2} us ({bw_sat:.0} GB/s); step {:.1}x",
            us_sat / limit_sat
        ),
    );

    // 2. Memory per plant instance: what 16 more instances add once 4 are alive. Counted
    // from the first instance, the RSS also moved with the allocator's handling of the
    // construction's freed temporaries (about 20 MB at its peak): -298 to 2401 kB per
    // instance between runs of this bench.
    let mut keep: Vec<_> = (0..4).map(|_| init(&pf).0).collect();
    let before = rss_kib();
    keep.extend((0..16).map(|_| init(&pf).0));
    let per = (rss_kib() - before) / 16.0;
    drop(keep);
    row(
        "memory per initialized plant instance (RSS)",
        format!("{:.0} kB", per),
        "16 more beside 4".into(),
    );

    // 3. Closed loop through the project's master, the 15 s scenario.
    let sc = Scenario::simulation();
    let t = Instant::now();
    through_master::run(&sc, &plant_fmu, &ctrl_fmu, None).unwrap();
    let wall = t.elapsed().as_secs_f64();
    let rtf = 15.0 / wall;
    row(
        "closed loop through rijke_master (15 s)",
        format!("{wall:.2} s wall"),
        format!("{rtf:.1}x real time"),
    );

    // The same loop as users run it: a fresh `rijke cosim` process, with its defaults (every
    // output recorded to CSV) and with one recorded variable; medians of 5, interleaved.
    let out = std::env::temp_dir().join(format!("rijke-perf-{}", std::process::id()));
    std::fs::create_dir_all(&out).unwrap();
    let cosim_on = |record: Option<&str>, pin: bool| {
        let mut c = if pin {
            let mut c = Command::new("taskset");
            c.args(["-c", "0", env!("CARGO_BIN_EXE_rijke")]);
            c
        } else {
            Command::new(env!("CARGO_BIN_EXE_rijke"))
        };
        c.arg("cosim").arg(&plant_fmu).arg(&ctrl_fmu);
        c.args(["--stop", "15", "--step", "1.220703125e-4", "--out"]);
        c.arg(out.join("cosim.csv"));
        if let Some(r) = record {
            c.args(["--record", r]);
        }
        let t = Instant::now();
        let o = c.output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        t.elapsed()
    };
    let cosim = |record: Option<&str>| cosim_on(record, false);
    let (mut all, mut one) = (Vec::new(), Vec::new());
    for _ in 0..RUNS {
        all.push(cosim(None));
        one.push(cosim(Some("AnnularRijke.p_mic[3]")));
    }
    // The CSV is formatted on a second thread; pinned to one core it cannot overlap.
    let pinned = Command::new("taskset")
        .args(["-c", "0", "true"])
        .status()
        .is_ok_and(|s| s.success());
    let (mut all1, mut one1) = (Vec::new(), Vec::new());
    if pinned {
        for _ in 0..RUNS {
            all1.push(cosim_on(None, true));
            one1.push(cosim_on(Some("AnnularRijke.p_mic[3]"), true));
        }
    }
    let csv_mb = std::fs::metadata(out.join("cosim.csv")).map_or(0.0, |m| m.len() as f64 / 1e6);
    cosim(None);
    let csv_all_mb = std::fs::metadata(out.join("cosim.csv")).map_or(0.0, |m| m.len() as f64 / 1e6);
    let _ = std::fs::remove_dir_all(&out);
    let (w_all, w_one) = (median_us(all, 1) / 1e6, median_us(one, 1) / 1e6);
    row(
        "rijke cosim, 15 s, defaults: all outputs (process)",
        format!("{w_all:.2} s wall"),
        format!("{:.1}x rt; {csv_all_mb:.0} MB CSV", 15.0 / w_all),
    );
    row(
        "  --record 'AnnularRijke.p_mic[3]' (process)",
        format!("{w_one:.2} s wall"),
        format!("{:.1}x rt; {csv_mb:.1} MB CSV", 15.0 / w_one),
    );
    row(
        "  defaults / one recorded variable",
        format!("{:.2}x", w_all / w_one),
        format!("median of {RUNS}"),
    );
    if pinned {
        let (a1, o1) = (median_us(all1, 1) / 1e6, median_us(one1, 1) / 1e6);
        row(
            "  one core (taskset -c 0): defaults / one variable",
            format!("{a1:.2} / {o1:.2} s"),
            format!("{:.1}x / {:.1}x rt; {:.2}x", 15.0 / a1, 15.0 / o1, a1 / o1),
        );
    }

    // Accuracy of the fast path: the same closed loop in process with the exact reference
    // propagation (0 to 5 s: growth into saturation, cos 6 control from 4 s).
    let mut short = Scenario::simulation();
    short.stop = 5.0;
    let nominal = design(&RigParams::hot()).unwrap();
    let t = Instant::now();
    let fast_tr = run_in_process(&short, &nominal).unwrap();
    let t_fast = t.elapsed().as_secs_f64();
    short.plant.propagation = Propagation::Reference;
    let t = Instant::now();
    let ref_tr = run_in_process(&short, &nominal).unwrap();
    let t_ref = t.elapsed().as_secs_f64();
    let scale = ref_tr.p3.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let worst = fast_tr
        .p3
        .iter()
        .zip(&ref_tr.p3)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0f64, f64::max);
    row(
        "fast vs exact reference propagation, closed loop 0-5 s",
        format!("{:.1e} rel", worst / scale),
        format!("max |dp_mic3| {worst:.1e} Pa"),
    );
    row(
        "  same loop in process: reference / fast propagation",
        format!("{:.1}x / {:.0}x rt", 5.0 / t_ref, 5.0 / t_fast),
        format!("fast {:.0}x faster", t_ref / t_fast),
    );

    // 4. The same closed loop stepped by fmpy.
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/fmpy_closed_loop.py");
    let t = Instant::now();
    let ok = Command::new(python())
        .arg(script)
        .arg(fmu_dir.join("2.0"))
        .output()
        .map(|o| o.status.success());
    let fmpy_wall = t.elapsed().as_secs_f64();
    if ok.unwrap_or(false) {
        row(
            "closed loop stepped by fmpy (15 s, Python master)",
            format!("{fmpy_wall:.2} s wall"),
            format!(
                "{:.1}x rt; ours {:.1}x faster",
                15.0 / fmpy_wall,
                fmpy_wall / wall
            ),
        );
    } else {
        row(
            "closed loop stepped by fmpy",
            "unavailable".into(),
            String::new(),
        );
    }

    // 5. The linear part by scipy.signal.dlsim and a numpy loop, same discrete system.
    let p = RigParams::hot();
    let net = network::build(&p, 400.0).unwrap();
    let d = c2d_zoh(&net.ss, STEP);
    let dir = std::env::temp_dir().join(format!("rijke-perf-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (name, m) in [("a", &d.a), ("b", &d.b), ("c", &d.c)] {
        write_f64(&dir.join(name), m);
    }
    let (nx, nu, ny) = (d.a.nrows(), d.b.ncols(), d.c.nrows());
    let steps = 8192;
    let lin = format!(
        "import numpy as np, time, scipy.signal as s, sys\n\
         d = sys.argv[1]\n\
         A = np.fromfile(d + '/a').reshape({nx}, {nx}); B = np.fromfile(d + '/b').reshape({nx}, {nu}); C = np.fromfile(d + '/c').reshape({ny}, {nx})\n\
         u = np.random.default_rng(1).standard_normal(({steps}, {nu})) * 1e-3\n\
         t = time.perf_counter(); s.dlsim((A, B, C, np.zeros(({ny}, {nu})), {STEP}), u); t1 = time.perf_counter() - t\n\
         x = np.zeros({nx}); t = time.perf_counter()\n\
         for k in range({steps}):\n    y = C @ x; x = A @ x + B @ u[k]\n\
         t2 = time.perf_counter() - t\n\
         print(t1, t2)"
    );
    // Our linear step on the same horizon (the fast plant, saturation out of reach).
    let mut lin_plant = Plant::new(PlantConfig {
        u_sat: 1e6,
        a0: [0.0; 3],
        noise_rms: 1e-3,
        ..PlantConfig::default()
    })
    .unwrap();
    let t = Instant::now();
    for _ in 0..steps {
        lin_plant.step(&[1e-3; 6], STEP).unwrap();
    }
    let ours = t.elapsed().as_secs_f64();
    row(
        "linear 976-state plant, 8192 steps (rijke fast path)",
        format!("{:.1} ms", ours * 1e3),
        String::new(),
    );
    match py(&lin, &[dir.to_str().unwrap()]) {
        Some(line) => {
            let v: Vec<f64> = line
                .split_whitespace()
                .filter_map(|x| x.parse().ok())
                .collect();
            if v.len() == 2 {
                row(
                    "  scipy.signal.dlsim, same discrete system",
                    format!("{:.1} ms", v[0] * 1e3),
                    format!("ours {:.0}x faster", v[0] / ours),
                );
                row(
                    "  numpy loop x = Phi x + Gamma u",
                    format!("{:.1} ms", v[1] * 1e3),
                    format!("ours {:.0}x faster", v[1] / ours),
                );
            }
        }
        None => row(
            "  scipy / numpy baselines",
            "unavailable".into(),
            String::new(),
        ),
    }

    // 6. Eigenvalues vs numpy.
    let t = Instant::now();
    eigenvalues_by_symmetry(&p).unwrap();
    let t_blocks = t.elapsed().as_secs_f64();
    let t = Instant::now();
    eigenvalues(&net.ss.a).unwrap();
    let t_full = t.elapsed().as_secs_f64();
    write_f64(&dir.join("full"), &net.ss.a);
    let eig = format!(
        "import numpy as np, time, sys\nA = np.fromfile(sys.argv[1] + '/full').reshape({nx}, {nx})\n\
         ts = []\nfor _ in range(3):\n    t = time.perf_counter(); np.linalg.eigvals(A); ts.append(time.perf_counter() - t)\nprint(sorted(ts)[1])"
    );
    let t_np = py(&eig, &[dir.to_str().unwrap()]).and_then(|s| s.parse::<f64>().ok());
    let ratio = |t: f64| {
        t_np.map(|n| format!("{:.1}x numpy", n / t))
            .unwrap_or_default()
    };
    row(
        "976 eigenvalues via the symmetry blocks",
        format!("{:.1} ms", t_blocks * 1e3),
        ratio(t_blocks),
    );
    row(
        "976 eigenvalues of the full matrix (faer)",
        format!("{:.1} ms", t_full * 1e3),
        ratio(t_full),
    );
    if let Some(n) = t_np {
        row(
            "numpy.linalg.eigvals, same matrix",
            format!("{:.1} ms", n * 1e3),
            "1.0x".into(),
        );
    }
    std::fs::remove_dir_all(&dir).ok();

    // 7. Design pipeline, and the asymmetric rig's plant.
    let t = Instant::now();
    design(&p).unwrap();
    row(
        "design pipeline (model -> 3 discrete controllers)",
        format!("{:.0} ms", t.elapsed().as_secs_f64() * 1e3),
        String::new(),
    );
    let mut asym = RigParams::hot();
    asym.tubes[0].lt *= 1.01;
    let asym_cfg = PlantConfig {
        rig: asym,
        ..PlantConfig::default()
    };
    let time_asym = |cfg: PlantConfig, steps: usize| {
        let t = Instant::now();
        let mut ap = Plant::new(cfg).unwrap();
        let build = t.elapsed().as_secs_f64();
        let t = Instant::now();
        for _ in 0..steps {
            ap.step(&[0.0; 6], STEP).unwrap();
        }
        let us = t.elapsed().as_secs_f64() / steps as f64 * 1e6;
        (ap.propagation(), ap.component_sizes(), build, us)
    };
    let (prop, sizes, build, us_asym) = time_asym(asym_cfg.clone(), 8192);
    let largest = sizes.iter().max().copied().unwrap_or(0);
    row(
        &format!("asymmetric rig (tube 1 Lt +1 %): plant step ({prop:?}, unit {largest})"),
        format!("{us_asym:.1} us"),
        format!(
            "build {:.0} ms; {:.1}x symmetric",
            build * 1e3,
            us_asym / us_step
        ),
    );
    // A general asymmetry through the plant FMU: all 12 tubes different (heat-release gain
    // +-0.5 %, length +-0.3 %), ExitInitializationMode and doStep against the symmetric FMU.
    let general = general_asymmetry();
    let mut builds = Vec::new();
    let mut steps = Vec::new();
    for _ in 0..RUNS {
        let mut i = entered(&pf);
        for (k, t) in general.tubes.iter().enumerate() {
            let set = |i: &mut rijke_master::Instance, q: &str, v: f64| {
                i.set(&format!("{q}[{}]", k + 1), &Value::Real(v)).unwrap()
            };
            set(&mut i, "tube_heat_gain", t.heat_gain);
            set(&mut i, "tube_Lt", t.lt);
        }
        let t = Instant::now();
        i.exit_initialization_mode().unwrap();
        builds.push(t.elapsed());
        let t = Instant::now();
        for k in 0..n {
            i.do_step(k as f64 * STEP, STEP).unwrap();
        }
        steps.push(t.elapsed());
    }
    // The same rig in the library: its formulation's operation count and bytes against the
    // symmetric plant's (what bounds the doStep ratio).
    let gp = Plant::new(PlantConfig {
        rig: general,
        ..PlantConfig::default()
    })
    .unwrap();
    let (gf, gb) = (
        gp.flops_per_step(false, false).unwrap_or(0),
        gp.bytes_per_step(false, false).unwrap_or(0),
    );
    let (sf, sb) = (
        lib.flops_per_step(false, false).unwrap_or(0),
        lib.bytes_per_step(false, false).unwrap_or(0),
    );
    let build_general = median_us(builds, 1) / 1e6;
    let us_general = median_us(steps, n);
    row(
        "general asymmetry, 12 tubes differ: ExitInitializationMode",
        format!("{:.0} ms", build_general * 1e3),
        format!("median of {RUNS}"),
    );
    row(
        "  its FMU doStep (0-1 s) / symmetric FMU doStep",
        format!("{us_general:.2} us"),
        format!("{:.1}x symmetric", us_general / us_step),
    );
    row(
        &format!(
            "  its flops / bytes per step (linear, v = 0; units {:?})",
            gp.component_sizes().iter().max()
        ),
        format!("{gf} / {:.1} kB", gb as f64 / 1e3),
        format!(
            "{:.1}x / {:.1}x symmetric",
            gf as f64 / sf as f64,
            gb as f64 / sb as f64
        ),
    );
    // Its own limit, as the symmetric plant's above (the bandwidth over its working set):
    // what any kernel of this formulation needs, against the symmetric FMU doStep.
    let gbw = throughput::read_gbps(isa, gb, 3).unwrap();
    let glimit = limit(gf, gb, peak, gbw);
    row(
        "  its limit = max(flops / peak, bytes / bandwidth, same size)",
        format!("{glimit:.2} us"),
        format!(
            "{gbw:.0} GB/s; doStep {:.1}x; limit {:.1}x symm.",
            us_general / glimit,
            glimit / us_step
        ),
    );
    let (_, _, build_r, us_ref) = time_asym(
        PlantConfig {
            propagation: Propagation::Reference,
            ..asym_cfg
        },
        1024,
    );
    row(
        "  same rig, exact reference propagation (dense exponentials)",
        format!("{us_ref:.1} us"),
        format!(
            "build {:.0} ms; fast {:.0}x faster",
            build_r * 1e3,
            us_ref / us_asym
        ),
    );

    // A study's unit of work as users run it: one `rijke sample` process (10 s open loop,
    // then 3 s with the controllers), the general asymmetry as its per-tube deviations,
    // against the same sample on the symmetric rig (the difference: the asymmetric build and
    // its slower step); medians of 5, interleaved.
    let (heat_gain, lt) = general_deviations();
    let sample_spec = |asymmetric: bool| {
        let mut spec = serde_json::json!({
            "open_loop_s": 10,
            "closed_loop_s": 3,
            "plant_fmu": plant_fmu,
            "controller_fmu": ctrl_fmu,
        });
        if asymmetric {
            spec["deviations"] = serde_json::json!({"heat_gain": heat_gain, "Lt": lt});
        }
        spec.to_string()
    };
    let sample = |asymmetric: bool| {
        let mut c = Command::new(env!("CARGO_BIN_EXE_rijke"))
            .args(["sample", "-"])
            .stdin(std::process::Stdio::piped())
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        let t = Instant::now();
        c.stdin
            .take()
            .unwrap()
            .write_all(sample_spec(asymmetric).as_bytes())
            .unwrap();
        let o = c.wait_with_output().unwrap();
        let el = t.elapsed();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        el
    };
    let (mut s_asym, mut s_sym) = (Vec::new(), Vec::new());
    for _ in 0..RUNS {
        s_asym.push(sample(true));
        s_sym.push(sample(false));
    }
    let (w_asym, w_sym) = (median_us(s_asym, 1) / 1e6, median_us(s_sym, 1) / 1e6);
    row(
        "study sample: rijke sample, 10 + 3 s, 12 tubes differ",
        format!("{w_asym:.2} s wall"),
        format!("{:.1}x rt; {:.1}x symmetric", 13.0 / w_asym, w_asym / w_sym),
    );
    row(
        "  the same sample on the symmetric rig",
        format!("{w_sym:.2} s wall"),
        format!("{:.1}x rt", 13.0 / w_sym),
    );
}
