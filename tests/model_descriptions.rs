//! The checked-in `modelDescription/*.xml` equal the generator's output (and so carry the
//! GUIDs the binaries check). Regenerate with
//! `UPDATE_MODEL_DESCRIPTION=1 cargo test --test model_descriptions`.

use rijke_fmi_export::fmi2::model_description_xml;
use rijke_fmi_export::{check_model, CoSimModel};
use rijke_fmu_models::{controller::ModalLqg, plant::AnnularRijke};

fn check<M: CoSimModel>() {
    check_model::<M>().unwrap();
    let id = M::INFO.model_identifier;
    let path = format!("{}/modelDescription/{id}.xml", env!("CARGO_MANIFEST_DIR"));
    let xml = model_description_xml::<M>();
    if std::env::var_os("UPDATE_MODEL_DESCRIPTION").is_some() {
        std::fs::write(&path, &xml).unwrap();
    }
    let checked_in = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        checked_in == xml,
        "{path} is out of date: rerun with UPDATE_MODEL_DESCRIPTION=1"
    );
}

#[test]
fn plant_description_is_current() {
    check::<AnnularRijke>();
}

#[test]
fn controller_description_is_current() {
    check::<ModalLqg>();
}

#[test]
fn descriptions_carry_the_required_elements() {
    for xml in [
        model_description_xml::<AnnularRijke>(),
        model_description_xml::<ModalLqg>(),
    ] {
        for needle in [
            "fmiVersion=\"2.0\"",
            "<UnitDefinitions>",
            "<LogCategories>",
            "<DefaultExperiment",
            "stopTime=\"15.0\"",
            "<ModelStructure>",
            "<Outputs>",
            "<InitialUnknowns>",
            "canGetAndSetFMUstate=\"true\"",
            "canSerializeFMUstate=\"true\"",
            "canHandleVariableCommunicationStepSize=\"true\"",
            "variableNamingConvention=\"structured\"",
        ] {
            assert!(xml.contains(needle), "missing {needle}");
        }
    }
}
