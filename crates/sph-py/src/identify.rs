//! `sph.identify`: thin glue over `sph_design::identify::identify` (paper
//! Section 4.2).

use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::error::BindError;

/// Identifies one motor from a record: `time_s` (s, increasing), the applied
/// `voltage_v` (V, held between samples), the encoder angle `angle_rad`
/// (motor-shaft rad, quantised to `pulse_rad`, π/2 for the paper's 4-pulse
/// encoder). Returns `{"a" rad/(V·s²), "b" 1/s, "delay_s" s, "stiction_v" V
/// (nan if not bracketed), "coulomb_v" V, "eq10": {"a", "b", "delay_s"},
/// "rms_residual_rad", "steps"}` — least squares, with the paper's eq. 10
/// estimate beside it. Needs constant-voltage steps from rest in both
/// directions at several levels (and slow ramps for the stiction), sampled
/// fast (1 kHz: at 25 ms the fit degrades to ≈ 4 %).
#[pyfunction]
#[pyo3(signature = (time_s, voltage_v, angle_rad, pulse_rad = core::f64::consts::FRAC_PI_2))]
pub fn identify<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = crate::util::arg::array::time_s)] time_s: Vec<f64>,
    #[pyo3(from_py_with = crate::util::arg::array::voltage_v)] voltage_v: Vec<f64>,
    #[pyo3(from_py_with = crate::util::arg::array::angle_rad)] angle_rad: Vec<f64>,
    #[pyo3(from_py_with = crate::util::arg::float::pulse_rad)] pulse_rad: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let id = py
        .detach(move || sph_design::identify::identify(&time_s, &voltage_v, &angle_rad, pulse_rad))
        .map_err(|e| PyErr::from(BindError::from(e)))?;
    let d = PyDict::new(py);
    d.set_item("a", id.a)?;
    d.set_item("b", id.b)?;
    d.set_item("delay_s", id.delay_s)?;
    d.set_item("stiction_v", id.stiction_v)?;
    d.set_item("coulomb_v", id.coulomb_v)?;
    let e = PyDict::new(py);
    e.set_item("a", id.eq10.a)?;
    e.set_item("b", id.eq10.b)?;
    e.set_item("delay_s", id.eq10.delay_s)?;
    d.set_item("eq10", e)?;
    d.set_item("rms_residual_rad", id.rms_residual_rad)?;
    d.set_item("steps", id.steps)?;
    Ok(d)
}
