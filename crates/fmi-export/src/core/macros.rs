//! The declarative `variables!` macro and its helpers.

/// Declare the FMU variables of a model **once**; generates a plain struct with typed,
/// public fields and an implementation of [`Variables`](crate::Variables) (value references,
/// start values, metadata for get/set checks and the model description).
///
/// ```
/// rijke_fmi_export::variables! {
///     /// Variables of the plant.
///     pub struct PlantVars {
///         /// Speaker voltages.
///         v_act: [Real; 6] { causality: input, unit: "V", start: 0.0, description: "Speaker voltage" },
///         p_mic: [Real; 12] { causality: output, unit: "Pa", description: "Microphone pressure", depends_on: [] },
///         hot: Boolean { causality: parameter, variability: fixed, start: true, description: "Heating grids on" },
///         T_us: Real { causality: parameter, unit: "K", start: 296.0, min: 1.0, max: 2000.0, description: "Upstream temperature" },
///         t_on: Real { causality: parameter, variability: tunable, unit: "s", start: 0.0 },
///         noise_seed: Integer { causality: parameter, start: 1, min: 0 },
///         steps: Integer { causality: output, variability: discrete, depends_on: [] },
///         tag: String { causality: parameter, start: "a" },
///     }
/// }
/// let v: PlantVars = rijke_fmi_export::Variables::with_start_values();
/// assert_eq!(v.v_act.len(), 6);
/// assert!(v.hot);
/// assert_eq!(v.T_us, 296.0);
/// ```
///
/// Types: `Real` (`f64`), `Integer` (`i32`), `Boolean` (`bool`), `String` (`String`), and
/// fixed arrays `[Real; N]` etc. Attributes (any order, all optional except where FMI needs
/// them): `causality: parameter | calculated_parameter | input | output | local` (default
/// local), `variability: constant | fixed | tunable | discrete | continuous` (default: fixed
/// for parameters, continuous for Real, discrete otherwise), `initial: exact | approx |
/// calculated` (default derived by the FMI 2.0 rules), `start: expr` (a scalar broadcast to all
/// elements, or an array with one value per element), `unit: "V"`, `min: expr`, `max: expr`,
/// `description: "..."`, `depends_on: [input_a, input_b]` (outputs only; `[]` = depends on
/// nothing, omitted = depends on all inputs). Array elements are exposed as `name[1]` ..
/// `name[N]`.
///
/// Mistakes are compile errors, e.g. an unknown attribute or an Integer start on a Real:
///
/// ```compile_fail
/// rijke_fmi_export::variables! { struct V { x: Real { causality: input, strat: 0.0 } } }
/// ```
///
/// ```compile_fail
/// rijke_fmi_export::variables! { struct V { x: Real { causality: input, start: 1 } } }
/// ```
///
/// Inconsistent combinations (a start value on a calculated output, a missing start on an
/// input, an undefined unit, `depends_on` naming a non-input...) are reported by
/// [`check_model`](crate::check_model) and at instantiation.
#[macro_export]
macro_rules! variables {
    (
        $(#[$smeta:meta])*
        $vis:vis struct $name:ident {
            $(
                $(#[$fmeta:meta])*
                $field:ident : $ty:tt { $($attrs:tt)* }
            ),* $(,)?
        }
    ) => {
        $(#[$smeta])*
        #[allow(non_snake_case)]
        #[derive(Debug, Clone, PartialEq)]
        $vis struct $name {
            $(
                $(#[$fmeta])*
                pub $field: $crate::__fmi_rust_ty!($ty),
            )*
        }

        impl $crate::Variables for $name {
            fn declarations() -> ::std::vec::Vec<$crate::VarDecl> {
                ::std::vec![
                    $(
                        $crate::__fmi_attrs!(
                            $ty;
                            $crate::VarDecl::new(
                                ::core::stringify!($field),
                                $crate::__fmi_kind!($ty),
                                $crate::__fmi_dims!($ty),
                            );
                            $($attrs)*
                        )
                    ),*
                ]
            }

            fn zeroed() -> Self {
                Self {
                    $(
                        $field: <$crate::__fmi_rust_ty!($ty) as $crate::VarSlot>::zeroed(),
                    )*
                }
            }

            #[allow(unused_assignments, unused_mut)]
            fn scalar_mut(&mut self, vr: u32) -> ::core::option::Option<$crate::ScalarMut<'_>> {
                $crate::__fmi_by_vr!(self, vr, scalar_mut, $($field: $ty),*)
            }

            #[allow(unused_assignments, unused_mut)]
            fn reals_mut(&mut self, vr: u32) -> ::core::option::Option<&mut [f64]> {
                $crate::__fmi_by_vr!(self, vr, reals_mut, $($field: $ty),*)
            }
        }
    };
}

/// `VarSlot::$method` of the field that holds value reference `vr` (its element index
/// within the field), `None` past the last field.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi_by_vr {
    ($self:ident, $vr:ident, $method:ident, $($field:ident : $ty:tt),*) => {{
        let mut base: u32 = 0;
        $(
            let len = <$crate::__fmi_rust_ty!($ty) as $crate::VarSlot>::LEN;
            if $vr >= base && $vr - base < len {
                return $crate::VarSlot::$method(&mut $self.$field, ($vr - base) as usize);
            }
            base += len;
        )*
        ::core::option::Option::None
    }};
}

#[doc(hidden)]
#[macro_export]
macro_rules! __fmi_rust_ty {
    (Real) => {
        f64
    };
    (Integer) => {
        i32
    };
    (Boolean) => {
        bool
    };
    (String) => {
        ::std::string::String
    };
    ([Real; $n:expr]) => {
        [f64; $n]
    };
    ([Integer; $n:expr]) => {
        [i32; $n]
    };
    ([Boolean; $n:expr]) => {
        [bool; $n]
    };
    ([String; $n:expr]) => {
        [::std::string::String; $n]
    };
    ($other:tt) => {
        ::core::compile_error!(::core::concat!(
            "unknown FMI type `",
            ::core::stringify!($other),
            "` (use Real, Integer, Boolean, String or [T; N])"
        ))
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __fmi_kind {
    (Real) => {
        $crate::VarKind::Real
    };
    (Integer) => {
        $crate::VarKind::Integer
    };
    (Boolean) => {
        $crate::VarKind::Boolean
    };
    (String) => {
        $crate::VarKind::String
    };
    ([$k:ident; $n:expr]) => {
        $crate::__fmi_kind!($k)
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __fmi_dims {
    ($k:ident) => {
        ::core::option::Option::None
    };
    ([$k:ident; $n:expr]) => {
        ::core::option::Option::Some(($n) as u32)
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __fmi_start {
    (Real, $v:expr) => {
        $crate::core::vars::real_start($v)
    };
    (Integer, $v:expr) => {
        $crate::core::vars::integer_start($v)
    };
    (Boolean, $v:expr) => {
        $crate::core::vars::boolean_start($v)
    };
    (String, $v:expr) => {
        $crate::core::vars::string_start($v)
    };
    ([$k:ident; $n:expr], $v:expr) => {
        $crate::__fmi_start!($k, $v)
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __fmi_causality {
    (parameter) => {
        $crate::Causality::Parameter
    };
    (calculated_parameter) => {
        $crate::Causality::CalculatedParameter
    };
    (calculatedParameter) => {
        $crate::Causality::CalculatedParameter
    };
    (input) => {
        $crate::Causality::Input
    };
    (output) => {
        $crate::Causality::Output
    };
    (local) => {
        $crate::Causality::Local
    };
    ($o:ident) => {
        ::core::compile_error!(::core::concat!(
            "unknown causality `",
            ::core::stringify!($o),
            "`"
        ))
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __fmi_variability {
    (constant) => {
        $crate::Variability::Constant
    };
    (fixed) => {
        $crate::Variability::Fixed
    };
    (tunable) => {
        $crate::Variability::Tunable
    };
    (discrete) => {
        $crate::Variability::Discrete
    };
    (continuous) => {
        $crate::Variability::Continuous
    };
    ($o:ident) => {
        ::core::compile_error!(::core::concat!(
            "unknown variability `",
            ::core::stringify!($o),
            "`"
        ))
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __fmi_initial {
    (exact) => {
        $crate::Initial::Exact
    };
    (approx) => {
        $crate::Initial::Approx
    };
    (calculated) => {
        $crate::Initial::Calculated
    };
    ($o:ident) => {
        ::core::compile_error!(::core::concat!(
            "unknown initial `",
            ::core::stringify!($o),
            "`"
        ))
    };
}

/// TT muncher turning `key: value, ...` into builder calls on a `VarDecl`.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi_attrs {
    ($ty:tt; $d:expr; ) => { $d };
    ($ty:tt; $d:expr; causality : $c:ident $(, $($rest:tt)*)?) => {
        $crate::__fmi_attrs!($ty; $d.causality($crate::__fmi_causality!($c)); $($($rest)*)?)
    };
    ($ty:tt; $d:expr; variability : $c:ident $(, $($rest:tt)*)?) => {
        $crate::__fmi_attrs!($ty; $d.variability($crate::__fmi_variability!($c)); $($($rest)*)?)
    };
    ($ty:tt; $d:expr; initial : $c:ident $(, $($rest:tt)*)?) => {
        $crate::__fmi_attrs!($ty; $d.initial($crate::__fmi_initial!($c)); $($($rest)*)?)
    };
    ($ty:tt; $d:expr; depends_on : [$($dep:ident),* $(,)?] $(, $($rest:tt)*)?) => {
        $crate::__fmi_attrs!($ty; $d.depends_on(&[$(::core::stringify!($dep)),*]); $($($rest)*)?)
    };
    ($ty:tt; $d:expr; start : $v:expr $(, $($rest:tt)*)?) => {
        $crate::__fmi_attrs!($ty; $d.start($crate::__fmi_start!($ty, $v)); $($($rest)*)?)
    };
    ($ty:tt; $d:expr; unit : $v:expr $(, $($rest:tt)*)?) => {
        $crate::__fmi_attrs!($ty; $d.unit($v); $($($rest)*)?)
    };
    ($ty:tt; $d:expr; min : $v:expr $(, $($rest:tt)*)?) => {
        $crate::__fmi_attrs!($ty; $d.min(($v) as f64); $($($rest)*)?)
    };
    ($ty:tt; $d:expr; max : $v:expr $(, $($rest:tt)*)?) => {
        $crate::__fmi_attrs!($ty; $d.max(($v) as f64); $($($rest)*)?)
    };
    ($ty:tt; $d:expr; description : $v:expr $(, $($rest:tt)*)?) => {
        $crate::__fmi_attrs!($ty; $d.description($v); $($($rest)*)?)
    };
    ($ty:tt; $d:expr; $key:ident $($rest:tt)*) => {
        ::core::compile_error!(::core::concat!(
            "unknown variable attribute `", ::core::stringify!($key),
            "` (expected causality, variability, initial, start, unit, min, max, description, depends_on)"
        ))
    };
}
