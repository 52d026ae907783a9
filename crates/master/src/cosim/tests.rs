use super::{connections_by_name, instance_names, Connection, CosimConfig, StartValue};
use crate::description::ModelDescription;
use std::path::Path;

fn model(id: &str, vars: &[(&str, &str)]) -> ModelDescription {
    let mut xml = format!(
        r#"<fmiModelDescription fmiVersion="2.0" modelName="{id}" guid="g"><CoSimulation modelIdentifier="{id}"/><ModelVariables>"#
    );
    for (k, (name, causality)) in vars.iter().enumerate() {
        let start = if *causality == "input" {
            r#" start="0""#
        } else {
            ""
        };
        xml += &format!(
            r#"<ScalarVariable name="{name}" valueReference="{k}" causality="{causality}"><Real{start}/></ScalarVariable>"#
        );
    }
    xml += "</ModelVariables></fmiModelDescription>";
    ModelDescription::parse(&xml).unwrap()
}

#[test]
fn parse_connections_and_start_values() {
    let c = Connection::parse("A.x->B.p_mic[3]").unwrap();
    assert_eq!(c.from.to_string(), "A.x");
    assert_eq!(c.to.name, "p_mic[3]");
    assert_eq!(c.to_string(), "A.x->B.p_mic[3]");
    for bad in ["A.x-B.y", "x->B.y", "A.x->", ".x->B.y"] {
        let e = Connection::parse(bad).unwrap_err().to_string();
        assert!(e.contains(bad) && e.contains("A.x->B.y"), "{e}");
    }
    let s = StartValue::parse("B.t_on_m6c=4").unwrap();
    assert_eq!((s.variable.as_str(), s.value.as_str()), ("B.t_on_m6c", "4"));
    assert!(StartValue::parse("B.t_on_m6c").is_err());
}

#[test]
fn by_name_matching() {
    let plant = model(
        "Plant",
        &[
            ("v_act[1]", "input"),
            ("p_mic[1]", "output"),
            ("k", "parameter"),
        ],
    );
    let ctrl = model(
        "Ctrl",
        &[
            ("p_mic[1]", "input"),
            ("v_act[1]", "output"),
            ("x", "output"),
        ],
    );
    let models = [("Plant", &plant), ("Ctrl", &ctrl)];
    let c = connections_by_name(&models, &[]).unwrap();
    let s: Vec<String> = c.iter().map(|c| c.to_string()).collect();
    assert_eq!(
        s,
        [
            "Ctrl.v_act[1]->Plant.v_act[1]",
            "Plant.p_mic[1]->Ctrl.p_mic[1]"
        ]
    );
    // An explicit connection to an input replaces the by-name one.
    let explicit = [Connection::parse("Ctrl.x->Plant.v_act[1]").unwrap()];
    let c = connections_by_name(&models, &explicit).unwrap();
    assert_eq!(c.len(), 1);
    assert_eq!(c[0].to_string(), "Plant.p_mic[1]->Ctrl.p_mic[1]");
    // Two candidate sources: an error naming both.
    let other = model("Other", &[("v_act[1]", "output")]);
    let models = [("Plant", &plant), ("Ctrl", &ctrl), ("Other", &other)];
    let e = connections_by_name(&models, &[]).unwrap_err().to_string();
    assert!(
        e.contains("Plant.v_act[1]") && e.contains("Ctrl, Other"),
        "{e}"
    );
}

#[test]
fn names_from_identifiers_or_stems() {
    let a = model("toy", &[]);
    let b = model("other", &[]);
    let n = instance_names(&[(Path::new("/x/A.fmu"), &a), (Path::new("/y/B.fmu"), &b)]);
    assert_eq!(n, ["toy", "other"]);
    let n = instance_names(&[(Path::new("/x/A.fmu"), &a), (Path::new("/y/B.v1.fmu"), &a)]);
    assert_eq!(n, ["A", "B_v1"]);
    let n = instance_names(&[(Path::new("/x/A.fmu"), &a), (Path::new("/y/A.fmu"), &a)]);
    assert_eq!(n, ["A", "A_2"]);
}

#[test]
fn step_and_stop_validation() {
    assert_eq!(
        CosimConfig::new(15.0, 1.220703125e-4).steps().unwrap(),
        122_880
    );
    assert_eq!(CosimConfig::new(1.0, 0.1).steps().unwrap(), 10);
    for (stop, step, needle) in [
        (1.0, 0.0, "step size 0"),
        (1.0, -0.1, "step size -0.1"),
        (1.0, f64::NAN, "step size NaN"),
        (-1.0, 0.1, "stop time -1"),
        (1.05, 0.1, "stop time 1.05"),
    ] {
        let e = CosimConfig::new(stop, step)
            .steps()
            .unwrap_err()
            .to_string();
        assert!(e.contains(needle), "{e}");
    }
}
