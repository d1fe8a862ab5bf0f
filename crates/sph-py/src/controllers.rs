//! The control schemes: `sph.Controller` (the common step API) and one
//! subclass per scheme, `sph.SP`, `sph.SPH`, `sph.SPPID`.
//!
//! Each wraps `sph_core::AnyScheme<f64, CAPACITY>` and, when a friction
//! compensator is given, an `sph_core::Drive` (eq. 38 + saturation) through
//! which `step` actuates; otherwise the scheme's own output limit applies.

use numpy::{IntoPyArray, PyArray1};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use sph_core::{
    AnyScheme, Drive, DsmcIsConfig, FaultKind, FrictionParams, HDiscretisation, PdGains, Scheme,
    Signals, SmithConfig, SpFConfig, SpImpactConfig, SpPidConfig,
};

use crate::error::{check_finite, param_err, IntoPy};
use crate::friction::FrictionCompensator;
use crate::plant::Plant;
use crate::tuning::{parse_poles, pid_defaults};
use crate::util::{finite_vec, same_len};

/// Capacity of every controller's delay line, samples: the model delay may
/// be at most `CAPACITY·ts`.
pub const CAPACITY: usize = 512;

/// The scheme type every binding holds.
pub(crate) type Inner = AnyScheme<f64, CAPACITY>;

/// Names of the H(s) discretisations, as Python spells them.
const H_METHODS: [&str; 3] = ["tustin", "backward-euler", "matched-pole"];

/// Parses an H(s) discretisation name.
pub(crate) fn h_method_from(name: &str) -> PyResult<HDiscretisation> {
    match name {
        "tustin" => Ok(HDiscretisation::Tustin),
        "backward-euler" => Ok(HDiscretisation::BackwardEuler),
        "matched-pole" => Ok(HDiscretisation::MatchedPole),
        _ => Err(param_err(
            "h_method",
            "is not a known method",
            f64::NAN,
            format!(
                "h_method = {name:?} is not one of {}",
                H_METHODS.map(|n| format!("{n:?}")).join(", ")
            ),
        )),
    }
}

/// The Python name of an H(s) discretisation.
fn h_method_name(m: HDiscretisation) -> &'static str {
    m.as_str()
}

/// The error raised when a step would leave a non-finite state.
fn overflow_err(what: &str) -> PyErr {
    PyValueError::new_err(format!(
        "{what}: the inputs drive the controller's state out of the finite f64 range; \
         nothing was changed"
    ))
}

/// True if the last step overflowed the state (the core then re-initialised
/// the scheme and output 0 V).
///
/// Also true if a reported signal is not finite: the model error is a
/// diagnostic accumulator the core's finiteness check does not cover, and it
/// can reach ±inf for angles near the f64 limit.
fn overflowed(inner: &Inner) -> bool {
    let f = inner.fault_status();
    let s = inner.signals();
    (f.active && f.last == Some(FaultKind::NonFiniteState))
        || ![
            s.reference_rad,
            s.measured_rad,
            s.prediction_rad,
            s.model_error_rad,
            s.h_v,
            s.command_v,
            s.applied_v,
            s.linear_v,
            s.disturbance_estimate_v,
        ]
        .iter()
        .all(|x| x.is_finite())
}

/// The Python name of a fault.
fn fault_name(k: FaultKind) -> &'static str {
    k.as_str()
}

/// The error for a controller whose scheme is not the one its class wraps
/// (cannot happen through the public constructors).
fn wrong_scheme() -> PyErr {
    PyRuntimeError::new_err("internal error: controller holds another scheme than its class")
}

/// One sample through `drive` if any, else through the scheme's own limit.
#[inline]
fn step_once(inner: &mut Inner, drive: &mut Option<Drive<f64>>, r: f64, y: f64) -> f64 {
    match drive {
        Some(d) => inner.step_with(r, y, d).applied_v,
        None => inner.step(r, y),
    }
}

/// Builds the drive for an optional compensator and a saturation limit.
fn make_drive(
    friction: Option<PyRef<'_, FrictionCompensator>>,
    limit_v: f64,
    limit_name: &str,
) -> PyResult<(Option<Drive<f64>>, Option<FrictionParams>)> {
    match friction {
        None => Ok((None, None)),
        Some(f) => {
            let p = f.params();
            let d = Drive::new(Some(p), limit_v).py_renamed(&[("limit_v", limit_name)])?;
            Ok((Some(d), Some(p)))
        }
    }
}

/// A fresh Python `FrictionCompensator` with parameters `p`.
fn friction_obj(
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

/// Base class of every control scheme: the step API.
///
/// Not constructible itself: build `SP`, `SPH` or `SPPID`. All angles are
/// motor-shaft radians, voltages volts.
#[pyclass(subclass, module = "sph._sph")]
#[derive(Debug, Clone, Copy)]
pub struct Controller {
    pub(crate) inner: Inner,
    pub(crate) drive: Option<Drive<f64>>,
    /// Friction parameters of `drive` (for reprs and pickling).
    friction: Option<FrictionParams>,
    /// Saturation of `drive` (SP-PID's `saturation_v`; the output limit otherwise).
    saturation_v: f64,
}

impl Controller {
    fn new(
        inner: Inner,
        drive: Option<Drive<f64>>,
        friction: Option<FrictionParams>,
        saturation_v: f64,
    ) -> Self {
        Controller {
            inner,
            drive,
            friction,
            saturation_v,
        }
    }

    /// The Smith-predictor configuration (SP, SP-H).
    fn smith(&self) -> PyResult<&SmithConfig> {
        match &self.inner {
            AnyScheme::Sp(s) => Ok(s.config()),
            AnyScheme::SpH(s) => Ok(s.config()),
            _ => Err(wrong_scheme()),
        }
    }

    /// The SP-PID configuration.
    fn pid(&self) -> PyResult<&SpPidConfig> {
        match &self.inner {
            AnyScheme::SpPid(s) => Ok(s.config()),
            _ => Err(wrong_scheme()),
        }
    }

    /// The model inside the predictor and the sample time.
    pub(crate) fn model_ts(&self) -> (sph_core::Plant, f64) {
        match &self.inner {
            AnyScheme::Sp(s) => (s.config().model, s.config().ts_s),
            AnyScheme::SpH(s) => (s.config().model, s.config().ts_s),
            AnyScheme::SpPid(s) => (s.config().model, s.config().ts_s),
            AnyScheme::SpF(s) => (s.config().model, s.config().ts_s),
            AnyScheme::SpImpact(s) => (s.config().model, s.config().ts_s),
            AnyScheme::DsmcIs(s) => (s.config().model, s.config().ts_s),
        }
    }

    /// The scheme's name and a Smith configuration from which sph-sim's
    /// robustness functions rebuild exactly this design, if there is one.
    pub(crate) fn smith_design(&self) -> PyResult<(&'static str, SmithConfig)> {
        let name = self.inner.name();
        let smith = |model, ts_s, gains, lambda_s, output_limit_v| SmithConfig {
            model,
            ts_s,
            gains,
            lambda_s,
            h_method: HDiscretisation::Tustin,
            output_limit_v,
        };
        let custom = |what: &str| {
            PyValueError::new_err(format!(
                "{name}: {what} differ from the default tuning, which is the only one \
                 sph-sim's robustness functions rebuild for this scheme"
            ))
        };
        match &self.inner {
            AnyScheme::Sp(s) => Ok((name, *s.config())),
            AnyScheme::SpH(s) => Ok((name, *s.config())),
            AnyScheme::SpF(s) => {
                let c = s.config();
                Ok((
                    name,
                    smith(c.model, c.ts_s, c.gains, c.filter_s, c.output_limit_v),
                ))
            }
            AnyScheme::SpImpact(s) => {
                let c = s.config();
                Ok((
                    name,
                    smith(c.model, c.ts_s, c.gains, c.t0_s, c.output_limit_v),
                ))
            }
            AnyScheme::SpPid(s) => {
                let c = s.config();
                let d = SpPidConfig::exact(c.model, c.ts_s).py()?;
                if d.gains != c.gains {
                    return Err(custom("the PID gains"));
                }
                Ok((name, SmithConfig::exact(c.model, c.ts_s).py()?))
            }
            AnyScheme::DsmcIs(s) => {
                let c = s.config();
                let gains = PdGains {
                    kp: c.lambda0_per_s2 / c.model.a,
                    kd: (c.lambda1_per_s - c.model.b) / c.model.a,
                    tf_s: 0.0,
                };
                let sc = smith(c.model, c.ts_s, gains, 0.05, c.output_limit_v);
                let d = DsmcIsConfig::from_smith(&sc).py()?;
                let same = |x: f64, y: f64| (x - y).abs() <= 1e-12 * x.abs().max(y.abs());
                if !(same(d.switching_gain_v, c.switching_gain_v)
                    && same(d.boundary_rad_s, c.boundary_rad_s)
                    && d.compensator == c.compensator)
                {
                    return Err(custom("the sliding-mode or inner-PD parameters"));
                }
                Ok((name, sc))
            }
        }
    }

    /// A new Python object of the right subclass holding a copy of `self`.
    fn wrap(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let init = PyClassInitializer::from(*self);
        Ok(match self.inner {
            AnyScheme::Sp(_) => Py::new(py, init.add_subclass(Sp))?.into_any(),
            AnyScheme::SpH(_) => Py::new(py, init.add_subclass(SpH))?.into_any(),
            AnyScheme::SpPid(_) => Py::new(py, init.add_subclass(SpPid))?.into_any(),
            AnyScheme::SpF(_) => Py::new(py, init.add_subclass(SpF))?.into_any(),
            AnyScheme::SpImpact(_) => Py::new(py, init.add_subclass(SpImpact))?.into_any(),
            AnyScheme::DsmcIs(_) => Py::new(py, init.add_subclass(DsmcIs))?.into_any(),
        })
    }

    /// The limit `step` applies when there is no drive, V.
    fn output_limit(&self) -> f64 {
        match &self.inner {
            AnyScheme::Sp(s) => s.config().output_limit_v,
            AnyScheme::SpH(s) => s.config().output_limit_v,
            AnyScheme::SpPid(s) => s.config().command_limit_v,
            AnyScheme::SpF(s) => s.config().output_limit_v,
            AnyScheme::SpImpact(s) => s.config().output_limit_v,
            AnyScheme::DsmcIs(s) => s.config().output_limit_v,
        }
    }

    fn sig(&self) -> &Signals<f64> {
        self.inner.signals()
    }
}

#[pymethods]
impl Controller {
    /// One sample: the reference θ* and the measured angle θ (motor-shaft
    /// rad) in, the voltage to apply (V) out. Goes through the friction
    /// compensator if the controller has one, and always through the
    /// saturation. Raises ParameterError for a non-finite input, and
    /// ValueError (leaving the state unchanged) if the inputs would overflow
    /// the internal state. A measured jump larger than `max_increment_rad`
    /// is an encoder fault: the output is 0 V and `fault_active` is True
    /// until the next valid sample.
    fn step(
        &mut self,
        #[pyo3(from_py_with = crate::util::float)] reference_rad: f64,
        #[pyo3(from_py_with = crate::util::float)] measured_rad: f64,
    ) -> PyResult<f64> {
        check_finite("reference_rad", reference_rad)?;
        check_finite("measured_rad", measured_rad)?;
        let saved = (self.inner, self.drive);
        let v = step_once(
            &mut self.inner,
            &mut self.drive,
            reference_rad,
            measured_rad,
        );
        if overflowed(&self.inner) || !v.is_finite() {
            (self.inner, self.drive) = saved;
            return Err(overflow_err("step"));
        }
        Ok(v)
    }

    /// One sample from encoder counts: the reference is
    /// `reference_counts + reference_frac` pulses, the measurement
    /// `measured_counts` pulses, each `rad_per_count` rad (default π/2: the
    /// paper's 4 pulses per motor turn). Errors and increments are formed in
    /// integers, so they stay exact however far the robot has driven.
    /// Returns the voltage to apply, V.
    #[pyo3(signature = (reference_counts, measured_counts, reference_frac = 0.0, rad_per_count = std::f64::consts::FRAC_PI_2), text_signature = "($self, reference_counts, measured_counts, reference_frac=0.0, rad_per_count=1.5707963267948966)")]
    fn step_counts(
        &mut self,
        #[pyo3(from_py_with = crate::util::int)] reference_counts: i64,
        #[pyo3(from_py_with = crate::util::int)] measured_counts: i64,
        #[pyo3(from_py_with = crate::util::float)] reference_frac: f64,
        #[pyo3(from_py_with = crate::util::float)] rad_per_count: f64,
    ) -> PyResult<f64> {
        check_finite("reference_frac", reference_frac)?;
        if !(rad_per_count.is_finite() && rad_per_count > 0.0) {
            return Err(param_err(
                "rad_per_count",
                sph_core::Reason::NotPositive.as_str(),
                rad_per_count,
                format!("rad_per_count = {rad_per_count} must be > 0"),
            ));
        }
        let saved = (self.inner, self.drive);
        let v = match &mut self.drive {
            Some(d) => {
                self.inner
                    .step_counts(
                        reference_counts,
                        reference_frac,
                        measured_counts,
                        rad_per_count,
                        d,
                    )
                    .applied_v
            }
            None => {
                let limit = sph_core::Saturation::new(self.output_limit()).py()?;
                let mut limit = limit;
                self.inner
                    .step_counts(
                        reference_counts,
                        reference_frac,
                        measured_counts,
                        rad_per_count,
                        &mut limit,
                    )
                    .applied_v
            }
        };
        if overflowed(&self.inner) || !v.is_finite() {
            (self.inner, self.drive) = saved;
            return Err(overflow_err("step_counts"));
        }
        Ok(v)
    }

    /// `step` over arrays, sample after sample, in Rust (the GIL released):
    /// returns the applied voltages, V. This is NOT a closed loop: the
    /// measurements are given (e.g. a recorded log); closed loops come from
    /// the simulators. All-or-nothing: on an error no sample is committed.
    fn step_many<'py>(
        &mut self,
        py: Python<'py>,
        #[pyo3(from_py_with = crate::util::array)] reference_rad: Vec<f64>,
        #[pyo3(from_py_with = crate::util::array)] measured_rad: Vec<f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let r = finite_vec("reference_rad", reference_rad)?;
        let y = finite_vec("measured_rad", measured_rad)?;
        same_len(("reference_rad", r.len()), ("measured_rad", y.len()))?;
        let (mut inner, mut drive) = (self.inner, self.drive);
        let (out, inner, drive, bad) = py.detach(move || {
            let mut out = Vec::with_capacity(r.len());
            let mut bad = None;
            for (i, (&r, &y)) in r.iter().zip(&y).enumerate() {
                let v = step_once(&mut inner, &mut drive, r, y);
                if overflowed(&inner) || !v.is_finite() {
                    bad = Some(i);
                    break;
                }
                out.push(v);
            }
            (out, inner, drive, bad)
        });
        if let Some(i) = bad {
            return Err(overflow_err(&format!("step_many, sample {i}")));
        }
        (self.inner, self.drive) = (inner, drive);
        Ok(out.into_pyarray(py))
    }

    /// As `step_many`, returning every internal signal of every sample as a
    /// dict of numpy arrays (the keys of `signals`).
    fn run<'py>(
        &mut self,
        py: Python<'py>,
        #[pyo3(from_py_with = crate::util::array)] reference_rad: Vec<f64>,
        #[pyo3(from_py_with = crate::util::array)] measured_rad: Vec<f64>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let r = finite_vec("reference_rad", reference_rad)?;
        let y = finite_vec("measured_rad", measured_rad)?;
        same_len(("reference_rad", r.len()), ("measured_rad", y.len()))?;
        let (mut inner, mut drive) = (self.inner, self.drive);
        let (sigs, inner, drive, bad) = py.detach(move || {
            let mut sigs: Vec<Signals<f64>> = Vec::with_capacity(r.len());
            let mut bad = None;
            for (i, (&r, &y)) in r.iter().zip(&y).enumerate() {
                let v = step_once(&mut inner, &mut drive, r, y);
                if overflowed(&inner) || !v.is_finite() {
                    bad = Some(i);
                    break;
                }
                let mut s = *inner.signals();
                if inner.fault_status().active {
                    // A refused sample: the core outputs 0 V and keeps the
                    // previous signals; report the inputs and the safe output.
                    s.reference_rad = r;
                    s.measured_rad = y;
                    s.command_v = 0.0;
                    s.applied_v = v;
                    s.linear_v = 0.0;
                }
                sigs.push(s);
            }
            (sigs, inner, drive, bad)
        });
        if let Some(i) = bad {
            return Err(overflow_err(&format!("run, sample {i}")));
        }
        (self.inner, self.drive) = (inner, drive);
        let d = PyDict::new(py);
        type Get = fn(&Signals<f64>) -> f64;
        let cols: [(&str, Get); 9] = [
            ("reference_rad", |s| s.reference_rad),
            ("measured_rad", |s| s.measured_rad),
            ("prediction_rad", |s| s.prediction_rad),
            ("model_error_rad", |s| s.model_error_rad),
            ("h_v", |s| s.h_v),
            ("command_v", |s| s.command_v),
            ("applied_v", |s| s.applied_v),
            ("linear_v", |s| s.linear_v),
            ("disturbance_estimate_v", |s| s.disturbance_estimate_v),
        ];
        for (k, f) in cols {
            let v: Vec<f64> = sigs.iter().map(f).collect();
            d.set_item(k, v.into_pyarray(py))?;
        }
        Ok(d)
    }

    /// Back to the state at construction (models at rest, filters cleared,
    /// compensator's held voltage zero).
    fn reset(&mut self) {
        self.inner.reset();
        if let Some(d) = &mut self.drive {
            sph_core::Actuator::reset(d);
        }
    }

    /// An independent copy, internal state included.
    fn copy(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.wrap(py)
    }

    fn __copy__(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.wrap(py)
    }

    fn __deepcopy__(&self, py: Python<'_>, _memo: &Bound<'_, PyAny>) -> PyResult<Py<PyAny>> {
        self.wrap(py)
    }

    /// True while the last sample was refused (its output was the safe 0 V).
    #[getter]
    fn fault_active(&self) -> bool {
        self.inner.fault_status().active
    }

    /// Refused samples since construction (kept across `reset`).
    #[getter]
    fn fault_count(&self) -> u32 {
        self.inner.fault_status().count
    }

    /// The latest fault: "encoder-jump", "non-finite-reference",
    /// "non-finite-measurement", "non-finite-state", or None.
    #[getter]
    fn last_fault(&self) -> Option<&'static str> {
        self.inner.fault_status().last.map(fault_name)
    }

    /// The largest measured increment per sample accepted, rad; a larger
    /// jump is an encoder fault. Default: three times the largest increment
    /// the model can make in one sample at full voltage, 3·(A0/B0)·V·ts
    /// (no limit when B0 = 0). Set a non-positive or infinite value to
    /// remove the limit.
    #[getter]
    fn get_max_increment_rad(&mut self) -> f64 {
        self.inner.tracker().max_increment_rad()
    }

    #[setter]
    fn set_max_increment_rad(&mut self, #[pyo3(from_py_with = crate::util::float)] value: f64) {
        self.inner.tracker().set_max_increment_rad(value);
    }

    /// The scheme's name as the simulator selects it ("sp", "sp-h", "sp-pid").
    #[getter]
    fn name(&self) -> &'static str {
        self.inner.name()
    }

    /// Sample time, s.
    #[getter]
    fn ts(&self) -> f64 {
        self.model_ts().1
    }

    /// The model inside the predictor (A0, B0 and the model delay L0).
    #[getter]
    fn model(&self) -> Plant {
        Plant::from_core(self.model_ts().0)
    }

    /// Samples of past input the predictor's delay line uses, ⌈L0/ts⌉.
    #[getter]
    fn delay_samples(&self) -> PyResult<usize> {
        let (m, ts) = self.model_ts();
        Ok(sph_core::DelaySplit::new(m.delay_s, ts).py()?.samples())
    }

    /// The friction compensator's parameters (a fresh compensator), or None.
    #[getter]
    fn friction(&self, py: Python<'_>) -> PyResult<Option<Py<FrictionCompensator>>> {
        friction_obj(py, self.friction)
    }

    /// All internal signals of the last step as a dict of floats.
    #[getter]
    fn signals<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let s = self.sig();
        let d = PyDict::new(py);
        d.set_item("reference_rad", s.reference_rad)?;
        d.set_item("measured_rad", s.measured_rad)?;
        d.set_item("prediction_rad", s.prediction_rad)?;
        d.set_item("model_error_rad", s.model_error_rad)?;
        d.set_item("h_v", s.h_v)?;
        d.set_item("command_v", s.command_v)?;
        d.set_item("applied_v", s.applied_v)?;
        d.set_item("linear_v", s.linear_v)?;
        d.set_item("disturbance_estimate_v", s.disturbance_estimate_v)?;
        Ok(d)
    }

    /// Reference θ* of the last step, rad.
    #[getter]
    fn reference_rad(&self) -> f64 {
        self.sig().reference_rad
    }

    /// Measured θ of the last step, rad.
    #[getter]
    fn measured_rad(&self) -> f64 {
        self.sig().measured_rad
    }

    /// Predicted delay-free output ŷ + m = θ + (ŷ − ŷ_L) of the last step, rad.
    #[getter]
    fn prediction_rad(&self) -> f64 {
        self.sig().prediction_rad
    }

    /// Model error m = θ − ŷ_L of the last step, rad (ramps by design under
    /// a constant disturbance).
    #[getter]
    fn model_error_rad(&self) -> f64 {
        self.sig().model_error_rad
    }

    /// Output of H(z) (SP-H; 0 for schemes without it) of the last step, V.
    #[getter]
    fn h_v(&self) -> f64 {
        self.sig().h_v
    }

    /// Estimated input disturbance d̂ of the last step, V (the plant is
    /// driven by u + d; a climb gives d̂ < 0; 0 for the standard SP).
    #[getter]
    fn disturbance_estimate_v(&self) -> f64 {
        self.sig().disturbance_estimate_v
    }

    /// Linear command V_r of the last step, V.
    #[getter]
    fn command_v(&self) -> f64 {
        self.sig().command_v
    }

    /// Applied voltage of the last step, V.
    #[getter]
    fn applied_v(&self) -> f64 {
        self.sig().applied_v
    }

    /// Linear-equivalent voltage fed to the predictor's models in the last
    /// step, V (applied minus the compensator's offset).
    #[getter]
    fn linear_v(&self) -> f64 {
        self.sig().linear_v
    }
}

/// Resolves `kp`, `kd`, `poles` of SP / SP-H into C(s)'s gains.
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
fn smith_config(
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

/// `(type(self), args)` for `__reduce__`.
fn reduce<'py>(
    slf: &Bound<'py, PyAny>,
    args: Bound<'py, PyTuple>,
) -> PyResult<Bound<'py, PyTuple>> {
    PyTuple::new(slf.py(), [slf.get_type().into_any(), args.into_any()])
}

/// The standard Smith predictor (paper eq. 14–17): `u = C(s)·(r − ŷ − m)`,
/// `m = y − ŷ_L`, with the PD `C(s) = Kp + Kd·s/(1 + Tf·s)`.
///
/// Args:
///     plant: the model inside the predictor (A0, B0, L0); its delay is
///         implemented exactly (fractional part by the modified z-transform).
///     ts: sample time, s.
///     kp: proportional gain, V/rad; None: the paper's rule Kp = B0²/(4A0)
///         (eq. 28 with the double pole at −B0/2).
///     kd: derivative gain, V·s/rad.
///     tf: derivative filter time constant, s.
///     output_limit_v: saturation of the output, V.
///     friction: an optional FrictionCompensator (eq. 38) applied before the
///         saturation; the controller keeps its own copy.
///     poles: instead of kp/kd, two closed-loop poles (1/s) for eq. 28.
///
/// Under a step input disturbance d on the nominal plant it leaves the
/// offset d·(1/Kp + A0·L0/B0).
#[pyclass(extends = Controller, module = "sph._sph", name = "SP")]
pub struct Sp;

#[pymethods]
impl Sp {
    #[new]
    #[pyo3(signature = (plant, ts = 0.025, kp = None, kd = 0.0, tf = 0.0, output_limit_v = 8.7, friction = None, poles = None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        plant: &Plant,
        #[pyo3(from_py_with = crate::util::float)] ts: f64,
        #[pyo3(from_py_with = crate::util::opt_float)] kp: Option<f64>,
        #[pyo3(from_py_with = crate::util::float)] kd: f64,
        #[pyo3(from_py_with = crate::util::float)] tf: f64,
        #[pyo3(from_py_with = crate::util::float)] output_limit_v: f64,
        friction: Option<PyRef<'_, FrictionCompensator>>,
        poles: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<PyClassInitializer<Self>> {
        let c = smith_config(plant, ts, kp, kd, tf, 0.05, "tustin", output_limit_v, poles)?;
        let inner =
            AnyScheme::Sp(sph_core::Sp::new(&c).py_renamed(&[("limit_v", "output_limit_v")])?);
        let (drive, fp) = make_drive(friction, output_limit_v, "output_limit_v")?;
        Ok(
            PyClassInitializer::from(Controller::new(inner, drive, fp, output_limit_v))
                .add_subclass(Sp),
        )
    }

    /// The paper's preset: Table 1's plant with the 2-sample (0.05 s) model
    /// delay that eq. 37 implies, Ts = 25 ms, C = B0²/(4A0), ±8.7 V.
    #[staticmethod]
    fn paper(py: Python<'_>) -> PyResult<Py<Sp>> {
        let c = SmithConfig::paper();
        let inner = AnyScheme::Sp(sph_core::Sp::new(&c).py()?);
        Py::new(
            py,
            PyClassInitializer::from(Controller::new(inner, None, None, c.output_limit_v))
                .add_subclass(Sp),
        )
    }

    /// Proportional gain Kp, V/rad.
    #[getter]
    fn kp(slf: PyRef<'_, Self>) -> PyResult<f64> {
        Ok(slf.as_super().smith()?.gains.kp)
    }

    /// Derivative gain Kd, V·s/rad.
    #[getter]
    fn kd(slf: PyRef<'_, Self>) -> PyResult<f64> {
        Ok(slf.as_super().smith()?.gains.kd)
    }

    /// Derivative filter time constant Tf, s.
    #[getter]
    fn tf(slf: PyRef<'_, Self>) -> PyResult<f64> {
        Ok(slf.as_super().smith()?.gains.tf_s)
    }

    /// Output limit, V.
    #[getter]
    fn output_limit_v(slf: PyRef<'_, Self>) -> PyResult<f64> {
        Ok(slf.as_super().smith()?.output_limit_v)
    }

    fn __repr__(slf: PyRef<'_, Self>) -> PyResult<String> {
        let b = slf.as_super();
        let c = b.smith()?;
        Ok(format!(
            "SP({}, ts={:?}, kp={:?}, kd={:?}, tf={:?}, output_limit_v={:?}, friction={})",
            Plant::from_core(c.model).repr(),
            c.ts_s,
            c.gains.kp,
            c.gains.kd,
            c.gains.tf_s,
            c.output_limit_v,
            friction_repr(b.friction)
        ))
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let b = slf.borrow();
        let base = b.as_super();
        let c = *base.smith()?;
        let args = (
            Plant::from_core(c.model),
            c.ts_s,
            c.gains.kp,
            c.gains.kd,
            c.gains.tf_s,
            c.output_limit_v,
            friction_obj(py, base.friction)?,
        )
            .into_pyobject(py)?;
        reduce(slf.as_any(), args)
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

/// SP-H, the modified Smith predictor of the paper (Fig. 4, eq. 18–36):
/// `u = C(s)·(r − ŷ − m) − H(s)·m`, `m = y − ŷ_L`, with
/// `H(s) = k·s/(1 + λs)` and `k = Kp·L0 + B0/A0` (eq. 36) computed from the
/// delay the predictor really implements: zero steady-state error under a
/// constant input disturbance with a P/PD C(s), no integrator.
///
/// Args:
///     plant: the model inside the predictor (A0, B0, L0), delay exact.
///     ts: sample time, s.
///     kp: proportional gain, V/rad; None: the paper's rule B0²/(4A0).
///     kd: derivative gain, V·s/rad.
///     lam: λ, the time constant of H(s), s.
///     tf: derivative filter time constant, s.
///     h_method: discretisation of H: "tustin", "backward-euler" or
///         "matched-pole" (all keep the zero-offset property).
///     output_limit_v: saturation of the output, V.
///     friction: an optional FrictionCompensator (eq. 38) applied before the
///         saturation; its "hold-load" rule holds −d̂.
///     poles: instead of kp/kd, two closed-loop poles (1/s) for eq. 28.
#[pyclass(extends = Controller, module = "sph._sph", name = "SPH")]
pub struct SpH;

impl SpH {
    fn with<R>(
        slf: &PyRef<'_, Self>,
        f: impl FnOnce(&sph_core::SpH<f64, CAPACITY>) -> R,
    ) -> PyResult<R> {
        match &slf.as_super().inner {
            AnyScheme::SpH(s) => Ok(f(s)),
            _ => Err(wrong_scheme()),
        }
    }
}

#[pymethods]
impl SpH {
    #[new]
    #[pyo3(signature = (plant, ts = 0.025, kp = None, kd = 0.0, lam = 0.05, tf = 0.0, h_method = "tustin", output_limit_v = 8.7, friction = None, poles = None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        plant: &Plant,
        #[pyo3(from_py_with = crate::util::float)] ts: f64,
        #[pyo3(from_py_with = crate::util::opt_float)] kp: Option<f64>,
        #[pyo3(from_py_with = crate::util::float)] kd: f64,
        #[pyo3(from_py_with = crate::util::float)] lam: f64,
        #[pyo3(from_py_with = crate::util::float)] tf: f64,
        h_method: &str,
        #[pyo3(from_py_with = crate::util::float)] output_limit_v: f64,
        friction: Option<PyRef<'_, FrictionCompensator>>,
        poles: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<PyClassInitializer<Self>> {
        let c = smith_config(plant, ts, kp, kd, tf, lam, h_method, output_limit_v, poles)?;
        let inner =
            AnyScheme::SpH(sph_core::SpH::new(&c).py_renamed(&[("limit_v", "output_limit_v")])?);
        let (drive, fp) = make_drive(friction, output_limit_v, "output_limit_v")?;
        Ok(
            PyClassInitializer::from(Controller::new(inner, drive, fp, output_limit_v))
                .add_subclass(SpH),
        )
    }

    /// The paper's preset reproducing eq. 37: Table 1's plant with the
    /// 2-sample (0.05 s) model delay, Ts = 25 ms, C = 0.0611,
    /// H = 0.01529·s/(0.05s + 1), Tustin, ±8.7 V.
    #[staticmethod]
    fn paper(py: Python<'_>) -> PyResult<Py<SpH>> {
        let c = SmithConfig::paper();
        let inner = AnyScheme::SpH(sph_core::SpH::new(&c).py()?);
        Py::new(
            py,
            PyClassInitializer::from(Controller::new(inner, None, None, c.output_limit_v))
                .add_subclass(SpH),
        )
    }

    /// Proportional gain Kp, V/rad.
    #[getter]
    fn kp(slf: PyRef<'_, Self>) -> PyResult<f64> {
        Ok(slf.as_super().smith()?.gains.kp)
    }

    /// Derivative gain Kd, V·s/rad.
    #[getter]
    fn kd(slf: PyRef<'_, Self>) -> PyResult<f64> {
        Ok(slf.as_super().smith()?.gains.kd)
    }

    /// Derivative filter time constant Tf, s.
    #[getter]
    fn tf(slf: PyRef<'_, Self>) -> PyResult<f64> {
        Ok(slf.as_super().smith()?.gains.tf_s)
    }

    /// λ, the time constant of H(s), s.
    #[getter]
    fn lam(slf: PyRef<'_, Self>) -> PyResult<f64> {
        Ok(slf.as_super().smith()?.lambda_s)
    }

    /// k = Kp·L0 + B0/A0 of H(s) (eq. 36), V·s/rad, from the implemented delay.
    #[getter]
    fn k(slf: PyRef<'_, Self>) -> PyResult<f64> {
        SpH::with(&slf, |s| s.h_design().k)
    }

    /// The discretisation of H(s).
    #[getter]
    fn h_method(slf: PyRef<'_, Self>) -> PyResult<&'static str> {
        Ok(h_method_name(slf.as_super().smith()?.h_method))
    }

    /// `(a, b)` of the discrete H: h[k] = a·h[k−1] + b·Δm[k].
    #[getter]
    fn h_coefficients(slf: PyRef<'_, Self>) -> PyResult<(f64, f64)> {
        SpH::with(&slf, |s| s.h_filter().coefficients())
    }

    /// The scale d̂ = scale·h, 1/(1 + Kp·A0·L0/B0).
    #[getter]
    fn disturbance_scale(slf: PyRef<'_, Self>) -> PyResult<f64> {
        SpH::with(&slf, |s| {
            let c = s.config();
            sph_core::disturbance_scale(&c.model, c.gains.kp, s.model_delay_s())
        })
    }

    /// Output limit, V.
    #[getter]
    fn output_limit_v(slf: PyRef<'_, Self>) -> PyResult<f64> {
        Ok(slf.as_super().smith()?.output_limit_v)
    }

    fn __repr__(slf: PyRef<'_, Self>) -> PyResult<String> {
        let b = slf.as_super();
        let c = b.smith()?;
        Ok(format!(
            "SPH({}, ts={:?}, kp={:?}, kd={:?}, lam={:?}, tf={:?}, h_method='{}', output_limit_v={:?}, friction={})",
            Plant::from_core(c.model).repr(),
            c.ts_s,
            c.gains.kp,
            c.gains.kd,
            c.lambda_s,
            c.gains.tf_s,
            h_method_name(c.h_method),
            c.output_limit_v,
            friction_repr(b.friction)
        ))
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let b = slf.borrow();
        let base = b.as_super();
        let c = *base.smith()?;
        let args = (
            Plant::from_core(c.model),
            c.ts_s,
            c.gains.kp,
            c.gains.kd,
            c.lambda_s,
            c.gains.tf_s,
            h_method_name(c.h_method),
            c.output_limit_v,
            friction_obj(py, base.friction)?,
        )
            .into_pyobject(py)?;
        reduce(slf.as_any(), args)
    }
}

/// The earlier scheme of the paper's reference 12, for comparison: PID +
/// prefilter + standard Smith predictor + back-calculation antiwindup.
///
/// `C = Kp + Ki/s + Kd·s/(1 + Tf·s)` by pole placement (closed loop
/// (s+a)²(s+b)², a = −pole_rad_s, b = 1/(2·tf)); the prefilter keeps the
/// set-point response a²/(s+a)²·e^(−L0 s). Under a step input disturbance d
/// it leaves d·A0·L0/B0 whatever the gains.
///
/// Args:
///     plant: the model inside the predictor, delay exact.
///     ts: sample time, s.
///     kp, ki, kd: PID gains (V/rad, V/(rad·s), V·s/rad); None: pole placement.
///     tf: derivative filter time constant, s; None: 1/B0.
///     pole_rad_s: the dominant double pole kept by the prefilter, 1/s
///         (< 0); None: −B0/2.
///     tracking_time_s: back-calculation time constant Tt, s; None: √(Ti·Td)
///         (at least ts).
///     command_limit_v: command limit before the friction compensator, V;
///         None: saturation_v − V_f^K (the compensator's, or 0.2898 V).
///     saturation_v: saturation after the compensator, V (used with friction).
///     friction: an optional FrictionCompensator (eq. 38).
#[pyclass(extends = Controller, module = "sph._sph", name = "SPPID")]
pub struct SpPid;

#[pymethods]
impl SpPid {
    #[new]
    #[pyo3(signature = (plant, ts = 0.025, kp = None, ki = None, kd = None, tf = None, pole_rad_s = None, tracking_time_s = None, command_limit_v = None, saturation_v = 8.7, friction = None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        plant: &Plant,
        #[pyo3(from_py_with = crate::util::float)] ts: f64,
        #[pyo3(from_py_with = crate::util::opt_float)] kp: Option<f64>,
        #[pyo3(from_py_with = crate::util::opt_float)] ki: Option<f64>,
        #[pyo3(from_py_with = crate::util::opt_float)] kd: Option<f64>,
        #[pyo3(from_py_with = crate::util::opt_float)] tf: Option<f64>,
        #[pyo3(from_py_with = crate::util::opt_float)] pole_rad_s: Option<f64>,
        #[pyo3(from_py_with = crate::util::opt_float)] tracking_time_s: Option<f64>,
        #[pyo3(from_py_with = crate::util::opt_float)] command_limit_v: Option<f64>,
        #[pyo3(from_py_with = crate::util::float)] saturation_v: f64,
        friction: Option<PyRef<'_, FrictionCompensator>>,
    ) -> PyResult<PyClassInitializer<Self>> {
        let model = plant.inner;
        check_finite("ts", ts)?;
        if !(saturation_v.is_finite() && saturation_v > 0.0) {
            return Err(param_err(
                "saturation_v",
                sph_core::Reason::NotPositive.as_str(),
                saturation_v,
                format!("saturation_v = {saturation_v} must be > 0"),
            ));
        }
        let (pole, tf) = pid_defaults(&model, pole_rad_s, tf)?;
        let mut g = sph_core::pid_pole_placement(&model, pole, tf).py()?;
        g.kp = kp.unwrap_or(g.kp);
        g.ki = ki.unwrap_or(g.ki);
        g.kd = kd.unwrap_or(g.kd);
        for (name, x) in [("kp", g.kp), ("ki", g.ki)] {
            if !(x.is_finite() && x > 0.0) {
                return Err(param_err(
                    name,
                    sph_core::Reason::NotPositive.as_str(),
                    x,
                    format!("{name} = {x} must be > 0"),
                ));
            }
        }
        check_finite("kd", g.kd)?;
        let coulomb = friction.as_ref().map_or(0.2898, |f| f.params().coulomb_v);
        let tt = match tracking_time_s {
            Some(t) => t,
            // The rule of SpPidConfig::exact: Tt = √(Ti·Td), at least ts.
            None => ((g.kp / g.ki) * (g.kd / g.kp)).abs().sqrt().max(ts),
        };
        let cfg = SpPidConfig {
            model,
            ts_s: ts,
            gains: g,
            pole_rad_s: pole,
            tracking_time_s: tt,
            command_limit_v: command_limit_v.unwrap_or(saturation_v - coulomb),
        };
        let inner = match sph_core::SpPid::new(&cfg) {
            Ok(s) => AnyScheme::SpPid(s),
            Err(e) if ["b0", "b1", "b2", "a1", "a2", "den"].contains(&e.param) => {
                return Err(param_err(
                    "prefilter",
                    e.reason.as_str(),
                    e.value,
                    format!(
                        "the prefilter F(s) that kp = {}, ki = {}, kd = {}, tf = {} imply is not \
                         usable ({} = {} {}): its denominator (Kp·Tf + Kd)s² + (Kp + Ki·Tf)s + Ki \
                         needs positive coefficients; choose other gains or pole_rad_s/tf",
                        g.kp,
                        g.ki,
                        g.kd,
                        g.tf_s,
                        e.param,
                        e.value,
                        e.reason.as_str()
                    ),
                ))
            }
            Err(e) => {
                return Err(crate::error::core_err_renamed(
                    e,
                    &[("limit_v", "command_limit_v")],
                ))
            }
        };
        let (drive, fp) = make_drive(friction, saturation_v, "saturation_v")?;
        Ok(
            PyClassInitializer::from(Controller::new(inner, drive, fp, saturation_v))
                .add_subclass(SpPid),
        )
    }

    /// Table 1's plant (exact 0.0539 s delay) at 25 ms with the default pole
    /// placement: the quadruple pole at −B0/2.
    #[staticmethod]
    fn paper(py: Python<'_>) -> PyResult<Py<SpPid>> {
        let c = SpPidConfig::paper_exact().py()?;
        let inner = AnyScheme::SpPid(sph_core::SpPid::new(&c).py()?);
        Py::new(
            py,
            PyClassInitializer::from(Controller::new(
                inner,
                None,
                None,
                sph_core::PAPER_SATURATION_V,
            ))
            .add_subclass(SpPid),
        )
    }

    /// Proportional gain Kp, V/rad.
    #[getter]
    fn kp(slf: PyRef<'_, Self>) -> PyResult<f64> {
        Ok(slf.as_super().pid()?.gains.kp)
    }

    /// Integral gain Ki, V/(rad·s).
    #[getter]
    fn ki(slf: PyRef<'_, Self>) -> PyResult<f64> {
        Ok(slf.as_super().pid()?.gains.ki)
    }

    /// Derivative gain Kd, V·s/rad.
    #[getter]
    fn kd(slf: PyRef<'_, Self>) -> PyResult<f64> {
        Ok(slf.as_super().pid()?.gains.kd)
    }

    /// Derivative filter time constant Tf, s.
    #[getter]
    fn tf(slf: PyRef<'_, Self>) -> PyResult<f64> {
        Ok(slf.as_super().pid()?.gains.tf_s)
    }

    /// Dominant double pole kept by the prefilter, 1/s.
    #[getter]
    fn pole_rad_s(slf: PyRef<'_, Self>) -> PyResult<f64> {
        Ok(slf.as_super().pid()?.pole_rad_s)
    }

    /// Back-calculation time constant Tt, s.
    #[getter]
    fn tracking_time_s(slf: PyRef<'_, Self>) -> PyResult<f64> {
        Ok(slf.as_super().pid()?.tracking_time_s)
    }

    /// Command limit before the friction compensator, V.
    #[getter]
    fn command_limit_v(slf: PyRef<'_, Self>) -> PyResult<f64> {
        Ok(slf.as_super().pid()?.command_limit_v)
    }

    /// Saturation after the friction compensator, V.
    #[getter]
    fn saturation_v(slf: PyRef<'_, Self>) -> f64 {
        slf.as_super().saturation_v
    }

    /// The prefilter F(s) as `(num, den)`, coefficients of s², s, 1.
    #[getter]
    #[allow(clippy::type_complexity)]
    fn prefilter(slf: PyRef<'_, Self>) -> PyResult<((f64, f64, f64), (f64, f64, f64))> {
        let (n, d) = slf.as_super().pid()?.prefilter();
        Ok(((n[0], n[1], n[2]), (d[0], d[1], d[2])))
    }

    fn __repr__(slf: PyRef<'_, Self>) -> PyResult<String> {
        let b = slf.as_super();
        let c = b.pid()?;
        Ok(format!(
            "SPPID({}, ts={:?}, kp={:?}, ki={:?}, kd={:?}, tf={:?}, pole_rad_s={:?}, \
             tracking_time_s={:?}, command_limit_v={:?}, saturation_v={:?}, friction={})",
            Plant::from_core(c.model).repr(),
            c.ts_s,
            c.gains.kp,
            c.gains.ki,
            c.gains.kd,
            c.gains.tf_s,
            c.pole_rad_s,
            c.tracking_time_s,
            c.command_limit_v,
            b.saturation_v,
            friction_repr(b.friction)
        ))
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let b = slf.borrow();
        let base = b.as_super();
        let c = *base.pid()?;
        let args = PyTuple::new(
            py,
            [
                Plant::from_core(c.model).into_pyobject(py)?.into_any(),
                c.ts_s.into_pyobject(py)?.into_any(),
                c.gains.kp.into_pyobject(py)?.into_any(),
                c.gains.ki.into_pyobject(py)?.into_any(),
                c.gains.kd.into_pyobject(py)?.into_any(),
                c.gains.tf_s.into_pyobject(py)?.into_any(),
                c.pole_rad_s.into_pyobject(py)?.into_any(),
                c.tracking_time_s.into_pyobject(py)?.into_any(),
                c.command_limit_v.into_pyobject(py)?.into_any(),
                base.saturation_v.into_pyobject(py)?.into_any(),
                friction_obj(py, base.friction)?
                    .into_pyobject(py)?
                    .into_any(),
            ],
        )?;
        reduce(slf.as_any(), args)
    }
}

/// The filtered Smith predictor SP-F (Normey-Rico & Camacho; the paper's
/// reference 34) with SP-H's C(s): `u = C(s)·(r − ŷ − Fr(s)·m)`, robustness
/// filter `Fr(s) = (1 + β s)/(1 + T_f s)²`, `β = 2T_f + L0 + B0/(Kp·A0)`
/// (zero offset under a step input disturbance).
///
/// Args:
///     plant: the model inside the predictor, delay exact.
///     ts: sample time, s.
///     kp, kd, tf, poles: C(s) as for `SPH` (None: the paper's rule).
///     filter_s: T_f, the time constant of Fr's double pole, s.
///     output_limit_v: saturation of the output, V.
///     friction: an optional FrictionCompensator (eq. 38).
#[pyclass(extends = Controller, module = "sph._sph", name = "SPF")]
pub struct SpF;

#[pymethods]
impl SpF {
    #[new]
    #[pyo3(signature = (plant, ts = 0.025, kp = None, kd = 0.0, tf = 0.0, filter_s = 0.05, output_limit_v = 8.7, friction = None, poles = None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        plant: &Plant,
        #[pyo3(from_py_with = crate::util::float)] ts: f64,
        #[pyo3(from_py_with = crate::util::opt_float)] kp: Option<f64>,
        #[pyo3(from_py_with = crate::util::float)] kd: f64,
        #[pyo3(from_py_with = crate::util::float)] tf: f64,
        #[pyo3(from_py_with = crate::util::float)] filter_s: f64,
        #[pyo3(from_py_with = crate::util::float)] output_limit_v: f64,
        friction: Option<PyRef<'_, FrictionCompensator>>,
        poles: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<PyClassInitializer<Self>> {
        let c = smith_config(plant, ts, kp, kd, tf, 0.05, "tustin", output_limit_v, poles)?;
        let cfg = SpFConfig::new(c.model, c.ts_s, c.gains, filter_s, output_limit_v).py()?;
        let inner = AnyScheme::SpF(sph_core::SpF::new(&cfg).py()?);
        let (drive, fp) = make_drive(friction, output_limit_v, "output_limit_v")?;
        Ok(
            PyClassInitializer::from(Controller::new(inner, drive, fp, output_limit_v))
                .add_subclass(SpF),
        )
    }

    /// Proportional gain Kp, V/rad.
    #[getter]
    fn kp(slf: PyRef<'_, Self>) -> PyResult<f64> {
        SpF::with(&slf, |c| c.gains.kp)
    }

    /// Derivative gain Kd, V·s/rad.
    #[getter]
    fn kd(slf: PyRef<'_, Self>) -> PyResult<f64> {
        SpF::with(&slf, |c| c.gains.kd)
    }

    /// Derivative filter time constant Tf, s.
    #[getter]
    fn tf(slf: PyRef<'_, Self>) -> PyResult<f64> {
        SpF::with(&slf, |c| c.gains.tf_s)
    }

    /// T_f of the robustness filter, s.
    #[getter]
    fn filter_s(slf: PyRef<'_, Self>) -> PyResult<f64> {
        SpF::with(&slf, |c| c.filter_s)
    }

    /// β of Fr(s), s, from the delay the predictor implements.
    #[getter]
    fn beta_s(slf: PyRef<'_, Self>) -> PyResult<f64> {
        match &slf.as_super().inner {
            AnyScheme::SpF(s) => Ok(s.config().beta_s(s.model_delay_s())),
            _ => Err(wrong_scheme()),
        }
    }

    /// Output limit, V.
    #[getter]
    fn output_limit_v(slf: PyRef<'_, Self>) -> PyResult<f64> {
        SpF::with(&slf, |c| c.output_limit_v)
    }

    fn __repr__(slf: PyRef<'_, Self>) -> PyResult<String> {
        let fr = friction_repr(slf.as_super().friction);
        SpF::with(&slf, |c| {
            format!(
                "SPF({}, ts={:?}, kp={:?}, kd={:?}, tf={:?}, filter_s={:?}, output_limit_v={:?}, friction={})",
                Plant::from_core(c.model).repr(),
                c.ts_s,
                c.gains.kp,
                c.gains.kd,
                c.gains.tf_s,
                c.filter_s,
                c.output_limit_v,
                fr
            )
        })
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let b = slf.borrow();
        let fr = friction_obj(py, b.as_super().friction)?;
        let c = SpF::with(&b, |c| *c)?;
        let args = (
            Plant::from_core(c.model),
            c.ts_s,
            c.gains.kp,
            c.gains.kd,
            c.gains.tf_s,
            c.filter_s,
            c.output_limit_v,
            fr,
        )
            .into_pyobject(py)?;
        reduce(slf.as_any(), args)
    }
}

impl SpF {
    fn with<R>(slf: &PyRef<'_, Self>, f: impl FnOnce(&SpFConfig) -> R) -> PyResult<R> {
        match &slf.as_super().inner {
            AnyScheme::SpF(s) => Ok(f(s.config())),
            _ => Err(wrong_scheme()),
        }
    }
}

/// SP-IMPACT (Stojic, Matijevic & Draganovic; the paper's reference 33): a
/// Smith predictor with an internal-model disturbance estimator
/// `d̂ = Q1(s)·e + W(s)·d̂·e^(−L0 s)`, `W(s) = (1 + αs)/(1 + T0 s)³`,
/// `α = 3T0 + L0` (zero offset under a step input disturbance).
///
/// Args:
///     plant: the model inside the predictor, delay exact.
///     ts: sample time, s.
///     kp, kd, tf, poles: the set-point controller Kr as C(s) of `SPH`.
///     t0_s: T0 of the estimator filter W, s.
///     output_limit_v: saturation of the output, V.
///     friction: an optional FrictionCompensator (eq. 38).
#[pyclass(extends = Controller, module = "sph._sph", name = "SPIMPACT")]
pub struct SpImpact;

impl SpImpact {
    fn with<R>(slf: &PyRef<'_, Self>, f: impl FnOnce(&SpImpactConfig, f64) -> R) -> PyResult<R> {
        match &slf.as_super().inner {
            AnyScheme::SpImpact(s) => Ok(f(s.config(), s.model_delay_s())),
            _ => Err(wrong_scheme()),
        }
    }
}

#[pymethods]
impl SpImpact {
    #[new]
    #[pyo3(signature = (plant, ts = 0.025, kp = None, kd = 0.0, tf = 0.0, t0_s = 0.05, output_limit_v = 8.7, friction = None, poles = None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        plant: &Plant,
        #[pyo3(from_py_with = crate::util::float)] ts: f64,
        #[pyo3(from_py_with = crate::util::opt_float)] kp: Option<f64>,
        #[pyo3(from_py_with = crate::util::float)] kd: f64,
        #[pyo3(from_py_with = crate::util::float)] tf: f64,
        #[pyo3(from_py_with = crate::util::float)] t0_s: f64,
        #[pyo3(from_py_with = crate::util::float)] output_limit_v: f64,
        friction: Option<PyRef<'_, FrictionCompensator>>,
        poles: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<PyClassInitializer<Self>> {
        let c = smith_config(plant, ts, kp, kd, tf, 0.05, "tustin", output_limit_v, poles)?;
        let cfg = SpImpactConfig::new(c.model, c.ts_s, c.gains, t0_s, output_limit_v).py()?;
        let inner = AnyScheme::SpImpact(sph_core::SpImpact::new(&cfg).py()?);
        let (drive, fp) = make_drive(friction, output_limit_v, "output_limit_v")?;
        Ok(
            PyClassInitializer::from(Controller::new(inner, drive, fp, output_limit_v))
                .add_subclass(SpImpact),
        )
    }

    /// Set-point gain Kr (= Kp), V/rad.
    #[getter]
    fn kp(slf: PyRef<'_, Self>) -> PyResult<f64> {
        SpImpact::with(&slf, |c, _| c.gains.kp)
    }

    /// Derivative gain Kd, V·s/rad.
    #[getter]
    fn kd(slf: PyRef<'_, Self>) -> PyResult<f64> {
        SpImpact::with(&slf, |c, _| c.gains.kd)
    }

    /// Derivative filter time constant Tf, s.
    #[getter]
    fn tf(slf: PyRef<'_, Self>) -> PyResult<f64> {
        SpImpact::with(&slf, |c, _| c.gains.tf_s)
    }

    /// T0 of the estimator filter W(s), s.
    #[getter]
    fn t0_s(slf: PyRef<'_, Self>) -> PyResult<f64> {
        SpImpact::with(&slf, |c, _| c.t0_s)
    }

    /// α = 3·T0 + L0 of W(s), s, from the implemented delay.
    #[getter]
    fn alpha_s(slf: PyRef<'_, Self>) -> PyResult<f64> {
        SpImpact::with(&slf, |c, l| c.alpha_s(l))
    }

    /// The continuous output offset under a unit-slope input ramp,
    /// (A0/B0)·[(3T0 + L0)² − 3T0²]/2, rad per V/s.
    #[getter]
    fn ramp_offset_rad_per_v_s(slf: PyRef<'_, Self>) -> PyResult<f64> {
        SpImpact::with(&slf, |c, l| c.ramp_offset(l))
    }

    /// Output limit, V.
    #[getter]
    fn output_limit_v(slf: PyRef<'_, Self>) -> PyResult<f64> {
        SpImpact::with(&slf, |c, _| c.output_limit_v)
    }

    fn __repr__(slf: PyRef<'_, Self>) -> PyResult<String> {
        let fr = friction_repr(slf.as_super().friction);
        SpImpact::with(&slf, |c, _| {
            format!(
                "SPIMPACT({}, ts={:?}, kp={:?}, kd={:?}, tf={:?}, t0_s={:?}, output_limit_v={:?}, friction={})",
                Plant::from_core(c.model).repr(),
                c.ts_s,
                c.gains.kp,
                c.gains.kd,
                c.gains.tf_s,
                c.t0_s,
                c.output_limit_v,
                fr
            )
        })
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let b = slf.borrow();
        let fr = friction_obj(py, b.as_super().friction)?;
        let c = SpImpact::with(&b, |c, _| *c)?;
        let args = (
            Plant::from_core(c.model),
            c.ts_s,
            c.gains.kp,
            c.gains.kd,
            c.gains.tf_s,
            c.t0_s,
            c.output_limit_v,
            fr,
        )
            .into_pyobject(py)?;
        reduce(slf.as_any(), args)
    }
}

/// DSMC-IS (Espin et al.; the paper's reference 28): a Smith predictor with a
/// sliding-mode set-point controller on the delay-free model and the PD
/// compensator `H_PD = Kc + compensator_kd·s/(1 + td_s·s)` on the model
/// error. Reduces the step offset to d/Kc, does not remove it.
///
/// Args:
///     plant: the model inside the predictor (B0 > 0, L0 > 0 for the defaults).
///     ts: sample time, s.
///     kp, kd: the C(s) whose poles the sliding surface reproduces
///         (λ1 = B0 + A0·Kd, λ0 = A0·Kp); None: the paper's rule.
///     lambda1_per_s, lambda0_per_s2: override the surface weights.
///     switching_gain_v: K_D, V; boundary_rad_s: δ, rad/s.
///     kc: the inner PD's gain, V/rad; compensator_kd: its derivative gain,
///         V·s/rad; td_s: its filter, s.
///     output_limit_v: saturation of the output, V.
///     friction: an optional FrictionCompensator (eq. 38).
///
/// Every None takes the value of the default tuning (module docs of
/// sph_core::dsmc_is).
#[pyclass(extends = Controller, module = "sph._sph", name = "DSMCIS")]
pub struct DsmcIs;

impl DsmcIs {
    fn with<R>(slf: &PyRef<'_, Self>, f: impl FnOnce(&DsmcIsConfig) -> R) -> PyResult<R> {
        match &slf.as_super().inner {
            AnyScheme::DsmcIs(s) => Ok(f(s.config())),
            _ => Err(wrong_scheme()),
        }
    }
}

#[pymethods]
impl DsmcIs {
    #[new]
    #[pyo3(signature = (plant, ts = 0.025, kp = None, kd = 0.0, lambda1_per_s = None, lambda0_per_s2 = None, switching_gain_v = None, boundary_rad_s = None, kc = None, compensator_kd = None, td_s = None, output_limit_v = 8.7, friction = None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        plant: &Plant,
        #[pyo3(from_py_with = crate::util::float)] ts: f64,
        #[pyo3(from_py_with = crate::util::opt_float)] kp: Option<f64>,
        #[pyo3(from_py_with = crate::util::float)] kd: f64,
        #[pyo3(from_py_with = crate::util::opt_float)] lambda1_per_s: Option<f64>,
        #[pyo3(from_py_with = crate::util::opt_float)] lambda0_per_s2: Option<f64>,
        #[pyo3(from_py_with = crate::util::opt_float)] switching_gain_v: Option<f64>,
        #[pyo3(from_py_with = crate::util::opt_float)] boundary_rad_s: Option<f64>,
        #[pyo3(from_py_with = crate::util::opt_float)] kc: Option<f64>,
        #[pyo3(from_py_with = crate::util::opt_float)] compensator_kd: Option<f64>,
        #[pyo3(from_py_with = crate::util::opt_float)] td_s: Option<f64>,
        #[pyo3(from_py_with = crate::util::float)] output_limit_v: f64,
        friction: Option<PyRef<'_, FrictionCompensator>>,
    ) -> PyResult<PyClassInitializer<Self>> {
        let c = smith_config(plant, ts, kp, kd, 0.0, 0.05, "tustin", output_limit_v, None)?;
        let d = DsmcIsConfig::from_smith(&c).py()?;
        let mut comp = d.compensator;
        comp.kp = kc.unwrap_or(comp.kp);
        comp.kd = compensator_kd.unwrap_or(comp.kd);
        comp.tf_s = td_s.unwrap_or(comp.tf_s);
        let cfg = DsmcIsConfig::new(
            d.model,
            d.ts_s,
            lambda1_per_s.unwrap_or(d.lambda1_per_s),
            lambda0_per_s2.unwrap_or(d.lambda0_per_s2),
            switching_gain_v.unwrap_or(d.switching_gain_v),
            boundary_rad_s.unwrap_or(d.boundary_rad_s),
            comp,
            output_limit_v,
        )
        .py_renamed(&[("td_s", "td_s"), ("kd", "compensator_kd")])?;
        let inner = AnyScheme::DsmcIs(sph_core::DsmcIs::new(&cfg).py()?);
        let (drive, fp) = make_drive(friction, output_limit_v, "output_limit_v")?;
        Ok(
            PyClassInitializer::from(Controller::new(inner, drive, fp, output_limit_v))
                .add_subclass(DsmcIs),
        )
    }

    /// λ1, the surface weight of e, 1/s.
    #[getter]
    fn lambda1_per_s(slf: PyRef<'_, Self>) -> PyResult<f64> {
        DsmcIs::with(&slf, |c| c.lambda1_per_s)
    }

    /// λ0, the surface weight of ∫e, 1/s².
    #[getter]
    fn lambda0_per_s2(slf: PyRef<'_, Self>) -> PyResult<f64> {
        DsmcIs::with(&slf, |c| c.lambda0_per_s2)
    }

    /// K_D, the switching gain, V.
    #[getter]
    fn switching_gain_v(slf: PyRef<'_, Self>) -> PyResult<f64> {
        DsmcIs::with(&slf, |c| c.switching_gain_v)
    }

    /// δ, the boundary-layer width, rad/s.
    #[getter]
    fn boundary_rad_s(slf: PyRef<'_, Self>) -> PyResult<f64> {
        DsmcIs::with(&slf, |c| c.boundary_rad_s)
    }

    /// Kc, the inner PD's gain, V/rad.
    #[getter]
    fn kc(slf: PyRef<'_, Self>) -> PyResult<f64> {
        DsmcIs::with(&slf, |c| c.compensator.kp)
    }

    /// The inner PD's derivative gain, V·s/rad.
    #[getter]
    fn compensator_kd(slf: PyRef<'_, Self>) -> PyResult<f64> {
        DsmcIs::with(&slf, |c| c.compensator.kd)
    }

    /// The inner PD's filter time constant T_d, s.
    #[getter]
    fn td_s(slf: PyRef<'_, Self>) -> PyResult<f64> {
        DsmcIs::with(&slf, |c| c.compensator.tf_s)
    }

    /// The boundary layer's reaching pole A0·K_D/δ, 1/s.
    #[getter]
    fn reaching_pole(slf: PyRef<'_, Self>) -> PyResult<f64> {
        DsmcIs::with(&slf, |c| c.reaching_pole())
    }

    /// The linear-regime step offset d/Kc per volt of disturbance, rad/V.
    #[getter]
    fn step_offset_per_v(slf: PyRef<'_, Self>) -> PyResult<f64> {
        DsmcIs::with(&slf, |c| c.step_offset_per_v())
    }

    /// Output limit, V.
    #[getter]
    fn output_limit_v(slf: PyRef<'_, Self>) -> PyResult<f64> {
        DsmcIs::with(&slf, |c| c.output_limit_v)
    }

    fn __repr__(slf: PyRef<'_, Self>) -> PyResult<String> {
        let fr = friction_repr(slf.as_super().friction);
        DsmcIs::with(&slf, |c| {
            format!(
                "DSMCIS({}, ts={:?}, lambda1_per_s={:?}, lambda0_per_s2={:?}, switching_gain_v={:?}, \
                 boundary_rad_s={:?}, kc={:?}, compensator_kd={:?}, td_s={:?}, output_limit_v={:?}, friction={})",
                Plant::from_core(c.model).repr(),
                c.ts_s,
                c.lambda1_per_s,
                c.lambda0_per_s2,
                c.switching_gain_v,
                c.boundary_rad_s,
                c.compensator.kp,
                c.compensator.kd,
                c.compensator.tf_s,
                c.output_limit_v,
                fr
            )
        })
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let b = slf.borrow();
        let fr = friction_obj(py, b.as_super().friction)?;
        let c = DsmcIs::with(&b, |c| *c)?;
        let none = py.None();
        let args = PyTuple::new(
            py,
            [
                Plant::from_core(c.model).into_pyobject(py)?.into_any(),
                c.ts_s.into_pyobject(py)?.into_any(),
                none.bind(py).clone(),
                0.0f64.into_pyobject(py)?.into_any(),
                c.lambda1_per_s.into_pyobject(py)?.into_any(),
                c.lambda0_per_s2.into_pyobject(py)?.into_any(),
                c.switching_gain_v.into_pyobject(py)?.into_any(),
                c.boundary_rad_s.into_pyobject(py)?.into_any(),
                c.compensator.kp.into_pyobject(py)?.into_any(),
                c.compensator.kd.into_pyobject(py)?.into_any(),
                c.compensator.tf_s.into_pyobject(py)?.into_any(),
                c.output_limit_v.into_pyobject(py)?.into_any(),
                fr.into_pyobject(py)?.into_any(),
            ],
        )?;
        reduce(slf.as_any(), args)
    }
}
