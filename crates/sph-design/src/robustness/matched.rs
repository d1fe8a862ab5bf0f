//! The matched-robustness comparison: each comparison scheme's free
//! parameter (SP-IMPACT's `T0`, SP-F's `T_f`, DSMC-IS's inner-PD gain `Kd`)
//! set so that its `min Φ/|Δ|` at `J = F·J0` equals SP-H's (λ = 50 ms), so
//! that Fig. 5/6 compare disturbance rejection at equal robustness; and the
//! `lambda` tuning (every filter time constant λ = 50 ms, DSMC-IS's `Kd`
//! SP-H's `k`) beside it.

use serde::{Deserialize, Serialize};
use sph_core::{AnyScheme, DsmcIs, DsmcIsConfig, Error, Plant, Reason, SmithConfig};

use super::discrete::discrete_stability_of;
use super::margins::{curve_with, margin_curve, MarginCurve, ROBUST_SCHEMES};
use super::noise::{noise_sensitivity_of, NoiseSensitivity};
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

sph_core::registry! {
    impl Tuning as "tuning" {
        Matched => "matched",
        Lambda => "lambda",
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
    /// Peak gain from measurement noise to command over 0 < ω ≤ π/Ts of
    /// the nominal sampled loop, V/rad.
    pub noise_gain_v_per_rad: f64,
    /// RMS command caused by ±½-pulse encoder quantisation noise in the
    /// nominal loop, V.
    pub noise_rms_v: f64,
    /// Every root of the matched tuning over the free parameter's range
    /// ([`free_range`]), whichever tuning this design is; empty for a
    /// scheme without a matched parameter. `matched` uses the one
    /// [`chosen_root`] picks.
    pub roots: Vec<MatchedRoot>,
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

/// The physical range searched for `scheme`'s free parameter: T0 and T_f
/// from 1 ms to 1 s, DSMC-IS's `Kd` from 1e-5 to 10 V·s/rad (`None`: the
/// scheme has no matched parameter).
pub fn free_range(scheme: &str) -> Option<(f64, f64)> {
    match scheme {
        "sp-impact" | "sp-f" => Some((1e-3, 1.0)),
        "dsmc-is" => Some((1e-5, 10.0)),
        _ => None,
    }
}

/// Scan points per decade of [`match_roots`].
const ROOT_SCAN_PER_DECADE: f64 = 30.0;

/// Which way the margin goes through a root as the free parameter grows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Branch {
    /// The margin grows with the free parameter through the root.
    Rising,
    /// The margin falls as the free parameter grows.
    Falling,
}

/// One value of a free parameter at which the margin equals the target.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MatchRoot {
    /// The value (s for T0 and T_f, V·s/rad for `Kd`).
    pub free_value: f64,
    /// The branch it lies on.
    pub branch: Branch,
}

/// Every value of `scheme`'s free parameter in [`free_range`] for which its
/// `min Φ/|Δ|` against `plant` is `target` within [`MATCH_TOLERANCE`],
/// in increasing order: a scan over a log grid (30 points per decade) for
/// every sign change of `ln(margin/target)`, each bisected in log scale.
/// An unreachable target is an error naming `min_margin`.
pub fn match_roots(
    scheme: &str,
    cfg: &SmithConfig,
    target: f64,
    plant: &Plant,
    grid: &FrequencyGrid,
) -> Result<Vec<MatchRoot>> {
    let (lo, hi) = free_range(scheme).ok_or(Error::new("scheme", Reason::OutOfRange, f64::NAN))?;
    if !(target.is_finite() && target > 0.0) {
        return Err(Error::new("min_margin", Reason::NotPositive, target));
    }
    let f = |v: f64| -> Result<f64> {
        Ok((margin_with(scheme, cfg, Some(v), plant, grid)?.min_margin / target).ln())
    };
    let n = ((hi / lo).log10() * ROOT_SCAN_PER_DECADE).ceil() as usize;
    let at = |i: usize| lo * (hi / lo).powf(i as f64 / n as f64);
    let mut roots = Vec::new();
    let mut prev = (at(0), f(at(0))?);
    for i in 1..=n {
        let v = at(i);
        let fv = f(v)?;
        if prev.1 == 0.0 || prev.1.signum() != fv.signum() {
            let branch = if fv > prev.1 {
                Branch::Rising
            } else {
                Branch::Falling
            };
            let (mut a, mut fa, mut b) = (prev.0, prev.1, v);
            let mut root = None;
            for _ in 0..60 {
                let mid = (a * b).sqrt();
                let fm = f(mid)?;
                if fm.abs() < 1e-5 || fa == 0.0 {
                    root = Some(if fa == 0.0 { a } else { mid });
                    break;
                }
                if fm.signum() == fa.signum() {
                    a = mid;
                    fa = fm;
                } else {
                    b = mid;
                }
            }
            let root = match root {
                Some(r) => Some(r),
                None => {
                    let mid = (a * b).sqrt();
                    (f(mid)?.abs() < MATCH_TOLERANCE).then_some(mid)
                }
            };
            if let Some(r) = root {
                if roots.last().is_none_or(|l: &MatchRoot| l.free_value < r) {
                    roots.push(MatchRoot {
                        free_value: r,
                        branch,
                    });
                }
            }
        }
        prev = (v, fv);
    }
    if roots.is_empty() {
        return Err(Error::new("min_margin", Reason::OutOfRange, target));
    }
    Ok(roots)
}

/// The smallest value of `scheme`'s free parameter for which its
/// `min Φ/|Δ|` against `plant` is `target` (the first of [`match_roots`]).
pub fn match_margin(
    scheme: &str,
    cfg: &SmithConfig,
    target: f64,
    plant: &Plant,
    grid: &FrequencyGrid,
) -> Result<f64> {
    Ok(match_roots(scheme, cfg, target, plant, grid)?[0].free_value)
}

/// One root of the matched tuning, evaluated: its margin, its disturbance
/// rejection in the figure's run, its noise sensitivity on the nominal
/// loop and its sampled stability on the mismatched plant.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MatchedRoot {
    /// The free parameter's value.
    pub free_value: f64,
    /// The branch the root lies on.
    pub branch: Branch,
    /// `min Φ/|Δ|` at the tuning's inertia mismatch.
    pub min_margin: f64,
    /// Error `r − θ` at the end of the figure's run (Fig. 5 for Fig. 7), rad.
    pub sse_rad: f64,
    /// Peak disturbance error of the figure's run, rad.
    pub peak_rad: f64,
    /// Its IAE, rad·s.
    pub iae_rad_s: f64,
    /// Peak gain from measurement noise to command over 0 < ω ≤ π/Ts of
    /// the nominal sampled loop, V/rad ([`noise_sensitivity_of`]).
    pub noise_gain_v_per_rad: f64,
    /// RMS command caused by ±½-pulse quantisation noise in the nominal
    /// loop, V.
    pub noise_rms_v: f64,
    /// Largest pole magnitude of the sampled loop on the mismatched plant.
    pub spectral_radius: f64,
}

/// The rule `--tuning matched` picks a root by: the lowest peak gain from
/// measurement noise to command (ties: the lower RMS). Every root has the
/// same margin, so the choice is free; on the robot the encoder's
/// quantisation is exactly such noise, and this root moves the motor's
/// voltage least for it.
pub fn chosen_root(roots: &[MatchedRoot]) -> Option<usize> {
    (0..roots.len()).min_by(|&a, &b| {
        let (x, y) = (&roots[a], &roots[b]);
        x.noise_gain_v_per_rad
            .total_cmp(&y.noise_gain_v_per_rad)
            .then(x.noise_rms_v.total_cmp(&y.noise_rms_v))
    })
}

/// What one design is, evaluated: margin, sampled stability, noise, and the
/// figure's run.
struct Evaluated {
    margin: MarginCurve,
    spectral_radius: f64,
    noise: NoiseSensitivity,
    run: LinearRun,
}

fn evaluate(
    name: &str,
    cfg: &SmithConfig,
    value: Option<f64>,
    plant: &Plant,
    grid: &FrequencyGrid,
    perf: &LinearConfig,
) -> Result<Evaluated> {
    let margin = margin_with(name, cfg, value, plant, grid)?;
    let mut unlimited = *cfg;
    unlimited.output_limit_v = 1e12;
    let d = discrete_stability_of(name, scheme_with(name, &unlimited, value)?, cfg.ts_s, plant)?;
    let noise = noise_sensitivity_of(scheme_with(name, &unlimited, value)?, cfg.ts_s, &cfg.model)?;
    let run = simulate_scheme(scheme_with(name, &perf.controller, value)?, perf)?;
    Ok(Evaluated {
        margin,
        spectral_radius: d.spectral_radius,
        noise,
        run,
    })
}

/// A design's evaluation and the run it gave.
type DesignRun = (TunedDesign, LinearRun);

/// Every scheme of `names` designed by `cfg` under `tuning` at
/// `J = inertia_factor·J0`, with the matched roots of each comparison
/// scheme, the disturbance figures taken from runs of `perf` (the scheme
/// built from `perf.controller`).
fn designs_with_runs(
    names: &[&str],
    cfg: &SmithConfig,
    tuning: Tuning,
    inertia_factor: f64,
    perf: &LinearConfig,
) -> Result<Vec<DesignRun>> {
    let plant = inertia_mismatch(&cfg.model, inertia_factor)?;
    let grid = FrequencyGrid::default();
    let target = margin_curve("sp-h", cfg, &plant, &grid)?.min_margin;
    names
        .iter()
        .map(|&name| {
            let mut roots = Vec::new();
            let mut evaluated = Vec::new();
            if free_range(name).is_some() {
                for r in match_roots(name, cfg, target, &plant, &grid)? {
                    let e = evaluate(name, cfg, Some(r.free_value), &plant, &grid, perf)?;
                    roots.push(MatchedRoot {
                        free_value: r.free_value,
                        branch: r.branch,
                        min_margin: e.margin.min_margin,
                        sse_rad: e.run.metrics.sse_rad,
                        peak_rad: e.run.metrics.peak_error_rad,
                        iae_rad_s: e.run.metrics.iae_rad_s,
                        noise_gain_v_per_rad: e.noise.gain_v_per_rad,
                        noise_rms_v: e.noise.rms_v,
                        spectral_radius: e.spectral_radius,
                    });
                    evaluated.push(e);
                }
            }
            let (value, e) = match (tuning, chosen_root(&roots)) {
                (Tuning::Matched, Some(i)) => (Some(roots[i].free_value), evaluated.swap_remove(i)),
                _ => {
                    let v = lambda_value(name, cfg)?;
                    (v, evaluate(name, cfg, v, &plant, &grid, perf)?)
                }
            };
            Ok((
                TunedDesign {
                    scheme: name.to_string(),
                    free_parameter: free_parameter(name).map(str::to_string),
                    free_value: value,
                    min_margin: e.margin.min_margin,
                    omega_at_min_rad_s: e.margin.omega_at_min_rad_s,
                    sampled_spectral_radius: e.spectral_radius,
                    noise_gain_v_per_rad: e.noise.gain_v_per_rad,
                    noise_rms_v: e.noise.rms_v,
                    roots,
                },
                e.run,
            ))
        })
        .collect()
}

/// The Fig. 5 run of a design made by `cfg`: nominal plant (the model),
/// r = π rad, 2 V at 2 s, no saturation.
fn fig5_of(cfg: &SmithConfig) -> Result<LinearConfig> {
    let mut perf = LinearConfig::fig5();
    perf.plant = Plant::new(cfg.model.a, cfg.model.b, cfg.model.delay_s)?;
    perf.controller = *cfg;
    perf.controller.output_limit_v = 1e9;
    Ok(perf)
}

/// Every scheme of `names` designed by `cfg` under `tuning`, with its margin
/// at `J = inertia_factor·J0`, its noise sensitivity and sampled stability,
/// and (for SP-IMPACT, SP-F, DSMC-IS) every root of the matched tuning, their
/// disturbance figures from Fig. 5's run of the design.
pub fn tuned_designs(
    names: &[&str],
    cfg: &SmithConfig,
    tuning: Tuning,
    inertia_factor: f64,
) -> Result<Vec<TunedDesign>> {
    let perf = fig5_of(cfg)?;
    Ok(
        designs_with_runs(names, cfg, tuning, inertia_factor, &perf)?
            .into_iter()
            .map(|(d, _)| d)
            .collect(),
    )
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
    /// Largest pole magnitude of the sampled loop on the mismatched plant.
    pub spectral_radius: f64,
    /// Peak measurement-noise-to-command gain of the nominal loop, V/rad.
    pub noise_gain_v_per_rad: f64,
    /// RMS command from ±½-pulse quantisation noise, V.
    pub noise_rms_v: f64,
    /// Every root of the matched tuning (empty for a scheme without a
    /// matched parameter), with this figure's disturbance metrics.
    pub roots: Vec<MatchedRoot>,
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
    let designs = designs_with_runs(&PAPER_SCHEMES, &design, tuning, inertia_factor, cfg)?;
    let mut runs = Vec::with_capacity(designs.len());
    let mut rows = Vec::with_capacity(designs.len());
    for (d, run) in designs {
        rows.push(TunedRun {
            metrics: run.metrics.clone(),
            free_parameter: d.free_parameter,
            free_value: d.free_value,
            min_margin: d.min_margin,
            spectral_radius: d.sampled_spectral_radius,
            noise_gain_v_per_rad: d.noise_gain_v_per_rad,
            noise_rms_v: d.noise_rms_v,
            roots: d.roots,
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

/// The Fig. 7 table (every scheme of [`ROBUST_SCHEMES`],
/// nominal design) under `tuning` at `J = inertia_factor·J0`.
pub fn tuned_fig7(tuning: Tuning, inertia_factor: f64) -> Result<TunedMargins> {
    Ok(TunedMargins {
        tuning,
        inertia_factor,
        curves: tuned_designs(
            &ROBUST_SCHEMES,
            &SmithConfig::paper_exact(),
            tuning,
            inertia_factor,
        )?,
    })
}
