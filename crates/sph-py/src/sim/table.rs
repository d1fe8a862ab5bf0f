//! A sweep's columnar result (sph-sim's `SweepTable`) as the raw chunk
//! dict `sph._sweep` assembles: numpy arrays, one per parameter and per
//! (scheme, metric).

use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use sph_sim::sweep::SweepTable;
use sph_sim::Metrics;

use crate::error::BindError;

/// The columns of runs `first_run .. first_run + runs` of a sweep, as the
/// raw chunk dict `sph._sweep` assembles: `first_run`, `runs`, `drawn`
/// (names of the drawn parameters), `parameters` ({name: array of shape
/// (runs,) or (runs, 4)}), `metrics` ({scheme: {metric: array (runs,)}}),
/// `failures` ([(run, scheme, reason)]).
pub(crate) fn table_dict<'py>(py: Python<'py>, t: &SweepTable) -> PyResult<Bound<'py, PyDict>> {
    let params = PyDict::new(py);
    let drawn = PyList::empty(py);
    for c in &t.parameters {
        if c.width == 1 {
            params.set_item(&c.name, PyArray1::from_slice(py, &c.values))?;
        } else {
            let a = Array2::from_shape_vec((t.runs, c.width), c.values.clone())
                .map_err(|e| BindError::internal(e.to_string()))?;
            params.set_item(&c.name, a.into_pyarray(py))?;
        }
        if c.drawn {
            drawn.append(&c.name)?;
        }
    }
    let metrics = PyDict::new(py);
    for m in &t.metrics {
        let d = PyDict::new(py);
        for (name, col) in Metrics::NUMERIC.iter().zip(&m.columns) {
            d.set_item(name, PyArray1::from_slice(py, col))?;
        }
        metrics.set_item(m.scheme.as_str(), d)?;
    }
    let failures = PyList::empty(py);
    for f in &t.failures {
        failures.append((f.run, f.scheme.as_str(), &f.reason))?;
    }
    let out = PyDict::new(py);
    out.set_item("first_run", t.first_run)?;
    out.set_item("runs", t.runs)?;
    out.set_item("drawn", drawn)?;
    out.set_item("parameters", params)?;
    out.set_item("metrics", metrics)?;
    out.set_item("failures", failures)?;
    Ok(out)
}
