//! The two FMU models, free of FMI plumbing (that lives in `rijke-fmi2`); each crate under
//! `fmus/` exports one of them with a single macro line.

pub mod package;
pub mod plant;

use std::path::{Path, PathBuf};

/// Builds and writes every FMU into `out_dir`.
pub fn package_all(out_dir: &Path) -> Result<Vec<PathBuf>, String> {
    let bin = package::build_binaries(&["annular-rijke-fmu"])?;
    let plant_doc =
        package::documentation_html::<plant::AnnularRijke>("AnnularRijke", plant::DOCUMENTATION);
    let plant = package::write::<plant::AnnularRijke>(out_dir, &bin, &[], &plant_doc)?;
    Ok(vec![plant])
}
