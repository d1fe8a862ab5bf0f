//! The margin of one built controller against a true plant: the
//! continuous test of eq. 23 (`min Φ/|Δ|` over a grid) beside the sampled
//! loop's spectral radius, for a user's own motor and mismatch.

use serde::{Deserialize, Serialize};
use sph_core::{AnyScheme, Plant};

use super::design::design_of;
use super::discrete::discrete_stability;
use super::margins::{margin_curve, MarginCurve};
use super::phi::FrequencyGrid;
use crate::linear::Result;

/// The robustness of a design against one true plant.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MarginAgainst {
    /// Φ, |Δ| over the grid and `min Φ/|Δ|` with its frequency. Φ is the
    /// continuous-time loop's: it is evaluated past the Nyquist frequency
    /// too, where the sampled loop has no meaning of its own.
    pub curve: MarginCurve,
    /// The sampled loop's largest closed-loop pole |z| on the true plant
    /// (controller at its Ts, plant integrated exactly, no output limit).
    pub spectral_radius: f64,
    /// `spectral_radius < 1`.
    pub stable: bool,
    /// The Nyquist frequency π/Ts of the design, rad/s.
    pub nyquist_rad_s: f64,
}

/// The margin of `scheme` (as built, read back by [`design_of`]) against the
/// true `plant` over `grid`, with the sampled loop's spectral radius.
pub fn margin_against<const N: usize>(
    scheme: &AnyScheme<f64, N>,
    plant: &Plant,
    grid: &FrequencyGrid,
) -> Result<MarginAgainst> {
    let (name, cfg) = design_of(scheme)?;
    let curve = margin_curve(name, &cfg, plant, grid)?;
    let stability = discrete_stability(name, &cfg, plant)?;
    Ok(MarginAgainst {
        curve,
        spectral_radius: stability.spectral_radius,
        stable: stability.stable,
        nyquist_rad_s: core::f64::consts::PI / cfg.ts_s,
    })
}
