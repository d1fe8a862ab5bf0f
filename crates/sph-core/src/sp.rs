//! The standard Smith predictor (paper eq. 14–17; Fig. 4 in black):
//! `u = C(s)·(r − ŷ − m)`, `m = y − ŷ_L`. Under a step input disturbance d
//! on an integrating plant it leaves the offset `d·(1/Kp + A0·L0/B0)`
//! (case 2b of Section 5.1) — the reason SP-H exists.

use crate::actuator::{Actuation, Actuator};
use crate::any::SchemeName;
use crate::config::SmithConfig;
use crate::controller::Pd;
use crate::error::Result;
use crate::frame::{frame_accessors, LawOutput, SmithFrame};
use crate::input::Sample;
use crate::predictor::Predictor;
use crate::real::Real;
use crate::scheme::Scheme;

/// Standard SP with a delay line of `N` samples.
#[derive(Debug, Clone, Copy)]
pub struct Sp<T, const N: usize> {
    config: SmithConfig,
    frame: SmithFrame<T, N>,
    c: Pd<T>,
}

impl<T: Real, const N: usize> Sp<T, N> {
    /// Builds the SP from `config` (λ and the H method are ignored).
    pub fn new(config: &SmithConfig) -> Result<Self> {
        Ok(Sp {
            config: *config,
            frame: SmithFrame::new(config.model, config.ts_s, config.output_limit_v)?,
            c: Pd::new(config.gains, config.ts_s)?,
        })
    }

    /// The configuration it was built from.
    pub fn config(&self) -> &SmithConfig {
        &self.config
    }

    /// The predictor.
    pub fn predictor(&self) -> &Predictor<T, N> {
        &self.frame.predictor
    }
}

impl<T: Real, const N: usize> Scheme<T> for Sp<T, N> {
    fn scheme_name(&self) -> SchemeName {
        SchemeName::Sp
    }

    #[inline]
    fn step_sample<A: Actuator<T>>(&mut self, s: &Sample<T>, actuator: &mut A) -> Actuation<T> {
        let f = &mut self.frame;
        f.model_error_increment(s);
        // C on the predicted error r − (ŷ + m) = (r − y) − δ.
        let command = self.c.update(s.error_rad - f.delta_rad());
        let law = LawOutput {
            command_v: command,
            h_v: T::ZERO,
            disturbance_estimate_v: T::ZERO,
        };
        f.actuate(s, law, actuator)
    }

    frame_accessors!();

    fn reset(&mut self) {
        self.frame.reset();
        self.c.reset();
    }

    fn is_finite(&self) -> bool {
        (self.frame.probe() + self.c.probe()) == T::ZERO
    }
}
