//! Build script of the `rijke` crate: with the `master` feature, compile the tiny C shim
//! `src/master/logger.c` (the FMI 2.0 logger is a C variadic function, which stable Rust
//! cannot define). Without the feature (the FMU crates) nothing is compiled.
fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    // The `cc` build-dependency exists only with the feature (`dep:cc`), hence the cfg.
    #[cfg(feature = "master")]
    if std::env::var_os("CARGO_FEATURE_MASTER").is_some() {
        println!("cargo:rerun-if-changed=src/master/logger.c");
        cc::Build::new()
            .file("src/master/logger.c")
            .warnings(true)
            .extra_warnings(true)
            .compile("rijke_master_logger");
    }
}
