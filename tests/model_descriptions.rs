//! The checked-in `modelDescription/2.0/*.xml` and `modelDescription/3.0/*.xml` equal the
//! generator's output (and so carry the GUIDs / instantiation tokens the binaries check).
//! Regenerate with `UPDATE_MODEL_DESCRIPTION=1 cargo test --test model_descriptions`.

use rijke_fmi_export::package::FmiVersion;
use rijke_fmi_export::{check_model, CoSimModel};
use rijke_fmu_models::{controller::ModalLqg, plant::AnnularRijke};

fn check<M: CoSimModel>(v: FmiVersion) {
    check_model::<M>().unwrap();
    let id = M::INFO.model_identifier;
    let path = format!(
        "{}/modelDescription/{}/{id}.xml",
        env!("CARGO_MANIFEST_DIR"),
        v.as_str()
    );
    let xml = rijke_fmi_export::package::model_description_xml::<M>(v);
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
    check::<AnnularRijke>(FmiVersion::V2);
    check::<AnnularRijke>(FmiVersion::V3);
}

#[test]
fn controller_description_is_current() {
    check::<ModalLqg>(FmiVersion::V2);
    check::<ModalLqg>(FmiVersion::V3);
}

#[test]
fn descriptions_carry_the_required_elements() {
    for xml in [
        rijke_fmi_export::fmi2::model_description_xml::<AnnularRijke>(),
        rijke_fmi_export::fmi2::model_description_xml::<ModalLqg>(),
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

#[test]
fn fmi3_descriptions_have_arrays_scalars_and_one_independent_variable() {
    use rijke_fmi_schema::fmi3::{ModelDescription, Variable};
    for (xml, arrays) in [
        (
            rijke_fmi_export::fmi3::model_description_xml::<AnnularRijke>(),
            [("v_act", 6), ("p_mic", 12)],
        ),
        (
            rijke_fmi_export::fmi3::model_description_xml::<ModalLqg>(),
            [("p_mic", 12), ("v_act", 6)],
        ),
    ] {
        let md = ModelDescription::from_xml(&xml).unwrap();
        let vars = &md.model_variables.variables;
        let time = &vars[0];
        assert_eq!(time.common().name, "time");
        assert_eq!(time.common().value_reference, 0);
        for (name, n) in arrays {
            let v = vars.iter().find(|v| v.common().name == name).unwrap();
            assert!(matches!(v, Variable::Float64(_)), "{name} is a Float64");
            assert_eq!(v.element_count(&md).unwrap(), n, "{name}");
        }
        for name in ["p_m5c", "y_m5c", "u_m6c", "t_on_m5c", "noise_seed"] {
            if let Some(v) = vars.iter().find(|v| v.common().name == name) {
                assert!(v.common().dimensions.is_empty(), "{name} is a scalar");
            }
        }
        let cs = md.co_simulation.as_ref().unwrap();
        assert_eq!(cs.can_get_and_set_fmu_state.map(|b| b.0), Some(true));
        assert_eq!(cs.can_serialize_fmu_state.map(|b| b.0), Some(true));
        assert_eq!(cs.has_event_mode.map(|b| b.0), Some(false));
        assert_eq!(
            cs.can_handle_variable_communication_step_size.map(|b| b.0),
            Some(true)
        );
        assert!(md.default_experiment.unwrap().step() == Some(1.0 / 8192.0));
        assert!(!md.model_structure.outputs.is_empty());
        assert!(md.unit_definitions.is_some());
    }
}
