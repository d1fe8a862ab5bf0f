//! **SP-H**: the Smith predictor with the extra feedback `H(s) = k·s/(1+λs)`
//! on the model error (paper Fig. 4, eq. 18–36). This file is the whole
//! control law; read [`SpH::step_sample`] top to bottom.
//!
//! ```text
//! u = C(s)·(r − ŷ − m) − H(s)·m,      m = y − ŷ_L,
//! ŷ = Ĝ0·u_lin,  ŷ_L = Ĝ0·e^(−L0 s)·u_lin
//! ```
//! where `u_lin` is the linear-equivalent voltage that really reached the
//! plant. With `k = Kp·L0 + B0/A0` the steady-state error under a constant
//! input disturbance is zero, with a P/PD C(s): no integrator, no antiwindup
//! (docs/h-discretisation.md).
//!
//! **Host and target.** [`SpH::new`] designs the controller from a
//! [`SmithConfig`] in `f64` (host); [`SpHCoeffs::design`] gives the same
//! design as a plain record of run-time coefficients, which
//! [`SpH::from_coeffs`] turns into the controller with no `f64`, no
//! division and no libm (target). Both run the same step.
//!
//! ```
//! use sph_core::{SpH, SpHCoeffs, SmithConfig, Scheme};
//! let mut c = SpH::<f64, 4>::new(&SmithConfig::paper_exact()).unwrap();
//! let v = c.step(3.14159, 0.0);
//! assert!((v - 0.0611164 * 3.14159).abs() < 1e-6); // first sample: Kp·e
//! // The same controller from its coefficient record:
//! let k = SpHCoeffs::<f32>::design(&SmithConfig::paper_exact()).unwrap();
//! let mut t = SpH::<f32, 4, ()>::from_coeffs(&k).unwrap();
//! assert!((t.step(3.14159, 0.0) as f64 - v).abs() < 1e-6);
//! ```

use crate::actuation::actuator::{Actuation, Actuator};
use crate::config::SmithConfig;
use crate::error::{rt, Result};
use crate::filters::compensator::{HCoeffs, HDesign, HFilter};
use crate::filters::controller::{Pd, PdCoeffs};
use crate::filters::zoh::DiscreteModel;
use crate::real::Real;
use crate::schemes::predictor::Predictor;
use crate::schemes::scheme::Scheme;
use crate::schemes::scheme_name::SchemeName;
use crate::schemes::smith_frame::{frame_accessors, FrameCoeffs, LawOutput, SmithFrame};
use crate::sensing::input::Sample;
use crate::tuning::{disturbance_scale, h_gain};

/// SP-H's run-time coefficients: everything [`SpH::from_coeffs`] needs.
/// Plain data: a `const` of this type is a complete controller design.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct SpHCoeffs<T> {
    /// Predictor, output limit, jump limit.
    pub frame: FrameCoeffs<T>,
    /// C(z).
    pub c: PdCoeffs<T>,
    /// H(z).
    pub h: HCoeffs<T>,
    /// `d̂ = d_scale·h`, `d_scale = 1/(1 + Kp·A0·L0/B0)` (0 when `B0 = 0`).
    pub d_scale: T,
}

impl<T: Real> SpHCoeffs<T> {
    /// The design of `config` (host, `f64`): `k` of H from the delay the
    /// predictor really implements.
    pub fn design(config: &SmithConfig) -> Result<Self> {
        let m = DiscreteModel::new(config.model, config.ts_s)?;
        Self::of_model(config, &m)
    }

    fn of_model(config: &SmithConfig, m: &DiscreteModel) -> Result<Self> {
        let l0 = m.delay_s();
        let mut hd = config.h_design()?;
        hd.k = h_gain(&config.model, config.gains.kp, l0)?;
        Ok(SpHCoeffs {
            frame: FrameCoeffs::design(m, config.output_limit_v)?,
            c: PdCoeffs::design(config.gains, config.ts_s)?,
            h: HCoeffs::design(&hd, config.ts_s)?,
            d_scale: T::of(disturbance_scale(&config.model, config.gains.kp, l0)),
        })
    }
}

/// SP-H with a delay line of `N` samples (`⌈L0/Ts⌉ ≤ N`).
///
/// `D` is the design record kept for the getters: the [`SmithConfig`] it
/// was designed from (the default, [`SpH::new`], host), or `()` when built
/// from a coefficient record ([`SpH::from_coeffs`], target).
#[derive(Debug, Clone, Copy)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct SpH<T, const N: usize, D = SmithConfig> {
    design: D,
    frame: SmithFrame<T, N>,
    c: Pd<T>,
    h: HFilter<T>,
    /// `d̂ = scale·h`, scale = `1/(1 + Kp·A0·L0/B0)`.
    d_scale: T,
}

impl<T: Real, const N: usize> SpH<T, N> {
    /// Builds SP-H from `config` (host); `k` of H comes from the delay the
    /// predictor really implements.
    pub fn new(config: &SmithConfig) -> Result<Self> {
        let m = FrameCoeffs::<T>::discretise(config.model, config.ts_s, N)?;
        SpH::build(&SpHCoeffs::of_model(config, &m)?, *config)
    }

    /// The configuration it was built from.
    pub fn config(&self) -> &SmithConfig {
        &self.design
    }

    /// H(s) as designed: `k` from the delay the predictor implements.
    pub fn h_design(&self) -> HDesign {
        let c = &self.design;
        HDesign {
            // Eq. 36 (the configuration was validated at construction).
            k: c.gains.kp * self.model_delay_s() + c.model.b / c.model.a,
            lambda_s: c.lambda_s,
            method: c.h_method,
        }
    }

    /// The delay the predictor implements, s.
    pub fn model_delay_s(&self) -> f64 {
        let c = &self.design;
        DiscreteModel::new(c.model, c.ts_s).map_or(c.model.delay_s, |m| m.delay_s())
    }

    /// Bumpless start on a known constant load: models, H and d̂ set to the
    /// steady state of a constant input disturbance `disturbance_v` (V), and
    /// the tracker to the current reference and position (rad).
    pub fn start_at(&mut self, reference_rad: T, measured_rad: T, disturbance_v: f64) {
        self.reset();
        if let Ok(m) = DiscreteModel::new(self.design.model, self.design.ts_s) {
            self.frame.predictor.settle_at(&m, -disturbance_v);
        }
        let scale = self.d_scale.to_f64();
        if scale > 0.0 {
            self.h.set_output(T::of(disturbance_v / scale));
        }
        self.frame.tracker.start_at(reference_rad, measured_rad);
    }

    /// The same controller without its design record, as
    /// [`SpH::from_coeffs`] builds it.
    pub fn without_design(self) -> SpH<T, N, ()> {
        SpH {
            design: (),
            frame: self.frame,
            c: self.c,
            h: self.h,
            d_scale: self.d_scale,
        }
    }
}

impl<T: Real, const N: usize> SpH<T, N, ()> {
    /// Builds SP-H from its run-time coefficients, with no `f64`, division
    /// or libm: for the target. The record is checked (finite values, a
    /// delay within the line, limits > 0, stable first-order poles).
    pub fn from_coeffs(c: &SpHCoeffs<T>) -> Result<Self> {
        SpH::build(c, ())
    }
}

impl<T: Real, const N: usize, D> SpH<T, N, D> {
    fn build(c: &SpHCoeffs<T>, design: D) -> Result<Self> {
        SmithFrame::<T, N>::from_coeffs(&c.frame)?;
        Pd::from_coeffs(c.c)?;
        HFilter::from_coeffs(c.h)?;
        rt::finite("d_scale", c.d_scale)?;
        Ok(Self::of_checked(c, design, c.c.b != T::ZERO))
    }

    /// From a record already checked, at rest; `has_d`: C has a
    /// derivative path (`c.b ≠ 0`).
    pub(crate) const fn of_checked(c: &SpHCoeffs<T>, design: D, has_d: bool) -> Self {
        SpH {
            design,
            frame: SmithFrame::of_checked(&c.frame),
            c: Pd::of_checked(c.c, has_d),
            h: HFilter::of_checked(c.h),
            d_scale: c.d_scale,
        }
    }

    /// The run-time coefficients (a record [`SpH::from_coeffs`] rebuilds
    /// this controller from).
    pub fn coeffs(&self) -> SpHCoeffs<T> {
        SpHCoeffs {
            frame: self.frame.coeffs(),
            c: self.c.coeffs(),
            h: self.h.coeffs(),
            d_scale: self.d_scale,
        }
    }

    /// The discrete H(z).
    pub fn h_filter(&self) -> &HFilter<T> {
        &self.h
    }

    /// The predictor.
    pub fn predictor(&self) -> &Predictor<T, N> {
        &self.frame.predictor
    }
}

impl<T: Real, const N: usize, D: Copy> Scheme<T> for SpH<T, N, D> {
    fn scheme_name(&self) -> SchemeName {
        SchemeName::SpH
    }

    #[inline]
    fn step_sample<A: Actuator<T>>(&mut self, s: &Sample<T>, actuator: &mut A) -> Actuation<T> {
        let f = &mut self.frame;
        // 1. Model error increment: Δm = Δy − Δŷ_L (the delayed model's last step).
        let dm = f.model_error_increment(s);
        // 2. Predicted error r − (ŷ + m) = (r − y) − (ŷ − ŷ_L).
        let predicted_error = s.error_rad - f.delta_rad();
        // 3. H on the model error, C on the predicted error.
        let h = self.h.update(dm);
        let command = self.c.update(predicted_error) - h;
        // 4. Disturbance estimate d̂ = h/(1 + Kp·A0·L0/B0).
        let d_hat = self.d_scale * h;
        // 5. Actuate, and drive the models with what really reached the plant.
        let law = LawOutput {
            command_v: command,
            h_v: h,
            disturbance_estimate_v: d_hat,
        };
        f.actuate(s, law, actuator)
    }

    frame_accessors!();

    fn reset(&mut self) {
        self.frame.reset();
        self.c.reset();
        self.h.set_output(T::ZERO);
    }

    fn probe(&self) -> T {
        self.frame.probe() + self.c.probe() + self.h.probe()
    }

    /// The command `V_r = C − h` and the frame's sum (model velocities,
    /// `δ`, model error), with the guard's applied and linear voltages. The
    /// command covers C's and H's states: a non-finite state, or input,
    /// makes it non-finite. The delay line needs no check: it holds only
    /// linear voltages the guard has checked.
    #[inline]
    fn step_sum(&self) -> T {
        self.frame.step_sum() + self.frame.signals().command_v
    }
}
