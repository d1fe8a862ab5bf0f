//! The one definition of every name set sph-core has (schemes, in-band
//! rules, kick-model inputs, H discretisations, fault kinds, signal names)
//! and of the host crates' name sets: [`registry!`](crate::registry!) turns
//! a list of `Variant => "name"` pairs into `ALL`, `NAMES`, `KEY`, `index`,
//! `as_str`, `FromStr` and `Display`, so the CLI, the logs, the series, the
//! scenario files and the Python dicts all spell a name the same way.

/// Gives a fieldless enum its registry of names.
///
/// Three forms:
///
/// - `registry! { pub enum Name as "param" { Variant => "text", ... } }`
///   defines the enum itself, `#[non_exhaustive]` with sph-core's derives
///   (`Debug, Clone, Copy, PartialEq, Eq, Hash`, and `defmt::Format` under
///   the `defmt` feature): the form of sph-core's own name sets.
/// - `registry! { impl Name as "param" { Variant => "text", ... } }` for an
///   enum defined (and derived) by the caller; an unknown text is a
///   [`crate::Error`] naming `param` ([`crate::Reason::UnknownName`]).
/// - `registry! { impl Name as "key" { ... } unknown: ErrorType = make; }`
///   as the second form, with the caller's error: an unknown text `s` is
///   `Err(make("key", s, &Name::NAMES))`, `make` being any function or
///   non-capturing closure `(&'static str, &str, &'static [&'static str]) -> ErrorType`.
///   This is the form of the host crates, whose errors name the key and the
///   accepted spellings.
///
/// Every form gives, with `N` the number of names:
/// `ALL: [Name; N]` (declaration order), `NAMES: [&str; N]` (in the order
/// of `ALL`), `KEY` (the `param`), `index()` (the position in `ALL`),
/// `as_str()`, `FromStr` (exact spelling) and `Display` (`as_str`). The
/// names must be listed in the enum's declaration order: a list in another
/// order fails the build (`index` is the discriminant).
///
/// ```
/// use core::str::FromStr;
///
/// /// Where a run's log goes.
/// #[derive(Debug, Clone, Copy, PartialEq)]
/// enum LogSink {
///     /// Nowhere.
///     Off,
///     /// An MCAP file.
///     Mcap,
/// }
///
/// #[derive(Debug, PartialEq)]
/// struct BadKey(String);
///
/// sph_core::registry! {
///     impl LogSink as "log.sink" {
///         Off => "off",
///         Mcap => "mcap",
///     }
///     unknown: BadKey = |key, s, names: &[&str]| {
///         BadKey(format!("{key}: `{s}` is not one of {}", names.join(", ")))
///     };
/// }
///
/// assert_eq!(LogSink::NAMES, ["off", "mcap"]);
/// assert_eq!(LogSink::from_str("mcap"), Ok(LogSink::Mcap));
/// assert_eq!(LogSink::Mcap.index(), 1);
/// assert_eq!(
///     "csv".parse::<LogSink>(),
///     Err(BadKey("log.sink: `csv` is not one of off, mcap".into()))
/// );
/// ```
///
/// Names listed out of the declaration order do not build:
///
/// ```compile_fail
/// #[derive(Debug, Clone, Copy, PartialEq)]
/// enum Ab {
///     A,
///     B,
/// }
/// sph_core::registry! { impl Ab as "ab" { B => "b", A => "a" } }
/// ```
#[macro_export]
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

        $crate::registry! {
            impl $name as $param { $( $variant => $text, )+ }
        }
    };
    (
        impl $name:ident as $param:literal {
            $( $variant:ident => $text:literal ),+ $(,)?
        }
    ) => {
        $crate::registry! {
            impl $name as $param { $( $variant => $text, )+ }
            unknown: $crate::Error = |param, _text, _names| {
                $crate::Error::new(param, $crate::Reason::UnknownName, f64::NAN)
            };
        }
    };
    (
        impl $name:ident as $param:literal {
            $( $variant:ident => $text:literal ),+ $(,)?
        }
        unknown: $err:ty = $unknown:expr;
    ) => {
        impl $name {
            /// Every value, in declaration order.
            pub const ALL: [$name; [$($text),+].len()] = [$($name::$variant),+];

            /// Every name, in the order of [`Self::ALL`].
            pub const NAMES: [&'static str; [$($text),+].len()] = [$($text),+];

            /// The parameter (or key) an unknown name's error names.
            pub const KEY: &'static str = $param;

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

        // `index` is the discriminant: the names must follow the
        // declaration order.
        const _: () = {
            let mut i = 0;
            while i < $name::ALL.len() {
                assert!(
                    $name::ALL[i] as usize == i,
                    "registry!: list the names in the enum's declaration order"
                );
                i += 1;
            }
        };

        impl ::core::str::FromStr for $name {
            type Err = $err;

            /// The value called `s` (exact spelling of [`Self::as_str`]).
            fn from_str(s: &str) -> ::core::result::Result<Self, $err> {
                match s {
                    $( $text => Ok($name::$variant), )+
                    _ => {
                        let unknown: fn(&'static str, &str, &'static [&'static str]) -> $err =
                            $unknown;
                        Err(unknown($param, s, &$name::NAMES))
                    }
                }
            }
        }

        impl ::core::fmt::Display for $name {
            fn fmt(&self, f: &mut ::core::fmt::Formatter<'_>) -> ::core::fmt::Result {
                f.write_str(self.as_str())
            }
        }
    };
}

#[cfg(test)]
mod tests {
    use crate::{Error, Reason};

    /// A name set defined by its caller, with sph-core's error.
    #[derive(Debug, Clone, Copy, PartialEq)]
    enum Wheel {
        Front,
        Back,
    }

    crate::registry! {
        impl Wheel as "wheel" {
            Front => "front",
            Back => "back",
        }
    }

    #[test]
    fn a_callers_enum_gets_the_registry_and_the_core_error() {
        assert_eq!(Wheel::ALL, [Wheel::Front, Wheel::Back]);
        assert_eq!(Wheel::NAMES, ["front", "back"]);
        assert_eq!((Wheel::KEY, Wheel::Back.index()), ("wheel", 1));
        for w in Wheel::ALL {
            assert_eq!(w.as_str().parse::<Wheel>(), Ok(w));
        }
        let e: Error = "side".parse::<Wheel>().unwrap_err();
        assert_eq!((e.param, e.reason), ("wheel", Reason::UnknownName));
        assert!(e.value.is_nan());
    }
}
