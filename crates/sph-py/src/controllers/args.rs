//! Python arguments to sph-core configurations, and back: the argument
//! resolution the constructors share, and the constructor arguments from
//! which `__repr__` and `__reduce__` rebuild a controller.

use pyo3::prelude::*;
use pyo3::types::PyTuple;
use sph_core::{FrictionParams, HDiscretisation, PdGains, SmithConfig};

use crate::error::{param_err, IntoPy};
use crate::friction::FrictionCompensator;
use crate::plant::Plant;
use crate::tuning::parse_poles;
use crate::util::parse_name;

/// Parses an H(s) discretisation name.
pub(crate) fn h_method_from(name: &str) -> PyResult<HDiscretisation> {
    parse_name(
        "h_method",
        "is not a known method",
        &HDiscretisation::NAMES,
        name,
    )
}

/// The Python name of an H(s) discretisation.
pub(crate) fn h_method_name(m: HDiscretisation) -> &'static str {
    m.as_str()
}

/// Resolves `kp`, `kd`, `poles` of the Smith-type schemes into C(s)'s
/// gains: either two poles for eq. 28, or `kp` (None: the paper's rule,
/// eq. 28 with the double pole at −B0/2) and `kd`.
fn pd_gains(
    model: &sph_core::Plant,
    kp: Option<f64>,
    kd: f64,
    tf: f64,
    poles: Option<&Bound<'_, PyAny>>,
) -> PyResult<PdGains> {
    if poles.is_some() && (kp.is_some() || kd != 0.0) {
        return Err(param_err(
            "poles",
            "conflicts with kp/kd",
            f64::NAN,
            "give either poles (eq. 28 computes kp and kd) or kp/kd, not both".to_string(),
        ));
    }
    match (poles, kp) {
        (Some(_), _) => {
            let poles = parse_poles(model, poles)?;
            sph_core::pd_from_poles(model, poles, tf).py()
        }
        (None, None) => {
            let mut g =
                sph_core::pd_from_poles(model, sph_core::Poles::paper_default(model), tf).py()?;
            g.kd = kd;
            Ok(g)
        }
        (None, Some(kp)) => Ok(PdGains { kp, kd, tf_s: tf }),
    }
}

/// A validated Smith configuration from the Python arguments.
#[allow(clippy::too_many_arguments)]
pub(crate) fn smith_config(
    plant: &Plant,
    ts: f64,
    kp: Option<f64>,
    kd: f64,
    tf: f64,
    lam: f64,
    h_method: &str,
    output_limit_v: f64,
    poles: Option<&Bound<'_, PyAny>>,
) -> PyResult<SmithConfig> {
    let mut c = SmithConfig::exact(plant.inner, ts).py()?;
    c.gains = pd_gains(&c.model, kp, kd, tf, poles)?;
    c.lambda_s = lam;
    c.h_method = h_method_from(h_method)?;
    c.output_limit_v = output_limit_v;
    Ok(c)
}

/// A fresh Python `FrictionCompensator` with parameters `p`.
pub(crate) fn friction_obj(
    py: Python<'_>,
    p: Option<FrictionParams>,
) -> PyResult<Option<Py<FrictionCompensator>>> {
    match p {
        None => Ok(None),
        Some(p) => Ok(Some(Py::new(
            py,
            FrictionCompensator {
                inner: sph_core::FrictionCompensator::new(p).py()?,
            },
        )?)),
    }
}

/// `repr` of an optional compensator.
fn friction_repr(p: Option<FrictionParams>) -> String {
    match p {
        None => "None".to_string(),
        Some(p) => format!(
            "FrictionCompensator(min_v={:?}, coulomb_v={:?}, band_rad={:?}, in_band='{}')",
            p.min_v,
            p.coulomb_v,
            p.band_rad,
            crate::friction::in_band_name(p.in_band)
        ),
    }
}

/// One constructor argument of a controller, in the constructor's order:
/// `__reduce__` passes them all positionally, `__repr__` shows them (but
/// the hidden ones) as Python source.
pub(crate) enum Arg {
    /// The model, first, shown positionally.
    Plant(sph_core::Plant),
    /// `name=value`.
    Float(&'static str, f64),
    /// `name='value'`.
    Text(&'static str, &'static str),
    /// `friction=...`: the compensator's parameters, or None.
    Friction(Option<FrictionParams>),
    /// Passed by `__reduce__` only (a value the other arguments override):
    /// None or a float.
    Hidden(Option<f64>),
}

/// `Class(plant, name=value, ..., friction=...)`, which evaluates back to an
/// equal controller.
pub(crate) fn ctor_repr(class: &str, args: &[Arg]) -> String {
    let shown: Vec<String> = args
        .iter()
        .filter_map(|a| match a {
            Arg::Plant(p) => Some(Plant::from_core(*p).repr()),
            Arg::Float(n, x) => Some(format!("{n}={x:?}")),
            Arg::Text(n, s) => Some(format!("{n}='{s}'")),
            Arg::Friction(p) => Some(format!("friction={}", friction_repr(*p))),
            Arg::Hidden(_) => None,
        })
        .collect();
    format!("{class}({})", shown.join(", "))
}

/// `(type(slf), args)` for `__reduce__`.
pub(crate) fn ctor_reduce<'py>(
    slf: &Bound<'py, PyAny>,
    args: &[Arg],
) -> PyResult<Bound<'py, PyTuple>> {
    let py = slf.py();
    let objs = args
        .iter()
        .map(|a| match a {
            Arg::Plant(p) => Ok(Plant::from_core(*p).into_pyobject(py)?.into_any()),
            Arg::Float(_, x) | Arg::Hidden(Some(x)) => Ok(x.into_pyobject(py)?.into_any()),
            Arg::Text(_, s) => Ok(s.into_pyobject(py)?.into_any()),
            Arg::Friction(p) => Ok(friction_obj(py, *p)?.into_pyobject(py)?.into_any()),
            Arg::Hidden(None) => Ok(py.None().into_bound(py)),
        })
        .collect::<PyResult<Vec<_>>>()?;
    let args = PyTuple::new(py, objs)?;
    PyTuple::new(py, [slf.get_type().into_any(), args.into_any()])
}
