//! The standard Smith predictor (paper eq. 14–17; Fig. 4 in black):
//! `u = C(s)·(r − ŷ − m)`, `m = y − ŷ_L`. Under a step input disturbance d
//! on an integrating plant it leaves the offset `d·(1/Kp + A0·L0/B0)`
//! (case 2b of Section 5.1) — the reason SP-H exists.
//!
//! Follows the source (the paper's eq. 14–17) entirely; it has no free
//! parameter in the comparison (C = Kp is the paper's, shared by every
//! scheme).

use crate::actuation::actuator::{Actuation, Actuator};
use crate::config::SmithConfig;
use crate::error::Result;
use crate::filters::controller::{Pd, PdCoeffs};
use crate::filters::zoh::DiscreteModel;
use crate::real::Real;
use crate::schemes::predictor::Predictor;
use crate::schemes::scheme::Scheme;
use crate::schemes::scheme_name::SchemeName;
use crate::schemes::smith_frame::{frame_accessors, FrameCoeffs, LawOutput, SmithFrame};
use crate::sensing::input::Sample;

/// The standard SP's run-time coefficients ([`Sp::from_coeffs`]).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct SpCoeffs<T> {
    /// Predictor, output limit, jump limit.
    pub frame: FrameCoeffs<T>,
    /// C(z).
    pub c: PdCoeffs<T>,
}

impl<T: Real> SpCoeffs<T> {
    /// The design of `config` (host; λ and the H method are ignored).
    pub fn design(config: &SmithConfig) -> Result<Self> {
        let m = DiscreteModel::new(config.model, config.ts_s)?;
        Self::of_model(config, &m)
    }

    fn of_model(config: &SmithConfig, m: &DiscreteModel) -> Result<Self> {
        Ok(SpCoeffs {
            frame: FrameCoeffs::design(m, config.output_limit_v)?,
            c: PdCoeffs::design(config.gains, config.ts_s)?,
        })
    }
}

/// Standard SP with a delay line of `N` samples; `D` the design record
/// kept (see [`SpH`](crate::SpH)).
#[derive(Debug, Clone, Copy)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Sp<T, const N: usize, D = SmithConfig> {
    design: D,
    frame: SmithFrame<T, N>,
    c: Pd<T>,
}

impl<T: Real, const N: usize> Sp<T, N> {
    /// Builds the SP from `config` (host; λ and the H method are ignored).
    pub fn new(config: &SmithConfig) -> Result<Self> {
        let m = FrameCoeffs::<T>::discretise(config.model, config.ts_s, N)?;
        Sp::build(&SpCoeffs::of_model(config, &m)?, *config)
    }

    /// The configuration it was built from.
    pub fn config(&self) -> &SmithConfig {
        &self.design
    }
}

impl<T: Real, const N: usize> Sp<T, N, ()> {
    /// Builds the SP from its run-time coefficients (no `f64`; checked).
    pub fn from_coeffs(c: &SpCoeffs<T>) -> Result<Self> {
        Sp::build(c, ())
    }
}

impl<T: Real, const N: usize, D> Sp<T, N, D> {
    fn build(c: &SpCoeffs<T>, design: D) -> Result<Self> {
        Ok(Sp {
            design,
            frame: SmithFrame::from_coeffs(&c.frame)?,
            c: Pd::from_coeffs(c.c)?,
        })
    }

    /// The run-time coefficients.
    pub fn coeffs(&self) -> SpCoeffs<T> {
        SpCoeffs {
            frame: self.frame.coeffs(),
            c: self.c.coeffs(),
        }
    }

    /// The predictor.
    pub fn predictor(&self) -> &Predictor<T, N> {
        &self.frame.predictor
    }
}

impl<T: Real, const N: usize, D: Copy> Scheme<T> for Sp<T, N, D> {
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

    fn probe(&self) -> T {
        self.frame.probe() + self.c.probe()
    }
}
