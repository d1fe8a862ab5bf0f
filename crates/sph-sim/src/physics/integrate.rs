//! The integrators ([`Integrator`]) and what they share: the events of a
//! state in the current modes, and the hand-over to mode resolution at an
//! event. This file holds the reference, classical RK4 with equal steps
//! and event location by bisection; `exponential.rs` holds the default.

// Small dense matrices are clearest with index loops.
#![allow(clippy::needless_range_loop)]

use super::state::{State, WheelMode};
use super::robot::Robot;
use super::EVENT_RESOLUTION_S;
use crate::error::{Error, Result};

/// How [`Robot`] integrates its motion between voltage switches and
/// stick/slip events.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Integrator {
    /// The default: between events each motion with the yaw rate held at
    /// zero is linear with constant input, and is carried exactly by the
    /// matrix exponential of its constrained dynamics (cached per set of
    /// stuck wheels and step); when the chassis turns, the yaw-dependent
    /// terms (gravity turning in the body frame, the Coriolis force, the
    /// world-frame rotation) are added by a Lawson (integrating-factor)
    /// RK4 on steps short enough that the yaw moves at most
    /// `1e-3` rad per step. Events are located by a bracketing secant
    /// search to 1 ps.
    #[default]
    Exponential,
    /// The reference: classical RK4 with equal steps of at most `h_max_s`
    /// (s, > 0) in every segment between switch instants, events located
    /// by bisection to 1 ps. Slow; for convergence checks.
    Rk4 {
        /// Longest step, s.
        h_max_s: f64,
    },
}

impl Robot {
    pub(super) fn rk4(&self, x: &State, h: f64) -> State {
        let m = &self.modes;
        let k1 = self.deriv(x, m);
        let k2 = self.deriv(&x.add_scaled(&k1, 0.5 * h), m);
        let k3 = self.deriv(&x.add_scaled(&k2, 0.5 * h), m);
        let k4 = self.deriv(&x.add_scaled(&k3, h), m);
        let mut out = *x;
        for i in 0..3 {
            out.pose[i] +=
                h / 6.0 * (k1.pose[i] + 2.0 * k2.pose[i] + 2.0 * k3.pose[i] + k4.pose[i]);
            out.vel[i] += h / 6.0 * (k1.vel[i] + 2.0 * k2.vel[i] + 2.0 * k3.vel[i] + k4.vel[i]);
        }
        for i in 0..4 {
            out.theta[i] +=
                h / 6.0 * (k1.theta[i] + 2.0 * k2.theta[i] + 2.0 * k3.theta[i] + k4.theta[i]);
        }
        out
    }

    /// Which wheels have an event at `x` (in the current modes).
    pub(super) fn events_at(&self, x: &State) -> [bool; 4] {
        let w = self.wheel_speeds(&x.vel);
        let stuck = self
            .modes
            .iter()
            .filter(|m| **m == WheelMode::Stuck)
            .count();
        let f = if stuck > 0 && stuck < 3 {
            self.accel(x, &self.modes).1
        } else {
            [0.0; 4]
        };
        let mut e = [false; 4];
        for i in 0..4 {
            e[i] = match self.modes[i] {
                // NaN counts as an event (every comparison with NaN is false).
                WheelMode::Stuck => stuck < 3 && !f[i].abs().le(&self.stiction_bound(i)),
                m => m.sign() * w[i] < 0.0,
            };
        }
        e
    }

    /// The smallest margin to an event at `x` in the current modes: a
    /// slipping wheel's speed in its direction (rad/s), a stuck wheel's
    /// unused share of its stiction; negative (or NaN, returned as −1)
    /// exactly where [`events_at`](Robot::events_at) flags a wheel.
    pub(super) fn event_margin(&self, x: &State) -> f64 {
        let w = self.wheel_speeds(&x.vel);
        if self.modes.iter().all(|m| *m != WheelMode::Stuck) {
            // Every wheel slipping (the common case): their speeds only.
            let mut g = f64::INFINITY;
            for (m, wi) in self.modes.iter().zip(w) {
                let gi = m.sign() * wi;
                if gi.is_nan() {
                    return -1.0;
                }
                g = g.min(gi);
            }
            return g;
        }
        let stuck = self
            .modes
            .iter()
            .filter(|m| **m == WheelMode::Stuck)
            .count();
        let f = if stuck > 0 && stuck < 3 {
            self.accel(x, &self.modes).1
        } else {
            [0.0; 4]
        };
        let mut g = f64::INFINITY;
        for i in 0..4 {
            let gi = match self.modes[i] {
                WheelMode::Stuck if stuck < 3 => {
                    let b = self.stiction_bound(i);
                    (b - f[i].abs()) / b
                }
                WheelMode::Stuck => f64::INFINITY,
                m => m.sign() * w[i],
            };
            if gi.is_nan() {
                return -1.0;
            }
            g = g.min(gi);
        }
        g
    }

    pub(super) fn all_stuck(&self) -> bool {
        self.modes.iter().all(|m| *m == WheelMode::Stuck)
    }

    /// Integrates from now to `t_b` in the current inputs, by the robot's
    /// integrator.
    pub(super) fn integrate_until(&mut self, t_b: f64, budget: &mut u64) -> Result<()> {
        match self.integrator {
            Integrator::Exponential => self.exponential_until(t_b, budget),
            Integrator::Rk4 { h_max_s } => self.rk4_until(t_b, h_max_s, budget),
        }
    }

    /// Takes the state `xe` at time `t_e`, where the wheels `flagged` have
    /// an event: slipping wheels that reached zero are candidates to stick;
    /// a stuck wheel past its limit is released by `resolve`.
    pub(super) fn take_event(
        &mut self,
        xe: State,
        t_e: f64,
        flagged: [bool; 4],
        budget: &mut u64,
    ) -> Result<()> {
        self.x = xe;
        self.t_s = t_e;
        self.refresh_gravity();
        let mut at_rest = [false; 4];
        for i in 0..4 {
            at_rest[i] = flagged[i] && self.modes[i] != WheelMode::Stuck;
            self.breaking[i] = flagged[i] && self.modes[i] == WheelMode::Stuck;
        }
        self.resolve(at_rest);
        self.breaking = [false; 4];
        self.events += 1;
        *budget = budget.saturating_sub(1);
        if *budget == 0 {
            return Err(Error::Simulation {
                t_s: self.t_s,
                reason: "too many stick/slip events (chatter)".to_string(),
            });
        }
        Ok(())
    }

    /// An error unless the state is finite.
    pub(super) fn check_finite(&self) -> Result<()> {
        if self.x.is_finite() {
            Ok(())
        } else {
            Err(Error::Simulation {
                t_s: self.t_s,
                reason: "non-finite state".to_string(),
            })
        }
    }

    fn rk4_until(&mut self, t_b: f64, h_max_s: f64, budget: &mut u64) -> Result<()> {
        let t0 = self.t_s;
        let len = t_b - t0;
        if len <= 0.0 {
            self.t_s = self.t_s.max(t_b);
            return Ok(());
        }
        let n = ((len / h_max_s).ceil() as u64).max(1);
        let mut j = 1;
        while j <= n {
            if self.all_stuck() {
                // Nothing moves, and the net force is constant until the next
                // voltage switch: rest stays admissible.
                self.t_s = t_b;
                return Ok(());
            }
            let t_j = if j == n {
                t_b
            } else {
                t0 + len * (j as f64) / (n as f64)
            };
            let h = t_j - self.t_s;
            if h <= 0.0 {
                j += 1;
                continue;
            }
            let x1 = self.rk4(&self.x, h);
            let e1 = self.events_at(&x1);
            if !e1.iter().any(|&e| e) {
                self.x = x1;
                self.t_s = t_j;
                self.refresh_gravity();
                j += 1;
            } else {
                let (mut lo, mut hi) = (0.0, h);
                while hi - lo > EVENT_RESOLUTION_S {
                    let mid = 0.5 * (lo + hi);
                    if self.events_at(&self.rk4(&self.x, mid)).iter().any(|&e| e) {
                        hi = mid;
                    } else {
                        lo = mid;
                    }
                }
                let xe = self.rk4(&self.x, hi);
                let flagged = self.events_at(&xe);
                let t_e = if hi >= h { t_j } else { self.t_s + hi };
                self.take_event(xe, t_e, flagged, budget)?;
            }
            self.check_finite()?;
        }
        self.t_s = t_b;
        Ok(())
    }
}
