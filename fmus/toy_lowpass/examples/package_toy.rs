//! Package the toy FMU: `cargo run -p rijke-fmu-toy-lowpass --example package_toy -- OUT.fmu`
//! (the shared library is taken from the same target directory as this example).

use std::path::PathBuf;

fn main() -> std::io::Result<()> {
    let out = std::env::args()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("toy_lowpass.fmu"));
    let exe = std::env::current_exe()?;
    // target/<profile>/examples/package_toy -> target/<profile>/libtoy_lowpass.so
    let so = exe
        .parent()
        .and_then(|p| p.parent())
        .map(|p| p.join("libtoy_lowpass.so"))
        .expect("target directory");
    let xml = rijke_fmi_export::fmi2::model_description_xml::<toy_lowpass::LowPass>();
    let id = <toy_lowpass::LowPass as rijke_fmi_export::CoSimModel>::INFO.model_identifier;
    let doc = "<html><body><h1>toy_lowpass</h1><p>y' = (u - y)/tau, integrated exactly.</p></body></html>";
    rijke_fmi_export::package::write_fmu(
        rijke_fmi_export::package::FmiVersion::V2,
        &out,
        id,
        &xml,
        &so,
        &[("README.txt".to_string(), b"toy resource\n".to_vec())],
        doc,
    )?;
    println!("wrote {} (from {})", out.display(), so.display());
    Ok(())
}
