//! `sph.SweepSpec` and `sph.sweep_spec`: what a Monte Carlo sweep draws
//! (sph-sim's `SweepSpec`, checked before any run), and its chunks run by
//! sph-sim's sweep engine on every core with the GIL released.

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use sph_sim::sweep::{available_threads, Range, Sampling, SweepSpec, Vary};

use crate::error::{param_err, BindError, IntoPy};
use crate::sim::scenario::Scenario;
use crate::sim::table::table_dict;

/// What a Monte Carlo sweep draws (sph-sim's `SweepSpec`): built by
/// `sweep_spec`, checked before any run, picklable (as its JSON), so a
/// distributed sweep ships it with a first run index and a count.
#[pyclass(frozen, module = "sph._sph", name = "SweepSpec")]
#[derive(Debug, Clone)]
pub struct PySweepSpec {
    inner: SweepSpec,
}

#[pymethods]
impl PySweepSpec {
    /// A spec from its JSON text (as `to_json` gives), validated.
    #[new]
    fn new(json: &str) -> PyResult<Self> {
        let inner: SweepSpec = serde_json::from_str(json).map_err(|e| {
            param_err(
                "json",
                "does not parse",
                f64::NAN,
                format!("sweep spec: {e}"),
            )
        })?;
        inner.validate().py()?;
        Ok(PySweepSpec { inner })
    }

    /// The spec as JSON text.
    fn to_json(&self) -> PyResult<String> {
        serde_json::to_string(&self.inner).map_err(|e| BindError::value(e.to_string()).into())
    }

    /// Number of runs.
    #[getter]
    fn runs(&self) -> usize {
        self.inner.runs
    }

    /// Seed of the draws.
    #[getter]
    fn seed(&self) -> u64 {
        self.inner.seed
    }

    /// The schemes run on every draw.
    #[getter]
    fn schemes(&self) -> Vec<&'static str> {
        self.inner.schemes.iter().map(|s| s.as_str()).collect()
    }

    /// The scenario every run starts from.
    #[getter]
    fn scenario(&self) -> Scenario {
        Scenario {
            inner: self.inner.scenario.clone(),
        }
    }

    /// The scenario run `run` runs, exactly as the sweep builds it.
    fn run_scenario(&self, run: usize) -> PyResult<Scenario> {
        Ok(Scenario {
            inner: self.inner.scenario(run).py()?,
        })
    }

    /// Runs `first .. first + count` in Rust on `threads` threads (default:
    /// every core) with the GIL released; returns the chunk's columns.
    #[pyo3(signature = (first, count, threads = None))]
    fn run_chunk<'py>(
        &self,
        py: Python<'py>,
        first: usize,
        count: usize,
        threads: Option<usize>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let threads = threads.unwrap_or_else(available_threads);
        let spec = &self.inner;
        let t = py
            .detach(|| spec.run_chunk(first, count, threads, None))
            .py()?;
        table_dict(py, &t)
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<PySweepSpec>()
            .map(|o| o.get().inner == self.inner)
            .unwrap_or(false)
    }

    fn __repr__(&self) -> String {
        format!(
            "<SweepSpec {:?}: {} runs, seed {}, schemes {:?}>",
            self.inner.scenario.name,
            self.inner.runs,
            self.inner.seed,
            self.schemes()
        )
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let args = (slf.get().to_json()?,).into_pyobject(py)?;
        PyTuple::new(py, [slf.get_type().into_any(), args.into_any()])
    }
}

/// `vary` as sph-sim's list: `{key: (lo, hi)}`, in the dict's order.
fn vary_arg(vary: Option<&Bound<'_, PyDict>>) -> PyResult<Vec<Vary>> {
    let Some(d) = vary else {
        return Ok(Vec::new());
    };
    let mut out = Vec::with_capacity(d.len());
    for (k, v) in d.iter() {
        let key: String = k.extract().map_err(|_| {
            PyErr::from(BindError::type_msg(
                "vary",
                "vary: keys must be str (dotted scenario keys)",
            ))
        })?;
        let (lo, hi): (f64, f64) = v.extract().map_err(|_| {
            PyErr::from(BindError::type_msg(
                "vary",
                format!("vary[{key:?}]: expected a (lo, hi) pair of numbers"),
            ))
        })?;
        out.push(Vary {
            key,
            range: Range::new(lo, hi),
        });
    }
    Ok(out)
}

/// The spec of a Monte Carlo sweep of `scenario` over `n` random draws,
/// checked (every key and range, the scenario at their extremes) before
/// any run: see `sph.sweep`. Draw i depends only on (`seed`, i).
#[pyfunction]
#[pyo3(signature = (scenario, n, seed = 0, schemes = None, slope_deg = None, payload_kg = None, motor_spread = 0.0, delay_spread_s = 0.0, vary = None, sampling = "uniform".to_string(), **kwargs), text_signature = "(scenario, n, seed=0, schemes=None, slope_deg=None, payload_kg=None, motor_spread=0.0, delay_spread_s=0.0, vary=None, sampling='uniform')")]
#[allow(clippy::too_many_arguments)]
pub fn sweep_spec(
    scenario: &Bound<'_, PyAny>,
    #[pyo3(from_py_with = crate::util::arg::uint::n)] n: u64,
    #[pyo3(from_py_with = crate::util::arg::uint::seed)] seed: u64,
    #[pyo3(from_py_with = crate::util::arg::opt_names::schemes)] schemes: Option<Vec<String>>,
    #[pyo3(from_py_with = crate::util::arg::opt_range::slope_deg)] slope_deg: Option<(f64, f64)>,
    #[pyo3(from_py_with = crate::util::arg::opt_range::payload_kg)] payload_kg: Option<(f64, f64)>,
    #[pyo3(from_py_with = crate::util::arg::float::motor_spread)] motor_spread: f64,
    #[pyo3(from_py_with = crate::util::arg::float::delay_spread_s)] delay_spread_s: f64,
    vary: Option<&Bound<'_, PyDict>>,
    #[pyo3(from_py_with = crate::util::arg::text::sampling)] sampling: String,
    kwargs: Option<&Bound<'_, pyo3::types::PyDict>>,
) -> PyResult<PySweepSpec> {
    crate::error::fn_keywords("sweep_spec", kwargs)?;
    let n = usize::try_from(n).map_err(|_| {
        crate::error::param_err(
            "n",
            "is out of range",
            n as f64,
            format!("n = {n} is out of range"),
        )
    })?;
    let mut spec = SweepSpec::new(Scenario::from_any(scenario)?, n);
    spec.seed = seed;
    if let Some(s) = schemes {
        spec.schemes = s
            .iter()
            .map(|n| sph_sim::names::parse_scheme(n))
            .collect::<sph_sim::Result<_>>()
            .py()?;
    }
    spec.slope_deg = slope_deg.map(|(lo, hi)| Range::new(lo, hi));
    spec.payload_kg = payload_kg.map(|(lo, hi)| Range::new(lo, hi));
    spec.motor_spread = motor_spread;
    spec.delay_spread_s = delay_spread_s;
    spec.vary = vary_arg(vary)?;
    spec.sampling = sampling.parse::<Sampling>().py()?;
    spec.validate().py()?;
    Ok(PySweepSpec { inner: spec })
}
