//! Link the cdylib with `-z nodelete` so that the library is never unmapped when a master
//! calls `dlclose` (see fmi2-notes.md pitfall 7: Rust runtime bits such as thread-local
//! destructors must not outlive their code).
fn main() {
    println!("cargo:rustc-cdylib-link-arg=-Wl,-z,nodelete");
}
