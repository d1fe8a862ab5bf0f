//! Design of a Smith-predictor scheme: the model inside the predictor, the
//! sample time, C(s), H(s) and the output limit; and the two presets.
//!
//! - [`SmithConfig::exact`] (the default): the model delay is the plant's
//!   delay, exactly (0.0539 s = 2.156 samples at 25 ms), fractional part by
//!   the modified z-transform; `k` of H computed from it.
//! - [`SmithConfig::paper`]: reproduces eq. 37's printed numbers, which imply
//!   a 2-sample (0.05 s) model delay: `C = 0.0611`, `H = 0.01529·s/(0.05s+1)`.

use crate::error::{positive, Result};
use crate::filters::compensator::{HDesign, HDiscretisation};
use crate::filters::controller::PdGains;
use crate::plant::Plant;
use crate::tuning::{h_gain, pd_from_poles, Poles};

/// Saturation measured on the paper's motors, V (Section 4.2).
pub const PAPER_SATURATION_V: f64 = 8.7;
/// The paper's sample time, s.
pub const PAPER_TS_S: f64 = 0.025;
/// The paper's H(s) time constant λ, s (eq. 37).
pub const PAPER_LAMBDA_S: f64 = 0.05;

/// Everything a Smith-predictor scheme needs to be built.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct SmithConfig {
    /// The model inside the predictor (A0, B0 and the model delay L0).
    pub model: Plant,
    /// Sample time, s.
    pub ts_s: f64,
    /// Main controller C(s).
    pub gains: PdGains,
    /// H(s) time constant λ, s (SP-H only).
    pub lambda_s: f64,
    /// H(s) discretisation (SP-H only).
    pub h_method: HDiscretisation,
    /// Output limit of [`crate::Scheme::step`], V.
    pub output_limit_v: f64,
}

impl SmithConfig {
    /// Paper tuning for `model` at `ts_s`: double pole at `−B0/2` (P
    /// controller), λ = 0.05 s, Tustin H, ±8.7 V.
    pub fn exact(model: Plant, ts_s: f64) -> Result<Self> {
        positive("ts_s", ts_s)?;
        let model = model.validated()?;
        Ok(SmithConfig {
            model,
            ts_s,
            gains: pd_from_poles(&model, Poles::paper_default(&model), 0.0)?,
            lambda_s: PAPER_LAMBDA_S,
            h_method: HDiscretisation::Tustin,
            output_limit_v: PAPER_SATURATION_V,
        })
    }

    /// The default: Table 1's plant with its exact 0.0539 s delay, Ts = 25 ms.
    pub fn paper_exact() -> Self {
        // Table 1 values are valid by construction.
        SmithConfig {
            model: Plant::paper(),
            ts_s: PAPER_TS_S,
            gains: PdGains::p(Plant::paper().b * Plant::paper().b / (4.0 * Plant::paper().a)),
            lambda_s: PAPER_LAMBDA_S,
            h_method: HDiscretisation::Tustin,
            output_limit_v: PAPER_SATURATION_V,
        }
    }

    /// The `paper` preset: as [`paper_exact`](Self::paper_exact) but with the
    /// 2-sample model delay that eq. 37's printed H implies.
    pub fn paper() -> Self {
        let mut c = Self::paper_exact();
        c.model.delay_s = 2.0 * PAPER_TS_S;
        c
    }

    /// Replaces C(s) by the PD placing `poles` (eq. 28), derivative filter `tf_s`.
    pub fn with_poles(mut self, poles: Poles, tf_s: f64) -> Result<Self> {
        self.gains = pd_from_poles(&self.model, poles, tf_s)?;
        Ok(self)
    }

    /// H(s) as designed by eq. 36 for this configuration's model delay.
    pub fn h_design(&self) -> Result<HDesign> {
        Ok(HDesign {
            k: h_gain(&self.model, self.gains.kp, self.model.delay_s)?,
            lambda_s: self.lambda_s,
            method: self.h_method,
        })
    }
}

impl Default for SmithConfig {
    fn default() -> Self {
        Self::paper_exact()
    }
}
