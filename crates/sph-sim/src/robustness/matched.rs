//! The matched-robustness comparison: each comparison scheme's free
//! parameter (SP-IMPACT's `T0`, SP-F's `T_f`, DSMC-IS's inner-PD gain `Kd`)
//! set so that its `min Φ/|Δ|` at `J = F·J0` equals SP-H's (λ = 50 ms), so
//! that Fig. 5/6 compare disturbance rejection at equal robustness; and the
//! `lambda` tuning (every filter time constant λ = 50 ms, DSMC-IS's `Kd`
//! SP-H's `k`) beside it.

use serde::{Deserialize, Serialize};
use sph_core::{AnyScheme, DsmcIs, DsmcIsConfig, Error, Plant, Reason, SmithConfig};

use super::discrete::discrete_stability_of;
use super::margins::{curve_with, margin_curve, MarginCurve};
use super::phi::{inertia_mismatch, phi_dsmc_is, FrequencyGrid};
use crate::linear::{
    build_scheme, simulate_scheme, LinearConfig, LinearMetrics, LinearRun, Result, DELAY_CAPACITY,
    PAPER_SCHEMES,
};

/// How the comparison schemes' free parameters are set.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Tuning {
    /// Each free parameter set so that the scheme's `min Φ/|Δ|` equals
    /// SP-H's within 0.5 % (the default).
    Matched,
    /// Every filter time constant λ = 50 ms (SP-IMPACT's T0, SP-F's T_f,
    /// DSMC-IS's T_d, with its `Kd` = SP-H's k).
    Lambda,
}

impl Tuning {
    /// `matched` or `lambda`.
    pub fn name(self) -> &'static str {
        match self {
            Tuning::Matched => "matched",
            Tuning::Lambda => "lambda",
        }
    }
}

/// The paper's inertia mismatch, `J = 4·J0`.
pub const DEFAULT_INERTIA_FACTOR: f64 = 4.0;
/// Relative tolerance of the matched margin.
pub const MATCH_TOLERANCE: f64 = 0.005;

/// The free parameter of `scheme`, by name (`None`: SP, SP-PID, which are
/// fixed by the model). SP-H's λ is the reference every match is made to.
pub fn free_parameter(scheme: &str) -> Option<&'static str> {
    match scheme {
        "sp-h" => Some("lambda_s"),
        "sp-impact" => Some("t0_s"),
        "sp-f" => Some("filter_s"),
        "dsmc-is" => Some("compensator_kd"),
        _ => None,
    }
}

/// One scheme's design in a tuned comparison.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TunedDesign {
    /// Scheme name.
    pub scheme: String,
    /// Name of the free parameter (`t0_s`, `filter_s`, `compensator_kd`
    /// (V·s/rad), `lambda_s` for SP-H), `null` for a scheme without one.
    pub free_parameter: Option<String>,
    /// Its value.
    pub free_value: Option<f64>,
    /// `min Φ/|Δ|` at the tuning's inertia mismatch.
    pub min_margin: f64,
    /// Where the minimum is, rad/s.
    pub omega_at_min_rad_s: f64,
    /// Largest pole magnitude of the sampled loop (Ts of the design) on the
    /// mismatched plant (< 1: stable; [`discrete_stability_of`]).
    pub sampled_spectral_radius: f64,
}

/// The default value of `scheme`'s free parameter under `cfg` (the
/// `lambda` tuning).
fn lambda_value(scheme: &str, cfg: &SmithConfig) -> Result<Option<f64>> {
    Ok(match scheme {
        "sp-h" | "sp-impact" | "sp-f" => Some(cfg.lambda_s),
        "dsmc-is" => Some(DsmcIsConfig::from_smith(cfg)?.compensator.kd),
        _ => None,
    })
}

fn dsmc_config(cfg: &SmithConfig, kd: f64) -> Result<DsmcIsConfig> {
    DsmcIsConfig::from_smith(cfg)?.with_compensator_kd(kd)
}

/// The margin curve of `scheme` designed by `cfg` with its free parameter
/// at `value` (`None`: the design of `cfg`).
pub fn margin_with(
    scheme: &str,
    cfg: &SmithConfig,
    value: Option<f64>,
    plant: &Plant,
    grid: &FrequencyGrid,
) -> Result<MarginCurve> {
    match (scheme, value) {
        ("dsmc-is", Some(kd)) => {
            let d = dsmc_config(cfg, kd)?;
            curve_with(scheme, &cfg.model, plant, grid, |w| phi_dsmc_is(&d, w))
        }
        ("sp-h" | "sp-impact" | "sp-f", Some(v)) => {
            let mut c = *cfg;
            c.lambda_s = v;
            margin_curve(scheme, &c, plant, grid)
        }
        _ => margin_curve(scheme, cfg, plant, grid),
    }
}

/// `scheme` built from `cfg` (as the linear comparison builds it) with its
/// free parameter at `value`.
pub fn scheme_with(
    scheme: &str,
    cfg: &SmithConfig,
    value: Option<f64>,
) -> Result<AnyScheme<f64, DELAY_CAPACITY>> {
    match (scheme, value) {
        ("dsmc-is", Some(kd)) => Ok(AnyScheme::DsmcIs(DsmcIs::new(&dsmc_config(cfg, kd)?)?)),
        ("sp-h" | "sp-impact" | "sp-f", Some(v)) => {
            let mut c = *cfg;
            c.lambda_s = v;
            build_scheme(scheme, &c)
        }
        _ => build_scheme(scheme, cfg),
    }
}

/// The value of `scheme`'s free parameter for which its `min Φ/|Δ|` against
/// `plant` is `target` within [`MATCH_TOLERANCE`]: a scan over a log grid
/// (T0, T_f in 1 ms–10 s; `Kd` in 1e-5–10 V·s/rad) for the first sign
/// change of `margin − target`, then bisection in log scale. An unreachable
/// target is an error naming `min_margin`.
pub fn match_margin(
    scheme: &str,
    cfg: &SmithConfig,
    target: f64,
    plant: &Plant,
    grid: &FrequencyGrid,
) -> Result<f64> {
    let (lo, hi): (f64, f64) = match scheme {
        "sp-impact" | "sp-f" => (1e-3, 10.0),
        "dsmc-is" => (1e-5, 10.0),
        _ => return Err(Error::new("scheme", Reason::OutOfRange, f64::NAN)),
    };
    let f = |v: f64| -> Result<f64> {
        Ok((margin_with(scheme, cfg, Some(v), plant, grid)?.min_margin / target).ln())
    };
    let n = 40;
    let at = |i: usize| lo * (hi / lo).powf(i as f64 / n as f64);
    let mut prev = (at(0), f(at(0))?);
    for i in 1..=n {
        let v = at(i);
        let fv = f(v)?;
        if prev.1 == 0.0 {
            return Ok(prev.0);
        }
        if prev.1.signum() != fv.signum() {
            let (mut a, mut fa, mut b) = (prev.0, prev.1, v);
            for _ in 0..60 {
                let mid = (a * b).sqrt();
                let fm = f(mid)?;
                if fm.abs() < 1e-5 {
                    return Ok(mid);
                }
                if fm.signum() == fa.signum() {
                    a = mid;
                    fa = fm;
                } else {
                    b = mid;
                }
            }
            let mid = (a * b).sqrt();
            if f(mid)?.abs() < MATCH_TOLERANCE {
                return Ok(mid);
            }
            break;
        }
        prev = (v, fv);
    }
    Err(Error::new("min_margin", Reason::OutOfRange, target))
}

/// Every scheme of `names` designed by `cfg` under `tuning`, with its margin
/// at `J = inertia_factor·J0`.
pub fn tuned_designs(
    names: &[&str],
    cfg: &SmithConfig,
    tuning: Tuning,
    inertia_factor: f64,
) -> Result<Vec<TunedDesign>> {
    let plant = inertia_mismatch(&cfg.model, inertia_factor)?;
    let grid = FrequencyGrid::default();
    let target = margin_curve("sp-h", cfg, &plant, &grid)?.min_margin;
    names
        .iter()
        .map(|&name| {
            let value = match (tuning, name) {
                (Tuning::Matched, "sp-impact" | "sp-f" | "dsmc-is") => {
                    Some(match_margin(name, cfg, target, &plant, &grid)?)
                }
                _ => lambda_value(name, cfg)?,
            };
            let c = margin_with(name, cfg, value, &plant, &grid)?;
            let mut unlimited = *cfg;
            unlimited.output_limit_v = 1e12;
            let built = scheme_with(name, &unlimited, value)?;
            let d = discrete_stability_of(name, built, cfg.ts_s, &plant)?;
            Ok(TunedDesign {
                scheme: name.to_string(),
                free_parameter: free_parameter(name).map(str::to_string),
                free_value: value,
                min_margin: c.min_margin,
                omega_at_min_rad_s: c.omega_at_min_rad_s,
                sampled_spectral_radius: d.spectral_radius,
            })
        })
        .collect()
}

/// One Fig. 5/6 row of a tuned comparison.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TunedRun {
    /// The metrics of the run.
    #[serde(flatten)]
    pub metrics: LinearMetrics,
    /// Name of the free parameter (see [`TunedDesign`]).
    pub free_parameter: Option<String>,
    /// Its value.
    pub free_value: Option<f64>,
    /// `min Φ/|Δ|` of the design at the tuning's inertia mismatch.
    pub min_margin: f64,
}

/// A tuned Fig. 5/6 table, serialised as `{"tuning", "inertia_factor",
/// "runs": [...]}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TunedTable {
    /// The tuning.
    pub tuning: Tuning,
    /// The inertia mismatch `F` of `J = F·J0` the margins are taken at.
    pub inertia_factor: f64,
    /// One row per scheme.
    pub runs: Vec<TunedRun>,
}

/// A tuned Fig. 7 table, serialised as `{"tuning", "inertia_factor",
/// "curves": [...]}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TunedMargins {
    /// The tuning.
    pub tuning: Tuning,
    /// `F` of `J = F·J0`.
    pub inertia_factor: f64,
    /// One row per scheme.
    pub curves: Vec<TunedDesign>,
}

/// The six schemes of [`PAPER_SCHEMES`] under `cfg` (Fig. 5 or 6), each
/// designed under `tuning` at `J = inertia_factor·J0`: runs with curves,
/// and the table.
pub fn tuned_runs(
    cfg: &LinearConfig,
    tuning: Tuning,
    inertia_factor: f64,
) -> Result<(Vec<LinearRun>, TunedTable)> {
    let mut design = cfg.controller;
    design.output_limit_v = sph_core::PAPER_SATURATION_V;
    let designs = tuned_designs(&PAPER_SCHEMES, &design, tuning, inertia_factor)?;
    let mut runs = Vec::with_capacity(designs.len());
    let mut rows = Vec::with_capacity(designs.len());
    for d in designs {
        let s = scheme_with(&d.scheme, &cfg.controller, d.free_value)?;
        let run = simulate_scheme(s, cfg)?;
        rows.push(TunedRun {
            metrics: run.metrics.clone(),
            free_parameter: d.free_parameter,
            free_value: d.free_value,
            min_margin: d.min_margin,
        });
        runs.push(run);
    }
    Ok((
        runs,
        TunedTable {
            tuning,
            inertia_factor,
            runs: rows,
        },
    ))
}

/// The Fig. 7 table (every scheme of [`ROBUST_SCHEMES`](super::ROBUST_SCHEMES),
/// nominal design) under `tuning` at `J = inertia_factor·J0`.
pub fn tuned_fig7(tuning: Tuning, inertia_factor: f64) -> Result<TunedMargins> {
    Ok(TunedMargins {
        tuning,
        inertia_factor,
        curves: tuned_designs(
            &super::ROBUST_SCHEMES,
            &SmithConfig::paper_exact(),
            tuning,
            inertia_factor,
        )?,
    })
}
