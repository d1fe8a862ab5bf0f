//! The integrator: classical RK4 between switch instants, event location
//! by bisection, and the hand-over to mode resolution at each event.

// Small dense matrices are clearest with index loops.
#![allow(clippy::needless_range_loop)]

use super::dynamics::State;
use super::friction::WheelMode;
use super::robot::Robot;
use super::EVENT_RESOLUTION_S;
use crate::error::{Error, Result};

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

    pub(super) fn all_stuck(&self) -> bool {
        self.modes.iter().all(|m| *m == WheelMode::Stuck)
    }

    pub(super) fn integrate_until(&mut self, t_b: f64, budget: &mut u64) -> Result<()> {
        let t0 = self.t_s;
        let len = t_b - t0;
        if len <= 0.0 {
            self.t_s = self.t_s.max(t_b);
            return Ok(());
        }
        let n = ((len / self.h_max_s).ceil() as u64).max(1);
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
                self.x = xe;
                self.t_s = if hi >= h { t_j } else { self.t_s + hi };
                // Slipping wheels that reached zero are candidates to stick;
                // a stuck wheel past its limit is released by `resolve`.
                let mut at_rest = [false; 4];
                for i in 0..4 {
                    at_rest[i] = flagged[i] && self.modes[i] != WheelMode::Stuck;
                }
                self.resolve(at_rest);
                self.events += 1;
                *budget = budget.saturating_sub(1);
                if *budget == 0 {
                    return Err(Error::Simulation {
                        t_s: self.t_s,
                        reason: "too many stick/slip events (chatter)".to_string(),
                    });
                }
            }
            if !self.x.is_finite() {
                return Err(Error::Simulation {
                    t_s: self.t_s,
                    reason: "non-finite state".to_string(),
                });
            }
        }
        self.t_s = t_b;
        Ok(())
    }
}
