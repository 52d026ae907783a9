//! Packaging of the two FMUs in both FMI versions: builds the cdylibs (one binary per model
//! serves FMI 2.0 and 3.0), writes each `.fmu` with its description, binary, resources
//! and `documentation/index.html`.
//!
//! The binaries are built with cargo's `release` profile, the profile `cargo run --release`
//! already built the dependency tree with, so packaging after a first run only compiles
//! and links the two small cdylib crates.

use rijke_fmi_export::package::{documentation_html, write_fmu, FmiVersion};
use rijke_fmi_export::CoSimModel;
use rijke_fmu_models::{controller, plant};
use std::path::{Path, PathBuf};
use std::process::Command;

/// The cargo packages of the two FMU binaries.
pub const FMU_PACKAGES: [&str; 2] = ["annular-rijke-fmu", "modal-lqg-fmu"];

/// Both FMI versions, in the order `package_all` writes them.
pub const VERSIONS: [FmiVersion; 2] = [FmiVersion::V2, FmiVersion::V3];

/// The FMUs written by [`package_all`].
#[derive(Debug, Clone, PartialEq)]
pub struct Packaged {
    /// `<out>/2.0/AnnularRijke.fmu`, `<out>/2.0/ModalLQG.fmu`.
    pub fmi2: [PathBuf; 2],
    /// `<out>/3.0/AnnularRijke.fmu`, `<out>/3.0/ModalLQG.fmu`.
    pub fmi3: [PathBuf; 2],
}

impl Packaged {
    /// The plant and controller FMUs of `version`.
    pub fn pair(&self, version: FmiVersion) -> &[PathBuf; 2] {
        match version {
            FmiVersion::V2 => &self.fmi2,
            FmiVersion::V3 => &self.fmi3,
        }
    }

    /// All four files.
    pub fn all(&self) -> impl Iterator<Item = &PathBuf> {
        self.fmi2.iter().chain(&self.fmi3)
    }
}

/// The folder of one version's FMUs: `<out>/2.0`, `<out>/3.0`.
pub fn version_dir(out_dir: &Path, version: FmiVersion) -> PathBuf {
    out_dir.join(version.as_str())
}

/// Builds the FMU cdylibs (`cargo build --release`) and returns the directory holding them.
pub fn build_binaries() -> Result<PathBuf, String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let manifest = concat!(env!("CARGO_MANIFEST_DIR"), "/Cargo.toml");
    let mut cmd = Command::new(cargo);
    cmd.args(["build", "--release", "--manifest-path", manifest]);
    for p in FMU_PACKAGES {
        cmd.args(["-p", p]);
    }
    let status = cmd
        .status()
        .map_err(|e| format!("cannot run cargo to build the FMU binaries: {e}"))?;
    if !status.success() {
        return Err(format!("cargo build of {FMU_PACKAGES:?} failed ({status})"));
    }
    Ok(binary_dir())
}

/// Where cargo puts the release cdylibs.
pub fn binary_dir() -> PathBuf {
    target_dir().join("release")
}

/// The workspace target directory (honours `CARGO_TARGET_DIR`).
pub fn target_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("target"))
}

/// Writes `<out_dir>/<id>.fmu` of model `M` in `version` from the library in `bin_dir`.
pub fn write<M: CoSimModel>(
    version: FmiVersion,
    out_dir: &Path,
    bin_dir: &Path,
    resources: &[(String, Vec<u8>)],
    documentation: &str,
) -> Result<PathBuf, String> {
    let id = M::INFO.model_identifier;
    let so = bin_dir.join(format!("lib{id}.so"));
    if !so.exists() {
        return Err(format!(
            "{} not found: build the FMU binaries first",
            so.display()
        ));
    }
    std::fs::create_dir_all(out_dir)
        .map_err(|e| format!("cannot create {}: {e}", out_dir.display()))?;
    let out = out_dir.join(format!("{id}.fmu"));
    let xml = rijke_fmi_export::package::model_description_xml::<M>(version);
    write_fmu(version, &out, id, &xml, &so, resources, documentation)
        .map_err(|e| format!("cannot write {}: {e}", out.display()))?;
    Ok(out)
}

/// Builds the binaries and writes both FMUs in both versions under `out_dir/2.0` and
/// `out_dir/3.0`; the controller carries the nominal design as `resources/design.json`.
pub fn package_all(out_dir: &Path) -> Result<Packaged, String> {
    package_with_design(out_dir, None)
}

/// As [`package_all`], the controller carrying the design file `design` (as `rijke design`
/// writes it) instead of the nominal one; the file is checked as the FMU will load it.
pub fn package_with_design(out_dir: &Path, design: Option<&Path>) -> Result<Packaged, String> {
    let json = match design {
        Some(path) => {
            controller::load_design(path)?;
            std::fs::read(path)
                .map_err(|e| format!("cannot read --design {}: {e}", path.display()))?
        }
        None => {
            let d = rijke_model::control::design::design(&rijke_model::rig::RigParams::hot())?;
            serde_json::to_vec_pretty(&d).map_err(|e| e.to_string())?
        }
    };
    let bin = build_binaries()?;
    let plant_doc = documentation_html::<plant::AnnularRijke>("AnnularRijke", plant::DOCUMENTATION);
    let ctl_doc = documentation_html::<controller::ModalLqg>("ModalLQG", controller::DOCUMENTATION);
    let resources = [(controller::DESIGN_FILE.to_string(), json)];
    let mut pairs = Vec::new();
    for v in VERSIONS {
        let dir = version_dir(out_dir, v);
        let p = write::<plant::AnnularRijke>(v, &dir, &bin, &[], &plant_doc)?;
        let c = write::<controller::ModalLqg>(v, &dir, &bin, &resources, &ctl_doc)?;
        pairs.push([p, c]);
    }
    let fmi3 = pairs.pop().expect("two versions");
    let fmi2 = pairs.pop().expect("two versions");
    Ok(Packaged { fmi2, fmi3 })
}
