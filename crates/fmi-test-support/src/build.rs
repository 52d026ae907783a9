//! Where an FMU's cdylib is, building it when needed, and loading it once per process.

use libloading::Library;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::{Mutex, OnceLock};

/// Directory of the running executable's profile (`target/<profile>`): test binaries live
/// in `target/<profile>/deps/`, examples in `target/<profile>/examples/`.
pub fn profile_dir() -> PathBuf {
    let exe = std::env::current_exe().unwrap();
    exe.parent().unwrap().parent().unwrap().to_path_buf()
}

/// `lib<name>.so` built with this test (cargo writes it to `deps/`; a plain `cargo build`
/// uplifts it to the profile directory): the newest of the two.
pub fn so_path(name: &str) -> Option<PathBuf> {
    let prof = profile_dir();
    [prof.join("deps"), prof.clone()]
        .iter()
        .map(|d| d.join(format!("lib{name}.so")))
        .filter_map(|p| Some((std::fs::metadata(&p).ok()?.modified().ok()?, p)))
        .max()
        .map(|(_, p)| p)
}

/// The `.so` of the FMU crate `package` whose tests run (pass `env!("CARGO_PKG_NAME")`).
/// Cargo does not build the `cdylib` of a cdylib-only crate for its integration tests, so
/// it is built (once per process and package, same target directory and profile) with
/// `cargo build -p <package>`.
pub fn own_so(package: &str, lib: &str) -> PathBuf {
    static BUILT: OnceLock<Mutex<HashMap<String, PathBuf>>> = OnceLock::new();
    let mut built = BUILT.get_or_init(Default::default).lock().unwrap();
    built
        .entry(package.to_string())
        .or_insert_with(|| build_other(package, lib))
        .clone()
}

/// Builds an FMU crate of the workspace into this executable's target directory (same
/// profile) and returns its `.so`.
pub fn build_other(package: &str, lib: &str) -> PathBuf {
    let prof = profile_dir();
    let release = prof.file_name().is_some_and(|n| n == "release");
    let target = prof.parent().unwrap();
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| env!("CARGO").into());
    let mut cmd = std::process::Command::new(cargo);
    cmd.args(["build", "-p", package])
        .env("CARGO_TARGET_DIR", target)
        .current_dir(env!("CARGO_MANIFEST_DIR"));
    if release {
        cmd.arg("--release");
    }
    let st = cmd.status().expect("run cargo build");
    assert!(st.success(), "cargo build -p {package} failed");
    let p = prof.join(format!("lib{lib}.so"));
    assert!(p.exists(), "{} missing", p.display());
    p
}

/// The library at `path`, loaded once per process and never unloaded (the FMUs are linked
/// `-z nodelete`, and function tables taken from it stay valid for the whole process).
pub fn library(path: &Path) -> &'static Library {
    static LIBS: OnceLock<Mutex<Vec<(PathBuf, &'static Library)>>> = OnceLock::new();
    let mut libs = LIBS.get_or_init(Default::default).lock().unwrap();
    if let Some((_, lib)) = libs.iter().find(|(p, _)| p == path) {
        return lib;
    }
    // SAFETY: loading one of the workspace's own FMU cdylibs, whose initialisers are trivial.
    let lib: &'static Library = Box::leak(Box::new(
        unsafe { Library::new(path) }.unwrap_or_else(|e| panic!("load {}: {e}", path.display())),
    ));
    libs.push((path.to_path_buf(), lib));
    lib
}

/// `file://` URI of a directory.
pub fn file_uri(dir: &Path) -> String {
    format!("file://{}", dir.display()).replace(' ', "%20")
}

/// Whether the library at `path` exports the symbol `name`.
pub fn exports_symbol(path: &Path, name: &str) -> bool {
    // SAFETY: only looks the symbol up; nothing is called through it.
    unsafe { library(path).get::<*const std::ffi::c_void>(name.as_bytes()) }.is_ok()
}
