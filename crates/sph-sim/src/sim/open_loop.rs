//! The open-loop step tests of `scenario.excitation`: every motor gets
//! [`ExcitationSpec::voltage_at`](crate::scenario::ExcitationSpec::voltage_at)
//! at each sample `t_k = k·excitation.sample_s` (held until the next
//! sample, reaching the motor `L_i` later); the encoders are read at `t_k`
//! before the command.

use super::result::RunResult;
use crate::error::Result;
use crate::metrics;
use crate::names::Run;
use crate::physics::{Robot, WheelMode};
use crate::scenario::Scenario;
use crate::series::{MotorSample, Series};

/// Runs the open-loop protocol of `scenario`. No controller or friction
/// compensator runs: `applied_v`, `command_v`, `compensated_v` and
/// `linear_v` are the commanded voltage, the reference is 0, the predictor
/// signals are 0. The metrics are reported under [`Run::OpenLoop`]
/// (`open-loop`; position errors against a zero reference: not meaningful).
pub fn simulate_open_loop(scenario: &Scenario) -> Result<RunResult> {
    scenario.validate()?;
    let s = scenario;
    let ex = &s.excitation;
    let enc = s.encoder()?;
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
            series.motors[i].push(&MotorSample {
                counts,
                measured_rad: enc.counts_to_rad(counts),
                command_v: v,
                compensated_v: v,
                applied_v: v,
                linear_v: v,
                angle_rad: theta[i],
                speed_rad_s: speed[i],
                terminal_v: terminal[i],
                stuck: modes[i] == WheelMode::Stuck,
                ..MotorSample::default()
            });
        }
        robot.command([v; 4]);
        series
            .chassis
            .push(robot.pose(), robot.body_velocity(), [0.0; 3]);
        series.time_s.push(t);
    }
    let metrics = metrics::compute(s, Run::OpenLoop, &series)?;
    Ok(RunResult {
        encoder_edges_lost: [0; 4],
        encoder_edges_added: [0; 4],
        stick_slip_events: robot.event_count(),
        mode_fallbacks: robot.fallback_count(),
        scenario: s.clone(),
        metrics,
        series,
    })
}
