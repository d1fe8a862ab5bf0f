//! The input disturbances of the linear experiments: none, step, ramp,
//! rectangular pulse.

use serde::{Deserialize, Serialize};
use sph_core::{Error, Reason, Result};

/// The input disturbance `d(t)` (V, plant driven by `u + d`), starting at
/// [`LinearConfig::disturbance_time_s`](super::LinearConfig::disturbance_time_s).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Disturbance {
    /// None.
    None,
    /// A step of `amplitude_v` volts (Fig. 5: 2 V).
    Step {
        /// Amplitude, V.
        amplitude_v: f64,
    },
    /// A ramp of `slope_v_per_s` (Fig. 6: 1 V/s).
    Ramp {
        /// Slope, V/s.
        slope_v_per_s: f64,
    },
    /// A rectangular pulse of `amplitude_v` lasting `width_s`.
    Pulse {
        /// Amplitude, V.
        amplitude_v: f64,
        /// Duration, s.
        width_s: f64,
    },
}

impl Disturbance {
    /// `(value, slope)` of `d` at time `tau_s` after its onset (V, V/s);
    /// zero before it (`tau_s < 0`).
    pub(super) fn at(&self, tau_s: f64) -> (f64, f64) {
        if tau_s < 0.0 {
            return (0.0, 0.0);
        }
        match *self {
            Disturbance::None => (0.0, 0.0),
            Disturbance::Step { amplitude_v } => (amplitude_v, 0.0),
            Disturbance::Ramp { slope_v_per_s } => (slope_v_per_s * tau_s, slope_v_per_s),
            Disturbance::Pulse {
                amplitude_v,
                width_s,
            } => {
                if tau_s < width_s {
                    (amplitude_v, 0.0)
                } else {
                    (0.0, 0.0)
                }
            }
        }
    }

    /// Instants after the onset where `d` has a kink, s.
    pub(super) fn breaks(&self) -> [f64; 2] {
        match *self {
            Disturbance::Pulse { width_s, .. } => [0.0, width_s],
            _ => [0.0, 0.0],
        }
    }

    pub(super) fn validate(&self) -> Result<()> {
        let fin = |p: &'static str, v: f64| {
            if v.is_finite() {
                Ok(())
            } else {
                Err(Error::new(p, Reason::NotFinite, v))
            }
        };
        match *self {
            Disturbance::None => Ok(()),
            Disturbance::Step { amplitude_v } => fin("amplitude_v", amplitude_v),
            Disturbance::Ramp { slope_v_per_s } => fin("slope_v_per_s", slope_v_per_s),
            Disturbance::Pulse {
                amplitude_v,
                width_s,
            } => {
                fin("amplitude_v", amplitude_v)?;
                if width_s.is_finite() && width_s > 0.0 {
                    Ok(())
                } else {
                    Err(Error::new("width_s", Reason::NotPositive, width_s))
                }
            }
        }
    }
}
