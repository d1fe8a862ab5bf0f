//! Exact zero-order-hold discretisation of `A/(s(s+B))` with an input delay
//! `L = (n + φ)·Ts`, `n` integer, `0 ≤ φ < 1` (the modified z-transform).
//!
//! States are the shaft angle θ (rad) and velocity ω (rad/s). Over an
//! interval τ with constant input u (V):
//!
//! ```text
//! θ(τ) = θ0 + e1(τ)·ω0 + A·e2(τ)·u      e1(τ) = (1 − e^(−Bτ))/B
//! ω(τ) = e^(−Bτ)·ω0 + A·e1(τ)·u         e2(τ) = (τ − e1(τ))/B
//! ```
//!
//! With the delay, the sample interval `[kTs, (k+1)Ts)` sees `u[k−n−1]` for
//! the first `φ·Ts` and `u[k−n]` for the remaining `(1−φ)·Ts`, so
//! `x[k+1] = Φ(Ts)·x[k] + Γa·u[k−n] + Γb·u[k−n−1]` with
//! `Γa = Γ((1−φ)Ts)` and `Γb = Φ((1−φ)Ts)·Γ(φTs)`.
//! All of it is computed in `f64` once, at construction.

use crate::error::{positive, Error, Reason, Result};
use crate::plant::Plant;

/// `(1 − e^(−x))/x`, accurate for every `x ≥ 0` (1 at `x = 0`).
fn g1(x: f64) -> f64 {
    if x < 1e-3 {
        // 1 − x/2 + x²/6 − x³/24
        1.0 - x / 2.0 + x * x / 6.0 - x * x * x / 24.0
    } else {
        -libm::expm1(-x) / x
    }
}

/// `(x − 1 + e^(−x))/x²`, accurate for every `x ≥ 0` (1/2 at `x = 0`).
fn g2(x: f64) -> f64 {
    if x < 0.5 {
        // Σ (−x)^k/(k+2)!, 16 terms: truncation < 0.5^16/18! ≈ 2e-21.
        let mut term = 0.5; // k = 0: 1/2!
        let mut sum = 0.0;
        let mut k = 0.0;
        while k < 16.0 {
            sum += term;
            term *= -x / (k + 3.0);
            k += 1.0;
        }
        sum
    } else {
        (x + libm::expm1(-x)) / (x * x)
    }
}

/// Free and forced response of `A/(s(s+B))` over one interval of length τ.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Interval {
    /// `∂θ(τ)/∂ω0 = e1(τ)`, s.
    pub phi12: f64,
    /// `∂ω(τ)/∂ω0 = e^(−Bτ)`.
    pub phi22: f64,
    /// `∂θ(τ)/∂u = A·e2(τ)`, rad/V.
    pub gamma_theta: f64,
    /// `∂ω(τ)/∂u = A·e1(τ)`, rad/(V·s).
    pub gamma_omega: f64,
}

impl Interval {
    /// Exact coefficients for interval `tau_s ≥ 0`.
    pub fn new(a: f64, b: f64, tau_s: f64) -> Self {
        let x = b * tau_s;
        let e1 = tau_s * g1(x);
        let e2 = tau_s * tau_s * g2(x);
        Interval {
            phi12: e1,
            phi22: libm::exp(-x),
            gamma_theta: a * e2,
            gamma_omega: a * e1,
        }
    }
}

/// How a delay `L` splits into samples: `L = (whole + frac)·Ts`.
///
/// Represented so that the two inputs the modified z-transform needs are
/// `u[k−whole]` and `u[k−whole−1]`; an exact multiple `L = n·Ts` (n ≥ 1) is
/// stored as `whole = n−1, frac = 1`, so the oldest input used is always
/// `u[k − samples()]`, with `samples() = ⌈L/Ts⌉`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct DelaySplit {
    /// Whole samples `n`.
    pub whole: usize,
    /// Fraction of a sample `φ ∈ [0, 1]`.
    pub frac: f64,
}

impl DelaySplit {
    /// Splits `delay_s` at sample time `ts_s`. Ratios within 1e-9 of an
    /// integer are snapped to it.
    pub fn new(delay_s: f64, ts_s: f64) -> Result<Self> {
        let ts = positive("ts_s", ts_s)?;
        let r = delay_s / ts;
        if !r.is_finite() || r < 0.0 {
            return Err(Error::new("delay_s", Reason::Negative, delay_s));
        }
        if r > 1e6 {
            return Err(Error::new("delay_s", Reason::ExceedsCapacity, delay_s));
        }
        let nearest = libm::round(r);
        let (whole, frac) = if (r - nearest).abs() < 1e-9 {
            if nearest == 0.0 {
                (0usize, 0.0)
            } else {
                (nearest as usize - 1, 1.0)
            }
        } else {
            let w = libm::floor(r);
            (w as usize, r - w)
        };
        Ok(DelaySplit { whole, frac })
    }

    /// `⌈L/Ts⌉`: the number of past inputs the delay line must hold.
    pub fn samples(&self) -> usize {
        if self.frac > 0.0 {
            self.whole + 1
        } else {
            self.whole
        }
    }

    /// The delay this split implements, s.
    pub fn delay_s(&self, ts_s: f64) -> f64 {
        (self.whole as f64 + self.frac) * ts_s
    }
}

/// The exact discrete model of `A/(s(s+B))·e^(−Ls)` at sample time Ts.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct DiscreteModel {
    /// The plant that was discretised.
    pub plant: Plant,
    /// Sample time, s.
    pub ts_s: f64,
    /// Delay split.
    pub split: DelaySplit,
    /// One full sample without delay: `x[k+1] = Φ·x[k] + Γ·u[k]`.
    pub full: Interval,
    /// Weights of `u[k−whole]` (θ then ω).
    pub gamma_a: (f64, f64),
    /// Weights of `u[k−whole−1]` (θ then ω).
    pub gamma_b: (f64, f64),
}

impl DiscreteModel {
    /// Discretises `plant` (its `delay_s` included) at `ts_s`.
    pub fn new(plant: Plant, ts_s: f64) -> Result<Self> {
        let plant = Plant::new(plant.a, plant.b, plant.delay_s)?;
        let split = DelaySplit::new(plant.delay_s, ts_s)?;
        let full = Interval::new(plant.a, plant.b, ts_s);
        let late = Interval::new(plant.a, plant.b, (1.0 - split.frac) * ts_s);
        let early = Interval::new(plant.a, plant.b, split.frac * ts_s);
        let gamma_a = (late.gamma_theta, late.gamma_omega);
        let gamma_b = (
            early.gamma_theta + late.phi12 * early.gamma_omega,
            late.phi22 * early.gamma_omega,
        );
        Ok(DiscreteModel {
            plant,
            ts_s,
            split,
            full,
            gamma_a,
            gamma_b,
        })
    }

    /// The delay the discrete model implements, s (equal to the plant's).
    pub fn delay_s(&self) -> f64 {
        self.split.delay_s(self.ts_s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix3, Vector3};

    /// Independent truth: the matrix exponential of the augmented system
    /// `[[0,1,0],[0,−B,A],[0,0,0]]·τ` (nalgebra's Padé/scaling-squaring).
    fn expm_step(a: f64, b: f64, tau: f64, x: [f64; 2], u: f64) -> [f64; 2] {
        let m = Matrix3::new(0.0, 1.0, 0.0, 0.0, -b, a, 0.0, 0.0, 0.0) * tau;
        let e = m.exp();
        let y = e * Vector3::new(x[0], x[1], u);
        [y[0], y[1]]
    }

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs().max(1e-300)
    }

    #[test]
    fn series_branches_are_continuous() {
        for &x in &[1e-3, 0.5] {
            let lo = x * (1.0 - 1e-12);
            let hi = x * (1.0 + 1e-12);
            assert!(rel(g1(lo), g1(hi)) < 1e-11);
            assert!(rel(g2(lo), g2(hi)) < 1e-11);
        }
        assert_eq!(g1(0.0), 1.0);
        assert_eq!(g2(0.0), 0.5);
    }

    #[test]
    fn delayed_model_matches_exact_continuous_solution() {
        // Integer and fractional delays; the truth integrates the delayed
        // ZOH input piecewise with the matrix exponential.
        let ts = 0.025;
        for &(a, b, l) in &[
            (1631.32, 19.97, 0.0539),
            (1631.32, 19.97, 0.05),
            (1362.0, 16.7, 0.0),
            (500.0, 0.0, 0.0371),
            (2000.0, 45.0, 0.1249),
        ] {
            let m = DiscreteModel::new(Plant::new(a, b, l).unwrap(), ts).unwrap();
            let u: [f64; 40] = core::array::from_fn(|k| 0.3 + (k as f64 * 0.7).sin());
            // Discrete recursion.
            let mut x = [0.0f64; 2];
            let n = m.split.whole;
            let get = |k: isize| if k < 0 { 0.0 } else { u[k as usize] };
            // Truth: walk the switching instants t = j·Ts + L.
            for k in 0..40usize {
                let ua = get(k as isize - n as isize);
                let ub = get(k as isize - n as isize - 1);
                let th = x[0] + m.full.phi12 * x[1] + m.gamma_a.0 * ua + m.gamma_b.0 * ub;
                let om = m.full.phi22 * x[1] + m.gamma_a.1 * ua + m.gamma_b.1 * ub;
                x = [th, om];
                // Exact: integrate from 0 to (k+1)·Ts with the input switching at j·Ts + L.
                let t_end = (k + 1) as f64 * ts;
                let mut t = 0.0;
                let mut xt = [0.0, 0.0];
                let mut j: isize = -1;
                while t < t_end - 1e-15 {
                    let next_switch = (j + 1) as f64 * ts + l;
                    let t1 = next_switch.min(t_end);
                    let uu = get(j);
                    if t1 > t {
                        xt = expm_step(a, b, t1 - t, xt, uu);
                        t = t1;
                    }
                    if t >= next_switch - 1e-15 {
                        j += 1;
                    }
                }
                assert!(
                    rel(x[0], xt[0]) < 1e-12 && rel(x[1], xt[1]) < 1e-12,
                    "a={a} b={b} l={l} k={k}: {:?} vs {:?}",
                    x,
                    xt
                );
            }
        }
    }

    #[test]
    fn delay_split_snaps_integers() {
        let s = DelaySplit::new(0.05, 0.025).unwrap();
        assert_eq!((s.whole, s.frac, s.samples()), (1, 1.0, 2));
        let s = DelaySplit::new(0.0539, 0.025).unwrap();
        assert_eq!((s.whole, s.samples()), (2, 3));
        assert!((s.frac - 0.156).abs() < 1e-12);
        let s = DelaySplit::new(0.0, 0.025).unwrap();
        assert_eq!(s.samples(), 0);
        assert!(DelaySplit::new(0.01, 0.0).is_err());
        assert!(DelaySplit::new(f64::NAN, 0.025).is_err());
    }
}
