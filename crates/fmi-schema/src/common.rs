//! Parts of the schema shared by FMI 2.0 and FMI 3.0.

use serde::{de, Deserialize, Deserializer, Serialize, Serializer};
use std::fmt;

/// An `xs:double` attribute: written in Rust's shortest round-trip form (`296.0`, `1e-5`),
/// read with `INF`, `-INF` and `NaN` accepted.
#[derive(Debug, Clone, Copy, PartialEq, PartialOrd, Default)]
pub struct XsDouble(pub f64);

impl Serialize for XsDouble {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&format!("{:?}", self.0))
    }
}

impl<'de> Deserialize<'de> for XsDouble {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let s = String::deserialize(d)?;
        parse_double(&s)
            .map(XsDouble)
            .ok_or_else(|| de::Error::custom(format!("\"{s}\" is not a number (xs:double)")))
    }
}

pub(crate) fn parse_double(s: &str) -> Option<f64> {
    s.trim().parse().ok()
}

/// An `xs:boolean` attribute: written `true`/`false`, read also as `1`/`0`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct XsBool(pub bool);

impl Serialize for XsBool {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(if self.0 { "true" } else { "false" })
    }
}

impl<'de> Deserialize<'de> for XsBool {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let s = String::deserialize(d)?;
        parse_bool(&s)
            .map(XsBool)
            .ok_or_else(|| de::Error::custom(format!("\"{s}\" is not a boolean (xs:boolean)")))
    }
}

/// `true`/`false`/`1`/`0`.
pub fn parse_bool(s: &str) -> Option<bool> {
    match s.trim() {
        "true" | "1" => Some(true),
        "false" | "0" => Some(false),
        _ => None,
    }
}

/// The value of a boolean flag attribute (absent = false).
pub fn flag(b: &Option<XsBool>) -> bool {
    b.is_some_and(|b| b.0)
}

/// A whitespace-separated list attribute (`dependencies="1 2 3"`, FMI 3.0 array start
/// values `start="0.0 0.0"`); an empty list is written as `""`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct List<T>(pub Vec<T>);

/// How an element of a [`List`] is written and read.
pub trait ListItem: Sized {
    fn write(&self) -> String;
    fn read(s: &str) -> Option<Self>;
    const WHAT: &'static str;
}

impl ListItem for u32 {
    fn write(&self) -> String {
        self.to_string()
    }
    fn read(s: &str) -> Option<Self> {
        s.parse().ok()
    }
    const WHAT: &'static str = "an unsigned integer";
}

impl ListItem for f64 {
    fn write(&self) -> String {
        format!("{self:?}")
    }
    fn read(s: &str) -> Option<Self> {
        parse_double(s)
    }
    const WHAT: &'static str = "a number";
}

impl ListItem for i64 {
    fn write(&self) -> String {
        self.to_string()
    }
    fn read(s: &str) -> Option<Self> {
        s.parse().ok()
    }
    const WHAT: &'static str = "an integer";
}

impl ListItem for bool {
    fn write(&self) -> String {
        self.to_string()
    }
    fn read(s: &str) -> Option<Self> {
        parse_bool(s)
    }
    const WHAT: &'static str = "a boolean";
}

impl<T: ListItem> Serialize for List<T> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let parts: Vec<String> = self.0.iter().map(ListItem::write).collect();
        s.serialize_str(&parts.join(" "))
    }
}

impl<'de, T: ListItem> Deserialize<'de> for List<T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let s = String::deserialize(d)?;
        s.split_whitespace()
            .map(|p| {
                T::read(p).ok_or_else(|| {
                    de::Error::custom(format!("\"{p}\" in \"{s}\" is not {}", T::WHAT))
                })
            })
            .collect::<Result<Vec<T>, D::Error>>()
            .map(List)
    }
}

macro_rules! xml_enum {
    ($(#[$m:meta])* $name:ident { $($variant:ident = $text:literal),* $(,)? }) => {
        $(#[$m])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
        pub enum $name {
            $(#[serde(rename = $text)] $variant,)*
        }

        impl $name {
            /// The attribute text.
            pub fn xml(self) -> &'static str {
                match self {
                    $($name::$variant => $text,)*
                }
            }
        }

        impl fmt::Display for $name {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str(self.xml())
            }
        }
    };
}

xml_enum!(
    /// `causality` (FMI 3.0 adds `structuralParameter`).
    Causality {
        Parameter = "parameter",
        CalculatedParameter = "calculatedParameter",
        StructuralParameter = "structuralParameter",
        Input = "input",
        Output = "output",
        Local = "local",
        Independent = "independent",
    }
);

xml_enum!(
    /// `variability`.
    Variability {
        Constant = "constant",
        Fixed = "fixed",
        Tunable = "tunable",
        Discrete = "discrete",
        Continuous = "continuous",
    }
);

xml_enum!(
    /// `initial`.
    Initial {
        Exact = "exact",
        Approx = "approx",
        Calculated = "calculated",
    }
);

/// `<UnitDefinitions>`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct UnitDefinitions {
    #[serde(rename = "Unit", default)]
    pub units: Vec<Unit>,
}

/// `<Unit name=".."><BaseUnit .../></Unit>`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Unit {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "BaseUnit", skip_serializing_if = "Option::is_none", default)]
    pub base: Option<BaseUnit>,
}

fn is_zero(v: &i32) -> bool {
    *v == 0
}

/// SI base-unit exponents, factor and offset of a unit (absent exponents are 0).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct BaseUnit {
    #[serde(rename = "@kg", skip_serializing_if = "is_zero", default)]
    pub kg: i32,
    #[serde(rename = "@m", skip_serializing_if = "is_zero", default)]
    pub m: i32,
    #[serde(rename = "@s", skip_serializing_if = "is_zero", default)]
    pub s: i32,
    #[serde(rename = "@A", skip_serializing_if = "is_zero", default)]
    pub a: i32,
    #[serde(rename = "@K", skip_serializing_if = "is_zero", default)]
    pub k: i32,
    #[serde(rename = "@mol", skip_serializing_if = "is_zero", default)]
    pub mol: i32,
    #[serde(rename = "@cd", skip_serializing_if = "is_zero", default)]
    pub cd: i32,
    #[serde(rename = "@rad", skip_serializing_if = "is_zero", default)]
    pub rad: i32,
    #[serde(rename = "@factor", skip_serializing_if = "Option::is_none", default)]
    pub factor: Option<XsDouble>,
    #[serde(rename = "@offset", skip_serializing_if = "Option::is_none", default)]
    pub offset: Option<XsDouble>,
}

/// `<LogCategories>`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct LogCategories {
    #[serde(rename = "Category", default)]
    pub categories: Vec<Category>,
}

/// `<Category name=".." description=".."/>`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Category {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(
        rename = "@description",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub description: Option<String>,
}

/// `<DefaultExperiment>`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct DefaultExperiment {
    #[serde(
        rename = "@startTime",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub start_time: Option<XsDouble>,
    #[serde(rename = "@stopTime", skip_serializing_if = "Option::is_none", default)]
    pub stop_time: Option<XsDouble>,
    #[serde(
        rename = "@tolerance",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub tolerance: Option<XsDouble>,
    #[serde(rename = "@stepSize", skip_serializing_if = "Option::is_none", default)]
    pub step_size: Option<XsDouble>,
}

impl DefaultExperiment {
    pub fn start(&self) -> Option<f64> {
        self.start_time.map(|x| x.0)
    }
    pub fn stop(&self) -> Option<f64> {
        self.stop_time.map(|x| x.0)
    }
    pub fn step(&self) -> Option<f64> {
        self.step_size.map(|x| x.0)
    }
    pub fn tol(&self) -> Option<f64> {
        self.tolerance.map(|x| x.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, PartialEq, Serialize, Deserialize)]
    struct E {
        #[serde(rename = "@x", skip_serializing_if = "Option::is_none", default)]
        x: Option<XsDouble>,
        #[serde(rename = "@b", skip_serializing_if = "Option::is_none", default)]
        b: Option<XsBool>,
        #[serde(rename = "@l", skip_serializing_if = "Option::is_none", default)]
        l: Option<List<u32>>,
        #[serde(rename = "@c", skip_serializing_if = "Option::is_none", default)]
        c: Option<Causality>,
    }

    #[test]
    fn attribute_types_round_trip() {
        let e = E {
            x: Some(XsDouble(296.0)),
            b: Some(XsBool(true)),
            l: Some(List(vec![])),
            c: Some(Causality::CalculatedParameter),
        };
        let s = quick_xml::se::to_string(&e).unwrap();
        assert_eq!(s, r#"<E x="296.0" b="true" l="" c="calculatedParameter"/>"#);
        assert_eq!(quick_xml::de::from_str::<E>(&s).unwrap(), e);
        let r: E = quick_xml::de::from_str(r#"<E x="-INF" b="0" l=" 3  4 "/>"#).unwrap();
        assert_eq!(r.x, Some(XsDouble(f64::NEG_INFINITY)));
        assert_eq!(r.b, Some(XsBool(false)));
        assert_eq!(r.l, Some(List(vec![3, 4])));
        assert_eq!(r.c, None);
        let err = quick_xml::de::from_str::<E>(r#"<E x="abc"/>"#).unwrap_err();
        assert!(err.to_string().contains("\"abc\" is not a number"), "{err}");
        let err = quick_xml::de::from_str::<E>(r#"<E c="sideways"/>"#).unwrap_err();
        assert!(err.to_string().contains("sideways"), "{err}");
    }
}
