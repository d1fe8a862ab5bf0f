//! `sph.FrictionCompensator`: eq. 38 of the paper, bound from sph-core.

use numpy::{IntoPyArray, PyArray1};
use pyo3::prelude::*;
use pyo3::types::PyTuple;
use sph_core::{FrictionParams, InBand, KickModelInput};

use crate::error::{check_finite, IntoPy};
use crate::util::{finite_vec, parse_name, same_len};

/// Parses an in-band rule name.
pub(crate) fn in_band_from(name: &str) -> PyResult<InBand> {
    parse_name("in_band", "is not a known rule", &InBand::NAMES, name)
}

/// Parses the minimum-kick row's model input ("command" or "plant").
fn kick_model_input_from(name: &str) -> PyResult<KickModelInput> {
    parse_name(
        "kick_model_input",
        "is not a known model input",
        &KickModelInput::NAMES,
        name,
    )
}

/// The Python name of an in-band rule.
pub(crate) fn in_band_name(r: InBand) -> &'static str {
    r.as_str()
}

/// The friction compensator of eq. 38 (`V_r` the command, `e = θ* − θ`):
///
/// - `|e| <= band_rad`: the in-band rule: "zero" (sp-pid),
///   "hold-last" (hold the last output: eq. 38 as printed) or "hold-load"
///   (hold the load-equivalent voltage −d̂ from the scheme's disturbance
///   estimate, which stops cleanly under stiction) or "hold-load-pulse"
///   (sph's default, SP-H's rule from the simulator to the firmware:
///   "hold-load", and outside the band, once held by stiction — no encoder
///   edge for the time the model needs to move one count of the paper's
///   4-count encoder under the minimum kick — hold −d̂ with one-sample
///   pulses toward the reference; a motor that gets no edge through 8
///   samples at saturation is stalled: the voltage is limited to ±min_v
///   until the next edge and the controller's `last_fault` is "stall");
/// - `|V_r| + coulomb_v <= min_v`: the minimum kick `min_v·sign(V_r)`;
/// - otherwise `V_r + coulomb_v·sign(V_r)`.
///
/// Args:
///     min_v: minimum kick V_f^min, V, >= 0 (paper: 0.9).
///     coulomb_v: Coulomb equivalent V_f^K, V, >= 0 (paper: 0.2898).
///     band_rad: error band e_min, motor-shaft rad, >= 0 (paper: 2 counts of
///         its 4-count encoder = π; for another encoder use `for_plant`).
///     in_band: "zero", "hold-last", "hold-load" or "hold-load-pulse".
///     kick_model_input: what a controller's models get in the minimum-kick
///         row: "command" (V_r, sph's default) or "plant" (V_c − V_f^K·sign(V_c),
///         what reaches the plant's linear part; docs/model-inputs.md).
///
/// Which in-band rule is the default here and elsewhere: docs/in-band-rules.md
/// ("The four in-band rules").
#[pyclass(module = "sph._sph")]
#[derive(Debug, Clone, Copy)]
pub struct FrictionCompensator {
    pub(crate) inner: sph_core::FrictionCompensator<f64>,
}

impl FrictionCompensator {
    /// The parameters.
    pub(crate) fn params(&self) -> FrictionParams {
        self.inner.params()
    }
}

#[pymethods]
impl FrictionCompensator {
    #[new]
    #[pyo3(signature = (min_v = 0.9, coulomb_v = 0.2898, band_rad = std::f64::consts::PI, in_band = "hold-load-pulse".to_string(), kick_model_input = "command".to_string(), **kwargs), text_signature = "(min_v=0.9, coulomb_v=0.2898, band_rad=3.141592653589793, in_band='hold-load-pulse', kick_model_input='command')")]
    fn new(
        #[pyo3(from_py_with = crate::util::arg::float::min_v)] min_v: f64,
        #[pyo3(from_py_with = crate::util::arg::float::coulomb_v)] coulomb_v: f64,
        #[pyo3(from_py_with = crate::util::arg::float::band_rad)] band_rad: f64,
        #[pyo3(from_py_with = crate::util::arg::text::in_band)] in_band: String,
        #[pyo3(from_py_with = crate::util::arg::text::kick_model_input)] kick_model_input: String,
        kwargs: Option<&Bound<'_, pyo3::types::PyDict>>,
    ) -> PyResult<Self> {
        crate::error::class_keywords::<Self>(kwargs)?;
        let params = FrictionParams {
            min_v,
            coulomb_v,
            band_rad,
            in_band: in_band_from(&in_band)?,
            kick_model_input: kick_model_input_from(&kick_model_input)?,
            rest_samples: sph_core::PAPER_REST_SAMPLES,
        };
        Ok(FrictionCompensator {
            inner: sph_core::FrictionCompensator::new(params).py()?,
        })
    }

    /// The paper's values (0.9 V, 0.2898 V, 2 pulses = π rad) with the
    /// in-band rule `in_band` (the paper's new scheme: "hold-last").
    #[staticmethod]
    #[pyo3(signature = (in_band = "hold-last"))]
    fn paper(in_band: &str) -> PyResult<Self> {
        Ok(FrictionCompensator {
            inner: sph_core::FrictionCompensator::new(FrictionParams::paper(in_band_from(
                in_band,
            )?))
            .py()?,
        })
    }

    /// A compensator for `plant` sampled at `ts` (s) whose band and minimum
    /// kick do not limit-cycle (sph-core's design rule, docs/your-motor.md):
    /// give `min_v` (V; default 0.9) and get the smallest band, in whole
    /// counts of the plant's encoder, with 2·band_rad >= Δ + q (Δ the
    /// shaft's travel after a kick lasting until the loop sees it, q one
    /// count); or give `band_rad` (rad) and get the largest such kick.
    /// `coulomb_v` (V) is the compensator's Coulomb equivalent and the
    /// plant's friction the rule assumes (0: the frictionless worst case).
    /// `in_band`: None for the default rule (FrictionCompensator's).
    /// The plant needs an encoder (`Plant(..., counts_per_turn=...)`).
    #[staticmethod]
    #[pyo3(signature = (plant, ts = 0.025, *, min_v = None, band_rad = None, coulomb_v = 0.2898, in_band = None), text_signature = "(plant, ts=0.025, *, min_v=None, band_rad=None, coulomb_v=0.2898, in_band=None)")]
    fn for_plant(
        #[pyo3(from_py_with = crate::plant::arg::plant)] plant: crate::plant::Plant,
        #[pyo3(from_py_with = crate::util::arg::float::ts)] ts: f64,
        #[pyo3(from_py_with = crate::util::arg::opt_float::min_v)] min_v: Option<f64>,
        #[pyo3(from_py_with = crate::util::arg::opt_float::band_rad)] band_rad: Option<f64>,
        #[pyo3(from_py_with = crate::util::arg::float::coulomb_v)] coulomb_v: f64,
        #[pyo3(from_py_with = crate::util::arg::opt_text::in_band)] in_band: Option<String>,
    ) -> PyResult<Self> {
        let p = &plant.inner;
        if p.encoder.is_none() {
            return Err(crate::error::param_err(
                "plant",
                "has no encoder",
                f64::NAN,
                "plant has no encoder: the band is a number of its counts \
                 (build it with Plant(..., counts_per_turn=...))",
            ));
        }
        let design = match (min_v, band_rad) {
            (Some(_), Some(_)) => return Err(crate::error::param_err(
                "band_rad",
                "conflicts with min_v",
                f64::NAN,
                "give min_v (the rule sets band_rad) or band_rad (the rule sets min_v), not both",
            )),
            (None, Some(b)) => sph_core::max_kick_v(p, ts, b, coulomb_v),
            (m, None) => sph_core::friction_band_rad(p, ts, m.unwrap_or(0.9), coulomb_v),
        }
        .py_renamed(&[("ts_s", "ts")])?;
        let params = FrictionParams {
            min_v: design.min_v,
            coulomb_v,
            band_rad: design.band_rad,
            in_band: match in_band {
                Some(name) => in_band_from(&name)?,
                None => InBand::default(),
            },
            kick_model_input: KickModelInput::Command,
            rest_samples: sph_core::PAPER_REST_SAMPLES,
        }
        .with_encoder(p, ts, p.rad_per_count().unwrap_or(f64::NAN))
        .py_renamed(&[("ts_s", "ts")])?;
        Ok(FrictionCompensator {
            inner: sph_core::FrictionCompensator::new(params).py()?,
        })
    }

    /// V_c, V, for command `command_v` (V), raw tracking error `error_rad`
    /// (rad) and the scheme's disturbance estimate `disturbance_v` (V), the
    /// motor taken as moving (the compensator alone sees no encoder: rest,
    /// pulses and stall need a controller's step). Updates the held voltage.
    #[pyo3(signature = (command_v, error_rad, disturbance_v = 0.0))]
    fn compensate(
        &mut self,
        #[pyo3(from_py_with = crate::util::arg::float::command_v)] command_v: f64,
        #[pyo3(from_py_with = crate::util::arg::float::error_rad)] error_rad: f64,
        #[pyo3(from_py_with = crate::util::arg::float::disturbance_v)] disturbance_v: f64,
    ) -> PyResult<f64> {
        check_finite("command_v", command_v)?;
        check_finite("error_rad", error_rad)?;
        check_finite("disturbance_v", disturbance_v)?;
        Ok(self.inner.compensate(command_v, error_rad, disturbance_v))
    }

    /// `compensate` over arrays, sample after sample (V); `disturbance_v`
    /// defaults to zeros.
    #[pyo3(signature = (command_v, error_rad, disturbance_v = None))]
    fn compensate_many<'py>(
        &mut self,
        py: Python<'py>,
        #[pyo3(from_py_with = crate::util::arg::array::command_v)] command_v: Vec<f64>,
        #[pyo3(from_py_with = crate::util::arg::array::error_rad)] error_rad: Vec<f64>,
        #[pyo3(from_py_with = crate::util::arg::opt_array::disturbance_v)] disturbance_v: Option<
            Vec<f64>,
        >,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let c = finite_vec("command_v", command_v)?;
        let e = finite_vec("error_rad", error_rad)?;
        same_len(("command_v", c.len()), ("error_rad", e.len()))?;
        let d = match disturbance_v {
            Some(d) => finite_vec("disturbance_v", d)?,
            None => vec![0.0; c.len()],
        };
        same_len(("command_v", c.len()), ("disturbance_v", d.len()))?;
        let mut inner = self.inner;
        let (out, inner): (Vec<f64>, _) = py.detach(move || {
            let out = c
                .iter()
                .zip(&e)
                .zip(&d)
                .map(|((&c, &e), &d)| inner.compensate(c, e, d))
                .collect();
            (out, inner)
        });
        self.inner = inner;
        Ok(out.into_pyarray(py))
    }

    /// Clears the held voltage.
    fn reset(&mut self) {
        self.inner.reset();
    }

    /// V_f^min, V.
    #[getter]
    fn min_v(&self) -> f64 {
        self.params().min_v
    }

    /// V_f^K, V.
    #[getter]
    fn coulomb_v(&self) -> f64 {
        self.params().coulomb_v
    }

    /// e_min, rad.
    #[getter]
    fn band_rad(&self) -> f64 {
        self.params().band_rad
    }

    /// The in-band rule.
    #[getter]
    fn in_band(&self) -> &'static str {
        in_band_name(self.params().in_band)
    }

    /// What a controller's models get in the minimum-kick row.
    #[getter]
    fn kick_model_input(&self) -> &'static str {
        self.params().kick_model_input.as_str()
    }

    fn __repr__(&self) -> String {
        let p = self.params();
        format!(
            "FrictionCompensator(min_v={:?}, coulomb_v={:?}, band_rad={:?}, in_band='{}', kick_model_input='{}')",
            p.min_v,
            p.coulomb_v,
            p.band_rad,
            in_band_name(p.in_band),
            p.kick_model_input
        )
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let p = slf.borrow().params();
        let args = (
            p.min_v,
            p.coulomb_v,
            p.band_rad,
            in_band_name(p.in_band),
            p.kick_model_input.as_str(),
        )
            .into_pyobject(py)?;
        PyTuple::new(py, [slf.get_type().into_any(), args.into_any()])
    }
}

/// The `from_py_with` converter of the `friction` argument (see
/// `crate::util::arg`).
pub(crate) mod arg {
    use pyo3::prelude::*;

    use super::FrictionCompensator;
    use crate::util::instance;

    /// Argument `friction`: a FrictionCompensator (copied) or None.
    pub(crate) fn opt_friction(obj: &Bound<'_, PyAny>) -> PyResult<Option<FrictionCompensator>> {
        if obj.is_none() {
            Ok(None)
        } else {
            instance("friction", "an sph.FrictionCompensator or None", obj).map(Some)
        }
    }
}
