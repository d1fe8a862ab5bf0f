//! The one error mapping: `sph_core::Error` → `sph.ParameterError`
//! (a `ValueError`) with the parameter's name, the reason and the value.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

pyo3::create_exception!(
    sph,
    ParameterError,
    PyValueError,
    "A parameter was refused. A ValueError; `param` names the parameter \
     (with its unit suffix), `reason` says why, `value` is the offending value."
);

/// Core parameter names that Python spells differently everywhere.
const RENAMES: [(&str, &str); 3] = [("ts_s", "ts"), ("tf_s", "tf"), ("lambda_s", "lam")];

/// The Python exception for a refused core parameter.
pub(crate) fn core_err(e: sph_core::Error) -> PyErr {
    core_err_renamed(e, &[])
}

/// As [`core_err`], with extra `(core name, Python name)` renames.
pub(crate) fn core_err_renamed(e: sph_core::Error, renames: &[(&str, &str)]) -> PyErr {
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
    param_err(param, e.reason.as_str(), e.value, msg)
}

/// A `ParameterError` for `param` with a free-form message.
pub(crate) fn param_err(param: &str, reason: &str, value: f64, msg: String) -> PyErr {
    let err = ParameterError::new_err(msg);
    Python::attach(|py| {
        let v = err.value(py);
        // Setting attributes on a fresh exception instance cannot fail in
        // practice; if it did, the message still says everything.
        let _ = v.setattr("param", param);
        let _ = v.setattr("reason", reason);
        let _ = v.setattr("value", value);
    });
    err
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

/// Converts core results.
pub(crate) trait IntoPy<T> {
    /// `sph_core::Result<T>` → `PyResult<T>`.
    fn py(self) -> PyResult<T>;
    /// As `py`, renaming core parameter names: `(core, python)` pairs.
    fn py_renamed(self, renames: &[(&str, &str)]) -> PyResult<T>;
}

impl<T> IntoPy<T> for sph_core::Result<T> {
    fn py(self) -> PyResult<T> {
        self.map_err(core_err)
    }
    fn py_renamed(self, renames: &[(&str, &str)]) -> PyResult<T> {
        self.map_err(|e| core_err_renamed(e, renames))
    }
}
