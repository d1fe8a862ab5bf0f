//! Choosing SP-H's λ for robustness: the smallest λ meeting a margin,
//! and what it costs in Fig. 5's disturbance rejection.

use serde::{Deserialize, Serialize};
use sph_core::{Error, Plant, Reason, SmithConfig};

use super::discrete::{discrete_stability, DiscreteStability};
use super::margins::{margin_curve, MarginCurve};
use super::phi::FrequencyGrid;
use crate::linear::{simulate_scheme, LinearConfig, Result};

/// The smallest λ meeting a margin, and its price.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LambdaChoice {
    /// The required `min Φ/|Δ|`.
    pub required_margin: f64,
    /// The smallest λ found, s.
    pub lambda_s: f64,
    /// The margin it gives.
    pub min_margin: f64,
    /// Where the minimum is, rad/s.
    pub omega_at_min_rad_s: f64,
    /// The sampled loop with that λ on the mismatched plant.
    pub discrete: DiscreteStability,
    /// Fig. 5 (nominal plant) with that λ: peak disturbance error, rad.
    pub peak_error_rad: f64,
    /// … and its IAE, rad·s.
    pub iae_rad_s: f64,
    /// The design's own λ, s.
    pub baseline_lambda_s: f64,
    /// Its margin on the same mismatch.
    pub baseline_margin: f64,
    /// Fig. 5 peak error with the design's λ, rad.
    pub baseline_peak_error_rad: f64,
    /// Fig. 5 IAE with the design's λ, rad·s.
    pub baseline_iae_rad_s: f64,
}

fn sph_margin(
    cfg: &SmithConfig,
    lambda: f64,
    plant: &Plant,
    grid: &FrequencyGrid,
) -> Result<MarginCurve> {
    let mut c = *cfg;
    c.lambda_s = lambda;
    margin_curve("sp-h", &c, plant, grid)
}

fn fig5_with(cfg: &SmithConfig, lambda: f64) -> Result<(f64, f64)> {
    let mut lc = LinearConfig::fig5();
    lc.plant = cfg.model.validated()?;
    lc.controller = *cfg;
    lc.controller.lambda_s = lambda;
    lc.controller.output_limit_v = 1e9;
    let s = sph_core::SpH::<f64, { crate::linear::DELAY_CAPACITY }>::new(&lc.controller)?;
    let r = simulate_scheme(s, &lc)?;
    Ok((r.metrics.peak_error_rad, r.metrics.iae_rad_s))
}

/// The smallest SP-H λ in `[1 ms, 100 s]` for which `min Φ/|Δ| ≥
/// required_margin` against the true `plant` (scanned on a log grid, then
/// bisected), with its cost in Fig. 5's disturbance rejection (nominal plant)
/// and the sampled loop's poles on `plant`.
pub fn smallest_lambda(
    required_margin: f64,
    cfg: &SmithConfig,
    plant: &Plant,
    grid: &FrequencyGrid,
) -> Result<LambdaChoice> {
    if !(required_margin.is_finite() && required_margin > 0.0) {
        return Err(Error::new(
            "required_margin",
            Reason::NotPositive,
            required_margin,
        ));
    }
    let lambdas: Vec<f64> = (0..=100)
        .map(|i| 1e-3 * 10f64.powf(i as f64 * 5.0 / 100.0))
        .collect();
    let mut prev: Option<f64> = None;
    let mut found = None;
    for &l in &lambdas {
        if sph_margin(cfg, l, plant, grid)?.min_margin >= required_margin {
            found = Some(l);
            break;
        }
        prev = Some(l);
    }
    let hi0 = found.ok_or(Error::new(
        "required_margin",
        Reason::OutOfRange,
        required_margin,
    ))?;
    let mut hi = hi0;
    if let Some(mut lo) = prev {
        for _ in 0..40 {
            let mid = (lo * hi).sqrt();
            if sph_margin(cfg, mid, plant, grid)?.min_margin >= required_margin {
                hi = mid;
            } else {
                lo = mid;
            }
        }
    }
    let curve = sph_margin(cfg, hi, plant, grid)?;
    let base = sph_margin(cfg, cfg.lambda_s, plant, grid)?;
    let mut c = *cfg;
    c.lambda_s = hi;
    let discrete = discrete_stability("sp-h", &c, plant)?;
    let (peak, iae) = fig5_with(cfg, hi)?;
    let (bpeak, biae) = fig5_with(cfg, cfg.lambda_s)?;
    Ok(LambdaChoice {
        required_margin,
        lambda_s: hi,
        min_margin: curve.min_margin,
        omega_at_min_rad_s: curve.omega_at_min_rad_s,
        discrete,
        peak_error_rad: peak,
        iae_rad_s: iae,
        baseline_lambda_s: cfg.lambda_s,
        baseline_margin: base.min_margin,
        baseline_peak_error_rad: bpeak,
        baseline_iae_rad_s: biae,
    })
}
