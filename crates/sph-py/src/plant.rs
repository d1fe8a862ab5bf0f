//! `sph.Plant` and `sph.MotorPhysics`: the IPTD model `A/(s(s+B))·e^(−Ls)`
//! and the physics behind A and B (paper eq. 7–9, motor frame).

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

use crate::error::IntoPy;

/// The motor model `θ(s)/V(s) = A/(s(s+B))·e^(−L·s)` (paper eq. 13), motor
/// frame, and the encoder that measures θ.
///
/// Args:
///     a: gain A = K_m/J, rad/(V·s²), > 0.
///     b: pole B = ν/J, 1/s, >= 0 (0 is a double integrator). Keyword-only.
///     delay_s: input delay L, s, >= 0. Keyword-only.
///     counts_per_turn: encoder counts per motor-shaft turn (after the
///         quadrature decoder), > 0; None: no encoder. Keyword-only.
///
/// `Plant(500.0, b=8.0, delay_s=0.12, counts_per_turn=1024)`: b and delay_s
/// are keyword-only, so that a swapped pair cannot pass unnoticed. The
/// encoder is the one place that knows the measurement's resolution: the
/// settling band of `simulate_linear` (one count) and
/// `FrictionCompensator.for_plant` read it from here.
///
/// Angles are motor-shaft radians (the frame of Table 1); travel is
/// x = R·θ/n. Immutable, hashable by value, picklable.
#[pyclass(frozen, eq, module = "sph._sph")]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plant {
    pub(crate) inner: sph_core::Plant,
}

/// The encoder of `counts_per_turn` counts (None: none), named in errors.
fn encoder(counts_per_turn: Option<i64>) -> PyResult<Option<sph_core::Encoder>> {
    match counts_per_turn {
        None => Ok(None),
        Some(n) => match u32::try_from(n) {
            Ok(c) if c > 0 => Ok(Some(sph_core::Encoder::new(c).py()?)),
            _ => Err(crate::error::param_err(
                "counts_per_turn",
                "is out of range",
                n as f64,
                format!("counts_per_turn = {n} is out of range (1..=4294967295)"),
            )),
        },
    }
}

impl Plant {
    /// Wraps a core plant.
    pub(crate) fn from_core(inner: sph_core::Plant) -> Self {
        Plant { inner }
    }

    /// `Plant(a, b=..., delay_s=...[, counts_per_turn=...])`.
    pub(crate) fn repr(&self) -> String {
        let p = &self.inner;
        let enc = p.encoder.map_or(String::new(), |e| {
            format!(", counts_per_turn={}", e.counts_per_turn())
        });
        format!(
            "Plant({:?}, b={:?}, delay_s={:?}{enc})",
            p.a, p.b, p.delay_s
        )
    }
}

#[pymethods]
impl Plant {
    #[new]
    #[pyo3(signature = (a, *, b, delay_s, counts_per_turn = None, **kwargs), text_signature = "(a, *, b, delay_s, counts_per_turn=None)")]
    fn new(
        #[pyo3(from_py_with = crate::util::arg::float::a)] a: f64,
        #[pyo3(from_py_with = crate::util::arg::float::b)] b: f64,
        #[pyo3(from_py_with = crate::util::arg::float::delay_s)] delay_s: f64,
        #[pyo3(from_py_with = crate::util::arg::opt_int::counts_per_turn)] counts_per_turn: Option<
            i64,
        >,
        kwargs: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        crate::error::class_keywords::<Self>(kwargs)?;
        let inner = sph_core::Plant::new(a, b, delay_s).py()?;
        Ok(Plant {
            inner: inner.with_encoder(encoder(counts_per_turn)?),
        })
    }

    /// The nominal plant of Table 1 / eq. 13 (3.8 kg robot):
    /// A0 = 1631.32 rad/(V·s²), B0 = 19.97 1/s, L0 = 0.0539 s, with the
    /// paper's encoder (4 counts per motor turn: one count is π/2 rad).
    #[staticmethod]
    fn paper() -> Self {
        Plant {
            inner: sph_core::Plant::paper(),
        }
    }

    /// The plant for a robot of total mass `mass_kg` (kg) carrying its
    /// payload (eq. 7, motor frame): A = K_m/J, B = ν/J with
    /// J = J_m + M·R²/(4n²). `delay_s` is the input delay, s; `physics`
    /// defaults to `MotorPhysics.paper()`, for which 3.8 kg gives Table 1.
    /// No encoder (see `with_counts_per_turn`).
    #[staticmethod]
    #[pyo3(signature = (mass_kg, delay_s = 0.0539, physics = None))]
    fn for_mass(
        #[pyo3(from_py_with = crate::util::arg::float::mass_kg)] mass_kg: f64,
        #[pyo3(from_py_with = crate::util::arg::float::delay_s)] delay_s: f64,
        #[pyo3(from_py_with = crate::plant::arg::opt_physics)] physics: Option<MotorPhysics>,
    ) -> PyResult<Self> {
        let m = physics.map_or_else(sph_core::MotorPhysics::paper, |p| p.inner);
        Ok(Plant {
            inner: m.plant(mass_kg, delay_s).py()?,
        })
    }

    /// The same rational part and encoder with another delay `delay_s`, s.
    fn with_delay(
        &self,
        #[pyo3(from_py_with = crate::util::arg::float::delay_s)] delay_s: f64,
    ) -> PyResult<Self> {
        Ok(Plant {
            inner: self.inner.with_delay(delay_s).py()?,
        })
    }

    /// The same dynamics measured by an encoder of `counts_per_turn` counts
    /// per motor turn (None: no encoder).
    fn with_counts_per_turn(
        &self,
        #[pyo3(from_py_with = crate::util::arg::opt_int::counts_per_turn)] counts_per_turn: Option<
            i64,
        >,
    ) -> PyResult<Self> {
        Ok(Plant {
            inner: self.inner.with_encoder(encoder(counts_per_turn)?),
        })
    }

    /// Gain A, rad/(V·s²).
    #[getter]
    fn a(&self) -> f64 {
        self.inner.a
    }

    /// Pole B, 1/s.
    #[getter]
    fn b(&self) -> f64 {
        self.inner.b
    }

    /// Input delay L, s.
    #[getter]
    fn delay_s(&self) -> f64 {
        self.inner.delay_s
    }

    /// Encoder counts per motor turn, or None without an encoder.
    #[getter]
    fn counts_per_turn(&self) -> Option<u32> {
        self.inner.encoder.map(|e| e.counts_per_turn())
    }

    /// One encoder count, motor-shaft rad (2π/counts_per_turn), or None.
    #[getter]
    fn rad_per_count(&self) -> Option<f64> {
        self.inner.rad_per_count()
    }

    /// Velocity gain K = A/B, rad/(V·s) (inf when B = 0).
    #[getter]
    fn velocity_gain(&self) -> f64 {
        self.inner.velocity_gain()
    }

    /// The plant as a state-space model `(A, B, C, D, ts)` (numpy arrays),
    /// input u (V), output θ (rad). With `ts` (s): the exact ZOH model at
    /// ts, its fractional delay by the modified z-transform, states θ, ω and
    /// the ⌈L/ts⌉ past commands. Without: continuous, `A/(s(s+B))` in series
    /// with the [N/N] Padé approximant of e^(−Ls), N = `pade_order` (0..=10;
    /// 0 leaves the delay out), and ts None.
    #[pyo3(signature = (ts = None, pade_order = 5))]
    fn state_space<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = crate::util::arg::opt_float::ts)] ts: Option<f64>,
        #[pyo3(from_py_with = crate::util::arg::int::pade_order)] pade_order: i64,
    ) -> PyResult<crate::realise::Matrices<'py>> {
        crate::realise::plant(py, &self.inner, ts, pade_order)
    }

    /// The plant as a python-control `StateSpace`: see `state_space`
    /// (discrete with dt = ts, or continuous). Needs the extra `sph[control]`.
    #[pyo3(signature = (ts = None, pade_order = 5))]
    fn to_control<'py>(
        slf: &Bound<'py, Self>,
        #[pyo3(from_py_with = crate::util::arg::opt_float::ts)] ts: Option<f64>,
        #[pyo3(from_py_with = crate::util::arg::int::pade_order)] pade_order: i64,
    ) -> PyResult<Bound<'py, PyAny>> {
        let py = slf.py();
        let args = (slf, ts, pade_order).into_pyobject(py)?;
        crate::realise::wrap(py, "plant_to_control", args)
    }

    /// The plant as `scipy.signal.dlti` (with `ts`) or `lti`: see
    /// `state_space`. Needs scipy (the extra `sph[control]`).
    #[pyo3(signature = (ts = None, pade_order = 5))]
    fn to_scipy<'py>(
        slf: &Bound<'py, Self>,
        #[pyo3(from_py_with = crate::util::arg::opt_float::ts)] ts: Option<f64>,
        #[pyo3(from_py_with = crate::util::arg::int::pade_order)] pade_order: i64,
    ) -> PyResult<Bound<'py, PyAny>> {
        let py = slf.py();
        let args = (slf, ts, pade_order).into_pyobject(py)?;
        crate::realise::wrap(py, "plant_to_scipy", args)
    }

    fn __hash__(&self) -> u64 {
        use std::hash::{Hash, Hasher};
        let mut h = std::collections::hash_map::DefaultHasher::new();
        for x in [self.inner.a, self.inner.b, self.inner.delay_s] {
            // +0.0 and -0.0 compare equal: hash them alike.
            (x + 0.0).to_bits().hash(&mut h);
        }
        self.counts_per_turn().hash(&mut h);
        h.finish()
    }

    fn __repr__(&self) -> String {
        self.repr()
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        // copyreg.__newobj_ex__(cls, (a,), {b, delay_s, counts_per_turn}):
        // b and the rest are keyword-only.
        let py = slf.py();
        let p = slf.get();
        let kwargs = PyDict::new(py);
        kwargs.set_item("b", p.inner.b)?;
        kwargs.set_item("delay_s", p.inner.delay_s)?;
        kwargs.set_item("counts_per_turn", p.counts_per_turn())?;
        let newobj = py.import("copyreg")?.getattr("__newobj_ex__")?;
        let args = (slf.get_type(), (p.inner.a,), kwargs).into_pyobject(py)?;
        PyTuple::new(py, [newobj, args.into_any()])
    }
}

/// Physical parameters of one motor + gear + wheel, motor frame (eq. 3–9).
///
/// Args:
///     torque_constant_nm_per_v: K_m, torque per volt of motor + servo
///         amplifier at the motor shaft, N·m/V, > 0.
///     rotor_inertia_kg_m2: J_m, rotor + gear inertia at the motor, kg·m², >= 0.
///     viscous_nm_s_per_rad: ν, viscous friction at the motor, N·m·s/rad, >= 0.
///     gear_ratio: n, motor turns per wheel turn, > 0.
///     wheel_radius_m: R, m, > 0.
#[pyclass(frozen, eq, module = "sph._sph")]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotorPhysics {
    pub(crate) inner: sph_core::MotorPhysics,
}

#[pymethods]
impl MotorPhysics {
    /// Robot mass for which Table 1 was identified, kg.
    #[classattr]
    const PAPER_ROBOT_MASS_KG: f64 = sph_core::MotorPhysics::PAPER_ROBOT_MASS_KG;

    #[new]
    #[pyo3(signature = (
        torque_constant_nm_per_v,
        rotor_inertia_kg_m2,
        viscous_nm_s_per_rad,
        gear_ratio,
        wheel_radius_m
    ))]
    fn new(
        #[pyo3(from_py_with = crate::util::arg::float::torque_constant_nm_per_v)]
        torque_constant_nm_per_v: f64,
        #[pyo3(from_py_with = crate::util::arg::float::rotor_inertia_kg_m2)]
        rotor_inertia_kg_m2: f64,
        #[pyo3(from_py_with = crate::util::arg::float::viscous_nm_s_per_rad)] viscous_nm_s_per_rad: f64,
        #[pyo3(from_py_with = crate::util::arg::float::gear_ratio)] gear_ratio: f64,
        #[pyo3(from_py_with = crate::util::arg::float::wheel_radius_m)] wheel_radius_m: f64,
    ) -> PyResult<Self> {
        Ok(MotorPhysics {
            inner: sph_core::MotorPhysics::new(
                torque_constant_nm_per_v,
                rotor_inertia_kg_m2,
                viscous_nm_s_per_rad,
                gear_ratio,
                wheel_radius_m,
            )
            .py()?,
        })
    }

    /// The paper's motor, derived so that a 3.8 kg robot gives exactly
    /// Table 1: K_m = 1.74e-3 N·m/V, n = 75, R = 38 mm, J0 = K_m/A0,
    /// ν = B0·J0, J_m = J0 − M·R²/(4n²).
    #[staticmethod]
    fn paper() -> Self {
        MotorPhysics {
            inner: sph_core::MotorPhysics::paper(),
        }
    }

    /// K_m, N·m/V.
    #[getter]
    fn torque_constant_nm_per_v(&self) -> f64 {
        self.inner.torque_constant_nm_per_v
    }

    /// J_m, kg·m².
    #[getter]
    fn rotor_inertia_kg_m2(&self) -> f64 {
        self.inner.rotor_inertia_kg_m2
    }

    /// ν, N·m·s/rad.
    #[getter]
    fn viscous_nm_s_per_rad(&self) -> f64 {
        self.inner.viscous_nm_s_per_rad
    }

    /// Gear ratio n.
    #[getter]
    fn gear_ratio(&self) -> f64 {
        self.inner.gear_ratio
    }

    /// Wheel radius R, m.
    #[getter]
    fn wheel_radius_m(&self) -> f64 {
        self.inner.wheel_radius_m
    }

    /// Motor-shaft angle to travel, x = R·θ/n, m per rad.
    #[getter]
    fn travel_m_per_rad(&self) -> f64 {
        self.inner.travel_m_per_rad()
    }

    /// Total inertia at one motor shaft for a robot of `mass_kg` (kg) on
    /// four wheels: J = J_m + M·R²/(4n²), kg·m².
    fn inertia_kg_m2(
        &self,
        #[pyo3(from_py_with = crate::util::arg::float::mass_kg)] mass_kg: f64,
    ) -> PyResult<f64> {
        self.inner.inertia_kg_m2(mass_kg).py()
    }

    /// The plant for a robot of `mass_kg` (kg) with input delay `delay_s` (s).
    #[pyo3(signature = (mass_kg, delay_s = 0.0539))]
    fn plant(
        &self,
        #[pyo3(from_py_with = crate::util::arg::float::mass_kg)] mass_kg: f64,
        #[pyo3(from_py_with = crate::util::arg::float::delay_s)] delay_s: f64,
    ) -> PyResult<Plant> {
        Ok(Plant::from_core(self.inner.plant(mass_kg, delay_s).py()?))
    }

    /// Slope load at each motor as an equivalent voltage (eq. 8):
    /// V_d = R·M·g·sin α/(4·n·K_m), V, for `mass_kg` (kg) and `slope_rad`
    /// (rad). Positive when climbing (it opposes the motion).
    fn slope_load_v(
        &self,
        #[pyo3(from_py_with = crate::util::arg::float::mass_kg)] mass_kg: f64,
        #[pyo3(from_py_with = crate::util::arg::float::slope_rad)] slope_rad: f64,
    ) -> PyResult<f64> {
        self.inner.slope_load_v(mass_kg, slope_rad).py()
    }

    /// The slope, rad, that a load voltage `load_v` (V) implies for a robot
    /// of `mass_kg` (kg). ParameterError if |sin α| would exceed 1.
    fn slope_from_load_v(
        &self,
        #[pyo3(from_py_with = crate::util::arg::float::load_v)] load_v: f64,
        #[pyo3(from_py_with = crate::util::arg::float::mass_kg)] mass_kg: f64,
    ) -> PyResult<f64> {
        self.inner.slope_from_load_v(load_v, mass_kg).py()
    }

    /// The slope, rad, that an SP-H disturbance estimate `d_hat_v` (V)
    /// implies for a robot of `mass_kg` (kg): a climb gives d̂ < 0 and a
    /// positive slope.
    fn slope_from_disturbance_rad(
        &self,
        #[pyo3(from_py_with = crate::util::arg::float::d_hat_v)] d_hat_v: f64,
        #[pyo3(from_py_with = crate::util::arg::float::mass_kg)] mass_kg: f64,
    ) -> PyResult<f64> {
        self.inner.slope_from_disturbance_rad(d_hat_v, mass_kg).py()
    }

    fn __repr__(&self) -> String {
        let m = &self.inner;
        format!(
            "MotorPhysics(torque_constant_nm_per_v={:?}, rotor_inertia_kg_m2={:?}, \
             viscous_nm_s_per_rad={:?}, gear_ratio={:?}, wheel_radius_m={:?})",
            m.torque_constant_nm_per_v,
            m.rotor_inertia_kg_m2,
            m.viscous_nm_s_per_rad,
            m.gear_ratio,
            m.wheel_radius_m
        )
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let m = slf.get().inner;
        let args = PyTuple::new(
            slf.py(),
            [
                m.torque_constant_nm_per_v,
                m.rotor_inertia_kg_m2,
                m.viscous_nm_s_per_rad,
                m.gear_ratio,
                m.wheel_radius_m,
            ],
        )?;
        PyTuple::new(slf.py(), [slf.get_type().into_any(), args.into_any()])
    }
}

/// `from_py_with` converters of the `Plant` and `MotorPhysics` arguments,
/// each naming its argument (see `crate::util::arg`).
pub(crate) mod arg {
    use pyo3::prelude::*;

    use super::{MotorPhysics, Plant};
    use crate::util::instance;

    /// Argument `plant`.
    pub(crate) fn plant(obj: &Bound<'_, PyAny>) -> PyResult<Plant> {
        instance("plant", "an sph.Plant", obj)
    }

    /// Argument `true_plant`.
    pub(crate) fn true_plant(obj: &Bound<'_, PyAny>) -> PyResult<Plant> {
        instance("true_plant", "an sph.Plant", obj)
    }

    /// Argument `model`.
    pub(crate) fn model(obj: &Bound<'_, PyAny>) -> PyResult<Plant> {
        instance("model", "an sph.Plant", obj)
    }

    /// Optional argument `plant` (None stays None).
    pub(crate) fn opt_plant(obj: &Bound<'_, PyAny>) -> PyResult<Option<Plant>> {
        if obj.is_none() {
            Ok(None)
        } else {
            plant(obj).map(Some)
        }
    }

    /// Optional argument `physics`: a MotorPhysics (copied) or None.
    pub(crate) fn opt_physics(obj: &Bound<'_, PyAny>) -> PyResult<Option<MotorPhysics>> {
        if obj.is_none() {
            Ok(None)
        } else {
            instance("physics", "an sph.MotorPhysics or None", obj).map(Some)
        }
    }
}
