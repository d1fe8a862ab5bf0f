//! `sph.Controller`, the base class of every scheme: the step API (rad in,
//! V out), the fault state and the signals of the last step.
//!
//! Every step works in place on the controller's state; a call the inputs
//! would overflow is undone by [`super::rollback`], so it leaves the state
//! as it was and raises `ValueError`.

use numpy::{IntoPyArray, PyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use sph_core::{Actuator, Drive, FaultKind, FrictionParams, Saturation, Scheme, Signals};

use super::args::friction_obj;
use super::inner::Inner;
use super::rollback::{Journaled, Replay};
use crate::error::{check_finite, param_err, BindError, IntoPy};
use crate::friction::FrictionCompensator;
use crate::plant::Plant;
use crate::util::{finite_vec, same_len};

/// Reads one signal.
type Get = fn(&Signals<f64>) -> f64;

/// The signals of a step, as Python names them (the keys of
/// `Controller.signals` and of `Controller.run`'s dict).
const SIGNALS: [(&str, Get); 9] = [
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

/// The Python name of a fault.
fn fault_name(k: FaultKind) -> &'static str {
    k.as_str()
}

/// The error raised when a step would leave a non-finite state.
fn overflow_err(what: &str) -> PyErr {
    BindError::value(format!(
        "{what}: the inputs drive the controller's state out of the finite f64 range; \
         nothing was changed"
    ))
    .into()
}

/// True if the last step overflowed the state (the core then re-initialised
/// the scheme and output 0 V), or if a reported signal is not finite (the
/// core's [`Signals::probe`](sph_core::Signals::probe): the model error is a
/// diagnostic accumulator the fault guard does not cover).
#[inline(always)]
fn overflowed<S: Scheme<f64>>(scheme: &S) -> bool {
    let f = scheme.fault_status();
    (f.active && f.last == Some(FaultKind::NonFiniteState)) || !scheme.signals().is_finite()
}

/// `$e` with `$s` bound to the concrete sph-core scheme inside `$inner`
/// (`&mut Inner`): one dispatch per call or batch instead of one per inner
/// call (step, fault status, signals) and per sample.
macro_rules! with_scheme {
    ($inner:expr, $s:ident => $e:expr) => {
        match $inner {
            sph_core::AnyScheme::Sp($s) => $e,
            sph_core::AnyScheme::SpH($s) => $e,
            sph_core::AnyScheme::SpPid($s) => $e,
            sph_core::AnyScheme::SpF($s) => $e,
            sph_core::AnyScheme::SpImpact($s) => $e,
            sph_core::AnyScheme::DsmcIs($s) => $e,
        }
    };
}

/// One call's inputs.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Input {
    /// `step`: absolute angles, rad.
    Angles(f64, f64),
    /// `step_counts`: reference counts, its fraction, measured counts,
    /// rad per count.
    Counts(i64, f64, i64, f64),
}

/// One sample of `scheme` through `actuator`: the applied voltage, V, or
/// `Err(())` if the state must not be kept.
#[inline(always)]
fn apply_to<S: Scheme<f64>, A: Actuator<f64>>(
    scheme: &mut S,
    actuator: &mut A,
    input: Input,
) -> Result<f64, ()> {
    let v = match input {
        Input::Angles(r, y) => scheme.step_with(r, y, actuator).applied_v,
        Input::Counts(rc, rf, yc, rpc) => scheme.step_counts(rc, rf, yc, rpc, actuator).applied_v,
    };
    if overflowed(scheme) || !v.is_finite() {
        Err(())
    } else {
        Ok(v)
    }
}

/// What a batch's `each` sees after every sample: the signals, whether the
/// sample was refused, the inputs (rad) and the applied voltage (V).
pub(crate) trait Each: FnMut(&Signals<f64>, bool, f64, f64, f64) {}
impl<F: FnMut(&Signals<f64>, bool, f64, f64, f64)> Each for F {}

/// `apply_to` on every sample of `r`, `y` (rad), `each` after each; the
/// index of the first refused one.
#[inline(always)]
fn angles<S: Scheme<f64>, A: Actuator<f64>>(
    scheme: &mut S,
    actuator: &mut A,
    r: &[f64],
    y: &[f64],
    each: &mut impl Each,
) -> Result<(), usize> {
    for (i, (&r, &y)) in r.iter().zip(y).enumerate() {
        match apply_to(scheme, actuator, Input::Angles(r, y)) {
            Ok(v) => each(scheme.signals(), scheme.fault_status().active, r, y, v),
            Err(()) => return Err(i),
        }
    }
    Ok(())
}

/// What a controller steps: the scheme and its actuator.
#[derive(Debug, Clone, Copy)]
pub(crate) struct State {
    scheme: Inner,
    /// The friction-compensated drive, when there is a compensator.
    drive: Option<Drive<f64>>,
    /// The scheme's own output limit: the actuator without a compensator.
    limit: Saturation<f64>,
}

impl Replay for State {
    type Input = Input;

    #[inline(always)]
    fn apply(&mut self, input: Input) -> Result<f64, ()> {
        let State {
            scheme,
            drive,
            limit,
        } = self;
        match drive {
            Some(d) => with_scheme!(scheme, s => apply_to(s, d, input)),
            None => with_scheme!(scheme, s => apply_to(s, limit, input)),
        }
    }
}

impl State {
    /// Every sample of `r`, `y` (rad) in turn, `each` after each (see
    /// [`Each`]); the index of the first refused one. The scheme and the
    /// actuator are dispatched once for the whole batch.
    fn angles(&mut self, r: &[f64], y: &[f64], each: &mut impl Each) -> Result<(), usize> {
        let State {
            scheme,
            drive,
            limit,
        } = self;
        match drive {
            Some(d) => with_scheme!(scheme, s => angles(s, d, r, y, each)),
            None => with_scheme!(scheme, s => angles(s, limit, r, y, each)),
        }
    }
}

/// Base class of every control scheme: the step API.
///
/// Not constructible itself: build `SP`, `SPH` or `SPPID`. All angles are
/// motor-shaft radians, voltages volts.
#[pyclass(subclass, module = "sph._sph")]
#[derive(Debug, Clone)]
pub struct Controller {
    state: Journaled<State>,
    /// Friction parameters of the drive (for reprs and pickling).
    friction: Option<FrictionParams>,
    /// Saturation of the drive (SP-PID's `saturation_v`; the output limit
    /// otherwise).
    saturation_v: f64,
    /// Makes a Python object of this controller's class from a base (set
    /// by the class's constructors through [`Controller::in_class`]).
    class: Option<Wrap>,
}

/// Makes a new Python object of one scheme class from its base.
pub(crate) type Wrap = fn(Python<'_>, Controller) -> PyResult<Py<PyAny>>;

/// The error for a controller whose scheme is not the one its class wraps,
/// or that no class constructor made (neither happens through the public
/// constructors).
pub(crate) fn wrong_scheme() -> pyo3::PyErr {
    crate::error::BindError::internal(
        "internal error: controller holds another scheme than its class",
    )
    .into()
}

impl Controller {
    /// A controller stepping `scheme`: through a drive — the compensator
    /// `friction`, then the saturation `saturation.1` (V; `saturation.0`
    /// names it in errors) — if a compensator is given, else through
    /// `own_limit_v`, the scheme's own output limit (V).
    pub(crate) fn build(
        scheme: Inner,
        own_limit_v: f64,
        friction: Option<FrictionCompensator>,
        saturation: (&str, f64),
    ) -> PyResult<Self> {
        let (name, saturation_v) = saturation;
        let params = friction.map(|f| f.params());
        let drive = match params {
            None => None,
            Some(p) => Some(Drive::new(Some(p), saturation_v).py_renamed(&[("limit_v", name)])?),
        };
        let state = State {
            scheme,
            drive,
            limit: Saturation::new(own_limit_v).py_renamed(&[("limit_v", name)])?,
        };
        Ok(Controller {
            state: Journaled::new(state),
            friction: params,
            saturation_v,
            class: None,
        })
    }

    /// The scheme, in its current state.
    #[inline]
    pub(crate) fn scheme(&self) -> &Inner {
        &self.state.get().scheme
    }

    /// The scheme's fault status with the drive's stall folded in.
    fn fault_status(&self) -> sph_core::FaultStatus {
        let f = self.scheme().fault_status();
        match &self.state.get().drive {
            Some(d) => d.fault_status(f),
            None => f,
        }
    }

    /// Friction parameters of the drive, if there is one.
    pub(crate) fn friction_params(&self) -> Option<FrictionParams> {
        self.friction
    }

    /// Saturation of the drive, V.
    pub(crate) fn saturation_v(&self) -> f64 {
        self.saturation_v
    }

    /// The model inside the predictor and the sample time.
    pub(crate) fn model_ts(&self) -> PyResult<(sph_core::Plant, f64)> {
        Ok(with_scheme!(self.scheme(), s => (s.config().model, s.config().ts_s)))
    }

    /// A new Python object of the right subclass with the state of `self`.
    fn wrap(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let base = Controller {
            state: Journaled::new(*self.state.get()),
            ..*self
        };
        let wrap = self.class.ok_or_else(wrong_scheme)?;
        wrap(py, base)
    }

    /// `self` as the base of the Python class whose `wrap` makes a new
    /// object of it (the class's constructors call this).
    pub(crate) fn in_class(self, wrap: Wrap) -> Self {
        Controller {
            class: Some(wrap),
            ..self
        }
    }

    /// The signals of the last step, as reported: a disturbance estimate
    /// the scheme does not have (SP) is NaN.
    fn sig(&self) -> Signals<f64> {
        let mut s = *self.scheme().signals();
        if !self.scheme().has_disturbance_estimate() {
            s.disturbance_estimate_v = f64::NAN;
        }
        s
    }

    /// `step_many`/`run`: every sample in place, all or nothing; `each`
    /// sees the signals, whether the sample was refused, the inputs and the
    /// output after every sample.
    fn batch(
        &mut self,
        py: Python<'_>,
        what: &str,
        reference_rad: Vec<f64>,
        measured_rad: Vec<f64>,
        mut each: impl Each + Send,
    ) -> PyResult<()> {
        let r = finite_vec("reference_rad", reference_rad)?;
        let y = finite_vec("measured_rad", measured_rad)?;
        same_len(("reference_rad", r.len()), ("measured_rad", y.len()))?;
        let state = &mut self.state;
        let done = py.detach(move || state.batch(|s| s.angles(&r, &y, &mut each)));
        done.map_err(|i| overflow_err(&format!("{what}, sample {i}")))
    }
}

#[pymethods]
impl Controller {
    /// The linear part of the controller as a discrete state-space model at
    /// its ts: `(A, B, C, D, ts)` (numpy arrays, ts in s) from
    /// `(reference_rad, measured_rad)` to `command_v`, the model's delay
    /// line included as delay states (sph_design::realise). Left out: the
    /// output limit, the friction compensator and DSMC's switching law
    /// beyond its boundary layer.
    fn state_space<'py>(&self, py: Python<'py>) -> PyResult<crate::realise::Matrices<'py>> {
        let (_, ts) = self.model_ts()?;
        crate::realise::scheme(py, *self.scheme(), ts)
    }

    /// The linear part as a python-control `StateSpace` (dt = ts); see
    /// `state_space`. Needs the extra `sph[control]`.
    fn to_control<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
        let args = pyo3::types::PyTuple::new(slf.py(), [slf.as_any()])?;
        crate::realise::wrap(slf.py(), "controller_to_control", args)
    }

    /// The linear part as a `scipy.signal.dlti` (dt = ts); see
    /// `state_space`. Needs scipy (the extra `sph[control]`).
    fn to_scipy<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
        let args = pyo3::types::PyTuple::new(slf.py(), [slf.as_any()])?;
        crate::realise::wrap(slf.py(), "controller_to_scipy", args)
    }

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
        #[pyo3(from_py_with = crate::util::arg::float::reference_rad)] reference_rad: f64,
        #[pyo3(from_py_with = crate::util::arg::float::measured_rad)] measured_rad: f64,
    ) -> PyResult<f64> {
        check_finite("reference_rad", reference_rad)?;
        check_finite("measured_rad", measured_rad)?;
        self.state
            .step(Input::Angles(reference_rad, measured_rad))
            .map_err(|()| overflow_err("step"))
    }

    /// One sample from encoder counts, in the order of sph-core's
    /// `Scheme::step_counts` and C's `sph_*_step_counts`: the reference is
    /// `reference_counts + reference_frac` counts (`reference_frac` a
    /// fraction of one count, −1 < reference_frac < 1), the measurement
    /// `measured_counts` counts, each `rad_per_count` rad (keyword-only;
    /// None: one count of the encoder of the controller's model, see
    /// `Plant(counts_per_turn=...)`). Errors and increments are formed in
    /// integers, so they stay exact however far the robot has driven.
    /// Returns the voltage to apply, V.
    #[pyo3(signature = (reference_counts, reference_frac, measured_counts, *, rad_per_count = None), text_signature = "($self, reference_counts, reference_frac, measured_counts, *, rad_per_count=None)")]
    fn step_counts(
        &mut self,
        #[pyo3(from_py_with = crate::util::arg::int::reference_counts)] reference_counts: i64,
        #[pyo3(from_py_with = crate::util::arg::float::reference_frac)] reference_frac: f64,
        #[pyo3(from_py_with = crate::util::arg::int::measured_counts)] measured_counts: i64,
        #[pyo3(from_py_with = crate::util::arg::opt_float::rad_per_count)] rad_per_count: Option<
            f64,
        >,
    ) -> PyResult<f64> {
        check_finite("reference_frac", reference_frac)?;
        if reference_frac.abs() >= 1.0 {
            return Err(param_err(
                "reference_frac",
                sph_core::Reason::OutOfRange.as_str(),
                reference_frac,
                format!(
                    "reference_frac = {reference_frac} is out of range: a fraction of one \
                     count, -1 < reference_frac < 1 (the order is reference_counts, \
                     reference_frac, measured_counts)"
                ),
            ));
        }
        let rad_per_count = match rad_per_count {
            Some(r) => r,
            None => self.model_ts()?.0.rad_per_count().ok_or_else(|| {
                param_err(
                    "rad_per_count",
                    "is required",
                    f64::NAN,
                    "rad_per_count is required: the controller's model has no encoder \
                     (build it from Plant(..., counts_per_turn=...))",
                )
            })?,
        };
        if !(rad_per_count.is_finite() && rad_per_count > 0.0) {
            return Err(param_err(
                "rad_per_count",
                sph_core::Reason::NotPositive.as_str(),
                rad_per_count,
                format!("rad_per_count = {rad_per_count} must be > 0"),
            ));
        }
        let input = Input::Counts(
            reference_counts,
            reference_frac,
            measured_counts,
            rad_per_count,
        );
        self.state
            .step(input)
            .map_err(|()| overflow_err("step_counts"))
    }

    /// `step` over arrays, sample after sample, in Rust (the GIL released):
    /// returns the applied voltages, V. This is NOT a closed loop: the
    /// measurements are given (e.g. a recorded log); closed loops come from
    /// the simulators. All-or-nothing: on an error no sample is committed.
    fn step_many<'py>(
        &mut self,
        py: Python<'py>,
        #[pyo3(from_py_with = crate::util::arg::array::reference_rad)] reference_rad: Vec<f64>,
        #[pyo3(from_py_with = crate::util::arg::array::measured_rad)] measured_rad: Vec<f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let mut out = Vec::with_capacity(reference_rad.len());
        self.batch(
            py,
            "step_many",
            reference_rad,
            measured_rad,
            |_: &Signals<f64>, _, _, _, v| out.push(v),
        )?;
        Ok(out.into_pyarray(py))
    }

    /// As `step_many`, returning every internal signal of every sample as a
    /// dict of numpy arrays (the keys of `signals`).
    fn run<'py>(
        &mut self,
        py: Python<'py>,
        #[pyo3(from_py_with = crate::util::arg::array::reference_rad)] reference_rad: Vec<f64>,
        #[pyo3(from_py_with = crate::util::arg::array::measured_rad)] measured_rad: Vec<f64>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let mut sigs: Vec<Signals<f64>> = Vec::with_capacity(reference_rad.len());
        let has_estimate = self.scheme().has_disturbance_estimate();
        let each = |sig: &Signals<f64>, refused: bool, r: f64, y: f64, v: f64| {
            let mut s = *sig;
            if !has_estimate {
                s.disturbance_estimate_v = f64::NAN;
            }
            if refused {
                // A refused sample: the core outputs 0 V and keeps the
                // previous signals; report the inputs and the safe output.
                s.reference_rad = r;
                s.measured_rad = y;
                s.command_v = 0.0;
                s.applied_v = v;
                s.linear_v = 0.0;
            }
            sigs.push(s);
        };
        self.batch(py, "run", reference_rad, measured_rad, each)?;
        let d = PyDict::new(py);
        for (k, get) in SIGNALS {
            let v: Vec<f64> = sigs.iter().map(get).collect();
            d.set_item(k, v.into_pyarray(py))?;
        }
        Ok(d)
    }

    /// Back to the state at construction (models at rest, filters cleared,
    /// compensator's held voltage zero).
    fn reset(&mut self) {
        self.state.modify(|s| {
            s.scheme.reset();
            if let Some(d) = &mut s.drive {
                Actuator::reset(d);
            }
        });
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

    /// True while a fault is in effect: the last sample was refused (its
    /// output was the safe 0 V), or the drive holds a stalled motor ("stall":
    /// the voltage limited to ±V_f^min until the next encoder edge).
    #[getter]
    fn fault_active(&self) -> bool {
        self.fault_status().active
    }

    /// Refused samples since construction (kept across `reset`).
    #[getter]
    fn fault_count(&self) -> u32 {
        self.fault_status().count
    }

    /// The latest fault: "encoder-jump", "non-finite-reference",
    /// "non-finite-measurement", "non-finite-state", "stall" (while the
    /// drive holds a stalled motor), or None.
    #[getter]
    fn last_fault(&self) -> Option<&'static str> {
        self.fault_status().last.map(fault_name)
    }

    /// The largest measured increment per sample accepted, rad; a larger
    /// jump is an encoder fault. Default: three times the largest increment
    /// the model can make in one sample at full voltage, 3·(A0/B0)·V·ts
    /// (no limit when B0 = 0). Set a non-positive or infinite value to
    /// remove the limit.
    #[getter]
    fn get_max_increment_rad(&mut self) -> f64 {
        self.state
            .read_mut(|s| s.scheme.tracker().max_increment_rad())
    }

    #[setter]
    fn set_max_increment_rad(
        &mut self,
        #[pyo3(from_py_with = crate::util::arg::float::max_increment_rad)] value: f64,
    ) {
        self.state
            .modify(|s| s.scheme.tracker().set_max_increment_rad(value));
    }

    /// The scheme's name as the simulator selects it ("sp", "sp-h", "sp-pid").
    #[getter]
    fn name(&self) -> &'static str {
        self.scheme().name()
    }

    /// Sample time, s.
    #[getter]
    fn ts(&self) -> PyResult<f64> {
        Ok(self.model_ts()?.1)
    }

    /// The model inside the predictor (A0, B0 and the model delay L0).
    #[getter]
    fn model(&self) -> PyResult<Plant> {
        Ok(Plant::from_core(self.model_ts()?.0))
    }

    /// Samples of past input the predictor's delay line uses, ⌈L0/ts⌉.
    #[getter]
    fn delay_samples(&self) -> PyResult<usize> {
        let (m, ts) = self.model_ts()?;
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
        for (k, get) in SIGNALS {
            d.set_item(k, get(&s))?;
        }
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
    /// driven by u + d; a climb gives d̂ < 0; NaN for the standard SP,
    /// which has no estimate).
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

/// The `from_py_with` converter of the `controller` argument (see
/// `crate::util::arg`).
pub(crate) mod arg {
    use pyo3::prelude::*;

    use super::Controller;
    use crate::error::BindError;

    /// Argument `controller`.
    pub(crate) fn controller<'py>(obj: &Bound<'py, PyAny>) -> PyResult<PyRef<'py, Controller>> {
        match obj.cast::<Controller>() {
            Ok(c) => Ok(c.borrow()),
            Err(_) => Err(BindError::wrong_type(
                "controller",
                "an sph controller (SP, SPH, SPPID, ...)",
                obj,
            )
            .into()),
        }
    }
}
