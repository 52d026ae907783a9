//! FMU packaging (feature `package`): the zip layout of an FMI 2.0 or 3.0 FMU and its
//! `documentation/index.html`, generated from the same declarations as the descriptions.

use crate::core::model::CoSimModel;
use crate::core::vars::{Start, Variables};
use std::fs::File;
use std::io::{self, Write};
use std::path::Path;
use zip::write::SimpleFileOptions;
use zip::CompressionMethod;

pub use rijke_fmi_schema::FmiVersion;

/// The folder of the x86-64 Linux binary: `linux64` (FMI 2.0), `x86_64-linux` (FMI 3.0).
pub fn platform_dir(version: FmiVersion) -> &'static str {
    match version {
        FmiVersion::V2 => "linux64",
        FmiVersion::V3 => "x86_64-linux",
    }
}

/// The model description of `M` in `version`.
pub fn model_description_xml<M: CoSimModel>(version: FmiVersion) -> String {
    match version {
        FmiVersion::V2 => crate::fmi2::model_description_xml::<M>(),
        FmiVersion::V3 => crate::fmi3::model_description_xml::<M>(),
    }
}

/// Write the FMU archive `out`:
///
/// ```text
/// modelDescription.xml
/// binaries/<platform>/<model_identifier>.so
/// resources/<name>           (for each entry of `resources`; names may contain '/')
/// documentation/index.html
/// ```
pub fn write_fmu(
    version: FmiVersion,
    out: &Path,
    model_identifier: &str,
    xml: &str,
    so_path: &Path,
    resources: &[(String, Vec<u8>)],
    documentation_html: &str,
) -> io::Result<()> {
    let so = std::fs::read(so_path)?;
    for (name, _) in resources {
        if name.is_empty()
            || name.starts_with('/')
            || name.split('/').any(|p| p == ".." || p.is_empty())
        {
            return Err(io::Error::new(
                io::ErrorKind::InvalidInput,
                format!("invalid resource name '{name}'"),
            ));
        }
    }
    let file = File::create(out)?;
    let mut z = zip::ZipWriter::new(file);
    let opts = SimpleFileOptions::default()
        .compression_method(CompressionMethod::Deflated)
        .unix_permissions(0o644);
    let add = |z: &mut zip::ZipWriter<File>, name: &str, data: &[u8]| -> io::Result<()> {
        z.start_file(name, opts).map_err(io::Error::other)?;
        z.write_all(data)
    };
    add(&mut z, "modelDescription.xml", xml.as_bytes())?;
    let bin = format!("binaries/{}/", platform_dir(version));
    z.add_directory("binaries/", opts)
        .map_err(io::Error::other)?;
    z.add_directory(bin.as_str(), opts)
        .map_err(io::Error::other)?;
    // The binary is stored, not deflated: every master unpacks it at every load, and
    // inflating the plant's 4.8 MB took about 22 ms of a 150 ms start-up (it compresses
    // to 1.4 MB; the archive grows by that difference).
    z.start_file(
        format!("{bin}{model_identifier}.so"),
        opts.compression_method(CompressionMethod::Stored)
            .unix_permissions(0o755),
    )
    .map_err(io::Error::other)?;
    z.write_all(&so)?;
    z.add_directory("resources/", opts)
        .map_err(io::Error::other)?;
    for (name, data) in resources {
        add(&mut z, &format!("resources/{name}"), data)?;
    }
    z.add_directory("documentation/", opts)
        .map_err(io::Error::other)?;
    add(
        &mut z,
        "documentation/index.html",
        documentation_html.as_bytes(),
    )?;
    z.finish().map_err(io::Error::other)?;
    Ok(())
}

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

/// `documentation/index.html`: the given introduction, then a table of every variable
/// (with its FMI 3.0 type and value reference beside the FMI 2.0 ones).
pub fn documentation_html<M: CoSimModel>(title: &str, intro_html: &str) -> String {
    let mut rows = String::new();
    let mut vr2 = 0;
    for (k, d) in M::Vars::declarations().into_iter().enumerate() {
        let name = match d.array {
            Some(n) => format!("{}[1..{n}]", d.name),
            None => d.name.to_string(),
        };
        let vr2_text = if d.len() > 1 {
            format!("{vr2}..{}", vr2 + d.len() - 1)
        } else {
            vr2.to_string()
        };
        vr2 += d.len();
        let range = match (d.min, d.max) {
            (None, None) => String::new(),
            (lo, hi) => format!(
                "[{}, {}]",
                lo.map(|v| v.to_string()).unwrap_or("-inf".into()),
                hi.map(|v| v.to_string()).unwrap_or("inf".into())
            ),
        };
        let t3 = <crate::fmi3::Fmi3 as crate::core::face::Face>::type_name(d.kind);
        rows.push_str(&format!(
            "<tr><td><code>{}</code></td><td>{}</td><td>{:?} / {t3}</td><td>{vr2_text} / {}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            escape(&name),
            d.causality.xml(),
            d.kind,
            k + 1,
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
         <tr><th>name</th><th>causality</th><th>type (FMI 2.0 / 3.0)</th>\
         <th>value reference (FMI 2.0 / 3.0)</th><th>unit</th><th>start</th><th>range</th>\
         <th>description</th></tr>\n{rows}</table></body></html>\n",
        t = escape(title)
    )
}
