//! The one definition of every name set sph-core has (schemes, in-band
//! rules, H discretisations, fault kinds, signal names): [`registry!`]
//! turns a list of `Variant => "name"` pairs into a `#[non_exhaustive]`
//! enum with `ALL`, `NAMES`, `as_str`, `FromStr` and `Display`, so the CLI,
//! the logs, the series and the Python dicts all spell a name the same way.

/// Defines a registry enum: `pub enum Name as "param" { Variant => "text", ... }`.
/// `param` names the parameter in the [`crate::Error`] an unknown text gives
/// (reason [`crate::Reason::UnknownName`]).
macro_rules! registry {
    (
        $(#[$meta:meta])*
        pub enum $name:ident as $param:literal {
            $( $(#[$vmeta:meta])* $variant:ident => $text:literal, )+
        }
    ) => {
        $(#[$meta])*
        #[non_exhaustive]
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
        #[cfg_attr(feature = "defmt", derive(defmt::Format))]
        pub enum $name {
            $( $(#[$vmeta])* $variant, )+
        }

        impl $name {
            /// Every value, in declaration order.
            pub const ALL: [$name; [$($text),+].len()] = [$($name::$variant),+];

            /// Every name, in the order of [`Self::ALL`].
            pub const NAMES: [&'static str; [$($text),+].len()] = [$($text),+];

            /// The position in [`Self::ALL`] (the C API's and the log's
            /// codes are built on it).
            pub const fn index(self) -> usize {
                self as usize
            }

            /// The name, as the CLI, the logs and Python spell it.
            pub const fn as_str(self) -> &'static str {
                match self {
                    $( $name::$variant => $text, )+
                }
            }
        }

        impl core::str::FromStr for $name {
            type Err = $crate::Error;

            /// The value called `s` (exact spelling of [`Self::as_str`]).
            fn from_str(s: &str) -> $crate::Result<Self> {
                match s {
                    $( $text => Ok($name::$variant), )+
                    _ => Err($crate::Error::new(
                        $param,
                        $crate::Reason::UnknownName,
                        f64::NAN,
                    )),
                }
            }
        }

        impl core::fmt::Display for $name {
            fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
                f.write_str(self.as_str())
            }
        }
    };
}
pub(crate) use registry;
