//! The sampled loop's stability under a mismatch: the closed-loop poles
//! realised from its impulse response (Ho–Kalman).

use nalgebra::DMatrix;
use num_complex::Complex64;
use serde::{Deserialize, Serialize};
use sph_core::{Error, Plant, Reason, Scheme, SmithConfig};

use crate::linear::{build_scheme, simulate_scheme, Disturbance, LinearConfig, Result};

/// The sampled closed loop's stability under a mismatch.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DiscreteStability {
    /// Scheme name.
    pub scheme: String,
    /// Sample time, s.
    pub ts_s: f64,
    /// Largest closed-loop pole magnitude |z| (< 1: stable).
    pub spectral_radius: f64,
    /// `spectral_radius < 1`.
    pub stable: bool,
    /// Order of the realised closed loop (plant-excitable modes).
    pub order: usize,
    /// The poles, `(re, im)`, largest magnitude first.
    pub poles: Vec<(f64, f64)>,
    /// Peak |θ| of the pulse response over its last quarter, rad (a second,
    /// model-free look: it grows when the loop is unstable).
    pub tail_peak_rad: f64,
}

/// Samples of the impulse response used by the realisation.
const ERA_SAMPLES: usize = 60;

/// The closed-loop poles of `scheme` (designed by `controller`) on the true
/// `plant`, sampled at `controller.ts_s`: the loop is run on a 1-V input
/// pulse of one sample (no reference), the plant integrated exactly, and the
/// response realised by Ho–Kalman.
pub fn discrete_stability(
    scheme: &str,
    controller: &SmithConfig,
    plant: &Plant,
) -> Result<DiscreteStability> {
    let mut ctl = *controller;
    ctl.output_limit_v = 1e12;
    let built = build_scheme(scheme, &ctl)?;
    discrete_stability_of(scheme, built, ctl.ts_s, plant)
}

/// As [`discrete_stability`] for an already-built scheme `built` (named
/// `scheme`, sample time `ts_s`; build it without an output limit).
pub fn discrete_stability_of<S: Scheme<f64>>(
    scheme: &str,
    built: S,
    ts_s: f64,
    plant: &Plant,
) -> Result<DiscreteStability> {
    let ts = ts_s;
    let mut controller = SmithConfig::paper_exact();
    controller.ts_s = ts;
    controller.output_limit_v = 1e12;
    let cfg = LinearConfig {
        plant: *plant,
        controller,
        reference_rad: 0.0,
        disturbance: Disturbance::Pulse {
            amplitude_v: 1.0,
            width_s: ts,
        },
        disturbance_time_s: 0.0,
        duration_s: ts * (4 * ERA_SAMPLES) as f64,
        substeps: 1,
    };
    let run = simulate_scheme(built, &cfg)?;
    let y = &run.output_rad;
    let (poles, order) = era_poles(&y[1..])?;
    let radius = poles.first().map_or(0.0, |p| p.norm());
    let q = y.len() - y.len() / 4;
    let tail_peak = y[q..].iter().fold(0.0f64, |a, v| a.max(v.abs()));
    Ok(DiscreteStability {
        scheme: scheme.to_string(),
        ts_s: ts,
        spectral_radius: radius,
        stable: radius < 1.0,
        order,
        poles: poles.iter().map(|p| (p.re, p.im)).collect(),
        tail_peak_rad: tail_peak,
    })
}

/// Eigensystem realisation from Markov parameters `h[0], h[1], …`
/// (`h[k]` = response at sample k+1 to a unit pulse at sample 0). Returns
/// the poles sorted by decreasing magnitude, and the realised order.
pub fn era_poles(h: &[f64]) -> Result<(Vec<Complex64>, usize)> {
    let r = ERA_SAMPLES.min(h.len().saturating_sub(1) / 2);
    if r < 2 {
        return Err(Error::new("samples", Reason::OutOfRange, h.len() as f64));
    }
    let scale = h.iter().take(2 * r + 1).fold(0.0f64, |a, v| a.max(v.abs()));
    if !(scale.is_finite() && scale > 0.0) {
        return Err(Error::new("response", Reason::OutOfRange, scale));
    }
    let h0 = DMatrix::from_fn(r, r, |i, j| h[i + j] / scale);
    let h1 = DMatrix::from_fn(r, r, |i, j| h[i + j + 1] / scale);
    let svd = h0.svd(true, true);
    let (u, vt) = match (svd.u, svd.v_t) {
        (Some(u), Some(vt)) => (u, vt),
        _ => return Err(Error::new("svd", Reason::OutOfRange, f64::NAN)),
    };
    let sv = &svd.singular_values;
    let s0 = sv.iter().cloned().fold(0.0, f64::max);
    let n = sv.iter().filter(|s| **s > s0 * 1e-10).count().max(1);
    let un = u.columns(0, n);
    let vn = vt.rows(0, n);
    let inv_sqrt = DMatrix::from_fn(n, n, |i, j| if i == j { 1.0 / sv[i].sqrt() } else { 0.0 });
    let a = &inv_sqrt * un.transpose() * &h1 * vn.transpose() * &inv_sqrt;
    let mut poles: Vec<Complex64> = a.complex_eigenvalues().iter().cloned().collect();
    poles.sort_by(|x, y| y.norm().total_cmp(&x.norm()));
    Ok((poles, n))
}
