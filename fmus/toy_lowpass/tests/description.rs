//! The checked-in model descriptions must equal the generated ones (and so carry the GUID /
//! instantiation token that the binary checks at instantiation): `modelDescription.xml`
//! (FMI 2.0) and `modelDescription-fmi3.xml` (FMI 3.0). Regenerate with
//! `UPDATE_MODEL_DESCRIPTION=1 cargo test -p rijke-fmu-toy-lowpass --test description`.

fn check(file: &str, xml: &str, token: &str) {
    let path = format!("{}/{file}", env!("CARGO_MANIFEST_DIR"));
    if std::env::var_os("UPDATE_MODEL_DESCRIPTION").is_some() {
        std::fs::write(&path, xml).unwrap();
    }
    let checked_in = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        checked_in == xml,
        "{path} is out of date: rerun with UPDATE_MODEL_DESCRIPTION=1"
    );
    assert!(xml.contains(token));
}

#[test]
fn checked_in_model_description_is_current() {
    use toy_lowpass::LowPass;
    check(
        "modelDescription.xml",
        &rijke_fmi_export::fmi2::model_description_xml::<LowPass>(),
        &rijke_fmi_export::fmi2::guid::<LowPass>(),
    );
    check(
        "modelDescription-fmi3.xml",
        &rijke_fmi_export::fmi3::model_description_xml::<LowPass>(),
        &rijke_fmi_export::fmi3::instantiation_token::<LowPass>(),
    );
}
