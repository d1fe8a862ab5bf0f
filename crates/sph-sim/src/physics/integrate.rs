//! The integrators ([`Integrator`]) and what they share: the events of a
//! state in the current modes, and the hand-over to mode resolution at an
//! event. This file holds the reference, classical RK4 with equal steps
//! and event location by bisection; `exponential.rs` holds the default.

// Small dense matrices are clearest with index loops.
#![allow(clippy::needless_range_loop)]

use super::backlash;
use super::dynamics::Plant;
use super::state::{State, WheelMode};
use crate::error::{Error, Result};

/// Time resolution of event location, s.
pub(super) const EVENT_RESOLUTION_S: f64 = 1e-12;

/// How [`Robot`](super::Robot) integrates its motion between voltage switches and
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

pub(super) fn rk4(p: &Plant, x: &State, h: f64) -> State {
    let m = &p.modes;
    let k1 = p.deriv(x, m);
    let k2 = p.deriv(&x.add_scaled(&k1, 0.5 * h), m);
    let k3 = p.deriv(&x.add_scaled(&k2, 0.5 * h), m);
    let k4 = p.deriv(&x.add_scaled(&k3, h), m);
    let mut out = *x;
    for i in 0..3 {
        out.pose[i] += h / 6.0 * (k1.pose[i] + 2.0 * k2.pose[i] + 2.0 * k3.pose[i] + k4.pose[i]);
        out.vel[i] += h / 6.0 * (k1.vel[i] + 2.0 * k2.vel[i] + 2.0 * k3.vel[i] + k4.vel[i]);
    }
    for i in 0..4 {
        out.theta[i] +=
            h / 6.0 * (k1.theta[i] + 2.0 * k2.theta[i] + 2.0 * k3.theta[i] + k4.theta[i]);
    }
    if p.has_backlash() {
        for i in 0..4 {
            out.rotor[i] +=
                h / 6.0 * (k1.rotor[i] + 2.0 * k2.rotor[i] + 2.0 * k3.rotor[i] + k4.rotor[i]);
            out.gap[i] += h / 6.0 * (k1.gap[i] + 2.0 * k2.gap[i] + 2.0 * k3.gap[i] + k4.gap[i]);
        }
    }
    out
}

/// Which wheels have an event at `x` (in the current modes).
pub(super) fn events_at(p: &Plant, x: &State) -> [bool; 4] {
    let w = p.wheel_speeds(&x.vel);
    let stuck = p.modes.iter().filter(|m| **m == WheelMode::Stuck).count();
    let f = if stuck > 0 && stuck < 3 {
        p.accel(x, &p.modes).1
    } else {
        [0.0; 4]
    };
    let mut e = [false; 4];
    for i in 0..4 {
        e[i] = match p.modes[i] {
            // NaN counts as an event (every comparison with NaN is false).
            WheelMode::Stuck => stuck < 3 && !f[i].abs().le(&p.stiction_bound(i)),
            m => m.sign() * w[i] < 0.0,
        };
    }
    e
}

/// True if `x` has an event: a wheel's ([`events_at`]) or a motor's
/// contact with its wheel (`backlash::contact_margin`).
pub(super) fn any_event(p: &Plant, x: &State) -> bool {
    events_at(p, x).iter().any(|&e| e) || !backlash::contact_margin(p, x).ge(&0.0)
}

/// The smallest margin to an event at `x` in the current modes: the
/// wheels' ([`friction_margin`]) and the contacts'
/// (`backlash::contact_margin`); negative exactly where [`any_event`] is
/// true.
pub(super) fn event_margin(p: &Plant, x: &State) -> f64 {
    let g = friction_margin(p, x);
    if p.has_backlash() {
        let c = backlash::contact_margin(p, x);
        if c.is_nan() {
            return -1.0;
        }
        g.min(c)
    } else {
        g
    }
}

/// The smallest margin to a wheel's event at `x` in the current modes: a
/// slipping wheel's speed in its direction (rad/s), a stuck wheel's
/// unused share of its stiction; negative (or NaN, returned as −1)
/// exactly where [`events_at`](events_at) flags a wheel.
fn friction_margin(p: &Plant, x: &State) -> f64 {
    let w = p.wheel_speeds(&x.vel);
    if p.modes.iter().all(|m| *m != WheelMode::Stuck) {
        // Every wheel slipping (the common case): their speeds only.
        let mut g = f64::INFINITY;
        for (m, wi) in p.modes.iter().zip(w) {
            let gi = m.sign() * wi;
            if gi.is_nan() {
                return -1.0;
            }
            g = g.min(gi);
        }
        return g;
    }
    let stuck = p.modes.iter().filter(|m| **m == WheelMode::Stuck).count();
    let f = if stuck > 0 && stuck < 3 {
        p.accel(x, &p.modes).1
    } else {
        [0.0; 4]
    };
    let mut g = f64::INFINITY;
    for i in 0..4 {
        let gi = match p.modes[i] {
            WheelMode::Stuck if stuck < 3 => {
                let b = p.stiction_bound(i);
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

pub(super) fn all_stuck(p: &Plant) -> bool {
    p.modes.iter().all(|m| *m == WheelMode::Stuck)
}

/// Takes the state `xe` at time `t_e`, where the wheels `flagged` have
/// an event: slipping wheels that reached zero are candidates to stick;
/// a stuck wheel past its limit is released; contacts are made or lost
/// (backlash), all chosen together by `backlash::resolve`.
pub(super) fn take_event(
    p: &mut Plant,
    xe: State,
    t_e: f64,
    flagged: [bool; 4],
    budget: &mut u64,
) -> Result<()> {
    p.x = xe;
    p.t_s = t_e;
    p.refresh_gravity();
    let mut at_rest = [false; 4];
    for i in 0..4 {
        at_rest[i] = flagged[i] && p.modes[i] != WheelMode::Stuck;
        p.breaking[i] = flagged[i] && p.modes[i] == WheelMode::Stuck;
    }
    let pulling = backlash::pulling(p);
    backlash::resolve(p, at_rest, pulling);
    p.breaking = [false; 4];
    p.events += 1;
    *budget = budget.saturating_sub(1);
    if *budget == 0 {
        return Err(Error::Simulation {
            t_s: p.t_s,
            reason: "too many stick/slip events (chatter)".to_string(),
        });
    }
    Ok(())
}

/// An error unless the state is finite.
pub(super) fn check_finite(p: &Plant) -> Result<()> {
    if p.x.is_finite() {
        Ok(())
    } else {
        Err(Error::Simulation {
            t_s: p.t_s,
            reason: "non-finite state".to_string(),
        })
    }
}

pub(super) fn rk4_until(p: &mut Plant, t_b: f64, h_max_s: f64, budget: &mut u64) -> Result<()> {
    let t0 = p.t_s;
    let len = t_b - t0;
    if len <= 0.0 {
        p.t_s = p.t_s.max(t_b);
        return Ok(());
    }
    let n = ((len / h_max_s).ceil() as u64).max(1);
    let mut j = 1;
    while j <= n {
        if all_stuck(p) && !backlash::rotors_active(p) {
            // Nothing moves, and the net force is constant until the next
            // voltage switch: rest stays admissible.
            p.t_s = t_b;
            return Ok(());
        }
        let t_j = if j == n {
            t_b
        } else {
            t0 + len * (j as f64) / (n as f64)
        };
        let h = t_j - p.t_s;
        if h <= 0.0 {
            j += 1;
            continue;
        }
        let x1 = rk4(p, &p.x, h);
        if !any_event(p, &x1) {
            p.x = x1;
            p.t_s = t_j;
            p.refresh_gravity();
            j += 1;
        } else {
            let (mut lo, mut hi) = (0.0, h);
            while hi - lo > EVENT_RESOLUTION_S {
                let mid = 0.5 * (lo + hi);
                if any_event(p, &rk4(p, &p.x, mid)) {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            let xe = rk4(p, &p.x, hi);
            let flagged = events_at(p, &xe);
            let t_e = if hi >= h { t_j } else { p.t_s + hi };
            take_event(p, xe, t_e, flagged, budget)?;
        }
        check_finite(p)?;
    }
    p.t_s = t_b;
    Ok(())
}
