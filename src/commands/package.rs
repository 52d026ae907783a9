//! `rijke package`: builds the FMU binaries (cargo, `release` profile, one binary per model
//! for both FMI versions) and writes `<dir>/2.0/*.fmu` and `<dir>/3.0/*.fmu`.

use anyhow::Result;
use clap::Args;
use std::path::PathBuf;

#[derive(Args, Clone, Debug)]
pub struct PackageArgs {
    #[arg(long, default_value = "target/fmu")]
    pub out_dir: PathBuf,
}

pub fn run(args: &PackageArgs) -> Result<()> {
    let packaged = crate::package::package_all(&args.out_dir).map_err(anyhow::Error::msg)?;
    for f in packaged.all() {
        let size = std::fs::metadata(f).map(|m| m.len()).unwrap_or(0);
        println!("wrote {} ({:.1} kB)", f.display(), size as f64 / 1e3);
    }
    Ok(())
}
