//! The figures of merit of a run, computed from its [`Series`] and its
//! [`Scenario`] only, so that a log read back gives the same numbers.
//!
//! Positions are the **true** chassis position (what a tape measure
//! gives), against the reference pose, in the world (plane) frame:
//! `e_k = |p*(t_k) − p(t_k)|`.

use serde::{Deserialize, Serialize};
use sph_core::Mecanum;
use sph_core::GRAVITY_M_S2;

use crate::error::Result;
use crate::names::{in_band_str, OPEN_LOOP};
use crate::scenario::Scenario;
use crate::series::Series;

/// Length of the window at the end of the hold for `hold_band_mm` and the
/// slope estimate, s.
pub const HOLD_WINDOW_S: f64 = 1.0;

/// The paper's reported figures (Section 7.3), mm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaperFigure {
    /// Scheme name in sph.
    pub scheme: &'static str,
    /// Steady-state error, mm.
    pub sse_mm: f64,
    /// RMSE between reference and position, mm.
    pub rmse_mm: f64,
}

/// Earlier scheme: SSE 7.18 mm, RMSE 27.54 mm; SP-H: 0 mm, 23.09 mm.
pub const PAPER_FIGURES: [PaperFigure; 2] = [
    PaperFigure {
        scheme: "sp-pid",
        sse_mm: 7.18,
        rmse_mm: 27.54,
    },
    PaperFigure {
        scheme: "sp-h",
        sse_mm: 0.0,
        rmse_mm: 23.09,
    },
];

/// The paper's figure for `scheme`, if it reported one.
pub fn paper_figure(scheme: &str) -> Option<PaperFigure> {
    PAPER_FIGURES.iter().copied().find(|f| f.scheme == scheme)
}

/// Metrics of one run; serialises to the JSON object `sph-sim run --json` prints.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Metrics {
    /// Scheme name.
    pub scheme: String,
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
    pub const NUMERIC: [&'static str; 11] = [
        "sse_mm",
        "rmse_mm",
        "max_error_mm",
        "hold_band_mm",
        "saturated_fraction",
        "slope_estimate_deg",
        "along_track_sse_mm",
        "encoder_sse_mm",
        "yaw_sse_deg",
        "hold_breakaways",
        "duration_s",
    ];

    /// The numeric metrics in [`Metrics::NUMERIC`] order (a missing slope
    /// estimate is NaN, the break-away count a float).
    pub fn numeric(&self) -> [f64; 11] {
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
            self.hold_breakaways as f64,
            self.duration_s,
        ]
    }

    /// The metrics of a run of `scheme` on the scenario `scenario` with the
    /// in-band rule `friction`, from their [`Metrics::numeric`] values
    /// (the inverse of `numeric`).
    pub fn from_numeric(scheme: &str, scenario: &str, friction: &str, v: [f64; 11]) -> Metrics {
        Metrics {
            scheme: scheme.to_string(),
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
            hold_breakaways: v[9] as u64,
            duration_s: v[10],
        }
    }
}

/// The in-band rule `scheme` runs with on `scenario` (`zero`, `hold-last`,
/// `hold-load`), or `none` without a compensator (an open-loop run has none).
pub fn friction_rule(scenario: &Scenario, scheme: &str) -> &'static str {
    if scenario.friction.enabled && scheme != OPEN_LOOP {
        in_band_str(scenario.friction.in_band.resolve(scheme))
    } else {
        "none"
    }
}

/// Computes the metrics of `series`, a run of `scheme` on `scenario`.
/// An empty series gives zeros; signals of unequal lengths are an error.
pub fn compute(scenario: &Scenario, scheme: &str, series: &Series) -> Result<Metrics> {
    series.check()?;
    let n = series.len();
    let mut m = Metrics {
        scheme: scheme.to_string(),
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

    let sat = scenario.motor.saturation_v;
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
        let estimates = scheme
            .parse::<sph_core::SchemeName>()
            .map_or(true, |n| n.has_disturbance_estimate());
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
        let m = compute(&sc, "sp-h", &synthetic(0.002, 27, [0.0; 4])).unwrap();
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
        // Stretched to 14 s (the paper's move ends at 10.5 s = sample 60):
        // one wheel stuck at samples 0–2 (before the hold), 77–78 and 80,
        // so exactly one break-away in the hold (78 → 79).
        let mut s = synthetic(0.0, 0, [0.0; 4]);
        s.time_s.iter_mut().for_each(|t| *t *= 7.0);
        for k in [0, 1, 2, 77, 78, 80] {
            s.motors[1].stuck[k] = 1.0;
        }
        let m = compute(&sc, "sp-h", &s).unwrap();
        assert_eq!(m.hold_breakaways, 1);
        // The earlier scheme runs with the compensator's zero-in-band rule.
        assert_eq!(
            compute(&sc, "sp-pid", &synthetic(0.0, 0, [0.0; 4]))
                .unwrap()
                .friction,
            "zero"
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
            let m = compute(&sc, "sp-h", &synthetic(0.0, 0, d)).unwrap();
            let a = m.slope_estimate_deg.unwrap();
            assert!((a - 15.0).abs() < 1e-9, "{d:?}: {a}");
        }
        // An estimate beyond any slope gives null.
        let m = compute(&sc, "sp-h", &synthetic(0.0, 0, [-100.0; 4])).unwrap();
        assert_eq!(m.slope_estimate_deg, None);
    }

    #[test]
    fn numeric_names_are_the_json_keys_in_order() {
        let m = compute(&Scenario::paper(), "sp-h", &synthetic(0.002, 27, [0.0; 4])).unwrap();
        let j = serde_json::to_value(&m).unwrap();
        for (name, x) in Metrics::NUMERIC.iter().zip(m.numeric()) {
            assert_eq!(j[name].as_f64(), Some(x), "{name}");
        }
        // Every JSON key is a numeric metric, or one of the three names.
        let n = j.as_object().unwrap().len();
        assert_eq!(n, Metrics::NUMERIC.len() + 3);
        let back = Metrics::from_numeric(&m.scheme, &m.scenario, &m.friction, m.numeric());
        assert_eq!(back, m);
    }

    #[test]
    fn ragged_series_are_refused() {
        let mut s = synthetic(0.0, 0, [0.0; 4]);
        s.motors[3].counts.pop();
        let e = compute(&Scenario::paper(), "sp-h", &s).unwrap_err();
        assert!(e.to_string().contains("motor.br.counts"), "{e}");
    }
}
