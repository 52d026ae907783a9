//! The parts of a model description both faces build the same way from [`ModelInfo`]:
//! units, log categories, the default experiment, optional texts.

use crate::core::model::{ModelInfo, UnitDef};
use rijke_fmi_schema as schema;
use schema::XsDouble;

pub(crate) fn non_empty(s: &str) -> Option<String> {
    (!s.is_empty()).then(|| s.to_string())
}

fn unit(u: &UnitDef) -> schema::Unit {
    let b = &u.base;
    schema::Unit {
        name: u.name.to_string(),
        base: Some(schema::BaseUnit {
            kg: b.kg,
            m: b.m,
            s: b.s,
            a: b.a,
            k: b.k,
            mol: b.mol,
            cd: b.cd,
            rad: b.rad,
            factor: (b.factor != 1.0).then_some(XsDouble(b.factor)),
            offset: (b.offset != 0.0).then_some(XsDouble(b.offset)),
        }),
    }
}

pub(crate) fn unit_definitions(info: &ModelInfo) -> Option<schema::UnitDefinitions> {
    (!info.units.is_empty()).then(|| schema::UnitDefinitions {
        units: info.units.iter().map(unit).collect(),
    })
}

/// The face's layer categories, then the model's.
pub(crate) fn log_categories(info: &ModelInfo, layer: &[(&str, &str)]) -> schema::LogCategories {
    let mut cats: Vec<schema::Category> = layer
        .iter()
        .chain(info.log_categories.iter())
        .map(|(n, d)| schema::Category {
            name: n.to_string(),
            description: Some(d.to_string()),
        })
        .collect();
    cats.dedup_by(|a, b| a.name == b.name);
    schema::LogCategories { categories: cats }
}

pub(crate) fn default_experiment(info: &ModelInfo) -> Option<schema::DefaultExperiment> {
    info.default_experiment.map(|x| schema::DefaultExperiment {
        start_time: x.start_time.map(XsDouble),
        stop_time: x.stop_time.map(XsDouble),
        tolerance: x.tolerance.map(XsDouble),
        step_size: x.step_size.map(XsDouble),
    })
}

/// The schema's causality of a declaration.
pub(crate) fn causality(c: crate::Causality) -> schema::Causality {
    use crate::Causality as C;
    match c {
        C::Parameter => schema::Causality::Parameter,
        C::CalculatedParameter => schema::Causality::CalculatedParameter,
        C::Input => schema::Causality::Input,
        C::Output => schema::Causality::Output,
        C::Local => schema::Causality::Local,
    }
}

pub(crate) fn variability(v: crate::Variability) -> schema::Variability {
    use crate::Variability as V;
    match v {
        V::Constant => schema::Variability::Constant,
        V::Fixed => schema::Variability::Fixed,
        V::Tunable => schema::Variability::Tunable,
        V::Discrete => schema::Variability::Discrete,
        V::Continuous => schema::Variability::Continuous,
    }
}

pub(crate) fn initial(i: crate::Initial) -> schema::Initial {
    use crate::Initial as I;
    match i {
        I::Exact => schema::Initial::Exact,
        I::Approx => schema::Initial::Approx,
        I::Calculated => schema::Initial::Calculated,
    }
}
