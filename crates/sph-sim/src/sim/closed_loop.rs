//! The closed loop. At every sample `t_k = k·Ts` (`k = 0..=n`, `n·Ts ≥` the
//! trajectory's duration): the plant is integrated to `t_k`, each encoder is
//! read (truncating), each controller steps through
//! [`Scheme::step_counts`] on its reference (whole pulses and a fraction)
//! and its measured pulses — the firmware's input stage — and the four
//! voltages are commanded; each reaches its motor `L_i` later.
//!
//! With `[faults]` (docs/envelope.md): the control instant of sample `k` is
//! `k·Ts` plus a uniform jitter (the controller still takes its reference at
//! `k·Ts`: its clock is the sample counter). Missed ticks come from a
//! two-state chain ([`MissChain`]: a rate and a mean burst length) and meet
//! the controller as `faults.overrun_mode` says: `told`, the last voltages
//! stay applied and each controller is stepped through [`sph_core::Held`] on its last
//! reading (its models advance one sample under the voltage the motor really
//! kept); `late`, the task samples and actuates when the overrun ends, later
//! in the same period; `lost`, nothing happens at the tick, and the next
//! tick that runs first steps each controller through `Held` once per lost
//! tick (that tick's reference, the reading just taken), as the board
//! example's timer task does. A new voltage reaches the amplifier
//! `compute_latency_s` after its sample (the motor's delay follows). The
//! decoder loses or doubles edges for good ([`EdgeFaults`]); a glitch adds
//! ±1 to one reading; the stalled wheel is blocked in its window
//! (`Robot::set_blocked`); the extra delay is added to every motor's true
//! delay, not to the model's. The random faults are drawn from a stream
//! keyed by the scenario itself ([`fault_seed`]).

use sph_core::{Actuation, FaultKind};

use super::faults::{EdgeFaults, MissChain};
use super::reference::ReferencePose;
use super::result::RunResult;
use crate::error::{Error, Result};
use crate::metrics;
use crate::names::{Run, WHEEL_NAMES};
use crate::physics::{Robot, WheelMode};
use crate::pil::{ControllerKind, Controllers, StepOut};
use crate::random::unit;
use crate::scenario::{OverrunMode, Scenario};
use crate::series::{MotorSample, Series};

/// A reference angle as firmware holds it: whole pulses (toward −∞) and
/// the fraction of a pulse in `[0, 1)`.
fn reference_counts(reference_rad: f64, rad_per_count: f64) -> (i64, f64) {
    let x = reference_rad / rad_per_count;
    let whole = x.floor();
    (whole as i64, x - whole)
}

/// The active fault of `f` as the log writes it: 0 none, else the C API's
/// `SPH_FAULT_*` code (1 + the kind's index in [`FaultKind::ALL`]).
fn fault_code(f: sph_core::FaultStatus) -> u8 {
    match f.last {
        Some(k) if f.active => 1 + k.index() as u8,
        _ => 0,
    }
}

/// The seed of a scenario's fault stream: FNV-1a of its TOML text (the
/// same scenario always meets the same faults).
fn fault_seed(s: &Scenario) -> Result<u64> {
    let text = s.to_toml()?;
    Ok(text.bytes().fold(0xCBF2_9CE4_8422_2325u64, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01B3)
    }))
}

/// Dimensions of the fault stream (per sample `k`): jitter, missed sample,
/// then per wheel a glitch and its sign, then a late task's lateness (the
/// decoder's edges have their own, [`EdgeFaults`]).
const DIM_JITTER: u64 = 0;
const DIM_MISSED: u64 = 1;
const DIM_GLITCH: u64 = 2;
const DIM_GLITCH_SIGN: u64 = 6;
const DIM_LATE: u64 = 10;

/// Which signals a run records.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Record {
    /// Every signal of [`Series`].
    All,
    /// Only those [`metrics::compute`] reads (time; each motor's reference,
    /// measured angle, applied voltage, `d̂`, stuck flag; the chassis pose
    /// and reference pose); the others are NaN, so that a metric reading
    /// one of them would show it (and the test
    /// `a_metrics_only_run_gives_the_same_metrics` fail).
    Metrics,
}

/// Runs `scenario.controller.scheme` on `scenario` (validated first) with
/// the controllers of `controller`, recording `record`; `on_sample` sees
/// the series after each sample is appended.
pub(crate) fn simulate_closed_loop(
    scenario: Scenario,
    controller: ControllerKind,
    record: Record,
    on_sample: &mut dyn FnMut(&Series),
) -> Result<RunResult> {
    scenario.validate()?;
    let s = &scenario;
    let scheme = s.controller.scheme;
    let mv = s.body_move()?;
    let kin = s.kinematics()?;
    let enc = s.encoder()?;
    let rad_per_count = enc.rad_per_count();
    let ts = s.controller.ts_s;
    let h = ts / f64::from(s.sim.substeps);
    let faults = &s.faults;
    let mut model = s.robot_model()?;
    for m in model.motors.iter_mut() {
        m.delay_s += faults.extra_delay_s;
    }
    let mut robot = Robot::new(model, s.integrator(ts))?;
    let seed = if faults.any_random() {
        fault_seed(s)?
    } else {
        0
    };
    let draw = |k: usize, dim: u64| unit(seed, k as u64, dim);
    let stall = faults
        .stall_wheel
        .wheel_index()
        .filter(|_| faults.stall_to_s > faults.stall_from_s);
    let (mut stall_on, mut stall_done) = (false, false);
    let mut misses = MissChain::new(faults.missed_sample_rate, faults.missed_sample_burst);
    let mut edges = EdgeFaults::new(seed, faults.encoder_drop_rate, faults.encoder_extra_rate);
    let mode = faults.overrun_mode;
    // `lost`: the first of the ticks lost since the last that ran.
    let mut lost_from: Option<usize> = None;
    let mut last_act = [Actuation::<f64>::default(); 4];
    let mut last_counts = [0i64; 4];
    let mut ctls = Controllers::new(controller, s, scheme)?;

    let mut last_out = [StepOut::at_rest(); 4];
    let n = ((mv.total_s() / ts) - 1e-9).ceil().max(0.0) as usize;
    let mut series = Series::default();
    series.reserve(n + 1);
    let mut ref_pose = ReferencePose::new(&mv, h);

    for k in 0..=n {
        let t = k as f64 * ts;
        let missed = faults.missed_sample_rate > 0.0 && misses.next(draw(k, DIM_MISSED));
        // The task ran at this tick (on time or late); `told` and `lost`
        // misses did not run it.
        let ran = !missed || mode == OverrunMode::Late;
        let t_now = if missed && mode == OverrunMode::Late {
            // The overrun ends within the period, before the next tick's
            // earliest (jittered) instant.
            let late = draw(k, DIM_LATE) * (ts - faults.sample_jitter_s);
            (t + late).max(robot.time_s())
        } else if faults.sample_jitter_s > 0.0 {
            let j = (2.0 * draw(k, DIM_JITTER) - 1.0) * faults.sample_jitter_s;
            (t + j).max(robot.time_s())
        } else {
            t
        };
        if let Some(w) = stall {
            if !stall_on && faults.stall_from_s <= t_now {
                robot.advance_to(faults.stall_from_s.max(robot.time_s()))?;
                robot.set_blocked(w, true);
                stall_on = true;
            }
            if stall_on && !stall_done && faults.stall_to_s <= t_now {
                robot.advance_to(faults.stall_to_s.max(robot.time_s()))?;
                robot.set_blocked(w, false);
                stall_done = true;
            }
        }
        robot.advance_to(t_now)?;
        let theta = robot.motor_angles_rad();
        let speed = robot.motor_speeds_rad_s();
        let terminal = robot.terminal_voltages_v();
        let modes = robot.wheel_modes();
        let refs = mv.motor_angles_rad(&kin, t);
        let mut applied = [0.0; 4];
        let catch_up = if ran { lost_from.take() } else { None };
        for i in 0..4 {
            let mut counts = edges.read(k, i, enc.rad_to_counts(theta[i]));
            let dim = i as u64;
            if faults.encoder_glitch_rate > 0.0
                && draw(k, DIM_GLITCH + dim) < faults.encoder_glitch_rate
            {
                counts += if draw(k, DIM_GLITCH_SIGN + dim) < 0.5 {
                    -1
                } else {
                    1
                };
            }
            let (ref_counts, ref_frac) = reference_counts(refs[i], rad_per_count);
            let out = if !ran && mode == OverrunMode::Lost {
                // Lost: nothing runs; the motor keeps its voltage.
                None
            } else if !ran {
                // Told: the task did not run: the motor keeps its voltage,
                // and the controller steps once under it on its last reading.
                Some(ctls.step(
                    i,
                    ref_counts,
                    ref_frac,
                    last_counts[i],
                    rad_per_count,
                    Some(last_act[i]),
                )?)
            } else {
                if let Some(from) = catch_up {
                    // The ticks lost since the last that ran, each under the
                    // voltage the motor kept, on the reading just taken.
                    for j in from..k {
                        let r = mv.motor_angles_rad(&kin, j as f64 * ts);
                        let (rc, rf) = reference_counts(r[i], rad_per_count);
                        ctls.step(i, rc, rf, counts, rad_per_count, Some(last_act[i]))?;
                    }
                }
                last_counts[i] = counts;
                Some(ctls.step(i, ref_counts, ref_frac, counts, rad_per_count, None)?)
            };
            // A lost tick leaves the controller (its signals and faults)
            // as its last step left it.
            if let Some(o) = out {
                last_out[i] = o;
            }
            let act = out.map_or(last_act[i], |o| o.act);
            last_act[i] = act;
            let sig = last_out[i];
            let fault = sig.fault;
            if fault.active && fault.last == Some(FaultKind::NonFiniteState) {
                return Err(Error::Simulation {
                    t_s: t,
                    reason: format!("controller of motor {} diverged", WHEEL_NAMES[i]),
                });
            }
            applied[i] = act.applied_v;
            let stuck = modes[i] == WheelMode::Stuck;
            if record == Record::Metrics {
                let m = &mut series.motors[i];
                m.reference_rad.push(refs[i]);
                m.measured_rad.push(enc.counts_to_rad(counts));
                m.applied_v.push(act.applied_v);
                m.disturbance_estimate_v.push(sig.disturbance_estimate_v);
                m.stuck.push(if stuck { 1.0 } else { 0.0 });
                m.fault.push(f64::from(fault_code(fault)));
                continue;
            }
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
                stuck,
                fault: fault_code(fault),
            });
        }
        if ran {
            robot.command_after(applied, faults.compute_latency_s);
        } else if mode == OverrunMode::Lost && lost_from.is_none() {
            lost_from = Some(k);
        }
        if record == Record::Metrics {
            let (c, pose, reference) = (&mut series.chassis, robot.pose(), ref_pose.at(t));
            c.x_m.push(pose[0]);
            c.y_m.push(pose[1]);
            c.yaw_rad.push(pose[2]);
            c.ref_x_m.push(reference[0]);
            c.ref_y_m.push(reference[1]);
            c.ref_yaw_rad.push(reference[2]);
        } else {
            series
                .chassis
                .push(robot.pose(), robot.body_velocity(), ref_pose.at(t));
        }
        series.time_s.push(t);
        on_sample(&series);
    }
    if record == Record::Metrics {
        // The signals not recorded: NaN, one per sample.
        let n = series.len();
        for m in &mut series.motors {
            for f in m.fields_mut() {
                f.resize(n, f64::NAN);
            }
        }
        for f in series.chassis.fields_mut() {
            f.resize(n, f64::NAN);
        }
    }
    ctls.finish()?;
    let metrics = metrics::compute(s, Run::Scheme(scheme), &series)?;
    Ok(RunResult {
        stick_slip_events: robot.event_count(),
        encoder_edges_lost: edges.dropped,
        encoder_edges_added: edges.added,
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
