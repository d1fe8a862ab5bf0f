//! The name sets sph-sim uses, each defined once: wheels, the control
//! schemes and the friction compensator's in-band rules (sph-core's), the
//! open-loop run's scheme name, and the error of an unknown spelling of
//! the scenario's own choices (`friction.in_band`, `controller.model`,
//! `model.source`, ...), whose `as_str`, `FromStr` and `ALL` come from
//! `sph_core::registry!`.
//!
//! The CLI, the logs, the series, the sweep and the Python bindings spell
//! these names through this module only.

use sph_core::InBand;

use crate::error::{Error, Result};

/// Wheel (and motor) names, in sph's order: front-left, front-right,
/// back-left, back-right (paper eq. 2).
pub const WHEEL_NAMES: [&str; 4] = ["fl", "fr", "bl", "br"];

/// Scheme name under which an open-loop (`excitation.enabled`) run is
/// reported and logged (`/open-loop/...` topics).
pub const OPEN_LOOP: &str = "open-loop";

/// The control schemes sph-core builds by name (`sp`, `sp-h`, `sp-pid`, ...).
pub fn scheme_names() -> &'static [&'static str] {
    sph_core::SCHEME_NAMES
}

/// `name` if it is one of [`scheme_names`], else [`Error::UnknownScheme`].
pub fn check_scheme(name: &str) -> Result<&str> {
    if scheme_names().contains(&name) {
        Ok(name)
    } else {
        Err(Error::UnknownScheme {
            name: name.to_string(),
            known: scheme_names().join(", "),
        })
    }
}

/// The spelling of an in-band rule of sph-core's compensator (`zero`,
/// `hold-last`, `hold-load`, `hold-load-pulse`), as scenarios, metrics and logs write it.
pub fn in_band_str(rule: InBand) -> &'static str {
    rule.as_str()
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
    fn every_in_band_rule_has_a_distinct_spelling() {
        let names: Vec<&str> = InBand::ALL.iter().map(|r| in_band_str(*r)).collect();
        assert_eq!(names, ["zero", "hold-last", "hold-load", "hold-load-pulse"]);
    }

    #[test]
    fn unknown_schemes_name_the_known_ones() {
        assert_eq!(check_scheme("sp-h").unwrap(), "sp-h");
        let e = check_scheme("pid").unwrap_err();
        assert!(e.to_string().contains("unknown scheme `pid`"), "{e}");
        assert!(e.to_string().contains("sp-h"), "{e}");
    }
}
