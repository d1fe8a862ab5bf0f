//! Robust stability (the paper's Section 5.3 and Fig. 7), and what it means
//! for the sampled loop.
//!
//! **Continuous test.** With the true plant `Ĝ(s)e^(−Ls)` and the model
//! `Ĝ0(s)e^(−L0 s)`, the relative mismatch is (eq. 24)
//! `Δ(jω) = [Ĝ(jω)e^(−jωL) − Ĝ0(jω)e^(−jωL0)] / [Ĝ0(jω)e^(−jωL0)]`, and the
//! loop stays stable if `Φ(ω) > |Δ(jω)|` at every ω (eq. 23), where for the
//! SP-H structure (eq. 25) `Φ = |1 + C·Ĝ0| / |(C + H)·Ĝ0|`. Each scheme's
//! Φ is `1/|T_Δ|`, `T_Δ` the transfer function the mismatch sees (the same
//! small-gain argument as eq. 23):
//!
//! | scheme | Φ(ω) |
//! |---|---|
//! | `sp` (SP + P) | `|1 + C Ĝ0| / |C Ĝ0|` |
//! | `sp-pid` (SP + the PID of ref. \[12\]) | same, C the PID |
//! | `sp-h` (SP-H + P) | `|1 + C Ĝ0| / |(C + H) Ĝ0|` |
//! | `sp-f` | `|1 + C Ĝ0| / |C·Fr·Ĝ0|` (`H = C·(Fr − 1)`) |
//! | `sp-impact` | `1/|W|` (the set-point loop is closed on the model only) |
//! | `dsmc-is` | `|1 + H_PD Ĝ0 e^(−jωL0)| / |H_PD Ĝ0|` (linear regime) |
//!
//! The default mismatch is the paper's: `J = 4·J0`, which divides both A and
//! B by 4 (model.md §2; the velocity gain A/B is unchanged, so `Δ → 0` as
//! `ω → 0`).
//!
//! **Sampled reality.** The continuous condition ignores the sampling. At
//! `Ts = 25 ms` [`discrete_stability`] simulates the real sampled loop (the
//! scheme as implemented, the mismatched plant integrated exactly with its
//! continuous delay) and extracts the closed-loop poles from its impulse
//! response by the eigensystem realisation algorithm (Ho–Kalman: SVD of the
//! Hankel matrix of the response, nalgebra eigenvalues of the realised state
//! matrix). It sees every mode the plant can excite; modes internal to the
//! controller that no plant signal reaches (they do not depend on the
//! mismatch) are not in it.
//!
//! **λ for robustness.** [`smallest_lambda`] finds the smallest SP-H filter
//! time constant λ meeting a required margin `min Φ/|Δ|`, and runs Fig. 5
//! with it to show the price in disturbance rejection.

use nalgebra::DMatrix;
use num_complex::Complex64;
use serde::{Deserialize, Serialize};
use sph_core::tuning::h_gain;
use sph_core::{
    AnyScheme, DsmcIsConfig, Error, HDiscretisation, PdGains, Plant, Reason, Scheme, SmithConfig,
    SpFConfig, SpImpactConfig, SpPidConfig,
};

use crate::linear::{simulate_linear, simulate_scheme, Disturbance, LinearConfig, Result};

/// The schemes Fig. 7 plots (SP + P, SP + PID of ref. \[12\], SP-H + P).
pub const FIG7_SCHEMES: [&str; 3] = ["sp", "sp-pid", "sp-h"];
/// Every scheme Φ is defined for, in table order.
pub const ROBUST_SCHEMES: [&str; 6] = ["sp", "sp-pid", "sp-h", "sp-f", "sp-impact", "dsmc-is"];

/// A log-spaced frequency grid, rad/s.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FrequencyGrid {
    /// Lowest frequency, rad/s (> 0).
    pub min_rad_s: f64,
    /// Highest frequency, rad/s.
    pub max_rad_s: f64,
    /// Number of points (≥ 2).
    pub points: usize,
}

impl Default for FrequencyGrid {
    /// 0.01–1000 rad/s, 4001 points (200 per decade).
    fn default() -> Self {
        FrequencyGrid {
            min_rad_s: 1e-2,
            max_rad_s: 1e3,
            points: 4001,
        }
    }
}

impl FrequencyGrid {
    /// The frequencies, rad/s.
    pub fn omegas(&self) -> Result<Vec<f64>> {
        if !(self.min_rad_s.is_finite() && self.min_rad_s > 0.0) {
            return Err(Error::new("min_rad_s", Reason::NotPositive, self.min_rad_s));
        }
        if !(self.max_rad_s.is_finite() && self.max_rad_s > self.min_rad_s) {
            return Err(Error::new("max_rad_s", Reason::OutOfRange, self.max_rad_s));
        }
        if self.points < 2 || self.points > 10_000_000 {
            return Err(Error::new("points", Reason::OutOfRange, self.points as f64));
        }
        let (a, b) = (self.min_rad_s.ln(), self.max_rad_s.ln());
        let n = self.points - 1;
        Ok((0..=n)
            .map(|i| (a + (b - a) * i as f64 / n as f64).exp())
            .collect())
    }
}

/// The plant with inertia `factor·J0` (A and B divided by `factor`), same delay.
pub fn inertia_mismatch(model: &Plant, factor: f64) -> Result<Plant> {
    if !(factor.is_finite() && factor > 0.0) {
        return Err(Error::new("factor", Reason::NotPositive, factor));
    }
    Plant::new(model.a / factor, model.b / factor, model.delay_s)
}

fn jw(omega: f64) -> Complex64 {
    Complex64::new(0.0, omega)
}

/// `Ĝ(s) = A/(s(s+B))`.
fn g_hat(p: &Plant, s: Complex64) -> Complex64 {
    p.a / (s * (s + p.b))
}

/// `Δ(jω)` of eq. 24 for the true `plant` against `model`.
pub fn delta(model: &Plant, plant: &Plant, omega_rad_s: f64) -> Complex64 {
    let s = jw(omega_rad_s);
    let ratio = g_hat(plant, s) / g_hat(model, s);
    ratio * (-s * (plant.delay_s - model.delay_s)).exp() - 1.0
}

/// `Kp + Kd·s/(1 + Tf·s)`.
fn pd(g: &sph_core::PdGains, s: Complex64) -> Complex64 {
    g.kp + g.kd * s / (1.0 + g.tf_s * s)
}

/// Φ(ω) of `scheme` (see the module table) with the design of `cfg`.
pub fn phi(scheme: &str, cfg: &SmithConfig, omega_rad_s: f64) -> Result<f64> {
    let m = &cfg.model;
    let s = jw(omega_rad_s);
    let g0 = g_hat(m, s);
    let c = pd(&cfg.gains, s);
    let v = match scheme {
        "sp" => (1.0 + c * g0).norm() / (c * g0).norm(),
        "sp-h" => {
            let k = h_gain(m, cfg.gains.kp, m.delay_s)?;
            let h = k * s / (1.0 + cfg.lambda_s * s);
            (1.0 + c * g0).norm() / ((c + h) * g0).norm()
        }
        "sp-pid" => {
            let p = SpPidConfig::exact(*m, cfg.ts_s)?.gains;
            let cp = p.kp + p.ki / s + p.kd * s / (1.0 + p.tf_s * s);
            (1.0 + cp * g0).norm() / (cp * g0).norm()
        }
        "sp-f" => {
            let f = SpFConfig::from_smith(cfg)?;
            let (num, den) = f.fr_minus_one(m.delay_s);
            let fr = 1.0 + eval(&num, s) / eval(&den, s);
            (1.0 + c * g0).norm() / (c * fr * g0).norm()
        }
        "sp-impact" => {
            let f = SpImpactConfig::from_smith(cfg)?;
            let (num, den) = f.w(m.delay_s);
            1.0 / (eval(&num, s) / eval(&den, s)).norm()
        }
        "dsmc-is" => {
            let d = DsmcIsConfig::from_smith(cfg)?;
            let h = pd(&d.compensator, s);
            let l0 = (-s * m.delay_s).exp();
            (1.0 + h * g0 * l0).norm() / (h * g0).norm()
        }
        _ => return Err(Error::new("scheme", Reason::OutOfRange, f64::NAN)),
    };
    if v.is_finite() {
        Ok(v)
    } else {
        Err(Error::new("omega_rad_s", Reason::OutOfRange, omega_rad_s))
    }
}

/// The name of `scheme` and the Smith configuration from which [`phi`]
/// rebuilds exactly the design it implements.
///
/// SP and SP-H carry one; SP-F and SP-IMPACT put their filter time constant
/// (`T_f`, `T0`) in `lambda_s`, as [`AnyScheme::by_name`] reads it. SP-PID
/// and DSMC-IS are rebuilt from the model and sample time by their default
/// tuning only: a design whose PID gains differ from it is refused as
/// `gains`, one whose sliding-mode or inner-PD parameters differ as
/// `compensator` (both [`Reason::OutOfRange`]). DSMC-IS's C(s) follows from
/// its surface weights: `Kp = λ0/A0`, `Kd = (λ1 − B0)/A0`.
pub fn design_of<const N: usize>(
    scheme: &AnyScheme<f64, N>,
) -> Result<(&'static str, SmithConfig)> {
    let smith = |model, ts_s, gains, lambda_s, output_limit_v| SmithConfig {
        model,
        ts_s,
        gains,
        lambda_s,
        h_method: HDiscretisation::Tustin,
        output_limit_v,
    };
    let cfg = match scheme {
        AnyScheme::Sp(s) => *s.config(),
        AnyScheme::SpH(s) => *s.config(),
        AnyScheme::SpF(s) => {
            let c = s.config();
            smith(c.model, c.ts_s, c.gains, c.filter_s, c.output_limit_v)
        }
        AnyScheme::SpImpact(s) => {
            let c = s.config();
            smith(c.model, c.ts_s, c.gains, c.t0_s, c.output_limit_v)
        }
        AnyScheme::SpPid(s) => {
            let c = s.config();
            if SpPidConfig::exact(c.model, c.ts_s)?.gains != c.gains {
                return Err(Error::new("gains", Reason::OutOfRange, f64::NAN));
            }
            SmithConfig::exact(c.model, c.ts_s)?
        }
        AnyScheme::DsmcIs(s) => {
            let c = s.config();
            let gains = PdGains {
                kp: c.lambda0_per_s2 / c.model.a,
                kd: (c.lambda1_per_s - c.model.b) / c.model.a,
                tf_s: 0.0,
            };
            let sc = smith(c.model, c.ts_s, gains, 0.05, c.output_limit_v);
            let d = DsmcIsConfig::from_smith(&sc)?;
            let same = |x: f64, y: f64| (x - y).abs() <= 1e-12 * x.abs().max(y.abs());
            if !(same(d.switching_gain_v, c.switching_gain_v)
                && same(d.boundary_rad_s, c.boundary_rad_s)
                && d.compensator == c.compensator)
            {
                return Err(Error::new("compensator", Reason::OutOfRange, f64::NAN));
            }
            sc
        }
        #[allow(unreachable_patterns)]
        _ => return Err(Error::new("scheme", Reason::OutOfRange, f64::NAN)),
    };
    Ok((scheme.name(), cfg))
}

/// A polynomial in s, ascending powers.
fn eval(p: &[f64; 4], s: Complex64) -> Complex64 {
    p.iter()
        .rev()
        .fold(Complex64::new(0.0, 0.0), |acc, c| acc * s + c)
}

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
    let omegas = grid.omegas()?;
    let mut phis = Vec::with_capacity(omegas.len());
    let mut deltas = Vec::with_capacity(omegas.len());
    let (mut best, mut at) = (f64::INFINITY, f64::NAN);
    for &w in &omegas {
        let p = phi(scheme, cfg, w)?;
        let d = delta(&cfg.model, plant, w).norm();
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

impl RobustnessTable {
    /// A fixed-width text table.
    pub fn to_text(&self) -> String {
        let mut s = String::from("scheme      min_margin  omega_at_min_rad_s\n");
        for c in &self.curves {
            s.push_str(&format!(
                "{:<10} {:>11.4} {:>19.4}\n",
                c.scheme, c.min_margin, c.omega_at_min_rad_s
            ));
        }
        s
    }
}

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
    let ts = ctl.ts_s;
    let cfg = LinearConfig {
        plant: *plant,
        controller: ctl,
        reference_rad: 0.0,
        disturbance: Disturbance::Pulse {
            amplitude_v: 1.0,
            width_s: ts,
        },
        disturbance_time_s: 0.0,
        duration_s: ts * (4 * ERA_SAMPLES) as f64,
        substeps: 1,
    };
    let run = simulate_linear(scheme, &cfg)?;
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
    lc.plant = Plant::new(cfg.model.a, cfg.model.b, cfg.model.delay_s)?;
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
