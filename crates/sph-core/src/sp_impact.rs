//! **SP-IMPACT**: the Smith predictor modified by internal models of Stojic,
//! Matijevic & Draganovic (*IEEE Trans. Autom. Control* 46 (2001)
//! 1293–1298; the paper's ref. \[33\]), on the full model `A0/(s(s+B0))`.
//!
//! ```text
//! u_r = Kr·(r − ŷ),        ŷ = Ĝ0·u_m,  ŷ_L = Ĝ0·e^(−L0 s)·u_m,  u_m = u + d̂
//! e   = y − ŷ_L            (the model error; the model sees u_r only)
//! d̂   = Q1(s)·e + W(s)·[d̂ delayed by L0],   Q1 = W/Ĝ0
//! u   = u_r − d̂
//! ```
//! Nominally `Y/R = Kr·Ĝ0·e^(−L0 s)/(1 + Kr·Ĝ0)` — SP-H's with `Kr = Kp` — and
//! `Y/D = Ĝ0·e^(−L0 s)·(1 − W·e^(−L0 s))`, independent of `Kr`.
//!
//! **Filter.** `W(s) = (1 + α s)/(1 + T0 s)³`, `α = 3·T0 + L0`: then
//! `1 − W·e^(−L0 s)` has a double zero at `s = 0`, so the estimator
//! `G_o = Q1/(1 − W e^(−L0 s))` contains an integrator (the internal model of
//! a step) and the step offset is zero; under a ramp the offset is
//! `(A0/B0)·[(3T0 + L0)² − 3T0²]/2`. `n = 3` is the smallest order for which
//! `Q1` is proper with the full second-order model. Default `T0 = λ = 0.05 s`.
//!
//! **What follows the source and what is reconstructed.** The paper (§6)
//! gives only: an observer-type disturbance estimator that can absorb any
//! class of disturbance, and the five parameters `Kv, L, Kr, T0, n`. The
//! source's full text was not available. The structure above is rebuilt
//! from the internal-model principle so that it uses exactly those
//! parameters (docs/comparison-schemes.md). Differences from the published IPDT
//! form: the model is the full `A0/(s(s+B0))` rather than `Kv/s` (the paper
//! says every set-point response coincides, which needs the full model with
//! `Kr = Kp`), hence `n = 3` instead of `n ≥ 2`; and the step-type `W` (Fig. 6
//! shows a non-zero ramp error for every scheme). `T0` is not given by the
//! paper; 0.05 s (SP-H's λ) is this project's choice.
//!
//! **Discretisation.** `W` and `Q1` by Tustin; `Q1` (which has a zero at
//! `s = 0`) is run on the increments of `e`. The delay inside the `d̂` loop
//! is the model's, realised as `(1 − φ)·z^(−n) + φ·z^(−n−1)` for
//! `L0 = (n + φ)·Ts`, whose DC slope is exactly `L0/Ts`, and `α` is computed
//! from that same `L0`: the double zero at `z = 1` holds to rounding, so the
//! offset is zero at any fractional delay (docs/comparison-schemes.md).
//!
//! ```
//! use sph_core::{Scheme, SmithConfig, SpImpact, SpImpactConfig};
//! let cfg = SpImpactConfig::from_smith(&SmithConfig::paper_exact()).unwrap();
//! let mut c = SpImpact::<f32, 4>::new(&cfg).unwrap();
//! assert!(c.step(1.0, 0.0) > 0.0);
//! ```

use crate::actuator::{Actuation, Actuator};
use crate::any::SchemeName;
use crate::config::SmithConfig;
use crate::controller::{Pd, PdGains};
use crate::delay::DelayLine;
use crate::error::{positive, Error, Reason, Result};
use crate::frame::{frame_accessors, LawOutput, SmithFrame};
use crate::iir::{tustin, tustin_over_difference, Iir3};
use crate::input::Sample;
use crate::plant::Plant;
use crate::predictor::Predictor;
use crate::real::Real;
use crate::scheme::Scheme;

/// Order `n` of `W`'s denominator `(1 + T0 s)^n`.
pub const IMPACT_ORDER: usize = 3;

/// Configuration of SP-IMPACT.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpImpactConfig {
    /// The model inside the predictor (A0, B0 and the model delay L0).
    pub model: Plant,
    /// Sample time, s.
    pub ts_s: f64,
    /// Set-point controller `Kr` on the model loop (the paper's C(s)).
    pub gains: PdGains,
    /// Time constant `T0` of the estimator filter `W`, s (> 0).
    pub t0_s: f64,
    /// Output limit of [`Scheme::step`], V.
    pub output_limit_v: f64,
}

impl SpImpactConfig {
    /// Validated configuration.
    pub fn new(
        model: Plant,
        ts_s: f64,
        gains: PdGains,
        t0_s: f64,
        output_limit_v: f64,
    ) -> Result<Self> {
        let model = Plant::new(model.a, model.b, model.delay_s)?;
        positive("ts_s", ts_s)?;
        positive("kp", gains.kp)?;
        positive("t0_s", t0_s)?;
        positive("output_limit_v", output_limit_v)?;
        Ok(SpImpactConfig {
            model,
            ts_s,
            gains,
            t0_s,
            output_limit_v,
        })
    }

    /// From a Smith configuration: same model, Ts, C(s) (as `Kr`) and limit;
    /// `T0 = λ`.
    pub fn from_smith(c: &SmithConfig) -> Result<Self> {
        Self::new(c.model, c.ts_s, c.gains, c.lambda_s, c.output_limit_v)
    }

    /// `α = n·T0 + L`, s, for the model delay `model_delay_s`.
    pub fn alpha_s(&self, model_delay_s: f64) -> f64 {
        IMPACT_ORDER as f64 * self.t0_s + model_delay_s
    }

    /// `W(s) = (1 + αs)/(1 + T0 s)³` as `(num, den)`, ascending powers of s.
    pub fn w(&self, model_delay_s: f64) -> ([f64; 4], [f64; 4]) {
        let t = self.t0_s;
        (
            [1.0, self.alpha_s(model_delay_s), 0.0, 0.0],
            [1.0, 3.0 * t, 3.0 * t * t, t * t * t],
        )
    }

    /// `Q1(s) = W/Ĝ0 = s(s + B0)(1 + αs)/(A0·(1 + T0 s)³)`, V/rad.
    pub fn q1(&self, model_delay_s: f64) -> ([f64; 4], [f64; 4]) {
        let (_, den) = self.w(model_delay_s);
        let (a, b) = (self.model.a, self.model.b);
        let al = self.alpha_s(model_delay_s);
        ([0.0, b / a, (1.0 + al * b) / a, al / a], den)
    }

    /// The continuous ramp offset `c1 = (A0/B0)·[(nT0 + L)² − nT0²]/2`,
    /// rad per V/s (output deviation under a unit-slope input ramp).
    pub fn ramp_offset(&self, model_delay_s: f64) -> f64 {
        let nt = IMPACT_ORDER as f64 * self.t0_s;
        let l = model_delay_s;
        self.model.a / self.model.b
            * ((nt + l) * (nt + l) - IMPACT_ORDER as f64 * self.t0_s * self.t0_s)
            / 2.0
    }
}

/// SP-IMPACT with a delay line of `N` samples.
#[derive(Debug, Clone, Copy)]
pub struct SpImpact<T, const N: usize> {
    config: SpImpactConfig,
    frame: SmithFrame<T, N>,
    kr: Pd<T>,
    /// `Q1/(1 − z⁻¹)`, driven by Δe.
    q1: Iir3<T>,
    /// `W(z)`, driven by the delayed `d̂`.
    w: Iir3<T>,
    whole: usize,
    w_a: T,
    w_b: T,
    /// `1/(1 − b0_W·w_a)` when `whole = 0` (the loop is then algebraic).
    g0: T,
    d_line: DelayLine<T, N>,
}

impl<T: Real, const N: usize> SpImpact<T, N> {
    /// Builds SP-IMPACT; `α` from the delay the predictor really implements.
    pub fn new(config: &SpImpactConfig) -> Result<Self> {
        let cfg = SpImpactConfig::new(
            config.model,
            config.ts_s,
            config.gains,
            config.t0_s,
            config.output_limit_v,
        )?;
        let frame = SmithFrame::<T, N>::new(cfg.model, cfg.ts_s, cfg.output_limit_v)?;
        let split = frame.predictor.model().split;
        let l0 = frame.predictor.model_delay_s();
        let (wn, wd) = cfg.w(l0);
        let (wb, wa) = tustin(&wn, &wd, cfg.ts_s)?;
        let (qn, qd) = cfg.q1(l0);
        let (qb, qa) = tustin_over_difference(&qn, &qd, cfg.ts_s)?;
        let w_a = 1.0 - split.frac;
        let w_b = split.frac;
        let g0 = if split.whole == 0 {
            let den = 1.0 - wb[0] * w_a;
            if den.abs() < 1e-9 {
                return Err(Error::new("t0_s", Reason::OutOfRange, cfg.t0_s));
            }
            1.0 / den
        } else {
            1.0
        };
        Ok(SpImpact {
            config: cfg,
            frame,
            kr: Pd::new(cfg.gains, cfg.ts_s)?,
            q1: Iir3::new(qb, qa)?,
            w: Iir3::new(wb, wa)?,
            whole: split.whole,
            w_a: T::of(w_a),
            w_b: T::of(w_b),
            g0: T::of(g0),
            d_line: DelayLine::new(),
        })
    }

    /// The configuration.
    pub fn config(&self) -> &SpImpactConfig {
        &self.config
    }

    /// The discrete `W(z)`.
    pub fn w_filter(&self) -> &Iir3<T> {
        &self.w
    }

    /// The predictor.
    pub fn predictor(&self) -> &Predictor<T, N> {
        &self.frame.predictor
    }

    /// The estimator: `d̂[k]` from `q = Q1·e` and the past `d̂`.
    #[inline]
    fn estimate(&mut self, q: T) -> T {
        if self.whole == 0 {
            let prev = self.d_line.get(1);
            let d = self.g0 * (q + self.w.pending() + self.w.feedthrough() * self.w_b * prev);
            self.w.update(self.w_a * d + self.w_b * prev);
            d
        } else {
            let v =
                self.w_a * self.d_line.get(self.whole) + self.w_b * self.d_line.get(self.whole + 1);
            q + self.w.update(v)
        }
    }
}

impl<T: Real, const N: usize> Scheme<T> for SpImpact<T, N> {
    fn scheme_name(&self) -> SchemeName {
        SchemeName::SpImpact
    }

    #[inline]
    fn step_sample<A: Actuator<T>>(&mut self, s: &Sample<T>, actuator: &mut A) -> Actuation<T> {
        // 1. Model error e = y − ŷ_L (model driven by u_r only).
        let de = self.frame.model_error_increment(s);
        // 2. Set-point loop on the model: r − ŷ = (r − y) + e − δ.
        let e = self.frame.model_error_rad();
        let u_r = self.kr.update(s.error_rad + e - self.frame.delta_rad());
        // 3. Disturbance estimate and plant input u = u_r − d̂.
        let q = self.q1.update(de);
        let d_hat = self.estimate(q);
        let law = LawOutput {
            command_v: u_r - d_hat,
            h_v: d_hat,
            disturbance_estimate_v: d_hat,
        };
        // 4. The model sees the part of what reached the plant due to u_r.
        let act = self.frame.actuate_set_point_part(s, law, actuator);
        self.d_line.push(d_hat);
        act
    }

    frame_accessors!();

    fn reset(&mut self) {
        self.frame.reset();
        self.kr.reset();
        self.q1.reset();
        self.w.reset();
        self.d_line = DelayLine::new();
    }

    fn is_finite(&self) -> bool {
        (self.frame.probe()
            + self.kr.probe()
            + self.q1.probe()
            + self.w.probe()
            // The values the estimator still reads (see Predictor::probe).
            + self.d_line.probe_newest(self.whole + 1))
            == T::ZERO
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::iir::{at_one, slope_at_one};

    /// The double zero of `1 − W(z)·D(z)` at `z = 1`, in the design values.
    #[test]
    fn estimator_has_an_integrator() {
        for delay in [0.0539, 0.05, 0.0101] {
            let mut sc = SmithConfig::paper_exact();
            sc.model.delay_s = delay;
            let cfg = SpImpactConfig::from_smith(&sc).unwrap();
            let c = SpImpact::<f64, 4>::new(&cfg).unwrap();
            let (b, a) = c.w_filter().coefficients();
            let split = c.predictor().model().split;
            // F = W·D: F(1) = 1 and F'(1) = W'(1) + D'(1) = 0.
            let w1 = at_one(&b) / at_one(&a);
            let dw = (slope_at_one(&b) * at_one(&a) - at_one(&b) * slope_at_one(&a))
                / (at_one(&a) * at_one(&a));
            let dd = -(split.whole as f64 + split.frac);
            assert!((w1 - 1.0).abs() < 1e-12, "{w1}");
            assert!((dw + dd).abs() < 1e-9, "delay {delay}: {dw} {dd}");
        }
    }

    #[test]
    fn ramp_offset_matches_notes() {
        let cfg = SpImpactConfig::from_smith(&SmithConfig::paper_exact()).unwrap();
        assert!((cfg.ramp_offset(0.0539) - 1.39).abs() < 0.01);
        let mut bad = cfg;
        bad.t0_s = -1.0;
        assert!(SpImpact::<f64, 4>::new(&bad).is_err());
    }
}
