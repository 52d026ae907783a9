//! A structural check of SSD and SSV documents after the SSP 1.0 schemas: every element in
//! an SSP namespace and allowed in its parent, attributes known, required ones present,
//! typed ones parseable (xs:double, xs:int, xs:boolean, enumerations), required children
//! and choices (one type per connector, one value per parameter) respected, no stray text.
//! Element order within a sequence is not checked (reading does not depend on it; what we
//! write is validated against the real XSDs by the tests). Content the reader does not
//! interpret (annotation content, parameter mappings, signal dictionaries, graphics) is
//! skipped. Messages name the file, the line and the element as written.

use crate::common::{parse_bool, parse_double};
use crate::SchemaError;
use quick_xml::events::{BytesStart, Event};
use quick_xml::name::ResolveResult;
use quick_xml::{NsReader, XmlVersion};

/// Which document is checked (its root element).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Document {
    /// `ssd:SystemStructureDescription`.
    Ssd,
    /// `ssv:ParameterSet`.
    Ssv,
}

/// The SSP namespaces.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Ns {
    Ssd,
    Ssc,
    Ssv,
    Ssm,
    Ssb,
}

impl Ns {
    fn prefix(self) -> &'static str {
        match self {
            Ns::Ssd => "ssd",
            Ns::Ssc => "ssc",
            Ns::Ssv => "ssv",
            Ns::Ssm => "ssm",
            Ns::Ssb => "ssb",
        }
    }

    fn of(uri: &str) -> Option<Ns> {
        [
            (super::SSD_NS, Ns::Ssd),
            (super::SSC_NS, Ns::Ssc),
            (super::SSV_NS, Ns::Ssv),
            (super::SSM_NS, Ns::Ssm),
            (super::SSB_NS, Ns::Ssb),
        ]
        .into_iter()
        .find_map(|(u, ns)| (u == uri).then_some(ns))
    }
}

/// Attribute value types.
#[derive(Debug, Clone, Copy)]
enum Ty {
    Str,
    Double,
    Doubles,
    Int,
    Bool,
    /// `1.x` (the SSP file format version).
    Version,
    OneOf(&'static [&'static str]),
}

/// What an element may contain.
#[derive(Debug, Clone, Copy)]
enum Content {
    /// Only these children, each as often as needed, in any order.
    Children(&'static [(Ns, &'static str)]),
    /// Anything (content this reader does not interpret).
    Any,
}

/// The rule of one element.
struct Rule {
    ns: Ns,
    name: &'static str,
    /// Attributes besides `id` and `description` (allowed everywhere).
    attrs: &'static [(&'static str, Ty)],
    required: &'static [&'static str],
    content: Content,
    /// Children that must be present.
    required_children: &'static [&'static str],
    /// A choice: at most one of these children (exactly one when `choice_required`).
    choice: &'static [&'static str],
    choice_required: bool,
}

const fn rule(
    ns: Ns,
    name: &'static str,
    attrs: &'static [(&'static str, Ty)],
    required: &'static [&'static str],
    content: Content,
) -> Rule {
    Rule {
        ns,
        name,
        attrs,
        required,
        content,
        required_children: &[],
        choice: &[],
        choice_required: false,
    }
}

/// Elements whose attributes and content are not interpreted.
const OPAQUE: &[(Ns, &str)] = &[
    (Ns::Ssd, "ParameterMapping"),
    (Ns::Ssd, "SignalDictionaries"),
    (Ns::Ssd, "GraphicalElements"),
    (Ns::Ssc, "BooleanMappingTransformation"),
    (Ns::Ssc, "IntegerMappingTransformation"),
    (Ns::Ssc, "EnumerationMappingTransformation"),
];

const TOP_LEVEL: &[(&str, Ty)] = &[
    ("author", Ty::Str),
    ("fileversion", Ty::Str),
    ("copyright", Ty::Str),
    ("license", Ty::Str),
    ("generationTool", Ty::Str),
    ("generationDateAndTime", Ty::Str),
];

const NO_CHILDREN: Content = Content::Children(&[]);
const CONNECTOR_TYPES: &[&str] = &[
    "Real",
    "Integer",
    "Boolean",
    "String",
    "Enumeration",
    "Binary",
];
const TRANSFORMATIONS: &[&str] = &[
    "LinearTransformation",
    "BooleanMappingTransformation",
    "IntegerMappingTransformation",
    "EnumerationMappingTransformation",
];
const KINDS: &[&str] = &[
    "input",
    "output",
    "parameter",
    "calculatedParameter",
    "inout",
];
const SOURCE_BASES: &[&str] = &["SSD", "component"];
const GEOMETRY: &[(&str, Ty)] = &[
    ("x1", Ty::Double),
    ("y1", Ty::Double),
    ("x2", Ty::Double),
    ("y2", Ty::Double),
];
const ELEMENT_CHILDREN: Content = Content::Children(&[
    (Ns::Ssd, "Connectors"),
    (Ns::Ssd, "ElementGeometry"),
    (Ns::Ssd, "ParameterBindings"),
    (Ns::Ssd, "Annotations"),
]);

static RULES: &[Rule] = &[
    Rule {
        required_children: &["System"],
        ..rule(
            Ns::Ssd,
            "SystemStructureDescription",
            &[("version", Ty::Version), ("name", Ty::Str)],
            &["version", "name"],
            Content::Children(&[
                (Ns::Ssd, "System"),
                (Ns::Ssd, "Enumerations"),
                (Ns::Ssd, "Units"),
                (Ns::Ssd, "DefaultExperiment"),
                (Ns::Ssd, "Annotations"),
            ]),
        )
    },
    rule(
        Ns::Ssd,
        "System",
        &[("name", Ty::Str)],
        &["name"],
        Content::Children(&[
            (Ns::Ssd, "Connectors"),
            (Ns::Ssd, "ElementGeometry"),
            (Ns::Ssd, "ParameterBindings"),
            (Ns::Ssd, "Elements"),
            (Ns::Ssd, "Connections"),
            (Ns::Ssd, "SignalDictionaries"),
            (Ns::Ssd, "SystemGeometry"),
            (Ns::Ssd, "GraphicalElements"),
            (Ns::Ssd, "Annotations"),
        ]),
    ),
    rule(
        Ns::Ssd,
        "Elements",
        &[],
        &[],
        Content::Children(&[
            (Ns::Ssd, "Component"),
            (Ns::Ssd, "SignalDictionaryReference"),
            (Ns::Ssd, "System"),
        ]),
    ),
    rule(
        Ns::Ssd,
        "Component",
        &[
            ("name", Ty::Str),
            ("type", Ty::Str),
            ("source", Ty::Str),
            (
                "implementation",
                Ty::OneOf(&["any", "ModelExchange", "CoSimulation"]),
            ),
        ],
        &["name", "source"],
        ELEMENT_CHILDREN,
    ),
    rule(
        Ns::Ssd,
        "SignalDictionaryReference",
        &[("name", Ty::Str), ("dictionary", Ty::Str)],
        &["name", "dictionary"],
        ELEMENT_CHILDREN,
    ),
    rule(
        Ns::Ssd,
        "Connectors",
        &[],
        &[],
        Content::Children(&[(Ns::Ssd, "Connector")]),
    ),
    Rule {
        choice: CONNECTOR_TYPES,
        ..rule(
            Ns::Ssd,
            "Connector",
            &[("name", Ty::Str), ("kind", Ty::OneOf(KINDS))],
            &["name", "kind"],
            Content::Children(&[
                (Ns::Ssc, "Real"),
                (Ns::Ssc, "Integer"),
                (Ns::Ssc, "Boolean"),
                (Ns::Ssc, "String"),
                (Ns::Ssc, "Enumeration"),
                (Ns::Ssc, "Binary"),
                (Ns::Ssd, "ConnectorGeometry"),
                (Ns::Ssd, "Annotations"),
            ]),
        )
    },
    rule(Ns::Ssc, "Real", &[("unit", Ty::Str)], &[], NO_CHILDREN),
    rule(Ns::Ssc, "Integer", &[], &[], NO_CHILDREN),
    rule(Ns::Ssc, "Boolean", &[], &[], NO_CHILDREN),
    rule(Ns::Ssc, "String", &[], &[], NO_CHILDREN),
    rule(
        Ns::Ssc,
        "Binary",
        &[("mime-type", Ty::Str)],
        &[],
        NO_CHILDREN,
    ),
    // Both the connector type and the definition in <Enumerations>.
    rule(
        Ns::Ssc,
        "Enumeration",
        &[("name", Ty::Str)],
        &["name"],
        Content::Children(&[(Ns::Ssc, "Item"), (Ns::Ssc, "Annotations")]),
    ),
    rule(
        Ns::Ssc,
        "Item",
        &[("name", Ty::Str), ("value", Ty::Int)],
        &["name", "value"],
        NO_CHILDREN,
    ),
    rule(
        Ns::Ssd,
        "ConnectorGeometry",
        &[("x", Ty::Double), ("y", Ty::Double)],
        &["x", "y"],
        NO_CHILDREN,
    ),
    rule(
        Ns::Ssd,
        "ElementGeometry",
        &[
            ("x1", Ty::Double),
            ("y1", Ty::Double),
            ("x2", Ty::Double),
            ("y2", Ty::Double),
            ("rotation", Ty::Double),
            ("iconSource", Ty::Str),
            ("iconRotation", Ty::Double),
            ("iconFlip", Ty::Bool),
            ("iconFixedAspectRatio", Ty::Bool),
        ],
        &["x1", "y1", "x2", "y2"],
        NO_CHILDREN,
    ),
    rule(
        Ns::Ssd,
        "SystemGeometry",
        GEOMETRY,
        &["x1", "y1", "x2", "y2"],
        NO_CHILDREN,
    ),
    rule(
        Ns::Ssd,
        "ParameterBindings",
        &[],
        &[],
        Content::Children(&[(Ns::Ssd, "ParameterBinding")]),
    ),
    rule(
        Ns::Ssd,
        "ParameterBinding",
        &[
            ("type", Ty::Str),
            ("source", Ty::Str),
            ("sourceBase", Ty::OneOf(SOURCE_BASES)),
            ("prefix", Ty::Str),
        ],
        &[],
        Content::Children(&[
            (Ns::Ssd, "ParameterValues"),
            (Ns::Ssd, "ParameterMapping"),
            (Ns::Ssd, "Annotations"),
        ]),
    ),
    rule(
        Ns::Ssd,
        "ParameterValues",
        &[],
        &[],
        Content::Children(&[(Ns::Ssv, "ParameterSet")]),
    ),
    rule(
        Ns::Ssd,
        "Connections",
        &[],
        &[],
        Content::Children(&[(Ns::Ssd, "Connection")]),
    ),
    Rule {
        choice: TRANSFORMATIONS,
        ..rule(
            Ns::Ssd,
            "Connection",
            &[
                ("startElement", Ty::Str),
                ("startConnector", Ty::Str),
                ("endElement", Ty::Str),
                ("endConnector", Ty::Str),
                ("suppressUnitConversion", Ty::Bool),
            ],
            &["startConnector", "endConnector"],
            Content::Children(&[
                (Ns::Ssc, "LinearTransformation"),
                (Ns::Ssc, "BooleanMappingTransformation"),
                (Ns::Ssc, "IntegerMappingTransformation"),
                (Ns::Ssc, "EnumerationMappingTransformation"),
                (Ns::Ssd, "ConnectionGeometry"),
                (Ns::Ssd, "Annotations"),
            ]),
        )
    },
    rule(
        Ns::Ssc,
        "LinearTransformation",
        &[("factor", Ty::Double), ("offset", Ty::Double)],
        &[],
        NO_CHILDREN,
    ),
    rule(
        Ns::Ssd,
        "ConnectionGeometry",
        &[("pointsX", Ty::Doubles), ("pointsY", Ty::Doubles)],
        &["pointsX", "pointsY"],
        NO_CHILDREN,
    ),
    rule(
        Ns::Ssd,
        "DefaultExperiment",
        &[("startTime", Ty::Double), ("stopTime", Ty::Double)],
        &[],
        Content::Children(&[(Ns::Ssd, "Annotations")]),
    ),
    rule(
        Ns::Ssd,
        "Annotations",
        &[],
        &[],
        Content::Children(&[(Ns::Ssc, "Annotation")]),
    ),
    rule(
        Ns::Ssv,
        "Annotations",
        &[],
        &[],
        Content::Children(&[(Ns::Ssc, "Annotation")]),
    ),
    rule(
        Ns::Ssc,
        "Annotations",
        &[],
        &[],
        Content::Children(&[(Ns::Ssc, "Annotation")]),
    ),
    rule(
        Ns::Ssc,
        "Annotation",
        &[("type", Ty::Str)],
        &["type"],
        Content::Any,
    ),
    rule(
        Ns::Ssd,
        "Enumerations",
        &[],
        &[],
        Content::Children(&[(Ns::Ssc, "Enumeration")]),
    ),
    rule(
        Ns::Ssv,
        "Enumerations",
        &[],
        &[],
        Content::Children(&[(Ns::Ssc, "Enumeration")]),
    ),
    rule(
        Ns::Ssd,
        "Units",
        &[],
        &[],
        Content::Children(&[(Ns::Ssc, "Unit")]),
    ),
    rule(
        Ns::Ssv,
        "Units",
        &[],
        &[],
        Content::Children(&[(Ns::Ssc, "Unit")]),
    ),
    Rule {
        required_children: &["BaseUnit"],
        ..rule(
            Ns::Ssc,
            "Unit",
            &[("name", Ty::Str)],
            &["name"],
            Content::Children(&[(Ns::Ssc, "BaseUnit"), (Ns::Ssc, "Annotations")]),
        )
    },
    rule(
        Ns::Ssc,
        "BaseUnit",
        &[
            ("kg", Ty::Int),
            ("m", Ty::Int),
            ("s", Ty::Int),
            ("A", Ty::Int),
            ("K", Ty::Int),
            ("mol", Ty::Int),
            ("cd", Ty::Int),
            ("rad", Ty::Int),
            ("factor", Ty::Double),
            ("offset", Ty::Double),
        ],
        &[],
        NO_CHILDREN,
    ),
    Rule {
        required_children: &["Parameters"],
        ..rule(
            Ns::Ssv,
            "ParameterSet",
            &[("version", Ty::Version), ("name", Ty::Str)],
            &["version", "name"],
            Content::Children(&[
                (Ns::Ssv, "Parameters"),
                (Ns::Ssv, "Enumerations"),
                (Ns::Ssv, "Units"),
                (Ns::Ssv, "Annotations"),
            ]),
        )
    },
    rule(
        Ns::Ssv,
        "Parameters",
        &[],
        &[],
        Content::Children(&[(Ns::Ssv, "Parameter")]),
    ),
    Rule {
        choice: &[
            "Real",
            "Integer",
            "Boolean",
            "String",
            "Enumeration",
            "Binary",
        ],
        choice_required: true,
        ..rule(
            Ns::Ssv,
            "Parameter",
            &[("name", Ty::Str)],
            &["name"],
            Content::Children(&[
                (Ns::Ssv, "Real"),
                (Ns::Ssv, "Integer"),
                (Ns::Ssv, "Boolean"),
                (Ns::Ssv, "String"),
                (Ns::Ssv, "Enumeration"),
                (Ns::Ssv, "Binary"),
                (Ns::Ssv, "Annotations"),
            ]),
        )
    },
    rule(
        Ns::Ssv,
        "Real",
        &[("value", Ty::Double), ("unit", Ty::Str)],
        &["value"],
        NO_CHILDREN,
    ),
    rule(
        Ns::Ssv,
        "Integer",
        &[("value", Ty::Int)],
        &["value"],
        NO_CHILDREN,
    ),
    rule(
        Ns::Ssv,
        "Boolean",
        &[("value", Ty::Bool)],
        &["value"],
        NO_CHILDREN,
    ),
    rule(
        Ns::Ssv,
        "String",
        &[("value", Ty::Str)],
        &["value"],
        NO_CHILDREN,
    ),
    rule(
        Ns::Ssv,
        "Enumeration",
        &[("value", Ty::Str), ("name", Ty::Str)],
        &["value"],
        NO_CHILDREN,
    ),
    rule(
        Ns::Ssv,
        "Binary",
        &[("value", Ty::Str), ("mime-type", Ty::Str)],
        &["value"],
        NO_CHILDREN,
    ),
];

fn find_rule(ns: Ns, name: &str) -> Option<&'static Rule> {
    RULES.iter().find(|r| r.ns == ns && r.name == name)
}

fn qualified(ns: Ns, name: &str) -> String {
    format!("{}:{name}", ns.prefix())
}

/// An open element being checked.
struct Frame {
    rule: &'static Rule,
    /// The name as written (for messages) and its line.
    written: String,
    line: usize,
    /// Local names of the children seen so far.
    children: Vec<&'static str>,
}

/// The open elements being checked and, inside skipped content (opaque elements, the free
/// content of an annotation), how deep.
struct Checker<'a> {
    file: &'a str,
    xml: &'a str,
    stack: Vec<Frame>,
    skipped_depth: usize,
    root_seen: bool,
    document: Document,
}

const XSI_NS: &str = "http://www.w3.org/2001/XMLSchema-instance";

/// Checks `xml` (named `file` in messages) as a `document`.
pub fn check(xml: &str, file: &str, document: Document) -> Result<(), SchemaError> {
    let mut reader = NsReader::from_str(xml);
    let mut c = Checker {
        file,
        xml,
        stack: Vec::new(),
        skipped_depth: 0,
        root_seen: false,
        document,
    };
    loop {
        let pos = reader.buffer_position() as usize;
        let (ns, event) = match reader.read_resolved_event() {
            Ok((r, e)) => (resolved(&r), e),
            Err(e) => {
                let at = reader.error_position() as usize;
                return Err(c.error(at, format!("not well-formed XML: {e}")));
            }
        };
        match event {
            Event::Start(e) => c.open(&reader, ns, &e, pos)?,
            Event::Empty(e) => {
                c.open(&reader, ns, &e, pos)?;
                c.close(pos)?;
            }
            Event::End(_) => c.close(pos)?,
            Event::Text(t) if c.checks_text() => {
                let text = t.as_ref().to_string();
                if !text.trim().is_empty() {
                    let f = c.stack.last().expect("non-empty");
                    return Err(c.error(
                        pos,
                        format!(
                            "<{}> has text content \"{}\"; it may only contain elements",
                            f.written,
                            text.trim()
                        ),
                    ));
                }
            }
            Event::Eof => break,
            _ => {}
        }
    }
    if !c.root_seen {
        return Err(c.error(0, "no root element".to_string()));
    }
    Ok(())
}

/// The element's namespace: `Ok(Some(ns))` for an SSP namespace, `Ok(None)` for another
/// one, `Err(text)` when unbound or undeclared.
type Resolved = Result<Option<Ns>, String>;

fn resolved(r: &ResolveResult) -> Resolved {
    match r {
        ResolveResult::Bound(ns) => Ok(Ns::of(ns.as_ref())),
        ResolveResult::Unbound => Err("has no namespace".to_string()),
        ResolveResult::Unknown(p) => Err(format!("uses the undeclared prefix '{p}'")),
    }
}

impl Checker<'_> {
    fn line(&self, pos: usize) -> usize {
        let end = pos.min(self.xml.len());
        self.xml.as_bytes()[..end]
            .iter()
            .filter(|&&b| b == b'\n')
            .count()
            + 1
    }

    fn error(&self, pos: usize, message: String) -> SchemaError {
        SchemaError(format!("{}:{}: {message}", self.file, self.line(pos)))
    }

    fn open(
        &mut self,
        reader: &NsReader<&[u8]>,
        ns: Resolved,
        e: &BytesStart,
        pos: usize,
    ) -> Result<(), SchemaError> {
        if self.skipped_depth > 0 {
            self.skipped_depth += 1;
            return Ok(());
        }
        if self
            .stack
            .last()
            .is_some_and(|f| matches!(f.rule.content, Content::Any))
        {
            // Free content of an annotation: skipped.
            self.skipped_depth = 1;
            return Ok(());
        }
        let written = e.name().as_ref().to_string();
        let local = e.local_name().as_ref().to_string();
        let ns = match ns {
            Ok(Some(ns)) => ns,
            Ok(None) => {
                return Err(self.error(
                    pos,
                    format!(
                        "<{written}> is not in an SSP 1.0 namespace{}",
                        self.where_()
                    ),
                ))
            }
            Err(why) => return Err(self.error(pos, format!("<{written}> {why}"))),
        };
        let rule = match self.stack.last() {
            None => {
                let (root_ns, root) = match self.document {
                    Document::Ssd => (Ns::Ssd, "SystemStructureDescription"),
                    Document::Ssv => (Ns::Ssv, "ParameterSet"),
                };
                if (ns, local.as_str()) != (root_ns, root) {
                    return Err(self.error(
                        pos,
                        format!(
                            "the root element is <{written}>; expected <{}> in namespace {}",
                            qualified(root_ns, root),
                            match root_ns {
                                Ns::Ssd => super::SSD_NS,
                                _ => super::SSV_NS,
                            }
                        ),
                    ));
                }
                self.root_seen = true;
                find_rule(ns, root).expect("root rules exist")
            }
            Some(parent) => {
                let Content::Children(allowed) = parent.rule.content else {
                    unreachable!("skipped content is not checked")
                };
                if !allowed.iter().any(|&(n, l)| n == ns && l == local) {
                    let expected: Vec<String> =
                        allowed.iter().map(|&(n, l)| qualified(n, l)).collect();
                    return Err(self.error(
                        pos,
                        format!(
                            "<{written}> is not allowed in <{}> (line {}); allowed: {}",
                            parent.written,
                            parent.line,
                            if expected.is_empty() {
                                "no child elements".to_string()
                            } else {
                                expected.join(", ")
                            }
                        ),
                    ));
                }
                if OPAQUE.iter().any(|&(n, l)| n == ns && l == local) {
                    self.skipped_depth = 1;
                    return Ok(());
                }
                find_rule(ns, &local).expect("every allowed child has a rule")
            }
        };
        self.check_attributes(reader, rule, e, &written, pos)?;
        let local: &'static str = rule.name;
        if let Some(parent) = self.stack.last_mut() {
            parent.children.push(local);
        }
        let line = self.line(pos);
        self.stack.push(Frame {
            rule,
            written,
            line,
            children: Vec::new(),
        });
        Ok(())
    }

    /// Whether text here must be whitespace (inside a checked element without free content).
    fn checks_text(&self) -> bool {
        self.skipped_depth == 0
            && self
                .stack
                .last()
                .is_some_and(|f| !matches!(f.rule.content, Content::Any))
    }

    fn where_(&self) -> String {
        match self.stack.last() {
            Some(p) => format!(" (in <{}>, line {})", p.written, p.line),
            None => String::new(),
        }
    }

    fn check_attributes(
        &self,
        reader: &NsReader<&[u8]>,
        rule: &Rule,
        e: &BytesStart,
        written: &str,
        pos: usize,
    ) -> Result<(), SchemaError> {
        let is_root = self.stack.is_empty();
        let mut seen: Vec<String> = Vec::new();
        for a in e.attributes() {
            let a = a.map_err(|err| {
                self.error(pos, format!("<{written}>: malformed attribute: {err}"))
            })?;
            if a.key.as_namespace_binding().is_some() {
                continue;
            }
            let key = a.key.as_ref().to_string();
            if a.key.prefix().is_some() {
                let (r, _) = reader.resolver().resolve_attribute(a.key);
                let foreign_ok = matches!(&r, ResolveResult::Bound(ns) if ns.as_ref() == XSI_NS)
                    || key.starts_with("xml:");
                if foreign_ok {
                    continue;
                }
                return Err(self.error(pos, format!("<{written}> has the unknown attribute {key}")));
            }
            let ty = rule
                .attrs
                .iter()
                .chain(if is_root { TOP_LEVEL } else { &[] })
                .chain(&[("id", Ty::Str), ("description", Ty::Str)])
                .find(|(n, _)| *n == key)
                .map(|(_, t)| *t)
                .ok_or_else(|| {
                    let known: Vec<&str> = rule.attrs.iter().map(|(n, _)| *n).collect();
                    self.error(
                        pos,
                        format!(
                            "<{written}> has the unknown attribute {key} (known: {})",
                            if known.is_empty() {
                                "id, description".to_string()
                            } else {
                                known.join(", ")
                            }
                        ),
                    )
                })?;
            let value = a
                .normalized_value(XmlVersion::Implicit1_0)
                .map_err(|err| self.error(pos, format!("<{written}> attribute {key}: {err}")))?
                .to_string();
            if let Some(why) = bad_value(ty, &value) {
                return Err(self.error(
                    pos,
                    format!("<{written}> attribute {key}=\"{value}\": {why}"),
                ));
            }
            seen.push(key);
        }
        if let Some(missing) = rule.required.iter().find(|r| !seen.iter().any(|s| s == *r)) {
            return Err(self.error(
                pos,
                format!("<{written}> lacks the required attribute {missing}"),
            ));
        }
        Ok(())
    }

    fn close(&mut self, pos: usize) -> Result<(), SchemaError> {
        if self.skipped_depth > 0 {
            self.skipped_depth -= 1;
            return Ok(());
        }
        let f = match self.stack.pop() {
            Some(f) => f,
            None => return Ok(()),
        };
        let r = f.rule;
        if let Some(missing) = r.required_children.iter().find(|c| !f.children.contains(c)) {
            return Err(self.error(
                pos,
                format!(
                    "<{}> (line {}) lacks the required child <{}>",
                    f.written,
                    f.line,
                    qualified(child_ns(r, missing), missing)
                ),
            ));
        }
        let chosen: Vec<&&str> = f.children.iter().filter(|c| r.choice.contains(c)).collect();
        if chosen.len() > 1 {
            return Err(self.error(
                pos,
                format!(
                    "<{}> (line {}) has {} type/value elements ({}); at most one is allowed",
                    f.written,
                    f.line,
                    chosen.len(),
                    chosen
                        .iter()
                        .map(|c| c.to_string())
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            ));
        }
        if r.choice_required && chosen.is_empty() {
            return Err(self.error(
                pos,
                format!(
                    "<{}> (line {}) has no value; expected one of {}",
                    f.written,
                    f.line,
                    r.choice
                        .iter()
                        .map(|c| qualified(child_ns(r, c), c))
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            ));
        }
        Ok(())
    }
}

/// The namespace of the child `local` of `rule`.
fn child_ns(rule: &Rule, local: &str) -> Ns {
    match rule.content {
        Content::Children(c) => c
            .iter()
            .find(|(_, l)| *l == local)
            .map(|(n, _)| *n)
            .unwrap_or(rule.ns),
        Content::Any => rule.ns,
    }
}

/// Why `value` is not of type `ty` (`None`: it is).
fn bad_value(ty: Ty, value: &str) -> Option<String> {
    match ty {
        Ty::Str => None,
        Ty::Double => parse_double(value)
            .is_none()
            .then(|| "not a number (xs:double)".to_string()),
        Ty::Doubles => value
            .split_whitespace()
            .any(|v| parse_double(v).is_none())
            .then(|| "not a list of numbers".to_string()),
        Ty::Int => value
            .trim()
            .parse::<i32>()
            .is_err()
            .then(|| "not an integer (xs:int)".to_string()),
        Ty::Bool => parse_bool(value)
            .is_none()
            .then(|| "not a boolean (true, false, 1, 0)".to_string()),
        Ty::Version => {
            let ok = value.strip_prefix("1.").is_some_and(|rest| {
                let digits = rest.split('-').next().unwrap_or("");
                !digits.is_empty() && digits.bytes().all(|b| b.is_ascii_digit())
            });
            (!ok).then(|| "not an SSP 1.x version".to_string())
        }
        Ty::OneOf(options) => {
            (!options.contains(&value)).then(|| format!("expected one of {}", options.join(", ")))
        }
    }
}
