//! One linear experiment: the scheme at `Ts` against the exact plant, the
//! held voltage reaching it `L` later (switching mid-sample), and the
//! metrics of the error after the disturbance on a fine grid.

use serde::{Deserialize, Serialize};
use sph_core::{AnyScheme, Error, Plant, Reason, Result, Scheme, SmithConfig, SpPid, SpPidConfig};

use super::disturbance::Disturbance;
use super::plant::{ExactPlant, IntervalCache};

/// Capacity of the predictors' delay line, samples (200 ms at 25 ms).
pub const DELAY_CAPACITY: usize = 8;

/// One linear experiment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearConfig {
    /// The true plant (A, B and its delay L). Nominal: the model's.
    pub plant: Plant,
    /// The controller design (model, Ts, C(s), λ, output limit).
    pub controller: SmithConfig,
    /// Reference step, rad (from t = 0).
    pub reference_rad: f64,
    /// The input disturbance.
    pub disturbance: Disturbance,
    /// Its onset, s.
    pub disturbance_time_s: f64,
    /// Length of the run, s.
    pub duration_s: f64,
    /// Points per sample of the fine grid for the metrics (25: 1 ms).
    pub substeps: usize,
}

impl LinearConfig {
    /// Fig. 5: nominal plant with its exact delay, Ts = 25 ms, r = π rad,
    /// d = 2 V at t = 2 s, 20 s, no saturation.
    pub fn fig5() -> Self {
        let mut controller = SmithConfig::paper_exact();
        controller.output_limit_v = 1e9;
        LinearConfig {
            plant: Plant::paper(),
            controller,
            reference_rad: core::f64::consts::PI,
            disturbance: Disturbance::Step { amplitude_v: 2.0 },
            disturbance_time_s: 2.0,
            duration_s: 20.0,
            substeps: 25,
        }
    }

    /// Fig. 6: as [`fig5`](Self::fig5) with a ramp of 1 V/s from t = 2 s.
    pub fn fig6() -> Self {
        LinearConfig {
            disturbance: Disturbance::Ramp { slope_v_per_s: 1.0 },
            ..Self::fig5()
        }
    }

    fn validate(&self) -> Result<()> {
        Plant::new(self.plant.a, self.plant.b, self.plant.delay_s)?;
        let pos = |p: &'static str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(Error::new(p, Reason::NotPositive, v))
            }
        };
        pos("ts_s", self.controller.ts_s)?;
        pos("duration_s", self.duration_s)?;
        if !self.reference_rad.is_finite() {
            return Err(Error::new(
                "reference_rad",
                Reason::NotFinite,
                self.reference_rad,
            ));
        }
        if !(self.disturbance_time_s.is_finite() && self.disturbance_time_s >= 0.0) {
            return Err(Error::new(
                "disturbance_time_s",
                Reason::Negative,
                self.disturbance_time_s,
            ));
        }
        if self.substeps == 0 || self.substeps > 10_000 {
            return Err(Error::new(
                "substeps",
                Reason::OutOfRange,
                self.substeps as f64,
            ));
        }
        if self.duration_s / self.controller.ts_s > 1e7 {
            return Err(Error::new(
                "duration_s",
                Reason::OutOfRange,
                self.duration_s,
            ));
        }
        self.disturbance.validate()
    }
}

/// The metrics of one run (one row of the Fig. 5/6 tables).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LinearMetrics {
    /// Scheme name.
    pub scheme: String,
    /// Error `r − θ` at the end of the run, rad (the steady-state error when
    /// the loop settles; see `drift_rad_s`).
    pub sse_rad: f64,
    /// Peak `|r − θ|` after the disturbance onset, rad.
    pub peak_error_rad: f64,
    /// `∫|r − θ| dt` from the disturbance onset to the end, rad·s.
    pub iae_rad_s: f64,
    /// Time from the disturbance onset after which `|r − θ|` stays within
    /// `settling_band_rad` for good, s; `None` if not within it at the end,
    /// or without a band.
    pub settling_s: Option<f64>,
    /// Slope of the error over the last second, rad/s (≈ 0 when settled;
    /// non-zero when the error grows without bound).
    pub drift_rad_s: f64,
    /// The settling band, rad: one count of the true plant's encoder
    /// (the controller model's when the true plant has none;
    /// [`settling_band_rad`]); `None` without an encoder.
    #[serde(default)]
    pub settling_band_rad: Option<f64>,
}

/// The settling band of a run of `cfg`, rad: one count of the encoder of
/// the true plant, else of the controller's model; `None` if neither has
/// one (no band is assumed).
pub fn settling_band_rad(cfg: &LinearConfig) -> Option<f64> {
    cfg.plant
        .rad_per_count()
        .or_else(|| cfg.controller.model.rad_per_count())
}

/// One run with its curves (sampled at the controller instants `k·Ts`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LinearRun {
    /// The metrics.
    pub metrics: LinearMetrics,
    /// Time, s.
    pub t_s: Vec<f64>,
    /// Reference θ*, rad.
    pub reference_rad: Vec<f64>,
    /// Plant output θ, rad.
    pub output_rad: Vec<f64>,
    /// Controller output u (before the delay), V.
    pub command_v: Vec<f64>,
    /// Input disturbance d(t) (before the delay), V.
    pub disturbance_v: Vec<f64>,
    /// The scheme's disturbance estimate d̂, V.
    pub disturbance_estimate_v: Vec<f64>,
}

/// Builds scheme `name` (any of [`sph_core::SCHEME_NAMES`]) for the linear
/// comparison: [`AnyScheme::by_name`] from `controller`, except that the
/// command limit of sp-pid (8.41 V by default) is raised to
/// `controller.output_limit_v`, so that no scheme saturates.
pub fn build_scheme(
    name: &str,
    controller: &SmithConfig,
) -> Result<AnyScheme<f64, DELAY_CAPACITY>> {
    if name == "sp-pid" {
        let mut c = SpPidConfig::exact(controller.model, controller.ts_s)?;
        c.command_limit_v = controller.output_limit_v;
        return Ok(AnyScheme::SpPid(SpPid::new(&c)?));
    }
    AnyScheme::by_name(name, controller)
}

/// Runs scheme `name` (any of [`sph_core::SCHEME_NAMES`]) built by
/// [`build_scheme`] from `cfg.controller`.
pub fn simulate_linear(name: &str, cfg: &LinearConfig) -> Result<LinearRun> {
    simulate_scheme(build_scheme(name, &cfg.controller)?, cfg)
}

/// `⌊x⌋` for |x| < 2^63, without libm (x86-64's baseline has no rounding
/// instruction, and `f64::floor` is a library call there).
#[inline]
fn floor_i64(x: f64) -> i64 {
    let t = x as i64;
    if (t as f64) > x {
        t - 1
    } else {
        t
    }
}

/// Runs an already-built scheme (for designs [`AnyScheme::by_name`] does not
/// cover).
pub fn simulate_scheme<S: Scheme<f64>>(scheme: S, cfg: &LinearConfig) -> Result<LinearRun> {
    simulate_scheme_noisy(scheme, cfg, &[])
}

/// As [`simulate_scheme`], with `measurement_noise_rad[k]` added to the
/// angle the controller reads at sample k (0 after the slice ends); the
/// metrics and `output_rad` stay those of the true angle.
pub fn simulate_scheme_noisy<S: Scheme<f64>>(
    mut scheme: S,
    cfg: &LinearConfig,
    measurement_noise_rad: &[f64],
) -> Result<LinearRun> {
    cfg.validate()?;
    if let Some(bad) = measurement_noise_rad.iter().find(|v| !v.is_finite()) {
        return Err(Error::new("measurement_noise_rad", Reason::NotFinite, *bad));
    }
    let ts = cfg.controller.ts_s;
    let inv_ts = 1.0 / ts;
    let l = cfg.plant.delay_s;
    let td = cfg.disturbance_time_s;
    let n = (cfg.duration_s / ts).round() as usize;
    let m = cfg.substeps;
    let h = ts / m as f64;
    let r = cfg.reference_rad;
    let mut plant = ExactPlant::new(cfg.plant.a, cfg.plant.b);
    // The loop keeps what depends on it; the other curves follow from the
    // sample times after it.
    let mut us: Vec<f64> = Vec::with_capacity(n);
    let mut output_rad: Vec<f64> = Vec::with_capacity(n);
    let mut estimate_v: Vec<f64> = Vec::with_capacity(n);
    // Fine grid of the error, for t ≥ td.
    let mut grid: Vec<(f64, f64)> = Vec::with_capacity(n * m + 1);
    // Breakpoints of the plant input inside a sample, as offsets from its
    // start: the delayed ZOH edge falls `phase` after every sample instant,
    // the disturbance's kinks once each. Working in offsets keeps the
    // interval lengths the same from sample to sample, so `cache` evaluates
    // each length's closed forms once.
    let phase = l - (l / ts).floor() * ts;
    let mut cache = IntervalCache::new(cfg.plant.b);
    // n ≤ 1e7 (validate): i64 → f64 is one instruction, usize → f64 is not.
    for k in 0..n as i64 {
        let t0 = k as f64 * ts;
        let y = plant.theta_rad;
        if t0 >= td - 1e-12 {
            grid.push((t0, r - y));
        }
        let noise = usize::try_from(k)
            .ok()
            .and_then(|i| measurement_noise_rad.get(i))
            .copied()
            .unwrap_or(0.0);
        let u = scheme.step(r, y + noise);
        if !u.is_finite() {
            return Err(Error::new("command_v", Reason::NotFinite, u));
        }
        us.push(u);
        output_rad.push(y);
        estimate_v.push(scheme.signals().disturbance_estimate_v);
        // At most three breaks (the ZOH edge, two kinks), then the end.
        let mut breaks = [ts; 4];
        let mut nb = 0;
        let inside = |te: f64| te > 1e-12 && te < ts - 1e-12;
        let [onset, end] = cfg.disturbance.breaks();
        for te in [phase, td + l + onset - t0, td + l + end - t0] {
            if let (true, Some(slot)) = (inside(te), breaks.get_mut(nb)) {
                *slot = te;
                nb += 1;
            }
        }
        if let Some(found) = breaks.get_mut(..nb) {
            found.sort_by(f64::total_cmp);
        }
        let mut ta = 0.0;
        let mut next_grid = 1usize;
        for &tb in breaks.iter().take(nb + 1) {
            if tb <= ta {
                continue;
            }
            // Input on (ta, tb): held u[j] and d, both seen through the delay.
            let mid = t0 + 0.5 * (ta + tb);
            let uj = usize::try_from(floor_i64((mid - l) * inv_ts))
                .ok()
                .and_then(|j| us.get(j).copied())
                .unwrap_or(0.0);
            let (dm, rho) = cfg.disturbance.at(mid - l - td);
            let d0 = dm - rho * (0.5 * (tb - ta));
            let u0 = uj + d0;
            // Grid points in (ta, tb].
            while next_grid <= m {
                let tg = if next_grid == m {
                    ts
                } else {
                    next_grid as f64 * h
                };
                if tg > tb + 1e-12 {
                    break;
                }
                if t0 + tg >= td - 1e-12 && next_grid < m {
                    let (th, _) = plant.peek_over(&cache.get(tg - ta), u0, rho);
                    grid.push((t0 + tg, r - th));
                }
                next_grid += 1;
            }
            plant.advance_over(&cache.get(tb - ta), u0, rho);
            ta = tb;
        }
    }
    let t_s: Vec<f64> = (0..n as i64).map(|k| k as f64 * ts).collect();
    let mut run = LinearRun {
        metrics: LinearMetrics {
            scheme: scheme.name().to_string(),
            sse_rad: 0.0,
            peak_error_rad: 0.0,
            iae_rad_s: 0.0,
            settling_s: None,
            drift_rad_s: 0.0,
            settling_band_rad: settling_band_rad(cfg),
        },
        reference_rad: vec![r; n],
        output_rad,
        command_v: us,
        disturbance_v: t_s.iter().map(|&t| cfg.disturbance.at(t - td).0).collect(),
        disturbance_estimate_v: estimate_v,
        t_s,
    };
    let t_end = n as f64 * ts;
    grid.push((t_end, r - plant.theta_rad));
    // Metrics.
    let mut iae = 0.0;
    let mut peak: f64 = 0.0;
    let mut last_out: Option<f64> = None;
    for w in grid.windows(2) {
        if let [(ta, ea), (tb, eb)] = *w {
            iae += 0.5 * (tb - ta) * (ea.abs() + eb.abs());
        }
    }
    let band = run.metrics.settling_band_rad;
    for &(t, e) in &grid {
        peak = peak.max(e.abs());
        if band.is_some_and(|b| e.abs() > b) {
            last_out = Some(t);
        }
    }
    let e_end = r - plant.theta_rad;
    let e_before = grid
        .iter()
        .rev()
        .find(|(t, _)| *t <= t_end - 1.0 + 1e-9)
        .map(|&(_, e)| e)
        .unwrap_or(e_end);
    run.metrics.sse_rad = e_end;
    run.metrics.peak_error_rad = peak;
    run.metrics.iae_rad_s = iae;
    run.metrics.settling_s = match band {
        Some(b) if e_end.abs() <= b => Some(last_out.map_or(0.0, |t| t - td)),
        _ => None,
    };
    run.metrics.drift_rad_s = (e_end - e_before) / 1.0f64.min(t_end);
    Ok(run)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_configs_are_refused() {
        let mut c = LinearConfig::fig5();
        c.duration_s = 0.0;
        assert!(simulate_linear("sp-h", &c).is_err());
        let mut c = LinearConfig::fig5();
        c.substeps = 0;
        assert!(simulate_linear("sp-h", &c).is_err());
        assert!(simulate_linear("nope", &LinearConfig::fig5()).is_err());
        let mut c = LinearConfig::fig5();
        c.disturbance = Disturbance::Pulse {
            amplitude_v: 1.0,
            width_s: -1.0,
        };
        assert!(simulate_linear("sp", &c).is_err());
    }
}
