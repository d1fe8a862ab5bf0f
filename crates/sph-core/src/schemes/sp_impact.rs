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
//! paper; 0.05 s (SP-H's λ) is the default of [`SpImpactConfig::from_smith`].
//!
//! **Discretisation.** `W` and `Q1` by Tustin; `Q1` (which has a zero at
//! `s = 0`) is run on the increments of `e`. The delay inside the `d̂` loop
//! is the model's, realised as `(1 − φ)·z^(−n) + φ·z^(−n−1)` for
//! `L0 = (n + φ)·Ts`, whose DC slope is exactly `L0/Ts`, and `α` is computed
//! from that same `L0`: the double zero at `z = 1` holds to rounding, so the
//! offset is zero at any fractional delay (docs/comparison-schemes.md).
//! The interpolation is not the exact fractional delay: its frequency
//! response differs from `e^(−jωL0)` by at most `φ(1 − φ)(ωTs)²/2` (to
//! second order; 1.6 % at W's corner `1/T0` for the paper's `φ = 0.156`,
//! bounded by a unit test). The predictor's models are exact (modified
//! z-transform); the estimator loop delays a sampled signal, `d̂`, for which
//! the interpolation is the first-order hold of its samples.
//!
//! **Free parameter.** `T0`. `sph-sim paper --tuning matched` sets it so
//! that SP-IMPACT's `min Φ/|Δ|` equals SP-H's (86.9 ms at J = 4·J0,
//! 83.7 ms at 1.2·J0); `--tuning lambda` uses 50 ms (docs/comparison.md).
//!
//! ```
//! use sph_core::{Scheme, SmithConfig, SpImpact, SpImpactConfig};
//! let cfg = SpImpactConfig::from_smith(&SmithConfig::paper_exact()).unwrap();
//! let mut c = SpImpact::<f32, 4>::new(&cfg).unwrap();
//! assert!(c.step(1.0, 0.0) > 0.0);
//! ```

use crate::actuation::actuator::{Actuation, Actuator};
use crate::config::SmithConfig;
use crate::error::{positive, rt, Error, Reason, Result};
use crate::filters::controller::{Pd, PdCoeffs, PdGains};
use crate::filters::delay::DelayLine;
use crate::filters::iir::{tustin, tustin_over_difference, Iir3, Iir3Coeffs};
use crate::filters::zoh::DiscreteModel;
use crate::plant::Plant;
use crate::real::Real;
use crate::schemes::predictor::Predictor;
use crate::schemes::scheme::Scheme;
use crate::schemes::scheme_name::SchemeName;
use crate::schemes::smith_frame::{frame_accessors, FrameCoeffs, LawOutput, SmithFrame};
use crate::sensing::input::Sample;

/// Order `n` of `W`'s denominator `(1 + T0 s)^n`.
pub const IMPACT_ORDER: usize = 3;

/// Configuration of SP-IMPACT.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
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
        let model = model.validated()?;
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

    /// This configuration, validated (as [`SpImpactConfig::new`] validates).
    pub(crate) fn validated(&self) -> Result<Self> {
        Self::new(
            self.model,
            self.ts_s,
            self.gains,
            self.t0_s,
            self.output_limit_v,
        )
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

/// SP-IMPACT's run-time coefficients ([`SpImpact::from_coeffs`]).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct SpImpactCoeffs<T> {
    /// Predictor (its `whole` is also the estimator loop's), output limit,
    /// jump limit.
    pub frame: FrameCoeffs<T>,
    /// The set-point controller `Kr`.
    pub kr: PdCoeffs<T>,
    /// `Q1/(1 − z⁻¹)`, driven by Δe.
    pub q1: Iir3Coeffs<T>,
    /// `W(z)`, driven by the delayed `d̂`.
    pub w: Iir3Coeffs<T>,
    /// Weight `1 − φ` of `d̂[k−n]` in the loop's delay.
    pub w_a: T,
    /// Weight `φ` of `d̂[k−n−1]`.
    pub w_b: T,
    /// `1/(1 − b0_W·w_a)` when `whole = 0` (the loop is then algebraic), else 1.
    pub g0: T,
}

impl<T: Real> SpImpactCoeffs<T> {
    /// The design of `config` (host): `α` from the delay the predictor
    /// really implements.
    pub fn design(config: &SpImpactConfig) -> Result<Self> {
        let cfg = config.validated()?;
        let m = DiscreteModel::new(cfg.model, cfg.ts_s)?;
        Self::of_model(&cfg, &m)
    }

    fn of_model(cfg: &SpImpactConfig, m: &DiscreteModel) -> Result<Self> {
        let split = m.split;
        let l0 = m.delay_s();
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
        Ok(SpImpactCoeffs {
            frame: FrameCoeffs::design(m, cfg.output_limit_v)?,
            kr: PdCoeffs::design(cfg.gains, cfg.ts_s)?,
            q1: Iir3Coeffs::of_f64(qb, qa)?,
            w: Iir3Coeffs::of_f64(wb, wa)?,
            w_a: T::of(w_a),
            w_b: T::of(w_b),
            g0: T::of(g0),
        })
    }
}

/// SP-IMPACT with a delay line of `N` samples; `D` the design record kept
/// (see [`SpH`](crate::SpH)).
#[derive(Debug, Clone, Copy)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct SpImpact<T, const N: usize, D = SpImpactConfig> {
    design: D,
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
    /// Builds SP-IMPACT (host); `α` from the delay the predictor really
    /// implements.
    pub fn new(config: &SpImpactConfig) -> Result<Self> {
        let cfg = config.validated()?;
        let m = FrameCoeffs::<T>::discretise(cfg.model, cfg.ts_s, N)?;
        SpImpact::build(&SpImpactCoeffs::of_model(&cfg, &m)?, cfg)
    }

    /// The configuration.
    pub fn config(&self) -> &SpImpactConfig {
        &self.design
    }

    /// The delay the predictor implements, s.
    pub fn model_delay_s(&self) -> f64 {
        let c = &self.design;
        DiscreteModel::new(c.model, c.ts_s).map_or(c.model.delay_s, |m| m.delay_s())
    }
}

impl<T: Real, const N: usize> SpImpact<T, N, ()> {
    /// Builds SP-IMPACT from its run-time coefficients (no `f64`; checked).
    pub fn from_coeffs(c: &SpImpactCoeffs<T>) -> Result<Self> {
        SpImpact::build(c, ())
    }
}

impl<T: Real, const N: usize, D> SpImpact<T, N, D> {
    fn build(c: &SpImpactCoeffs<T>, design: D) -> Result<Self> {
        Ok(SpImpact {
            design,
            frame: SmithFrame::from_coeffs(&c.frame)?,
            kr: Pd::from_coeffs(c.kr)?,
            q1: Iir3::from_coeffs(c.q1)?,
            w: Iir3::from_coeffs(c.w)?,
            whole: c.frame.model.whole as usize,
            w_a: rt::finite("w_a", c.w_a)?,
            w_b: rt::finite("w_b", c.w_b)?,
            g0: rt::finite("g0", c.g0)?,
            d_line: DelayLine::new(),
        })
    }

    /// The run-time coefficients.
    pub fn coeffs(&self) -> SpImpactCoeffs<T> {
        SpImpactCoeffs {
            frame: self.frame.coeffs(),
            kr: self.kr.coeffs(),
            q1: self.q1.coeffs(),
            w: self.w.coeffs(),
            w_a: self.w_a,
            w_b: self.w_b,
            g0: self.g0,
        }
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

impl<T: Real, const N: usize, D: Copy> Scheme<T> for SpImpact<T, N, D> {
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
        self.d_line.push_newest(d_hat, self.whole + 1);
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

    fn probe(&self) -> T {
        self.frame.probe()
            + self.kr.probe()
            + self.q1.probe()
            + self.w.probe()
            // The values the estimator still reads (see Predictor::probe).
            + self.d_line.probe_newest(self.whole + 1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::filters::iir::{at_one, slope_at_one};

    /// The double zero of `1 − W(z)·D(z)` at `z = 1`, in the design values.
    #[test]
    fn estimator_has_an_integrator() {
        for delay in [0.0539, 0.05, 0.0101] {
            let mut sc = SmithConfig::paper_exact();
            sc.model.delay_s = delay;
            let cfg = SpImpactConfig::from_smith(&sc).unwrap();
            let c = SpImpact::<f64, 4>::new(&cfg).unwrap();
            let (b, a) = c.w_filter().coefficients();
            let split = crate::DelaySplit::new(delay, 0.025).unwrap();
            // F = W·D: F(1) = 1 and F'(1) = W'(1) + D'(1) = 0.
            let w1 = at_one(&b) / at_one(&a);
            let dw = (slope_at_one(&b) * at_one(&a) - at_one(&b) * slope_at_one(&a))
                / (at_one(&a) * at_one(&a));
            let dd = -(split.whole as f64 + split.frac);
            assert!((w1 - 1.0).abs() < 1e-12, "{w1}");
            assert!((dw + dd).abs() < 1e-9, "delay {delay}: {dw} {dd}");
        }
    }

    /// The estimator loop's fractional delay: the interpolation
    /// `(1 − φ)·z^(−n) + φ·z^(−n−1)` against the exact `e^(−jω(n+φ)Ts)`.
    /// Their difference is `|1 − φ + φ·e^(−jωTs) − e^(−jωφTs)|`, which a
    /// Taylor expansion bounds by `φ(1 − φ)(ωTs)²/2` (plus `O((ωTs)³)`);
    /// checked here on the design's own weights up to the Nyquist-side
    /// `ω = 1/Ts`, and at W's corner `1/T0` (20 rad/s) it is under 2 %.
    #[test]
    fn interpolated_delay_error_is_bounded() {
        let cfg = SpImpactConfig::from_smith(&SmithConfig::paper_exact()).unwrap();
        let k = SpImpactCoeffs::<f64>::design(&cfg).unwrap();
        let (wa, wb) = (k.w_a, k.w_b);
        let phi = wb;
        assert!((wa + wb - 1.0).abs() < 1e-15 && phi > 0.1 && phi < 0.2);
        let ts = cfg.ts_s;
        let err = |w: f64| {
            let x = w * ts;
            let re = wa + wb * libm::cos(x) - libm::cos(phi * x);
            let im = -wb * libm::sin(x) + libm::sin(phi * x);
            libm::sqrt(re * re + im * im)
        };
        for i in 1..=400 {
            let w = i as f64 / 400.0 / ts;
            let x = w * ts;
            let bound = phi * (1.0 - phi) * x * x / 2.0;
            assert!(
                err(w) <= bound * (1.0 + x) + 1e-15,
                "ω = {w}: {} > {bound}",
                err(w)
            );
        }
        assert!(err(1.0 / cfg.t0_s) < 0.02, "{}", err(1.0 / cfg.t0_s));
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
