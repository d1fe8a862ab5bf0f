//! `sph.read_log`: an MCAP log written by sph-sim (`sph.simulate(...,
//! out=...)`, `sph-sim run --out`), read by sph-sim's reader with the GIL
//! released, as plain dicts of numpy arrays.

use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::error::IntoPy;
use crate::json::to_py;
use crate::sim::run::series_dict;
use crate::sim::scenario::Scenario;
use crate::util::path_arg;

/// Reads an MCAP log written by sph-sim: `{"runs": {scheme: {"scheme",
/// "scenario", "metrics" (as stored), "signals" (the run's series, flat
/// names), "channels" ({topic: {"schema", "log_time_s", field: array}})}},
/// "channels": {topic: ...}}` (channels outside any run).
#[pyfunction]
pub fn read_log<'py>(py: Python<'py>, path: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyDict>> {
    let p = path_arg("path", path)?;
    let log = py.detach(move || sph_sim::read_log(&p)).py()?;
    let channels = |chs: &std::collections::BTreeMap<String, sph_sim::Channel>| -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (topic, c) in chs {
            let cd = PyDict::new(py);
            cd.set_item("schema", &c.schema)?;
            cd.set_item("log_time_s", PyArray1::from_slice(py, &c.log_time_s))?;
            for (k, v) in &c.fields {
                cd.set_item(k, PyArray1::from_slice(py, v))?;
            }
            d.set_item(topic, cd)?;
        }
        Ok(d)
    };
    let runs = PyDict::new(py);
    for r in &log.runs {
        let d = PyDict::new(py);
        d.set_item("scheme", r.scheme.as_str())?;
        d.set_item(
            "scenario",
            Scenario {
                inner: r.scenario.clone(),
            },
        )?;
        d.set_item("metrics", to_py(py, &r.stored_metrics)?)?;
        d.set_item("signals", series_dict(py, &r.series().py()?)?)?;
        d.set_item("channels", channels(&r.channels)?)?;
        runs.set_item(r.scheme.as_str(), d)?;
    }
    let out = PyDict::new(py);
    out.set_item("runs", runs)?;
    out.set_item("channels", channels(&log.other_channels)?)?;
    Ok(out)
}
