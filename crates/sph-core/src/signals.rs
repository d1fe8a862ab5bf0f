//! What a scheme reports about its last step: [`Signals`], and the names of
//! its fields ([`SignalName`]), the keys of the logs and of the Python dicts.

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
}
