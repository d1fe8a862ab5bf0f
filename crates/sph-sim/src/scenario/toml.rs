//! Scenarios in TOML: parsing a (partial) document over a base, merging
//! keys given as tables, dotted pairs or `KEY=VALUE` assignments (unknown
//! keys and wrong types refused, naming the dotted key), and writing every
//! key back.

use std::collections::BTreeMap;
use std::path::Path;

use super::{
    InBandChoice, IntegratorChoice, KickModelChoice, ModelPreset, ModelSource, OverrunMode,
    Scenario, StallWheel,
};
use crate::error::{Error, Result};
use crate::names::parse_scheme;

/// String-valued keys with a fixed set of values.
const ENUM_KEYS: &[(&str, &[&str])] = &[
    (ModelPreset::KEY, &ModelPreset::NAMES),
    (ModelSource::KEY, &ModelSource::NAMES),
    (InBandChoice::KEY, &InBandChoice::NAMES),
    (KickModelChoice::KEY, &KickModelChoice::NAMES),
    (IntegratorChoice::KEY, &IntegratorChoice::NAMES),
    (StallWheel::KEY, &StallWheel::NAMES),
    (OverrunMode::KEY, &OverrunMode::NAMES),
];

impl Scenario {
    /// Parses a scenario file's text; missing keys come from `paper` (or
    /// from the built-in named by a top-level `base`). `name` defaults to
    /// the base's name.
    pub fn from_toml_str(text: &str) -> Result<Self> {
        Self::parse(text, "<string>", None)
    }

    /// Reads a scenario file; `name` defaults to the file stem.
    pub fn from_path(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        let stem = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "scenario".to_string());
        Self::parse(&text, &path.display().to_string(), Some(&stem))
    }

    fn parse(text: &str, origin: &str, default_name: Option<&str>) -> Result<Self> {
        let mut user: toml::Table =
            toml::from_str(text).map_err(|e| parse_error(&e, text, origin))?;
        let base = match user.remove("base") {
            None => Scenario::paper(),
            Some(toml::Value::String(b)) => Scenario::builtin(&b)
                .map_err(|_| Error::key("base", format!("unknown built-in scenario `{b}`")))?,
            Some(v) => {
                return Err(Error::key(
                    "base",
                    format!("expected a string, found {}", v.type_str()),
                ))
            }
        };
        let named = user.contains_key("name");
        let mut s = base.merged(&user)?;
        if !named {
            if let Some(n) = default_name {
                s.name = n.to_string();
            }
        }
        Ok(s)
    }

    /// This scenario with the keys of `table` (nested like the TOML file)
    /// replaced; checked and validated. `motor.saturation_v` is read as the
    /// old name of `motor.supply_v` (giving both is an error); keys that
    /// other keys imply (see [`MotorSpec`](super::MotorSpec)) may be given
    /// only with the value implied.
    pub fn merged(&self, table: &toml::Table) -> Result<Self> {
        let table = renamed_old_keys(table)?;
        let table = &table;
        let mut base = self.to_table()?;
        merge(&mut base, table, "")?;
        for (key, allowed) in ENUM_KEYS {
            if let Some(toml::Value::String(v)) = lookup(&base, key) {
                if !allowed.contains(&v.as_str()) {
                    return Err(Error::key(
                        *key,
                        format!("`{v}` is not one of {}", allowed.join(", ")),
                    ));
                }
            }
        }
        if let Some(toml::Value::String(v)) = lookup(&base, "controller.scheme") {
            parse_scheme(v)?;
        }
        let s = Scenario::from_table(base)?;
        // A key given by the user that another key implies must agree with it.
        for (key, implied, why) in [
            (
                "motor.rotor_inertia_kg_m2",
                s.motor.rotor_inertia_kg_m2,
                "derived from motor.a and motor.b: give the plant or the physical constants",
            ),
            (
                "motor.viscous_nm_s_per_rad",
                s.motor.viscous_nm_s_per_rad,
                "derived from motor.a and motor.b: give the plant or the physical constants",
            ),
        ] {
            if s.motor.a > 0.0 {
                check_implied(table, key, implied, why)?;
            }
        }
        if s.model.source == ModelSource::Physics {
            check_implied(
                table,
                "model.delay_s",
                s.motor.delay_s,
                "read only with model.source = \"identified\"; the delay is motor.delay_s",
            )?;
        }
        Ok(s)
    }

    /// The scenario a complete table (as [`Self::to_table`] gives) describes,
    /// normalised (the keys other keys imply written) and validated.
    pub(crate) fn from_table(table: toml::Table) -> Result<Self> {
        let mut s: Scenario = toml::Value::Table(table)
            .try_into()
            .map_err(|e: toml::de::Error| Error::key("scenario", one_line(e.message())))?;
        s.validate()?;
        s.normalise()?;
        s.validate()?;
        Ok(s)
    }

    /// Resolves `key` — a dotted key holding a number (`terrain.slope_deg`),
    /// or one element of a key holding numbers (`spread.delay_offset_s[2]`)
    /// — refusing unknown keys and keys that hold no number, naming the key.
    pub fn number_key(&self, key: &str) -> Result<NumberKey> {
        let (dotted, index) = match key.strip_suffix(']').and_then(|k| k.split_once('[')) {
            Some((k, i)) => {
                let i: usize = i
                    .parse()
                    .map_err(|_| Error::key(key, "expected KEY[INDEX] with a whole index"))?;
                (k, Some(i))
            }
            None => (key, None),
        };
        let path: Vec<String> = dotted.split('.').map(str::to_string).collect();
        if path.iter().any(String::is_empty) {
            return Err(Error::key(key, "empty key segment"));
        }
        let table = self.to_table()?;
        let value = lookup(&table, dotted).ok_or_else(|| Error::key(key, "unknown key"))?;
        let leaf = match (value, index) {
            (toml::Value::Array(a), Some(i)) => a.get(i).ok_or_else(|| {
                Error::key(key, format!("index {i} out of range ({} values)", a.len()))
            })?,
            (toml::Value::Array(a), None) => {
                return Err(Error::key(
                    key,
                    format!(
                        "holds {} values: name one of them, e.g. {dotted}[0]",
                        a.len()
                    ),
                ))
            }
            (v, Some(_)) => {
                return Err(Error::key(
                    key,
                    format!("holds {}, not an array", type_name(v)),
                ))
            }
            (v, None) => v,
        };
        let integer = match leaf {
            toml::Value::Float(_) => false,
            toml::Value::Integer(_) => true,
            v => {
                return Err(Error::key(
                    key,
                    format!("holds {}, not a number", type_name(v)),
                ))
            }
        };
        Ok(NumberKey {
            key: key.to_string(),
            path,
            index,
            integer,
        })
    }

    /// This scenario with the keys of the TOML file at `path` (a partial
    /// scenario such as the controller configuration `sph-sim identify
    /// --write-config` writes) replaced; checked and validated. The file
    /// may not name a `base`.
    pub fn with_file(&self, path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        let origin = path.display().to_string();
        let user: toml::Table =
            toml::from_str(&text).map_err(|e| parse_error(&e, &text, &origin))?;
        if user.contains_key("base") {
            return Err(Error::key(
                "base",
                format!("{origin}: a file applied with --config may not name a base"),
            ));
        }
        self.merged(&user)
    }

    /// This scenario with dotted keys replaced, e.g.
    /// `("terrain.slope_deg", 10.0.into())`. Checked and validated.
    pub fn with_overrides<'a, I>(&self, overrides: I) -> Result<Self>
    where
        I: IntoIterator<Item = (&'a str, toml::Value)>,
    {
        let mut t = toml::Table::new();
        for (key, value) in overrides {
            insert_dotted(&mut t, key, value)?;
        }
        self.merged(&t)
    }

    /// This scenario with `KEY=VALUE` assignments applied; the value is
    /// TOML (`10`, `"sp-pid"`, `[1, 1, 1, 1]`); a bare word is a string.
    pub fn with_assignments<S: AsRef<str>>(&self, assignments: &[S]) -> Result<Self> {
        let mut pairs: Vec<(String, toml::Value)> = Vec::new();
        for a in assignments {
            let a = a.as_ref();
            let (k, v) = a
                .split_once('=')
                .ok_or_else(|| Error::key(a, "expected KEY=VALUE"))?;
            let k = k.trim();
            let v = v.trim();
            let value = parse_value(v).unwrap_or_else(|| toml::Value::String(v.to_string()));
            pairs.push((k.to_string(), value));
        }
        self.with_overrides(pairs.iter().map(|(k, v)| (k.as_str(), v.clone())))
    }

    /// The scenario as a TOML document (every key), which
    /// [`from_toml_str`](Self::from_toml_str) reads back to an equal scenario.
    pub fn to_toml(&self) -> Result<String> {
        toml::to_string_pretty(self).map_err(|e| Error::key("scenario", one_line(&e.to_string())))
    }

    pub(crate) fn to_table(&self) -> Result<toml::Table> {
        // Written normalised, so that it reads back to the same values.
        let mut s = self.clone();
        if s.validate().is_ok() {
            s.normalise()?;
        }
        toml::Table::try_from(&s).map_err(|e| Error::key("scenario", one_line(&e.to_string())))
    }
}

/// Collapses a message onto one line.
/// A scenario key that holds a number, resolved by [`Scenario::number_key`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct NumberKey {
    key: String,
    path: Vec<String>,
    index: Option<usize>,
    integer: bool,
}

impl NumberKey {
    /// The key as given (`terrain.slope_deg`, `spread.delay_offset_s[2]`).
    pub fn key(&self) -> &str {
        &self.key
    }

    /// True if the key holds a whole number (`sim.substeps`, ...).
    pub fn is_integer(&self) -> bool {
        self.integer
    }

    /// Sets the key to `value` in a complete scenario table (an integer key
    /// takes `value` rounded to the nearest whole number).
    pub(crate) fn set(&self, table: &mut toml::Table, value: f64) {
        let v = if self.integer {
            toml::Value::Integer(value.round() as i64)
        } else {
            toml::Value::Float(value)
        };
        let mut cur = table;
        let (last, parents) = match self.path.split_last() {
            Some(x) => x,
            None => return,
        };
        for p in parents {
            cur = match cur.get_mut(p) {
                Some(toml::Value::Table(t)) => t,
                _ => return,
            };
        }
        match (cur.get_mut(last), self.index) {
            (Some(toml::Value::Array(a)), Some(i)) => {
                if let Some(x) = a.get_mut(i) {
                    *x = v;
                }
            }
            (Some(x), None) => *x = v,
            _ => {}
        }
    }
}

/// `table` with the old names of keys replaced by the current ones:
/// `motor.saturation_v` is `motor.supply_v`.
fn renamed_old_keys(table: &toml::Table) -> Result<toml::Table> {
    let mut t = table.clone();
    if let Some(toml::Value::Table(motor)) = t.get_mut("motor") {
        if let Some(v) = motor.remove("saturation_v") {
            if motor.contains_key("supply_v") {
                return Err(Error::key(
                    "motor.saturation_v",
                    "the old name of motor.supply_v: give one of them",
                ));
            }
            motor.insert("supply_v".to_string(), v);
        }
    }
    Ok(t)
}

/// Refuses `key` in the user's `table` unless its value is `implied`
/// (to 1e-12 relative: what a written scenario reads back as).
fn check_implied(table: &toml::Table, key: &str, implied: f64, why: &str) -> Result<()> {
    let given = match lookup(table, key) {
        Some(toml::Value::Float(x)) => *x,
        Some(toml::Value::Integer(i)) => *i as f64,
        _ => return Ok(()),
    };
    if (given - implied).abs() <= 1e-12 * implied.abs().max(f64::MIN_POSITIVE) {
        return Ok(());
    }
    Err(Error::key(
        key,
        format!("{why} (it is {implied}, got {given})"),
    ))
}

fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

fn parse_error(e: &toml::de::Error, text: &str, origin: &str) -> Error {
    let (line, column) = match e.span() {
        Some(span) => {
            let before = text.get(..span.start).unwrap_or(text);
            let line = before.matches('\n').count() + 1;
            let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
            (line, column)
        }
        None => (1, 1),
    };
    // An unknown-field error from serde never reaches here: the document is
    // parsed into a plain table first, and keys are checked by `merge`.
    Error::Parse {
        origin: origin.to_string(),
        line,
        column,
        message: one_line(e.message()),
    }
}

/// Parses a single TOML value (`10`, `"x"`, `[1, 2]`, `true`).
fn parse_value(v: &str) -> Option<toml::Value> {
    let doc = format!("v = {v}");
    let t: toml::Table = toml::from_str(&doc).ok()?;
    t.get("v").cloned()
}

fn insert_dotted(t: &mut toml::Table, key: &str, value: toml::Value) -> Result<()> {
    let parts: Vec<&str> = key.split('.').collect();
    if parts.iter().any(|p| p.is_empty()) {
        return Err(Error::key(key, "empty key segment"));
    }
    let mut cur = t;
    for p in &parts[..parts.len() - 1] {
        let entry = cur
            .entry(p.to_string())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        cur = match entry {
            toml::Value::Table(t) => t,
            _ => return Err(Error::key(key, "conflicting assignments")),
        };
    }
    cur.insert(parts[parts.len() - 1].to_string(), value);
    Ok(())
}

fn lookup<'a>(t: &'a toml::Table, key: &str) -> Option<&'a toml::Value> {
    let mut parts = key.split('.');
    let first = parts.next()?;
    let mut v = t.get(first)?;
    for p in parts {
        v = v.as_table()?.get(p)?;
    }
    Some(v)
}

/// Deep-merges `user` into `base`, refusing keys `base` lacks and values of
/// another type (integers are accepted for floats; arrays keep their length).
fn merge(base: &mut toml::Table, user: &toml::Table, prefix: &str) -> Result<()> {
    for (k, v) in user {
        let key = if prefix.is_empty() {
            k.clone()
        } else {
            format!("{prefix}.{k}")
        };
        let slot = base
            .get_mut(k)
            .ok_or_else(|| Error::key(&key, "unknown key"))?;
        match (slot, v) {
            (toml::Value::Table(b), toml::Value::Table(u)) => merge(b, u, &key)?,
            (toml::Value::Array(b), toml::Value::Array(u)) => {
                if b.len() != u.len() {
                    return Err(Error::key(
                        &key,
                        format!("expected {} values, found {}", b.len(), u.len()),
                    ));
                }
                for (i, (bs, us)) in b.iter_mut().zip(u).enumerate() {
                    *bs = coerce(bs, us, &format!("{key}[{i}]"))?;
                }
            }
            (slot, v) => *slot = coerce(slot, v, &key)?,
        }
    }
    Ok(())
}

/// `v` checked against the type of `like`.
fn coerce(like: &toml::Value, v: &toml::Value, key: &str) -> Result<toml::Value> {
    use toml::Value as V;
    Ok(match (like, v) {
        (V::Float(_), V::Float(x)) => V::Float(*x),
        (V::Float(_), V::Integer(i)) => V::Float(*i as f64),
        (V::Integer(_), V::Integer(i)) => {
            if *i < 0 || *i > u32::MAX as i64 {
                return Err(Error::key(
                    key,
                    format!("must be in [0, {}] (got {i})", u32::MAX),
                ));
            }
            V::Integer(*i)
        }
        (V::String(_), V::String(s)) => V::String(s.clone()),
        (V::Boolean(_), V::Boolean(b)) => V::Boolean(*b),
        (like, v) => {
            return Err(Error::key(
                key,
                format!("expected {}, found {}", type_name(like), type_name(v)),
            ))
        }
    })
}

fn type_name(v: &toml::Value) -> &'static str {
    match v {
        toml::Value::Float(_) => "a number",
        toml::Value::Integer(_) => "an integer",
        toml::Value::String(_) => "a string",
        toml::Value::Boolean(_) => "a boolean",
        toml::Value::Array(_) => "an array",
        toml::Value::Table(_) => "a table",
        toml::Value::Datetime(_) => "a date-time",
    }
}

/// All dotted keys of a scenario with their TOML values, for listing.
pub fn keys(s: &Scenario) -> Result<BTreeMap<String, toml::Value>> {
    fn walk(t: &toml::Table, prefix: &str, out: &mut BTreeMap<String, toml::Value>) {
        for (k, v) in t {
            let key = if prefix.is_empty() {
                k.clone()
            } else {
                format!("{prefix}.{k}")
            };
            match v {
                toml::Value::Table(t) => walk(t, &key, out),
                v => {
                    out.insert(key, v.clone());
                }
            }
        }
    }
    let mut out = BTreeMap::new();
    walk(&s.to_table()?, "", &mut out);
    Ok(out)
}
