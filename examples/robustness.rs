//! Robustness of the modal LQG controllers to rig-parameter errors.
//!
//! The three sampled controllers (cos 5, sin 5, cos 6) are designed once at the nominal
//! parameters and held fixed, together with the nominal measurement scale (the run-time
//! uses the design's). One parameter at a time is then moved up or down:
//!
//! * `ct`    heat-release time constant of every tube (`tube.ct`, nominal 0.29 ms),
//! * `alpha` annulus modal damping factor (`annulus.alpha`, nominal 0.02),
//! * `Lt`    length of every tube (`tube.lt`, nominal 0.290 m; `Lt > xg = 0.09 m`),
//!
//! the complete 976-state plant is rebuilt, sampled (ZOH, 8192 Hz) and closed with the
//! nominal controllers, and the stability limit in each direction is located by a coarse
//! scan (the first unstable grid point) followed by bisection. Stability of the sampled
//! loop: every eigenvalue except the 12 structural zeros (`|z - 1| < 1e-6`) has `|z| < 1`,
//! i.e. `max ln|z| / h < 0`.
//!
//! At each limit the first unstable closed-loop eigenvalue is reported with its azimuthal
//! pattern (projection of its eigenvector's microphone pressures onto the 12 tube
//! patterns), and the open-loop plant at the same parameter value is classified through
//! its symmetry-labelled eigenvalues: the same unstable set as nominal (cos/sin 5, cos 6)
//! or more / fewer unstable modes.
//!
//! `cargo run --release --example robustness`

use faer::prelude::Solve;
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;
use rijke_model::control::closed_loop::{self, summarise, Scales, DISCRETE_ZERO_TOL};
use rijke_model::control::design::{design, Design};
use rijke_model::lti::c2d::DiscreteSs;
use rijke_model::lti::eig::eigenvalues;
use rijke_model::rig::analysis::eigen_rows;
use rijke_model::rig::modal::{mic_basis, tube_patterns, Azimuthal, CONTROLLED};
use rijke_model::rig::symmetry::{eigenvalues_by_symmetry, Origin};
use rijke_model::rig::{network, RigParams};
use std::f64::consts::PI;
use std::io::{Read, Write};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Bisection stops when the bracket on the relative change is narrower than this.
const TOL: f64 = 0.005;

#[derive(Clone, Copy, Debug)]
enum Param {
    Ct,
    Alpha,
    Lt,
}

impl Param {
    fn name(self) -> &'static str {
        match self {
            Param::Ct => "ct",
            Param::Alpha => "alpha",
            Param::Lt => "Lt",
        }
    }
    fn unit(self) -> &'static str {
        match self {
            Param::Ct => "ms",
            Param::Alpha => "",
            Param::Lt => "m",
        }
    }
    /// Display factor (ct in ms).
    fn display(self, v: f64) -> f64 {
        match self {
            Param::Ct => v * 1e3,
            _ => v,
        }
    }
    fn nominal(self, p: &RigParams) -> f64 {
        match self {
            Param::Ct => p.tubes[0].ct,
            Param::Alpha => p.annulus.alpha,
            Param::Lt => p.tubes[0].lt,
        }
    }
    fn set(self, p: &mut RigParams, v: f64) {
        match self {
            Param::Ct => p.for_each_tube(|t| t.ct = v),
            Param::Alpha => p.annulus.alpha = v,
            Param::Lt => p.for_each_tube(|t| t.lt = v),
        }
    }
    /// Coarse scan of relative changes, upwards and downwards (each ends at the search
    /// range's limit).
    fn grid(self) -> (Vec<f64>, Vec<f64>) {
        match self {
            // Lt > xg = 0.09 m: at most -60 % (0.116 m, 26 mm from grid to annulus).
            Param::Lt => (
                vec![0.02, 0.05, 0.1, 0.2, 0.5, 1.0],
                vec![-0.02, -0.05, -0.1, -0.2, -0.4, -0.6],
            ),
            _ => (
                vec![0.05, 0.1, 0.2, 0.5, 1.0, 2.0],
                vec![-0.05, -0.1, -0.2, -0.5, -0.9],
            ),
        }
    }
}

/// The nominal design and everything the loop needs from it.
struct Ctx {
    d: Design,
    h: f64,
    scales: Scales,
    evaluations: usize,
}

/// The sampled closed loop at parameters `p`: its matrix and the sampled plant.
fn loop_matrix(ctx: &Ctx, p: &RigParams) -> Result<(DMatrix<f64>, DiscreteSs), String> {
    let net = network::build(p, ctx.d.actuation_scale)?;
    let pd = closed_loop::sampled_plant(&net, ctx.h)?;
    let c: Vec<_> = ctx
        .d
        .modes
        .iter()
        .map(|m| (m.pattern, &m.controller, true))
        .collect();
    let a = closed_loop::discrete(&pd, &c, ctx.scales);
    Ok((a, pd))
}

/// The two growth rates (1/s) of one sampled closed loop, structural zeros excluded.
#[derive(Clone, Copy, Debug)]
struct Growth {
    /// Largest `ln|z| / h` over the whole spectrum: the complete loop's stability.
    all: f64,
    /// The same without the eigenvalues the controllers cannot move: those of the
    /// uncontrolled tube patterns and the inert annulus modes. The speakers drive only the
    /// annulus modes `m = 0, 1, 5, 6, 7, 11, 12` and each controller reads only its own
    /// tube pattern, so these blocks keep their open-loop eigenvalues `exp(h s)` exactly;
    /// what is left are the closed-loop cos/sin 5 and cos 6 blocks (and unused speaker
    /// poles): a positive value means the controllers themselves fail.
    controlled: f64,
    /// How many closed-loop eigenvalues matched an open-loop uncontrolled one, of how many.
    matched: usize,
    expected: usize,
}

/// `exp(h s)` of the open-loop eigenvalues the controllers cannot move.
fn uncontrolled_open_loop(p: &RigParams, h: f64) -> Result<Vec<Complex64>, String> {
    Ok(eigenvalues_by_symmetry(p)?
        .into_iter()
        .filter(|e| match e.origin {
            Origin::Acoustic(az) => !CONTROLLED.contains(&az),
            Origin::Inert(_) => true,
            Origin::Speaker => false,
        })
        .filter(|e| !e.structural_zero)
        .map(|e| (e.value * h).exp())
        .collect())
}

/// Both growth rates of the sampled closed loop at `p`.
fn evaluate(ctx: &mut Ctx, p: &RigParams) -> Result<Growth, String> {
    ctx.evaluations += 1;
    let (a, _) = loop_matrix(ctx, p)?;
    let ev = spectrum(&a)?;
    let s = summarise(&ev, Some(ctx.h));
    if s.structural_zeros != 12 {
        return Err(format!(
            "{} structural zeros, expected 12",
            s.structural_zeros
        ));
    }
    let fixed = uncontrolled_open_loop(p, ctx.h)?;
    let ev: Vec<Complex64> = ev
        .into_iter()
        .filter(|z| (z - 1.0).norm() >= DISCRETE_ZERO_TOL)
        .collect();
    let free = remove_fixed(&ev, &fixed);
    let controlled = free
        .iter()
        .map(|z| z.norm().ln() / ctx.h)
        .fold(f64::NEG_INFINITY, f64::max);
    Ok(Growth {
        all: s.max_growth_rate,
        controlled,
        matched: ev.len() - free.len(),
        expected: fixed.len(),
    })
}

/// `ev` without the eigenvalues matched one to one (nearest first, within `MATCH_TOL`)
/// to those of `fixed`.
fn remove_fixed(ev: &[Complex64], fixed: &[Complex64]) -> Vec<Complex64> {
    let mut used = vec![false; ev.len()];
    for w in fixed {
        let best = (0..ev.len())
            .filter(|&i| !used[i])
            .map(|i| (i, (ev[i] - w).norm()))
            .min_by(|a, b| a.1.partial_cmp(&b.1).unwrap());
        if let Some((i, d)) = best {
            if d < MATCH_TOL {
                used[i] = true;
            }
        }
    }
    (0..ev.len()).filter(|&i| !used[i]).map(|i| ev[i]).collect()
}

/// A closed-loop `z` equal to an open-loop `exp(h s)` to this (absolute) tolerance is the
/// same eigenvalue.
const MATCH_TOL: f64 = 1e-6;

/// An eigenvalue computation that has not returned after this long is taken to be stuck.
const EIG_TIMEOUT: Duration = Duration::from_secs(15);

/// The `variant`-th exact similarity of `a` tried by the eigenvalue worker: `a`, `a^T`,
/// `D a D^-1` with `D` a diagonal of powers of two, and its transpose.
fn similar(a: &DMatrix<f64>, variant: u64) -> DMatrix<f64> {
    let d = |i: usize| 2f64.powi((i * 7 % 5) as i32 - 2);
    let b = if variant >= 2 {
        DMatrix::from_fn(a.nrows(), a.ncols(), |i, j| a[(i, j)] * d(i) / d(j))
    } else {
        a.clone()
    };
    if variant % 2 == 1 {
        b.transpose()
    } else {
        b
    }
}

/// The worker: reads `n`, the variant and the column-major `n x n` matrix from stdin,
/// writes the eigenvalues `(re, im)` to stdout.
fn eig_worker() -> Result<(), String> {
    let mut buf = Vec::new();
    std::io::stdin()
        .read_to_end(&mut buf)
        .map_err(|e| e.to_string())?;
    let word = |k: usize| u64::from_le_bytes(buf[8 * k..8 * k + 8].try_into().unwrap());
    let (n, variant) = (word(0) as usize, word(1));
    let a = DMatrix::from_fn(n, n, |i, j| f64::from_bits(word(2 + i + n * j)));
    let ev = eigenvalues(&similar(&a, variant))?;
    let mut out = Vec::with_capacity(16 * n);
    for z in ev {
        out.extend_from_slice(&z.re.to_le_bytes());
        out.extend_from_slice(&z.im.to_le_bytes());
    }
    std::io::stdout().write_all(&out).map_err(|e| e.to_string())
}

/// All eigenvalues of `a`. faer's multishift QR can cycle for ever in its aggressive
/// early deflation (reordering of nearly equal 2x2 blocks, which the symmetric rig has in
/// pairs); so each attempt runs in a child process (this example with `--eig-worker`),
/// which is killed after `EIG_TIMEOUT`, and the next exact similarity is tried.
fn spectrum(a: &DMatrix<f64>) -> Result<Vec<Complex64>, String> {
    let n = a.nrows();
    let exe = std::env::current_exe().map_err(|e| e.to_string())?;
    for variant in 0..4u64 {
        let mut input = Vec::with_capacity(8 * (2 + n * n));
        input.extend_from_slice(&(n as u64).to_le_bytes());
        input.extend_from_slice(&variant.to_le_bytes());
        for x in a.iter() {
            input.extend_from_slice(&x.to_le_bytes());
        }
        let mut child = Command::new(&exe)
            .arg("--eig-worker")
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .spawn()
            .map_err(|e| e.to_string())?;
        let mut stdin = child.stdin.take().unwrap();
        let writer = std::thread::spawn(move || stdin.write_all(&input));
        let mut stdout = child.stdout.take().unwrap();
        let reader = std::thread::spawn(move || {
            let mut out = Vec::new();
            stdout.read_to_end(&mut out).map(|_| out)
        });
        let t = Instant::now();
        let status = loop {
            if let Some(st) = child.try_wait().map_err(|e| e.to_string())? {
                break Some(st);
            }
            if t.elapsed() > EIG_TIMEOUT {
                child.kill().map_err(|e| e.to_string())?;
                child.wait().map_err(|e| e.to_string())?;
                break None;
            }
            std::thread::sleep(Duration::from_millis(20));
        };
        let _ = writer.join();
        let out = reader.join().map_err(|_| "reader panicked")?;
        match status {
            Some(st) if st.success() => {
                let out = out.map_err(|e| e.to_string())?;
                let f = |k: usize| f64::from_le_bytes(out[8 * k..8 * k + 8].try_into().unwrap());
                return Ok((0..n)
                    .map(|i| Complex64::new(f(2 * i), f(2 * i + 1)))
                    .collect());
            }
            Some(st) => return Err(format!("eigenvalue worker failed: {st}")),
            None => eprintln!(
                "    (eigenvalue iteration stuck, variant {variant}; retrying with variant {})",
                variant + 1
            ),
        }
    }
    Err("eigenvalue iteration stuck for every similarity tried".into())
}

/// A right eigenvector of `a` for the (computed) eigenvalue `z`: two steps of inverse
/// iteration with a shift next to `z` (LU only, no iteration that can stall).
fn eigenvector(a: &DMatrix<f64>, z: Complex64) -> DVector<Complex64> {
    let n = a.nrows();
    let sigma = z + Complex64::new(1e-9, 1e-9) * z.norm().max(1.0);
    let m = faer::Mat::<faer::c64>::from_fn(n, n, |i, j| {
        let v = Complex64::new(a[(i, j)], 0.0);
        if i == j {
            v - sigma
        } else {
            v
        }
    });
    let lu = m.partial_piv_lu();
    let mut x = faer::Mat::<faer::c64>::from_fn(n, 1, |i, _| {
        Complex64::new(1.0 + (i % 7) as f64 * 0.1, (i % 3) as f64 * 0.1)
    });
    for _ in 0..2 {
        x = lu.solve(&x);
        let norm = (0..n).map(|i| x[(i, 0)].norm_sqr()).sum::<f64>().sqrt();
        for i in 0..n {
            x[(i, 0)] /= norm;
        }
    }
    DVector::from_fn(n, |i, _| x[(i, 0)])
}

/// Share of each azimuthal order `m` (cos and sin together) in the microphone pressures
/// `y` (12 complex values), with the dominant pattern.
fn pattern_of(y: &[Complex64]) -> (Azimuthal, f64) {
    let pats = tube_patterns();
    let w: Vec<f64> = pats
        .iter()
        .map(|&az| {
            let e = mic_basis(az);
            y.iter()
                .zip(e.iter())
                .map(|(yk, ek)| yk * *ek)
                .sum::<Complex64>()
                .norm_sqr()
        })
        .collect();
    let total: f64 = w.iter().sum();
    let (i, _) = w
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.partial_cmp(b.1).unwrap())
        .unwrap();
    let m = pats[i].m;
    let share: f64 = pats
        .iter()
        .zip(&w)
        .filter(|(az, _)| az.m == m)
        .map(|(_, wi)| wi)
        .sum::<f64>()
        / total;
    (pats[i], share)
}

/// A closed-loop eigenvalue as `s = ln z / h` with the pattern of its microphone pressures.
struct Labelled {
    s: Complex64,
    pattern: Azimuthal,
    share: f64,
}

/// The `n` least damped closed-loop eigenvalues (`Im s >= 0`, structural zeros excluded),
/// least stable first, labelled through their eigenvectors; `controlled_only` leaves out
/// the eigenvalues the controllers cannot move (see `Growth::controlled`).
fn least_damped(
    ctx: &Ctx,
    p: &RigParams,
    n: usize,
    controlled_only: bool,
) -> Result<Vec<Labelled>, String> {
    let (a, pd) = loop_matrix(ctx, p)?;
    let np = pd.order();
    let fixed = if controlled_only {
        uncontrolled_open_loop(p, ctx.h)?
    } else {
        vec![]
    };
    let ev: Vec<Complex64> = spectrum(&a)?
        .into_iter()
        .filter(|z| (z - 1.0).norm() >= DISCRETE_ZERO_TOL)
        .collect();
    let mut z: Vec<Complex64> = remove_fixed(&ev, &fixed)
        .into_iter()
        .filter(|z| z.im >= 0.0)
        .collect();
    z.sort_by(|x, y| y.norm().partial_cmp(&x.norm()).unwrap());
    z.truncate(n);
    Ok(z.into_iter()
        .map(|z| {
            let v = eigenvector(&a, z);
            let y: Vec<Complex64> = (0..pd.c.nrows())
                .map(|r| (0..np).map(|k| v[k] * pd.c[(r, k)]).sum())
                .collect();
            let (pattern, share) = pattern_of(&y);
            Labelled {
                s: z.ln() / ctx.h,
                pattern,
                share,
            }
        })
        .collect())
}

/// The open-loop unstable acoustic patterns (labels like `5c`), sorted.
fn open_loop_unstable(p: &RigParams) -> Result<Vec<String>, String> {
    let mut v: Vec<String> = eigen_rows(p)?
        .into_iter()
        .filter(|r| r.growth_rate > 0.0 && r.kind != "structural zero")
        .map(|r| match (r.m, r.trig) {
            (Some(m), Some(t)) => format!("{m}{}", &t[..1]),
            _ => format!("{}@{:.0}Hz", r.kind, r.freq_hz),
        })
        .collect();
    v.sort();
    Ok(v)
}

/// One end of the stable interval.
struct Limit {
    /// Largest stable relative change found.
    stable: f64,
    /// Smallest unstable relative change found (None: stable over the whole range).
    unstable: Option<f64>,
}

/// The closed loop at relative changes of one parameter, evaluated once per value.
struct Scan {
    param: Param,
    cache: Vec<(f64, Growth)>,
}

impl Scan {
    fn at(&mut self, ctx: &mut Ctx, r: f64) -> Result<Growth, String> {
        if let Some((_, g)) = self.cache.iter().find(|(x, _)| *x == r) {
            return Ok(*g);
        }
        let mut p = ctx.d.params.clone();
        self.param
            .set(&mut p, self.param.nominal(&ctx.d.params) * (1.0 + r));
        let g = evaluate(ctx, &p)?;
        println!(
            "  {:>5} {:+7.2} %  max growth {:+7.2} 1/s, controlled blocks {:+7.2} 1/s \
             ({}/{} fixed eigenvalues matched)",
            self.param.name(),
            100.0 * r,
            g.all,
            g.controlled,
            g.matched,
            g.expected
        );
        self.cache.push((r, g));
        Ok(g)
    }

    /// Scans `grid` (relative changes, moving away from nominal) to the first point where
    /// `rate` is not negative, then bisects between it and the last stable one.
    fn search(
        &mut self,
        ctx: &mut Ctx,
        grid: &[f64],
        rate: fn(&Growth) -> f64,
    ) -> Result<Limit, String> {
        let mut lo = 0.0;
        let mut hi = None;
        for &r in grid {
            if rate(&self.at(ctx, r)?) < 0.0 {
                lo = r;
            } else {
                hi = Some(r);
                break;
            }
        }
        let Some(mut hi) = hi else {
            return Ok(Limit {
                stable: lo,
                unstable: None,
            });
        };
        while (hi - lo).abs() > TOL {
            let mid = 0.5 * (lo + hi);
            if rate(&self.at(ctx, mid)?) < 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Ok(Limit {
            stable: lo,
            unstable: Some(hi),
        })
    }
}

/// What happens just beyond a limit: the closed-loop mode that goes unstable and the
/// open-loop unstable set there.
fn describe(
    ctx: &Ctx,
    param: Param,
    l: &Limit,
    controlled_only: bool,
    nominal_ol: &[String],
) -> Result<String, String> {
    let Some(r) = l.unstable else {
        return Ok("stable over the whole search range".into());
    };
    let mut p = ctx.d.params.clone();
    param.set(&mut p, param.nominal(&ctx.d.params) * (1.0 + r));
    let first = least_damped(ctx, &p, 1, controlled_only)?.remove(0);
    let ol = open_loop_unstable(&p)?;
    let verdict = if ol == nominal_ol {
        "same".to_string()
    } else {
        let more: Vec<_> = ol.iter().filter(|x| !nominal_ol.contains(x)).collect();
        let fewer: Vec<_> = nominal_ol.iter().filter(|x| !ol.contains(x)).collect();
        let mut s = Vec::new();
        if !more.is_empty() {
            s.push(format!("+{}", join(&more)));
        }
        if !fewer.is_empty() {
            s.push(format!("-{}", join(&fewer)));
        }
        s.join(" ")
    };
    Ok(format!(
        "at {:+.1} %: m={} ({:.0} % of mic pressure), {:.1} Hz, {:+.2} 1/s; open loop there: {} [{}]",
        100.0 * r,
        first.pattern.m,
        100.0 * first.share,
        first.s.im / (2.0 * PI),
        first.s.re,
        verdict,
        ol.join(",")
    ))
}

fn join(v: &[&String]) -> String {
    v.iter().map(|s| s.as_str()).collect::<Vec<_>>().join(",")
}

fn main() -> Result<(), String> {
    if std::env::args().nth(1).as_deref() == Some("--eig-worker") {
        return eig_worker();
    }
    let t0 = Instant::now();
    let d = design(&RigParams::hot())?;
    let h = 1.0 / d.sample_rate_hz;
    let scales = Scales::of(&d);
    let mut ctx = Ctx {
        d,
        h,
        scales,
        evaluations: 0,
    };
    println!(
        "nominal design: {:.0} Hz, measurement scale {:.4e}, actuation scale {:.4e} ({:.1} s)",
        ctx.d.sample_rate_hz,
        scales.measurement,
        scales.actuation,
        t0.elapsed().as_secs_f64()
    );

    let nominal_ol = open_loop_unstable(&ctx.d.params)?;
    println!("open-loop unstable at nominal: {}", nominal_ol.join(", "));
    println!("\nclosed loop (sampled, all three controllers) at nominal, least damped:");
    for (title, only) in [
        ("all", false),
        ("controlled blocks (cos/sin 5, cos 6)", true),
    ] {
        println!("  {title}:");
        for e in least_damped(&ctx, &ctx.d.params, 8, only)? {
            println!(
                "    s = {:+9.2} {:+10.2}i 1/s  f = {:7.2} Hz  zeta = {:.4}  m={} ({:.0} % of mic pressure)",
                e.s.re,
                e.s.im,
                e.s.im / (2.0 * PI),
                -e.s.re / e.s.norm(),
                e.pattern.m,
                100.0 * e.share
            );
        }
    }

    let mut rows = Vec::new();
    for param in [Param::Ct, Param::Alpha, Param::Lt] {
        let nominal = param.nominal(&ctx.d.params);
        let (up, down) = param.grid();
        println!("\n{} (nominal {nominal}):", param.name());
        let mut scan = Scan {
            param,
            cache: Vec::new(),
        };
        let all = |g: &Growth| g.all;
        let ctl = |g: &Growth| g.controlled;
        let hi = scan.search(&mut ctx, &up, all)?;
        let lo = scan.search(&mut ctx, &down, all)?;
        let hi_c = scan.search(&mut ctx, &up, ctl)?;
        let lo_c = scan.search(&mut ctx, &down, ctl)?;
        let modes = [
            describe(&ctx, param, &lo, false, &nominal_ol)?,
            describe(&ctx, param, &hi, false, &nominal_ol)?,
            describe(&ctx, param, &lo_c, true, &nominal_ol)?,
            describe(&ctx, param, &hi_c, true, &nominal_ol)?,
        ];
        rows.push((param, nominal, [lo, hi, lo_c, hi_c], modes));
    }

    let fmt = |param: Param, nominal: f64, l: &Limit| {
        let bound = match (l.unstable, l.stable < 0.0) {
            (Some(_), _) => "",
            (None, true) => "<=",
            (None, false) => ">=",
        };
        format!(
            "{bound}{:.4} ({:+.1} %)",
            param.display(nominal * (1.0 + l.stable)),
            100.0 * l.stable
        )
    };
    for (k, title) in [
        (0, "complete sampled loop (8192 Hz, all 976 + 36 states)"),
        (
            2,
            "controlled blocks only (cos/sin 5, cos 6; uncontrolled open-loop modes left out)",
        ),
    ] {
        println!(
            "\nstability limits, {title}; nominal controllers and scales, bisection to {:.1} % points \
             (<= / >=: stable to the end of the search range):",
            100.0 * TOL
        );
        println!(
            "{:<9} {:>7} {:>22} {:>22}",
            "param", "nominal", "lowest stable", "highest stable"
        );
        for (param, nominal, limits, _) in &rows {
            let name = if param.unit().is_empty() {
                param.name().to_string()
            } else {
                format!("{} [{}]", param.name(), param.unit())
            };
            println!(
                "{:<9} {:>7.4} {:>22} {:>22}",
                name,
                param.display(*nominal),
                fmt(*param, *nominal, &limits[k]),
                fmt(*param, *nominal, &limits[k + 1])
            );
        }
        println!("first unstable eigenvalue just beyond each limit, and the open-loop unstable set there (vs nominal {}):", nominal_ol.join(","));
        for (param, _, _, modes) in &rows {
            println!("  {:<5} low : {}", param.name(), modes[k]);
            println!("  {:<5} high: {}", param.name(), modes[k + 1]);
        }
    }
    println!(
        "\n{} sampled closed-loop evaluations, total {:.1} s",
        ctx.evaluations,
        t0.elapsed().as_secs_f64()
    );
    Ok(())
}
