//! `sph.simulate`: one scheme on one robot scenario, run by sph-sim with
//! the GIL released, optionally logged; the run as the raw dict
//! `sph.SimResult` is built from.

use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use sph_sim::{RunResult, Series};

use crate::error::IntoPy;
use crate::json::to_py;
use crate::sim::scenario::Scenario;
use crate::util::path_arg;

/// Every signal of a run as `{flat name: array}`.
pub(crate) fn series_dict<'py>(py: Python<'py>, s: &Series) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (name, v) in s.columns() {
        d.set_item(name, PyArray1::from_slice(py, v))?;
    }
    Ok(d)
}

/// A run as the raw dict `sph.SimResult` is built from.
fn run_dict<'py>(py: Python<'py>, r: &RunResult) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("scheme", r.metrics.scheme.as_str())?;
    d.set_item(
        "scenario",
        Scenario {
            inner: r.scenario.clone(),
        },
    )?;
    d.set_item("metrics", to_py(py, &r.metrics)?)?;
    d.set_item("signals", series_dict(py, &r.series)?)?;
    d.set_item("stick_slip_events", r.stick_slip_events)?;
    d.set_item("mode_fallbacks", r.mode_fallbacks)?;
    Ok(d)
}

/// Runs `scheme` (default: the scenario's `controller.scheme`) on the robot
/// scenario `scenario` (a built-in name, a TOML path, a dict or a
/// Scenario) in Rust with the GIL released; with `out` (a path), writes
/// the run to that MCAP log, its messages in `log_format` (`json` or
/// `ros2`). `controller`: `"host"` (the simulator's), `"host-f32"` (the
/// board's f32 twin) or `"qemu"` (the PIL image under QEMU). Returns the raw
/// dict of `sph.SimResult`.
#[pyfunction]
#[pyo3(signature = (scenario, scheme = None, out = None, log_format = "json", controller = "host"))]
pub fn simulate<'py>(
    py: Python<'py>,
    scenario: &Bound<'py, PyAny>,
    scheme: Option<String>,
    out: Option<&Bound<'py, PyAny>>,
    log_format: &str,
    controller: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let format = crate::util::parse_name::<sph_sim::LogFormat>(
        "log_format",
        "is not a log format",
        &sph_sim::LogFormat::NAMES,
        log_format,
    )?;
    let controller = sph_sim::pil::ControllerKind::parse("controller", controller).py()?;
    let scheme = scheme
        .as_deref()
        .map(|name| {
            crate::util::parse_name::<sph_core::SchemeName>(
                "scheme",
                "is not a known scheme",
                sph_core::SCHEME_NAMES,
                name,
            )
        })
        .transpose()?;
    let s = Scenario::from_any(scenario)?;
    let out = out.map(|o| path_arg("out", o)).transpose()?;
    let r = py
        .detach(move || sph_sim::run_with(&s, scheme, controller, out.as_deref(), format))
        .py()?;
    run_dict(py, &r)
}
