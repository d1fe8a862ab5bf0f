//! The name sets sph-sim uses, each defined once: wheels, what drove a run
//! ([`Run`]: a scheme of sph-core's [`SchemeName`] registry, or the
//! open-loop step tests) and how a scheme's name is read
//! ([`parse_scheme`]), and the error of an unknown spelling of the
//! scenario's own choices (`friction.in_band`, `controller.model`,
//! `model.source`, ...), whose `as_str`, `FromStr` and `ALL` come from
//! `sph_core::registry!`.
//!
//! The CLI, the logs, the series, the sweep and the Python bindings spell
//! these names through this module only.

use sph_core::SchemeName;

use crate::error::{Error, Result};

/// Wheel (and motor) names, in sph's order: front-left, front-right,
/// back-left, back-right (paper eq. 2).
pub const WHEEL_NAMES: [&str; 4] = ["fl", "fr", "bl", "br"];

/// The name under which an open-loop (`excitation.enabled`) run is
/// reported and logged (`/open-loop/...` topics): [`Run::OpenLoop`].
pub const OPEN_LOOP: &str = "open-loop";

/// What drove a run: one of sph-core's control schemes
/// ([`SchemeName`], `sp`, `sp-h`, `sp-pid`, ...) in closed loop, or no
/// controller at all (the open-loop step tests of `excitation.enabled`).
/// Metrics, logs and sweep tables name a run by it; its text
/// ([`Run::as_str`]) is the scheme's name or [`OPEN_LOOP`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Run {
    /// The open-loop step tests, no controller.
    OpenLoop,
    /// A closed-loop run of this scheme.
    Scheme(SchemeName),
}

impl Run {
    /// The name metrics, logs and topics spell: the scheme's, or [`OPEN_LOOP`].
    pub const fn as_str(self) -> &'static str {
        match self {
            Run::OpenLoop => OPEN_LOOP,
            Run::Scheme(s) => s.as_str(),
        }
    }

    /// The scheme of a closed-loop run; `None` for the open-loop run.
    pub const fn scheme(self) -> Option<SchemeName> {
        match self {
            Run::OpenLoop => None,
            Run::Scheme(s) => Some(s),
        }
    }
}

impl From<SchemeName> for Run {
    fn from(s: SchemeName) -> Self {
        Run::Scheme(s)
    }
}

impl core::fmt::Display for Run {
    /// The name, padded as the format asks (`{:<10}` in a table).
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.pad(self.as_str())
    }
}

impl core::str::FromStr for Run {
    type Err = Error;

    /// [`OPEN_LOOP`] or a scheme's name; anything else is
    /// [`Error::UnknownScheme`].
    fn from_str(s: &str) -> Result<Self> {
        if s == OPEN_LOOP {
            Ok(Run::OpenLoop)
        } else {
            parse_scheme(s).map(Run::Scheme)
        }
    }
}

/// The scheme called `name`, or [`Error::UnknownScheme`] naming the known
/// ones: how the edges (scenario TOML, CLI, Python) read a scheme's name.
pub fn parse_scheme(name: &str) -> Result<SchemeName> {
    name.parse().map_err(|_| Error::UnknownScheme {
        name: name.to_string(),
        known: SchemeName::NAMES.join(", "),
    })
}

impl serde::Serialize for Run {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        s.serialize_str(self.as_str())
    }
}

impl<'de> serde::Deserialize<'de> for Run {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        let text = String::deserialize(d)?;
        text.parse().map_err(serde::de::Error::custom)
    }
}

/// Serde for a [`SchemeName`] field as its name (`#[serde(with = ...)]`):
/// JSON and TOML spell schemes as text.
pub mod scheme_text {
    use serde::{Deserialize, Deserializer, Serializer};
    use sph_core::SchemeName;

    /// Writes the scheme's name.
    pub fn serialize<S: Serializer>(v: &SchemeName, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(v.as_str())
    }

    /// Reads a scheme's name; an unknown one is an error naming the known ones.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<SchemeName, D::Error> {
        let text = String::deserialize(d)?;
        super::parse_scheme(&text).map_err(serde::de::Error::custom)
    }
}

/// Serde for a list of [`SchemeName`]s as their names (`#[serde(with = ...)]`).
pub mod schemes_text {
    use serde::{Deserialize, Deserializer, Serializer};
    use sph_core::SchemeName;

    /// Writes the schemes' names, in order.
    pub fn serialize<S: Serializer>(v: &[SchemeName], s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq(v.iter().map(|n| n.as_str()))
    }

    /// Reads a list of schemes' names; an unknown one is an error naming the known ones.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<SchemeName>, D::Error> {
        let text = Vec::<String>::deserialize(d)?;
        text.iter()
            .map(|t| super::parse_scheme(t).map_err(serde::de::Error::custom))
            .collect()
    }
}

/// The error of an unknown spelling `s` of a scenario value given under
/// the dotted `key`: names the key and the accepted spellings. The
/// scenario's name sets (`sph_core::registry!`) build their `FromStr` on it.
pub(crate) fn unknown_name(key: &'static str, s: &str, names: &'static [&'static str]) -> Error {
    Error::key(key, format!("`{s}` is not one of {}", names.join(", ")))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn runs_are_spelled_as_their_scheme_or_open_loop() {
        for n in SchemeName::ALL {
            let r = Run::Scheme(n);
            assert_eq!(r.as_str(), n.as_str());
            assert_eq!(r.as_str().parse::<Run>().unwrap(), r);
            assert_eq!(r.scheme(), Some(n));
        }
        assert_eq!(OPEN_LOOP.parse::<Run>().unwrap(), Run::OpenLoop);
        assert_eq!(Run::OpenLoop.scheme(), None);
        let json = serde_json::to_string(&Run::Scheme(SchemeName::SpPid)).unwrap();
        assert_eq!(json, "\"sp-pid\"");
        assert_eq!(
            serde_json::from_str::<Run>("\"open-loop\"").unwrap(),
            Run::OpenLoop
        );
    }

    #[test]
    fn unknown_schemes_name_the_known_ones() {
        assert_eq!(parse_scheme("sp-h").unwrap(), SchemeName::SpH);
        let e = parse_scheme("pid").unwrap_err();
        assert!(e.to_string().contains("unknown scheme `pid`"), "{e}");
        assert!(e.to_string().contains("sp-h"), "{e}");
        assert!(e.is_input_error());
        let e = "pid".parse::<Run>().unwrap_err();
        assert!(e.to_string().contains("unknown scheme `pid`"), "{e}");
        assert!(serde_json::from_str::<Run>("\"pid\"").is_err());
    }
}
