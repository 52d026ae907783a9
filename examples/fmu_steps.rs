//! A loop of the plant FMU's doSteps for profilers, the twin of `plant_steps` through a
//! packaged FMU and `rijke_master` (the perf bench's doStep row: linear, so the FMU state of
//! t = 0 is set again every 8191 steps, and only the doSteps are timed):
//! `rijke package --out-dir P`, then
//! `cargo run --release --example fmu_steps -- P/2.0/AnnularRijke.fmu 1000000`.
//! Timed beside `plant_steps` (same steps, no FMI layer) it gives the layer's cost per step;
//! with the binary of `cargo build --profile profiling -p annular-rijke-fmu` zipped into the
//! FMU instead, `perf record` sees the layer's frames (perf cannot read the extracted
//! binary's symbols once it is deleted: map its addresses with `addr2line`).

use rijke_master::{Fmu, InstanceOptions};
use std::path::Path;

fn main() -> Result<(), String> {
    let mut args = std::env::args().skip(1);
    let path = args
        .next()
        .ok_or("usage: fmu_steps <AnnularRijke.fmu> [steps]")?;
    let steps: usize = match args.next() {
        Some(s) => s
            .parse()
            .map_err(|e| format!("steps = '{s}' is not a count: {e}"))?,
        None => 20_000,
    };
    let e = |e: rijke_master::Error| e.to_string();
    let fmu = Fmu::open(Path::new(&path)).map_err(e)?;
    let mut inst = fmu
        .instantiate(
            "steps",
            InstanceOptions {
                logging_on: false,
                sink: None,
            },
        )
        .map_err(e)?;
    let h = 1.0 / 8192.0;
    inst.setup_experiment(None, 0.0, None).map_err(e)?;
    inst.enter_initialization_mode().map_err(e)?;
    inst.exit_initialization_mode().map_err(e)?;
    let start = inst.get_state().map_err(e)?;
    // Stretches of up to 8191 steps from t = 0, only the doSteps timed.
    let (mut done, mut spent) = (0, std::time::Duration::ZERO);
    while done < steps {
        inst.set_state(&start).map_err(e)?;
        let n = (steps - done).min(8191);
        let t = std::time::Instant::now();
        for i in 0..n {
            inst.do_step(i as f64 * h, h).map_err(e)?;
        }
        spent += t.elapsed();
        done += n;
    }
    println!(
        "{steps} doSteps, {:.3} us per step",
        spent.as_secs_f64() * 1e6 / steps as f64
    );
    Ok(())
}
