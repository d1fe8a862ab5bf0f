//! Long runs of the f32 SP-H and of sp-pid on encoder
//! counts (docs/model-inputs.md): 24 h of back-and-forth moves, and 10 km
//! driven one way. At every rest SP-H's error stays within ±2 pulses and
//! SP-PID's at its linear offset `(A0/B0)·L0·d` (zero on flat ground), and
//! every internal state stays bounded.
//!
//! Millions of samples: run in release with
//! `cargo test --release -p sph-core --test long_runs -- --ignored`
//! (the test command does).

mod common;
use common::RingPlant;
use sph_core::Trapezoid;
use sph_core::{Drive, Encoder, Plant, Predictor, Scheme, SmithConfig, SpH, SpPid, SpPidConfig};

const TS: f64 = 0.025;
const PULSE_RAD: f64 = core::f64::consts::FRAC_PI_2;

struct Bounds {
    delta: f32,
    h: f32,
    omega: f32,
    worst_rest_error_pulses: f64,
    samples: u64,
}

/// A scheme under test and how to reach its predictor.
trait WithPredictor: Scheme<f32> {
    fn model(&self) -> &Predictor<f32, 4>;
}

impl WithPredictor for SpH<f32, 4> {
    fn model(&self) -> &Predictor<f32, 4> {
        self.predictor()
    }
}

impl WithPredictor for SpPid<f32, 4> {
    fn model(&self) -> &Predictor<f32, 4> {
        self.predictor()
    }
}

/// Drives `legs` (signed distances, m) one after another, each a trapezoid
/// at `v_max` with a 2-s hold, until `duration_s` has elapsed (legs repeat).
fn drive(legs: &[f64], v_max: f64, duration_s: f64, load_v: f64) -> Bounds {
    let c = SpH::<f32, 4>::new(&SmithConfig::paper_exact()).unwrap();
    drive_with(c, legs, v_max, duration_s, load_v, 0.0)
}

/// As [`drive`] for sp-pid: its rest error is its linear offset
/// `(A0/B0)·L0·d`, in pulses `offset_pulses`, which the bounds subtract.
fn drive_pid(legs: &[f64], v_max: f64, duration_s: f64, load_v: f64) -> Bounds {
    let p = Plant::paper();
    let c = SpPid::<f32, 4>::new(&SpPidConfig::exact(p, TS).unwrap()).unwrap();
    // The load enters the plant as u + load_v; the output settles off by
    // (A/B)·L0·load_v, so the error r − θ is −(A/B)·L0·load_v.
    let offset_pulses = p.a / p.b * p.delay_s * load_v / PULSE_RAD;
    drive_with(c, legs, v_max, duration_s, load_v, offset_pulses)
}

fn drive_with<S: WithPredictor>(
    mut c: S,
    legs: &[f64],
    v_max: f64,
    duration_s: f64,
    load_v: f64,
    offset_pulses: f64,
) -> Bounds {
    let plant = Plant::paper();
    let mut drive = Drive::<f32>::new(None, 8.7).unwrap();
    let mut p = RingPlant::new(plant, TS);
    let enc = Encoder::paper();
    let pulses_per_m = 75.0 / 0.038 / PULSE_RAD;
    let rpc = PULSE_RAD as f32;
    let mut b = Bounds {
        delta: 0.0,
        h: 0.0,
        omega: 0.0,
        worst_rest_error_pulses: 0.0,
        samples: 0,
    };
    // The reference in pulses is kept as integer + fraction on the host side.
    let mut origin_pulses: i64 = 0;
    let mut origin_frac = 0.0f64;
    let mut t = 0.0;
    let mut leg = 0;
    while t < duration_s {
        let d = legs[leg % legs.len()];
        let traj = Trapezoid::new(d, v_max, 0.2, 2.0).unwrap();
        let n = (traj.total_s() / TS).ceil() as usize;
        for k in 0..n {
            let r = origin_frac + traj.position(k as f64 * TS) * pulses_per_m;
            let rc = r.floor();
            let counts = enc.rad_to_counts(p.theta);
            let u = c
                .step_counts(
                    origin_pulses + rc as i64,
                    (r - rc) as f32,
                    counts,
                    rpc,
                    &mut drive,
                )
                .applied_v;
            p.advance(u as f64 + load_v);
            let pr = c.model();
            b.delta = b.delta.max(pr.delta_rad().abs());
            b.omega = b
                .omega
                .max(pr.free_velocity_rad_s().abs())
                .max(pr.delayed_velocity_rad_s().abs());
            b.h = b.h.max(c.signals().h_v.abs());
            b.samples += 1;
        }
        // At rest at the end of the hold: error in pulses.
        let end = origin_frac + d * pulses_per_m;
        let target = origin_pulses as f64 + end;
        let e = target - p.theta / PULSE_RAD + offset_pulses;
        b.worst_rest_error_pulses = b.worst_rest_error_pulses.max(e.abs());
        let whole = end.floor();
        origin_pulses += whole as i64;
        origin_frac = end - whole;
        t += n as f64 * TS;
        leg += 1;
        assert!(c.is_finite() && !c.fault_status().active);
    }
    b
}

fn check(b: &Bounds) {
    eprintln!(
        "samples {} worst rest error {:.3} pulses, max |δ| {:.2} rad, |ω̂| {:.1} rad/s, |h| {:.3} V",
        b.samples, b.worst_rest_error_pulses, b.delta, b.omega, b.h
    );
    assert!(
        b.worst_rest_error_pulses <= 2.0,
        "rest error {} pulses",
        b.worst_rest_error_pulses
    );
    // Bounded by the physics, not by the distance: top speed (A/B)·8.7 ≈ 711 rad/s,
    // δ ≤ top speed·L ≈ 38 rad.
    assert!(b.omega < 800.0, "model velocity {}", b.omega);
    assert!(b.delta < 60.0, "delta {}", b.delta);
    assert!(b.h < 8.7, "h {}", b.h);
}

#[test]
#[ignore = "millions of samples: run in release (scripts/test does)"]
fn back_and_forth_for_24_hours() {
    let b = drive(&[1.0, -1.0], 0.1, 24.0 * 3600.0, 0.0);
    assert!(b.samples >= 3_456_000);
    check(&b);
}

#[test]
#[ignore = "millions of samples: run in release (scripts/test does)"]
fn ten_km_one_way_uphill() {
    // 100 legs of 100 m at 0.3 m/s, against a 1.31-V slope load.
    let legs = [100.0];
    let b = drive(&legs, 0.3, 100.0 * (100.0 / 0.3 + 4.0), -1.31);
    check(&b);
}

#[test]
fn one_leg_sanity() {
    // The same harness, short enough for debug builds.
    let b = drive(&[1.0], 0.1, 1.0, -1.31);
    check(&b);
    assert!(b.worst_rest_error_pulses <= 2.0);
}

#[test]
#[ignore = "millions of samples: run in release (scripts/test does)"]
fn sp_pid_back_and_forth_for_24_hours() {
    let b = drive_pid(&[1.0, -1.0], 0.1, 24.0 * 3600.0, 0.0);
    assert!(b.samples >= 3_456_000);
    check(&b);
}

#[test]
#[ignore = "millions of samples: run in release (scripts/test does)"]
fn sp_pid_ten_km_one_way_uphill() {
    // At 0.25 m/s: sp-pid's command is limited to 8.7 − 0.29 V,
    // which against the 1.31-V load cannot hold 0.3 m/s (it would fall
    // behind on every leg, a speed limit, not an arithmetic one).
    let b = drive_pid(&[100.0], 0.25, 100.0 * (100.0 / 0.25 + 4.0), -1.31);
    check(&b);
}

#[test]
fn sp_pid_one_leg_sanity() {
    let b = drive_pid(&[1.0], 0.1, 1.0, -1.31);
    check(&b);
}
