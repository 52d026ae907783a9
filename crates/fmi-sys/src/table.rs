//! `function_table!`: a struct of FMI function pointers and, with the feature `loader`, its
//! resolution from a shared library by symbol name.

/// `function_table!(Name { field: "symbol" => Type, ... })` defines `Name` with one function
/// pointer per entry, `Name::SYMBOLS` and (feature `loader`) `Name::load`.
macro_rules! function_table {
    ($(#[$m:meta])* $name:ident { $($field:ident : $sym:literal => $ty:ty),* $(,)? }) => {
        $(#[$m])*
        #[derive(Clone, Copy)]
        pub struct $name {
            $(pub $field: $ty,)*
        }

        impl $name {
            /// Every symbol of the table, in declaration order.
            pub const SYMBOLS: &'static [&'static str] = &[$($sym),*];

            /// Resolves every function of the table from `lib`; a missing one is an error
            /// naming its symbol.
            ///
            /// # Safety
            /// `lib` must be an FMU library whose exported symbols of these names have the
            /// C signatures of the standard (the types of the fields).
            #[cfg(feature = "loader")]
            pub unsafe fn load(lib: &libloading::Library) -> Result<Self, String> {
                Ok($name {
                    $($field: {
                        // SAFETY: by the caller's contract the symbol has the field's type.
                        let s: libloading::Symbol<'_, $ty> =
                            unsafe { lib.get(concat!($sym, "\0").as_bytes()) }
                                .map_err(|e| format!("the library does not export {}: {e}", $sym))?;
                        *s
                    },)*
                })
            }
        }
    };
}

pub(crate) use function_table;
