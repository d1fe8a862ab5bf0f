//! The figures of merit of a run, computed from its [`Series`] and its
//! [`Scenario`] only, so that a log read back gives the same numbers.
//!
//! Positions are the **true** chassis position (what a tape measure
//! gives), against the reference pose, in the world (plane) frame:
//! `e_k = |p*(t_k) − p(t_k)|`.
//!
//! The wheel metrics judge each wheel as its own friction compensator does:
//! a wheel's **measured error** is its reference minus its encoder reading,
//! `θ*_i(t_k) − θ̃_i(t_k)` (motor-shaft rad), in pulses of the scenario's
//! encoder (`motor.counts_per_turn` counts a motor turn); its **band** is
//! the compensator's, `friction.band_pulses` pulses (`band_rad` in
//! sph-core: `|e| ≤ band_rad` is in the band). Its **final** measured error
//! is the median of its last [`FINAL_SAMPLES`] (the last one for a wheel at
//! rest; a reading off for one sample, a glitch, does not decide it). The
//! **final hold** is every
//! sample from the end of the motion (translation and rotation,
//! `BodyMove::motion_s`) to the end of the run — the `trajectory.hold_s`
//! seconds the reference stands still — and at least the last sample.

use serde::{Deserialize, Serialize};
use sph_core::Mecanum;
use sph_core::{SchemeName, GRAVITY_M_S2};

use crate::error::Result;
use crate::names::Run;
use crate::scenario::Scenario;
use crate::series::Series;

/// Length of the window at the end of the hold for `hold_band_mm` and the
/// slope estimate, s.
pub const HOLD_WINDOW_S: f64 = 1.0;

/// Samples at the end of the run whose median is a wheel's final measured
/// error ([`Metrics::wheel_encoder_sse_pulses`]).
pub const FINAL_SAMPLES: usize = 3;

/// The paper's reported figures (Section 7.3), mm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaperFigure {
    /// The scheme.
    pub scheme: SchemeName,
    /// Steady-state error, mm.
    pub sse_mm: f64,
    /// RMSE between reference and position, mm.
    pub rmse_mm: f64,
}

/// sp-pid: SSE 7.18 mm, RMSE 27.54 mm; SP-H: 0 mm, 23.09 mm.
pub const PAPER_FIGURES: [PaperFigure; 2] = [
    PaperFigure {
        scheme: SchemeName::SpPid,
        sse_mm: 7.18,
        rmse_mm: 27.54,
    },
    PaperFigure {
        scheme: SchemeName::SpH,
        sse_mm: 0.0,
        rmse_mm: 23.09,
    },
];

/// The paper's figure for `scheme`, if it reported one.
pub fn paper_figure(scheme: SchemeName) -> Option<PaperFigure> {
    PAPER_FIGURES.iter().copied().find(|f| f.scheme == scheme)
}

/// Metrics of one run; serialises to the JSON object `sph-sim run --json` prints.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Metrics {
    /// What drove the run (serialised as its name: the scheme's, or
    /// `open-loop`).
    pub scheme: Run,
    /// Scenario name.
    pub scenario: String,
    /// Friction compensator's in-band rule used (`zero`, `hold-last`,
    /// `hold-load`; `none` without a compensator).
    pub friction: String,
    /// Position error at the end of the hold, mm.
    pub sse_mm: f64,
    /// RMS position error over the whole run, mm.
    pub rmse_mm: f64,
    /// Largest position error, mm.
    pub max_error_mm: f64,
    /// Largest position error over the last second of the hold, mm (shows hunting).
    pub hold_band_mm: f64,
    /// Fraction of motor samples at the saturation limit.
    pub saturated_fraction: f64,
    /// Slope the robot infers from its disturbance estimates over the last
    /// second, degrees (null if they imply `|sin α| > 1`, or if the scheme
    /// has no disturbance estimate: SP).
    pub slope_estimate_deg: Option<f64>,
    /// Signed final error along the direction of travel, mm (> 0: short of the target).
    pub along_track_sse_mm: f64,
    /// Final error as the robot's own encoders see it (odometry from counts
    /// against the reference), mm.
    pub encoder_sse_mm: f64,
    /// Final yaw error, degrees.
    pub yaw_sse_deg: f64,
    /// Largest |final measured error| of the four wheels, encoder pulses
    /// (each wheel's reference minus its encoder reading, in pulses of
    /// `motor.counts_per_turn`; final: the median over the last
    /// [`FINAL_SAMPLES`] samples, so that a one-sample encoder glitch does
    /// not decide it).
    pub wheel_encoder_sse_pulses: f64,
    /// Share of the final hold's samples (from the end of the motion to the
    /// end of the run) at which every wheel's measured error was within its
    /// band, `friction.band_pulses` pulses (0–1).
    pub wheel_in_band_fraction: f64,
    /// Break-aways during the hold: how often a wheel went from stuck to
    /// slipping between samples after the motion ended, summed over the
    /// four wheels (0 for a clean stop; hunting shows here).
    pub hold_breakaways: u64,
    /// Simulated duration, s.
    pub duration_s: f64,
}

impl Metrics {
    /// Names of the numeric metrics, in the order of [`Metrics::numeric`]
    /// (the keys of `sph-sim run --json` that hold numbers).
    pub const NUMERIC: [&'static str; 13] = [
        "sse_mm",
        "rmse_mm",
        "max_error_mm",
        "hold_band_mm",
        "saturated_fraction",
        "slope_estimate_deg",
        "along_track_sse_mm",
        "encoder_sse_mm",
        "yaw_sse_deg",
        "wheel_encoder_sse_pulses",
        "wheel_in_band_fraction",
        "hold_breakaways",
        "duration_s",
    ];

    /// The numeric metrics in [`Metrics::NUMERIC`] order (a missing slope
    /// estimate is NaN, the break-away count a float).
    pub fn numeric(&self) -> [f64; Metrics::NUMERIC.len()] {
        [
            self.sse_mm,
            self.rmse_mm,
            self.max_error_mm,
            self.hold_band_mm,
            self.saturated_fraction,
            self.slope_estimate_deg.unwrap_or(f64::NAN),
            self.along_track_sse_mm,
            self.encoder_sse_mm,
            self.yaw_sse_deg,
            self.wheel_encoder_sse_pulses,
            self.wheel_in_band_fraction,
            self.hold_breakaways as f64,
            self.duration_s,
        ]
    }

    /// The metrics of a run of `scheme` on the scenario `scenario` with the
    /// in-band rule `friction`, from their [`Metrics::numeric`] values
    /// (the inverse of `numeric`).
    pub fn from_numeric(
        scheme: Run,
        scenario: &str,
        friction: &str,
        v: [f64; Metrics::NUMERIC.len()],
    ) -> Metrics {
        Metrics {
            scheme,
            scenario: scenario.to_string(),
            friction: friction.to_string(),
            sse_mm: v[0],
            rmse_mm: v[1],
            max_error_mm: v[2],
            hold_band_mm: v[3],
            saturated_fraction: v[4],
            slope_estimate_deg: (!v[5].is_nan()).then_some(v[5]),
            along_track_sse_mm: v[6],
            encoder_sse_mm: v[7],
            yaw_sse_deg: v[8],
            wheel_encoder_sse_pulses: v[9],
            wheel_in_band_fraction: v[10],
            hold_breakaways: v[11] as u64,
            duration_s: v[12],
        }
    }
}

/// The in-band rule `run` runs with on `scenario` (`zero`, `hold-last`,
/// `hold-load`, `hold-load-pulse`), or `none` without a compensator (an
/// open-loop run has none).
pub fn friction_rule(scenario: &Scenario, run: Run) -> &'static str {
    match run.scheme() {
        Some(scheme) if scenario.friction.enabled => {
            scenario.friction.in_band.resolve(scheme).as_str()
        }
        _ => "none",
    }
}

/// Computes the metrics of `series`, a run `scheme` drove on `scenario`.
/// An empty series gives zeros; signals of unequal lengths are an error.
pub fn compute(scenario: &Scenario, scheme: Run, series: &Series) -> Result<Metrics> {
    series.check()?;
    let n = series.len();
    let mut m = Metrics {
        scheme,
        scenario: scenario.name.clone(),
        friction: friction_rule(scenario, scheme).to_string(),
        sse_mm: 0.0,
        rmse_mm: 0.0,
        max_error_mm: 0.0,
        hold_band_mm: 0.0,
        saturated_fraction: 0.0,
        slope_estimate_deg: None,
        along_track_sse_mm: 0.0,
        encoder_sse_mm: 0.0,
        wheel_encoder_sse_pulses: 0.0,
        wheel_in_band_fraction: 0.0,
        yaw_sse_deg: 0.0,
        hold_breakaways: 0,
        duration_s: 0.0,
    };
    if n == 0 {
        return Ok(m);
    }
    let e = series.position_error_mm();
    let t_end = series.time_s[n - 1];
    let window: Vec<usize> = (0..n)
        .filter(|&k| series.time_s[k] >= t_end - HOLD_WINDOW_S - 1e-9)
        .collect();
    m.duration_s = t_end;
    m.sse_mm = e[n - 1];
    m.rmse_mm = (e.iter().map(|x| x * x).sum::<f64>() / n as f64).sqrt();
    m.max_error_mm = e.iter().copied().fold(0.0, f64::max);
    m.hold_band_mm = window.iter().map(|&k| e[k]).fold(0.0, f64::max);

    let sat = scenario.motor.supply_v;
    let saturated: usize = series
        .motors
        .iter()
        .map(|mo| {
            mo.applied_v
                .iter()
                .filter(|v| v.abs() >= sat * (1.0 - 1e-12))
                .count()
        })
        .sum();
    m.saturated_fraction = saturated as f64 / (4 * n) as f64;

    let c = &series.chassis;
    let (dx, dy) = (
        c.ref_x_m[n - 1] - c.ref_x_m[0],
        c.ref_y_m[n - 1] - c.ref_y_m[0],
    );
    let len = dx.hypot(dy);
    if len > 0.0 {
        let (ex, ey) = (
            c.ref_x_m[n - 1] - c.x_m[n - 1],
            c.ref_y_m[n - 1] - c.y_m[n - 1],
        );
        m.along_track_sse_mm = 1e3 * (ex * dx + ey * dy) / len;
    }
    m.yaw_sse_deg = (c.ref_yaw_rad[n - 1] - c.yaw_rad[n - 1]).to_degrees();
    let motion_end = scenario.body_move().map_or(0.0, |mv| mv.motion_s());
    m.hold_breakaways = series
        .motors
        .iter()
        .map(|mo| {
            (1..n)
                .filter(|&k| {
                    series.time_s[k - 1] >= motion_end
                        && mo.stuck[k - 1] == 1.0
                        && mo.stuck[k] == 0.0
                })
                .count() as u64
        })
        .sum();

    let rad_per_count = scenario.encoder()?.rad_per_count();
    let band_rad = scenario.friction.band_pulses * rad_per_count;
    let wheel_error = |k: usize| {
        series
            .motors
            .iter()
            .map(|s| (s.reference_rad[k] - s.measured_rad[k]).abs())
            .fold(0.0, f64::max)
    };
    // Each wheel's final error: the median of its last three (a reading
    // off for one sample, an encoder glitch, does not decide where the
    // wheel ended; a wheel at rest gives its last error exactly).
    let last = n.saturating_sub(FINAL_SAMPLES);
    m.wheel_encoder_sse_pulses = series
        .motors
        .iter()
        .map(|s| {
            let mut e: Vec<f64> = (last..n)
                .map(|k| s.reference_rad[k] - s.measured_rad[k])
                .collect();
            e.sort_by(f64::total_cmp);
            e[e.len() / 2].abs()
        })
        .fold(0.0, f64::max)
        / rad_per_count;
    let hold_from = (0..n)
        .find(|&k| series.time_s[k] >= motion_end)
        .unwrap_or(n - 1);
    let inside = (hold_from..n)
        .filter(|&k| wheel_error(k) <= band_rad)
        .count();
    m.wheel_in_band_fraction = inside as f64 / (n - hold_from) as f64;

    let mo = &scenario.motor;
    if let Ok(kin) = Mecanum::new(
        scenario.robot.lx_m,
        scenario.robot.ly_m,
        mo.wheel_radius_m,
        mo.gear_ratio,
    ) {
        let last = |f: fn(&crate::series::MotorSeries) -> &Vec<f64>| {
            let mut a = [0.0; 4];
            for (i, s) in series.motors.iter().enumerate() {
                a[i] = f(s)[n - 1];
            }
            a
        };
        let (mx, my, _) = kin.forward(last(|s| &s.measured_rad));
        let (rx, ry, _) = kin.forward(last(|s| &s.reference_rad));
        m.encoder_sse_mm = 1e3 * (rx - mx).hypot(ry - my);

        // Static balance: the motors hold −d̂, so gravity's generalised force
        // is F = Kᵀ·K_m·d̂ and |F_xy| = M·g·sin α.
        let mut d = [0.0; 4];
        for (i, s) in series.motors.iter().enumerate() {
            d[i] = window
                .iter()
                .map(|&k| s.disturbance_estimate_v[k])
                .sum::<f64>()
                / window.len() as f64;
        }
        let k = mo.gear_ratio / mo.wheel_radius_m;
        let km = mo.torque_constant_nm_per_v;
        let fx = k * km * (d[0] + d[1] + d[2] + d[3]);
        let fy = k * km * (-d[0] + d[1] + d[2] - d[3]);
        let s = fx.hypot(fy) / (scenario.total_mass_kg() * GRAVITY_M_S2);
        // A scheme without a disturbance estimate (SP) has no slope
        // estimate either: null, not a flat 0°.
        let estimates = scheme.scheme().is_none_or(|n| n.has_disturbance_estimate());
        if s <= 1.0 && estimates {
            m.slope_estimate_deg = Some(s.asin().to_degrees());
        }
    }
    Ok(m)
}

#[cfg(test)]
mod tests {
    use super::*;
    use sph_core::MotorPhysics;

    const SPH: Run = Run::Scheme(SchemeName::SpH);

    /// A synthetic 2 s run along x: the chassis trails the reference by
    /// `lag_m`, one motor saturates for its first `sat` samples, and every
    /// motor reports `d̂ = d[i]`.
    fn synthetic(lag_m: f64, sat: usize, d: [f64; 4]) -> Series {
        let mut s = Series::default();
        for k in 0..=80 {
            let t = k as f64 * 0.025;
            s.time_s.push(t);
            let c = &mut s.chassis;
            c.ref_x_m.push(0.1 * t);
            c.x_m.push(0.1 * t - lag_m);
            for f in [
                &mut c.ref_y_m,
                &mut c.y_m,
                &mut c.yaw_rad,
                &mut c.ref_yaw_rad,
                &mut c.vx_m_s,
                &mut c.vy_m_s,
                &mut c.yaw_rate_rad_s,
            ] {
                f.push(0.0);
            }
            for (i, m) in s.motors.iter_mut().enumerate() {
                for f in m.fields_mut() {
                    f.push(0.0);
                }
                *m.applied_v.last_mut().unwrap() = if i == 2 && k < sat { -8.7 } else { 1.0 };
                *m.disturbance_estimate_v.last_mut().unwrap() = d[i];
            }
        }
        s
    }

    #[test]
    fn metrics_of_a_known_series() {
        let sc = Scenario::paper();
        let m = compute(&sc, SPH, &synthetic(0.002, 27, [0.0; 4])).unwrap();
        assert!((m.sse_mm - 2.0).abs() < 1e-9);
        assert!((m.rmse_mm - 2.0).abs() < 1e-9);
        assert!((m.max_error_mm - 2.0).abs() < 1e-9);
        assert!((m.hold_band_mm - 2.0).abs() < 1e-9);
        assert!((m.along_track_sse_mm - 2.0).abs() < 1e-9);
        // 27 of 4·81 motor samples at the limit.
        assert!((m.saturated_fraction - 27.0 / 324.0).abs() < 1e-15);
        assert_eq!(m.slope_estimate_deg, Some(0.0));
        assert_eq!(m.friction, "hold-load-pulse"); // sp-h's default rule
        assert!((m.duration_s - 2.0).abs() < 1e-12);
        assert_eq!(m.hold_breakaways, 0);
        // Every wheel on its reference: no error, in band throughout.
        assert_eq!(m.wheel_encoder_sse_pulses, 0.0);
        assert_eq!(m.wheel_in_band_fraction, 1.0);
        // Stretched to 14 s (the paper's move ends at 10.5 s = sample 60):
        // one wheel stuck at samples 0–2 (before the hold), 77–78 and 80,
        // so exactly one break-away in the hold (78 → 79).
        let mut s = synthetic(0.0, 0, [0.0; 4]);
        s.time_s.iter_mut().for_each(|t| *t *= 7.0);
        for k in [0, 1, 2, 77, 78, 80] {
            s.motors[1].stuck[k] = 1.0;
        }
        let m = compute(&sc, SPH, &s).unwrap();
        assert_eq!(m.hold_breakaways, 1);
        // sp-pid runs with the compensator's zero-in-band rule.
        assert_eq!(
            compute(
                &sc,
                Run::Scheme(SchemeName::SpPid),
                &synthetic(0.0, 0, [0.0; 4])
            )
            .unwrap()
            .friction,
            "zero"
        );
    }

    /// Sets wheel `i`'s reference and encoder reading at sample `k` so that
    /// its measured error is `e_pulses` pulses of `counts_per_turn` counts
    /// (the reading a whole number of counts, as a truncating decoder gives).
    fn set_error(s: &mut Series, i: usize, k: usize, e_pulses: f64, counts_per_turn: f64) {
        let rad_per_count = std::f64::consts::TAU / counts_per_turn;
        let m = &mut s.motors[i];
        m.counts[k] = 40.0;
        m.measured_rad[k] = 40.0 * rad_per_count;
        m.reference_rad[k] = (40.0 + e_pulses) * rad_per_count;
    }

    /// The synthetic run stretched to 14 s (sample `k` at `0.175·k` s): the
    /// paper's move ends at 10.5 s, so its hold is samples 60–80 (21).
    fn stretched() -> Series {
        let mut s = synthetic(0.0, 0, [0.0; 4]);
        s.time_s.iter_mut().for_each(|t| *t *= 7.0);
        s
    }

    /// Sets the last three samples (78–80: what decides the final error)
    /// of wheel `i` to an error of `e_pulses`.
    fn set_final_error(s: &mut Series, i: usize, e_pulses: f64, counts_per_turn: f64) {
        for k in 78..=80 {
            set_error(s, i, k, e_pulses, counts_per_turn);
        }
    }

    #[test]
    fn wheel_errors_are_each_wheels_reference_minus_its_encoder_in_pulses() {
        let sc = Scenario::paper();
        let mut s = stretched();
        // Final errors 1.45, −2.9, 1.45, −0.5 pulses: the largest |e| is FR's.
        for (i, e) in [1.45, -2.9, 1.45, -0.5].into_iter().enumerate() {
            set_final_error(&mut s, i, e, 4.0);
        }
        // In the hold, FL out of its 2-pulse band at samples 65–67, BR at
        // 67–68 and FR at the last three: 21 − 7 of 21 with every wheel in.
        // Before the hold (sample 30) an error does not count.
        for k in [65, 66, 67] {
            set_error(&mut s, 0, k, 2.5, 4.0);
        }
        for k in [67, 68] {
            set_error(&mut s, 3, k, -3.0, 4.0);
        }
        set_error(&mut s, 2, 30, 9.0, 4.0);
        // Exactly at the band (2 pulses, a reading of 0 counts so that the
        // difference is exact) is inside, as the compensator's `|e| ≤ band_rad`.
        s.motors[1].reference_rad[70] = -std::f64::consts::PI;
        let m = compute(&sc, SPH, &s).unwrap();
        assert!((m.wheel_encoder_sse_pulses - 2.9).abs() < 1e-12, "{m:?}");
        assert!(
            (m.wheel_in_band_fraction - 14.0 / 21.0).abs() < 1e-15,
            "{m:?}"
        );

        // The same angles read by a 16-count encoder are 4 times as many
        // pulses: the error is counted in the scenario's pulses.
        let mut sc16 = Scenario::paper();
        sc16.motor.counts_per_turn = 16;
        let mut s = stretched();
        set_final_error(&mut s, 2, 0.75, 4.0);
        let m = compute(&sc16, SPH, &s).unwrap();
        assert!((m.wheel_encoder_sse_pulses - 3.0).abs() < 1e-12, "{m:?}");
        // ... and the band, 2 of those pulses, is a quarter as wide: the
        // last three samples are outside (3 > 2), the other 18 inside.
        assert!(
            (m.wheel_in_band_fraction - 18.0 / 21.0).abs() < 1e-15,
            "{m:?}"
        );
        // A wider compensator band takes them in.
        sc16.friction.band_pulses = 3.0;
        let m = compute(&sc16, SPH, &s).unwrap();
        assert_eq!(m.wheel_in_band_fraction, 1.0);
    }

    #[test]
    fn a_glitch_on_the_last_reading_does_not_decide_the_final_error() {
        let sc = Scenario::paper();
        let mut s = stretched();
        // BL rests 1.45 pulses short; its last reading is one count off
        // (2.45), FR's second-to-last (−2.3 against its −1.3).
        set_final_error(&mut s, 2, 1.45, 4.0);
        set_error(&mut s, 2, 80, 2.45, 4.0);
        set_final_error(&mut s, 1, -1.3, 4.0);
        set_error(&mut s, 1, 79, -2.3, 4.0);
        let m = compute(&sc, SPH, &s).unwrap();
        assert!((m.wheel_encoder_sse_pulses - 1.45).abs() < 1e-12, "{m:?}");
        // The compensator saw both samples outside its band: 19 of 21.
        assert!(
            (m.wheel_in_band_fraction - 19.0 / 21.0).abs() < 1e-15,
            "{m:?}"
        );
        // A wheel that ends moving: the median is its middle reading.
        for (k, e) in [(78, 2.2), (79, 1.9), (80, 1.6)] {
            set_error(&mut s, 3, k, e, 4.0);
        }
        let m = compute(&sc, SPH, &s).unwrap();
        assert!((m.wheel_encoder_sse_pulses - 1.9).abs() < 1e-12, "{m:?}");
    }

    #[test]
    fn one_wheel_out_passes_the_chassis_criterion_but_not_the_wheels() {
        // FR ends 2.9 pulses out, the others 1.45: the odometry averages it
        // back in. Mecanum forward kinematics (FL, FR, BL, BR):
        // x = (e1 + e2 + e3 + e4)/4, y = (−e1 + e2 + e3 − e4)/4 pulses of
        // travel, so |(x, y)| = |(7.25, 1.45)|/4 = 1.848 pulses ≤ 2.
        let sc = Scenario::paper();
        let pulse_mm = sc.pulse_mm().unwrap();
        let mut s = synthetic(0.5 * pulse_mm * 1e-3, 0, [0.0; 4]);
        for (i, e) in [1.45, 2.9, 1.45, 1.45].into_iter().enumerate() {
            set_final_error(&mut s, i, e, 4.0);
        }
        let m = compute(&sc, SPH, &s).unwrap();
        let odometry_pulses = 7.25f64.hypot(1.45) / 4.0;
        assert!(
            (m.encoder_sse_mm - odometry_pulses * pulse_mm).abs() < 1e-9,
            "{} vs {}",
            m.encoder_sse_mm,
            odometry_pulses * pulse_mm
        );
        assert!((m.wheel_encoder_sse_pulses - 2.9).abs() < 1e-12);
        assert!(
            crate::envelope::meets_chassis_criterion(&m, pulse_mm),
            "{m:?}"
        );
        assert!(
            !crate::envelope::meets_band_criterion(&m, pulse_mm),
            "{m:?}"
        );
        // With FR at 1.45 too, both pass.
        set_final_error(&mut s, 1, 1.45, 4.0);
        let m = compute(&sc, SPH, &s).unwrap();
        assert!(crate::envelope::meets_band_criterion(&m, pulse_mm), "{m:?}");
        assert!(
            crate::envelope::meets_chassis_criterion(&m, pulse_mm),
            "{m:?}"
        );
    }

    #[test]
    fn slope_from_the_disturbance_estimates() {
        // Each motor holding the 15° load of 7.08 kg (eq. 8, motor frame):
        // uphill along x (all four equal), or along y (the Mecanum pattern
        // FL/BR against FR/BL).
        let sc = Scenario::paper();
        let v = MotorPhysics::paper()
            .slope_load_v(7.08, 15f64.to_radians())
            .unwrap();
        for d in [[-v; 4], [v, -v, -v, v]] {
            let m = compute(&sc, SPH, &synthetic(0.0, 0, d)).unwrap();
            let a = m.slope_estimate_deg.unwrap();
            assert!((a - 15.0).abs() < 1e-9, "{d:?}: {a}");
        }
        // An estimate beyond any slope gives null.
        let m = compute(&sc, SPH, &synthetic(0.0, 0, [-100.0; 4])).unwrap();
        assert_eq!(m.slope_estimate_deg, None);
    }

    #[test]
    fn numeric_names_are_the_json_keys_in_order() {
        let m = compute(&Scenario::paper(), SPH, &synthetic(0.002, 27, [0.0; 4])).unwrap();
        let j = serde_json::to_value(&m).unwrap();
        for (name, x) in Metrics::NUMERIC.iter().zip(m.numeric()) {
            assert_eq!(j[name].as_f64(), Some(x), "{name}");
        }
        // Every JSON key is a numeric metric, or one of the three names.
        let n = j.as_object().unwrap().len();
        assert_eq!(n, Metrics::NUMERIC.len() + 3);
        let back = Metrics::from_numeric(m.scheme, &m.scenario, &m.friction, m.numeric());
        assert_eq!(back, m);
    }

    #[test]
    fn ragged_series_are_refused() {
        let mut s = synthetic(0.0, 0, [0.0; 4]);
        s.motors[3].counts.pop();
        let e = compute(&Scenario::paper(), SPH, &s).unwrap_err();
        assert!(e.to_string().contains("motor.br.counts"), "{e}");
    }
}
