//! sp-pid, the scheme of the paper's ref. \[12\] (Mérida-Calvo et al., Machines
//! 2023), for comparison: **PID + prefilter + standard Smith predictor +
//! antiwindup** (Section 7.3). Its internals are not printed in the paper
//! paper; this follows the reconstruction in docs/comparison-schemes.md:
//!
//! - PID `C = Kp + Ki/s + Kd·s/(1 + Tf·s)` by pole placement, closed loop
//!   `(s+a)²(s+b)²`, `a = B0/2`, `b = 1/(2Tf)`; default `Tf = 1/B0`, the
//!   quadruple pole at `−B0/2` ([`crate::pid_pole_placement`]).
//! - Prefilter `F(s) = a²·Tf·(s+b)²/(A0·N_C(s))` (N_C the PID numerator),
//!   cancelling the PID zeros and the poles at `−b`: the set-point response
//!   is `a²/(s+a)²·e^(−L0 s)`, as SP-H's.
//! - Anti-windup by back-calculation, `Tt = √(Ti·Td)`; the command is
//!   limited to `±(V_sat − V_f^K)` before the friction compensator.
//! - Under a step input disturbance d it leaves `d·A0·L0/B0`, whatever the
//!   PID gains (docs/comparison-schemes.md; the paper's case 2b).
//!
//! Discretisation: integrator by forward accumulation (`I += Ki·Ts·e`),
//! filtered derivative by backward Euler, prefilter by Tustin.
//!
//! **Bounded arithmetic.** The law never uses an absolute angle: the
//! prefiltered error is `F·r − y = e + (F − 1)·r`, and `(F − 1)·r` (the
//! prefilter's lag, bounded by the reference's speed) is computed as one
//! stable filter `(F − 1)/(1 − z⁻¹)` (Tustin, the `z = 1` factor removed
//! exactly, [`crate::tustin_over_difference`]) driven by the reference's
//! increments. At the first sample after construction or a reset the
//! filter is driven by the error `e` instead (the error enters as a
//! reference step, as a prefilter starting at rest from `r = y` would see
//! it): from rest that is the original set-point response, and a
//! re-initialisation after a fault at a non-zero reference starts from the
//! error the robot has, without a bump. A re-synchronised sample (zero
//! increments) leaves the filter's state as it was.
//!
//! **What follows the source and what is reconstructed.** From the paper
//! (§7.3) and the stored abstract of ref. \[12\]: PID + prefilter + SP +
//! antiwindup + the Coulomb compensator (zero inside the band), and the
//! set-point response equal to SP-H's. Reconstructed: the PID's form, its
//! pole placement, the prefilter's exact form and the back-calculation
//! anti-windup. It has no free parameter in the comparison: the pole
//! placement fixes every gain from the model.

use crate::actuation::actuator::{Actuation, Actuator};
use crate::config::{PAPER_SATURATION_V, PAPER_TS_S};
use crate::error::{positive, rt, Result};
use crate::filters::biquad::BiquadCoeffs;
use crate::filters::controller::{Pd, PdCoeffs, PdGains};
use crate::filters::iir::{tustin_over_difference, Iir3, Iir3Coeffs};
use crate::filters::zoh::DiscreteModel;
use crate::plant::Plant;
use crate::real::Real;
use crate::schemes::scheme::Scheme;
use crate::schemes::scheme_name::SchemeName;
use crate::schemes::smith_frame::{frame_accessors, FrameCoeffs, LawOutput, SmithFrame};
use crate::sensing::input::Sample;
use crate::tuning::{pid_pole_placement, PidGains};

/// Configuration of sp-pid.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct SpPidConfig {
    /// The model inside the predictor (with its delay).
    pub model: Plant,
    /// Sample time, s.
    pub ts_s: f64,
    /// PID gains.
    pub gains: PidGains,
    /// Dominant double pole kept by the prefilter, 1/s (< 0).
    pub pole_rad_s: f64,
    /// Back-calculation time constant `Tt`, s.
    pub tracking_time_s: f64,
    /// Command limit before the friction compensator, V (`V_sat − V_f^K`).
    pub command_limit_v: f64,
}

impl SpPidConfig {
    /// Pole placement for `model` at `ts_s`: quadruple pole at `−B0/2`,
    /// `Tt = √(Ti·Td)`, command limit `8.7 − 0.2898 V`.
    pub fn exact(model: Plant, ts_s: f64) -> Result<Self> {
        let model = model.validated()?;
        positive("ts_s", ts_s)?;
        let (pole, tf_s) = Self::placement(&model, None, None)?;
        let gains = pid_pole_placement(&model, pole, tf_s)?;
        Ok(SpPidConfig {
            model,
            ts_s,
            gains,
            pole_rad_s: pole,
            tracking_time_s: Self::default_tracking_time_s(&gains, ts_s),
            command_limit_v: PAPER_SATURATION_V - 0.2898,
        })
    }

    /// The pole placement of [`exact`](Self::exact), either part given:
    /// `(pole_rad_s, tf_s)`, the dominant pole (1/s; default `−B0/2`) and
    /// the derivative filter time constant (s; default `1/B0`). A default
    /// needs `B0 > 0` (refused as `b` otherwise); given values are returned
    /// as they are ([`crate::pid_pole_placement`] checks them).
    pub fn placement(
        model: &Plant,
        pole_rad_s: Option<f64>,
        tf_s: Option<f64>,
    ) -> Result<(f64, f64)> {
        let b = || positive("b", model.b);
        let pole = match pole_rad_s {
            Some(p) => p,
            None => -b()? / 2.0,
        };
        let tf_s = match tf_s {
            Some(t) => t,
            None => 1.0 / b()?,
        };
        Ok((pole, tf_s))
    }

    /// The back-calculation rule of [`exact`](Self::exact): `Tt = √(Ti·Td)`
    /// with `Ti = Kp/Ki`, `Td = Kd/Kp`, at least `ts_s`; s.
    pub fn default_tracking_time_s(gains: &PidGains, ts_s: f64) -> f64 {
        let ti = gains.kp / gains.ki;
        let td = gains.kd / gains.kp;
        libm::sqrt((ti * td).abs()).max(ts_s)
    }

    /// Table 1's plant at 25 ms.
    pub fn paper_exact() -> Result<Self> {
        Self::exact(Plant::paper(), PAPER_TS_S)
    }

    /// The prefilter `F(s)` as `(num, den)` coefficient triples (s², s, 1).
    pub fn prefilter(&self) -> ([f64; 3], [f64; 3]) {
        let g = &self.gains;
        let a = -self.pole_rad_s;
        let b = 1.0 / (2.0 * g.tf_s);
        let k = a * a * g.tf_s;
        let am = self.model.a;
        (
            [k, 2.0 * k * b, k * b * b],
            [
                am * (g.kp * g.tf_s + g.kd),
                am * (g.kp + g.ki * g.tf_s),
                am * g.ki,
            ],
        )
    }
}

/// sp-pid's run-time coefficients ([`SpPid::from_coeffs`]).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct SpPidCoeffs<T> {
    /// Predictor, command limit (the frame's limit), jump limit.
    pub frame: FrameCoeffs<T>,
    /// The PD part of the PID.
    pub pd: PdCoeffs<T>,
    /// `Ki·Ts`, V/rad.
    pub ki_ts: T,
    /// Back-calculation gain `Ts/Tt`.
    pub aw: T,
    /// The prefilter's lag `(F(z) − 1)/(1 − z⁻¹)`, driven by reference
    /// increments.
    pub prefilter: Iir3Coeffs<T>,
}

impl<T: Real> SpPidCoeffs<T> {
    /// The design of `config` (host).
    pub fn design(config: &SpPidConfig) -> Result<Self> {
        let m = DiscreteModel::new(config.model, config.ts_s)?;
        Self::of_model(config, &m)
    }

    fn of_model(config: &SpPidConfig, m: &DiscreteModel) -> Result<Self> {
        let g = config.gains;
        let (num, den) = config.prefilter();
        // F(z) itself is checked as before (its denominator must be usable).
        BiquadCoeffs::<f64>::tustin(num, den, config.ts_s)?;
        // (F − 1)(s) in ascending powers of s: (num − den)/den, its zero at
        // s = 0 exact (F(0) = 1, as the prefilter's design requires).
        let lag_num = [0.0, num[1] - den[1], num[0] - den[0], 0.0];
        let lag_den = [den[2], den[1], den[0], 0.0];
        let (lb, la) = tustin_over_difference(&lag_num, &lag_den, config.ts_s)?;
        let tt = positive("tracking_time_s", config.tracking_time_s)?;
        Ok(SpPidCoeffs {
            frame: FrameCoeffs::design(m, config.command_limit_v)?,
            pd: PdCoeffs::design(
                PdGains {
                    kp: g.kp,
                    kd: g.kd,
                    tf_s: g.tf_s,
                },
                config.ts_s,
            )?,
            ki_ts: T::of(positive("ki", g.ki)? * config.ts_s),
            aw: T::of(config.ts_s / tt),
            prefilter: Iir3Coeffs::of_f64(lb, la)?,
        })
    }
}

/// sp-pid with a delay line of `N` samples; `D` the design
/// record kept (see [`SpH`](crate::SpH)).
#[derive(Debug, Clone, Copy)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct SpPid<T, const N: usize, D = SpPidConfig> {
    design: D,
    /// The frame; its limit is the command limit.
    frame: SmithFrame<T, N>,
    pd: Pd<T>,
    ki_ts: T,
    aw: T,
    integral: T,
    prefilter: Iir3<T>,
    started: bool,
}

impl<T: Real, const N: usize> SpPid<T, N> {
    /// Builds the scheme (host).
    pub fn new(config: &SpPidConfig) -> Result<Self> {
        let m = FrameCoeffs::<T>::discretise(config.model, config.ts_s, N)?;
        SpPid::build(&SpPidCoeffs::of_model(config, &m)?, *config)
    }

    /// The configuration.
    pub fn config(&self) -> &SpPidConfig {
        &self.design
    }
}

impl<T: Real, const N: usize> SpPid<T, N, ()> {
    /// Builds the scheme from its run-time coefficients (no `f64`; checked).
    pub fn from_coeffs(c: &SpPidCoeffs<T>) -> Result<Self> {
        SpPid::build(c, ())
    }
}

impl<T: Real, const N: usize, D> SpPid<T, N, D> {
    fn build(c: &SpPidCoeffs<T>, design: D) -> Result<Self> {
        Ok(SpPid {
            design,
            frame: SmithFrame::from_coeffs(&c.frame)?,
            pd: Pd::from_coeffs(c.pd)?,
            ki_ts: rt::positive("ki_ts", c.ki_ts)?,
            aw: rt::non_negative("aw", c.aw)?,
            integral: T::ZERO,
            prefilter: Iir3::from_coeffs(c.prefilter)?,
            started: false,
        })
    }

    /// The predictor.
    pub fn predictor(&self) -> &crate::Predictor<T, N> {
        &self.frame.predictor
    }

    /// The run-time coefficients.
    pub fn coeffs(&self) -> SpPidCoeffs<T> {
        SpPidCoeffs {
            frame: self.frame.coeffs(),
            pd: self.pd.coeffs(),
            ki_ts: self.ki_ts,
            aw: self.aw,
            prefilter: self.prefilter.coeffs(),
        }
    }
}

impl<T: Real, const N: usize, D: Copy> Scheme<T> for SpPid<T, N, D> {
    fn scheme_name(&self) -> SchemeName {
        SchemeName::SpPid
    }

    #[inline]
    fn step_sample<A: Actuator<T>>(&mut self, s: &Sample<T>, actuator: &mut A) -> Actuation<T> {
        let f = &mut self.frame;
        f.model_error_increment(s);
        // Prefiltered error F·r − y = e + (F − 1)·r, the lag from the
        // reference increments (the error itself at the first sample);
        // the PID sees F·r − (ŷ + m) = F·r − y − δ.
        let input = if self.started {
            s.reference_increment_rad
        } else {
            s.error_rad
        };
        self.started = true;
        let lag = self.prefilter.update(input);
        let e = s.error_rad + lag - f.delta_rad();
        self.integral += self.ki_ts * e;
        let pid = self.pd.update(e) + self.integral;
        let command = f.limit.apply(pid);
        let law = LawOutput {
            command_v: command,
            h_v: T::ZERO,
            disturbance_estimate_v: -self.integral,
        };
        let act = f.actuate(s, law, actuator);
        // Back-calculation: bleed the integrator by what did not reach the plant.
        self.integral += self.aw * (act.linear_v - pid);
        act
    }

    frame_accessors!();

    fn reset(&mut self) {
        self.frame.reset();
        self.pd.reset();
        self.integral = T::ZERO;
        self.prefilter.reset();
        self.started = false;
    }

    fn probe(&self) -> T {
        self.frame.probe() + self.pd.probe() + self.integral.probe() + self.prefilter.probe()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::Reason;

    #[test]
    fn the_placement_defaults_are_minus_half_b_and_one_over_b() {
        let p = Plant::paper();
        assert_eq!(
            SpPidConfig::placement(&p, None, None),
            Ok((-p.b / 2.0, 1.0 / p.b))
        );
        assert_eq!(
            SpPidConfig::placement(&p, Some(-3.0), None),
            Ok((-3.0, 1.0 / p.b))
        );
        assert_eq!(
            SpPidConfig::placement(&p, None, Some(0.2)),
            Ok((-p.b / 2.0, 0.2))
        );
        // `exact` places the quadruple pole at −B/2 with Tf = 1/B.
        let c = SpPidConfig::exact(p, PAPER_TS_S).unwrap();
        assert_eq!(c.pole_rad_s, -p.b / 2.0);
        assert_eq!(c.gains.tf_s, 1.0 / p.b);
    }

    #[test]
    fn a_default_without_damping_is_refused_as_b() {
        let p = Plant::new(1000.0, 0.0, 0.05).unwrap();
        for (pole, tf) in [(None, None), (Some(-1.0), None), (None, Some(0.5))] {
            let e = SpPidConfig::placement(&p, pole, tf).unwrap_err();
            assert_eq!(
                (e.param, e.reason, e.value),
                ("b", Reason::NotPositive, 0.0)
            );
        }
        assert_eq!(
            SpPidConfig::placement(&p, Some(-1.0), Some(0.5)),
            Ok((-1.0, 0.5))
        );
    }
}
