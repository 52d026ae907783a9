//! Compiles the tiny C shim `src/logger.c`: the FMI 2.0 logger is a C variadic function,
//! which stable Rust cannot define.
fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-changed=src/logger.c");
    cc::Build::new()
        .file("src/logger.c")
        .warnings(true)
        .extra_warnings(true)
        .compile("rijke_master_logger");
}
