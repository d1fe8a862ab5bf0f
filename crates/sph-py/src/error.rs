//! The one error mapping of the bindings: one Rust error type,
//! [`BindError`], and one place, `From<BindError> for PyErr`, that turns it
//! into a Python exception:
//!
//! - a refused value: `sph.ParameterError` (a `ValueError`) with `param`
//!   (the argument or scenario key named at the start of the message),
//!   `reason` and `value` (the value given: a float, or the string for
//!   name arguments);
//! - a wrong type: `TypeError` naming the argument and the type expected
//!   (its `param` attribute names the argument too);
//! - an unknown keyword: `TypeError` listing the accepted keywords;
//! - a file that cannot be read or written: `OSError`
//!   (`FileNotFoundError`, `PermissionError`);
//! - a value that is not a parameter (a file that is not an sph log, a run
//!   that cannot continue, a step that would overflow): `ValueError`;
//! - a broken invariant of the bindings themselves: `RuntimeError`.
//!
//! sph-core's, sph-sim's and the identification's errors convert into it
//! here too (`From` for each), renaming core parameter names to the Python
//! spelling ([`RENAMES`]).

use pyo3::exceptions::{
    PyFileNotFoundError, PyOSError, PyPermissionError, PyRuntimeError, PyTypeError, PyValueError,
};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use sph_design::identify::IdentifyError;

pyo3::create_exception!(
    sph,
    ParameterError,
    PyValueError,
    "A parameter was refused. A ValueError; `param` names the parameter as \
     the message does (the Python argument, or the dotted scenario key), \
     `reason` says why, `value` is the offending value (a float, or the \
     string given for a name argument; NaN when there is no single value)."
);

/// The offending value of a refused parameter.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Value {
    /// A number.
    Num(f64),
    /// A string (names of rules, schemes, shapes...).
    Text(String),
}

impl From<f64> for Value {
    fn from(x: f64) -> Self {
        Value::Num(x)
    }
}

impl From<&str> for Value {
    fn from(s: &str) -> Self {
        Value::Text(s.to_string())
    }
}

impl From<String> for Value {
    fn from(s: String) -> Self {
        Value::Text(s)
    }
}

/// Every error the bindings raise: what they refuse (naming the Python
/// argument) and what fails underneath (files, runs).
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum BindError {
    /// A refused value (`ParameterError`).
    Param {
        /// The argument or scenario key, as the message names it.
        param: String,
        /// Why, in a few words.
        reason: String,
        /// The value given.
        value: Value,
        /// The whole message, starting with `param`.
        msg: String,
    },
    /// A value of the wrong type (`TypeError`).
    Type {
        /// The argument.
        param: String,
        /// The message, naming the argument and the type expected.
        msg: String,
    },
    /// Keywords the callable does not take (`TypeError`).
    UnknownKeyword {
        /// The callable, as Python spells it (`SPH`, `simulate_linear`).
        callable: String,
        /// The keywords given that it does not take.
        given: Vec<String>,
        /// The keywords it takes.
        accepted: Vec<String>,
    },
    /// A file that cannot be read or written (`OSError`).
    Os {
        /// What failed (`NotFound` and `PermissionDenied` have their own
        /// exceptions).
        kind: std::io::ErrorKind,
        /// The message, naming the file.
        msg: String,
    },
    /// A value that is not a parameter and cannot be used (`ValueError`).
    Value {
        /// The message.
        msg: String,
    },
    /// A broken invariant of the bindings (`RuntimeError`; no public
    /// constructor leads here).
    Internal {
        /// The message.
        msg: String,
    },
}

impl BindError {
    /// A refused value of `param`.
    pub(crate) fn param(
        param: &str,
        reason: &str,
        value: impl Into<Value>,
        msg: impl Into<String>,
    ) -> Self {
        BindError::Param {
            param: param.to_string(),
            reason: reason.to_string(),
            value: value.into(),
            msg: msg.into(),
        }
    }

    /// `obj`, given for `param`, is not of the type `expected`.
    pub(crate) fn wrong_type(param: &str, expected: &str, obj: &Bound<'_, PyAny>) -> Self {
        let ty = obj
            .get_type()
            .name()
            .map_or_else(|_| "?".to_string(), |n| n.to_string());
        let shown = obj
            .repr()
            .map_or_else(|_| "?".to_string(), |r| r.to_string());
        let shown = if shown.chars().count() > 40 {
            format!("{}...", shown.chars().take(40).collect::<String>())
        } else {
            shown
        };
        BindError::Type {
            param: param.to_string(),
            msg: format!("{param} must be {expected}, not {ty} ({shown})"),
        }
    }

    /// `param` is not of the type the message `msg` names.
    pub(crate) fn type_msg(param: &str, msg: impl Into<String>) -> Self {
        BindError::Type {
            param: param.to_string(),
            msg: msg.into(),
        }
    }

    /// A value that cannot be used (`ValueError`).
    pub(crate) fn value(msg: impl Into<String>) -> Self {
        BindError::Value { msg: msg.into() }
    }

    /// A broken invariant of the bindings (`RuntimeError`).
    pub(crate) fn internal(msg: impl Into<String>) -> Self {
        BindError::Internal { msg: msg.into() }
    }

    /// The message, as the exception shows it.
    pub(crate) fn message(&self) -> String {
        match self {
            BindError::Param { msg, .. }
            | BindError::Type { msg, .. }
            | BindError::Os { msg, .. }
            | BindError::Value { msg }
            | BindError::Internal { msg } => msg.clone(),
            BindError::UnknownKeyword {
                callable,
                given,
                accepted,
            } => {
                let quote = |v: &[String]| {
                    v.iter()
                        .map(|k| format!("'{k}'"))
                        .collect::<Vec<_>>()
                        .join(", ")
                };
                let what = if given.len() == 1 {
                    "an unexpected keyword argument"
                } else {
                    "unexpected keyword arguments"
                };
                format!(
                    "{callable}() got {what} {}; it accepts {}",
                    quote(given),
                    quote(accepted)
                )
            }
        }
    }
}

impl From<BindError> for PyErr {
    fn from(e: BindError) -> PyErr {
        let msg = e.message();
        Python::attach(|py| {
            // Setting attributes on a fresh exception instance cannot fail
            // in practice; if it did, the message still says everything.
            match e {
                BindError::Param {
                    param,
                    reason,
                    value,
                    ..
                } => {
                    let err = ParameterError::new_err(msg);
                    let v = err.value(py);
                    let _ = v.setattr("param", param);
                    let _ = v.setattr("reason", reason);
                    let _ = match value {
                        Value::Num(x) => v.setattr("value", x),
                        Value::Text(s) => v.setattr("value", s),
                    };
                    err
                }
                BindError::Type { param, .. } => {
                    let err = PyTypeError::new_err(msg);
                    let _ = err.value(py).setattr("param", param);
                    err
                }
                BindError::UnknownKeyword { .. } => PyTypeError::new_err(msg),
                BindError::Os { kind, .. } => match kind {
                    std::io::ErrorKind::NotFound => PyFileNotFoundError::new_err(msg),
                    std::io::ErrorKind::PermissionDenied => PyPermissionError::new_err(msg),
                    _ => PyOSError::new_err(msg),
                },
                BindError::Value { .. } => PyValueError::new_err(msg),
                BindError::Internal { .. } => PyRuntimeError::new_err(msg),
            }
        })
    }
}

/// Core parameter names that Python spells differently everywhere.
const RENAMES: [(&str, &str); 3] = [("ts_s", "ts"), ("tf_s", "tf"), ("lambda_s", "lam")];

/// A core parameter's name as Python spells it ([`RENAMES`]; most are the
/// same).
pub(crate) fn python_name(core: &str) -> &str {
    RENAMES
        .iter()
        .find(|(c, _)| *c == core)
        .map_or(core, |(_, p)| *p)
}

/// The refusal of a core parameter, with extra `(core name, Python name)`
/// renames before the ones every binding shares.
pub(crate) fn core_arg_err(e: sph_core::Error, renames: &[(&str, &str)]) -> BindError {
    let param = renames
        .iter()
        .chain(RENAMES.iter())
        .find(|(c, _)| *c == e.param)
        .map_or(e.param, |(_, p)| *p);
    let mut msg = format!("{} = {} {}", param, e.value, e.reason.as_str());
    if let Some(c) = e.capacity {
        // The samples needed, the samples held and the fixes.
        msg = format!(
            "{param} = {} needs a delay line of {} samples, but the bindings' line holds {} samples: \
             use a longer sample time ts or a shorter delay",
            e.value, c.needed_samples, c.held_samples
        );
    } else if e.reason == sph_core::Reason::ExceedsCapacity {
        msg.push_str(&format!(
            " (the bindings' delay line holds at most {} samples of ts)",
            crate::controllers::CAPACITY
        ));
    }
    BindError::param(param, e.reason.as_str(), e.value, msg)
}

/// The Python exception for a refused core parameter.
pub(crate) fn core_err(e: sph_core::Error) -> PyErr {
    BindError::from(e).into()
}

impl From<sph_core::Error> for BindError {
    fn from(e: sph_core::Error) -> Self {
        core_arg_err(e, &[])
    }
}

/// sph-sim's errors: input errors (a scenario key, a TOML syntax error, an
/// unknown scheme, a refused parameter) are refused parameters naming the
/// key as the message does; file errors are `Os`; a file that is not an sph
/// log, or a run that cannot continue, is a `Value` error.
impl From<sph_sim::Error> for BindError {
    fn from(e: sph_sim::Error) -> Self {
        use sph_sim::Error as E;
        let msg = e.to_string();
        match &e {
            E::Scenario { key, reason } => BindError::param(key, reason, f64::NAN, msg),
            E::Parse { .. } => BindError::param("toml", "does not parse", f64::NAN, msg),
            E::UnknownScheme { name, .. } => BindError::param(
                e.key_name().unwrap_or("controller.scheme"),
                "is not a known scheme",
                name.as_str(),
                msg,
            ),
            E::Core { source, .. } => {
                BindError::param(source.param, source.reason.as_str(), source.value, msg)
            }
            E::Io { source, .. } => BindError::Os {
                kind: source.kind(),
                msg,
            },
            _ => BindError::value(msg),
        }
    }
}

/// The identification's refusals: the parameter is the first argument the
/// message names (`angle_rad` for a record without usable steps).
impl From<IdentifyError> for BindError {
    fn from(e: IdentifyError) -> Self {
        let msg = e.to_string();
        let param = ["pulse_rad", "time_s", "voltage_v", "angle_rad"]
            .into_iter()
            .filter_map(|p| msg.find(p).map(|i| (i, p)))
            .min()
            .map_or("angle_rad", |(_, p)| p);
        let reason = match e {
            IdentifyError::Shape(_) => "has the wrong shape",
            IdentifyError::BadValue(_) => "is not valid",
            IdentifyError::NoSteps => "holds no voltage step from rest",
        };
        BindError::param(param, reason, f64::NAN, msg)
    }
}

/// A `ParameterError` for `param` with a free-form message.
pub(crate) fn param_err(
    param: &str,
    reason: &str,
    value: impl Into<Value>,
    msg: impl Into<String>,
) -> PyErr {
    BindError::param(param, reason, value, msg).into()
}

/// `Err(ParameterError)` unless `x` is finite.
pub(crate) fn check_finite(param: &str, x: f64) -> PyResult<f64> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(param_err(
            param,
            sph_core::Reason::NotFinite.as_str(),
            x,
            format!("{param} = {x} must be finite"),
        ))
    }
}

/// The parameter names of a `__text_signature__` such as
/// `"(plant, ts=0.025, *, lam=0.05)"`: every name but `$self`, `$cls`,
/// `/`, `*` and `**kwargs`.
fn signature_names(sig: &str) -> Vec<String> {
    let inner = sig.trim().trim_start_matches('(').trim_end_matches(')');
    let mut names = Vec::new();
    let mut depth = 0i32;
    let mut start = 0;
    let bytes = inner.as_bytes();
    let mut push = |piece: &str| {
        let name = piece.split('=').next().unwrap_or("").trim();
        if !(name.is_empty() || name.starts_with('$') || name == "/" || name.starts_with('*')) {
            names.push(name.to_string());
        }
    };
    for (i, &c) in bytes.iter().enumerate() {
        match c {
            b'(' | b'[' | b'{' => depth += 1,
            b')' | b']' | b'}' => depth -= 1,
            b',' if depth == 0 => {
                push(inner.get(start..i).unwrap_or(""));
                start = i + 1;
            }
            _ => {}
        }
    }
    push(inner.get(start..).unwrap_or(""));
    names
}

/// `Err(TypeError)` if `extra` (the `**kwargs` a callable collects) holds
/// any keyword, listing the keywords `callable` accepts: the names of its
/// `__text_signature__`, the one list that its `help()`, the stubs and
/// this message share.
fn refuse_keywords(callable: &Bound<'_, PyAny>, extra: &Bound<'_, PyDict>) -> PyResult<()> {
    let name: String = callable.getattr("__name__")?.extract()?;
    let sig: String = callable
        .getattr("__text_signature__")?
        .extract()
        .unwrap_or_default();
    let given = extra
        .keys()
        .iter()
        .map(|k| k.str().map_or_else(|_| "?".to_string(), |s| s.to_string()))
        .collect();
    Err(BindError::UnknownKeyword {
        callable: name,
        given,
        accepted: signature_names(&sig),
    }
    .into())
}

/// `Ok` unless the class `T`'s constructor collected keywords it does not
/// take in `extra` (see [`refuse_keywords`]).
pub(crate) fn class_keywords<T: pyo3::PyTypeInfo>(
    extra: Option<&Bound<'_, PyDict>>,
) -> PyResult<()> {
    match extra {
        Some(d) if !d.is_empty() => refuse_keywords(T::type_object(d.py()).as_any(), d),
        _ => Ok(()),
    }
}

/// `Ok` unless the function `sph._sph.<func>` collected keywords it does
/// not take in `extra` (see [`refuse_keywords`]).
pub(crate) fn fn_keywords(func: &str, extra: Option<&Bound<'_, PyDict>>) -> PyResult<()> {
    match extra {
        Some(d) if !d.is_empty() => {
            let f = d.py().import("sph._sph")?.getattr(func)?;
            refuse_keywords(&f, d)
        }
        _ => Ok(()),
    }
}

/// Converts core and simulator results.
pub(crate) trait IntoPy<T> {
    /// `Result<T, _>` → `PyResult<T>`.
    fn py(self) -> PyResult<T>;
    /// As `py`, renaming core parameter names: `(core, python)` pairs.
    fn py_renamed(self, renames: &[(&str, &str)]) -> PyResult<T>;
}

impl<T> IntoPy<T> for sph_core::Result<T> {
    fn py(self) -> PyResult<T> {
        self.map_err(core_err)
    }
    fn py_renamed(self, renames: &[(&str, &str)]) -> PyResult<T> {
        self.map_err(|e| core_arg_err(e, renames).into())
    }
}

impl<T> IntoPy<T> for sph_sim::Result<T> {
    fn py(self) -> PyResult<T> {
        self.map_err(|e| BindError::from(e).into())
    }
    fn py_renamed(self, renames: &[(&str, &str)]) -> PyResult<T> {
        self.map_err(|e| match e {
            sph_sim::Error::Core { source, .. } => core_arg_err(source, renames).into(),
            other => BindError::from(other).into(),
        })
    }
}
