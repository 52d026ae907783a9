//! FMU packaging: build the cdylibs, write `modelDescription.xml`, the binary, resources and
//! an HTML documentation generated from the same variable declarations.

use rijke_fmi2::vars::{Start, Variables};
use rijke_fmi2::CoSimModel;
use std::path::{Path, PathBuf};
use std::process::Command;

/// Cargo profile the FMU binaries are built with (release, stripped).
pub const FMU_PROFILE: &str = "fmu-release";

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

fn start_text(s: &Option<Start>) -> String {
    match s {
        None => String::new(),
        Some(Start::Real(v)) => fmt_list(v.iter().map(|x| format!("{x}"))),
        Some(Start::Integer(v)) => fmt_list(v.iter().map(|x| x.to_string())),
        Some(Start::Boolean(v)) => fmt_list(v.iter().map(|x| x.to_string())),
        Some(Start::String(v)) => fmt_list(v.iter().cloned()),
    }
}

fn fmt_list(items: impl Iterator<Item = String>) -> String {
    let v: Vec<String> = items.collect();
    if v.windows(2).all(|w| w[0] == w[1]) {
        v.first().cloned().unwrap_or_default()
    } else {
        v.join(", ")
    }
}

/// `documentation/index.html`: the given introduction, then a table of every variable.
pub fn documentation_html<M: CoSimModel>(title: &str, intro_html: &str) -> String {
    let mut rows = String::new();
    for d in M::Vars::declarations() {
        let name = match d.array {
            Some(n) => format!("{}[1..{n}]", d.name),
            None => d.name.to_string(),
        };
        let range = match (d.min, d.max) {
            (None, None) => String::new(),
            (lo, hi) => format!(
                "[{}, {}]",
                lo.map(|v| v.to_string()).unwrap_or("-inf".into()),
                hi.map(|v| v.to_string()).unwrap_or("inf".into())
            ),
        };
        rows.push_str(&format!(
            "<tr><td><code>{}</code></td><td>{}</td><td>{:?}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            escape(&name),
            d.causality.xml(),
            d.kind,
            escape(d.unit.unwrap_or("")),
            escape(&start_text(&d.start)),
            escape(&range),
            escape(d.description.unwrap_or("")),
        ));
    }
    format!(
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>{t}</title>\
         <style>body{{font-family:sans-serif;max-width:60em;margin:2em auto}}\
         td,th{{border-bottom:1px solid #ccc;padding:2px 6px;text-align:left}}</style></head>\n\
         <body><h1>{t}</h1>\n{intro_html}\n<h2>Variables</h2>\n<table>\
         <tr><th>name</th><th>causality</th><th>type</th><th>unit</th><th>start</th><th>range</th><th>description</th></tr>\n\
         {rows}</table></body></html>\n",
        t = escape(title)
    )
}

/// Builds the FMU cdylibs with cargo (profile `fmu`) and returns the target directory.
pub fn build_binaries(packages: &[&str]) -> Result<PathBuf, String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let manifest = concat!(env!("CARGO_MANIFEST_DIR"), "/Cargo.toml");
    let mut cmd = Command::new(cargo);
    cmd.args([
        "build",
        "--profile",
        FMU_PROFILE,
        "--manifest-path",
        manifest,
    ]);
    for p in packages {
        cmd.args(["-p", p]);
    }
    let status = cmd
        .status()
        .map_err(|e| format!("cannot run cargo to build the FMU binaries: {e}"))?;
    if !status.success() {
        return Err(format!("cargo build of {packages:?} failed ({status})"));
    }
    Ok(target_dir().join(FMU_PROFILE))
}

/// The workspace target directory (honours `CARGO_TARGET_DIR`).
pub fn target_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("target"))
}

/// Writes `<out_dir>/<id>.fmu` for model `M` from the built library in `bin_dir`.
pub fn write<M: CoSimModel>(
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
    let xml = rijke_fmi2::model_description_xml::<M>();
    rijke_fmi2::package::write_fmu(&out, id, &xml, &so, resources, documentation)
        .map_err(|e| format!("cannot write {}: {e}", out.display()))?;
    Ok(out)
}
