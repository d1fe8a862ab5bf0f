//! The tuning rules: eq. 28 (PD from two poles), eq. 36 (k of H), the
//! disturbance-estimate scale, and sp-pid's PID pole placement.

use pyo3::prelude::*;
use pyo3::types::{PyComplex, PyComplexMethods};
use sph_core::{Poles, SpPidConfig};

use crate::error::{param_err, BindError, IntoPy};
use crate::plant::Plant;

/// One pole as `(re, im)`: a real number or a complex one.
fn pole_parts(x: &Bound<'_, PyAny>) -> PyResult<(f64, f64)> {
    if let Ok(c) = x.cast::<PyComplex>() {
        return Ok((c.real(), c.imag()));
    }
    match crate::util::float("poles", x) {
        Ok(r) => Ok((r, 0.0)),
        Err(e) if e.is_instance_of::<crate::error::ParameterError>(x.py()) => Err(e),
        Err(_) => Err(BindError::wrong_type("poles", "real or complex numbers", x).into()),
    }
}

/// `poles` as Python gives them: None (the paper's double pole at −B/2), a
/// complex number (with its conjugate), or two numbers (real, or a
/// complex-conjugate pair), 1/s.
pub(crate) fn parse_poles(
    plant: &sph_core::Plant,
    poles: Option<&Bound<'_, PyAny>>,
) -> PyResult<Poles> {
    let Some(p) = poles else {
        return Ok(Poles::paper_default(plant));
    };
    let bad = |msg: &str| param_err("poles", "is malformed", f64::NAN, format!("poles {msg}"));
    if p.cast::<PyComplex>().is_ok() {
        let (re, im) = pole_parts(p)?;
        return Ok(Poles::Complex { re, im: im.abs() });
    }
    if p.extract::<f64>().is_ok() {
        return Err(bad(
            "must be two numbers (a real pair or a complex-conjugate pair) or one complex number; \
             for a double pole write (p, p)",
        ));
    }
    let items: Vec<Bound<'_, PyAny>> = p
        .try_iter()
        .map_err(|_| {
            PyErr::from(BindError::wrong_type(
                "poles",
                "None, a complex number or a pair of numbers",
                p,
            ))
        })?
        .collect::<PyResult<_>>()?;
    if items.len() != 2 {
        return Err(bad(&format!("must have 2 entries, not {}", items.len())));
    }
    let (r1, i1) = pole_parts(&items[0])?;
    let (r2, i2) = pole_parts(&items[1])?;
    if i1 == 0.0 && i2 == 0.0 {
        return Ok(Poles::Real(r1, r2));
    }
    let tol = 1e-12 * (r1.abs() + i1.abs()).max(1e-300);
    if (r1 - r2).abs() <= tol && (i1 + i2).abs() <= tol {
        Ok(Poles::Complex {
            re: r1,
            im: i1.abs(),
        })
    } else {
        Err(bad(&format!(
            "({r1}{i1:+}j, {r2}{i2:+}j) are neither both real nor complex conjugates"
        )))
    }
}

/// Eq. 28: the PD gains `(kp, kd)` that place the closed-loop poles of
/// `s² + (B + A·Kd)s + A·Kp` (eq. 27) at `poles`, 1/s:
/// `Kp = p1·p2/A` (V/rad), `Kd = −(p1 + p2 + B)/A` (V·s/rad).
///
/// `poles` is None (the paper's double pole at −B/2, which gives Kd = 0 and
/// Kp = B²/(4A)), a pair of real numbers, a complex-conjugate pair, or one
/// complex number (its conjugate implied). Poles must lie in the open left
/// half-plane.
#[pyfunction]
#[pyo3(signature = (plant, poles = None))]
pub fn pd_from_poles(
    #[pyo3(from_py_with = crate::plant::arg::plant)] plant: Plant,
    poles: Option<&Bound<'_, PyAny>>,
) -> PyResult<(f64, f64)> {
    let poles = parse_poles(&plant.inner, poles)?;
    let g = sph_core::pd_from_poles(&plant.inner, poles, 0.0).py()?;
    Ok((g.kp, g.kd))
}

/// Eq. 36: `k = Kp·L0 + B0/A0`, V·s/rad, the numerator gain of
/// `H(s) = k·s/(1 + λs)` that makes SP-H's steady-state error zero.
/// `kp` defaults to the paper's rule B²/(4A) (V/rad); `delay_s` to the
/// plant's delay (s) — pass the delay the predictor really implements.
#[pyfunction]
#[pyo3(signature = (plant, kp = None, delay_s = None))]
pub fn h_gain(
    #[pyo3(from_py_with = crate::plant::arg::plant)] plant: Plant,
    #[pyo3(from_py_with = crate::util::arg::opt_float::kp)] kp: Option<f64>,
    #[pyo3(from_py_with = crate::util::arg::opt_float::delay_s)] delay_s: Option<f64>,
) -> PyResult<f64> {
    let p = plant.inner;
    let kp = match kp {
        Some(k) => k,
        None => {
            sph_core::pd_from_poles(&p, Poles::paper_default(&p), 0.0)
                .py()?
                .kp
        }
    };
    let l = match delay_s {
        Some(l) => crate::error::check_finite("delay_s", l)?,
        None => p.delay_s,
    };
    sph_core::h_gain(&p, kp, l).py()
}

/// The scale from SP-H's H output to its disturbance estimate,
/// `1/(1 + Kp·A·L/B)` (0 when B = 0): in steady state under a constant
/// input disturbance d, `h = d·(1 + Kp·A·L/B)`. `kp` in V/rad; `delay_s`
/// defaults to the plant's delay, s.
#[pyfunction]
#[pyo3(signature = (plant, kp, delay_s = None))]
pub fn disturbance_scale(
    #[pyo3(from_py_with = crate::plant::arg::plant)] plant: Plant,
    #[pyo3(from_py_with = crate::util::arg::float::kp)] kp: f64,
    #[pyo3(from_py_with = crate::util::arg::opt_float::delay_s)] delay_s: Option<f64>,
) -> PyResult<f64> {
    crate::error::check_finite("kp", kp)?;
    let l = match delay_s {
        Some(l) => crate::error::check_finite("delay_s", l)?,
        None => plant.inner.delay_s,
    };
    Ok(sph_core::disturbance_scale(&plant.inner, kp, l))
}

/// sp-pid's PID `C = Kp + Ki/s + Kd·s/(1 + Tf·s)` by pole
/// placement on `A/(s(s+B))`: closed loop `(s+a)²(s+b)²` with
/// `a = −pole_rad_s` and `b = 1/(2·tf)`. Defaults: `pole_rad_s = −B/2`
/// (1/s), `tf = 1/B` (s), the quadruple pole at −B/2.
///
/// Returns `(kp, ki, kd, tf)`: V/rad, V/(rad·s), V·s/rad, s.
#[pyfunction]
#[pyo3(signature = (plant, pole_rad_s = None, tf = None))]
pub fn pid_pole_placement(
    #[pyo3(from_py_with = crate::plant::arg::plant)] plant: Plant,
    #[pyo3(from_py_with = crate::util::arg::opt_float::pole_rad_s)] pole_rad_s: Option<f64>,
    #[pyo3(from_py_with = crate::util::arg::opt_float::tf)] tf: Option<f64>,
) -> PyResult<(f64, f64, f64, f64)> {
    let (pole, tf) = pid_defaults(&plant.inner, pole_rad_s, tf)?;
    let g = sph_core::pid_pole_placement(&plant.inner, pole, tf).py()?;
    Ok((g.kp, g.ki, g.kd, g.tf_s))
}

/// The PID placement with its defaults resolved by the core
/// ([`SpPidConfig::placement`]: `pole = −B/2`, `tf = 1/B`, both needing
/// `B > 0`), a refusal naming the default to pass instead.
pub(crate) fn pid_defaults(
    p: &sph_core::Plant,
    pole_rad_s: Option<f64>,
    tf: Option<f64>,
) -> PyResult<(f64, f64)> {
    SpPidConfig::placement(p, pole_rad_s, tf).map_err(|e| {
        if e.param != "b" {
            return crate::error::core_err(e);
        }
        let what = if pole_rad_s.is_none() {
            "pole_rad_s = -b/2"
        } else {
            "tf = 1/b"
        };
        param_err(
            "b",
            e.reason.as_str(),
            e.value,
            format!(
                "b = {} must be > 0 for the default {what}; pass it explicitly",
                e.value
            ),
        )
    })
}
