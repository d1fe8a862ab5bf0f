//! What a scheme reports about its last step: [`Signals`], and the names of
//! its fields ([`SignalName`]), the keys of the logs and of the Python dicts.

use crate::real::Real;
use crate::registry;

/// Internal signals of the last step, for logging and analysis.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Signals<T> {
    /// Reference θ*, rad.
    pub reference_rad: T,
    /// Measured θ, rad.
    pub measured_rad: T,
    /// Predicted delay-free output `ŷ + m = θ + (ŷ − ŷ_L)`, rad.
    pub prediction_rad: T,
    /// Model error `m = θ − ŷ_L`, rad (accumulated from increments; it ramps
    /// by design under a constant disturbance).
    pub model_error_rad: T,
    /// Output of H (SP-H), or of the scheme's disturbance path, V.
    pub h_v: T,
    /// Linear command `V_r`, V.
    pub command_v: T,
    /// Applied voltage, V.
    pub applied_v: T,
    /// Linear-equivalent voltage fed to the models, V.
    pub linear_v: T,
    /// Estimated input disturbance `d̂`, V (plant driven by `u + d`; a climb gives `d̂ < 0`).
    pub disturbance_estimate_v: T,
}

registry! {
    /// The fields of [`Signals`], by the names the logs and Python use.
    pub enum SignalName as "signal" {
        /// [`Signals::reference_rad`].
        ReferenceRad => "reference_rad",
        /// [`Signals::measured_rad`].
        MeasuredRad => "measured_rad",
        /// [`Signals::prediction_rad`].
        PredictionRad => "prediction_rad",
        /// [`Signals::model_error_rad`].
        ModelErrorRad => "model_error_rad",
        /// [`Signals::h_v`].
        HV => "h_v",
        /// [`Signals::command_v`].
        CommandV => "command_v",
        /// [`Signals::applied_v`].
        AppliedV => "applied_v",
        /// [`Signals::linear_v`].
        LinearV => "linear_v",
        /// [`Signals::disturbance_estimate_v`].
        DisturbanceEstimateV => "disturbance_estimate_v",
    }
}

impl<T: crate::Real> Signals<T> {
    /// Every signal zero (the signals before the first step).
    pub(crate) const fn zero() -> Self {
        let z = T::ZERO;
        Signals {
            reference_rad: z,
            measured_rad: z,
            prediction_rad: z,
            model_error_rad: z,
            h_v: z,
            command_v: z,
            applied_v: z,
            linear_v: z,
            disturbance_estimate_v: z,
        }
    }
}

impl<T: Copy> Signals<T> {
    /// The signal called `name`.
    #[inline]
    pub fn get(&self, name: SignalName) -> T {
        match name {
            SignalName::ReferenceRad => self.reference_rad,
            SignalName::MeasuredRad => self.measured_rad,
            SignalName::PredictionRad => self.prediction_rad,
            SignalName::ModelErrorRad => self.model_error_rad,
            SignalName::HV => self.h_v,
            SignalName::CommandV => self.command_v,
            SignalName::AppliedV => self.applied_v,
            SignalName::LinearV => self.linear_v,
            SignalName::DisturbanceEstimateV => self.disturbance_estimate_v,
        }
    }

    /// Every signal, in the order of [`SignalName::ALL`].
    pub fn values(&self) -> [T; SignalName::ALL.len()] {
        SignalName::ALL.map(|n| self.get(n))
    }
}

impl<T: Real> Signals<T> {
    /// `0` if every signal is finite, NaN otherwise: the sum of each
    /// signal's own probe ([`Real::probe`], `x − x`), so one compare checks
    /// all nine and large finite signals never read as an overflow. The
    /// fault guard does not cover the signals (the model error is a
    /// diagnostic accumulator that can reach ±∞ for angles near the limit
    /// of `T`); this is the check for a caller that reports them.
    #[inline]
    pub fn probe(&self) -> T {
        self.reference_rad.probe()
            + self.measured_rad.probe()
            + self.prediction_rad.probe()
            + self.model_error_rad.probe()
            + self.h_v.probe()
            + self.command_v.probe()
            + self.applied_v.probe()
            + self.linear_v.probe()
            + self.disturbance_estimate_v.probe()
    }

    /// True if every signal is finite ([`Signals::probe`]).
    #[inline]
    pub fn is_finite(&self) -> bool {
        self.probe() == T::ZERO
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_follow_the_fields() {
        let s = Signals {
            reference_rad: 1.0,
            measured_rad: 2.0,
            prediction_rad: 3.0,
            model_error_rad: 4.0,
            h_v: 5.0,
            command_v: 6.0,
            applied_v: 7.0,
            linear_v: 8.0,
            disturbance_estimate_v: 9.0,
        };
        assert_eq!(s.values(), [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0]);
        assert_eq!(SignalName::NAMES[8], "disturbance_estimate_v");
        assert_eq!("h_v".parse::<SignalName>().map(|n| s.get(n)), Ok(5.0));
        assert!("hv".parse::<SignalName>().is_err());
    }

    #[test]
    fn the_probe_is_zero_exactly_when_every_signal_is_finite() {
        // Nine signals at the largest finite f64 (their sum overflows) are
        // finite; one ±inf or NaN, in any field, is not.
        let big = Signals {
            reference_rad: f64::MAX,
            measured_rad: f64::MAX,
            prediction_rad: f64::MAX,
            model_error_rad: f64::MAX,
            h_v: f64::MAX,
            command_v: f64::MAX,
            applied_v: f64::MAX,
            linear_v: f64::MAX,
            disturbance_estimate_v: f64::MAX,
        };
        assert_eq!(big.probe(), 0.0);
        assert!(big.is_finite() && Signals::<f32>::default().is_finite());
        for name in SignalName::ALL {
            for bad in [f64::INFINITY, f64::NEG_INFINITY, f64::NAN] {
                let mut v = big.values();
                v[name.index()] = bad;
                let s = Signals {
                    reference_rad: v[0],
                    measured_rad: v[1],
                    prediction_rad: v[2],
                    model_error_rad: v[3],
                    h_v: v[4],
                    command_v: v[5],
                    applied_v: v[6],
                    linear_v: v[7],
                    disturbance_estimate_v: v[8],
                };
                assert!(s.probe().is_nan() && !s.is_finite(), "{name:?} = {bad}");
            }
        }
    }
}
