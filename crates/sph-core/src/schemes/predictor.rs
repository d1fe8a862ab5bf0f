//! The Smith predictor's two models, `Ĝ0(s)·u` (delay-free) and
//! `Ĝ0(s)·e^(−L0 s)·u` (delayed), in a bounded form.
//!
//! Absolute model outputs ramp without bound under a constant disturbance
//! (docs/model-inputs.md), so they are never stored. What the schemes need
//! is bounded:
//! - `δ = ŷ − ŷ_L = Ĝ0(1 − e^(−L0 s))·u`, the prediction correction;
//! - `Δŷ_L[k] = ŷ_L[k] − ŷ_L[k−1]`, the delayed model's last increment,
//!   from which the model error's increment `Δm = Δy − Δŷ_L` follows;
//! - the two model velocities.
//!
//! The position increment of `A/(s(s+B))` depends only on the velocity state
//! and the input (Φ₁₁ = 1), so `δ` and `Δŷ_L` are exact, not approximations.

use crate::error::{rt, Error, Reason, Result};
use crate::filters::delay::DelayLine;
use crate::filters::zoh::DiscreteModel;
use crate::plant::Plant;
use crate::real::Real;

/// Run-time coefficients of the two models ([`DiscreteModel`] in `T`):
/// `Φ`, `Γ` of a full sample, and the weights of the two delayed inputs
/// `u[k−whole]`, `u[k−whole−1]`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct ModelCoeffs<T> {
    /// `Φ₁₂ = ∂θ/∂ω0`, s.
    pub phi12: T,
    /// `Φ₂₂ = e^(−B·Ts)` (`0 ≤ Φ₂₂ ≤ 1`).
    pub phi22: T,
    /// `Γθ` of a full sample, rad/V.
    pub g_th: T,
    /// `Γω` of a full sample, rad/(V·s).
    pub g_om: T,
    /// Weight of `u[k−whole]` on θ, rad/V.
    pub ga_th: T,
    /// Weight of `u[k−whole]` on ω, rad/(V·s).
    pub ga_om: T,
    /// Weight of `u[k−whole−1]` on θ, rad/V.
    pub gb_th: T,
    /// Weight of `u[k−whole−1]` on ω, rad/(V·s).
    pub gb_om: T,
    /// Whole samples of the model delay.
    pub whole: u32,
}

impl<T: Real> ModelCoeffs<T> {
    /// The run-time form of `m` (host).
    pub fn of_model(m: &DiscreteModel) -> Self {
        let t = T::of;
        ModelCoeffs {
            phi12: t(m.full.phi12),
            phi22: t(m.full.phi22),
            g_th: t(m.full.gamma_theta),
            g_om: t(m.full.gamma_omega),
            ga_th: t(m.gamma_a.0),
            ga_om: t(m.gamma_a.1),
            gb_th: t(m.gamma_b.0),
            gb_om: t(m.gamma_b.1),
            whole: m.split.whole as u32,
        }
    }

    /// Past inputs the delayed model reads: `whole + 1`, or 0 for a
    /// delay-free model (`whole = 0` and no weight on `u[k−1]`).
    pub fn samples(&self) -> usize {
        if self.whole == 0 && self.gb_th == T::ZERO && self.gb_om == T::ZERO {
            0
        } else {
            self.whole as usize + 1
        }
    }

    /// Checks a record built elsewhere for a delay line of `n` samples:
    /// finite, `0 ≤ Φ₂₂ ≤ 1`, and the delay within the line.
    pub(crate) fn check(&self, n: usize) -> Result<()> {
        for (p, x) in [
            ("phi12", self.phi12),
            ("g_th", self.g_th),
            ("g_om", self.g_om),
            ("ga_th", self.ga_th),
            ("ga_om", self.ga_om),
            ("gb_th", self.gb_th),
            ("gb_om", self.gb_om),
        ] {
            rt::finite(p, x)?;
        }
        if rt::non_negative("phi22", self.phi22)? > T::ONE {
            return Err(Error::new("phi22", Reason::Unstable, self.phi22.to_f64()));
        }
        if self.samples() > n {
            return Err(Error::exceeds_capacity(
                "whole",
                // A small integer: exact in f32, so no soft-float conversion.
                T::of_i32(self.whole.min(1 << 24) as i32).to_f64(),
                self.samples(),
                n,
            ));
        }
        Ok(())
    }
}

/// The predictor's state: delay-free and delayed model of the same plant,
/// with a delay line of capacity `N` samples (`⌈L0/Ts⌉ ≤ N`).
#[derive(Debug, Clone, Copy)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Predictor<T, const N: usize> {
    c: ModelCoeffs<T>,
    line: DelayLine<T, N>,
    omega_free: T,
    omega_delayed: T,
    delta: T,
    last_delayed_increment: T,
}

impl<T: Real, const N: usize> Predictor<T, N> {
    /// Discretises `model` (its delay included) at `ts_s` (host). A delay
    /// that needs more than `N` past samples is refused.
    pub fn new(model: Plant, ts_s: f64) -> Result<Self> {
        let m = DiscreteModel::new(model, ts_s)?;
        if m.split.samples() > N {
            return Err(Error::exceeds_capacity(
                "delay_s",
                model.delay_s,
                m.split.samples(),
                N,
            ));
        }
        Self::from_coeffs(ModelCoeffs::of_model(&m))
    }

    /// From run-time coefficients (checked, see [`ModelCoeffs`]).
    pub fn from_coeffs(c: ModelCoeffs<T>) -> Result<Self> {
        c.check(N)?;
        Ok(Self::of_checked(c))
    }

    /// From coefficients already checked for this line, at rest.
    pub(crate) const fn of_checked(c: ModelCoeffs<T>) -> Self {
        Predictor {
            c,
            line: DelayLine::new(),
            omega_free: T::ZERO,
            omega_delayed: T::ZERO,
            delta: T::ZERO,
            last_delayed_increment: T::ZERO,
        }
    }

    /// The run-time coefficients.
    pub fn coeffs(&self) -> ModelCoeffs<T> {
        self.c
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
        // Delayed model: u[k−whole] and u[k−whole−1] (u[k] is u_v itself).
        let (ua, ub) = self.line.pair(c.whole as usize, u_v);
        let d_del = c.phi12 * self.omega_delayed + c.ga_th * ua + c.gb_th * ub;
        self.omega_delayed = c.phi22 * self.omega_delayed + c.ga_om * ua + c.gb_om * ub;
        self.delta += d_free - d_del;
        self.last_delayed_increment = d_del;
        self.line.push_newest(u_v, c.whole as usize + 1);
    }

    /// Zero state (models at rest, empty delay line).
    pub fn reset(&mut self) {
        self.line = DelayLine::new();
        self.omega_free = T::ZERO;
        self.omega_delayed = T::ZERO;
        self.delta = T::ZERO;
        self.last_delayed_increment = T::ZERO;
    }

    /// Steady state of `model` (the design this predictor was built from)
    /// under a constant input `u_v` (V) held for ever: velocities
    /// `(A/B)·u`, `δ = (A/B)·L·u` — for bumpless start-up on a known load
    /// (host). Requires `B > 0` (otherwise only the zero state exists).
    pub fn settle_at(&mut self, model: &DiscreteModel, u_v: f64) {
        let p = model.plant;
        self.reset();
        if p.b > 0.0 && u_v.is_finite() {
            let w = p.a / p.b * u_v;
            self.omega_free = T::of(w);
            self.omega_delayed = T::of(w);
            self.delta = T::of(w * model.delay_s());
            self.last_delayed_increment = T::of(w * model.ts_s);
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
        self.line.probe_newest(self.c.whole as usize + 1)
            + (self.velocity_delta_sum() + self.last_delayed_increment).probe()
    }

    /// `ω + ω_L + δ`: finite exactly when the states that a step with a
    /// finite input can make non-finite are (the delay line only ever
    /// holds inputs, and `Δŷ_L` enters `δ`).
    #[inline]
    pub fn velocity_delta_sum(&self) -> T {
        self.omega_free + self.omega_delayed + self.delta
    }
}
