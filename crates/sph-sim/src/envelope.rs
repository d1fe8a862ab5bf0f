//! The operating envelope (docs/envelope.md): Monte Carlo sweeps of a
//! scenario over slope, payload, motor and delay spread and the trajectory
//! (length and travel heading), one sweep per direction of the slope, run by
//! the [`sweep`](crate::sweep) engine; per (heading, scheme) the fraction of
//! runs meeting the band criterion, the worst final errors, the median RMSE and
//! the worst runs with the keys that replay each.
//!
//! The envelope's **band criterion** ([`meets_band_criterion`],
//! [`band_criterion`]; "in band" in the CLI's output and JSON keys): at the
//! last sample every wheel's measured error
//! (its reference minus its encoder reading, what its own friction
//! compensator sees: [`Metrics::wheel_encoder_sse_pulses`]) within
//! ±[`BAND_WHEEL_PULSES`] pulses, and the true chassis error within
//! [`BAND_TRUE_PULSES`] pulses of travel. The **chassis criterion**
//! ([`meets_chassis_criterion`], [`chassis_criterion`]) judges the chassis instead: its odometry error
//! (from the four encoders) within ±[`BAND_ENCODER_PULSES`] pulses and the
//! true error within [`BAND_TRUE_PULSES`]; it passes a run with one wheel
//! outside its band when the other three pull the odometry back in.
//!
//! Every heading draws the same runs (same seed, same run indices): the
//! cells of one scheme differ only by the direction of the slope.
//!
//! ```
//! use sph_sim::envelope::EnvelopeSpec;
//! use sph_sim::Scenario;
//! let base = Scenario::paper()
//!     .with_assignments(&["trajectory.hold_s = 0.5"])
//!     .unwrap();
//! let mut spec = EnvelopeSpec::new(base, 2);
//! spec.headings_deg = vec![0.0, 180.0];
//! spec.schemes = vec![sph_sim::SchemeName::SpH];
//! spec.distance_m = sph_sim::sweep::Range::new(0.05, 0.1);
//! let e = spec.run(1, None).unwrap();
//! assert_eq!(e.cells.len(), 2);
//! assert_eq!(e.cells[1].ascent_heading_deg, 180.0);
//! ```

use serde::{Deserialize, Serialize};
use sph_core::SchemeName;

use crate::error::{Error, Result};
use crate::metrics::Metrics;
use crate::scenario::{keys, Scenario};
use crate::sweep::{quantile, Range, SweepSpec, SweepTable, Vary};

/// Each wheel's measured error band at the end, encoder pulses (the
/// friction compensator's default band, `friction.band_pulses`).
pub const BAND_WHEEL_PULSES: f64 = 2.0;
/// The chassis criterion's odometry error band at the end, encoder pulses
/// of travel.
pub const BAND_ENCODER_PULSES: f64 = 2.0;
/// True chassis error band at the end, pulses of travel (both criteria).
pub const BAND_TRUE_PULSES: f64 = 3.0;
/// Worst runs kept per cell (the runs failing the band criterion first).
pub const WORST_RUNS: usize = 5;
/// The slope's direction of ascent as [`EnvelopeSpec::one_sweep`] draws it,
/// degrees: the whole circle (0: the robot's 0° travel heading uphill).
pub const ONE_SWEEP_ASCENT_HEADING_DEG: Range = Range { lo: 0.0, hi: 360.0 };

/// What the envelope draws, and over which directions of the slope.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EnvelopeSpec {
    /// The scenario every run starts from (its `terrain.ascent_heading_deg`
    /// is set per cell).
    pub scenario: Scenario,
    /// Runs per heading.
    pub runs: usize,
    /// Seed of the draws (the same draws at every heading).
    pub seed: u64,
    /// Schemes run on every draw (serialised as their names).
    #[serde(with = "crate::names::schemes_text")]
    pub schemes: Vec<SchemeName>,
    /// Directions of steepest ascent, degrees (0: the robot's 0° travel
    /// heading points uphill).
    pub headings_deg: Vec<f64>,
    /// Slope, degrees (0–20).
    pub slope_deg: Range,
    /// Payload, kg (0–3.28).
    pub payload_kg: Range,
    /// Motor-to-motor spread of every scale (0.1: ±10 %).
    pub motor_spread: f64,
    /// Delay spread, s (0.005: ±5 ms).
    pub delay_spread_s: f64,
    /// Trajectory length, m (0.3–2).
    pub distance_m: Range,
    /// Travel heading, degrees (0–360).
    pub travel_heading_deg: Range,
}

impl EnvelopeSpec {
    /// The shipped envelope: `runs` draws at each of the 8 headings 0°, 45°,
    /// … 315°, schemes `sp-pid` and `sp-h`, seed 0.
    pub fn new(scenario: Scenario, runs: usize) -> Self {
        EnvelopeSpec {
            scenario,
            runs,
            seed: 0,
            schemes: vec![SchemeName::SpPid, SchemeName::SpH],
            headings_deg: (0..8).map(|k| 45.0 * f64::from(k)).collect(),
            slope_deg: Range::new(0.0, 20.0),
            payload_kg: Range::new(0.0, 3.28),
            motor_spread: 0.1,
            delay_spread_s: 0.005,
            distance_m: Range::new(0.3, 2.0),
            travel_heading_deg: Range::new(0.0, 360.0),
        }
    }

    /// The sweep of heading `heading_deg`.
    pub fn sweep(&self, heading_deg: f64) -> Result<SweepSpec> {
        if !heading_deg.is_finite() {
            return Err(Error::key(
                "headings_deg",
                format!("must be finite (got {heading_deg})"),
            ));
        }
        let mut s = self.scenario.clone();
        s.terrain.ascent_heading_deg = heading_deg;
        let mut spec = SweepSpec::new(s, self.runs);
        spec.schemes = self.schemes.clone();
        spec.seed = self.seed;
        spec.slope_deg = Some(self.slope_deg);
        spec.payload_kg = Some(self.payload_kg);
        spec.motor_spread = self.motor_spread;
        spec.delay_spread_s = self.delay_spread_s;
        spec.vary = vec![
            Vary {
                key: "trajectory.distance_m".into(),
                range: self.distance_m,
            },
            Vary {
                key: "trajectory.heading_deg".into(),
                range: self.travel_heading_deg,
            },
        ];
        Ok(spec)
    }

    /// The envelope as one sweep: [`sweep`](Self::sweep)'s draws, and the
    /// slope's direction of ascent drawn too, over
    /// [`ONE_SWEEP_ASCENT_HEADING_DEG`] (the first `vary` key), instead of
    /// one sweep per heading of [`headings_deg`](Self::headings_deg). Every
    /// other draw is the one the per-heading sweeps make (a drawn number
    /// depends on its key, not on the other keys): run `i` is run `i` of
    /// the sweep at its drawn heading.
    pub fn one_sweep(&self) -> Result<SweepSpec> {
        let mut spec = self.sweep(self.scenario.terrain.ascent_heading_deg)?;
        spec.vary.insert(
            0,
            Vary {
                key: "terrain.ascent_heading_deg".into(),
                range: ONE_SWEEP_ASCENT_HEADING_DEG,
            },
        );
        Ok(spec)
    }

    /// Checks every heading's sweep before any run.
    pub fn validate(&self) -> Result<()> {
        if self.headings_deg.is_empty() {
            return Err(Error::key("headings_deg", "must not be empty"));
        }
        for h in &self.headings_deg {
            self.sweep(*h)?.validate()?;
        }
        Ok(())
    }

    /// The scenario of run `run` at heading `heading_deg`, exactly as run.
    pub fn scenario(&self, heading_deg: f64, run: usize) -> Result<Scenario> {
        self.sweep(heading_deg)?.scenario(run)
    }

    /// The `KEY=VALUE` assignments that turn [`EnvelopeSpec::scenario`]'s
    /// base into run `run` at `heading_deg` (for `sph-sim run ... --set`):
    /// the heading, the slope, the payload, the five spreads, the delay
    /// offsets, the trajectory's length and heading.
    pub fn replay_keys(&self, heading_deg: f64, run: usize) -> Result<Vec<String>> {
        let s = self.scenario(heading_deg, run)?;
        let k = keys(&s)?;
        let names = [
            "terrain.ascent_heading_deg",
            "terrain.slope_deg",
            "robot.payload_kg",
            "spread.torque_constant_scale",
            "spread.rotor_inertia_scale",
            "spread.viscous_scale",
            "spread.stiction_scale",
            "spread.coulomb_scale",
            "spread.delay_offset_s",
            "trajectory.distance_m",
            "trajectory.heading_deg",
        ];
        Ok(names
            .iter()
            .filter_map(|n| k.get(*n).map(|v| format!("{n}={v}")))
            .map(|s| s.replace(' ', ""))
            .collect())
    }

    /// Runs every heading on `threads` threads; `progress` gets the runs
    /// done so far (over all headings).
    pub fn run(
        &self,
        threads: usize,
        progress: Option<&(dyn Fn(usize) + Sync)>,
    ) -> Result<Envelope> {
        self.validate()?;
        let pulse_mm = self.scenario.pulse_mm()?;
        let mut cells = Vec::new();
        for (j, h) in self.headings_deg.iter().enumerate() {
            let spec = self.sweep(*h)?;
            let offset = j * self.runs;
            let tick = |done: usize| {
                if let Some(p) = progress {
                    p(offset + done);
                }
            };
            let t = spec.run(threads, Some(&tick))?;
            for scheme in &self.schemes {
                cells.push(cell(&t, *h, *scheme, pulse_mm));
            }
        }
        Ok(Envelope { pulse_mm, cells })
    }
}

/// One run of a cell (a worst or failing one).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EnvelopeRun {
    /// Run index (replay it with [`EnvelopeSpec::replay_keys`]).
    pub run: usize,
    /// Measured (encoder odometry) final error, mm (NaN if the run failed).
    pub encoder_sse_mm: f64,
    /// Largest final measured error of the four wheels, pulses (NaN if the
    /// run failed).
    pub wheel_encoder_sse_pulses: f64,
    /// True final error, mm.
    pub sse_mm: f64,
    /// RMSE, mm.
    pub rmse_mm: f64,
    /// Meets the band criterion ([`meets_band_criterion`]: every wheel,
    /// and the true error); JSON key `in_band`.
    #[serde(rename = "in_band")]
    pub meets_band_criterion: bool,
    /// Meets the chassis criterion ([`meets_chassis_criterion`]); JSON key
    /// `in_band_chassis`.
    #[serde(rename = "in_band_chassis")]
    pub meets_chassis_criterion: bool,
    /// Why the run failed (no metrics), or `None`.
    pub failure: Option<String>,
}

/// One (heading, scheme) cell.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EnvelopeCell {
    /// Direction of steepest ascent, degrees.
    pub ascent_heading_deg: f64,
    /// The scheme (serialised as its name).
    #[serde(with = "crate::names::scheme_text")]
    pub scheme: SchemeName,
    /// In-band rule the scheme ran with.
    pub friction: String,
    /// Runs.
    pub runs: usize,
    /// Runs meeting the band criterion ([`meets_band_criterion`]) / runs
    /// (a failed run does not); JSON key `in_band_fraction`.
    #[serde(rename = "in_band_fraction")]
    pub band_criterion_fraction: f64,
    /// Runs meeting the chassis criterion ([`meets_chassis_criterion`]) /
    /// runs; JSON key `in_band_chassis`.
    #[serde(rename = "in_band_chassis")]
    pub chassis_criterion_fraction: f64,
    /// Largest measured final error (chassis odometry), mm.
    pub worst_encoder_sse_mm: f64,
    /// Largest final measured error of any wheel, pulses.
    pub worst_wheel_encoder_sse_pulses: f64,
    /// Largest true final error, mm.
    pub worst_sse_mm: f64,
    /// Median RMSE over the runs, mm.
    pub median_rmse_mm: f64,
    /// Runs that failed (no metrics).
    pub failed: usize,
    /// Up to [`WORST_RUNS`] runs: every one failing the band criterion first (largest
    /// wheel error first), then the worst inside.
    pub worst_runs: Vec<EnvelopeRun>,
    /// Every run failing the band criterion (indices).
    pub outside_runs: Vec<usize>,
}

/// The envelope: one cell per (heading, scheme), headings in order.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Envelope {
    /// One encoder pulse of travel, mm.
    pub pulse_mm: f64,
    /// The cells.
    pub cells: Vec<EnvelopeCell>,
}

/// The band criterion: true if a run ended with every wheel's final
/// measured error within ±[`BAND_WHEEL_PULSES`] pulses
/// (`wheel_encoder_sse_pulses`, pulses) and the true chassis error within
/// [`BAND_TRUE_PULSES`] pulses (`sse_mm`, mm; `pulse_mm` a pulse of travel).
/// NaN (a failed run) is outside.
pub fn band_criterion(wheel_encoder_sse_pulses: f64, sse_mm: f64, pulse_mm: f64) -> bool {
    wheel_encoder_sse_pulses <= BAND_WHEEL_PULSES && sse_mm <= BAND_TRUE_PULSES * pulse_mm
}

/// The chassis criterion: true if a run ended with the chassis
/// odometry error within ±[`BAND_ENCODER_PULSES`] pulses (`encoder_sse_mm`,
/// mm) and the true error within [`BAND_TRUE_PULSES`] (`sse_mm`, mm),
/// `pulse_mm` a pulse of travel. NaN (a failed run) is outside.
pub fn chassis_criterion(encoder_sse_mm: f64, sse_mm: f64, pulse_mm: f64) -> bool {
    encoder_sse_mm <= BAND_ENCODER_PULSES * pulse_mm && sse_mm <= BAND_TRUE_PULSES * pulse_mm
}

/// The band criterion on a run's metrics ([`band_criterion`]: every
/// wheel within its band, and the true error), `pulse_mm` a pulse of travel
/// ([`Scenario::pulse_mm`]).
pub fn meets_band_criterion(m: &Metrics, pulse_mm: f64) -> bool {
    band_criterion(m.wheel_encoder_sse_pulses, m.sse_mm, pulse_mm)
}

/// The chassis criterion on a run's metrics ([`chassis_criterion`]).
pub fn meets_chassis_criterion(m: &Metrics, pulse_mm: f64) -> bool {
    chassis_criterion(m.encoder_sse_mm, m.sse_mm, pulse_mm)
}

fn cell(t: &SweepTable, heading_deg: f64, scheme: SchemeName, pulse_mm: f64) -> EnvelopeCell {
    let col = |name: &str| t.metric(scheme, name).unwrap_or_default().to_vec();
    let (enc, wheel, sse, rmse) = (
        col("encoder_sse_mm"),
        col("wheel_encoder_sse_pulses"),
        col("sse_mm"),
        col("rmse_mm"),
    );
    let n = t.runs;
    let get = |v: &[f64], k: usize| v.get(k).copied().unwrap_or(f64::NAN);
    let mut runs: Vec<EnvelopeRun> = (0..n)
        .map(|k| EnvelopeRun {
            run: t.first_run + k,
            encoder_sse_mm: get(&enc, k),
            wheel_encoder_sse_pulses: get(&wheel, k),
            sse_mm: get(&sse, k),
            rmse_mm: get(&rmse, k),
            meets_band_criterion: band_criterion(get(&wheel, k), get(&sse, k), pulse_mm),
            meets_chassis_criterion: chassis_criterion(get(&enc, k), get(&sse, k), pulse_mm),
            failure: t
                .failures
                .iter()
                .find(|f| f.scheme == scheme && f.run == t.first_run + k)
                .map(|f| f.reason.clone()),
        })
        .collect();
    let inside = runs.iter().filter(|r| r.meets_band_criterion).count();
    let inside_chassis = runs.iter().filter(|r| r.meets_chassis_criterion).count();
    let fraction = |k: usize| {
        if n == 0 {
            f64::NAN
        } else {
            k as f64 / n as f64
        }
    };
    let max = |v: &[f64]| {
        v.iter()
            .copied()
            .filter(|x| !x.is_nan())
            .fold(f64::NAN, f64::max)
    };
    let mut r: Vec<f64> = rmse.iter().copied().filter(|x| !x.is_nan()).collect();
    r.sort_by(f64::total_cmp);
    // Outside first, then by the largest wheel error, then the true error
    // (a failed run, NaN, first).
    runs.sort_by(|a, b| {
        a.meets_band_criterion.cmp(&b.meets_band_criterion).then(
            b.wheel_encoder_sse_pulses
                .total_cmp(&a.wheel_encoder_sse_pulses)
                .then(b.sse_mm.total_cmp(&a.sse_mm)),
        )
    });
    let outside_runs = runs
        .iter()
        .filter(|r| !r.meets_band_criterion)
        .map(|r| r.run)
        .collect();
    runs.truncate(WORST_RUNS);
    EnvelopeCell {
        ascent_heading_deg: heading_deg,
        scheme,
        friction: t
            .scheme(scheme)
            .map_or_else(String::new, |m| m.friction.clone()),
        runs: n,
        band_criterion_fraction: fraction(inside),
        chassis_criterion_fraction: fraction(inside_chassis),
        worst_encoder_sse_mm: max(&enc),
        worst_wheel_encoder_sse_pulses: max(&wheel),
        worst_sse_mm: max(&sse),
        median_rmse_mm: quantile(&r, 0.5),
        failed: t.failures.iter().filter(|f| f.scheme == scheme).count(),
        worst_runs: runs,
        outside_runs,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_band_is_two_pulses_a_wheel_and_three_true_pulses() {
        // Per wheel: pulses of the wheel; true error: mm, 0.5 mm a pulse.
        assert!(band_criterion(2.0, 1.5, 0.5));
        assert!(!band_criterion(2.01, 0.0, 0.5));
        assert!(!band_criterion(0.0, 1.51, 0.5));
        assert!(!band_criterion(f64::NAN, 0.0, 0.5));
        assert!(!band_criterion(0.0, f64::NAN, 0.5));
    }

    #[test]
    fn the_chassis_band_is_two_measured_and_three_true_pulses() {
        assert!(chassis_criterion(2.0, 3.0, 1.0));
        assert!(!chassis_criterion(2.01, 0.0, 1.0));
        assert!(!chassis_criterion(0.0, 3.01, 1.0));
        assert!(!chassis_criterion(f64::NAN, 0.0, 1.0));
    }

    #[test]
    fn replay_keys_rebuild_the_run() {
        let base = Scenario::paper();
        let spec = EnvelopeSpec::new(base.clone(), 3);
        let s = spec.scenario(225.0, 2).unwrap();
        let keys = spec.replay_keys(225.0, 2).unwrap();
        let again = base.with_assignments(&keys).unwrap();
        assert_eq!(again, s);
        assert_eq!(s.terrain.ascent_heading_deg, 225.0);
        assert!((0.3..=2.0).contains(&s.trajectory.distance_m));
    }

    #[test]
    fn bad_headings_name_the_key() {
        let mut spec = EnvelopeSpec::new(Scenario::paper(), 1);
        spec.headings_deg = vec![f64::NAN];
        assert!(spec
            .validate()
            .unwrap_err()
            .to_string()
            .contains("headings_deg"));
        spec.headings_deg.clear();
        assert!(spec.validate().is_err());
    }
}
