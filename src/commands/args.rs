//! Options and checks shared by several subcommands: the rig's parameters, times and step
//! sizes (one validation for `simulate` and `cosim`, the flag and the value named in every
//! message; negative numbers reach these checks, not clap's flag parser).

use anyhow::{bail, Context, Result};
use clap::Args;
use rijke_model::rig::RigParams;
use std::path::PathBuf;

/// The rig: hot (default) or cold, optionally from a JSON file.
#[derive(Args, Clone, Debug)]
pub struct ModelOpts {
    /// Heating grids off (T_ds = T_us everywhere).
    #[arg(long)]
    pub cold: bool,
    /// Rig parameters as JSON (a serialised `RigParams`; per-tube values allowed).
    #[arg(long, value_name = "FILE")]
    pub params: Option<PathBuf>,
}

impl ModelOpts {
    /// The validated rig parameters.
    pub fn params(&self) -> Result<RigParams> {
        let mut p = match &self.params {
            Some(path) => {
                let text = std::fs::read_to_string(path)
                    .with_context(|| format!("cannot read --params {}", path.display()))?;
                serde_json::from_str(&text).with_context(|| {
                    format!("--params {}: not a valid RigParams JSON", path.display())
                })?
            }
            None => RigParams::hot(),
        };
        if self.cold {
            p.set_hot(false);
        }
        p.validate()
            .map_err(|e| anyhow::anyhow!("invalid rig parameters: {e}"))?;
        Ok(p)
    }
}

/// A finite number given to `flag`.
pub fn number(flag: &str, text: &str) -> Result<f64> {
    let v: f64 = text
        .trim()
        .parse()
        .map_err(|_| anyhow::anyhow!("{flag} '{text}': not a number"))?;
    if !v.is_finite() {
        bail!("{flag} '{text}': must be finite");
    }
    Ok(v)
}

/// A time `flag` (any finite value).
pub fn time(flag: &str, text: &str) -> Result<f64> {
    number(flag, text)
}

/// A positive step or duration `flag`.
pub fn positive(flag: &str, text: &str) -> Result<f64> {
    let v = number(flag, text)?;
    if v <= 0.0 {
        bail!("{flag} '{text}': must be a positive number");
    }
    Ok(v)
}

/// A stop time `flag` after `start`.
pub fn stop_after(flag: &str, text: &str, start: f64) -> Result<f64> {
    let v = number(flag, text)?;
    if v <= start {
        bail!("{flag} '{text}': must be greater than the start time {start}");
    }
    Ok(v)
}

/// A non-negative number `flag`.
pub fn non_negative(flag: &str, text: &str) -> Result<f64> {
    let v = number(flag, text)?;
    if v < 0.0 {
        bail!("{flag} '{text}': must be >= 0");
    }
    Ok(v)
}

/// Exactly `n` finite numbers, comma separated, for `flag` (what they mean in `what`).
pub fn numbers(flag: &str, text: &str, n: usize, what: &str) -> Result<Vec<f64>> {
    let v: Vec<&str> = text.split(',').collect();
    if v.len() != n {
        bail!(
            "{flag} '{text}': needs {n} values ({what}), got {}",
            v.len()
        );
    }
    v.iter().map(|x| number(flag, x)).collect()
}
