//! FMU packaging (feature `package`): zip layout of an FMI 2.0 FMU.

use std::fs::File;
use std::io::{self, Write};
use std::path::Path;
use zip::write::SimpleFileOptions;
use zip::CompressionMethod;

/// Write the FMU archive `out`:
///
/// ```text
/// modelDescription.xml
/// binaries/linux64/<model_identifier>.so
/// resources/<name>           (for each entry of `resources`; names may contain '/')
/// documentation/index.html
/// ```
pub fn write_fmu(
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
    z.add_directory("binaries/", opts)
        .map_err(io::Error::other)?;
    z.add_directory("binaries/linux64/", opts)
        .map_err(io::Error::other)?;
    z.start_file(
        format!("binaries/linux64/{model_identifier}.so"),
        opts.unix_permissions(0o755),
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
