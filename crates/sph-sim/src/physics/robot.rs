//! The simulated robot: its state, the delayed voltage commands, and
//! [`Robot::advance_to`], which integrates between them.

// Small dense matrices are clearest with index loops.
#![allow(clippy::needless_range_loop)]

use super::dynamics::{Dynamics, Gravity};
use super::exponential::PhiCache;
use super::state::{State, WheelMode};
use super::integrate::Integrator;
use super::model::RobotModel;
use super::MAX_EVENTS_PER_CALL;
use crate::error::{Error, Result};

/// The simulated robot. Drive it with [`command`](Robot::command) once per
/// controller sample and [`advance_to`](Robot::advance_to) in between.
#[derive(Debug, Clone)]
pub struct Robot {
    pub(super) model: RobotModel,
    pub(super) dynamics: Dynamics,
    /// Gravity and the yaw's sine and cosine at the current yaw.
    pub(super) gravity: Gravity,
    /// Step matrices of the exponential integrator.
    pub(super) cache: Box<PhiCache>,
    pub(super) integrator: Integrator,
    pub(super) x: State,
    pub(super) modes: [WheelMode; 4],
    pub(super) t_s: f64,
    pub(super) volts: [f64; 4],
    /// Per motor, the commands on their way: (switch instant s, volts V).
    pub(super) pending: [Pending; 4],
    /// The earliest switch instant in `pending` (∞ if none), s.
    pub(super) next_switch_s: f64,
    pub(super) events: u64,
    pub(super) fallbacks: u64,
    /// Wheels blocked by an obstacle: stuck, held whatever the torque.
    pub(super) blocked: [bool; 4],
    /// Stuck wheels found past their limit at the event being resolved
    /// (`take_event`): while it is resolved they keep only
    /// `1 − BREAK_MARGIN` of their stiction.
    pub(super) breaking: [bool; 4],
}

impl Robot {
    /// At rest at the origin, all voltages zero, integrated by
    /// `integrator` (an `Rk4` step must be finite and > 0).
    pub fn new(model: RobotModel, integrator: Integrator) -> Result<Self> {
        if let Integrator::Rk4 { h_max_s } = integrator {
            if !(h_max_s.is_finite() && h_max_s > 0.0) {
                return Err(Error::key("sim.substeps", "gives a non-positive step"));
            }
        }
        let dynamics =
            Dynamics::new(&model).ok_or_else(|| Error::key("robot", "singular mass matrix"))?;
        let gravity = Gravity::at(&model, dynamics.slope_n, 0.0);
        let mut robot = Robot {
            model,
            dynamics,
            gravity,
            cache: Box::new(PhiCache::new()),
            integrator,
            x: State::default(),
            modes: [WheelMode::Stuck; 4],
            t_s: 0.0,
            volts: [0.0; 4],
            pending: std::array::from_fn(|_| Pending::new()),
            next_switch_s: f64::INFINITY,
            events: 0,
            fallbacks: 0,
            blocked: [false; 4],
            breaking: [false; 4],
        };
        robot.resolve([true; 4]);
        Ok(robot)
    }

    /// The integrator.
    pub fn integrator(&self) -> Integrator {
        self.integrator
    }

    /// The parameters.
    pub fn model(&self) -> &RobotModel {
        &self.model
    }

    /// Simulated time, s.
    pub fn time_s(&self) -> f64 {
        self.t_s
    }

    /// World (plane) pose: x (m), y (m), yaw (rad).
    pub fn pose(&self) -> [f64; 3] {
        self.x.pose
    }

    /// Body-frame velocity: forward (m/s), left (m/s), yaw rate (rad/s).
    pub fn body_velocity(&self) -> [f64; 3] {
        self.x.vel
    }

    /// True motor-shaft angles, rad.
    pub fn motor_angles_rad(&self) -> [f64; 4] {
        self.x.theta
    }

    /// True motor-shaft speeds, rad/s.
    pub fn motor_speeds_rad_s(&self) -> [f64; 4] {
        let mut w = self.wheel_speeds(&self.x.vel);
        for (wi, m) in w.iter_mut().zip(&self.modes) {
            if *m == WheelMode::Stuck {
                *wi = 0.0;
            }
        }
        w
    }

    /// Voltages at the motor terminals now (delayed, saturated), V.
    pub fn terminal_voltages_v(&self) -> [f64; 4] {
        self.volts
    }

    /// What each wheel's friction is doing.
    pub fn wheel_modes(&self) -> [WheelMode; 4] {
        self.modes
    }

    /// Stick/slip events so far.
    pub fn event_count(&self) -> u64 {
        self.events
    }

    /// Mode resolutions that found no fully consistent assignment (the least
    /// inconsistent was used); 0 in every case tried.
    pub fn fallback_count(&self) -> u64 {
        self.fallbacks
    }

    /// Commands `volts_v` (V, FL, FR, BL, BR) now: each reaches its motor
    /// after that motor's delay, saturated.
    pub fn command(&mut self, volts_v: [f64; 4]) {
        self.command_after(volts_v, 0.0);
    }

    /// Commands `volts_v` (V, FL, FR, BL, BR) computed now, reaching the
    /// amplifiers `latency_s` later (a compute latency, s; not finite or
    /// negative: 0): each reaches its motor after that and the motor's
    /// delay, saturated; the previous voltage holds until then. Commands
    /// must reach each motor in the order given: keep `latency_s` the same
    /// from one command to the next.
    pub fn command_after(&mut self, volts_v: [f64; 4], latency_s: f64) {
        let latency_s = if latency_s.is_finite() && latency_s > 0.0 {
            latency_s
        } else {
            0.0
        };
        for (i, v) in volts_v.iter().enumerate() {
            let v = if v.is_finite() { *v } else { 0.0 };
            let sat = self.model.motors[i].saturation_v;
            let t = self.t_s + latency_s + self.model.motors[i].delay_s;
            self.pending[i].push((t, v.clamp(-sat, sat)));
            self.next_switch_s = self.next_switch_s.min(t);
        }
        self.apply_due();
    }

    /// Blocks wheel `wheel` (0–3: FL, FR, BL, BR) by an obstacle now
    /// (`true`): it stops at once (an inelastic impact: the chassis keeps
    /// only the motion that does not turn it) and stays stuck whatever the
    /// torque; or frees it (`false`): its own stiction holds it again, and
    /// it breaks away when that is exceeded. An index above 3 is ignored.
    pub fn set_blocked(&mut self, wheel: usize, blocked: bool) {
        if wheel >= 4 || self.blocked[wheel] == blocked {
            return;
        }
        self.blocked[wheel] = blocked;
        let mut at_rest = [false; 4];
        at_rest[wheel] = blocked;
        self.resolve(at_rest);
    }

    /// The blocked wheels (see [`set_blocked`](Robot::set_blocked)).
    pub fn blocked(&self) -> [bool; 4] {
        self.blocked
    }

    /// Integrates to `t_end_s` (≥ the current time).
    pub fn advance_to(&mut self, t_end_s: f64) -> Result<()> {
        if !(t_end_s.is_finite() && t_end_s >= self.t_s) {
            return Err(Error::Simulation {
                t_s: self.t_s,
                reason: format!("cannot advance to {t_end_s} s"),
            });
        }
        let mut budget = MAX_EVENTS_PER_CALL;
        loop {
            self.apply_due();
            if self.t_s >= t_end_s {
                return Ok(());
            }
            let next = self.next_switch_s.min(t_end_s);
            self.integrate_until(next, &mut budget)?;
        }
    }

    fn apply_due(&mut self) {
        if self.next_switch_s > self.t_s {
            return;
        }
        let mut changed = false;
        let mut next = f64::INFINITY;
        for (q, volts) in self.pending.iter_mut().zip(&mut self.volts) {
            while let Some((t, v)) = q.front() {
                if t > self.t_s {
                    next = next.min(t);
                    break;
                }
                q.pop();
                changed |= *volts != v;
                *volts = v;
            }
        }
        self.next_switch_s = next;
        if changed {
            self.resolve([false; 4]);
        }
    }
}

/// A queue of delayed commands: a ring buffer whose length is a power of
/// two, doubled when full (so it reaches its size within the first delay,
/// and stays there).
#[derive(Debug, Clone)]
pub(super) struct Pending {
    buf: Vec<(f64, f64)>,
    head: usize,
    len: usize,
}

impl Pending {
    fn new() -> Self {
        Pending {
            buf: vec![(0.0, 0.0); 16],
            head: 0,
            len: 0,
        }
    }

    fn front(&self) -> Option<(f64, f64)> {
        (self.len > 0).then(|| self.buf[self.head])
    }

    /// Drops the front (if any).
    fn pop(&mut self) {
        if self.len > 0 {
            self.head = (self.head + 1) & (self.buf.len() - 1);
            self.len -= 1;
        }
    }

    fn push(&mut self, x: (f64, f64)) {
        let cap = self.buf.len();
        if self.len == cap {
            let mut buf = Vec::with_capacity(2 * cap);
            buf.extend_from_slice(&self.buf[self.head..]);
            buf.extend_from_slice(&self.buf[..self.head]);
            buf.resize(2 * cap, (0.0, 0.0));
            self.buf = buf;
            self.head = 0;
        }
        let m = self.buf.len() - 1;
        self.buf[(self.head + self.len) & m] = x;
        self.len += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::Pending;

    #[test]
    fn pending_commands_come_out_in_order_across_growth() {
        let mut q = Pending::new();
        let mut want = std::collections::VecDeque::new();
        let mut k = 0.0;
        // Interleaved pushes and pops, the queue growing past 16 and 32.
        for round in 0..200 {
            for _ in 0..(round % 7) {
                q.push((k, -k));
                want.push_back((k, -k));
                k += 1.0;
            }
            for _ in 0..(round % 5) {
                assert_eq!(q.front(), want.front().copied());
                q.pop();
                want.pop_front();
            }
        }
        while let Some(x) = want.pop_front() {
            assert_eq!(q.front(), Some(x));
            q.pop();
        }
        assert_eq!(q.front(), None);
        assert!(q.buf.len() >= 32 && q.buf.len().is_power_of_two());
    }
}
