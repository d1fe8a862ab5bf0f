//! What one controller step gives the closed loop, whichever controller it is.

use sph_core::{Actuation, FaultStatus};

/// What one controller step gives the loop (all in `f64`; the `f32`
/// controllers' values are exact in it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct StepOut {
    pub act: Actuation<f64>,
    pub prediction_rad: f64,
    pub model_error_rad: f64,
    pub h_v: f64,
    pub command_v: f64,
    pub disturbance_estimate_v: f64,
    pub fault: FaultStatus,
}

impl StepOut {
    /// A controller that has not stepped yet: zero signals, no fault.
    pub(crate) fn at_rest() -> Self {
        StepOut {
            act: Actuation::default(),
            prediction_rad: 0.0,
            model_error_rad: 0.0,
            h_v: 0.0,
            command_v: 0.0,
            disturbance_estimate_v: 0.0,
            fault: FaultStatus::default(),
        }
    }
}
