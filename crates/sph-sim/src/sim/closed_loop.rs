//! The closed loop. At every sample `t_k = k·Ts` (`k = 0..=n`, `n·Ts ≥` the
//! trajectory's duration): the plant is integrated to `t_k`, each encoder is
//! read (truncating), each controller steps through
//! [`Scheme::step_counts`] on its reference (whole pulses and a fraction)
//! and its measured pulses — the firmware's input stage — and the four
//! voltages are commanded; each reaches its motor `L_i` later.

use sph_core::{FaultKind, Scheme};

use super::reference::ReferencePose;
use super::RunResult;
use crate::error::{Error, Result};
use crate::metrics;
use crate::names::WHEEL_NAMES;
use crate::physics::{Robot, WheelMode};
use crate::scenario::Scenario;
use crate::series::{MotorSample, Series};

/// A reference angle as firmware holds it: whole pulses (toward −∞) and
/// the fraction of a pulse in `[0, 1)`.
fn reference_counts(reference_rad: f64, rad_per_count: f64) -> (i64, f64) {
    let x = reference_rad / rad_per_count;
    let whole = x.floor();
    (whole as i64, x - whole)
}

/// Runs `scenario.controller.scheme` on `scenario` (validated first).
pub(crate) fn simulate_closed_loop(scenario: Scenario) -> Result<RunResult> {
    scenario.validate()?;
    let s = &scenario;
    let scheme = s.controller.scheme.as_str();
    let mv = s.body_move()?;
    let kin = s.kinematics()?;
    let enc = s.encoder()?;
    let rad_per_count = enc.rad_per_count();
    let ts = s.controller.ts_s;
    let h = ts / f64::from(s.sim.substeps);
    let mut robot = Robot::new(s.robot_model()?, s.integrator(ts))?;
    let one = s.motor_scheme(scheme)?;
    let mut schemes = [one, one, one, one];
    let mut drives = [s.motor_drive(scheme)?; 4];

    let n = ((mv.total_s() / ts) - 1e-9).ceil().max(0.0) as usize;
    let mut series = Series::default();
    series.reserve(n + 1);
    let mut ref_pose = ReferencePose::new(&mv, h);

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
            let (ref_counts, ref_frac) = reference_counts(refs[i], rad_per_count);
            let ctl = &mut schemes[i];
            let act = ctl.step_counts(ref_counts, ref_frac, counts, rad_per_count, &mut drives[i]);
            let fault = ctl.fault_status();
            if fault.active && fault.last == Some(FaultKind::NonFiniteState) {
                return Err(Error::Simulation {
                    t_s: t,
                    reason: format!("controller of motor {} diverged", WHEEL_NAMES[i]),
                });
            }
            applied[i] = act.applied_v;
            let sig = ctl.signals();
            series.motors[i].push(&MotorSample {
                reference_rad: refs[i],
                counts,
                measured_rad: enc.counts_to_rad(counts),
                prediction_rad: sig.prediction_rad,
                model_error_rad: sig.model_error_rad,
                h_v: sig.h_v,
                command_v: sig.command_v,
                compensated_v: act.compensated_v,
                applied_v: act.applied_v,
                linear_v: act.linear_v,
                disturbance_estimate_v: sig.disturbance_estimate_v,
                angle_rad: theta[i],
                speed_rad_s: speed[i],
                terminal_v: terminal[i],
                stuck: modes[i] == WheelMode::Stuck,
            });
        }
        robot.command(applied);
        series
            .chassis
            .push(robot.pose(), robot.body_velocity(), ref_pose.at(t));
        series.time_s.push(t);
    }
    let metrics = metrics::compute(s, scheme, &series)?;
    Ok(RunResult {
        stick_slip_events: robot.event_count(),
        mode_fallbacks: robot.fallback_count(),
        metrics,
        series,
        scenario,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn references_split_into_whole_pulses_and_a_fraction() {
        let q = std::f64::consts::FRAC_PI_2;
        assert_eq!(reference_counts(0.0, q), (0, 0.0));
        let (c, f) = reference_counts(2.5 * q, q);
        assert_eq!(c, 2);
        assert!((f - 0.5).abs() < 1e-12);
        let (c, f) = reference_counts(-0.25 * q, q);
        assert_eq!(c, -1);
        assert!((f - 0.75).abs() < 1e-12);
    }
}
