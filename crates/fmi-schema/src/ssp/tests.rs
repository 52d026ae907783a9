use super::ssc::{Annotations, ExperimentAnnotation, Unit, Units};
use super::ssd::*;
use super::ssv::{Parameter, ParameterSet, ParameterValue};
use crate::common::{BaseUnit, XsDouble};

fn pair() -> SystemStructureDescription {
    let comp = |name: &str, connectors: Vec<Connector>| {
        Element::Component(Component {
            name: name.into(),
            source: format!("resources/{name}.fmu"),
            connectors: Some(Connectors { connectors }),
            ..Component::default()
        })
    };
    let system = System {
        name: "Loop".into(),
        parameter_bindings: Some(ParameterBindings {
            bindings: vec![ParameterBinding {
                source: Some("resources/Run.ssv".into()),
                ..ParameterBinding::default()
            }],
        }),
        elements: Some(Elements {
            elements: vec![
                comp(
                    "A",
                    vec![Connector::real("y", ConnectorKind::Output, Some("Pa"))],
                ),
                comp(
                    "B",
                    vec![Connector::real("u", ConnectorKind::Input, Some("Pa"))],
                ),
            ],
        }),
        connections: Some(Connections {
            connections: vec![Connection {
                start_element: Some("A".into()),
                start_connector: "y".into(),
                end_element: Some("B".into()),
                end_connector: "u".into(),
                ..Connection::default()
            }],
        }),
        ..System::default()
    };
    let mut ssd = SystemStructureDescription::new("Pair", system);
    ssd.units = Some(Units {
        units: vec![Unit {
            name: "Pa".into(),
            base_unit: BaseUnit {
                kg: 1,
                m: -1,
                s: -2,
                ..BaseUnit::default()
            },
        }],
    });
    ssd.default_experiment = Some(DefaultExperiment {
        start_time: Some(XsDouble(0.0)),
        stop_time: Some(XsDouble(15.0)),
        annotations: Some(Annotations::experiment(ExperimentAnnotation::new(
            None,
            None,
            Some(1.0 / 8192.0),
        ))),
    });
    ssd
}

#[test]
fn ssd_round_trips_with_prefixes_and_namespaces() {
    let ssd = pair();
    let xml = ssd.to_xml();
    for needle in [
        r#"<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" version="1.0" name="Pair">"#,
        r#"<ssd:Component name="A" source="resources/A.fmu">"#,
        r#"<ssd:Connector name="y" kind="output">"#,
        r#"<ssc:Real unit="Pa"/>"#,
        r#"<ssd:Connection startElement="A" startConnector="y" endElement="B" endConnector="u"/>"#,
        r#"<ssc:BaseUnit kg="1" m="-1" s="-2"/>"#,
        r#"<ssc:Annotation type="rijke.Experiment">"#,
        r#"<rijke:Experiment xmlns:rijke="urn:rijke:ssp:experiment" stepSize="0.0001220703125"/>"#,
    ] {
        assert!(xml.contains(needle), "{needle} not in\n{xml}");
    }
    let back = SystemStructureDescription::from_xml(&xml, "SystemStructure.ssd").unwrap();
    assert_eq!(back, ssd);
    let step = back
        .default_experiment
        .and_then(|d| d.annotations)
        .and_then(|a| a.find_experiment().and_then(|e| e.step_size));
    assert_eq!(step, Some(XsDouble(1.0 / 8192.0)));
}

#[test]
fn ssv_round_trips_every_value_type() {
    let mut set = ParameterSet::new(
        "fig13",
        vec![
            Parameter::new(
                "A.a0",
                ParameterValue::Real {
                    value: 50.0,
                    unit: Some("Pa".into()),
                },
            ),
            Parameter::new("A.seed", ParameterValue::Integer(1)),
            Parameter::new("B.on", ParameterValue::Boolean(true)),
            Parameter::new("B.tag", ParameterValue::String("x<y".into())),
        ],
    );
    set.annotations = Some(Annotations::experiment(ExperimentAnnotation::new(
        Some(-10.0),
        Some(35.0),
        None,
    )));
    let xml = set.to_xml();
    assert!(
        xml.contains(r#"<ssv:Real value="50.0" unit="Pa"/>"#),
        "{xml}"
    );
    assert!(xml.contains(r#"<ssv:Boolean value="true"/>"#), "{xml}");
    let back = ParameterSet::from_xml(&xml, "resources/fig13.ssv").unwrap();
    assert_eq!(back, set);
    assert_eq!(
        back.parameters.parameters[3].value(),
        Some(ParameterValue::String("x<y".into()))
    );
}

/// `pair()`'s SSD with `from` replaced by `to`: its check error.
fn broken(from: &str, to: &str) -> String {
    let xml = pair().to_xml();
    assert!(xml.contains(from), "{from} not in\n{xml}");
    SystemStructureDescription::from_xml(&xml.replacen(from, to, 1), "SystemStructure.ssd")
        .unwrap_err()
        .to_string()
}

#[test]
fn schema_violations_name_the_element_and_line() {
    let cases = [
        (
            "<ssd:Connection ",
            "<ssd:Conection ",
            "<ssd:Conection> is not allowed in <ssd:Connections>",
        ),
        (
            r#" endConnector="u""#,
            "",
            "<ssd:Connection> lacks the required attribute endConnector",
        ),
        (
            r#"kind="input""#,
            r#"kind="sideways""#,
            r#"<ssd:Connector> attribute kind="sideways": expected one of input, output"#,
        ),
        (
            r#"<ssc:Real unit="Pa"/>"#,
            r#"<ssc:Real unit="Pa"/><ssc:Integer/>"#,
            "<ssd:Connector> (line",
        ),
        (
            r#"startConnector="y""#,
            r#"startConector="y""#,
            "<ssd:Connection> has the unknown attribute startConector",
        ),
        (
            r#"<ssc:BaseUnit kg="1" m="-1" s="-2"/>"#,
            "",
            "<ssc:Unit> (line",
        ),
        (
            r#"stopTime="15.0""#,
            r#"stopTime="fifteen""#,
            r#"attribute stopTime="fifteen": not a number"#,
        ),
        (
            "xmlns:ssd=\"http://ssp-standard.org/SSP1/SystemStructureDescription\"",
            "xmlns:ssd=\"http://ssp-standard.org/SSP2/SystemStructureDescription\"",
            "is not in an SSP 1.0 namespace",
        ),
        ("</ssd:Elements>", "</ssd:Element>", "not well-formed XML"),
        (
            "<ssd:Connections>",
            "<ssd:Connections>stray",
            "<ssd:Connections> has text content \"stray\"",
        ),
        (
            r#"version="1.0" name="Pair""#,
            r#"version="2.0" name="Pair""#,
            "not an SSP 1.x version",
        ),
    ];
    for (from, to, needle) in cases {
        let e = broken(from, to);
        assert!(
            e.starts_with("SystemStructure.ssd:") && e.contains(needle),
            "{from} -> {to}: {e}"
        );
    }
    // The line is the offending element's.
    let xml = pair().to_xml();
    let line = xml
        .lines()
        .position(|l| l.contains("<ssd:Connection "))
        .unwrap()
        + 1;
    let e = broken("<ssd:Connection ", "<ssd:Conection ");
    assert!(
        e.starts_with(&format!("SystemStructure.ssd:{line}:")),
        "{e}"
    );
}

#[test]
fn parameter_sets_need_exactly_one_value_and_the_right_root() {
    let xml =
        ParameterSet::new("s", vec![Parameter::new("a", ParameterValue::Integer(1))]).to_xml();
    let e = ParameterSet::from_xml(&xml.replace(r#"<ssv:Integer value="1"/>"#, ""), "x.ssv")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("<ssv:Parameter> (line") && e.contains("has no value"),
        "{e}"
    );
    let e = ParameterSet::from_xml(&xml.replace(r#"value="1""#, r#"value="1.5""#), "x.ssv")
        .unwrap_err()
        .to_string();
    assert!(e.contains("not an integer"), "{e}");
    let e = SystemStructureDescription::from_xml(&xml, "SystemStructure.ssd")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains(
            "the root element is <ssv:ParameterSet>; expected <ssd:SystemStructureDescription>"
        ),
        "{e}"
    );
}

#[test]
fn unknown_annotations_and_opaque_content_are_skipped() {
    let xml = pair().to_xml().replace(
        "<ssd:Connections>",
        r#"<ssd:Connections><ssd:Connection startElement="A" startConnector="y" endElement="B" endConnector="u"><ssd:Annotations><ssc:Annotation type="x.y"><z:Any xmlns:z="urn:z">text<z:Deep/></z:Any></ssc:Annotation></ssd:Annotations></ssd:Connection>"#,
    );
    let ssd = SystemStructureDescription::from_xml(&xml, "SystemStructure.ssd").unwrap();
    assert_eq!(ssd.system.connections.unwrap().connections.len(), 2);
}
