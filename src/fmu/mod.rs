//! The two FMU models, free of FMI plumbing (that lives in `rijke-fmi2`); each crate under
//! `fmus/` exports one of them with a single macro line.

pub mod controller;
pub mod package;
pub mod plant;

use std::path::{Path, PathBuf};

/// Builds and writes every FMU into `out_dir`.
pub fn package_all(out_dir: &Path) -> Result<Vec<PathBuf>, String> {
    let bin = package::build_binaries(&["annular-rijke-fmu", "modal-lqg-fmu"])?;
    let plant_doc =
        package::documentation_html::<plant::AnnularRijke>("AnnularRijke", plant::DOCUMENTATION);
    let plant = package::write::<plant::AnnularRijke>(out_dir, &bin, &[], &plant_doc)?;
    let design = rijke_model::control::design::design(&rijke_model::rig::RigParams::hot())?;
    let json = serde_json::to_vec_pretty(&design).map_err(|e| e.to_string())?;
    let ctl_doc =
        package::documentation_html::<controller::ModalLqg>("ModalLQG", controller::DOCUMENTATION);
    let ctl = package::write::<controller::ModalLqg>(
        out_dir,
        &bin,
        &[(controller::DESIGN_FILE.to_string(), json)],
        &ctl_doc,
    )?;
    Ok(vec![plant, ctl])
}
