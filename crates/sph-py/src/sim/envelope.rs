//! The operating envelope of sph-sim (`sph_sim::envelope`,
//! docs/envelope.md) for Python: what it draws (`sph.envelope_draws`, the
//! CLI's per-heading sweeps; `sph.envelope_spec`, the envelope as one
//! sweep, with its band) and its per-run criterion (`sph.envelope_in_band`).

use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use sph_sim::envelope::{EnvelopeSpec, BAND_ENCODER_PULSES, BAND_TRUE_PULSES, BAND_WHEEL_PULSES};
use sph_sim::sweep::SweepSpec;
use sph_sim::Scenario as SimScenario;

use crate::error::{param_err, IntoPy};

/// One metric of `metrics` (a mapping of names to values or arrays) as a
/// float array; a missing key raises `ParameterError` naming it.
fn metric_array<'py>(
    metrics: &Bound<'py, PyAny>,
    key: &str,
) -> PyResult<numpy::ndarray::ArrayD<f64>> {
    let v = metrics.get_item(key).map_err(|_| {
        param_err(
            key,
            "is missing",
            f64::NAN,
            format!(
                "metrics[{key:?}] is missing: pass one scheme's metrics (sph-sim run --json keys)"
            ),
        )
    })?;
    Ok(crate::util::array_dyn(key, &v)?.as_array().to_owned())
}

/// Per run, inside the operating envelope's band (`sph_sim::envelope`,
/// docs/envelope.md): every wheel's final measured error within ±2 pulses
/// (`wheel_encoder_sse_pulses`) and the true error within 3 pulses
/// (`sse_mm`); with `chassis=True` the chassis criterion instead (the
/// odometry error `encoder_sse_mm` within ±2 pulses, the true error within
/// 3). `metrics`: one scheme's metrics, values or arrays
/// (`SimResult.metrics`, `SweepResult.metrics[scheme]`); `pulse_mm`: one
/// encoder pulse of travel, mm (`Scenario.pulse_mm`). NaN (a failed run) is
/// outside. Booleans of the metrics' shape (0-d for one run).
#[pyfunction]
#[pyo3(signature = (metrics, pulse_mm, chassis = false))]
pub fn envelope_in_band<'py>(
    py: Python<'py>,
    metrics: &Bound<'py, PyAny>,
    #[pyo3(from_py_with = crate::util::arg::float::pulse_mm)] pulse_mm: f64,
    chassis: bool,
) -> PyResult<Bound<'py, numpy::PyArrayDyn<bool>>> {
    use sph_sim::envelope::{band_criterion, chassis_criterion};
    if !(pulse_mm.is_finite() && pulse_mm > 0.0) {
        return Err(param_err(
            "pulse_mm",
            "must be finite and positive",
            pulse_mm,
            format!("pulse_mm = {pulse_mm}: must be finite and positive (mm of travel a pulse)"),
        ));
    }
    let first = if chassis {
        "encoder_sse_mm"
    } else {
        "wheel_encoder_sse_pulses"
    };
    let (a, sse) = (
        metric_array(metrics, first)?,
        metric_array(metrics, "sse_mm")?,
    );
    if a.shape() != sse.shape() {
        return Err(param_err(
            "metrics",
            "have different shapes",
            f64::NAN,
            format!(
                "metrics[{first:?}] has shape {:?}, metrics[\"sse_mm\"] {:?}",
                a.shape(),
                sse.shape()
            ),
        ));
    }
    let test = if chassis {
        chassis_criterion
    } else {
        band_criterion
    };
    let mut out = numpy::ndarray::ArrayD::from_elem(a.raw_dim(), false);
    for ((o, x), s) in out.iter_mut().zip(a.iter()).zip(sse.iter()) {
        *o = test(*x, *s, pulse_mm);
    }
    Ok(out.into_pyarray(py))
}

/// The drawn ranges of a sweep spec as the keywords of `sph.sweep`:
/// `slope_deg`, `payload_kg` (lo, hi), `motor_spread`, `delay_spread_s`,
/// `vary` ({key: (lo, hi)}).
fn draws_dict<'py>(py: Python<'py>, spec: &SweepSpec) -> PyResult<Bound<'py, PyDict>> {
    let range = |r: Option<sph_sim::sweep::Range>| r.map(|r| (r.lo, r.hi));
    let vary = PyDict::new(py);
    for v in &spec.vary {
        vary.set_item(&v.key, (v.range.lo, v.range.hi))?;
    }
    let d = PyDict::new(py);
    d.set_item("slope_deg", range(spec.slope_deg))?;
    d.set_item("payload_kg", range(spec.payload_kg))?;
    d.set_item("motor_spread", spec.motor_spread)?;
    d.set_item("delay_spread_s", spec.delay_spread_s)?;
    d.set_item("vary", vary)?;
    Ok(d)
}

/// The operating envelope's draws (`sph_sim::envelope::EnvelopeSpec`, the
/// CLI's `sph-sim envelope`): `slope_deg`, `payload_kg` (lo, hi),
/// `motor_spread`, `delay_spread_s`, and `vary` ({key: (lo, hi)}: the
/// trajectory's length and heading), plus `headings_deg` (the CLI's
/// directions of ascent, one sweep each).
#[pyfunction]
pub fn envelope_draws(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let spec = EnvelopeSpec::new(SimScenario::paper(), 0);
    let d = draws_dict(py, &spec.sweep(0.0).py()?)?;
    d.set_item("headings_deg", spec.headings_deg)?;
    Ok(d)
}

/// The operating envelope as one sweep (`EnvelopeSpec::one_sweep`): the
/// keywords of `sph.sweep` that draw it, `slope_deg`, `payload_kg` (lo,
/// hi), `motor_spread`, `delay_spread_s` and `vary` ({key: (lo, hi)}: the
/// slope's direction of ascent over the whole circle, degrees, then the
/// trajectory's length, m, and heading, degrees); and `band`, the per-run
/// criterion's bands (`sph.envelope_in_band`): `wheel_pulses` (each
/// wheel's final measured error), `encoder_pulses` (the chassis
/// criterion's odometry error), `true_pulses` (the true error), encoder
/// pulses of travel.
#[pyfunction]
pub fn envelope_spec(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let spec = EnvelopeSpec::new(SimScenario::paper(), 0);
    let d = draws_dict(py, &spec.one_sweep().py()?)?;
    let band = PyDict::new(py);
    band.set_item("wheel_pulses", BAND_WHEEL_PULSES)?;
    band.set_item("encoder_pulses", BAND_ENCODER_PULSES)?;
    band.set_item("true_pulses", BAND_TRUE_PULSES)?;
    d.set_item("band", band)?;
    Ok(d)
}
