//! Small conversions shared by the bindings.

use numpy::{AllowTypeChange, PyArrayLike1};
use pyo3::prelude::*;
use pyo3::types::PyFloat;

use crate::error::param_err;

/// `name` as a value of one of sph-core's name sets (`FromStr`, spellings
/// `names`), or a `ParameterError` on `param` with reason `reason` that
/// lists the spellings.
pub(crate) fn parse_name<T: core::str::FromStr>(
    param: &str,
    reason: &str,
    names: &[&str],
    name: &str,
) -> PyResult<T> {
    name.parse().map_err(|_| {
        let known: Vec<String> = names.iter().map(|n| format!("{n:?}")).collect();
        param_err(
            param,
            reason,
            f64::NAN,
            format!("{param} = {name:?} is not one of {}", known.join(", ")),
        )
    })
}

/// A 1-D float array argument (anything `numpy.asarray(x, float)` accepts).
pub(crate) type Array1Arg<'py> = PyArrayLike1<'py, f64, AllowTypeChange>;

/// `from_py_with` for 1-D float array arguments (anything
/// `numpy.asarray(x, float)` accepts), copied into a `Vec`; an int too large
/// for a float raises `ParameterError` instead of `OverflowError`.
pub(crate) fn array(obj: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
    let a = obj
        .extract::<Array1Arg<'_>>()
        .map_err(|e| overflow_to_value(obj.py(), e, "a finite float is needed"))?;
    let view = a.as_array();
    Ok(match view.as_slice() {
        Some(contiguous) => contiguous.to_vec(),
        None => view.iter().copied().collect(),
    })
}

/// `from_py_with` for optional 1-D float array arguments.
pub(crate) fn opt_array(obj: &Bound<'_, PyAny>) -> PyResult<Option<Vec<f64>>> {
    if obj.is_none() {
        Ok(None)
    } else {
        array(obj).map(Some)
    }
}

/// Refuses non-finite entries of the array argument `name`.
pub(crate) fn finite_vec(name: &str, v: Vec<f64>) -> PyResult<Vec<f64>> {
    // `x·0` is 0 exactly when x is finite: a branch-free pass over blocks
    // first, the search for the culprit only when there is one.
    let all_finite = v
        .chunks(64)
        .all(|c| c.iter().fold(0.0, |s, x| s + x * 0.0) == 0.0);
    if all_finite {
        return Ok(v);
    }
    if let Some((i, x)) = v.iter().enumerate().find(|(_, x)| !x.is_finite()) {
        return Err(param_err(
            name,
            sph_core::Reason::NotFinite.as_str(),
            *x,
            format!("{name}[{i}] = {x} must be finite"),
        ));
    }
    Ok(v)
}

/// Refuses two arrays of different lengths.
pub(crate) fn same_len(a: (&str, usize), b: (&str, usize)) -> PyResult<()> {
    if a.1 == b.1 {
        Ok(())
    } else {
        Err(param_err(
            b.0,
            "must have the same length",
            b.1 as f64,
            format!(
                "{} has {} samples but {} has {}: they must have the same length",
                a.0, a.1, b.0, b.1
            ),
        ))
    }
}

/// The `OverflowError` of an int too large for the target type, as a
/// `ParameterError` (a `ValueError`); other errors unchanged.
fn overflow_to_value(py: Python<'_>, e: PyErr, what: &str) -> PyErr {
    if e.is_instance_of::<pyo3::exceptions::PyOverflowError>(py) {
        let msg = format!("{}: {what}", e.value(py));
        param_err("value", what, f64::NAN, msg)
    } else {
        e
    }
}

/// `from_py_with` for `f64` arguments: an int too large for a float raises
/// `ParameterError` (a `ValueError`) instead of `OverflowError`.
#[inline]
pub(crate) fn float(obj: &Bound<'_, PyAny>) -> PyResult<f64> {
    // An exact `float` (the common case: a pointer compare) cannot fail:
    // its value without the general path's error checks. Everything else
    // (ints, numpy scalars, objects with `__float__`) as before.
    if let Ok(f) = obj.cast_exact::<PyFloat>() {
        return Ok(f.value());
    }
    obj.extract::<f64>()
        .map_err(|e| overflow_to_value(obj.py(), e, "a finite float is needed"))
}

/// `from_py_with` for `Option<f64>` arguments (None stays None).
pub(crate) fn opt_float(obj: &Bound<'_, PyAny>) -> PyResult<Option<f64>> {
    if obj.is_none() {
        Ok(None)
    } else {
        float(obj).map(Some)
    }
}

/// `from_py_with` for `i64` arguments: out of range raises `ParameterError`.
pub(crate) fn int(obj: &Bound<'_, PyAny>) -> PyResult<i64> {
    obj.extract::<i64>()
        .map_err(|e| overflow_to_value(obj.py(), e, "a 64-bit integer is needed"))
}

/// `from_py_with` for float array arguments of any shape.
pub(crate) fn array_dyn<'py>(
    obj: &Bound<'py, PyAny>,
) -> PyResult<numpy::PyArrayLikeDyn<'py, f64, AllowTypeChange>> {
    obj.extract::<numpy::PyArrayLikeDyn<'py, f64, AllowTypeChange>>()
        .map_err(|e| overflow_to_value(obj.py(), e, "a finite float is needed"))
}
