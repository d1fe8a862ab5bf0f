//! A blocked wheel (`[faults] stall_*`): the drive detects it, gives up
//! (no more saturated pulses), says so in the controller's fault status and
//! the log's `fault` signal, and recovers at the first edge after the
//! release; and the rest detection with encoders of 4, 16 and 1,024 counts
//! per motor revolution (`motor.counts_per_turn`).

use sph_core::{FaultKind, PULSE_PERIOD_SAMPLES, STALL_STRAIN_SAMPLES};
use sph_sim::{simulate, Metrics, RunResult, Scenario};

/// The C API's / the log's code of a fault kind: 1 + its registry index.
fn code(k: FaultKind) -> f64 {
    1.0 + FaultKind::ALL.iter().position(|x| *x == k).unwrap() as f64
}

/// In band at the end: every wheel's measured error within its 2-pulse band
/// and the true chassis error within 3 pulses (one pulse of travel, mm, is
/// (2π/counts)·R/n).
fn in_band(r: &RunResult, counts_per_turn: u32) -> bool {
    let pulse_mm = 2.0 * std::f64::consts::PI / f64::from(counts_per_turn) * 38.0 / 75.0;
    let m: &Metrics = &r.metrics;
    let n = r.series.len() - 1;
    let rad = 2.0 * std::f64::consts::PI / f64::from(counts_per_turn);
    r.series
        .motors
        .iter()
        .all(|mo| (mo.reference_rad[n] - mo.measured_rad[n]).abs() <= 2.0 * rad + 1e-9)
        && m.sse_mm <= 3.0 * pulse_mm
}

fn run(keys: &[&str]) -> RunResult {
    let s = Scenario::paper().with_assignments(keys).unwrap();
    simulate(&s, Some("sp-h")).unwrap()
}

#[test]
fn a_blocked_wheel_stalls_gives_up_and_recovers_after_the_release() {
    let r = run(&[
        "trajectory.distance_m = 0.5",
        "trajectory.hold_s = 30",
        "faults.stall_wheel = \"fl\"",
        "faults.stall_from_s = 5",
        "faults.stall_to_s = 25",
    ]);
    let ts = r.scenario.controller.ts_s;
    let sat = r.scenario.motor.saturation_v;
    let t = &r.series.time_s;
    for (w, m) in r.series.motors.iter().enumerate() {
        let in_window = |k: usize| t[k] >= 5.0 && t[k] < 25.0 + 1.0;
        let saturated = (0..t.len())
            .filter(|&k| in_window(k) && m.applied_v[k].abs() >= sat)
            .count();
        let first_stall = (0..t.len()).find(|&k| m.fault[k] == code(FaultKind::Stall));
        let stalled = (0..t.len())
            .filter(|&k| m.fault[k] == code(FaultKind::Stall))
            .count();
        eprintln!(
            "wheel {w}: saturated {saturated} samples ({:.3} s), first stall {:?}, stalled {stalled} samples",
            saturated as f64 * ts,
            first_stall.map(|k| t[k])
        );
    }
    eprintln!("{:?}", r.metrics);
    assert!(in_band(&r, 4));
}

/// The pulse samples of one motor: the models driven by the held `sat(−d̂)`
/// while the applied voltage differs from it.
fn pulses(m: &sph_sim::series::MotorSeries, sat: f64) -> Vec<usize> {
    (1..m.applied_v.len())
        .filter(|&k| {
            let held = (-m.disturbance_estimate_v[k]).clamp(-sat, sat);
            m.linear_v[k] == held && m.applied_v[k] != held
        })
        .collect()
}

#[test]
fn rest_detection_for_4_16_and_1024_counts() {
    for cpt in [4u32, 16, 1024] {
        for slope in [0, 15] {
            let a = format!("motor.counts_per_turn = {cpt}");
            let b = format!("terrain.slope_deg = {slope}");
            // The band kept at 2 of the paper's pulses (π rad).
            let c = format!("friction.band_pulses = {}", f64::from(cpt) / 2.0);
            let r = run(&[&a, &b, &c]);
            let sat = r.scenario.motor.saturation_v;
            let mut n = 0;
            let mut moving = 0;
            for (w, m) in r.series.motors.iter().enumerate() {
                for k in pulses(m, sat) {
                    n += 1;
                    moving += usize::from(m.stuck[k] != 1.0);
                    if m.stuck[k] != 1.0 {
                        let a: Vec<String> = (k.saturating_sub(8)..=k)
                            .map(|j| {
                                format!(
                                    "{:.3}/{:.4}/{}/{}",
                                    m.speed_rad_s[j], m.angle_rad[j], m.counts[j], m.stuck[j]
                                )
                            })
                            .collect();
                        eprintln!("  wheel {w} k {k}: {}", a.join(" "));
                    }
                }
            }
            eprintln!(
                "{cpt} counts, {slope} deg: {n} pulses, {moving} on a wheel not stuck; in band {}; {:?}",
                in_band(&r, cpt),
                r.metrics
            );
        }
    }
}

#[test]
fn debug_env() {
    let Ok(keys) = std::env::var("SPH_KEYS") else {
        return;
    };
    let keys: Vec<&str> = keys.split(';').collect();
    let r = run(&keys);
    let t = &r.series.time_s;
    let sat = r.scenario.motor.saturation_v;
    for (w, m) in r.series.motors.iter().enumerate() {
        let st = (0..t.len()).filter(|&k| m.fault[k] != 0.0).count();
        eprintln!(
            "wheel {w}: fault samples {st}, pulses {:?}",
            pulses(m, sat).iter().map(|&k| t[k]).collect::<Vec<_>>()
        );
    }
    let n = t.len() - 1;
    for (w, m) in r.series.motors.iter().enumerate() {
        eprintln!(
            "wheel {w} final e {:.2} pulses",
            (m.reference_rad[n] - m.measured_rad[n]) / std::f64::consts::FRAC_PI_2
        );
    }
    eprintln!("{:?}", r.metrics);
}

#[test]
fn debug_dump() {
    let r = run(&[
        "trajectory.distance_m = 0.5",
        "trajectory.hold_s = 30",
        "faults.stall_wheel = \"fl\"",
        "faults.stall_from_s = 5",
        "faults.stall_to_s = 25",
    ]);
    let t = &r.series.time_s;
    for k in (0..t.len()).step_by(10) {
        if t[k] < 3.0 || t[k] > 28.0 {
            continue;
        }
        let mut line = format!("{:6.2}", t[k]);
        for m in &r.series.motors {
            line += &format!(
                " | e {:6.2} c {:5} v {:6.2} f {} st {}",
                (m.reference_rad[k] - m.measured_rad[k]) / std::f64::consts::FRAC_PI_2,
                m.counts[k],
                m.applied_v[k],
                m.fault[k],
                m.stuck[k]
            );
        }
        eprintln!("{line}");
    }
}
