//! `rijke package`: builds the FMU binaries (cargo, `release` profile, one binary per model
//! for both FMI versions) and writes `<dir>/2.0/*.fmu`, `<dir>/3.0/*.fmu` and the SSP of the
//! FMI 2.0 loop `<dir>/AnnularRijkeLoop.ssp`; with `--cross-check DIR` also the FMI
//! cross-check folder of the FMI 2.0 FMUs.

use anyhow::Result;
use clap::Args;
use std::path::PathBuf;

#[derive(Args, Clone, Debug)]
pub struct PackageArgs {
    #[arg(long, default_value = "target/fmu")]
    pub out_dir: PathBuf,
    /// Also write both FMI 2.0 FMUs in the FMI cross-check layout under DIR
    /// (fmus/2.0/cs/<platform>/rijke/<version>/<Model>/ with _in.csv, _ref.csv, _ref.opt and
    /// ReadMe.md from our master, and results/ of our master importing them).
    #[arg(long, value_name = "DIR")]
    pub cross_check: Option<PathBuf>,
    /// The controller FMU's design: a file written by `rijke design` (default: the paper's
    /// design for the nominal rig).
    #[arg(long, value_name = "FILE.json")]
    pub design: Option<PathBuf>,
}

pub fn run(args: &PackageArgs) -> Result<()> {
    let packaged = crate::package::package_with_design(&args.out_dir, args.design.as_deref())
        .map_err(anyhow::Error::msg)?;
    for f in packaged.all() {
        let size = std::fs::metadata(f).map(|m| m.len()).unwrap_or(0);
        println!("wrote {} ({:.1} kB)", f.display(), size as f64 / 1e3);
    }
    let ssp = crate::ssp::write_ssp(&args.out_dir, &packaged.fmi2).map_err(anyhow::Error::msg)?;
    println!("wrote {}", ssp.display());
    if let Some(dir) = &args.cross_check {
        let xc = crate::cross_check::write(dir, &packaged.fmi2).map_err(anyhow::Error::msg)?;
        for d in xc.fmu_dirs.iter().chain(&xc.result_dirs) {
            println!("wrote {}", d.display());
        }
    }
    Ok(())
}
