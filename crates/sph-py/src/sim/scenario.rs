//! `sph.Scenario`: sph-sim's robot scenario, built from a built-in name, a
//! TOML file or text, or a dict of its keys (nested or dotted), and
//! overridden by dicts.

use std::path::PathBuf;

use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use sph_sim::Scenario as SimScenario;

use crate::error::{param_err, BindError, IntoPy};
use crate::json::to_py;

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
    Err(BindError::type_msg(
        key,
        format!(
            "{key}: a scenario value must be a dict, list, bool, int, float or str, not {}",
            obj.get_type().name()?
        ),
    )
    .into())
}

/// A Python dict as a TOML table; dotted keys (`"terrain.slope_deg"`) nest.
pub(crate) fn dict_to_table(prefix: &str, d: &Bound<'_, PyDict>) -> PyResult<toml::Table> {
    let mut t = toml::Table::new();
    for (k, v) in d.iter() {
        let k: String = k.extract().map_err(|_| {
            let param = if prefix.is_empty() {
                "scenario"
            } else {
                prefix
            };
            let at = if prefix.is_empty() {
                String::new()
            } else {
                format!("{prefix}: ")
            };
            PyErr::from(BindError::type_msg(
                param,
                format!("{at}scenario keys must be str"),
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
                Some(toml::Value::String(b)) => SimScenario::builtin(&b).py()?,
                Some(_) => {
                    return Err(param_err(
                        "base",
                        "must be a built-in name",
                        f64::NAN,
                        "base: expected the name of a built-in scenario".to_string(),
                    ))
                }
            };
            return base.merged(&table).py();
        }
        let text: String = if let Ok(s) = source.cast::<PyString>() {
            s.to_cow()?.into_owned()
        } else if source.hasattr("__fspath__")? {
            let p: PathBuf = source.extract()?;
            return SimScenario::from_path(&p).py();
        } else {
            return Err(BindError::type_msg(
                "scenario",
                format!(
                    "scenario must be a built-in name, a path, a dict or a Scenario, not {}",
                    source.get_type().name()?
                ),
            )
            .into());
        };
        SimScenario::load(&text).py()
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
            (None, Some(t)) => SimScenario::from_toml_str(t).py()?,
            (Some(src), None) => Scenario::from_any(src)?,
            (None, None) => SimScenario::paper(),
        };
        if let Some(o) = overrides {
            s = s.merged(&dict_to_table("", o)?).py()?;
        }
        Ok(Scenario { inner: s })
    }

    /// This scenario with `overrides` (a dict, nested or dotted keys) applied.
    fn with_overrides(&self, overrides: &Bound<'_, PyDict>) -> PyResult<Self> {
        Ok(Scenario {
            inner: self.inner.merged(&dict_to_table("", overrides)?).py()?,
        })
    }

    /// The scenario as a TOML document (every key).
    fn to_toml(&self) -> PyResult<String> {
        self.inner.to_toml().py()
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
        self.inner.pulse_mm().py()
    }

    /// Simulated time of a run (motion plus hold), s.
    #[getter]
    fn duration_s(&self) -> PyResult<f64> {
        self.inner.duration_s().py()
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
        let text = slf.get().inner.to_toml().py()?;
        let args = (py.None(), py.None(), text).into_pyobject(py)?;
        PyTuple::new(py, [slf.get_type().into_any(), args.into_any()])
    }
}
