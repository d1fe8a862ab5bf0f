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
//! ```
//! use sph_core::{SpH, SmithConfig, Scheme};
//! let mut c = SpH::<f64, 4>::new(&SmithConfig::paper_exact()).unwrap();
//! let v = c.step(3.14159, 0.0);
//! assert!((v - 0.0611164 * 3.14159).abs() < 1e-6); // first sample: Kp·e
//! ```

use crate::actuator::{Actuation, Actuator};
use crate::any::SchemeName;
use crate::compensator::HFilter;
use crate::config::SmithConfig;
use crate::controller::Pd;
use crate::error::Result;
use crate::frame::{frame_accessors, LawOutput, SmithFrame};
use crate::input::Sample;
use crate::predictor::Predictor;
use crate::real::Real;
use crate::scheme::Scheme;
use crate::tuning::{disturbance_scale, h_gain};

/// SP-H with a delay line of `N` samples (`⌈L0/Ts⌉ ≤ N`).
#[derive(Debug, Clone, Copy)]
pub struct SpH<T, const N: usize> {
    config: SmithConfig,
    frame: SmithFrame<T, N>,
    c: Pd<T>,
    h: HFilter<T>,
    /// `d̂ = scale·h`, scale = `1/(1 + Kp·A0·L0/B0)`.
    d_scale: T,
}

impl<T: Real, const N: usize> SpH<T, N> {
    /// Builds SP-H from `config`; `k` of H comes from the delay the
    /// predictor really implements.
    pub fn new(config: &SmithConfig) -> Result<Self> {
        let frame = SmithFrame::new(config.model, config.ts_s, config.output_limit_v)?;
        let l0 = frame.predictor.model_delay_s();
        let mut hd = config.h_design()?;
        hd.k = h_gain(&config.model, config.gains.kp, l0)?;
        Ok(SpH {
            config: *config,
            frame,
            c: Pd::new(config.gains, config.ts_s)?,
            h: HFilter::new(hd, config.ts_s)?,
            d_scale: T::of(disturbance_scale(&config.model, config.gains.kp, l0)),
        })
    }

    /// The configuration it was built from.
    pub fn config(&self) -> &SmithConfig {
        &self.config
    }

    /// The discrete H(z).
    pub fn h_filter(&self) -> &HFilter<T> {
        &self.h
    }

    /// The predictor.
    pub fn predictor(&self) -> &Predictor<T, N> {
        &self.frame.predictor
    }

    /// Bumpless start on a known constant load: models, H and d̂ set to the
    /// steady state of a constant input disturbance `disturbance_v` (V), and
    /// the tracker to the current reference and position (rad).
    pub fn start_at(&mut self, reference_rad: T, measured_rad: T, disturbance_v: f64) {
        self.reset();
        self.frame.predictor.settle_at(-disturbance_v);
        let scale = self.d_scale.to_f64();
        if scale > 0.0 {
            self.h.set_output(T::of(disturbance_v / scale));
        }
        self.frame.tracker.start_at(reference_rad, measured_rad);
    }
}

impl<T: Real, const N: usize> Scheme<T> for SpH<T, N> {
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

    fn is_finite(&self) -> bool {
        (self.frame.probe() + self.c.probe() + self.h.probe()) == T::ZERO
    }
}
