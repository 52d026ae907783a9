//! The checked-in `modelDescription.xml` must equal the generated one (and so carry the GUID
//! that the binary checks at instantiation). Regenerate with
//! `UPDATE_MODEL_DESCRIPTION=1 cargo test -p rijke-fmu-toy-lowpass --test description`.

#[test]
fn checked_in_model_description_is_current() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/modelDescription.xml");
    let xml = rijke_fmi_export::fmi2::model_description_xml::<toy_lowpass::LowPass>();
    if std::env::var_os("UPDATE_MODEL_DESCRIPTION").is_some() {
        std::fs::write(path, &xml).unwrap();
    }
    let checked_in = std::fs::read_to_string(path).unwrap_or_default();
    assert!(
        checked_in == xml,
        "{path} is out of date: rerun with UPDATE_MODEL_DESCRIPTION=1"
    );
    assert!(xml.contains(&rijke_fmi_export::fmi2::guid::<toy_lowpass::LowPass>()));
}
