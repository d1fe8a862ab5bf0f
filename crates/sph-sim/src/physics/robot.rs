//! The simulated robot: its state, the delayed voltage commands, and
//! [`Robot::advance_to`], which integrates between them.

// Small dense matrices are clearest with index loops.
#![allow(clippy::needless_range_loop)]

use super::backlash;
use super::dynamics::Plant;
use super::exponential::{self, PhiCache};
use super::integrate::{self, Integrator};
use super::model::RobotModel;
use super::state::WheelMode;
use crate::error::{Error, Result};

/// Upper bound on events in one [`Robot::advance_to`] call.
const MAX_EVENTS_PER_CALL: u64 = 100_000;

/// The simulated robot. Drive it with [`command`](Robot::command) once per
/// controller sample and [`advance_to`](Robot::advance_to) in between.
#[derive(Debug, Clone)]
pub struct Robot {
    /// The plant: parameters, state, the voltages at the terminals now.
    plant: Plant,
    /// Step matrices of the exponential integrator.
    cache: Box<PhiCache>,
    integrator: Integrator,
    /// Per motor, the commands on their way: (switch instant s, volts V).
    pending: [Pending; 4],
    /// The earliest switch instant in `pending` (∞ if none), s.
    next_switch_s: f64,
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
        let mut plant =
            Plant::new(model).ok_or_else(|| Error::key("robot", "singular mass matrix"))?;
        backlash::resolve(&mut plant, [true; 4], [false; 4]);
        let keys = if plant.has_backlash() { 256 } else { 16 };
        Ok(Robot {
            plant,
            cache: Box::new(PhiCache::new(keys)),
            integrator,
            pending: std::array::from_fn(|_| Pending::new()),
            next_switch_s: f64::INFINITY,
        })
    }

    /// The integrator.
    pub fn integrator(&self) -> Integrator {
        self.integrator
    }

    /// The parameters.
    pub fn model(&self) -> &RobotModel {
        &self.plant.model
    }

    /// Simulated time, s.
    pub fn time_s(&self) -> f64 {
        self.plant.t_s
    }

    /// World (plane) pose: x (m), y (m), yaw (rad).
    pub fn pose(&self) -> [f64; 3] {
        self.plant.x.pose
    }

    /// Body-frame velocity: forward (m/s), left (m/s), yaw rate (rad/s).
    pub fn body_velocity(&self) -> [f64; 3] {
        self.plant.x.vel
    }

    /// True motor-shaft (rotor, encoder) angles, rad.
    pub fn motor_angles_rad(&self) -> [f64; 4] {
        self.plant.x.theta
    }

    /// True motor-shaft (rotor) speeds, rad/s.
    pub fn motor_speeds_rad_s(&self) -> [f64; 4] {
        let mut w = self.plant.wheel_speeds(&self.plant.x.vel);
        for (wi, m) in w.iter_mut().zip(&self.plant.modes) {
            if *m == WheelMode::Stuck {
                *wi = 0.0;
            }
        }
        for i in 0..4 {
            if !self.plant.engaged[i] {
                w[i] = self.plant.x.rotor[i];
            }
        }
        w
    }

    /// Each rotor's place in its backlash gap: rotor angle minus wheel
    /// angle, motor-shaft rad, in `[−b/2, b/2]` (0 without backlash).
    pub fn gap_rad(&self) -> [f64; 4] {
        self.plant.x.gap
    }

    /// The motors in contact with their wheels (all four without
    /// backlash): a motor out of contact turns its rotor only.
    pub fn engaged(&self) -> [bool; 4] {
        self.plant.engaged
    }

    /// Voltages at the motor terminals now (delayed, saturated), V.
    pub fn terminal_voltages_v(&self) -> [f64; 4] {
        self.plant.volts
    }

    /// What each wheel's friction is doing.
    pub fn wheel_modes(&self) -> [WheelMode; 4] {
        self.plant.modes
    }

    /// Stick/slip events so far.
    pub fn event_count(&self) -> u64 {
        self.plant.events
    }

    /// Mode resolutions that found no fully consistent assignment (the least
    /// inconsistent was used); 0 in every case tried.
    pub fn fallback_count(&self) -> u64 {
        self.plant.fallbacks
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
            let sat = self.plant.model.motors[i].saturation_v;
            let t = self.plant.t_s + latency_s + self.plant.model.motors[i].delay_s;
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
        if wheel >= 4 || self.plant.blocked[wheel] == blocked {
            return;
        }
        self.plant.blocked[wheel] = blocked;
        let mut at_rest = [false; 4];
        at_rest[wheel] = blocked;
        backlash::resolve(&mut self.plant, at_rest, [false; 4]);
    }

    /// The blocked wheels (see [`set_blocked`](Robot::set_blocked)).
    pub fn blocked(&self) -> [bool; 4] {
        self.plant.blocked
    }

    /// Integrates to `t_end_s` (≥ the current time).
    pub fn advance_to(&mut self, t_end_s: f64) -> Result<()> {
        if !(t_end_s.is_finite() && t_end_s >= self.plant.t_s) {
            return Err(Error::Simulation {
                t_s: self.plant.t_s,
                reason: format!("cannot advance to {t_end_s} s"),
            });
        }
        let mut budget = MAX_EVENTS_PER_CALL;
        loop {
            self.apply_due();
            if self.plant.t_s >= t_end_s {
                return Ok(());
            }
            let next = self.next_switch_s.min(t_end_s);
            match self.integrator {
                Integrator::Exponential => {
                    exponential::until(&mut self.plant, &mut self.cache, next, &mut budget)?
                }
                Integrator::Rk4 { h_max_s } => {
                    integrate::rk4_until(&mut self.plant, next, h_max_s, &mut budget)?
                }
            }
        }
    }

    fn apply_due(&mut self) {
        if self.next_switch_s > self.plant.t_s {
            return;
        }
        let mut changed = false;
        let mut next = f64::INFINITY;
        for (q, volts) in self.pending.iter_mut().zip(&mut self.plant.volts) {
            while let Some((t, v)) = q.front() {
                if t > self.plant.t_s {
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
            backlash::resolve(&mut self.plant, [false; 4], [false; 4]);
        }
    }
}

/// A queue of delayed commands: a ring buffer whose length is a power of
/// two, doubled when full (so it reaches its size within the first delay,
/// and stays there).
#[derive(Debug, Clone)]
struct Pending {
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
