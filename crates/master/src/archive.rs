//! Unpacking of a `.fmu` (zip) archive into a temporary directory that is removed on drop.

use super::description::FmiVersion;
use super::error::{Error, Result};
use std::fs::File;
use std::path::{Path, PathBuf};

/// An FMU unpacked into a private temporary directory (removed when this value is dropped).
#[derive(Debug)]
pub struct FmuArchive {
    source: PathBuf,
    dir: tempfile::TempDir,
}

impl FmuArchive {
    /// Unpack `path`. Fails with a message naming the file when it cannot be read, is not a
    /// zip archive, or has no `modelDescription.xml`.
    pub fn unpack(path: &Path) -> Result<FmuArchive> {
        let file = File::open(path)
            .map_err(|e| Error::io(format!("cannot open FMU {}", path.display()), e))?;
        let mut zip = zip::ZipArchive::new(file).map_err(|e| Error::Archive {
            path: path.to_path_buf(),
            message: format!("not a valid FMU (zip) archive: {e}"),
        })?;
        if zip.index_for_name("modelDescription.xml").is_none() {
            return Err(Error::Archive {
                path: path.to_path_buf(),
                message: "the archive has no modelDescription.xml at its top level".to_string(),
            });
        }
        let dir = tempfile::Builder::new()
            .prefix("rijke-fmu-")
            .tempdir()
            .map_err(|e| Error::io("cannot create a temporary directory", e))?;
        zip.extract(dir.path()).map_err(|e| Error::Archive {
            path: path.to_path_buf(),
            message: format!("cannot unpack into {}: {e}", dir.path().display()),
        })?;
        Ok(FmuArchive {
            source: path.to_path_buf(),
            dir,
        })
    }

    /// The `.fmu` file this was unpacked from.
    pub fn source(&self) -> &Path {
        &self.source
    }

    /// The temporary directory holding the unpacked files.
    pub fn dir(&self) -> &Path {
        self.dir.path()
    }

    /// `<dir>/resources` (it may not exist: FMUs without resources).
    pub fn resources_dir(&self) -> PathBuf {
        self.dir.path().join("resources")
    }

    /// The text of `modelDescription.xml`.
    pub fn model_description_xml(&self) -> Result<String> {
        let p = self.dir.path().join("modelDescription.xml");
        std::fs::read_to_string(&p).map_err(|e| Error::Archive {
            path: self.source.clone(),
            message: format!("cannot read modelDescription.xml: {e}"),
        })
    }

    /// `binaries/<platform>/<model_identifier>.<ext>` for this platform and FMI version,
    /// checked to exist.
    pub fn binary(&self, model_identifier: &str, version: FmiVersion) -> Result<PathBuf> {
        let platform = match version {
            FmiVersion::V2 => platform_dir().to_string(),
            FmiVersion::V3 => platform_tuple(),
        };
        let rel = Path::new("binaries").join(platform).join(format!(
            "{model_identifier}{}",
            std::env::consts::DLL_SUFFIX
        ));
        let p = self.dir.path().join(&rel);
        if p.is_file() {
            Ok(p)
        } else {
            Err(Error::Archive {
                path: self.source.clone(),
                message: format!("the archive has no {} for this platform", rel.display()),
            })
        }
    }
}

/// FMI 2.0 platform folder name (`linux64`, `win64`, `darwin64`, ...).
pub fn platform_dir() -> &'static str {
    let os = match std::env::consts::OS {
        "windows" => "win",
        "macos" => "darwin",
        other => other,
    };
    if cfg!(target_pointer_width = "64") {
        match os {
            "win" => "win64",
            "darwin" => "darwin64",
            "linux" => "linux64",
            _ => "unknown64",
        }
    } else {
        match os {
            "win" => "win32",
            "darwin" => "darwin32",
            "linux" => "linux32",
            _ => "unknown32",
        }
    }
}

/// FMI 3.0 platform tuple (`x86_64-linux`, `aarch64-darwin`, `x86_64-windows`, ...).
pub fn platform_tuple() -> String {
    let os = match std::env::consts::OS {
        "macos" => "darwin",
        other => other,
    };
    format!("{}-{os}", std::env::consts::ARCH)
}

/// `file://` URI of an absolute path, percent-encoding every byte that is not unreserved
/// (RFC 3986) or `/`.
pub fn file_uri(path: &Path) -> String {
    let mut s = String::from("file://");
    let text = path.to_string_lossy();
    for &b in text.as_bytes() {
        if b.is_ascii_alphanumeric() || matches!(b, b'-' | b'.' | b'_' | b'~' | b'/') {
            s.push(b as char);
        } else {
            s.push_str(&format!("%{b:02X}"));
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uri_is_percent_encoded() {
        assert_eq!(
            file_uri(Path::new("/tmp/a b/100%/ü")),
            "file:///tmp/a%20b/100%25/%C3%BC"
        );
        assert!(platform_dir().ends_with("64") || platform_dir().ends_with("32"));
    }
}
