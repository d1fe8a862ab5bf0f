//! **SP-F**: the filtered Smith predictor (Normey-Rico & Camacho, *J. Process
//! Control* 19 (2009) 38–47; the paper's ref. \[34\]), with the main
//! controller C(s) of SP-H.
//!
//! ```text
//! u = C(s)·(r − fb),   fb = S(s)·u + Fr(s)·y,   S = Ĝ0·(1 − Fr·e^(−L0 s))
//! ```
//! so `fb = ŷ + Fr·m` with `m = y − ŷ_L`, and the model is fed with the total
//! (linear-equivalent) `u`. Written with bounded quantities,
//! `r − fb = (r − y) − δ − (Fr − 1)·m`, `δ = ŷ − ŷ_L`; `(Fr − 1)` has a zero
//! at `s = 0` and is run on the increments of `m`.
//!
//! **Filter.** `Fr(s) = (1 + β s)/(1 + T_f s)²` with
//! `β = 2T_f + L0 + B0/(Kp·A0)`: `Fr(0) = 1` and `Fr'(0) = L0 + B0/(Kp·A0)`,
//! the two conditions for zero offset under a step input disturbance with a
//! P (or PD) C(s) on an integrating model (docs/comparison-schemes.md). `L0` is the
//! delay the predictor really implements. Default `T_f = λ = 0.05 s`.
//!
//! **What follows the source and what is reconstructed.** The structure
//! (predictor `S` and robustness filter `Fr` in the feedback, reference
//! filter `F = 1`) is the standard FSP of Normey-Rico & Camacho. The paper
//! (§6) confirms only that `Fr` sits in the feedback and leaves the nominal
//! set-point response unchanged. The full text of ref. \[34\] was not
//! available: the filter's form `(1+βs)/(1+T_f s)²`, the condition on `β`
//! and `T_f = 0.05 s` are reconstructed (docs/comparison-schemes.md). With a
//! first-order `Fr` of time constant λ this scheme would be SP-H exactly
//! (`H = Kp·(Fr − 1)`); the second-order filter is what makes it distinct.
//!
//! **Free parameter.** `T_f`. `sph-sim paper --tuning matched` sets it so
//! that SP-F's `min Φ/|Δ|` equals SP-H's: at J = 4·J0 two values do,
//! 8.4 ms and 77.6 ms (the margin dips below SP-H's between them), and the
//! matched tuning uses 77.6 ms, the one with the lower measurement-noise
//! gain; 46.8 ms at 1.2·J0. `--tuning lambda` uses 50 ms, at which SP-F
//! fails eq. 23 at 4·J0 (margin 0.99) (docs/comparison.md).
//!
//! **Discretisation.** `(Fr − 1)/(1 − z⁻¹)` by Tustin with the `(1 − z⁻¹)`
//! factor removed symbolically ([`crate::tustin_over_difference`]):
//! the DC slope `Fr'(0)` is kept exactly, so the step offset is zero to
//! rounding at any fractional delay.
//!
//! ```
//! use sph_core::{Scheme, SmithConfig, SpF, SpFConfig};
//! let cfg = SpFConfig::from_smith(&SmithConfig::paper_exact()).unwrap();
//! let mut c = SpF::<f32, 4>::new(&cfg).unwrap();
//! assert!(c.step(1.0, 0.0) > 0.0);
//! ```

use crate::actuation::actuator::{Actuation, Actuator};
use crate::config::SmithConfig;
use crate::error::{positive, rt, Result};
use crate::filters::controller::{Pd, PdCoeffs, PdGains};
use crate::filters::iir::{tustin_over_difference, Iir3, Iir3Coeffs};
use crate::filters::zoh::DiscreteModel;
use crate::plant::Plant;
use crate::real::Real;
use crate::schemes::predictor::Predictor;
use crate::schemes::scheme::Scheme;
use crate::schemes::scheme_name::SchemeName;
use crate::schemes::smith_frame::{frame_accessors, FrameCoeffs, LawOutput, SmithFrame};
use crate::sensing::input::Sample;
use crate::tuning::disturbance_scale;

/// Configuration of SP-F.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct SpFConfig {
    /// The model inside the predictor (A0, B0 and the model delay L0).
    pub model: Plant,
    /// Sample time, s.
    pub ts_s: f64,
    /// Main controller C(s) (the paper's: `Kp = B0²/(4A0)`, P).
    pub gains: PdGains,
    /// Time constant `T_f` of the robustness filter's double pole, s (> 0).
    pub filter_s: f64,
    /// Output limit of [`Scheme::step`], V.
    pub output_limit_v: f64,
}

impl SpFConfig {
    /// Validated configuration.
    pub fn new(
        model: Plant,
        ts_s: f64,
        gains: PdGains,
        filter_s: f64,
        output_limit_v: f64,
    ) -> Result<Self> {
        let model = model.validated()?;
        positive("ts_s", ts_s)?;
        positive("kp", gains.kp)?;
        positive("filter_s", filter_s)?;
        positive("output_limit_v", output_limit_v)?;
        Ok(SpFConfig {
            model,
            ts_s,
            gains,
            filter_s,
            output_limit_v,
        })
    }

    /// This configuration, validated (as [`SpFConfig::new`] validates).
    pub(crate) fn validated(&self) -> Result<Self> {
        Self::new(
            self.model,
            self.ts_s,
            self.gains,
            self.filter_s,
            self.output_limit_v,
        )
    }

    /// From a Smith configuration: same model, Ts, C(s) and limit; `T_f = λ`.
    pub fn from_smith(c: &SmithConfig) -> Result<Self> {
        Self::new(c.model, c.ts_s, c.gains, c.lambda_s, c.output_limit_v)
    }

    /// `β = 2T_f + L + B0/(Kp·A0)`, s, for model delay `model_delay_s`.
    pub fn beta_s(&self, model_delay_s: f64) -> f64 {
        2.0 * self.filter_s + model_delay_s + self.model.b / (self.gains.kp * self.model.a)
    }

    /// `Fr(s) − 1 = s·((β − 2T_f) − T_f² s)/(1 + T_f s)²` as `(num, den)`,
    /// ascending powers of s.
    pub fn fr_minus_one(&self, model_delay_s: f64) -> ([f64; 4], [f64; 4]) {
        let tf = self.filter_s;
        let beta = self.beta_s(model_delay_s);
        (
            [0.0, beta - 2.0 * tf, -tf * tf, 0.0],
            [1.0, 2.0 * tf, tf * tf, 0.0],
        )
    }
}

/// SP-F's run-time coefficients ([`SpF::from_coeffs`]).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct SpFCoeffs<T> {
    /// Predictor, output limit, jump limit.
    pub frame: FrameCoeffs<T>,
    /// C(z).
    pub c: PdCoeffs<T>,
    /// `(Fr − 1)/(1 − z⁻¹)`, driven by Δm.
    pub q: Iir3Coeffs<T>,
    /// `Kp` (for the equivalent `H = Kp·(Fr − 1)`), V/rad.
    pub kp: T,
    /// `d̂ = d_scale·h`, as for SP-H.
    pub d_scale: T,
}

impl<T: Real> SpFCoeffs<T> {
    /// The design of `config` (host): `β` from the delay the predictor
    /// really implements.
    pub fn design(config: &SpFConfig) -> Result<Self> {
        let cfg = config.validated()?;
        let m = DiscreteModel::new(cfg.model, cfg.ts_s)?;
        Self::of_model(&cfg, &m)
    }

    fn of_model(cfg: &SpFConfig, m: &DiscreteModel) -> Result<Self> {
        let l0 = m.delay_s();
        let (num, den) = cfg.fr_minus_one(l0);
        let (b, a) = tustin_over_difference(&num, &den, cfg.ts_s)?;
        Ok(SpFCoeffs {
            frame: FrameCoeffs::design(m, cfg.output_limit_v)?,
            c: PdCoeffs::design(cfg.gains, cfg.ts_s)?,
            q: Iir3Coeffs::of_f64(b, a)?,
            kp: T::of(cfg.gains.kp),
            d_scale: T::of(disturbance_scale(&cfg.model, cfg.gains.kp, l0)),
        })
    }
}

/// SP-F with a delay line of `N` samples; `D` the design record kept (see
/// [`SpH`](crate::SpH)).
#[derive(Debug, Clone, Copy)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct SpF<T, const N: usize, D = SpFConfig> {
    design: D,
    frame: SmithFrame<T, N>,
    c: Pd<T>,
    /// `(Fr − 1)/(1 − z⁻¹)`, driven by Δm.
    q: Iir3<T>,
    kp: T,
    d_scale: T,
}

impl<T: Real, const N: usize> SpF<T, N> {
    /// Builds SP-F (host); `β` from the delay the predictor really implements.
    pub fn new(config: &SpFConfig) -> Result<Self> {
        let cfg = config.validated()?;
        let m = FrameCoeffs::<T>::discretise(cfg.model, cfg.ts_s, N)?;
        SpF::build(&SpFCoeffs::of_model(&cfg, &m)?, cfg)
    }

    /// The configuration.
    pub fn config(&self) -> &SpFConfig {
        &self.design
    }

    /// The delay the predictor implements, s.
    pub fn model_delay_s(&self) -> f64 {
        let c = &self.design;
        DiscreteModel::new(c.model, c.ts_s).map_or(c.model.delay_s, |m| m.delay_s())
    }
}

impl<T: Real, const N: usize> SpF<T, N, ()> {
    /// Builds SP-F from its run-time coefficients (no `f64`; checked).
    pub fn from_coeffs(c: &SpFCoeffs<T>) -> Result<Self> {
        SpF::build(c, ())
    }
}

impl<T: Real, const N: usize, D> SpF<T, N, D> {
    fn build(c: &SpFCoeffs<T>, design: D) -> Result<Self> {
        Ok(SpF {
            design,
            frame: SmithFrame::from_coeffs(&c.frame)?,
            c: Pd::from_coeffs(c.c)?,
            q: Iir3::from_coeffs(c.q)?,
            kp: rt::positive("kp", c.kp)?,
            d_scale: rt::finite("d_scale", c.d_scale)?,
        })
    }

    /// The run-time coefficients.
    pub fn coeffs(&self) -> SpFCoeffs<T> {
        SpFCoeffs {
            frame: self.frame.coeffs(),
            c: self.c.coeffs(),
            q: self.q.coeffs(),
            kp: self.kp,
            d_scale: self.d_scale,
        }
    }

    /// The discrete `(Fr − 1)/(1 − z⁻¹)`.
    pub fn filter(&self) -> &Iir3<T> {
        &self.q
    }

    /// The predictor.
    pub fn predictor(&self) -> &Predictor<T, N> {
        &self.frame.predictor
    }
}

impl<T: Real, const N: usize, D: Copy> Scheme<T> for SpF<T, N, D> {
    fn scheme_name(&self) -> SchemeName {
        SchemeName::SpF
    }

    #[inline]
    fn step_sample<A: Actuator<T>>(&mut self, s: &Sample<T>, actuator: &mut A) -> Actuation<T> {
        let f = &mut self.frame;
        // 1. Model error increment Δm = Δy − Δŷ_L.
        let dm = f.model_error_increment(s);
        // 2. (Fr − 1)·m from the increments; r − fb = (r − y) − δ − (Fr − 1)·m.
        let q = self.q.update(dm);
        let command = self.c.update(s.error_rad - f.delta_rad() - q);
        // 3. Equivalent H = Kp·(Fr − 1); d̂ as for SP-H (same H'(0)).
        let h = self.kp * q;
        let law = LawOutput {
            command_v: command,
            h_v: h,
            disturbance_estimate_v: self.d_scale * h,
        };
        f.actuate(s, law, actuator)
    }

    frame_accessors!();

    fn reset(&mut self) {
        self.frame.reset();
        self.c.reset();
        self.q.reset();
    }

    fn probe(&self) -> T {
        self.frame.probe() + self.c.probe() + self.q.probe()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::filters::iir::at_one;

    #[test]
    fn beta_and_dc_slope() {
        let cfg = SpFConfig::from_smith(&SmithConfig::paper_exact()).unwrap();
        // β = 2·0.05 + 0.0539 + 4/B0 (double pole: B/(Kp·A) = 4/B).
        let beta = cfg.beta_s(0.0539);
        assert!(
            (beta - (0.1 + 0.0539 + 4.0 / 19.97)).abs() < 1e-12,
            "{beta}"
        );
        assert!((beta - 0.354).abs() < 1e-3);
        let c = SpF::<f64, 4>::new(&cfg).unwrap();
        let (b, a) = c.filter().coefficients();
        // (Fr − 1)/(1 − z⁻¹) at z = 1 is Fr'(0)/Ts.
        let want = (beta - 0.1) / 0.025;
        assert!((at_one(&b) / at_one(&a) - want).abs() < 1e-9 * want);
    }

    #[test]
    fn refuses_bad_filter() {
        let mut cfg = SpFConfig::from_smith(&SmithConfig::paper_exact()).unwrap();
        cfg.filter_s = 0.0;
        assert!(SpF::<f64, 4>::new(&cfg).is_err());
        cfg.filter_s = f64::NAN;
        assert!(SpF::<f64, 4>::new(&cfg).is_err());
    }
}
