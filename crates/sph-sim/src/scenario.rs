//! Scenarios: robot, motors, terrain, trajectory, controller and friction
//! compensator, in TOML.
//!
//! A scenario file may give only the keys it changes; every other key comes
//! from the `paper` scenario (or from the built-in named by an optional
//! top-level `base = "NAME"`). An unknown key, a value of the wrong type or
//! a value out of range is an [`Error::Scenario`] naming the dotted key
//! (`terrain.slope_deg`) and the reason.
//!
//! ```
//! use sph_sim::Scenario;
//! let s = Scenario::from_toml_str("[terrain]\nslope_deg = 10\n").unwrap();
//! assert_eq!(s.terrain.slope_deg, 10.0);
//! assert_eq!(s.robot.payload_kg, 3.28); // the rest is the paper's
//! let e = Scenario::from_toml_str("[terrain]\nslop_deg = 10\n").unwrap_err();
//! assert_eq!(e.to_string(), "terrain.slop_deg: unknown key");
//! ```
//!
//! **Frames.** The terrain is an inclined plane; the world frame lies in the
//! plane with its x axis along the robot's initial heading. Gravity acts
//! down the steepest descent, `terrain.ascent_heading_deg` gives the
//! direction of steepest *ascent* in that frame (0 = straight ahead is
//! uphill, 180 = downhill, 90 = uphill to the robot's left). Motor angles are
//! motor-shaft radians (`x = R·θ/n`, model.md §1).

use std::collections::BTreeMap;
use std::path::Path;

use serde::{Deserialize, Serialize};
use sph_core::{InBand, MotorPhysics, SCHEME_NAMES};

use crate::error::{Error, Result};

/// Names accepted by [`Scenario::builtin`].
pub const BUILTIN_NAMES: &[&str] = &[
    "paper", "flat", "downhill", "sideways", "diagonal", "turning", "uneven", "light", "identify",
];

/// The terrain: an inclined plane.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Terrain {
    /// Slope angle α, degrees, in `[0, 45]`.
    pub slope_deg: f64,
    /// Direction of steepest ascent in the world (plane) frame, degrees
    /// counter-clockwise from the robot's initial heading.
    pub ascent_heading_deg: f64,
}

/// The chassis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RobotSpec {
    /// Robot mass including wheels, kg (paper: 3.8).
    pub mass_kg: f64,
    /// Extra payload, kg (paper: 3.28 kg trailer). Treated as a point mass
    /// at the chassis centre, pulled at the axle height (no pitch moment).
    pub payload_kg: f64,
    /// Yaw inertia of the chassis about its centre, kg·m² (the motors'
    /// rotors are added through the kinematics).
    pub yaw_inertia_kg_m2: f64,
    /// Half wheel base (centre to axle, along x), m.
    pub lx_m: f64,
    /// Half track (centre to wheel, along y), m.
    pub ly_m: f64,
}

/// The nominal motor, shared by all four (see [`Spread`] for per-motor
/// differences). Motor-shaft frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MotorSpec {
    /// Torque per volt of motor + servo amplifier `K_m`, N·m/V.
    pub torque_constant_nm_per_v: f64,
    /// Rotor + gear inertia `J_m` at the motor shaft, kg·m².
    pub rotor_inertia_kg_m2: f64,
    /// Viscous friction `ν` at the motor shaft, N·m·s/rad.
    pub viscous_nm_s_per_rad: f64,
    /// Gear ratio `n` (motor turns per wheel turn).
    pub gear_ratio: f64,
    /// Wheel radius `R`, m.
    pub wheel_radius_m: f64,
    /// Stiction break-away `V_f^S` as an equivalent voltage, V (0.85).
    pub stiction_v: f64,
    /// Coulomb friction `V_f^K` as an equivalent voltage, V (0.2898).
    pub coulomb_v: f64,
    /// Saturation of the amplifier input, V (8.7).
    pub saturation_v: f64,
    /// Input delay `L`, s (0.0539; continuous, not a multiple of Ts).
    pub delay_s: f64,
    /// Encoder pulses per motor turn (4); the decoder truncates.
    pub counts_per_turn: u32,
}

/// Per-motor differences, wheels ordered FL, FR, BL, BR. Scales multiply
/// the nominal [`MotorSpec`] value; the delay offset is added to it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Spread {
    /// Scale of `K_m`, per motor.
    pub torque_constant_scale: [f64; 4],
    /// Scale of `J_m`, per motor.
    pub rotor_inertia_scale: [f64; 4],
    /// Scale of `ν`, per motor.
    pub viscous_scale: [f64; 4],
    /// Scale of the stiction break-away voltage, per motor.
    pub stiction_scale: [f64; 4],
    /// Scale of the Coulomb voltage, per motor.
    pub coulomb_scale: [f64; 4],
    /// Added to the delay, s, per motor.
    pub delay_offset_s: [f64; 4],
}

/// The reference: a trapezoidal move in the body frame, then a hold.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TrajectorySpec {
    /// Distance to travel, m (negative: backwards along the heading).
    pub distance_m: f64,
    /// Direction of travel in the body frame, degrees (0 forward, 90 left).
    pub heading_deg: f64,
    /// Speed limit, m/s.
    pub v_max_m_s: f64,
    /// Acceleration limit, m/s².
    pub a_max_m_s2: f64,
    /// Rotation during the move, degrees counter-clockwise.
    pub rotation_deg: f64,
    /// Yaw-rate limit, deg/s.
    pub yaw_rate_max_deg_s: f64,
    /// Yaw-acceleration limit, deg/s².
    pub yaw_accel_max_deg_s2: f64,
    /// Hold at the end, s.
    pub hold_s: f64,
}

/// Which model sits inside each motor's predictor.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ModelPreset {
    /// The model delay is the motor's `delay_s` exactly (fractional part by
    /// the modified z-transform): sph's default.
    Exact,
    /// A 2-sample model delay, as eq. 37's printed H implies.
    Paper,
}

/// The controller each motor runs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ControllerSpec {
    /// Scheme name, one of `sph_core::SCHEME_NAMES` (`sp`, `sp-h`, `sp-pid`, ...).
    pub scheme: String,
    /// Sample time, s (25 ms).
    pub ts_s: f64,
    /// Model delay preset.
    pub model: ModelPreset,
    /// Robot mass the model's A, B are identified for, kg (3.8: Table 1).
    pub model_mass_kg: f64,
}

/// In-band rule of the friction compensator (eq. 38, first row).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum InBandChoice {
    /// Per scheme: `zero` for the earlier scheme `sp-pid` (as the paper ran
    /// it), `hold-load` for every other.
    Auto,
    /// Hold `−d̂`, the load-equivalent voltage from the disturbance estimate.
    HoldLoad,
    /// Hold the last voltage: eq. 38 as printed (hunts, model.md §11).
    HoldLast,
    /// Zero inside the band: the earlier scheme's compensator.
    Zero,
}

impl InBandChoice {
    /// The rule used for `scheme`.
    pub fn resolve(self, scheme: &str) -> InBand {
        match self {
            InBandChoice::Auto if scheme == "sp-pid" => InBand::Zero,
            InBandChoice::Auto | InBandChoice::HoldLoad => InBand::HoldLoad,
            InBandChoice::HoldLast => InBand::HoldLast,
            InBandChoice::Zero => InBand::Zero,
        }
    }
}

/// The TOML spelling of an in-band rule.
pub fn in_band_name(rule: InBand) -> &'static str {
    match rule {
        InBand::Zero => "zero",
        InBand::HoldLast => "hold-last",
        InBand::HoldLoad => "hold-load",
    }
}

/// The friction compensator of eq. 38 in front of each motor.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FrictionSpec {
    /// False: no compensator (saturation only).
    pub enabled: bool,
    /// In-band rule.
    pub in_band: InBandChoice,
    /// Minimum kick `V_f^min`, V (0.9).
    pub min_v: f64,
    /// Coulomb voltage the compensator adds, V (0.2898).
    pub coulomb_v: f64,
    /// Error band `e_min`, encoder pulses (2).
    pub band_pulses: f64,
}

/// Where each motor's predictor model (A0, B0, L0) comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ModelSource {
    /// From the nominal [`MotorSpec`] at `controller.model_mass_kg`
    /// (eq. 7: `A = K_m/J`, `B = ν/J`).
    Physics,
    /// The `a`, `b`, `delay_s` of [`ModelSpec`], e.g. written by
    /// `sph-sim identify LOG.mcap --write-config ctl.toml`.
    Identified,
}

/// The model inside each motor's predictor, and the tuning built on it.
/// The gains follow the paper's rules from whichever model is used: P
/// controller with a double pole at `−B0/2` (`Kp = B0²/(4·A0)`), H of
/// eq. 36 with `k = Kp·L0 + B0/A0` and time constant `lambda_s`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ModelSpec {
    /// `physics` (default) or `identified`.
    pub source: ModelSource,
    /// Identified A0, rad/(V·s²), motor shaft (used when `source = "identified"`).
    pub a: f64,
    /// Identified B0, 1/s (used when `source = "identified"`).
    pub b: f64,
    /// Identified delay L0, s (used when `source = "identified"` and
    /// `controller.model = "exact"`; the `paper` preset uses 2·Ts).
    pub delay_s: f64,
    /// Time constant λ of H(s), s (0.05, eq. 37).
    pub lambda_s: f64,
}

/// Open-loop step tests (paper Section 4.2) instead of the closed loop:
/// every motor gets the same voltage protocol, sampled and logged every
/// `sample_s`; no controller runs. The protocol: `rest_s` at 0 V, then for
/// each of `levels` voltages evenly spaced from `min_v` to `max_v`, a step
/// of `+V` then one of `−V`, each `on_s` long followed by `off_s` at 0 V
/// (so every step starts from rest); then a slow ramp 0 → `ramp_v` over
/// `ramp_s`, `off_s` at rest, the same ramp to `−ramp_v`, `off_s` at rest
/// (the ramps bracket the stiction break-away voltage).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ExcitationSpec {
    /// True: run the open-loop protocol (the trajectory and controller are ignored).
    pub enabled: bool,
    /// Sample (and log) interval, s (1 ms: at 25 ms the fit degrades to ≈ 4 %).
    pub sample_s: f64,
    /// Rest before the first step, s.
    pub rest_s: f64,
    /// Smallest step voltage, V.
    pub min_v: f64,
    /// Largest step voltage, V.
    pub max_v: f64,
    /// Number of step voltages (each run in both directions).
    pub levels: u32,
    /// Duration of each step, s.
    pub on_s: f64,
    /// Rest after each step and ramp, s.
    pub off_s: f64,
    /// Final voltage of the slow ramps, V (0: no ramps).
    pub ramp_v: f64,
    /// Duration of each ramp, s.
    pub ramp_s: f64,
}

impl ExcitationSpec {
    /// The step voltages, V, in the order applied (`+V`, `−V` per level).
    pub fn step_voltages(&self) -> Vec<f64> {
        let n = self.levels.max(1);
        let mut out = Vec::with_capacity(2 * n as usize);
        for i in 0..n {
            let v = if n == 1 {
                self.min_v
            } else {
                self.min_v + (self.max_v - self.min_v) * f64::from(i) / f64::from(n - 1)
            };
            out.push(v);
            out.push(-v);
        }
        out
    }

    /// Total duration of the protocol, s.
    pub fn duration_s(&self) -> f64 {
        let steps = 2.0 * f64::from(self.levels) * (self.on_s + self.off_s);
        let ramps = if self.ramp_v > 0.0 {
            2.0 * (self.ramp_s + self.off_s)
        } else {
            0.0
        };
        self.rest_s + steps + ramps
    }

    /// The commanded voltage at `t_s`, V.
    pub fn voltage_at(&self, t_s: f64) -> f64 {
        let t = t_s - self.rest_s;
        if t < 0.0 {
            return 0.0;
        }
        let period = self.on_s + self.off_s;
        let levels = self.step_voltages();
        let steps_end = 2.0 * f64::from(self.levels) * period;
        if t < steps_end {
            let i = ((t / period) as usize).min(levels.len().saturating_sub(1));
            return if t - i as f64 * period < self.on_s {
                levels[i]
            } else {
                0.0
            };
        }
        if self.ramp_v <= 0.0 {
            return 0.0;
        }
        let r = t - steps_end;
        let leg = self.ramp_s + self.off_s;
        if r < self.ramp_s {
            self.ramp_v * r / self.ramp_s
        } else if r < leg {
            0.0
        } else if r < leg + self.ramp_s {
            -self.ramp_v * (r - leg) / self.ramp_s
        } else {
            0.0
        }
    }
}

/// How the plant is integrated (see [`crate::physics::Integrator`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum IntegratorChoice {
    /// Exact exponential steps between events (Lawson RK4 while the chassis
    /// turns): the default.
    Exponential,
    /// The reference: classical RK4, `substeps` steps per controller sample.
    Rk4,
}

/// Integration settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SimSpec {
    /// `exponential` (default) or `rk4` (the reference).
    pub integrator: IntegratorChoice,
    /// RK4 steps per controller sample for `integrator = "rk4"` (the step is
    /// at most `ts_s/substeps`; delay switches and stick/slip events are
    /// hit exactly).
    pub substeps: u32,
}

/// A complete scenario. Build one with [`Scenario::builtin`],
/// [`Scenario::from_toml_str`], [`Scenario::from_path`] or [`Scenario::load`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Scenario {
    /// Name (the JSON key `scenario`).
    pub name: String,
    /// One line on what it shows.
    pub description: String,
    /// Terrain.
    pub terrain: Terrain,
    /// Chassis.
    pub robot: RobotSpec,
    /// Nominal motor.
    pub motor: MotorSpec,
    /// Per-motor spread.
    pub spread: Spread,
    /// Reference move.
    pub trajectory: TrajectorySpec,
    /// Controller.
    pub controller: ControllerSpec,
    /// Friction compensator.
    pub friction: FrictionSpec,
    /// The predictor's model (physics or identified).
    pub model: ModelSpec,
    /// Open-loop step tests for identification (off by default).
    pub excitation: ExcitationSpec,
    /// Integrator.
    pub sim: SimSpec,
}

impl Default for Terrain {
    fn default() -> Self {
        Terrain {
            slope_deg: 15.0,
            ascent_heading_deg: 0.0,
        }
    }
}

impl Default for RobotSpec {
    fn default() -> Self {
        RobotSpec {
            mass_kg: 3.8,
            payload_kg: 3.28,
            // A 0.30 × 0.25 m plate of 3.8 kg: M(a² + b²)/12.
            yaw_inertia_kg_m2: 0.048,
            lx_m: 0.10,
            ly_m: 0.12,
        }
    }
}

impl Default for MotorSpec {
    fn default() -> Self {
        let p = MotorPhysics::paper();
        MotorSpec {
            torque_constant_nm_per_v: p.torque_constant_nm_per_v,
            rotor_inertia_kg_m2: p.rotor_inertia_kg_m2,
            viscous_nm_s_per_rad: p.viscous_nm_s_per_rad,
            gear_ratio: p.gear_ratio,
            wheel_radius_m: p.wheel_radius_m,
            stiction_v: 0.85,
            coulomb_v: 0.2898,
            saturation_v: 8.7,
            delay_s: 0.0539,
            counts_per_turn: 4,
        }
    }
}

impl Default for Spread {
    fn default() -> Self {
        Spread {
            torque_constant_scale: [1.0; 4],
            rotor_inertia_scale: [1.0; 4],
            viscous_scale: [1.0; 4],
            stiction_scale: [1.0; 4],
            coulomb_scale: [1.0; 4],
            delay_offset_s: [0.0; 4],
        }
    }
}

impl Default for TrajectorySpec {
    fn default() -> Self {
        TrajectorySpec {
            distance_m: 1.0,
            heading_deg: 0.0,
            v_max_m_s: 0.1,
            a_max_m_s2: 0.2,
            rotation_deg: 0.0,
            yaw_rate_max_deg_s: 45.0,
            yaw_accel_max_deg_s2: 90.0,
            hold_s: 3.0,
        }
    }
}

impl Default for ControllerSpec {
    fn default() -> Self {
        ControllerSpec {
            scheme: "sp-h".to_string(),
            ts_s: 0.025,
            model: ModelPreset::Exact,
            model_mass_kg: MotorPhysics::PAPER_ROBOT_MASS_KG,
        }
    }
}

impl Default for FrictionSpec {
    fn default() -> Self {
        FrictionSpec {
            enabled: true,
            in_band: InBandChoice::Auto,
            min_v: 0.9,
            coulomb_v: 0.2898,
            band_pulses: 2.0,
        }
    }
}

impl Default for ModelSpec {
    fn default() -> Self {
        ModelSpec {
            source: ModelSource::Physics,
            a: 1631.32,
            b: 19.97,
            delay_s: 0.0539,
            lambda_s: 0.05,
        }
    }
}

impl Default for ExcitationSpec {
    fn default() -> Self {
        ExcitationSpec {
            enabled: false,
            sample_s: 0.001,
            rest_s: 0.2,
            min_v: 1.5,
            max_v: 6.0,
            levels: 4,
            on_s: 0.5,
            off_s: 0.5,
            ramp_v: 1.3,
            ramp_s: 2.5,
        }
    }
}

impl Default for SimSpec {
    fn default() -> Self {
        SimSpec {
            integrator: IntegratorChoice::Exponential,
            substeps: 50,
        }
    }
}

impl Default for Scenario {
    fn default() -> Self {
        Scenario {
            name: "paper".to_string(),
            description: "Section 7: 15° ramp, 3.8 kg robot + 3.28 kg trailer, 1 m up the \
                          slope at 100 mm/s and 200 mm/s², then a 3 s hold"
                .to_string(),
            terrain: Terrain::default(),
            robot: RobotSpec::default(),
            motor: MotorSpec::default(),
            spread: Spread::default(),
            trajectory: TrajectorySpec::default(),
            controller: ControllerSpec::default(),
            friction: FrictionSpec::default(),
            model: ModelSpec::default(),
            excitation: ExcitationSpec::default(),
            sim: SimSpec::default(),
        }
    }
}

/// Most controller samples a run may take.
pub const MAX_SAMPLES: f64 = 1e6;

/// String-valued keys with a fixed set of values.
const ENUM_KEYS: &[(&str, &[&str])] = &[
    ("controller.model", &["exact", "paper"]),
    ("model.source", &["physics", "identified"]),
    ("sim.integrator", &["exponential", "rk4"]),
    (
        "friction.in_band",
        &["auto", "hold-load", "hold-last", "zero"],
    ),
];

impl Scenario {
    /// The paper's experiment (Section 7); every other scenario starts here.
    pub fn paper() -> Self {
        Scenario::default()
    }

    /// A built-in scenario by name (see [`BUILTIN_NAMES`]).
    pub fn builtin(name: &str) -> Result<Self> {
        let mut s = Scenario::paper();
        let described = |s: &mut Scenario, d: &str| {
            s.name = name.to_string();
            s.description = d.to_string();
        };
        match name {
            "paper" => {}
            "flat" => {
                described(&mut s, "the paper's run on flat ground (7.08 kg, no slope)");
                s.terrain.slope_deg = 0.0;
            }
            "downhill" => {
                described(&mut s, "1 m straight down the 15° ramp, 7.08 kg");
                s.terrain.ascent_heading_deg = 180.0;
            }
            "sideways" => {
                described(
                    &mut s,
                    "1 m to the left, straight up the 15° ramp (the robot stands across it)",
                );
                s.trajectory.heading_deg = 90.0;
                s.terrain.ascent_heading_deg = 90.0;
            }
            "diagonal" => {
                described(
                    &mut s,
                    "1 m at 45° (front-left/back-right wheels idle), 15° ramp ahead",
                );
                s.trajectory.heading_deg = 45.0;
            }
            "turning" => {
                described(&mut s, "a 90° turn in place on the 15° ramp, 7.08 kg");
                s.trajectory.distance_m = 0.0;
                s.trajectory.rotation_deg = 90.0;
            }
            "uneven" => {
                described(
                    &mut s,
                    "the paper's run with four different motors (±10 % gain, ±15 % friction, delay spread)",
                );
                s.spread.torque_constant_scale = [1.1, 0.9, 1.0, 0.95];
                s.spread.rotor_inertia_scale = [1.0, 1.1, 0.9, 1.05];
                s.spread.viscous_scale = [0.9, 1.1, 1.05, 1.0];
                s.spread.stiction_scale = [1.15, 0.85, 1.0, 1.1];
                s.spread.coulomb_scale = [1.1, 0.9, 0.95, 1.15];
                s.spread.delay_offset_s = [0.0, 0.004, -0.003, 0.002];
            }
            "identify" => {
                described(
                    &mut s,
                    "open-loop step tests (Section 4.2) on flat ground, 3.8 kg, logged at 1 ms: \
                     feed the log to `sph-sim identify`",
                );
                s.terrain.slope_deg = 0.0;
                s.robot.payload_kg = 0.0;
                s.excitation.enabled = true;
            }
            "light" => {
                described(
                    &mut s,
                    "the paper's run without the trailer (3.8 kg on the 15° ramp)",
                );
                s.robot.payload_kg = 0.0;
            }
            _ => {
                return Err(Error::key(
                    "scenario",
                    format!(
                        "unknown built-in scenario `{name}` (known: {})",
                        BUILTIN_NAMES.join(", ")
                    ),
                ))
            }
        }
        Ok(s)
    }

    /// A built-in name, or else a path to a TOML file.
    pub fn load(name_or_path: &str) -> Result<Self> {
        if BUILTIN_NAMES.contains(&name_or_path) {
            return Scenario::builtin(name_or_path);
        }
        let p = Path::new(name_or_path);
        if p.exists() || name_or_path.ends_with(".toml") {
            return Scenario::from_path(p);
        }
        Scenario::builtin(name_or_path)
    }

    /// Parses a scenario file's text; missing keys come from `paper` (or
    /// from the built-in named by a top-level `base`). `name` defaults to
    /// the base's name.
    pub fn from_toml_str(text: &str) -> Result<Self> {
        Self::parse(text, "<string>", None)
    }

    /// Reads a scenario file; `name` defaults to the file stem.
    pub fn from_path(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        let stem = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "scenario".to_string());
        Self::parse(&text, &path.display().to_string(), Some(&stem))
    }

    fn parse(text: &str, origin: &str, default_name: Option<&str>) -> Result<Self> {
        let mut user: toml::Table =
            toml::from_str(text).map_err(|e| parse_error(&e, text, origin))?;
        let base = match user.remove("base") {
            None => Scenario::paper(),
            Some(toml::Value::String(b)) => Scenario::builtin(&b)
                .map_err(|_| Error::key("base", format!("unknown built-in scenario `{b}`")))?,
            Some(v) => {
                return Err(Error::key(
                    "base",
                    format!("expected a string, found {}", v.type_str()),
                ))
            }
        };
        let named = user.contains_key("name");
        let mut s = base.merged(&user)?;
        if !named {
            if let Some(n) = default_name {
                s.name = n.to_string();
            }
        }
        Ok(s)
    }

    /// This scenario with the keys of `table` (nested like the TOML file)
    /// replaced; checked and validated.
    pub fn merged(&self, table: &toml::Table) -> Result<Self> {
        let mut base = self.to_table()?;
        merge(&mut base, table, "")?;
        for (key, allowed) in ENUM_KEYS {
            if let Some(toml::Value::String(v)) = lookup(&base, key) {
                if !allowed.contains(&v.as_str()) {
                    return Err(Error::key(
                        *key,
                        format!("`{v}` is not one of {}", allowed.join(", ")),
                    ));
                }
            }
        }
        let s: Scenario = toml::Value::Table(base)
            .try_into()
            .map_err(|e: toml::de::Error| Error::key("scenario", one_line(e.message())))?;
        s.validate()?;
        Ok(s)
    }

    /// This scenario with the keys of the TOML file at `path` (a partial
    /// scenario such as the controller configuration `sph-sim identify
    /// --write-config` writes) replaced; checked and validated. The file
    /// may not name a `base`.
    pub fn with_file(&self, path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        let origin = path.display().to_string();
        let user: toml::Table =
            toml::from_str(&text).map_err(|e| parse_error(&e, &text, &origin))?;
        if user.contains_key("base") {
            return Err(Error::key(
                "base",
                format!("{origin}: a file applied with --config may not name a base"),
            ));
        }
        self.merged(&user)
    }

    /// This scenario with dotted keys replaced, e.g.
    /// `("terrain.slope_deg", 10.0.into())`. Checked and validated.
    pub fn with_overrides<'a, I>(&self, overrides: I) -> Result<Self>
    where
        I: IntoIterator<Item = (&'a str, toml::Value)>,
    {
        let mut t = toml::Table::new();
        for (key, value) in overrides {
            insert_dotted(&mut t, key, value)?;
        }
        self.merged(&t)
    }

    /// This scenario with `KEY=VALUE` assignments applied; the value is
    /// TOML (`10`, `"sp-pid"`, `[1, 1, 1, 1]`); a bare word is a string.
    pub fn with_assignments<S: AsRef<str>>(&self, assignments: &[S]) -> Result<Self> {
        let mut pairs: Vec<(String, toml::Value)> = Vec::new();
        for a in assignments {
            let a = a.as_ref();
            let (k, v) = a
                .split_once('=')
                .ok_or_else(|| Error::key(a, "expected KEY=VALUE"))?;
            let k = k.trim();
            let v = v.trim();
            let value = parse_value(v).unwrap_or_else(|| toml::Value::String(v.to_string()));
            pairs.push((k.to_string(), value));
        }
        self.with_overrides(pairs.iter().map(|(k, v)| (k.as_str(), v.clone())))
    }

    /// The scenario as a TOML document (every key), which
    /// [`from_toml_str`](Self::from_toml_str) reads back to an equal scenario.
    pub fn to_toml(&self) -> Result<String> {
        toml::to_string_pretty(self).map_err(|e| Error::key("scenario", one_line(&e.to_string())))
    }

    fn to_table(&self) -> Result<toml::Table> {
        toml::Table::try_from(self).map_err(|e| Error::key("scenario", one_line(&e.to_string())))
    }

    /// Total robot mass (robot + payload), kg.
    pub fn total_mass_kg(&self) -> f64 {
        self.robot.mass_kg + self.robot.payload_kg
    }

    /// Checks every value's range, naming the key at fault.
    pub fn validate(&self) -> Result<()> {
        let t = &self.terrain;
        range("terrain.slope_deg", t.slope_deg, 0.0, 45.0)?;
        finite("terrain.ascent_heading_deg", t.ascent_heading_deg)?;
        let r = &self.robot;
        positive("robot.mass_kg", r.mass_kg)?;
        non_negative("robot.payload_kg", r.payload_kg)?;
        positive("robot.yaw_inertia_kg_m2", r.yaw_inertia_kg_m2)?;
        positive("robot.lx_m", r.lx_m)?;
        positive("robot.ly_m", r.ly_m)?;
        let m = &self.motor;
        positive("motor.torque_constant_nm_per_v", m.torque_constant_nm_per_v)?;
        positive("motor.rotor_inertia_kg_m2", m.rotor_inertia_kg_m2)?;
        non_negative("motor.viscous_nm_s_per_rad", m.viscous_nm_s_per_rad)?;
        positive("motor.gear_ratio", m.gear_ratio)?;
        positive("motor.wheel_radius_m", m.wheel_radius_m)?;
        non_negative("motor.stiction_v", m.stiction_v)?;
        non_negative("motor.coulomb_v", m.coulomb_v)?;
        positive("motor.saturation_v", m.saturation_v)?;
        range("motor.delay_s", m.delay_s, 0.0, 1.0)?;
        if m.counts_per_turn == 0 || m.counts_per_turn > 1 << 20 {
            return Err(Error::key(
                "motor.counts_per_turn",
                "must be in [1, 1048576]",
            ));
        }
        let sp = &self.spread;
        for (key, v) in [
            ("spread.torque_constant_scale", &sp.torque_constant_scale),
            ("spread.rotor_inertia_scale", &sp.rotor_inertia_scale),
        ] {
            for x in v {
                range(key, *x, 1e-3, 1e3)
                    .map_err(|_| Error::key(key, "each must be in [0.001, 1000]"))?;
            }
        }
        for (key, v) in [
            ("spread.viscous_scale", &sp.viscous_scale),
            ("spread.stiction_scale", &sp.stiction_scale),
            ("spread.coulomb_scale", &sp.coulomb_scale),
        ] {
            for x in v {
                range(key, *x, 0.0, 1e3)
                    .map_err(|_| Error::key(key, "each must be in [0, 1000]"))?;
            }
        }
        for i in 0..4 {
            let stiction = m.stiction_v * sp.stiction_scale[i];
            let coulomb = m.coulomb_v * sp.coulomb_scale[i];
            if coulomb > stiction {
                return Err(Error::key(
                    "motor.coulomb_v",
                    format!("Coulomb friction of motor {} ({coulomb} V) exceeds its stiction ({stiction} V)", crate::WHEEL_NAMES[i]),
                ));
            }
            let d = m.delay_s + sp.delay_offset_s[i];
            if !(d.is_finite() && (0.0..=1.0).contains(&d)) {
                return Err(Error::key(
                    "spread.delay_offset_s",
                    format!(
                        "delay of motor {} would be {d} s, outside [0, 1]",
                        crate::WHEEL_NAMES[i]
                    ),
                ));
            }
        }
        let tr = &self.trajectory;
        range("trajectory.distance_m", tr.distance_m, -100.0, 100.0)?;
        finite("trajectory.heading_deg", tr.heading_deg)?;
        positive("trajectory.v_max_m_s", tr.v_max_m_s)?;
        positive("trajectory.a_max_m_s2", tr.a_max_m_s2)?;
        range("trajectory.rotation_deg", tr.rotation_deg, -3600.0, 3600.0)?;
        positive("trajectory.yaw_rate_max_deg_s", tr.yaw_rate_max_deg_s)?;
        positive("trajectory.yaw_accel_max_deg_s2", tr.yaw_accel_max_deg_s2)?;
        non_negative("trajectory.hold_s", tr.hold_s)?;
        let c = &self.controller;
        if !SCHEME_NAMES.contains(&c.scheme.as_str()) {
            return Err(Error::UnknownScheme {
                name: c.scheme.clone(),
                known: SCHEME_NAMES.join(", "),
            });
        }
        range("controller.ts_s", c.ts_s, 1e-4, 1.0)?;
        positive("controller.model_mass_kg", c.model_mass_kg)?;
        let f = &self.friction;
        non_negative("friction.min_v", f.min_v)?;
        non_negative("friction.coulomb_v", f.coulomb_v)?;
        non_negative("friction.band_pulses", f.band_pulses)?;
        if f.enabled && f.min_v > m.saturation_v {
            return Err(Error::key(
                "friction.min_v",
                "must not exceed motor.saturation_v",
            ));
        }
        if self.sim.substeps == 0 || self.sim.substeps > 1000 {
            return Err(Error::key("sim.substeps", "must be in [1, 1000]"));
        }
        let md = &self.model;
        if md.source == ModelSource::Identified {
            positive("model.a", md.a)?;
            positive("model.b", md.b)?;
        } else {
            finite("model.a", md.a)?;
            finite("model.b", md.b)?;
        }
        range("model.delay_s", md.delay_s, 0.0, 1.0)?;
        positive("model.lambda_s", md.lambda_s)?;
        let ex = &self.excitation;
        range("excitation.sample_s", ex.sample_s, 1e-5, 1.0)?;
        non_negative("excitation.rest_s", ex.rest_s)?;
        non_negative("excitation.min_v", ex.min_v)?;
        positive("excitation.max_v", ex.max_v)?;
        if ex.min_v > ex.max_v {
            return Err(Error::key(
                "excitation.min_v",
                format!("must not exceed excitation.max_v ({})", ex.max_v),
            ));
        }
        if ex.max_v > m.saturation_v {
            return Err(Error::key(
                "excitation.max_v",
                format!("must not exceed motor.saturation_v ({})", m.saturation_v),
            ));
        }
        if ex.levels == 0 || ex.levels > 100 {
            return Err(Error::key("excitation.levels", "must be in [1, 100]"));
        }
        positive("excitation.on_s", ex.on_s)?;
        non_negative("excitation.off_s", ex.off_s)?;
        range("excitation.ramp_v", ex.ramp_v, 0.0, m.saturation_v)?;
        positive("excitation.ramp_s", ex.ramp_s)?;
        if ex.enabled {
            let total = ex.duration_s();
            if total > 3600.0 {
                return Err(Error::key(
                    "excitation",
                    format!("the protocol would last {total:.0} s (more than an hour)"),
                ));
            }
            let samples = total / ex.sample_s;
            if samples > MAX_SAMPLES {
                return Err(Error::key(
                    "excitation.sample_s",
                    format!("the run would need {samples:.0} samples (more than {MAX_SAMPLES})"),
                ));
            }
            return Ok(());
        }
        let total = crate::sim::duration_s(self)?;
        if total > 3600.0 {
            return Err(Error::key(
                "trajectory",
                format!("the run would last {total:.0} s (more than an hour)"),
            ));
        }
        let samples = total / c.ts_s;
        if samples > MAX_SAMPLES {
            return Err(Error::key(
                "controller.ts_s",
                format!("the run would need {samples:.0} samples (more than {MAX_SAMPLES})"),
            ));
        }
        Ok(())
    }
}

fn finite(key: &str, x: f64) -> Result<f64> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(Error::key(key, "must be finite"))
    }
}

fn positive(key: &str, x: f64) -> Result<f64> {
    finite(key, x)?;
    if x > 0.0 {
        Ok(x)
    } else {
        Err(Error::key(key, format!("must be > 0 (got {x})")))
    }
}

fn non_negative(key: &str, x: f64) -> Result<f64> {
    finite(key, x)?;
    if x >= 0.0 {
        Ok(x)
    } else {
        Err(Error::key(key, format!("must be >= 0 (got {x})")))
    }
}

fn range(key: &str, x: f64, lo: f64, hi: f64) -> Result<f64> {
    finite(key, x)?;
    if (lo..=hi).contains(&x) {
        Ok(x)
    } else {
        Err(Error::key(
            key,
            format!("must be in [{lo}, {hi}] (got {x})"),
        ))
    }
}

/// Collapses a message onto one line.
fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

fn parse_error(e: &toml::de::Error, text: &str, origin: &str) -> Error {
    let (line, column) = match e.span() {
        Some(span) => {
            let before = text.get(..span.start).unwrap_or(text);
            let line = before.matches('\n').count() + 1;
            let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
            (line, column)
        }
        None => (1, 1),
    };
    // An unknown-field error from serde never reaches here: the document is
    // parsed into a plain table first, and keys are checked by `merge`.
    Error::Parse {
        origin: origin.to_string(),
        line,
        column,
        message: one_line(e.message()),
    }
}

/// Parses a single TOML value (`10`, `"x"`, `[1, 2]`, `true`).
fn parse_value(v: &str) -> Option<toml::Value> {
    let doc = format!("v = {v}");
    let t: toml::Table = toml::from_str(&doc).ok()?;
    t.get("v").cloned()
}

fn insert_dotted(t: &mut toml::Table, key: &str, value: toml::Value) -> Result<()> {
    let parts: Vec<&str> = key.split('.').collect();
    if parts.iter().any(|p| p.is_empty()) {
        return Err(Error::key(key, "empty key segment"));
    }
    let mut cur = t;
    for p in &parts[..parts.len() - 1] {
        let entry = cur
            .entry(p.to_string())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        cur = match entry {
            toml::Value::Table(t) => t,
            _ => return Err(Error::key(key, "conflicting assignments")),
        };
    }
    cur.insert(parts[parts.len() - 1].to_string(), value);
    Ok(())
}

fn lookup<'a>(t: &'a toml::Table, key: &str) -> Option<&'a toml::Value> {
    let mut parts = key.split('.');
    let first = parts.next()?;
    let mut v = t.get(first)?;
    for p in parts {
        v = v.as_table()?.get(p)?;
    }
    Some(v)
}

/// Deep-merges `user` into `base`, refusing keys `base` lacks and values of
/// another type (integers are accepted for floats; arrays keep their length).
fn merge(base: &mut toml::Table, user: &toml::Table, prefix: &str) -> Result<()> {
    for (k, v) in user {
        let key = if prefix.is_empty() {
            k.clone()
        } else {
            format!("{prefix}.{k}")
        };
        let slot = base
            .get_mut(k)
            .ok_or_else(|| Error::key(&key, "unknown key"))?;
        match (slot, v) {
            (toml::Value::Table(b), toml::Value::Table(u)) => merge(b, u, &key)?,
            (toml::Value::Array(b), toml::Value::Array(u)) => {
                if b.len() != u.len() {
                    return Err(Error::key(
                        &key,
                        format!("expected {} values, found {}", b.len(), u.len()),
                    ));
                }
                for (i, (bs, us)) in b.iter_mut().zip(u).enumerate() {
                    *bs = coerce(bs, us, &format!("{key}[{i}]"))?;
                }
            }
            (slot, v) => *slot = coerce(slot, v, &key)?,
        }
    }
    Ok(())
}

/// `v` checked against the type of `like`.
fn coerce(like: &toml::Value, v: &toml::Value, key: &str) -> Result<toml::Value> {
    use toml::Value as V;
    Ok(match (like, v) {
        (V::Float(_), V::Float(x)) => V::Float(*x),
        (V::Float(_), V::Integer(i)) => V::Float(*i as f64),
        (V::Integer(_), V::Integer(i)) => {
            if *i < 0 || *i > u32::MAX as i64 {
                return Err(Error::key(
                    key,
                    format!("must be in [0, {}] (got {i})", u32::MAX),
                ));
            }
            V::Integer(*i)
        }
        (V::String(_), V::String(s)) => V::String(s.clone()),
        (V::Boolean(_), V::Boolean(b)) => V::Boolean(*b),
        (like, v) => {
            return Err(Error::key(
                key,
                format!("expected {}, found {}", type_name(like), type_name(v)),
            ))
        }
    })
}

fn type_name(v: &toml::Value) -> &'static str {
    match v {
        toml::Value::Float(_) => "a number",
        toml::Value::Integer(_) => "an integer",
        toml::Value::String(_) => "a string",
        toml::Value::Boolean(_) => "a boolean",
        toml::Value::Array(_) => "an array",
        toml::Value::Table(_) => "a table",
        toml::Value::Datetime(_) => "a date-time",
    }
}

/// All dotted keys of a scenario with their TOML values, for listing.
pub fn keys(s: &Scenario) -> Result<BTreeMap<String, toml::Value>> {
    fn walk(t: &toml::Table, prefix: &str, out: &mut BTreeMap<String, toml::Value>) {
        for (k, v) in t {
            let key = if prefix.is_empty() {
                k.clone()
            } else {
                format!("{prefix}.{k}")
            };
            match v {
                toml::Value::Table(t) => walk(t, &key, out),
                v => {
                    out.insert(key, v.clone());
                }
            }
        }
    }
    let mut out = BTreeMap::new();
    walk(&s.to_table()?, "", &mut out);
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_builtin_round_trips_through_toml() {
        for name in BUILTIN_NAMES {
            let s = Scenario::builtin(name).unwrap();
            let text = s.to_toml().unwrap();
            let back = Scenario::from_toml_str(&text).unwrap();
            assert_eq!(back, s, "{name}");
            s.validate().unwrap();
        }
    }

    #[test]
    fn contract_keys_exist() {
        let k = keys(&Scenario::paper()).unwrap();
        for key in [
            "terrain.slope_deg",
            "terrain.ascent_heading_deg",
            "robot.mass_kg",
            "robot.payload_kg",
            "trajectory.distance_m",
            "trajectory.heading_deg",
            "trajectory.v_max_m_s",
            "trajectory.a_max_m_s2",
            "trajectory.hold_s",
            "controller.scheme",
            "controller.ts_s",
            "friction.in_band",
        ] {
            assert!(k.contains_key(key), "{key}");
        }
    }

    #[test]
    fn partial_file_takes_the_rest_from_paper_or_base() {
        let s =
            Scenario::from_toml_str("robot.payload_kg = 0\n[trajectory]\nhold_s = 1.5").unwrap();
        assert_eq!(s.robot.payload_kg, 0.0);
        assert_eq!(s.trajectory.hold_s, 1.5);
        assert_eq!(s.terrain.slope_deg, 15.0);
        assert_eq!(s.name, "paper");
        let s = Scenario::from_toml_str("base = \"turning\"\nterrain.slope_deg = 5").unwrap();
        assert_eq!(s.trajectory.rotation_deg, 90.0);
        assert_eq!(s.terrain.slope_deg, 5.0);
    }

    #[test]
    fn errors_name_the_key_and_reason_on_one_line() {
        let cases: &[(&str, &str)] = &[
            ("[terrain]\nslop_deg = 1", "terrain.slop_deg: unknown key"),
            (
                "[terrain]\nslope_deg = \"steep\"",
                "terrain.slope_deg: expected a number, found a string",
            ),
            (
                "terrain.slope_deg = 60",
                "terrain.slope_deg: must be in [0, 45] (got 60)",
            ),
            ("robot.mass_kg = -1", "robot.mass_kg: must be > 0 (got -1)"),
            (
                "trajectory.v_max_m_s = nan",
                "trajectory.v_max_m_s: must be finite",
            ),
            (
                "controller.scheme = \"pid\"",
                "controller.scheme: unknown scheme `pid`",
            ),
            (
                "friction.in_band = \"hold\"",
                "friction.in_band: `hold` is not one of",
            ),
            (
                "spread.stiction_scale = [1, 1]",
                "spread.stiction_scale: expected 4 values, found 2",
            ),
            (
                "motor.counts_per_turn = -4",
                "motor.counts_per_turn: must be in [0,",
            ),
            (
                "motor.counts_per_turn = 0",
                "motor.counts_per_turn: must be in [1,",
            ),
            ("base = \"moon\"", "base: unknown built-in scenario `moon`"),
            ("[bogus]\nx = 1", "bogus: unknown key"),
            ("terrain = 3", "terrain: expected a table, found an integer"),
        ];
        for (text, want) in cases {
            let e = Scenario::from_toml_str(text).unwrap_err();
            let msg = e.to_string();
            assert!(
                msg.starts_with(want),
                "{text:?}: got {msg:?}, want {want:?}"
            );
            assert!(!msg.contains('\n'), "{msg:?}");
            assert!(e.is_input_error());
        }
        let e = Scenario::from_toml_str("terrain.slope_deg = = 3").unwrap_err();
        assert!(matches!(e, Error::Parse { line: 1, .. }), "{e}");
        assert!(!e.to_string().contains('\n'));
    }

    #[test]
    fn overrides_and_assignments() {
        let s = Scenario::paper()
            .with_overrides([("terrain.slope_deg", toml::Value::Float(5.0))])
            .unwrap();
        assert_eq!(s.terrain.slope_deg, 5.0);
        let s = Scenario::paper()
            .with_assignments(&[
                "controller.scheme=sp-pid",
                "friction.in_band = \"hold-last\"",
                "robot.payload_kg=0",
            ])
            .unwrap();
        assert_eq!(s.controller.scheme, "sp-pid");
        assert_eq!(s.friction.in_band, InBandChoice::HoldLast);
        assert_eq!(s.robot.payload_kg, 0.0);
        let e = Scenario::paper()
            .with_assignments(&["terrain.nope=1"])
            .unwrap_err();
        assert_eq!(e.key_name(), Some("terrain.nope"));
    }
}
