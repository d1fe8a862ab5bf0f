//! The closed loop: four motors, each with its own sph-core controller at
//! `Ts`, seeing only its own encoder counts, through the same API firmware
//! uses (`AnyScheme::by_name`, `Scheme::step_with` with a [`Drive`]).
//!
//! At every sample `t_k = k·Ts` (`k = 0..=n`, `n·Ts ≥` the trajectory's
//! duration): the plant is integrated to `t_k`, each encoder is read
//! (truncating), each controller steps on its reference and its counts, and
//! the four voltages are commanded; each reaches its motor `L_i` later.

use sph_core::kinematics::Mecanum;
use sph_core::trajectory::{BodyMove, Trapezoid};
use sph_core::{
    AnyScheme, Drive, Encoder, FrictionParams, MotorPhysics, Plant, Scheme, SmithConfig,
    SCHEME_NAMES,
};

use crate::error::{Error, Result};
use crate::metrics::{self, Metrics};
use crate::physics::{Robot, WheelMode};
use crate::scenario::{ModelPreset, ModelSource, Scenario};
use crate::series::Series;

/// Capacity of each controller's delay line, samples (`⌈L0/Ts⌉ ≤ 8`: down
/// to `Ts = 6.8 ms` with the paper's delay).
pub const DELAY_LINE: usize = 8;

/// The scheme type every motor runs.
pub type MotorScheme = AnyScheme<f64, DELAY_LINE>;

/// A finished run: the scenario exactly as run (its `controller.scheme`
/// set to the scheme used), its metrics and its time series.
#[derive(Debug, Clone, PartialEq)]
pub struct RunResult {
    /// The scenario as run; running it again gives the same result.
    pub scenario: Scenario,
    /// Metrics.
    pub metrics: Metrics,
    /// Time series.
    pub series: Series,
    /// Stick/slip events the plant went through.
    pub stick_slip_events: u64,
    /// Friction-mode resolutions that found no self-consistent assignment
    /// (the least inconsistent was used); 0 in every scenario tried.
    pub mode_fallbacks: u64,
}

/// The reference move of a scenario.
pub fn body_move(s: &Scenario) -> Result<BodyMove> {
    let t = &s.trajectory;
    let tr = Trapezoid::new(t.distance_m, t.v_max_m_s, t.a_max_m_s2, 0.0)
        .map_err(|e| Error::core("trajectory", e))?;
    let rot = Trapezoid::new(
        t.rotation_deg.to_radians(),
        t.yaw_rate_max_deg_s.to_radians(),
        t.yaw_accel_max_deg_s2.to_radians(),
        0.0,
    )
    .map_err(|e| Error::core("trajectory", e))?;
    BodyMove::new(tr, t.heading_deg.to_radians(), rot, t.hold_s)
        .map_err(|e| Error::core("trajectory", e))
}

/// How long a run of `s` lasts (motion + hold), s.
pub fn duration_s(s: &Scenario) -> Result<f64> {
    Ok(body_move(s)?.total_s())
}

/// Scheme name under which an open-loop (`excitation.enabled`) run is
/// reported and logged (`/open-loop/...` topics).
pub const OPEN_LOOP: &str = "open-loop";

/// The design each motor's controller is built from: the model of
/// `model.source` (the nominal motor at `controller.model_mass_kg`, or the
/// identified `model.a`, `model.b`, `model.delay_s`), with the model delay
/// of `controller.model`, the paper's tuning (double pole at −B0/2,
/// λ = `model.lambda_s`, Tustin H), output limit `motor.saturation_v`.
pub fn smith_config(s: &Scenario) -> Result<SmithConfig> {
    let m = &s.motor;
    let c = &s.controller;
    let plant = match s.model.source {
        ModelSource::Physics => {
            let physics = MotorPhysics::new(
                m.torque_constant_nm_per_v,
                m.rotor_inertia_kg_m2,
                m.viscous_nm_s_per_rad,
                m.gear_ratio,
                m.wheel_radius_m,
            )
            .map_err(|e| Error::core("motor", e))?;
            let delay = match c.model {
                ModelPreset::Exact => m.delay_s,
                ModelPreset::Paper => 2.0 * c.ts_s,
            };
            physics
                .plant(c.model_mass_kg, delay)
                .map_err(|e| Error::core("controller", e))?
        }
        ModelSource::Identified => {
            let delay = match c.model {
                ModelPreset::Exact => s.model.delay_s,
                ModelPreset::Paper => 2.0 * c.ts_s,
            };
            Plant::new(s.model.a, s.model.b, delay).map_err(|e| Error::core("model", e))?
        }
    };
    let mut cfg = SmithConfig::exact(plant, c.ts_s).map_err(|e| Error::core("controller", e))?;
    cfg.lambda_s = s.model.lambda_s;
    cfg.output_limit_v = m.saturation_v;
    Ok(cfg)
}

/// One motor's controller, as firmware builds it.
pub fn motor_scheme(s: &Scenario, scheme: &str) -> Result<MotorScheme> {
    if !SCHEME_NAMES.contains(&scheme) {
        return Err(Error::UnknownScheme {
            name: scheme.to_string(),
            known: SCHEME_NAMES.join(", "),
        });
    }
    MotorScheme::by_name(scheme, &smith_config(s)?).map_err(|e| Error::core("controller", e))
}

/// One motor's drive: friction compensator (eq. 38, the in-band rule
/// resolved for `scheme`) and saturation.
pub fn motor_drive(s: &Scenario, scheme: &str) -> Result<Drive<f64>> {
    let f = &s.friction;
    let enc = Encoder::new(s.motor.counts_per_turn).map_err(|e| Error::core("motor", e))?;
    let params = f.enabled.then(|| FrictionParams {
        min_v: f.min_v,
        coulomb_v: f.coulomb_v,
        band_rad: f.band_pulses * enc.rad_per_count(),
        in_band: f.in_band.resolve(scheme),
    });
    Drive::new(params, s.motor.saturation_v).map_err(|e| Error::core("friction", e))
}

/// Runs `scheme` (default: `controller.scheme`) on `scenario`, without a log.
/// With `excitation.enabled` it runs the open-loop step tests instead (see
/// [`simulate_open_loop`]; `scheme` must then be `None` or [`OPEN_LOOP`]).
pub fn simulate(scenario: &Scenario, scheme: Option<&str>) -> Result<RunResult> {
    if scenario.excitation.enabled {
        return match scheme {
            None | Some(OPEN_LOOP) => simulate_open_loop(scenario),
            Some(other) => Err(Error::key(
                "excitation.enabled",
                format!(
                    "an open-loop scenario runs no controller (asked for `{other}`); \
                     set excitation.enabled = false to run a scheme"
                ),
            )),
        };
    }
    let scheme = scheme.unwrap_or(&scenario.controller.scheme).to_string();
    let mut scenario = scenario.clone();
    scenario.controller.scheme = scheme.clone();
    scenario.validate()?;
    let s = &scenario;

    let mv = body_move(s)?;
    let kin = Mecanum::new(
        s.robot.lx_m,
        s.robot.ly_m,
        s.motor.wheel_radius_m,
        s.motor.gear_ratio,
    )
    .map_err(|e| Error::core("robot", e))?;
    let enc = Encoder::new(s.motor.counts_per_turn).map_err(|e| Error::core("motor", e))?;
    let ts = s.controller.ts_s;
    let mut robot = Robot::new(s.robot_model()?, s.integrator(ts))?;
    let mut schemes = [
        motor_scheme(s, &scheme)?,
        motor_scheme(s, &scheme)?,
        motor_scheme(s, &scheme)?,
        motor_scheme(s, &scheme)?,
    ];
    let drive = motor_drive(s, &scheme)?;
    let mut drives = [drive; 4];

    let n = ((mv.total_s() / ts) - 1e-9).ceil().max(0.0) as usize;
    let mut series = Series::default();
    for f in series.chassis.fields_mut() {
        f.reserve(n + 1);
    }
    let mut ref_pose = ReferencePose::new(&mv, ts / f64::from(s.sim.substeps));

    for k in 0..=n {
        let t = k as f64 * ts;
        robot.advance_to(t)?;
        let theta = robot.motor_angles_rad();
        let speed = robot.motor_speeds_rad_s();
        let terminal = robot.terminal_voltages_v();
        let modes = robot.wheel_modes();
        let refs = mv.motor_angles_rad(&kin, t);
        let mut applied = [0.0; 4];
        for i in 0..4 {
            let counts = enc.rad_to_counts(theta[i]);
            let measured: f64 = enc.counts_to_rad(counts);
            let act = schemes[i].step_with(refs[i], measured, &mut drives[i]);
            if !schemes[i].is_finite() || !act.applied_v.is_finite() {
                return Err(Error::Simulation {
                    t_s: t,
                    reason: format!("controller of motor {} diverged", crate::WHEEL_NAMES[i]),
                });
            }
            applied[i] = act.applied_v;
            let sig = *schemes[i].signals();
            let ms = &mut series.motors[i];
            ms.reference_rad.push(refs[i]);
            ms.counts.push(counts as f64);
            ms.measured_rad.push(measured);
            ms.prediction_rad.push(sig.prediction_rad);
            ms.model_error_rad.push(sig.model_error_rad);
            ms.h_v.push(sig.h_v);
            ms.command_v.push(sig.command_v);
            // V_c from the drive's report: linear = sat(V_c) − (V_c − V_r).
            ms.compensated_v
                .push(act.applied_v - act.linear_v + sig.command_v);
            ms.applied_v.push(act.applied_v);
            ms.linear_v.push(act.linear_v);
            ms.disturbance_estimate_v.push(sig.disturbance_estimate_v);
            ms.angle_rad.push(theta[i]);
            ms.speed_rad_s.push(speed[i]);
            ms.terminal_v.push(terminal[i]);
            ms.stuck.push(if modes[i] == WheelMode::Stuck {
                1.0
            } else {
                0.0
            });
        }
        robot.command(applied);
        let p = robot.pose();
        let v = robot.body_velocity();
        let r = ref_pose.at(t);
        let c = &mut series.chassis;
        c.x_m.push(p[0]);
        c.y_m.push(p[1]);
        c.yaw_rad.push(p[2]);
        c.vx_m_s.push(v[0]);
        c.vy_m_s.push(v[1]);
        c.yaw_rate_rad_s.push(v[2]);
        c.ref_x_m.push(r[0]);
        c.ref_y_m.push(r[1]);
        c.ref_yaw_rad.push(r[2]);
        series.time_s.push(t);
    }
    let metrics = metrics::compute(s, &scheme, &series)?;
    Ok(RunResult {
        stick_slip_events: robot.event_count(),
        mode_fallbacks: robot.fallback_count(),
        scenario,
        metrics,
        series,
    })
}

/// The open-loop step tests of `scenario.excitation`: every motor gets
/// [`ExcitationSpec::voltage_at`](crate::scenario::ExcitationSpec::voltage_at)
/// at each sample `t_k = k·excitation.sample_s` (held until the next
/// sample, reaching the motor `L_i` later); the encoders are read at
/// `t_k` before the command. No controller or friction compensator runs:
/// `applied_v`, `command_v`, `compensated_v` and `linear_v` are the
/// commanded voltage, the reference is 0, the predictor signals are 0. The
/// metrics are reported under the scheme name [`OPEN_LOOP`] (position
/// errors against a zero reference: not meaningful).
pub fn simulate_open_loop(scenario: &Scenario) -> Result<RunResult> {
    scenario.validate()?;
    let s = scenario;
    let ex = &s.excitation;
    let enc = Encoder::new(s.motor.counts_per_turn).map_err(|e| Error::core("motor", e))?;
    let dt = ex.sample_s;
    let mut robot = Robot::new(s.robot_model()?, s.integrator(dt))?;
    let n = ((ex.duration_s() / dt) - 1e-9).ceil().max(0.0) as usize;
    let mut series = Series::default();
    for k in 0..=n {
        let t = k as f64 * dt;
        robot.advance_to(t)?;
        let theta = robot.motor_angles_rad();
        let speed = robot.motor_speeds_rad_s();
        let terminal = robot.terminal_voltages_v();
        let modes = robot.wheel_modes();
        let v = ex.voltage_at(t);
        for i in 0..4 {
            let counts = enc.rad_to_counts(theta[i]);
            let measured: f64 = enc.counts_to_rad(counts);
            let ms = &mut series.motors[i];
            ms.reference_rad.push(0.0);
            ms.counts.push(counts as f64);
            ms.measured_rad.push(measured);
            ms.prediction_rad.push(0.0);
            ms.model_error_rad.push(0.0);
            ms.h_v.push(0.0);
            ms.command_v.push(v);
            ms.compensated_v.push(v);
            ms.applied_v.push(v);
            ms.linear_v.push(v);
            ms.disturbance_estimate_v.push(0.0);
            ms.angle_rad.push(theta[i]);
            ms.speed_rad_s.push(speed[i]);
            ms.terminal_v.push(terminal[i]);
            ms.stuck.push(if modes[i] == WheelMode::Stuck {
                1.0
            } else {
                0.0
            });
        }
        robot.command([v; 4]);
        let p = robot.pose();
        let bv = robot.body_velocity();
        let c = &mut series.chassis;
        c.x_m.push(p[0]);
        c.y_m.push(p[1]);
        c.yaw_rad.push(p[2]);
        c.vx_m_s.push(bv[0]);
        c.vy_m_s.push(bv[1]);
        c.yaw_rate_rad_s.push(bv[2]);
        c.ref_x_m.push(0.0);
        c.ref_y_m.push(0.0);
        c.ref_yaw_rad.push(0.0);
        series.time_s.push(t);
    }
    let metrics = metrics::compute(s, OPEN_LOOP, &series)?;
    Ok(RunResult {
        stick_slip_events: robot.event_count(),
        mode_fallbacks: robot.fallback_count(),
        scenario: s.clone(),
        metrics,
        series,
    })
}

/// The world-frame reference pose: the body-frame move integrated through
/// its own yaw, `ṗ* = R(ψ*(t))·v*(t)` (closed form without rotation,
/// Simpson's rule on steps of at most `h_s` otherwise).
struct ReferencePose {
    mv: BodyMove,
    h_s: f64,
    rotates: bool,
    t_s: f64,
    p: [f64; 2],
}

impl ReferencePose {
    fn new(mv: &BodyMove, h_s: f64) -> Self {
        let (_, _, yaw_end) = mv.displacement(mv.total_s());
        ReferencePose {
            mv: *mv,
            h_s,
            rotates: yaw_end != 0.0,
            t_s: 0.0,
            p: [0.0; 2],
        }
    }

    fn world_velocity(&self, t: f64) -> [f64; 2] {
        let (vx, vy, _) = self.mv.velocity(t);
        let (_, _, yaw) = self.mv.displacement(t);
        let (s, c) = yaw.sin_cos();
        [vx * c - vy * s, vx * s + vy * c]
    }

    /// Pose at `t_s` (non-decreasing calls).
    fn at(&mut self, t_s: f64) -> [f64; 3] {
        let (x, y, yaw) = self.mv.displacement(t_s);
        if !self.rotates {
            return [x, y, yaw];
        }
        if t_s > self.t_s {
            let n = (((t_s - self.t_s) / self.h_s).ceil() as usize).max(1);
            let h = (t_s - self.t_s) / n as f64;
            for j in 0..n {
                let a = self.t_s + j as f64 * h;
                let (v0, vm, v1) = (
                    self.world_velocity(a),
                    self.world_velocity(a + 0.5 * h),
                    self.world_velocity(a + h),
                );
                for d in 0..2 {
                    self.p[d] += h / 6.0 * (v0[d] + 4.0 * vm[d] + v1[d]);
                }
            }
            self.t_s = t_s;
        }
        [self.p[0], self.p[1], yaw]
    }
}
