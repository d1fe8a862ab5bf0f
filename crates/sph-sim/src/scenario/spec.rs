//! The scenario's sections as data: every key, its unit and its default
//! (the `paper` scenario, Section 7), and the named choices among them.
//! Reading, checking and deriving live next door (`toml`, `validate`,
//! `derived`).

use serde::{Deserialize, Serialize};
use sph_core::{InBand, KickModelInput, MotorPhysics, SchemeName};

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
///
/// The motor is given either by its physical constants (`K_m`, `J_m`, `ν`,
/// gear, wheel: the plant then follows from the robot's mass, eq. 7) or,
/// plainly, by its plant `A`, `B` (`a`, `b`, e.g. from a datasheet or a
/// step test of the loaded motor): with `a > 0`, `J_m` and `ν` are derived
/// so that the plant at the scenario's total mass is exactly `(a, b)`, and
/// the controller's model is `(a, b, delay_s)` (the `physics` model source;
/// `controller.model_mass_kg` is then not used). Giving `a`, `b` and a
/// different `rotor_inertia_kg_m2` or `viscous_nm_s_per_rad` is an error.
///
/// `delay_s` is the one delay: the plant's, and the model's (with
/// `controller.model = "exact"`); `model.delay_s` is read only with
/// `model.source = "identified"`. `saturation_v` is read as the old name of
/// `supply_v`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MotorSpec {
    /// Plant gain `A = K_m/J` at the motor shaft with the whole robot on it,
    /// rad/(V·s²); 0 (the default): from the physical constants.
    pub a: f64,
    /// Plant pole `B = ν/J`, 1/s (read with `a > 0`; must be 0 otherwise).
    pub b: f64,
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
    /// Supply: the drive's saturation of the amplifier input, ±V (8.7).
    pub supply_v: f64,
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
    /// A 2-sample model delay, as eq. 37's printed H implies (spelled
    /// `paper`: the paper's printed design).
    #[serde(rename = "paper")]
    TwoSampleDelay,
}

sph_core::registry! {
    impl ModelPreset as "controller.model" {
        Exact => "exact",
        TwoSampleDelay => "paper",
    }
    unknown: crate::error::Error = crate::names::unknown_name;
}

/// The controller each motor runs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ControllerSpec {
    /// The scheme (`sp`, `sp-h`, `sp-pid`, ...: [`SchemeName::NAMES`]).
    #[serde(with = "crate::names::scheme_text")]
    pub scheme: SchemeName,
    /// Sample time, s (25 ms).
    pub ts_s: f64,
    /// Model delay preset.
    pub model: ModelPreset,
    /// Robot mass the model's A, B are identified for, kg (3.8: Table 1).
    pub model_mass_kg: f64,
    /// The controller's own output limit ±V; 0 (the default): the supply,
    /// `motor.supply_v`.
    pub output_limit_v: f64,
}

/// In-band rule of the friction compensator (eq. 38, first row).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum InBandChoice {
    /// Per scheme: `zero` for sp-pid (as the paper ran
    /// it), `hold-load-pulse` for SP-H (`sp-h`: inside its band over the
    /// whole operating envelope, docs/envelope.md), `hold-load` for every
    /// other.
    Auto,
    /// Hold `−d̂`, the load-equivalent voltage from the disturbance estimate.
    HoldLoad,
    /// Hold `−d̂` inside the band, and outside it while held by stiction,
    /// with one-sample pulses toward the reference
    /// (`sph_core::InBand::HoldLoadPulse`, docs/in-band-rules.md).
    HoldLoadPulse,
    /// Hold the last voltage: eq. 38 as printed (hunts, docs/in-band-rules.md).
    HoldLast,
    /// Zero inside the band: sp-pid's compensator.
    Zero,
}

impl InBandChoice {
    /// The rule used for `scheme`.
    pub fn resolve(self, scheme: SchemeName) -> InBand {
        match self {
            InBandChoice::Auto if scheme == SchemeName::SpPid => InBand::Zero,
            InBandChoice::Auto if scheme == SchemeName::SpH => InBand::HoldLoadPulse,
            InBandChoice::Auto | InBandChoice::HoldLoad => InBand::HoldLoad,
            InBandChoice::HoldLoadPulse => InBand::HoldLoadPulse,
            InBandChoice::HoldLast => InBand::HoldLast,
            InBandChoice::Zero => InBand::Zero,
        }
    }
}

sph_core::registry! {
    impl InBandChoice as "friction.in_band" {
        Auto => "auto",
        HoldLoad => "hold-load",
        HoldLoadPulse => "hold-load-pulse",
        HoldLast => "hold-last",
        Zero => "zero",
    }
    unknown: crate::error::Error = crate::names::unknown_name;
}

/// What drives the predictor's models in eq. 38's minimum-kick row
/// (`sph_core::KickModelInput`, docs/model-inputs.md).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum KickModelChoice {
    /// The command `V_r` (sph's default, measured better).
    #[default]
    Command,
    /// What reaches the plant's linear part, `V_c − V_f^K·sign(V_c)`.
    Plant,
}

impl KickModelChoice {
    /// sph-core's value.
    pub fn to_core(self) -> KickModelInput {
        match self {
            KickModelChoice::Command => KickModelInput::Command,
            KickModelChoice::Plant => KickModelInput::Plant,
        }
    }
}

sph_core::registry! {
    impl KickModelChoice as "friction.kick_model_input" {
        Command => "command",
        Plant => "plant",
    }
    unknown: crate::error::Error = crate::names::unknown_name;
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
    /// What the models get in the minimum-kick row (`command`).
    pub kick_model_input: KickModelChoice,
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

sph_core::registry! {
    impl ModelSource as "model.source" {
        Physics => "physics",
        Identified => "identified",
    }
    unknown: crate::error::Error = crate::names::unknown_name;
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
    /// `controller.model = "exact"`; the `paper` preset uses 2·Ts). With
    /// `source = "physics"` the model's delay is `motor.delay_s`, and this
    /// key holds it (giving another value is an error).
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

sph_core::registry! {
    impl IntegratorChoice as "sim.integrator" {
        Exponential => "exponential",
        Rk4 => "rk4",
    }
    unknown: crate::error::Error = crate::names::unknown_name;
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

/// The wheel `faults.stall_wheel` blocks (`none`: no stall).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum StallWheel {
    /// No stall.
    #[default]
    None,
    /// Front left.
    Fl,
    /// Front right.
    Fr,
    /// Back left.
    Bl,
    /// Back right.
    Br,
}

impl StallWheel {
    /// The index of the stalled wheel (FL, FR, BL, BR: 0 to 3), or `None`.
    pub fn wheel_index(self) -> Option<usize> {
        match self {
            StallWheel::None => None,
            StallWheel::Fl => Some(0),
            StallWheel::Fr => Some(1),
            StallWheel::Bl => Some(2),
            StallWheel::Br => Some(3),
        }
    }
}

sph_core::registry! {
    impl StallWheel as "faults.stall_wheel" {
        None => "none",
        Fl => "fl",
        Fr => "fr",
        Bl => "bl",
        Br => "br",
    }
    unknown: crate::error::Error = crate::names::unknown_name;
}

/// What a missed control tick (`faults.missed_sample_rate`) does: how an
/// overrun of the control task meets the controller.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum OverrunMode {
    /// The task does not run at the tick; the controller is stepped once
    /// through `sph_core::Held` on its last reading (its models advance one
    /// sample under the voltage the motor kept).
    #[default]
    Told,
    /// The task runs late: it samples and actuates once the overrun ends,
    /// a uniform time in `[0, Ts − sample_jitter_s)` after the tick (drawn
    /// from the run's stream); the controller steps as usual, unaware.
    Late,
    /// The tick is lost: no sample, no actuation, the voltage holds. The
    /// next tick that runs counts the ticks lost since the last (as the
    /// board example's timer task does) and, before its own step, steps the
    /// controller once per lost tick through `Held` on the reading it has
    /// just taken, with that tick's reference: the reference and the models
    /// keep the clock.
    Lost,
}

sph_core::registry! {
    impl OverrunMode as "faults.overrun_mode" {
        Told => "told",
        Late => "late",
        Lost => "lost",
    }
    unknown: crate::error::Error = crate::names::unknown_name;
}

/// Real-world faults (docs/envelope.md), all off by default. The random
/// ones are drawn from the run's own stream: a function of the whole
/// scenario (its TOML text), so the same scenario always meets the same
/// faults and every draw of a sweep meets its own.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FaultSpec {
    /// Each control instant moves uniformly within ± this, s (`[0, Ts/2)`).
    pub sample_jitter_s: f64,
    /// Probability that a control step is skipped (task overrun): the last
    /// voltage stays applied and the controller's next step knows one
    /// sample passed (`[0, 1)`).
    pub missed_sample_rate: f64,
    /// Mean length of a run of missed samples, samples (`≥ 1`). Misses
    /// follow a two-state (Gilbert) chain with stationary miss rate `p =
    /// missed_sample_rate` and mean run length `B`: after a miss the next
    /// sample is missed with probability `1 − 1/B`, after a sample that ran
    /// with probability `p/(B·(1 − p))`. Any `B ≤ 1/(1 − p)` (the default
    /// 1 among them) gives independent misses, whose mean run is `1/(1 − p)`.
    pub missed_sample_burst: f64,
    /// How a missed sample meets the controller: `told`, `late` or `lost`
    /// ([`OverrunMode`]).
    pub overrun_mode: OverrunMode,
    /// Time from sampling to the new voltage reaching the amplifier, s
    /// (`[0, Ts)`); the previous voltage holds until then, and the motor's
    /// own delay follows.
    pub compute_latency_s: f64,
    /// Probability that an encoder reading is off by ±1 count for one
    /// sample, per wheel and sample (`[0, 1]`).
    pub encoder_glitch_rate: f64,
    /// Probability that the decoder misses an edge the count passes, per
    /// edge (`[0, 1]`): the count drifts for good, against the motion, and
    /// the controller cannot see it; the true position is unaffected.
    pub encoder_drop_rate: f64,
    /// Probability that the decoder counts an edge twice, per edge
    /// (`[0, 1 − encoder_drop_rate]`): the count drifts for good, with the
    /// motion.
    pub encoder_extra_rate: f64,
    /// The wheel blocked (an obstacle) from `stall_from_s` to `stall_to_s`.
    pub stall_wheel: StallWheel,
    /// Start of the stall, s.
    pub stall_from_s: f64,
    /// End of the stall, s (≥ `stall_from_s`).
    pub stall_to_s: f64,
    /// The true delay of every motor exceeds the model's by this much, s
    /// (`[0, 1]`).
    pub extra_delay_s: f64,
    /// Backlash of every motor's gear: the total width of the dead zone
    /// between the motor shaft (where the encoder is) and its wheel,
    /// motor-shaft rad (`[0, 2π]`; 0: rigid). Each rotor starts in the
    /// middle of its gap.
    pub backlash_rad: f64,
}

impl FaultSpec {
    /// True if any random fault (jitter, missed samples, glitches, lost or
    /// extra edges) is on.
    pub fn any_random(&self) -> bool {
        self.sample_jitter_s > 0.0
            || self.missed_sample_rate > 0.0
            || self.encoder_glitch_rate > 0.0
            || self.encoder_drop_rate > 0.0
            || self.encoder_extra_rate > 0.0
    }
}

impl Default for FaultSpec {
    fn default() -> Self {
        FaultSpec {
            sample_jitter_s: 0.0,
            missed_sample_rate: 0.0,
            missed_sample_burst: 1.0,
            overrun_mode: OverrunMode::Told,
            compute_latency_s: 0.0,
            encoder_glitch_rate: 0.0,
            encoder_drop_rate: 0.0,
            encoder_extra_rate: 0.0,
            stall_wheel: StallWheel::None,
            stall_from_s: 0.0,
            stall_to_s: 0.0,
            extra_delay_s: 0.0,
            backlash_rad: 0.0,
        }
    }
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
    /// Faults (all off by default).
    pub faults: FaultSpec,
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
            a: 0.0,
            b: 0.0,
            torque_constant_nm_per_v: p.torque_constant_nm_per_v,
            rotor_inertia_kg_m2: p.rotor_inertia_kg_m2,
            viscous_nm_s_per_rad: p.viscous_nm_s_per_rad,
            gear_ratio: p.gear_ratio,
            wheel_radius_m: p.wheel_radius_m,
            stiction_v: 0.85,
            coulomb_v: 0.2898,
            supply_v: 8.7,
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
            scheme: SchemeName::SpH,
            ts_s: 0.025,
            model: ModelPreset::Exact,
            model_mass_kg: MotorPhysics::PAPER_ROBOT_MASS_KG,
            output_limit_v: 0.0,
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
            kick_model_input: KickModelChoice::Command,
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
            faults: FaultSpec::default(),
        }
    }
}
