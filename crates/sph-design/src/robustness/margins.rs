//! Margins over a frequency grid: `min Φ/|Δ|` per scheme, and the Fig. 7
//! table.

use serde::{Deserialize, Serialize};
use sph_core::Plant;
use sph_core::SmithConfig;

use super::phi::{delta, inertia_mismatch, phi, FrequencyGrid};
use crate::linear::Result;

/// The schemes Fig. 7 plots (SP + P, SP + PID of ref. \[12\], SP-H + P).
pub const FIG7_SCHEMES: [&str; 3] = ["sp", "sp-pid", "sp-h"];
/// Every scheme Φ is defined for, in table order.
pub const ROBUST_SCHEMES: [&str; 6] = ["sp", "sp-pid", "sp-h", "sp-f", "sp-impact", "dsmc-is"];

/// Φ and |Δ| of one scheme over a grid, with the smallest margin.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MarginCurve {
    /// Scheme name.
    pub scheme: String,
    /// `min_ω Φ(ω)/|Δ(jω)|` (> 1: eq. 23 holds on the grid).
    pub min_margin: f64,
    /// Where the minimum is, rad/s.
    pub omega_at_min_rad_s: f64,
    /// The grid, rad/s.
    pub omega_rad_s: Vec<f64>,
    /// Φ(ω).
    pub phi: Vec<f64>,
    /// |Δ(jω)|.
    pub delta_abs: Vec<f64>,
}

/// One row of the Fig. 7 table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MarginSummary {
    /// Scheme name.
    pub scheme: String,
    /// `min_ω Φ(ω)/|Δ(jω)|`.
    pub min_margin: f64,
    /// Where the minimum is, rad/s.
    pub omega_at_min_rad_s: f64,
}

/// The Fig. 7 table, serialised as `{"curves": [...]}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RobustnessTable {
    /// One row per scheme.
    pub curves: Vec<MarginSummary>,
}

impl MarginCurve {
    /// The summary row.
    pub fn summary(&self) -> MarginSummary {
        MarginSummary {
            scheme: self.scheme.clone(),
            min_margin: self.min_margin,
            omega_at_min_rad_s: self.omega_at_min_rad_s,
        }
    }
}

/// Φ, |Δ| and the smallest margin of `scheme` (designed by `cfg`) against
/// the true `plant`, over `grid`.
pub fn margin_curve(
    scheme: &str,
    cfg: &SmithConfig,
    plant: &Plant,
    grid: &FrequencyGrid,
) -> Result<MarginCurve> {
    curve_with(scheme, &cfg.model, plant, grid, |w| phi(scheme, cfg, w))
}

/// As [`margin_curve`], with Φ(ω) given by `phi_of` for a design whose
/// model is `model`.
pub(crate) fn curve_with(
    scheme: &str,
    model: &Plant,
    plant: &Plant,
    grid: &FrequencyGrid,
    phi_of: impl Fn(f64) -> Result<f64>,
) -> Result<MarginCurve> {
    let omegas = grid.omegas()?;
    let mut phis = Vec::with_capacity(omegas.len());
    let mut deltas = Vec::with_capacity(omegas.len());
    let (mut best, mut at) = (f64::INFINITY, f64::NAN);
    for &w in &omegas {
        let p = phi_of(w)?;
        let d = delta(model, plant, w).norm();
        let r = p / d;
        if r < best {
            best = r;
            at = w;
        }
        phis.push(p);
        deltas.push(d);
    }
    Ok(MarginCurve {
        scheme: scheme.to_string(),
        min_margin: best,
        omega_at_min_rad_s: at,
        omega_rad_s: omegas,
        phi: phis,
        delta_abs: deltas,
    })
}

/// The Fig. 7 curves: every scheme of [`ROBUST_SCHEMES`] designed for the
/// nominal plant (exact delay, Ts = 25 ms) against `J = 4·J0`.
pub fn fig7_curves() -> Result<Vec<MarginCurve>> {
    let cfg = SmithConfig::paper_exact();
    let plant = inertia_mismatch(&cfg.model, 4.0)?;
    let grid = FrequencyGrid::default();
    ROBUST_SCHEMES
        .iter()
        .map(|s| margin_curve(s, &cfg, &plant, &grid))
        .collect()
}

/// The Fig. 7 table (the paper plots the first three rows).
pub fn fig7() -> Result<RobustnessTable> {
    Ok(RobustnessTable {
        curves: fig7_curves()?.iter().map(MarginCurve::summary).collect(),
    })
}
