//! The model description against the face.

use super::subject::Subject;
use crate::fmi3::{kind_of, len_of};
use rijke_fmi_export::VarKind;

/// The FMI 3.0 model description (`xml`, as the binary's model generates it) agrees with
/// the face: `time` at 0, every declaration at its value reference with its type and
/// element count, and the start values are what the instance reports in Instantiated.
pub fn description_matches(s: &Subject, xml: &str) {
    use rijke_fmi_schema::fmi3::{ModelDescription, Variable};
    let md = ModelDescription::from_xml(xml).expect("valid FMI 3.0 description");
    assert_eq!(
        md.model_variables.variables.len(),
        s.layout.decls.len() + 1,
        "one variable per declaration and time"
    );
    let f = s.fmu();
    for v in &md.model_variables.variables {
        let c = v.common();
        let vr = c.value_reference;
        assert_eq!(vr, s.vr(c.name), "value reference of '{}'", c.name);
        let n = v.element_count(&md).unwrap() as usize;
        assert_eq!(n, len_of(s.layout, vr), "elements of '{}'", c.name);
        let kind = kind_of(s.layout, vr);
        let reported: Vec<String> = match v {
            Variable::Float64(_) => {
                assert_eq!(kind, Some(VarKind::Real), "'{}'", c.name);
                f.get_f64(&[vr])
                    .unwrap()
                    .iter()
                    .map(|x| format!("{x:?}"))
                    .collect()
            }
            Variable::Int32(_) => {
                assert_eq!(kind, Some(VarKind::Integer), "'{}'", c.name);
                f.get_i32(&[vr])
                    .unwrap()
                    .iter()
                    .map(|x| x.to_string())
                    .collect()
            }
            Variable::Boolean(_) => {
                assert_eq!(kind, Some(VarKind::Boolean), "'{}'", c.name);
                f.get_bool(&[vr])
                    .unwrap()
                    .iter()
                    .map(|&x| {
                        assert!(x <= 1, "'{}': boolean byte {x}", c.name);
                        (x == 1).to_string()
                    })
                    .collect()
            }
            Variable::String(_) => {
                assert_eq!(kind, Some(VarKind::String), "'{}'", c.name);
                f.get_string(&[vr]).unwrap()
            }
            other => panic!("'{}': unexpected type {:?}", c.name, other.base_type()),
        };
        for (i, r) in reported.iter().enumerate() {
            if let Some(start) = v.start_text(i) {
                assert_eq!(&start, r, "start of '{}' element {i}", c.name);
            }
        }
    }
}
