//! The Smith predictor's two models, `Ĝ0(s)·u` (delay-free) and
//! `Ĝ0(s)·e^(−L0 s)·u` (delayed), in a bounded form.
//!
//! Absolute model outputs ramp without bound under a constant disturbance
//! (docs/model-inputs.md), so they are never stored. What the schemes need is bounded:
//! - `δ = ŷ − ŷ_L = Ĝ0(1 − e^(−L0 s))·u`, the prediction correction;
//! - `Δŷ_L[k] = ŷ_L[k] − ŷ_L[k−1]`, the delayed model's last increment,
//!   from which the model error's increment `Δm = Δy − Δŷ_L` follows;
//! - the two model velocities.
//!
//! The position increment of `A/(s(s+B))` depends only on the velocity state
//! and the input (Φ₁₁ = 1), so `δ` and `Δŷ_L` are exact, not approximations.

use crate::delay::DelayLine;
use crate::error::{Error, Reason, Result};
use crate::plant::Plant;
use crate::real::Real;
use crate::zoh::DiscreteModel;

/// Run-time coefficients of [`DiscreteModel`] in `T`.
#[derive(Debug, Clone, Copy)]
struct Coeffs<T> {
    phi12: T,
    phi22: T,
    g_th: T,
    g_om: T,
    whole: usize,
    ga_th: T,
    ga_om: T,
    gb_th: T,
    gb_om: T,
}

/// The predictor's state: delay-free and delayed model of the same plant,
/// with a delay line of capacity `N` samples (`⌈L0/Ts⌉ ≤ N`).
#[derive(Debug, Clone, Copy)]
pub struct Predictor<T, const N: usize> {
    model: DiscreteModel,
    c: Coeffs<T>,
    line: DelayLine<T, N>,
    omega_free: T,
    omega_delayed: T,
    delta: T,
    last_delayed_increment: T,
}

impl<T: Real, const N: usize> Predictor<T, N> {
    /// Discretises `model` (its delay included) at `ts_s`. A delay that
    /// needs more than `N` past samples is refused.
    pub fn new(model: Plant, ts_s: f64) -> Result<Self> {
        let m = DiscreteModel::new(model, ts_s)?;
        if m.split.samples() > N {
            return Err(Error::new(
                "delay_s",
                Reason::ExceedsCapacity,
                model.delay_s,
            ));
        }
        let t = T::of;
        let c = Coeffs {
            phi12: t(m.full.phi12),
            phi22: t(m.full.phi22),
            g_th: t(m.full.gamma_theta),
            g_om: t(m.full.gamma_omega),
            whole: m.split.whole,
            ga_th: t(m.gamma_a.0),
            ga_om: t(m.gamma_a.1),
            gb_th: t(m.gamma_b.0),
            gb_om: t(m.gamma_b.1),
        };
        Ok(Predictor {
            model: m,
            c,
            line: DelayLine::new(),
            omega_free: T::ZERO,
            omega_delayed: T::ZERO,
            delta: T::ZERO,
            last_delayed_increment: T::ZERO,
        })
    }

    /// The discretised model (design values, `f64`).
    pub fn model(&self) -> &DiscreteModel {
        &self.model
    }

    /// The delay the model implements, s.
    pub fn model_delay_s(&self) -> f64 {
        self.model.delay_s()
    }

    /// `δ = ŷ − ŷ_L` at the current sample, rad.
    #[inline]
    pub fn delta_rad(&self) -> T {
        self.delta
    }

    /// `ŷ_L[k] − ŷ_L[k−1]`: the delayed model's increment over the last sample, rad.
    #[inline]
    pub fn delayed_increment_rad(&self) -> T {
        self.last_delayed_increment
    }

    /// Delay-free model velocity, rad/s.
    pub fn free_velocity_rad_s(&self) -> T {
        self.omega_free
    }

    /// Delayed model velocity, rad/s.
    pub fn delayed_velocity_rad_s(&self) -> T {
        self.omega_delayed
    }

    /// Advances both models by one sample with the linear-equivalent input
    /// `u_v` (V) that really reached the plant during this sample.
    #[inline]
    pub fn advance(&mut self, u_v: T) {
        let c = &self.c;
        // Delay-free model.
        let d_free = c.phi12 * self.omega_free + c.g_th * u_v;
        self.omega_free = c.phi22 * self.omega_free + c.g_om * u_v;
        // Delayed model: u[k−whole] and u[k−whole−1] (index 0 is u_v itself).
        let ua = if c.whole == 0 {
            u_v
        } else {
            self.line.get(c.whole)
        };
        let ub = self.line.get(c.whole + 1);
        let d_del = c.phi12 * self.omega_delayed + c.ga_th * ua + c.gb_th * ub;
        self.omega_delayed = c.phi22 * self.omega_delayed + c.ga_om * ua + c.gb_om * ub;
        self.delta += d_free - d_del;
        self.last_delayed_increment = d_del;
        self.line.push(u_v);
    }

    /// Zero state (models at rest, empty delay line).
    pub fn reset(&mut self) {
        self.line = DelayLine::new();
        self.omega_free = T::ZERO;
        self.omega_delayed = T::ZERO;
        self.delta = T::ZERO;
        self.last_delayed_increment = T::ZERO;
    }

    /// Steady state under a constant input `u_v` (V) held for ever:
    /// velocities `(A/B)·u`, `δ = (A/B)·L·u` — for bumpless start-up on a
    /// known load. Requires `B > 0` (otherwise only the zero state exists).
    pub fn settle_at(&mut self, u_v: f64) {
        let p = self.model.plant;
        self.reset();
        if p.b > 0.0 && u_v.is_finite() {
            let w = p.a / p.b * u_v;
            self.omega_free = T::of(w);
            self.omega_delayed = T::of(w);
            self.delta = T::of(w * self.model.delay_s());
            self.last_delayed_increment = T::of(w * self.model.ts_s);
            self.line.fill(T::of(u_v));
        }
    }

    /// True if every state is finite.
    pub fn is_finite(&self) -> bool {
        self.probe() == T::ZERO
    }

    /// `0` if every state is finite, NaN otherwise (see [`Real::probe`]).
    /// Of the delay line, the inputs the delayed model still reads count
    /// (`u[k−whole]`, `u[k−whole−1]` and the newer ones), so the check does
    /// not grow with the line's capacity.
    #[inline]
    pub fn probe(&self) -> T {
        self.line.probe_newest(self.c.whole + 1)
            + (self.omega_free + self.omega_delayed + self.delta + self.last_delayed_increment)
                .probe()
    }
}
