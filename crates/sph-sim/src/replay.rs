//! The `sph-sim run` command line that replays one run of a sweep or of the
//! envelope: the scenario the sweep started from (its argument, `--config`
//! files and `--set` assignments, as given), the scheme, and one `--set`
//! per key the sweep drew, with the value that run drew. Each word is quoted
//! for a POSIX shell where it needs it, so the line pasted into `sh` or
//! `bash` runs exactly that run.
//!
//! ```
//! use sph_sim::replay::{sweep_assignments, RunSource};
//! use sph_sim::sweep::{Range, SweepSpec, Vary};
//! use sph_sim::{Scenario, SchemeName};
//! let mut spec = SweepSpec::new(Scenario::paper(), 2);
//! spec.vary.push(Vary { key: "terrain.slope_deg".into(), range: Range::new(0.0, 10.0) });
//! let keys = sweep_assignments(&spec, 1).unwrap();
//! let line = RunSource::new("paper").line(SchemeName::SpH, &keys);
//! assert!(line.starts_with("sph-sim run paper --scheme sp-h --set terrain.slope_deg="));
//! ```

use sph_core::SchemeName;
use std::path::PathBuf;

use crate::error::Result;
use crate::scenario::keys;
use crate::sweep::{SweepSpec, SCALE_KEYS};

/// `s` as one word of a POSIX shell: as it is when every character is
/// plain (letters, digits and `-_./=:,+@%`), else in single quotes (a
/// quote inside as `'\''`). Glob characters (`*?[]`), spaces, `$`, quotes
/// and the empty string are quoted.
pub fn shell_word(s: &str) -> String {
    let plain = s
        .chars()
        .all(|c| c.is_ascii_alphanumeric() || "-_./=:,+@%".contains(c));
    if plain && !s.is_empty() {
        s.to_string()
    } else {
        format!("'{}'", s.replace('\'', "'\\''"))
    }
}

/// What a replayed run starts from, as `sph-sim run` takes it: the scenario
/// (a built-in name or a TOML file), partial files applied over it
/// (`--config`, in order) and assignments (`--set KEY=VALUE`, in order).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RunSource {
    /// The scenario argument: a built-in name or a TOML path.
    pub scenario: String,
    /// `--config` files, in order.
    pub config: Vec<PathBuf>,
    /// `--set KEY=VALUE` assignments, in order.
    pub set: Vec<String>,
}

impl RunSource {
    /// The scenario `scenario` (a built-in name or a TOML path) as it is.
    pub fn new(scenario: &str) -> Self {
        RunSource {
            scenario: scenario.to_string(),
            ..RunSource::default()
        }
    }

    /// `sph-sim run SCENARIO [--config FILE]... [--set KEY=VALUE]...
    /// --scheme SCHEME [--set ASSIGNMENT]...`: the source, then `scheme`,
    /// then `assignments` (`KEY=VALUE`, e.g. from [`sweep_assignments`]),
    /// every word quoted as [`shell_word`] does.
    pub fn line(&self, scheme: SchemeName, assignments: &[String]) -> String {
        let mut w = vec![
            "sph-sim".to_string(),
            "run".to_string(),
            shell_word(&self.scenario),
        ];
        for c in &self.config {
            w.push("--config".into());
            w.push(shell_word(&c.display().to_string()));
        }
        for s in &self.set {
            w.push("--set".into());
            w.push(shell_word(s));
        }
        w.push("--scheme".into());
        w.push(shell_word(scheme.as_str()));
        for a in assignments {
            w.push("--set".into());
            w.push(shell_word(a));
        }
        w.join(" ")
    }
}

/// The `KEY=VALUE` assignments that turn `spec`'s scenario into run `run`
/// exactly as the sweep builds it ([`SweepSpec::scenario`]): every key the
/// sweep draws, in the order slope, payload, the five per-motor scales
/// (with a motor spread), the delay offsets (with a delay spread), then the
/// `vary` keys in their order (an element key such as
/// `spread.delay_offset_s[1]` as its whole array, once). Values are TOML,
/// as `--set` reads them.
pub fn sweep_assignments(spec: &SweepSpec, run: usize) -> Result<Vec<String>> {
    let s = spec.scenario(run)?;
    let values = keys(&s)?;
    let mut names: Vec<String> = Vec::new();
    if spec.slope_deg.is_some() {
        names.push("terrain.slope_deg".into());
    }
    if spec.payload_kg.is_some() {
        names.push("robot.payload_kg".into());
    }
    if spec.motor_spread > 0.0 {
        names.extend(SCALE_KEYS.iter().map(|k| format!("spread.{k}")));
    }
    if spec.delay_spread_s > 0.0 {
        names.push("spread.delay_offset_s".into());
    }
    for v in &spec.vary {
        names.push(v.key.split('[').next().unwrap_or_default().to_string());
    }
    let mut out: Vec<String> = Vec::with_capacity(names.len());
    let mut done: Vec<&str> = Vec::with_capacity(names.len());
    for n in &names {
        if done.contains(&n.as_str()) {
            continue;
        }
        done.push(n);
        if let Some(v) = values.get(n) {
            out.push(format!("{n}={v}"));
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plain_words_stay_and_the_rest_is_quoted() {
        assert_eq!(shell_word("terrain.slope_deg=1.5"), "terrain.slope_deg=1.5");
        assert_eq!(shell_word(""), "''");
        assert_eq!(shell_word("a b"), "'a b'");
        assert_eq!(shell_word("x=[1, 2]"), "'x=[1, 2]'");
        assert_eq!(shell_word("x=[1,2]"), "'x=[1,2]'");
        assert_eq!(shell_word("it's"), "'it'\\''s'");
    }
}
