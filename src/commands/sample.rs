//! `rijke sample`: one sample of a Monte-Carlo study (the unit of work of
//! `python -m rijke_study`): a rig with per-tube deviations, run through our master with the
//! plant and the nominal controllers, measured; one JSON row on standard output.

use super::ExitCode;
use crate::experiment::study::{run_sample, start_values, InvalidRow, SampleError, SampleSpec};
use anyhow::{Context, Result};
use clap::Args;
use std::io::Read;
use std::path::PathBuf;

/// Exit code of a well-formed spec whose rig is not physical (the row says why); other
/// errors exit with 1.
pub const EXIT_INVALID_RIG: i32 = 3;

#[derive(Args, Clone, Debug)]
#[command(after_help = "\
The spec (JSON):
  {\"deviations\": {\"heat_gain\": [12 numbers], \"Lt\": [...], ...},
   \"open_loop_s\": 10, \"closed_loop_s\": 3,
   \"a0_pa\": [50, 50, 100], \"noise_seed\": 1, \"noise_rms\": 1e-5,
   \"plant_fmu\": \"target/fmu/2.0/AnnularRijke.fmu\",
   \"controller_fmu\": \"target/fmu/2.0/ModalLQG.fmu\",
   \"controllers\": \"nominal\"}
deviations: relative, tube k's value is nominal x (1 + d[k]), for any of
Lt, xg, xm, Rt, T_us, T_ds, ct, heat_gain (the plant FMU's tube_<Q>[k]).
Everything but open_loop_s and closed_loop_s is optional (defaults as shown).
All three controllers switch on at open_loop_s: the nominal design that
controller_fmu carries, or with \"controllers\": \"own\" a design for the sampled
rig (the paper's weights, as `rijke design --params`; 12-25 s more).
Exit status: 0 with the row, 3 when the rig is not physical (a row with status
'invalid_rig' and the reason), 1 on any other error (bad spec, missing FMU).")]
pub struct SampleArgs {
    /// The sample's spec: a JSON file, or '-' for standard input.
    #[arg(default_value = "-", value_name = "SPEC.json|-")]
    pub spec: PathBuf,
    /// Print the run's start values ('A.x=VALUE', one per line: what a plain `rijke cosim`
    /// of the same run takes as --start) instead of running it.
    #[arg(long)]
    pub starts: bool,
}

pub fn run(args: &SampleArgs) -> Result<()> {
    let (text, origin) = if args.spec.as_os_str() == "-" {
        let mut t = String::new();
        std::io::stdin()
            .read_to_string(&mut t)
            .context("cannot read the spec from standard input")?;
        (t, "standard input".to_string())
    } else {
        let t = std::fs::read_to_string(&args.spec)
            .with_context(|| format!("cannot read the spec {}", args.spec.display()))?;
        (t, args.spec.display().to_string())
    };
    let spec = SampleSpec::parse(&text).map_err(|e| anyhow::anyhow!("spec ({origin}): {e}"))?;
    let result = if args.starts {
        start_values(&spec).map(|v| {
            for s in v {
                println!("{s}");
            }
        })
    } else {
        run_sample(&spec).map(|row| println!("{}", serde_json::to_string(&row).unwrap_or_default()))
    };
    match result {
        Ok(()) => Ok(()),
        Err(SampleError::InvalidRig(why)) => {
            let row = InvalidRow {
                status: "invalid_rig",
                error: &why,
            };
            println!("{}", serde_json::to_string(&row)?);
            Err(ExitCode {
                code: EXIT_INVALID_RIG,
                message: format!("spec ({origin}): invalid rig: {why}"),
            }
            .into())
        }
        Err(SampleError::Failed(why)) => Err(anyhow::anyhow!("{why}")),
    }
}
