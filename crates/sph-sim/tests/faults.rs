//! The `[faults]` scenario table (docs/envelope.md): each fault does what it
//! says in the series, SP-H still ends in its band under them, and bad values
//! are refused naming the key.

use std::process::Command;

use sph_sim::envelope::EnvelopeSpec;
use sph_sim::SchemeName;
use sph_sim::{simulate, Metrics, RunResult, Scenario};

/// One encoder pulse of travel, mm: (π/2 rad)·R/n.
const PULSE_MM: f64 = std::f64::consts::FRAC_PI_2 * 38.0 / 75.0;

/// The envelope's chassis criterion: the measured (encoder odometry) error
/// at the end within ±2 pulses, the true error within 3.
fn meets_chassis_criterion(m: &Metrics) -> bool {
    m.encoder_sse_mm <= 2.0 * PULSE_MM && m.sse_mm <= 3.0 * PULSE_MM
}

fn paper_with(keys: &[&str]) -> RunResult {
    let s = Scenario::paper().with_assignments(keys).unwrap();
    simulate(&s, Some(SchemeName::SpH)).unwrap()
}

/// Samples of the motion phase (before the hold), where every voltage
/// changes from one sample to the next.
fn motion_samples(r: &RunResult) -> usize {
    let n = r.series.len();
    let hold = r.scenario.trajectory.hold_s;
    let t_end = r.series.time_s[n - 1];
    r.series
        .time_s
        .iter()
        .filter(|t| **t < t_end - hold)
        .count()
}

/// `k` of `n` Bernoulli(p) trials is within 4 standard deviations of `n·p`.
fn binomial_ok(k: usize, n: usize, p: f64) -> bool {
    let mean = n as f64 * p;
    let sd = (n as f64 * p * (1.0 - p)).sqrt();
    (k as f64 - mean).abs() <= 4.0 * sd
}

#[test]
fn every_fault_is_off_by_default() {
    let s = Scenario::paper();
    let f = &s.faults;
    assert_eq!(
        (
            f.sample_jitter_s,
            f.missed_sample_rate,
            f.encoder_glitch_rate,
            f.extra_delay_s
        ),
        (0.0, 0.0, 0.0, 0.0)
    );
    assert_eq!(f.stall_wheel, sph_sim::scenario::StallWheel::None);
    // And the scenario file says so.
    let text = s.to_toml().unwrap();
    assert!(text.contains("[faults]") && text.contains("stall_wheel = \"none\""));
}

#[test]
fn glitches_move_one_reading_by_one_count_at_the_rate_asked() {
    let r = paper_with(&["faults.encoder_glitch_rate = 0.05"]);
    let again = paper_with(&["faults.encoder_glitch_rate = 0.05"]);
    assert_eq!(
        r.metrics, again.metrics,
        "the fault stream is the run's own"
    );
    let rpc = std::f64::consts::FRAC_PI_2;
    let (mut off, mut n) = (0, 0);
    for m in &r.series.motors {
        for k in 0..m.counts.len() {
            let true_counts = (m.angle_rad[k] / rpc).floor();
            let d = m.counts[k] - true_counts;
            assert!(d.abs() <= 1.0, "a glitch is one count: {d}");
            off += usize::from(d != 0.0);
            n += 1;
        }
    }
    assert!(binomial_ok(off, n, 0.05), "{off} glitches in {n} readings");
    assert!(meets_chassis_criterion(&r.metrics), "{:?}", r.metrics);
}

#[test]
fn a_missed_sample_keeps_the_voltage_and_the_models_in_step() {
    let clean = paper_with(&[]);
    let r = paper_with(&["faults.missed_sample_rate = 0.1"]);
    let n = motion_samples(&r);
    // During the motion every voltage changes each sample; a missed one
    // repeats the last.
    let m0 = &r.series.motors[0];
    let repeats = (1..n)
        .filter(|&k| m0.applied_v[k] == m0.applied_v[k - 1])
        .count();
    let clean_repeats = (1..n)
        .filter(|&k| clean.series.motors[0].applied_v[k] == clean.series.motors[0].applied_v[k - 1])
        .count();
    assert!(clean_repeats <= 2, "{clean_repeats}");
    assert!(binomial_ok(repeats, n - 1, 0.1), "{repeats} of {n}");
    // The models advanced under the voltage the motor kept: the model error
    // stays as small as without the fault (within a pulse), not a sample of
    // motion off for every miss.
    let worst = |r: &RunResult| {
        r.series.motors[0].model_error_rad[..n]
            .iter()
            .fold(0.0f64, |a, b| a.max(b.abs()))
    };
    assert!(
        worst(&r) <= worst(&clean) + std::f64::consts::FRAC_PI_2,
        "{} vs {}",
        worst(&r),
        worst(&clean)
    );
    assert!(meets_chassis_criterion(&r.metrics), "{:?}", r.metrics);
}

#[test]
fn jitter_changes_the_run_within_its_bound_and_stays_in_band() {
    let clean = paper_with(&[]);
    let r = paper_with(&["faults.sample_jitter_s = 0.002"]);
    assert_ne!(r.metrics.rmse_mm, clean.metrics.rmse_mm);
    // 2 ms at 0.1 m/s is 0.2 mm of reference: the tracking hardly moves.
    assert!((r.metrics.rmse_mm - clean.metrics.rmse_mm).abs() < 0.5);
    assert!(meets_chassis_criterion(&r.metrics), "{:?}", r.metrics);
}

#[test]
fn the_envelope_under_jitter_missed_samples_and_glitches_stays_in_band() {
    // 8 headings × 6 draws (a fixed seed) with 2 ms jitter, 1 % missed
    // samples and 1 % glitches: every run in band, as the fault-free ones.
    let faults = [
        "faults.sample_jitter_s = 0.002",
        "faults.missed_sample_rate = 0.01",
        "faults.encoder_glitch_rate = 0.01",
    ];
    let base = Scenario::paper().with_assignments(&faults).unwrap();
    let mut spec = EnvelopeSpec::new(base, 6);
    spec.schemes = vec![SchemeName::SpH];
    spec.seed = 16;
    let e = spec.run(2, None).unwrap();
    // The chassis criterion (odometry ±2 pulses, true error ±3). Judged per
    // wheel, run 3 at 45° ends with BL 2.6 pulses out, still being pulsed
    // 0.5 s before the end of the hold (docs/envelope.md).
    for c in &e.cells {
        assert_eq!(
            c.chassis_criterion_fraction, 1.0,
            "{}°: runs {:?}",
            c.ascent_heading_deg, c.outside_runs
        );
    }
}

#[test]
fn a_one_second_stall_saturates_nothing_and_the_wheels_end_in_band() {
    let clean = paper_with(&[]);
    let r = paper_with(&[
        "faults.stall_wheel = \"fl\"",
        "faults.stall_from_s = 4",
        "faults.stall_to_s = 5",
    ]);
    let ts = r.scenario.controller.ts_s;
    let at = |t: f64| (t / ts).round() as usize;
    let fl = &r.series.motors[0];
    // Blocked: stuck, at rest, its angle frozen through the window.
    for k in at(4.0) + 1..at(5.0) {
        assert_eq!(fl.stuck[k], 1.0, "k={k}");
        assert_eq!(fl.speed_rad_s[k], 0.0);
        assert_eq!(fl.angle_rad[k], fl.angle_rad[at(4.0) + 1]);
    }
    let sat = r.scenario.motor.supply_v;
    // A blocked motor's load is what it is driven with: |d̂| stays within
    // the ±8.7 V the drive can apply, and H's output (d̂ through the
    // filter's transient) within twice that: nothing integrates the
    // growing error.
    for (w, m) in r.series.motors.iter().enumerate() {
        let max = |v: &[f64]| v.iter().fold(0.0f64, |a, b| a.max(b.abs()));
        assert!(max(&m.disturbance_estimate_v) <= sat, "wheel {w}");
        assert!(max(&m.h_v) <= 2.0 * sat, "wheel {w}: {}", max(&m.h_v));
    }
    // After it clears, no voltage step beyond the largest one the fault-free
    // run takes (the trajectory's start), but for eq. 38's minimum kick
    // reversing sign (2·V_f^min) on a wheel the released chassis pushes past
    // its reference.
    let clean_step = clean.series.motors[0]
        .applied_v
        .windows(2)
        .map(|w| (w[1] - w[0]).abs())
        .fold(0.0, f64::max);
    let kick_flip = 2.0 * r.scenario.friction.min_v;
    for (w, m) in r.series.motors.iter().enumerate() {
        let after = m.applied_v[at(5.0)..at(6.0)]
            .windows(2)
            .map(|w| (w[1] - w[0]).abs())
            .fold(0.0, f64::max);
        assert!(
            after <= clean_step.max(kick_flip) + 1e-9,
            "wheel {w}: {after} V vs {clean_step} V"
        );
    }
    // Back in the band by the end, as measured by the encoders. (The true
    // pose is off by the chassis' turn during the stall, which wheel-angle
    // references cannot see: docs/envelope.md.)
    assert!(
        r.metrics.encoder_sse_mm <= 2.0 * PULSE_MM,
        "{:?}",
        r.metrics
    );
    let rpc = std::f64::consts::FRAC_PI_2;
    let n = r.series.len();
    for m in &r.series.motors {
        let e = (m.reference_rad[n - 1] - m.measured_rad[n - 1]) / rpc;
        assert!(e.abs() <= 2.0, "a wheel ends {e} pulses off");
    }
}

#[test]
fn extra_delay_is_absorbed_by_the_disturbance_estimate_and_stays_in_band() {
    // The true delay exceeds the model's: during the ramps the model error
    // is the mismatch, which SP-H's H takes as a disturbance and rejects, so
    // the peak error grows with the extra delay but only by a fraction of a
    // millimetre, and every run ends in band (docs/envelope.md).
    let peaks: Vec<f64> = [0.0, 0.02, 0.05]
        .iter()
        .map(|d| {
            let r = paper_with(&[&format!("faults.extra_delay_s = {d}")]);
            assert!(
                meets_chassis_criterion(&r.metrics),
                "{d} s: {:?}",
                r.metrics
            );
            r.metrics.max_error_mm
        })
        .collect();
    assert!(peaks[0] < peaks[1] && peaks[1] < peaks[2], "{peaks:?}");
    assert!(peaks[2] - peaks[0] < 2.0, "{peaks:?}");
}

#[test]
fn bad_fault_values_name_the_key_on_one_line_and_exit_2() {
    for (set, key) in [
        ("faults.sample_jitter_s=0.02", "faults.sample_jitter_s"),
        ("faults.sample_jitter_s=-0.001", "faults.sample_jitter_s"),
        ("faults.missed_sample_rate=1", "faults.missed_sample_rate"),
        (
            "faults.encoder_glitch_rate=1.5",
            "faults.encoder_glitch_rate",
        ),
        ("faults.stall_wheel=\"fx\"", "faults.stall_wheel"),
        ("faults.stall_wheel=3", "faults.stall_wheel"),
        ("faults.stall_from_s=-1", "faults.stall_from_s"),
        ("faults.stall_to_s=nan", "faults.stall_to_s"),
        ("faults.extra_delay_s=-0.01", "faults.extra_delay_s"),
        ("faults.extra_delay_s=0.99", "faults.extra_delay_s"),
        ("faults.jitter_s=0.001", "faults.jitter_s"),
    ] {
        refused_naming(set, key);
    }
    // A stall ending before it starts names its end.
    let e = Scenario::paper()
        .with_assignments(&["faults.stall_from_s = 5", "faults.stall_to_s = 4"])
        .unwrap_err();
    assert!(e.to_string().starts_with("faults.stall_to_s"), "{e}");
}

/// The voltage repeats of motor FL during the motion (a sample that did
/// not actuate repeats the last voltage; every other changes it).
fn held_repeats(r: &RunResult) -> (usize, usize) {
    let n = motion_samples(r);
    let m0 = &r.series.motors[0];
    let repeats = (1..n)
        .filter(|&k| m0.applied_v[k] == m0.applied_v[k - 1])
        .count();
    (repeats, n - 1)
}

/// The largest |model error| of motor FL during the motion, rad.
fn worst_model_error(r: &RunResult) -> f64 {
    let n = motion_samples(r);
    r.series.motors[0].model_error_rad[..n]
        .iter()
        .fold(0.0f64, |a, b| a.max(b.abs()))
}

#[test]
fn the_new_faults_are_off_by_default_and_told_is_the_default_overrun() {
    let f = Scenario::paper().faults;
    assert_eq!(f.overrun_mode, sph_sim::scenario::OverrunMode::Told);
    assert_eq!(
        (
            f.missed_sample_burst,
            f.compute_latency_s,
            f.encoder_drop_rate,
            f.encoder_extra_rate
        ),
        (1.0, 0.0, 0.0, 0.0)
    );
    let told = paper_with(&["faults.missed_sample_rate = 0.1"]);
    let named = paper_with(&[
        "faults.missed_sample_rate = 0.1",
        "faults.overrun_mode = \"told\"",
    ]);
    assert_eq!(told.metrics, named.metrics);
    // A burst of 1 is the independent misses: the same draws.
    let one = paper_with(&[
        "faults.missed_sample_rate = 0.1",
        "faults.missed_sample_burst = 1",
    ]);
    assert_eq!(told.series, one.series);
}

#[test]
fn missed_samples_come_in_bursts_of_the_mean_length_asked() {
    // Motor FL's voltage repeats exactly at a missed (told) sample during
    // the motion: the runs of repeats are the bursts.
    let (mut runs, mut missed, mut samples) = (0usize, 0usize, 0usize);
    for d in [0.3, 0.5, 0.7, 0.9, 1.1, 1.3] {
        let r = paper_with(&[
            &format!("trajectory.distance_m = {d}"),
            "faults.missed_sample_rate = 0.1",
            "faults.missed_sample_burst = 4",
        ]);
        let n = motion_samples(&r);
        let a = &r.series.motors[0].applied_v;
        let mut prev = false;
        for k in 1..n {
            let m = a[k] == a[k - 1];
            missed += usize::from(m);
            runs += usize::from(m && !prev);
            prev = m;
        }
        samples += n - 1;
    }
    let mean_run = missed as f64 / runs as f64;
    // Geometric runs of mean 4 (standard deviation √12); the rate within
    // its chain's spread (ρ = stay − enter ≈ 0.72).
    let se = (12.0 / runs as f64).sqrt();
    assert!(
        (mean_run - 4.0).abs() < 4.0 * se,
        "mean run {mean_run} of {runs}"
    );
    let rate = missed as f64 / samples as f64;
    let se_rate = (0.1 * 0.9 * (1.72 / 0.28) / samples as f64).sqrt();
    assert!((rate - 0.1).abs() < 4.0 * se_rate, "rate {rate}");
}

#[test]
fn a_late_task_samples_and_actuates_later_and_the_controller_never_holds() {
    let told = paper_with(&["faults.missed_sample_rate = 0.1"]);
    let late = paper_with(&[
        "faults.missed_sample_rate = 0.1",
        "faults.overrun_mode = \"late\"",
    ]);
    let again = paper_with(&[
        "faults.missed_sample_rate = 0.1",
        "faults.overrun_mode = \"late\"",
    ]);
    assert_eq!(
        late.series, again.series,
        "the fault stream is the run's own"
    );
    // The task ran every tick: no voltage is held over a sample.
    let (repeats, n) = held_repeats(&late);
    assert!(repeats <= 2, "{repeats} of {n}");
    assert!(binomial_ok(held_repeats(&told).0, n, 0.1));
    // Later readings and switches: another run than `told`'s.
    assert_ne!(late.metrics.rmse_mm, told.metrics.rmse_mm);
    assert!(meets_chassis_criterion(&late.metrics), "{:?}", late.metrics);
}

#[test]
fn a_lost_tick_keeps_the_reference_and_the_models_on_the_clock() {
    let clean = paper_with(&[]);
    let lost = paper_with(&[
        "faults.missed_sample_rate = 0.1",
        "faults.overrun_mode = \"lost\"",
    ]);
    // Nothing ran at a lost tick: the voltage repeats at the rate asked.
    let (repeats, n) = held_repeats(&lost);
    assert!(binomial_ok(repeats, n, 0.1), "{repeats} of {n}");
    // The catch-up stepped the models through every lost tick: the model
    // error stays within a pulse of the fault-free run's (a model a sample
    // behind per lost tick would be off by the motion of ~100 samples).
    let q = std::f64::consts::FRAC_PI_2;
    assert!(
        worst_model_error(&lost) <= worst_model_error(&clean) + q,
        "{} vs {}",
        worst_model_error(&lost),
        worst_model_error(&clean)
    );
    // And the reference kept the clock: the wheels end where the trajectory
    // ends (a reference advanced only per run tick would end ~10 % short,
    // ~100 mm).
    assert!(meets_chassis_criterion(&lost.metrics), "{:?}", lost.metrics);
    let end = lost.series.len() - 1;
    for m in &lost.series.motors {
        let e = (m.reference_rad[end] - m.measured_rad[end]) / q;
        assert!(e.abs() <= 2.0, "{e} pulses");
    }
}

#[test]
fn a_compute_latency_is_the_same_plant_as_that_much_more_delay() {
    // The voltage reaches the amplifier c after the sample and the motor L
    // after that: the same plant as a motor delay L + c the model does not
    // know of (an exact identity of the input switches).
    for c in [0.005, 0.012] {
        let latency = paper_with(&[&format!("faults.compute_latency_s = {c}")]);
        let delay = paper_with(&[&format!("faults.extra_delay_s = {c}")]);
        assert_eq!(latency.series, delay.series, "{c} s");
        assert!(
            meets_chassis_criterion(&latency.metrics),
            "{c} s: {:?}",
            latency.metrics
        );
    }
    let clean = paper_with(&[]);
    let r = paper_with(&["faults.compute_latency_s = 0.005"]);
    // The switch moved within the sample: the terminal voltage at a sample
    // is the one commanded a sample earlier for longer.
    assert_ne!(
        clean.series.motors[0].terminal_v,
        r.series.motors[0].terminal_v
    );
}

#[test]
fn lost_and_extra_edges_drift_the_count_by_exactly_their_number() {
    let rpc = std::f64::consts::FRAC_PI_2;
    for keys in [
        [
            "faults.encoder_drop_rate = 0.02",
            "faults.encoder_extra_rate = 0",
        ],
        [
            "faults.encoder_drop_rate = 0",
            "faults.encoder_extra_rate = 0.02",
        ],
        [
            "faults.encoder_drop_rate = 0.01",
            "faults.encoder_extra_rate = 0.01",
        ],
    ] {
        let r = paper_with(&keys);
        let mut events = 0;
        for (i, m) in r.series.motors.iter().enumerate() {
            let (lost, added) = (r.encoder_edges_lost[i], r.encoder_edges_added[i]);
            events += lost + added;
            let n = m.counts.len();
            // The drift: the count less the true count. A lost edge leaves
            // it one behind the motion of its sample, an extra one ahead;
            // it changes only at events, by at most the edges passed.
            let true_counts = |k: usize| (m.angle_rad[k] / rpc).floor();
            let drift = |k: usize| m.counts[k] - true_counts(k);
            assert_eq!(drift(0), 0.0);
            let (mut changes, mut edges) = (0.0, 0.0);
            for k in 1..n {
                let passed = (true_counts(k) - true_counts(k - 1)).abs();
                let d = drift(k) - drift(k - 1);
                assert!(d.abs() <= passed, "{keys:?} wheel {i} k={k}");
                changes += d.abs();
                edges += passed;
            }
            if lost == 0 || added == 0 {
                // One kind of event: each moves the drift by one.
                assert_eq!(changes, (lost + added) as f64, "{keys:?} wheel {i}");
            } else {
                assert!(changes <= (lost + added) as f64, "{keys:?} wheel {i}");
            }
            let rate = (lost + added) as f64 / edges;
            assert!(
                binomial_ok((lost + added) as usize, edges as usize, 0.02),
                "{keys:?}: {rate}"
            );
        }
        assert!(events > 0, "{keys:?}");
    }
    // Drift only: the true position is as the count says, less the drift.
    let r = paper_with(&["faults.encoder_drop_rate = 1"]);
    for m in &r.series.motors {
        assert!(m.counts.iter().all(|c| *c == 0.0), "every edge lost");
    }
}

#[test]
fn bad_values_of_the_new_keys_name_the_key() {
    for (set, key) in [
        ("faults.overrun_mode=\"fast\"", "faults.overrun_mode"),
        ("faults.overrun_mode=1", "faults.overrun_mode"),
        (
            "faults.missed_sample_burst=0.5",
            "faults.missed_sample_burst",
        ),
        (
            "faults.missed_sample_burst=nan",
            "faults.missed_sample_burst",
        ),
        ("faults.compute_latency_s=0.025", "faults.compute_latency_s"),
        (
            "faults.compute_latency_s=-0.001",
            "faults.compute_latency_s",
        ),
        ("faults.encoder_drop_rate=1.5", "faults.encoder_drop_rate"),
        (
            "faults.encoder_extra_rate=-0.1",
            "faults.encoder_extra_rate",
        ),
    ] {
        refused_naming(set, key);
    }
    // Lost and doubled are exclusive fates of one edge: their rates sum to
    // at most 1, and the excess is the extra rate's.
    let e = Scenario::paper()
        .with_assignments(&[
            "faults.encoder_drop_rate = 0.6",
            "faults.encoder_extra_rate = 0.5",
        ])
        .unwrap_err();
    assert_eq!(e.key_name(), Some("faults.encoder_extra_rate"), "{e}");
}

/// `sph-sim run paper --set SET` exits 2 with one line naming `key`.
fn refused_naming(set: &str, key: &str) {
    let out = Command::new(env!("CARGO_BIN_EXE_sph-sim"))
        .args(["run", "paper", "--set", set])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{set}: {err}");
    assert_eq!(err.lines().count(), 1, "{set}: {err}");
    assert!(err.contains(key), "{set}: {err}");
}
