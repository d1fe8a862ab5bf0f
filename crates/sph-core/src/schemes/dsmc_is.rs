//! **DSMC-IS**: a Smith predictor with a sliding-mode main controller and a
//! PD compensator in the inner loop (Espin, Castrillón, Leiva & Camacho,
//! *Alex. Eng. J.* 61 (2022) 10119–10137; the paper's ref. \[28\]).
//!
//! ```text
//! x = ŷ + m = y + δ,  e = r − x,   m = y − Ĝ0·e^(−L0 s)·u,   model fed with the total u
//! σ = λ1·e + λ0·∫e dt − dx/dt                      (PID-type surface)
//! u_SMC = (1/A0)·[(B0 − λ1)·dx/dt + λ0·e] + K_D·sat(σ/δ)
//! u = u_SMC − H_PD(s)·m,   H_PD = Kc + Kd·s/(1 + T_d s)   (inner loop)
//! ```
//! The sliding-mode controller closes the loop on the Smith prediction `x`
//! (as SP-H's C does), the PD compensator closes the disturbance loop on the
//! model error, and the model is fed with everything that reached the plant.
//!
//! **Steady state** (linear regime `|σ| < δ`, where `u_D = (K_D/δ)·σ`). The
//! SMC is then a 2-DOF PID with integral gain `Ki = (K_D/δ)·λ0 = p·Kp`. Under
//! a constant input disturbance d the plant input settles at `−d`, the model
//! (fed with it) ramps, `m` ramps at `(A0/B0)·d`, `H_PD·m` ramps at
//! `Kc·(A0/B0)·d`, so `u_SMC` must ramp with it: `Ki·e∞ = Kc·(A0/B0)·d`. With
//! `x = y + δ` and `δ → −(A0/B0)·d·L0` the output settles off by
//! `y∞ − r = (A0/B0)·(L0 − Kc/Ki)·d` ([`DsmcIsConfig::step_offset_per_v`]):
//! reduced from the SP+PI offset `(A0/B0)·L0·d` but not zero unless
//! `Kc = Ki·L0`, as the paper reports. Under a ramp disturbance the error
//! grows at that offset per V/s. Outside the linear regime (`|σ| ≥ δ`, the
//! switching term at `±K_D`) the required ramp of `u_SMC` can only come from
//! `e` and the output drifts; the default `K_D` is the output limit, so the
//! loop stays in the linear regime for as long as the ramp fits under it
//! (at the default tuning, `Kc·(A0/B0)·d ≈ 0.013 V/s` for d = 2 V).
//!
//! **Tuning** ([`DsmcIsConfig::from_smith`]).
//! - `λ1 = B0 + A0·Kd`, `λ0 = A0·Kp` from C(s): with the paper's `C = Kp`
//!   this is `λ1 = B0`, `λ0 = B0²/4`, the `dx/dt` term vanishes, and the
//!   sliding dynamics are `(s + B0/2)²`, SP-H's double pole.
//! - Boundary layer: `K_D` = the output limit (at most 1e12 V), `δ = A0·K_D/p` with reaching
//!   pole `p = 0.05 1/s`: in the boundary layer the set-point response is
//!   SP-H's times `1 + (4p/B0)·s/(s+p)`, about 1 % overshoot — the paper's
//!   "set up so that the system performs equivalent".
//! - Inner PD: `Kc = Ki·L0/2` (the offset half the SP+PI one: "considerably
//!   reduced but not zero"), `Kd = k` and `T_d = λ` of SP-H's H (eq. 36).
//!   `Kd` is the free parameter: the matched-robustness comparison of
//!   `sph-sim paper --tuning matched` sets it so that DSMC-IS's `min Φ/|Δ|`
//!   equals SP-H's (docs/comparison.md).
//!
//! **What follows the source and what is reconstructed.** From the paper: an
//! SP, a sliding-mode main controller tuned for a set-point response
//! equivalent to the linear schemes, a PD compensator in the inner loop, and
//! a step offset "considerably reduced but not zero". From the same group's
//! earlier SP-SMC for integrating processes (Camacho & De la Cruz 2004,
//! abstract only): a PID-type sliding surface on an IFOPDT model. Everything
//! else — the placement of the two loops, the surface constants, the PD's
//! form and gains, `K_D` and `δ`, and the division-free boundary layer
//! `sat(σ/δ)` in place of Camacho's `σ/(|σ| + δ)` (the same slope at
//! `σ = 0`) — is reconstructed (docs/comparison-schemes.md); the original
//! paper's text was not available. The "D" (dynamic SMC, switching on
//! `du/dt`) is not modelled.
//!
//! **Discretisation.** `∫e` by forward accumulation, `dx/dt` as the
//! backward difference `(Δy + Δδ)/Ts` (bounded: increments only), `H_PD` by
//! backward Euler ([`crate::Pd`]).
//!
//! ```
//! use sph_core::{DsmcIs, DsmcIsConfig, Scheme, SmithConfig};
//! let cfg = DsmcIsConfig::from_smith(&SmithConfig::paper_exact()).unwrap();
//! let mut c = DsmcIs::<f32, 4>::new(&cfg).unwrap();
//! assert!(c.step(1.0, 0.0) > 0.0);
//! ```

use crate::actuation::actuator::{Actuation, Actuator};
use crate::config::SmithConfig;
use crate::error::{finite, non_negative, positive, rt, Result};
use crate::filters::controller::{Pd, PdCoeffs, PdGains};
use crate::filters::zoh::DiscreteModel;
use crate::plant::Plant;
use crate::real::Real;
use crate::schemes::predictor::Predictor;
use crate::schemes::scheme::Scheme;
use crate::schemes::scheme_name::SchemeName;
use crate::schemes::smith_frame::{frame_accessors, FrameCoeffs, LawOutput, SmithFrame};
use crate::sensing::input::Sample;
use crate::tuning::h_gain;

/// The largest default switching gain `K_D`, V (the output limit is used up
/// to this, so that `δ = A0·K_D/p` stays finite for an unlimited output).
pub const DSMC_MAX_SWITCHING_GAIN_V: f64 = 1e12;
/// Default reaching pole `p` of the boundary layer, 1/s.
pub const DSMC_REACHING_POLE_PER_S: f64 = 0.05;

/// Configuration of DSMC-IS.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct DsmcIsConfig {
    /// The model inside the predictor (A0, B0 and the model delay L0).
    pub model: Plant,
    /// Sample time, s.
    pub ts_s: f64,
    /// Sliding-surface weight of `e`, `λ1`, 1/s (> 0).
    pub lambda1_per_s: f64,
    /// Sliding-surface weight of `∫e`, `λ0`, 1/s² (≥ 0).
    pub lambda0_per_s2: f64,
    /// Switching gain `K_D`, V (≥ 0).
    pub switching_gain_v: f64,
    /// Boundary-layer width `δ`, rad/s (> 0).
    pub boundary_rad_s: f64,
    /// Inner-loop PD `H_PD = Kc + Kd·s/(1 + T_d s)` on the model error
    /// (`kp` = Kc > 0, V/rad; `kd`, V·s/rad; `tf_s` = T_d, s).
    pub compensator: PdGains,
    /// Output limit of [`Scheme::step`], V.
    pub output_limit_v: f64,
}

impl DsmcIsConfig {
    /// Validated configuration.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        model: Plant,
        ts_s: f64,
        lambda1_per_s: f64,
        lambda0_per_s2: f64,
        switching_gain_v: f64,
        boundary_rad_s: f64,
        compensator: PdGains,
        output_limit_v: f64,
    ) -> Result<Self> {
        let model = model.validated()?;
        positive("ts_s", ts_s)?;
        positive("lambda1_per_s", lambda1_per_s)?;
        non_negative("lambda0_per_s2", lambda0_per_s2)?;
        non_negative("switching_gain_v", switching_gain_v)?;
        positive("boundary_rad_s", boundary_rad_s)?;
        positive("kc", compensator.kp)?;
        finite("kd", compensator.kd)?;
        non_negative("td_s", compensator.tf_s)?;
        positive("output_limit_v", output_limit_v)?;
        Ok(DsmcIsConfig {
            model,
            ts_s,
            lambda1_per_s,
            lambda0_per_s2,
            switching_gain_v,
            boundary_rad_s,
            compensator,
            output_limit_v,
        })
    }

    /// This configuration, validated (as [`DsmcIsConfig::new`] validates).
    pub(crate) fn validated(&self) -> Result<Self> {
        Self::new(
            self.model,
            self.ts_s,
            self.lambda1_per_s,
            self.lambda0_per_s2,
            self.switching_gain_v,
            self.boundary_rad_s,
            self.compensator,
            self.output_limit_v,
        )
    }

    /// The tuning described in the module docs, from the model, Ts, C(s),
    /// λ (the inner PD's `T_d`) and limit of `c`. Needs `B0 > 0` and
    /// `L0 > 0`.
    pub fn from_smith(c: &SmithConfig) -> Result<Self> {
        let m = c.model.validated()?;
        positive("b", m.b)?;
        let l0 = positive("delay_s", m.delay_s)?;
        let kp = positive("kp", c.gains.kp)?;
        let limit = positive("output_limit_v", c.output_limit_v)?;
        let td = positive("lambda_s", c.lambda_s)?;
        let p = DSMC_REACHING_POLE_PER_S;
        // The whole output range, capped so that δ stays finite.
        let kd_switch = limit.min(DSMC_MAX_SWITCHING_GAIN_V);
        let delta = m.a * kd_switch / p;
        let lambda0 = m.a * kp;
        // Ki = (K_D/δ)·λ0 = p·Kp; Kc = Ki·L0/2.
        let kc = p * kp * l0 / 2.0;
        let compensator = PdGains {
            kp: kc,
            kd: h_gain(&m, kp, l0)?,
            tf_s: td,
        };
        Self::new(
            m,
            c.ts_s,
            m.b + m.a * c.gains.kd,
            lambda0,
            kd_switch,
            delta,
            compensator,
            c.output_limit_v,
        )
    }

    /// This configuration with the inner PD's derivative gain `Kd` set to
    /// `kd` (V·s/rad), the free parameter of the matched-robustness
    /// comparison.
    pub fn with_compensator_kd(mut self, kd: f64) -> Result<Self> {
        self.compensator.kd = kd;
        self.validated()
    }

    /// The reaching pole `p = A0·K_D/δ` of the boundary layer, 1/s.
    pub fn reaching_pole(&self) -> f64 {
        self.model.a * self.switching_gain_v / self.boundary_rad_s
    }

    /// The integral gain `Ki = (K_D/δ)·λ0` of the sliding-mode controller in
    /// its linear regime, V/(rad·s).
    pub fn integral_gain(&self) -> f64 {
        self.switching_gain_v / self.boundary_rad_s * self.lambda0_per_s2
    }

    /// The linear-regime step offset `y∞ − r = (A0/B0)·(L0 − Kc/Ki)` per volt
    /// of input disturbance, rad/V (the final-value theorem; see the module
    /// docs). Infinite when `Ki = 0` with `Kc > 0`.
    pub fn step_offset_per_v(&self) -> f64 {
        let m = &self.model;
        m.a / m.b * (m.delay_s - self.compensator.kp / self.integral_gain())
    }
}

/// DSMC-IS's run-time coefficients ([`DsmcIs::from_coeffs`]).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct DsmcIsCoeffs<T> {
    /// Predictor, output limit, jump limit.
    pub frame: FrameCoeffs<T>,
    /// `λ1`, 1/s.
    pub lambda1: T,
    /// `λ0`, 1/s².
    pub lambda0: T,
    /// `λ0/A0`, V/rad.
    pub c_e: T,
    /// `(B0 − λ1)/A0`, V·s/rad.
    pub c_w: T,
    /// Switching gain `K_D`, V.
    pub k_d: T,
    /// `1/δ`, s/rad.
    pub inv_delta: T,
    /// `Ts`, s.
    pub ts: T,
    /// `1/Ts`, 1/s.
    pub inv_ts: T,
    /// The inner PD `H_PD`.
    pub hpd: PdCoeffs<T>,
}

impl<T: Real> DsmcIsCoeffs<T> {
    /// The design of `config` (host).
    pub fn design(config: &DsmcIsConfig) -> Result<Self> {
        let c = config.validated()?;
        let m = DiscreteModel::new(c.model, c.ts_s)?;
        Self::of_model(&c, &m)
    }

    fn of_model(c: &DsmcIsConfig, m: &DiscreteModel) -> Result<Self> {
        let a = c.model.a;
        Ok(DsmcIsCoeffs {
            frame: FrameCoeffs::design(m, c.output_limit_v)?,
            lambda1: T::of(c.lambda1_per_s),
            lambda0: T::of(c.lambda0_per_s2),
            c_e: T::of(c.lambda0_per_s2 / a),
            c_w: T::of((c.model.b - c.lambda1_per_s) / a),
            k_d: T::of(c.switching_gain_v),
            inv_delta: T::of(1.0 / c.boundary_rad_s),
            ts: T::of(c.ts_s),
            inv_ts: T::of(1.0 / c.ts_s),
            hpd: PdCoeffs::design(c.compensator, c.ts_s)?,
        })
    }
}

/// DSMC-IS with a delay line of `N` samples; `D` the design record kept
/// (see [`SpH`](crate::SpH)).
#[derive(Debug, Clone, Copy)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct DsmcIs<T, const N: usize, D = DsmcIsConfig> {
    design: D,
    frame: SmithFrame<T, N>,
    lambda1: T,
    lambda0: T,
    c_e: T,
    c_w: T,
    k_d: T,
    inv_delta: T,
    ts: T,
    inv_ts: T,
    integral: T,
    prev_delta: T,
    hpd: Pd<T>,
}

impl<T: Real, const N: usize> DsmcIs<T, N> {
    /// Builds DSMC-IS (host).
    pub fn new(config: &DsmcIsConfig) -> Result<Self> {
        let c = config.validated()?;
        let m = FrameCoeffs::<T>::discretise(c.model, c.ts_s, N)?;
        DsmcIs::build(&DsmcIsCoeffs::of_model(&c, &m)?, c)
    }

    /// The configuration.
    pub fn config(&self) -> &DsmcIsConfig {
        &self.design
    }
}

impl<T: Real, const N: usize> DsmcIs<T, N, ()> {
    /// Builds DSMC-IS from its run-time coefficients (no `f64`; checked).
    pub fn from_coeffs(c: &DsmcIsCoeffs<T>) -> Result<Self> {
        DsmcIs::build(c, ())
    }
}

impl<T: Real, const N: usize, D> DsmcIs<T, N, D> {
    fn build(c: &DsmcIsCoeffs<T>, design: D) -> Result<Self> {
        Ok(DsmcIs {
            design,
            frame: SmithFrame::from_coeffs(&c.frame)?,
            lambda1: rt::positive("lambda1", c.lambda1)?,
            lambda0: rt::non_negative("lambda0", c.lambda0)?,
            c_e: rt::finite("c_e", c.c_e)?,
            c_w: rt::finite("c_w", c.c_w)?,
            k_d: rt::non_negative("k_d", c.k_d)?,
            inv_delta: rt::positive("inv_delta", c.inv_delta)?,
            ts: rt::positive("ts", c.ts)?,
            inv_ts: rt::positive("inv_ts", c.inv_ts)?,
            integral: T::ZERO,
            prev_delta: T::ZERO,
            hpd: Pd::from_coeffs(c.hpd)?,
        })
    }

    /// The run-time coefficients.
    pub fn coeffs(&self) -> DsmcIsCoeffs<T> {
        DsmcIsCoeffs {
            frame: self.frame.coeffs(),
            lambda1: self.lambda1,
            lambda0: self.lambda0,
            c_e: self.c_e,
            c_w: self.c_w,
            k_d: self.k_d,
            inv_delta: self.inv_delta,
            ts: self.ts,
            inv_ts: self.inv_ts,
            hpd: self.hpd.coeffs(),
        }
    }

    /// The predictor.
    pub fn predictor(&self) -> &Predictor<T, N> {
        &self.frame.predictor
    }
}

impl<T: Real, const N: usize, D: Copy> Scheme<T> for DsmcIs<T, N, D> {
    fn scheme_name(&self) -> SchemeName {
        SchemeName::DsmcIs
    }

    #[inline]
    fn step_sample<A: Actuator<T>>(&mut self, s: &Sample<T>, actuator: &mut A) -> Actuation<T> {
        let f = &mut self.frame;
        // 1. Model error and the inner PD on it.
        f.model_error_increment(s);
        let h = self.hpd.update(f.model_error_rad());
        // 2. Sliding surface on the Smith prediction x = y + δ:
        //    e = r − x = (r − y) − δ, Δx = Δy + Δδ (bounded quantities only).
        let delta = f.delta_rad();
        let e = s.error_rad - delta;
        let w = (s.measured_increment_rad + delta - self.prev_delta) * self.inv_ts;
        self.prev_delta = delta;
        self.integral += self.ts * e;
        let sigma = self.lambda1 * e + self.lambda0 * self.integral - w;
        let u_smc =
            self.c_e * e + self.c_w * w + self.k_d * (sigma * self.inv_delta).clamp_sym(T::ONE);
        // 3. u = u_SMC − H_PD·m; the models see all that reached the plant.
        //    In steady state u = −d: the load estimate is −u.
        let command = u_smc - h;
        let law = LawOutput {
            command_v: command,
            h_v: h,
            disturbance_estimate_v: -command,
        };
        f.actuate(s, law, actuator)
    }

    frame_accessors!();

    fn reset(&mut self) {
        self.frame.reset();
        self.integral = T::ZERO;
        self.prev_delta = T::ZERO;
        self.hpd.reset();
    }

    fn probe(&self) -> T {
        self.frame.probe() + self.integral.probe() + self.prev_delta.probe() + self.hpd.probe()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_tuning() {
        let c = DsmcIsConfig::from_smith(&SmithConfig::paper_exact()).unwrap();
        let (a, b, l0) = (1631.32, 19.97, 0.0539);
        let kp = b * b / (4.0 * a);
        assert!((c.lambda1_per_s - b).abs() < 1e-12);
        assert!((c.lambda0_per_s2 - b * b / 4.0).abs() < 1e-9);
        assert!((c.reaching_pole() - DSMC_REACHING_POLE_PER_S).abs() < 1e-12);
        assert!((c.switching_gain_v - 8.7).abs() < 1e-12);
        // Ki = p·Kp, Kc = Ki·L0/2, Kd = SP-H's k, T_d = λ.
        assert!((c.integral_gain() - 0.05 * kp).abs() < 1e-15);
        assert!((c.compensator.kp - 0.05 * kp * l0 / 2.0).abs() < 1e-15);
        assert!((c.compensator.kd - (kp * l0 + b / a)).abs() < 1e-12);
        assert!((c.compensator.tf_s - 0.05).abs() < 1e-15);
        // Offset half of SP+PI's (A/B)·L0.
        assert!((c.step_offset_per_v() - a / b * l0 / 2.0).abs() < 1e-9);
        let mut bad = c;
        bad.boundary_rad_s = 0.0;
        assert!(DsmcIs::<f64, 4>::new(&bad).is_err());
        assert!(c.with_compensator_kd(f64::NAN).is_err());
        let mut no_delay = SmithConfig::paper_exact();
        no_delay.model.delay_s = 0.0;
        assert!(DsmcIsConfig::from_smith(&no_delay).is_err());
        // An unlimited output: K_D capped, δ finite, p unchanged.
        let mut open = SmithConfig::paper_exact();
        open.output_limit_v = 1e308;
        let u = DsmcIsConfig::from_smith(&open).unwrap();
        assert_eq!(u.switching_gain_v, DSMC_MAX_SWITCHING_GAIN_V);
        assert!(u.boundary_rad_s.is_finite());
        assert!((u.reaching_pole() - DSMC_REACHING_POLE_PER_S).abs() < 1e-12);
        assert!((u.step_offset_per_v() - c.step_offset_per_v()).abs() < 1e-12);
    }
}
