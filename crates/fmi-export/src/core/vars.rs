//! Variable declarations: the metadata produced by [`variables!`](crate::variables), the
//! typed storage traits, the causality/variability/initial rules and the flat scalar layout.
//! Version-neutral: each FMI face maps its value references onto the scalar indices here.
//!
//! # Scalar indices (= FMI 2.0 value references)
//!
//! Scalar indices are assigned in declaration order, starting at 0, one per *scalar*:
//! a scalar variable takes one reference, an array `[T; N]` takes `N` consecutive references
//! (element `name[1]` gets the first one). References are unique across all types. The
//! `ModelVariables` list of the model description is written in exactly this order, so the
//! 1-based `index` used by `ModelStructure` is `valueReference + 1`. Appending a variable
//! at the end of a declaration never changes existing references; inserting or resizing one
//! shifts all that follow it (and changes the GUID).

use std::fmt;

/// Base type of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VarKind {
    Real,
    Integer,
    Boolean,
    String,
}

impl VarKind {
    pub fn name(self) -> &'static str {
        match self {
            VarKind::Real => "Real",
            VarKind::Integer => "Integer",
            VarKind::Boolean => "Boolean",
            VarKind::String => "String",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    Local,
}

impl Causality {
    pub fn xml(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::CalculatedParameter => "calculatedParameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Local => "local",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

impl Variability {
    pub fn xml(self) -> &'static str {
        match self {
            Variability::Constant => "constant",
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Discrete => "discrete",
            Variability::Continuous => "continuous",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Initial {
    Exact,
    Approx,
    Calculated,
}

impl Initial {
    pub fn xml(self) -> &'static str {
        match self {
            Initial::Exact => "exact",
            Initial::Approx => "approx",
            Initial::Calculated => "calculated",
        }
    }
}

/// Start value(s) of a declared variable: one value (broadcast to all array elements) or one
/// per element.
#[derive(Debug, Clone, PartialEq)]
pub enum Start {
    Real(Vec<f64>),
    Integer(Vec<i32>),
    Boolean(Vec<bool>),
    String(Vec<String>),
}

impl Start {
    fn kind(&self) -> VarKind {
        match self {
            Start::Real(_) => VarKind::Real,
            Start::Integer(_) => VarKind::Integer,
            Start::Boolean(_) => VarKind::Boolean,
            Start::String(_) => VarKind::String,
        }
    }
    fn len(&self) -> usize {
        match self {
            Start::Real(v) => v.len(),
            Start::Integer(v) => v.len(),
            Start::Boolean(v) => v.len(),
            Start::String(v) => v.len(),
        }
    }
    /// Start value of element `i` (broadcasting a single value).
    pub fn element(&self, i: usize) -> Value {
        fn pick<T: Clone>(v: &[T], i: usize) -> T {
            if v.len() == 1 {
                v[0].clone()
            } else {
                v[i].clone()
            }
        }
        match self {
            Start::Real(v) => Value::Real(pick(v, i)),
            Start::Integer(v) => Value::Integer(pick(v, i)),
            Start::Boolean(v) => Value::Boolean(pick(v, i)),
            Start::String(v) => Value::String(pick(v, i)),
        }
    }
}

/// Conversion of a `start:` expression of the macro into start values (scalar or array).
pub trait IntoStart<T> {
    fn into_start(self) -> Vec<T>;
}
impl IntoStart<f64> for f64 {
    fn into_start(self) -> Vec<f64> {
        vec![self]
    }
}
impl<const N: usize> IntoStart<f64> for [f64; N] {
    fn into_start(self) -> Vec<f64> {
        self.to_vec()
    }
}
impl IntoStart<i32> for i32 {
    fn into_start(self) -> Vec<i32> {
        vec![self]
    }
}
impl<const N: usize> IntoStart<i32> for [i32; N] {
    fn into_start(self) -> Vec<i32> {
        self.to_vec()
    }
}
impl IntoStart<bool> for bool {
    fn into_start(self) -> Vec<bool> {
        vec![self]
    }
}
impl<const N: usize> IntoStart<bool> for [bool; N] {
    fn into_start(self) -> Vec<bool> {
        self.to_vec()
    }
}
impl IntoStart<String> for &str {
    fn into_start(self) -> Vec<String> {
        vec![self.to_string()]
    }
}
impl<const N: usize> IntoStart<String> for [&str; N] {
    fn into_start(self) -> Vec<String> {
        self.iter().map(|s| s.to_string()).collect()
    }
}

/// Used by the macro: typed start constructors (a `start: 1` on a Real is a compile error).
pub fn real_start(v: impl IntoStart<f64>) -> Start {
    Start::Real(v.into_start())
}
pub fn integer_start(v: impl IntoStart<i32>) -> Start {
    Start::Integer(v.into_start())
}
pub fn boolean_start(v: impl IntoStart<bool>) -> Start {
    Start::Boolean(v.into_start())
}
pub fn string_start<'a>(v: impl IntoStart<String> + 'a) -> Start {
    Start::String(v.into_start())
}

/// One declared variable (scalar or array) as written in the [`variables!`](crate::variables)
/// block. Built with the `const`-free builder methods below by the macro.
#[derive(Debug, Clone, PartialEq)]
pub struct VarDecl {
    pub name: &'static str,
    pub kind: VarKind,
    /// `None` for a scalar, `Some(n)` for an array `[T; n]`.
    pub array: Option<u32>,
    pub causality: Causality,
    /// `None`: derived (parameters: fixed; Real: continuous; others: discrete).
    pub variability: Option<Variability>,
    /// `None`: derived by the FMI 2.0 rules.
    pub initial: Option<Initial>,
    pub start: Option<Start>,
    pub unit: Option<&'static str>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub description: Option<&'static str>,
    /// Only for outputs: `None` = depends on all inputs (no `dependencies` attribute),
    /// `Some(&[])` = depends on nothing, otherwise the names of the input variables (all
    /// elements of an input array).
    pub depends_on: Option<&'static [&'static str]>,
}

impl VarDecl {
    pub fn new(name: &'static str, kind: VarKind, array: Option<u32>) -> Self {
        VarDecl {
            name,
            kind,
            array,
            causality: Causality::Local,
            variability: None,
            initial: None,
            start: None,
            unit: None,
            min: None,
            max: None,
            description: None,
            depends_on: None,
        }
    }
    pub fn causality(mut self, c: Causality) -> Self {
        self.causality = c;
        self
    }
    pub fn variability(mut self, v: Variability) -> Self {
        self.variability = Some(v);
        self
    }
    pub fn initial(mut self, i: Initial) -> Self {
        self.initial = Some(i);
        self
    }
    pub fn start(mut self, s: Start) -> Self {
        self.start = Some(s);
        self
    }
    pub fn unit(mut self, u: &'static str) -> Self {
        self.unit = Some(u);
        self
    }
    pub fn min(mut self, v: f64) -> Self {
        self.min = Some(v);
        self
    }
    pub fn max(mut self, v: f64) -> Self {
        self.max = Some(v);
        self
    }
    pub fn description(mut self, d: &'static str) -> Self {
        self.description = Some(d);
        self
    }
    pub fn depends_on(mut self, d: &'static [&'static str]) -> Self {
        self.depends_on = Some(d);
        self
    }

    /// Number of scalars (value references) this declaration takes.
    pub fn len(&self) -> u32 {
        self.array.unwrap_or(1)
    }
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Effective variability (declared or derived default).
    pub fn effective_variability(&self) -> Variability {
        match (self.variability, self.causality) {
            (Some(v), _) => v,
            (None, Causality::Parameter | Causality::CalculatedParameter) => Variability::Fixed,
            (None, _) if self.kind == VarKind::Real => Variability::Continuous,
            (None, _) => Variability::Discrete,
        }
    }

    /// Effective `initial` (declared, else the FMI 2.0 default); `None` for inputs (and
    /// independent variables), which have no `initial` attribute.
    pub fn effective_initial(&self) -> Option<Initial> {
        if self.initial.is_some() {
            return self.initial;
        }
        let v = self.effective_variability();
        match self.causality {
            Causality::Input => None,
            Causality::Parameter => Some(Initial::Exact),
            Causality::CalculatedParameter => Some(Initial::Calculated),
            Causality::Output | Causality::Local => {
                if v == Variability::Constant {
                    Some(Initial::Exact)
                } else {
                    Some(Initial::Calculated)
                }
            }
        }
    }

    /// Name of element `i` (0-based): `name` for a scalar, `name[i+1]` for an array.
    pub fn element_name(&self, i: u32) -> String {
        match self.array {
            None => self.name.to_string(),
            Some(_) => format!("{}[{}]", self.name, i + 1),
        }
    }

    /// Human-readable range `[min, max]` (missing bounds are -inf/+inf).
    pub fn range_text(&self) -> String {
        let lo = self
            .min
            .map_or("-inf".to_string(), |v| format_num(self.kind, v));
        let hi = self
            .max
            .map_or("+inf".to_string(), |v| format_num(self.kind, v));
        format!("[{lo}, {hi}]")
    }

    /// Check one value against the declared type constraints (finite Real, min/max).
    pub fn check_value(&self, elem: u32, v: &Value) -> Result<(), String> {
        let x = match v {
            Value::Real(x) => {
                if !x.is_finite() {
                    return Err(format!(
                        "variable '{}' must be finite (got {x}); valid range {}",
                        self.element_name(elem),
                        self.range_text()
                    ));
                }
                *x
            }
            Value::Integer(i) => *i as f64,
            _ => return Ok(()),
        };
        let below = self.min.is_some_and(|m| x < m);
        let above = self.max.is_some_and(|m| x > m);
        if below || above {
            return Err(format!(
                "variable '{}' = {} is outside its valid range {}",
                self.element_name(elem),
                v,
                self.range_text()
            ));
        }
        Ok(())
    }
}

fn format_num(kind: VarKind, v: f64) -> String {
    if kind == VarKind::Integer {
        format!("{}", v as i64)
    } else {
        format!("{v:?}")
    }
}

/// A scalar value of any FMI type.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    Real(f64),
    Integer(i32),
    Boolean(bool),
    String(String),
}

impl Value {
    pub fn kind(&self) -> VarKind {
        match self {
            Value::Real(_) => VarKind::Real,
            Value::Integer(_) => VarKind::Integer,
            Value::Boolean(_) => VarKind::Boolean,
            Value::String(_) => VarKind::String,
        }
    }
}

impl fmt::Display for Value {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Value::Real(x) => write!(f, "{x:?}"),
            Value::Integer(x) => write!(f, "{x}"),
            Value::Boolean(x) => write!(f, "{x}"),
            Value::String(x) => write!(f, "{x:?}"),
        }
    }
}

/// Mutable access to one scalar of the typed variable struct.
pub enum ScalarMut<'a> {
    Real(&'a mut f64),
    Integer(&'a mut i32),
    Boolean(&'a mut bool),
    String(&'a mut String),
}

impl ScalarMut<'_> {
    /// Read the current value.
    pub fn get(&self) -> Value {
        match self {
            ScalarMut::Real(x) => Value::Real(**x),
            ScalarMut::Integer(x) => Value::Integer(**x),
            ScalarMut::Boolean(x) => Value::Boolean(**x),
            ScalarMut::String(x) => Value::String((**x).clone()),
        }
    }
    /// Store `v`; returns `false` (and stores nothing) on a type mismatch.
    pub fn set(self, v: Value) -> bool {
        match (self, v) {
            (ScalarMut::Real(x), Value::Real(v)) => *x = v,
            (ScalarMut::Integer(x), Value::Integer(v)) => *x = v,
            (ScalarMut::Boolean(x), Value::Boolean(v)) => *x = v,
            (ScalarMut::String(x), Value::String(v)) => *x = v,
            _ => return false,
        }
        true
    }
}

/// Storage of one declared variable in the generated struct: `f64`, `i32`, `bool`,
/// `String` or a fixed array of them.
pub trait VarSlot {
    /// Number of scalars.
    const LEN: u32;
    /// Zero / false / empty value (start values are applied afterwards).
    fn zeroed() -> Self;
    /// Element `i`, `None` if out of bounds.
    fn scalar_mut(&mut self, i: usize) -> Option<ScalarMut<'_>>;
    /// Elements `i..` as one slice of Reals, `None` for other types (one copy serves a
    /// master's Get/Set of a whole array).
    fn reals_mut(&mut self, i: usize) -> Option<&mut [f64]>;
    /// Elements `i..` of an array of these, as Reals: `None` unless they are `f64`.
    fn real_run(items: &mut [Self], i: usize) -> Option<&mut [f64]>
    where
        Self: Sized,
    {
        let _ = (items, i);
        None
    }
}

macro_rules! scalar_slot {
    ($t:ty, $variant:ident, $zero:expr) => {
        impl VarSlot for $t {
            const LEN: u32 = 1;
            fn zeroed() -> Self {
                $zero
            }
            fn scalar_mut(&mut self, i: usize) -> Option<ScalarMut<'_>> {
                (i == 0).then_some(ScalarMut::$variant(self))
            }
            fn reals_mut(&mut self, _i: usize) -> Option<&mut [f64]> {
                None
            }
        }
    };
}
scalar_slot!(i32, Integer, 0);
scalar_slot!(bool, Boolean, false);
scalar_slot!(String, String, String::new());

impl VarSlot for f64 {
    const LEN: u32 = 1;
    fn zeroed() -> Self {
        0.0
    }
    fn scalar_mut(&mut self, i: usize) -> Option<ScalarMut<'_>> {
        (i == 0).then_some(ScalarMut::Real(self))
    }
    fn reals_mut(&mut self, i: usize) -> Option<&mut [f64]> {
        (i == 0).then(|| std::slice::from_mut(self))
    }
    fn real_run(items: &mut [f64], i: usize) -> Option<&mut [f64]> {
        items.get_mut(i..)
    }
}

impl<T: VarSlot, const N: usize> VarSlot for [T; N] {
    const LEN: u32 = N as u32 * T::LEN;
    fn zeroed() -> Self {
        std::array::from_fn(|_| T::zeroed())
    }
    fn scalar_mut(&mut self, i: usize) -> Option<ScalarMut<'_>> {
        self.get_mut(i).and_then(|x| x.scalar_mut(0))
    }
    fn reals_mut(&mut self, i: usize) -> Option<&mut [f64]> {
        T::real_run(self, i)
    }
}

/// Implemented by the struct that [`variables!`](crate::variables) generates.
pub trait Variables: Sized + Send + 'static {
    /// The declarations, in declaration (= value-reference) order.
    fn declarations() -> Vec<VarDecl>;
    /// All fields zeroed (the layer then applies the start values).
    fn zeroed() -> Self;
    /// The scalar with value reference `vr`.
    fn scalar_mut(&mut self, vr: u32) -> Option<ScalarMut<'_>>;

    /// The Reals from scalar `vr` to the end of its declaration, `None` if `vr` is not a
    /// Real.
    fn reals_mut(&mut self, vr: u32) -> Option<&mut [f64]>;

    /// Read the scalar with value reference `vr`.
    fn value(&mut self, vr: u32) -> Option<Value> {
        self.scalar_mut(vr).map(|s| s.get())
    }

    /// A fresh struct with every declared start value applied.
    fn with_start_values() -> Self {
        let mut v = Self::zeroed();
        let layout = Layout::new(Self::declarations());
        layout.apply_start(&mut v);
        v
    }
}

/// Flattened view of the declarations: one entry per value reference.
#[derive(Debug, Clone)]
pub struct Layout {
    pub decls: Vec<VarDecl>,
    /// `scalars[i] = (declaration index, element index)` of scalar index `i`.
    pub scalars: Vec<(usize, u32)>,
    /// First scalar index of each declaration.
    pub first: Vec<u32>,
    /// Per scalar index: `Some((min, max))` for a Real input (settable while stepping, not
    /// a tunable parameter), with the open bounds as infinities; `None` otherwise. What a
    /// master sets every communication step is checked against this one entry, not the
    /// full rules (whose messages explain a rejection).
    pub step_inputs: Vec<Option<(f64, f64)>>,
}

impl Layout {
    pub fn new(decls: Vec<VarDecl>) -> Self {
        let mut scalars = Vec::new();
        let mut first = Vec::with_capacity(decls.len());
        for (d, decl) in decls.iter().enumerate() {
            first.push(scalars.len() as u32);
            for e in 0..decl.len() {
                scalars.push((d, e));
            }
        }
        let step_inputs = scalars
            .iter()
            .map(|&(d, _)| {
                let decl = &decls[d];
                (decl.kind == VarKind::Real && decl.causality == Causality::Input).then(|| {
                    (
                        decl.min.unwrap_or(f64::NEG_INFINITY),
                        decl.max.unwrap_or(f64::INFINITY),
                    )
                })
            })
            .collect();
        Layout {
            decls,
            scalars,
            first,
            step_inputs,
        }
    }

    /// Declaration and element index of value reference `vr`.
    pub fn lookup(&self, vr: u32) -> Option<(&VarDecl, u32)> {
        let (d, e) = *self.scalars.get(vr as usize)?;
        Some((&self.decls[d], e))
    }

    /// Whether scalar `i` exists and is a `kind`.
    #[inline]
    pub fn is_kind(&self, i: u32, kind: VarKind) -> bool {
        matches!(self.scalars.get(i as usize), Some(&(d, _)) if self.decls[d].kind == kind)
    }

    /// Whether Real `x` may be set into scalar `i` while stepping without the full checks:
    /// `i` is a Real input and `x` is finite and in its range.
    #[inline]
    pub fn step_input_accepts(&self, i: u32, x: f64) -> bool {
        matches!(self.step_inputs.get(i as usize), Some(&Some((lo, hi)))
            if x.is_finite() && x >= lo && x <= hi)
    }

    /// First scalar index of declaration `decl_index`.
    pub fn first_vr(&self, decl_index: usize) -> u32 {
        self.first[decl_index]
    }

    /// Apply all start values to `vars` (others keep their current values).
    pub fn apply_start<V: Variables>(&self, vars: &mut V) {
        for (vr, &(d, e)) in self.scalars.iter().enumerate() {
            if let Some(start) = &self.decls[d].start {
                if let Some(slot) = vars.scalar_mut(vr as u32) {
                    slot.set(start.element(e as usize));
                }
            }
        }
    }

    /// Check the declarations against the FMI rules (the FMI 2.0 table, which FMI 3.0 keeps) (legal combinations, start values,
    /// ranges, dependencies). Returns every problem found.
    pub fn check(&self) -> Result<(), Vec<String>> {
        let mut errs = Vec::new();
        let mut names = std::collections::HashSet::new();
        for d in &self.decls {
            let n = d.name;
            if !names.insert(n) {
                errs.push(format!("variable '{n}' declared twice"));
            }
            if d.array == Some(0) {
                errs.push(format!("variable '{n}': array of length 0"));
            }
            let var = d.effective_variability();
            let init = d.effective_initial();
            use Causality as C;
            use Variability as V;
            let legal_cv = match d.causality {
                C::Parameter | C::CalculatedParameter => matches!(var, V::Fixed | V::Tunable),
                C::Input => matches!(var, V::Discrete | V::Continuous),
                C::Output => var != V::Fixed && var != V::Tunable,
                C::Local => true,
            };
            if !legal_cv {
                errs.push(format!(
                    "variable '{n}': causality {} with variability {} is not allowed",
                    d.causality.xml(),
                    var.xml()
                ));
            }
            if var == V::Continuous && d.kind != VarKind::Real {
                errs.push(format!(
                    "variable '{n}': only Real variables can be continuous"
                ));
            }
            if let Some(i) = d.initial {
                let legal = match (d.causality, var) {
                    (C::Input, _) => false,
                    (_, V::Constant) => i == Initial::Exact,
                    (C::Parameter, _) => i == Initial::Exact,
                    (C::CalculatedParameter, _) => i != Initial::Exact,
                    (C::Local, V::Fixed | V::Tunable) => i != Initial::Exact,
                    _ => true,
                };
                if !legal {
                    errs.push(format!(
                        "variable '{n}': initial {} is not allowed with causality {} / variability {}",
                        i.xml(),
                        d.causality.xml(),
                        var.xml()
                    ));
                }
            }
            let needs_start = d.causality == C::Input
                || matches!(init, Some(Initial::Exact) | Some(Initial::Approx));
            match (&d.start, needs_start) {
                (None, true) => errs.push(format!("variable '{n}' needs a start value")),
                (Some(_), false) => errs.push(format!(
                    "variable '{n}': a start value is not allowed with initial calculated"
                )),
                _ => {}
            }
            if let Some(s) = &d.start {
                if s.kind() != d.kind {
                    errs.push(format!("variable '{n}': start value of the wrong type"));
                } else if s.len() != 1 && s.len() != d.len() as usize {
                    errs.push(format!(
                        "variable '{n}': {} start values for {} elements",
                        s.len(),
                        d.len()
                    ));
                } else {
                    for e in 0..d.len() {
                        if let Err(m) = d.check_value(e, &s.element(e as usize)) {
                            errs.push(format!("start value: {m}"));
                        }
                    }
                }
            }
            if (d.min.is_some() || d.max.is_some())
                && !matches!(d.kind, VarKind::Real | VarKind::Integer)
            {
                errs.push(format!("variable '{n}': min/max only for Real and Integer"));
            }
            for b in [d.min, d.max].into_iter().flatten() {
                if !b.is_finite() {
                    errs.push(format!("variable '{n}': min/max must be finite"));
                }
            }
            if let (Some(lo), Some(hi)) = (d.min, d.max) {
                if lo > hi {
                    errs.push(format!("variable '{n}': min > max"));
                }
            }
            if d.unit.is_some() && d.kind != VarKind::Real {
                errs.push(format!("variable '{n}': only Real variables have a unit"));
            }
            if let Some(deps) = d.depends_on {
                if d.causality != C::Output {
                    errs.push(format!("variable '{n}': depends_on is only for outputs"));
                }
                for dep in deps {
                    match self.decls.iter().find(|x| x.name == *dep) {
                        Some(x) if x.causality == C::Input => {}
                        Some(_) => errs.push(format!(
                            "variable '{n}': depends_on '{dep}' which is not an input"
                        )),
                        None => errs.push(format!(
                            "variable '{n}': depends_on unknown variable '{dep}'"
                        )),
                    }
                }
            }
        }
        if errs.is_empty() {
            Ok(())
        } else {
            Err(errs)
        }
    }
}
