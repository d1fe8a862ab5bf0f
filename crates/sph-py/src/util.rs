//! Small conversions shared by the bindings.

use std::path::PathBuf;

use numpy::{AllowTypeChange, PyArrayLike1};
use pyo3::prelude::*;
use pyo3::types::PyFloat;

use crate::error::{param_err, BindError};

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
            name,
            format!("{param} = {name:?} is not one of {}", known.join(", ")),
        )
    })
}

/// A 1-D float array argument (anything `numpy.asarray(x, float)` accepts).
pub(crate) type Array1Arg<'py> = PyArrayLike1<'py, f64, AllowTypeChange>;

/// The error of converting `obj`, given for `param`, to `expected`: an int
/// too large for the target type is a `ParameterError`, anything else a
/// `TypeError`; both name `param`.
fn conversion_err(param: &str, expected: &str, obj: &Bound<'_, PyAny>, e: PyErr) -> PyErr {
    if e.is_instance_of::<pyo3::exceptions::PyOverflowError>(obj.py()) {
        let shown = obj
            .repr()
            .map_or_else(|_| "?".to_string(), |r| r.to_string());
        let shown = if shown.chars().count() > 24 {
            format!("{}...", shown.chars().take(24).collect::<String>())
        } else {
            shown
        };
        param_err(
            param,
            "is too large",
            f64::INFINITY,
            format!("{param} = {shown} is too large: {expected} is needed"),
        )
    } else {
        BindError::wrong_type(param, expected, obj).into()
    }
}

/// A 1-D float array argument `param`, copied into a `Vec`.
pub(crate) fn array(param: &str, obj: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
    let a = obj
        .extract::<Array1Arg<'_>>()
        .map_err(|e| conversion_err(param, "a 1-D array of floats", obj, e))?;
    let view = a.as_array();
    Ok(match view.as_slice() {
        Some(contiguous) => contiguous.to_vec(),
        None => view.iter().copied().collect(),
    })
}

/// An optional 1-D float array argument `param` (None stays None).
pub(crate) fn opt_array(param: &str, obj: &Bound<'_, PyAny>) -> PyResult<Option<Vec<f64>>> {
    if obj.is_none() {
        Ok(None)
    } else {
        array(param, obj).map(Some)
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
                b.0, b.1, a.0, a.1
            ),
        ))
    }
}

/// A float argument `param` (a float, an int, a numpy scalar, anything
/// with `__float__`).
#[inline]
pub(crate) fn float(param: &str, obj: &Bound<'_, PyAny>) -> PyResult<f64> {
    // An exact `float` (the common case: a pointer compare) cannot fail:
    // its value without the general path's error checks.
    if let Ok(f) = obj.cast_exact::<PyFloat>() {
        return Ok(f.value());
    }
    obj.extract::<f64>()
        .map_err(|e| conversion_err(param, "a real number", obj, e))
}

/// An optional float argument `param` (None stays None).
pub(crate) fn opt_float(param: &str, obj: &Bound<'_, PyAny>) -> PyResult<Option<f64>> {
    if obj.is_none() {
        Ok(None)
    } else {
        float(param, obj).map(Some)
    }
}

/// A 64-bit integer argument `param`.
pub(crate) fn int(param: &str, obj: &Bound<'_, PyAny>) -> PyResult<i64> {
    obj.extract::<i64>()
        .map_err(|e| conversion_err(param, "an integer (64-bit)", obj, e))
}

/// An optional 64-bit integer argument `param` (None stays None).
pub(crate) fn opt_int(param: &str, obj: &Bound<'_, PyAny>) -> PyResult<Option<i64>> {
    if obj.is_none() {
        Ok(None)
    } else {
        int(param, obj).map(Some)
    }
}

/// A float array argument `param` of any shape.
pub(crate) fn array_dyn<'py>(
    param: &str,
    obj: &Bound<'py, PyAny>,
) -> PyResult<numpy::PyArrayLikeDyn<'py, f64, AllowTypeChange>> {
    obj.extract::<numpy::PyArrayLikeDyn<'py, f64, AllowTypeChange>>()
        .map_err(|e| conversion_err(param, "a float or an array of floats", obj, e))
}

/// A string argument `param`.
pub(crate) fn text(param: &str, obj: &Bound<'_, PyAny>) -> PyResult<String> {
    obj.extract::<String>()
        .map_err(|_| BindError::wrong_type(param, "a str", obj).into())
}

/// An optional string argument `param` (None stays None).
pub(crate) fn opt_text(param: &str, obj: &Bound<'_, PyAny>) -> PyResult<Option<String>> {
    if obj.is_none() {
        Ok(None)
    } else {
        text(param, obj).map(Some)
    }
}

/// A non-negative integer argument `param` (a count, a seed).
pub(crate) fn uint(param: &str, obj: &Bound<'_, PyAny>) -> PyResult<u64> {
    obj.extract::<u64>()
        .map_err(|e| conversion_err(param, "a non-negative integer", obj, e))
}

/// An optional list of names `param` (None stays None).
pub(crate) fn opt_names(param: &str, obj: &Bound<'_, PyAny>) -> PyResult<Option<Vec<String>>> {
    if obj.is_none() {
        return Ok(None);
    }
    // A str is a sequence of one-letter names: refused.
    if obj.is_instance_of::<pyo3::types::PyString>() {
        return Err(BindError::wrong_type(param, "a list of names", obj).into());
    }
    obj.extract::<Vec<String>>()
        .map(Some)
        .map_err(|_| BindError::wrong_type(param, "a list of names", obj).into())
}

/// An optional `(lo, hi)` pair of floats `param` (None stays None).
pub(crate) fn opt_range(param: &str, obj: &Bound<'_, PyAny>) -> PyResult<Option<(f64, f64)>> {
    if obj.is_none() {
        return Ok(None);
    }
    obj.extract::<(f64, f64)>()
        .map(Some)
        .map_err(|_| BindError::wrong_type(param, "a (lo, hi) pair of numbers", obj).into())
}

/// An instance of the pyclass `T` for argument `param`, copied out.
pub(crate) fn instance<T: pyo3::PyClass + Copy>(
    param: &str,
    expected: &str,
    obj: &Bound<'_, PyAny>,
) -> PyResult<T> {
    match obj.cast::<T>() {
        Ok(b) => Ok(*b.borrow()),
        Err(_) => Err(BindError::wrong_type(param, expected, obj).into()),
    }
}

/// A path argument (str or os.PathLike).
pub(crate) fn path_arg(param: &str, obj: &Bound<'_, PyAny>) -> PyResult<PathBuf> {
    obj.extract::<PathBuf>().map_err(|_| {
        BindError::type_msg(
            param,
            format!("{param}: a path must be a str or os.PathLike"),
        )
        .into()
    })
}

/// `from_py_with` converters that name their argument: `arg::KIND::NAME`
/// converts argument `NAME` with [`KIND`](self) and names it in every
/// error. The attribute and the parameter carry the same name:
/// `#[pyo3(from_py_with = crate::util::arg::float::ts)] ts: f64`.
pub(crate) mod arg {
    use pyo3::prelude::*;

    /// One module of named converters of one kind.
    macro_rules! named {
        ($kind:ident -> $ty:ty: $($name:ident),* $(,)?) => {
            /// Named converters (see the parent module).
            pub(crate) mod $kind {
                use pyo3::prelude::*;
                $(
                    #[doc = concat!("Argument `", stringify!($name), "`.")]
                    #[inline]
                    pub(crate) fn $name(obj: &Bound<'_, PyAny>) -> PyResult<$ty> {
                        $crate::util::$kind(stringify!($name), obj)
                    }
                )*
            }
        };
    }

    named!(float -> f64: a, amplitude, b, band_rad, command_v, coulomb_v, d_hat_v, delay_s,
        delay_spread_s, disturbance_v, error_rad, factor, filter_s, gear_ratio, inertia_factor,
        k, kd, kp, lam, load_v, mass_kg, measured_rad, min_v, motor_spread, output_limit_v,
        pulse_rad, omega_min_rad_s, omega_max_rad_s, pulse_mm, reference_frac, reference_rad, rotor_inertia_kg_m2,
        saturation_v, slope_rad, t0_s, t_disturbance_s, t_end_s, tf, torque_constant_nm_per_v,
        ts, max_increment_rad, viscous_nm_s_per_rad, wheel_radius_m);
    named!(opt_float -> Option<f64>: boundary_rad_s, command_limit_v, compensator_kd, delay_s,
        kc, kd, ki, kp, lambda0_per_s2, lambda1_per_s, pole_rad_s, switching_gain_v, td_s, tf,
        tracking_time_s, ts, width_s, rad_per_count, min_v, band_rad);
    named!(opt_int -> Option<i64>: counts_per_turn);
    named!(int -> i64: measured_counts, pade_order, reference_counts, substeps, points);
    named!(array -> Vec<f64>: angle_rad, command_v, error_rad, measured_rad, reference_rad,
        time_s, voltage_v);
    named!(opt_array -> Option<Vec<f64>>: disturbance_v);
    named!(opt_text -> Option<String>: in_band);
    named!(uint -> u64: n, seed);
    named!(opt_names -> Option<Vec<String>>: schemes);
    named!(opt_range -> Option<(f64, f64)>: slope_deg, payload_kg);

    named!(text -> String: h_method, in_band, kick_model_input, disturbance, tuning, method,
        sampling);

    /// Argument `omega`.
    pub(crate) fn omega<'py>(
        obj: &Bound<'py, PyAny>,
    ) -> PyResult<numpy::PyArrayLikeDyn<'py, f64, numpy::AllowTypeChange>> {
        super::array_dyn("omega", obj)
    }
}
