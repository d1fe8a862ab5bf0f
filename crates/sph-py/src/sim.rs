//! The robot simulator of `sph-sim`: `sph.Scenario`, `sph.simulate`,
//! `sph.read_log` and the Monte Carlo `sph.sweep` (sph-sim's sweep engine,
//! on every core, the GIL released). Glue only: no draws or runner here.

use std::path::PathBuf;

use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use sph_sim::sweep::{available_threads, Range, Sampling, SweepSpec, SweepTable, Vary};
use sph_sim::{Metrics, RunResult, Scenario as SimScenario, Series};

use crate::error::param_err;

/// `sph_sim::Result<T>` → `PyResult<T>` through the one mapping
/// ([`crate::error::sim_err`]).
trait SimPy<T> {
    fn sim(self) -> PyResult<T>;
}

impl<T> SimPy<T> for sph_sim::Result<T> {
    fn sim(self) -> PyResult<T> {
        self.map_err(crate::error::sim_err)
    }
}

/// A JSON value as the equivalent Python object.
fn json_to_py<'py>(py: Python<'py>, v: &serde_json::Value) -> PyResult<Bound<'py, PyAny>> {
    use serde_json::Value as V;
    Ok(match v {
        V::Null => py.None().into_bound(py),
        V::Bool(b) => PyBool::new(py, *b).to_owned().into_any(),
        V::Number(n) => match (n.as_i64(), n.as_f64()) {
            (Some(i), _) => i.into_pyobject(py)?.into_any(),
            (None, Some(f)) => PyFloat::new(py, f).into_any(),
            (None, None) => PyFloat::new(py, f64::NAN).into_any(),
        },
        V::String(s) => PyString::new(py, s).into_any(),
        V::Array(a) => {
            let items = a
                .iter()
                .map(|x| json_to_py(py, x))
                .collect::<PyResult<Vec<_>>>()?;
            PyList::new(py, items)?.into_any()
        }
        V::Object(m) => {
            let d = PyDict::new(py);
            for (k, x) in m {
                d.set_item(k, json_to_py(py, x)?)?;
            }
            d.into_any()
        }
    })
}

/// A serialisable value as a Python object (through JSON).
pub(crate) fn to_py<'py, T: serde::Serialize>(
    py: Python<'py>,
    v: &T,
) -> PyResult<Bound<'py, PyAny>> {
    let j = serde_json::to_value(v).map_err(|e| PyValueError::new_err(e.to_string()))?;
    json_to_py(py, &j)
}

/// A Python value as a TOML value (dict, list/tuple, bool, int, float, str;
/// numpy scalars and arrays through `tolist()`).
fn py_to_toml(key: &str, obj: &Bound<'_, PyAny>) -> PyResult<toml::Value> {
    if let Ok(d) = obj.cast::<PyDict>() {
        return Ok(toml::Value::Table(dict_to_table(key, d)?));
    }
    if obj.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(obj.extract::<bool>()?));
    }
    if obj.is_instance_of::<PyInt>() {
        return obj.extract::<i64>().map(toml::Value::Integer).map_err(|_| {
            param_err(
                key,
                "is out of range",
                f64::NAN,
                format!("{key}: integer out of the 64-bit range"),
            )
        });
    }
    if obj.is_instance_of::<PyFloat>() {
        return Ok(toml::Value::Float(obj.extract::<f64>()?));
    }
    if let Ok(s) = obj.cast::<PyString>() {
        return Ok(toml::Value::String(s.to_cow()?.into_owned()));
    }
    if obj.is_instance_of::<PyList>() || obj.is_instance_of::<PyTuple>() {
        let items = obj
            .try_iter()?
            .map(|x| py_to_toml(key, &x?))
            .collect::<PyResult<Vec<_>>>()?;
        return Ok(toml::Value::Array(items));
    }
    if obj.hasattr("tolist")? {
        let plain = obj.call_method0("tolist")?;
        if !plain.is(obj) {
            return py_to_toml(key, &plain);
        }
    }
    Err(PyTypeError::new_err(format!(
        "{key}: a scenario value must be a dict, list, bool, int, float or str, not {}",
        obj.get_type().name()?
    )))
}

/// A Python dict as a TOML table; dotted keys (`"terrain.slope_deg"`) nest.
fn dict_to_table(prefix: &str, d: &Bound<'_, PyDict>) -> PyResult<toml::Table> {
    let mut t = toml::Table::new();
    for (k, v) in d.iter() {
        let k: String = k.extract().map_err(|_| {
            PyTypeError::new_err(format!(
                "{}scenario keys must be str",
                if prefix.is_empty() {
                    String::new()
                } else {
                    format!("{prefix}: ")
                }
            ))
        })?;
        let full = if prefix.is_empty() {
            k.clone()
        } else {
            format!("{prefix}.{k}")
        };
        let value = py_to_toml(&full, &v)?;
        let mut parts: Vec<&str> = k.split('.').collect();
        let last = parts.pop().unwrap_or_default();
        let mut cur = &mut t;
        for p in parts {
            let entry = cur
                .entry(p.to_string())
                .or_insert_with(|| toml::Value::Table(toml::Table::new()));
            cur = match entry {
                toml::Value::Table(inner) => inner,
                _ => {
                    return Err(param_err(
                        &full,
                        "conflicts with another key",
                        f64::NAN,
                        format!("{full}: `{p}` is given both as a value and as a table"),
                    ))
                }
            };
        }
        match (cur.get_mut(last), value) {
            (Some(toml::Value::Table(old)), toml::Value::Table(new)) => old.extend(new),
            (_, value) => {
                cur.insert(last.to_string(), value);
            }
        }
    }
    Ok(t)
}

/// A robot scenario of sph-sim: robot, motors, terrain, trajectory,
/// controller, friction compensator (the keys of sph-sim's TOML files).
///
/// Args:
///     source: a built-in name (see `BUILTIN_NAMES`), a path to a TOML file
///         (str or os.PathLike), a dict of the same keys (nested or dotted,
///         missing keys from "paper", or from the built-in named by "base"),
///         or a Scenario. Default: "paper".
///     overrides: a dict of keys (nested or dotted, e.g.
///         {"terrain.slope_deg": 10}) applied on top.
///     toml: the text of a TOML scenario instead of `source`.
///
/// Immutable and picklable. Motor angles are motor-shaft rad, positions m,
/// times s (see sph-sim's README for every key and unit).
#[pyclass(frozen, module = "sph._sph")]
#[derive(Debug, Clone)]
pub struct Scenario {
    pub(crate) inner: SimScenario,
}

impl Scenario {
    /// Any accepted scenario source as a scenario.
    pub(crate) fn from_any(source: &Bound<'_, PyAny>) -> PyResult<SimScenario> {
        if let Ok(s) = source.cast::<Scenario>() {
            return Ok(s.get().inner.clone());
        }
        if let Ok(d) = source.cast::<PyDict>() {
            let mut table = dict_to_table("", d)?;
            let base = match table.remove("base") {
                None => SimScenario::paper(),
                Some(toml::Value::String(b)) => SimScenario::builtin(&b).sim()?,
                Some(_) => {
                    return Err(param_err(
                        "base",
                        "must be a built-in name",
                        f64::NAN,
                        "base: expected the name of a built-in scenario".to_string(),
                    ))
                }
            };
            return base.merged(&table).sim();
        }
        let text: String = if let Ok(s) = source.cast::<PyString>() {
            s.to_cow()?.into_owned()
        } else if source.hasattr("__fspath__")? {
            let p: PathBuf = source.extract()?;
            return SimScenario::from_path(&p).sim();
        } else {
            return Err(PyTypeError::new_err(format!(
                "scenario must be a built-in name, a path, a dict or a Scenario, not {}",
                source.get_type().name()?
            )));
        };
        SimScenario::load(&text).sim()
    }
}

#[pymethods]
impl Scenario {
    /// Names of the built-in scenarios.
    #[classattr]
    #[allow(non_snake_case)]
    fn BUILTIN_NAMES() -> Vec<&'static str> {
        sph_sim::BUILTIN_NAMES.to_vec()
    }

    #[new]
    #[pyo3(signature = (source = None, overrides = None, toml = None))]
    fn new(
        source: Option<&Bound<'_, PyAny>>,
        overrides: Option<&Bound<'_, PyDict>>,
        toml: Option<&str>,
    ) -> PyResult<Self> {
        let mut s = match (source, toml) {
            (Some(_), Some(_)) => {
                return Err(param_err(
                    "toml",
                    "conflicts with source",
                    f64::NAN,
                    "give either source or toml, not both".to_string(),
                ))
            }
            (None, Some(t)) => SimScenario::from_toml_str(t).sim()?,
            (Some(src), None) => Scenario::from_any(src)?,
            (None, None) => SimScenario::paper(),
        };
        if let Some(o) = overrides {
            s = s.merged(&dict_to_table("", o)?).sim()?;
        }
        Ok(Scenario { inner: s })
    }

    /// This scenario with `overrides` (a dict, nested or dotted keys) applied.
    fn with_overrides(&self, overrides: &Bound<'_, PyDict>) -> PyResult<Self> {
        Ok(Scenario {
            inner: self.inner.merged(&dict_to_table("", overrides)?).sim()?,
        })
    }

    /// The scenario as a TOML document (every key).
    fn to_toml(&self) -> PyResult<String> {
        self.inner.to_toml().sim()
    }

    /// The scenario as a nested dict (every key).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_py(py, &self.inner)
    }

    /// Name.
    #[getter]
    fn name(&self) -> &str {
        &self.inner.name
    }

    /// One line on what it shows.
    #[getter]
    fn description(&self) -> &str {
        &self.inner.description
    }

    /// The scheme it runs by default (`controller.scheme`).
    #[getter]
    fn scheme(&self) -> &'static str {
        self.inner.controller.scheme.as_str()
    }

    /// Robot plus payload, kg.
    #[getter]
    fn total_mass_kg(&self) -> f64 {
        self.inner.total_mass_kg()
    }

    /// One encoder pulse as chassis travel, mm (`R·(2π/counts)/n`).
    #[getter]
    fn pulse_mm(&self) -> PyResult<f64> {
        self.inner.pulse_mm().sim()
    }

    /// Simulated time of a run (motion plus hold), s.
    #[getter]
    fn duration_s(&self) -> PyResult<f64> {
        self.inner.duration_s().sim()
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<Scenario>()
            .map(|o| o.get().inner == self.inner)
            .unwrap_or(false)
    }

    fn __repr__(&self) -> String {
        format!(
            "<Scenario {:?}: {}>",
            self.inner.name, self.inner.description
        )
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let text = slf.get().inner.to_toml().sim()?;
        let args = (py.None(), py.None(), text).into_pyobject(py)?;
        PyTuple::new(py, [slf.get_type().into_any(), args.into_any()])
    }
}

/// Every signal of a run as `{flat name: array}`.
fn series_dict<'py>(py: Python<'py>, s: &Series) -> PyResult<Bound<'py, PyDict>> {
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

/// A path argument (str or os.PathLike).
fn path_arg(obj: &Bound<'_, PyAny>) -> PyResult<PathBuf> {
    obj.extract::<PathBuf>()
        .map_err(|_| PyTypeError::new_err("a path must be a str or os.PathLike"))
}

/// Runs `scheme` (default: the scenario's `controller.scheme`) on the robot
/// scenario `scenario` (a built-in name, a TOML path, a dict or a
/// Scenario) in Rust with the GIL released; with `out` (a path), writes
/// the run to that MCAP log. Returns the raw dict of `sph.SimResult`.
#[pyfunction]
#[pyo3(signature = (scenario, scheme = None, out = None))]
pub fn simulate<'py>(
    py: Python<'py>,
    scenario: &Bound<'py, PyAny>,
    scheme: Option<String>,
    out: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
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
    let out = out.map(path_arg).transpose()?;
    let r = py
        .detach(move || sph_sim::run(&s, scheme, out.as_deref()))
        .sim()?;
    run_dict(py, &r)
}

/// Reads an MCAP log written by sph-sim: `{"runs": {scheme: {"scheme",
/// "scenario", "metrics" (as stored), "signals" (the run's series, flat
/// names), "channels" ({topic: {"schema", "log_time_s", field: array}})}},
/// "channels": {topic: ...}}` (channels outside any run).
#[pyfunction]
pub fn read_log<'py>(py: Python<'py>, path: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyDict>> {
    let p = path_arg(path)?;
    let log = py.detach(move || sph_sim::read_log(&p)).sim()?;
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
        d.set_item("signals", series_dict(py, &r.series().sim()?)?)?;
        d.set_item("channels", channels(&r.channels)?)?;
        runs.set_item(r.scheme.as_str(), d)?;
    }
    let out = PyDict::new(py);
    out.set_item("runs", runs)?;
    out.set_item("channels", channels(&log.other_channels)?)?;
    Ok(out)
}

/// The columns of runs `first_run .. first_run + runs` of a sweep, as the
/// raw chunk dict `sph._sweep` assembles: `first_run`, `runs`, `drawn`
/// (names of the drawn parameters), `parameters` ({name: array of shape
/// (runs,) or (runs, 4)}), `metrics` ({scheme: {metric: array (runs,)}}),
/// `failures` ([(run, scheme, reason)]).
fn table_dict<'py>(py: Python<'py>, t: &SweepTable) -> PyResult<Bound<'py, PyDict>> {
    let params = PyDict::new(py);
    let drawn = PyList::empty(py);
    for c in &t.parameters {
        if c.width == 1 {
            params.set_item(&c.name, PyArray1::from_slice(py, &c.values))?;
        } else {
            let a = Array2::from_shape_vec((t.runs, c.width), c.values.clone())
                .map_err(|e| PyValueError::new_err(e.to_string()))?;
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
        inner.validate().sim()?;
        Ok(PySweepSpec { inner })
    }

    /// The spec as JSON text.
    fn to_json(&self) -> PyResult<String> {
        serde_json::to_string(&self.inner).map_err(|e| PyValueError::new_err(e.to_string()))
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
            inner: self.inner.scenario(run).sim()?,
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
            .sim()?;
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
        let key: String = k
            .extract()
            .map_err(|_| PyTypeError::new_err("vary: keys must be str (dotted scenario keys)"))?;
        let (lo, hi): (f64, f64) = v.extract().map_err(|_| {
            PyTypeError::new_err(format!(
                "vary[{key:?}]: expected a (lo, hi) pair of numbers"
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
            .sim()?;
    }
    spec.slope_deg = slope_deg.map(|(lo, hi)| Range::new(lo, hi));
    spec.payload_kg = payload_kg.map(|(lo, hi)| Range::new(lo, hi));
    spec.motor_spread = motor_spread;
    spec.delay_spread_s = delay_spread_s;
    spec.vary = vary_arg(vary)?;
    spec.sampling = sampling.parse::<Sampling>().sim()?;
    spec.validate().sim()?;
    Ok(PySweepSpec { inner: spec })
}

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

/// The operating envelope's draws (`sph_sim::envelope::EnvelopeSpec`, the
/// CLI's `sph-sim envelope`): `slope_deg`, `payload_kg` (lo, hi),
/// `motor_spread`, `delay_spread_s`, and `vary` ({key: (lo, hi)}: the
/// trajectory's length and heading), plus `headings_deg` (the CLI's
/// directions of ascent).
#[pyfunction]
pub fn envelope_draws(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let spec = sph_sim::envelope::EnvelopeSpec::new(SimScenario::paper(), 0);
    let vary = PyDict::new(py);
    for v in spec.sweep(0.0).sim()?.vary {
        vary.set_item(v.key, (v.range.lo, v.range.hi))?;
    }
    let d = PyDict::new(py);
    d.set_item("slope_deg", (spec.slope_deg.lo, spec.slope_deg.hi))?;
    d.set_item("payload_kg", (spec.payload_kg.lo, spec.payload_kg.hi))?;
    d.set_item("motor_spread", spec.motor_spread)?;
    d.set_item("delay_spread_s", spec.delay_spread_s)?;
    d.set_item("vary", vary)?;
    d.set_item("headings_deg", spec.headings_deg)?;
    Ok(d)
}
