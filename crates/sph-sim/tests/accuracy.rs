//! The default (exponential) integrator against the RK4 reference at a
//! step 1000 times shorter than a control sample (`Ts/1000` = 25 µs, where
//! RK4's truncation error, ~(B·h)⁵/120 ≈ 3e-19 a step, is far below
//! rounding), on every built-in scenario and on random draws of slope,
//! payload, heading and per-motor spread: the closed loop (encoders,
//! controllers, friction compensator) must give the same run.
//!
//! Tolerances: the end position within 0.01 pulse of travel
//! (and every motor's final angle within 0.01 pulse), the RMSE within
//! 0.01 mm, and every stick/slip transition at the same control sample.

use sph_sim::sim::simulate;
use sph_sim::SchemeName;
use sph_sim::{IntegratorChoice, RunResult, Scenario};

/// The reference: RK4 at `Ts/1000` (the most `sim.substeps` allows).
const REFERENCE_SUBSTEPS: u32 = 1000;

struct Deviation {
    end_pulses: f64,
    angle_pulses: f64,
    rmse_mm: f64,
}

fn compare(s: &Scenario) -> Deviation {
    let fast = simulate(s, None).unwrap();
    let mut r = s.clone();
    r.sim.integrator = IntegratorChoice::Rk4;
    r.sim.substeps = REFERENCE_SUBSTEPS;
    let reference = simulate(&r, None).unwrap();
    deviation(s, &fast, &reference)
}

fn deviation(s: &Scenario, fast: &RunResult, reference: &RunResult) -> Deviation {
    let name = &s.name;
    let rad_per_pulse = std::f64::consts::TAU / f64::from(s.motor.counts_per_turn);
    let m_per_pulse = rad_per_pulse * s.motor.wheel_radius_m / s.motor.gear_ratio;
    let (a, b) = (&fast.series, &reference.series);
    let n = a.len();
    assert_eq!(n, b.len(), "{name}");
    let end = (a.chassis.x_m[n - 1] - b.chassis.x_m[n - 1])
        .hypot(a.chassis.y_m[n - 1] - b.chassis.y_m[n - 1]);
    let mut angle = 0.0f64;
    for i in 0..4 {
        angle = angle.max((a.motors[i].angle_rad[n - 1] - b.motors[i].angle_rad[n - 1]).abs());
        // Every stick/slip transition at the same sample.
        for k in 1..n {
            let (fa, fb) = (
                a.motors[i].stuck[k] != a.motors[i].stuck[k - 1],
                b.motors[i].stuck[k] != b.motors[i].stuck[k - 1],
            );
            assert_eq!(
                (fa, a.motors[i].stuck[k]),
                (fb, b.motors[i].stuck[k]),
                "{name}: motor {i}, stick/slip differs at sample {k}"
            );
        }
    }
    let d = Deviation {
        end_pulses: end / m_per_pulse,
        angle_pulses: angle / rad_per_pulse,
        rmse_mm: (fast.metrics.rmse_mm - reference.metrics.rmse_mm).abs(),
    };
    println!(
        "{name}: end position {:.2e} pulse, motor angle {:.2e} pulse, RMSE {:.2e} mm, \
         events {} / {}",
        d.end_pulses,
        d.angle_pulses,
        d.rmse_mm,
        fast.stick_slip_events,
        reference.stick_slip_events
    );
    assert!(
        d.end_pulses <= 0.01,
        "{name}: end position {} pulse",
        d.end_pulses
    );
    assert!(
        d.angle_pulses <= 0.01,
        "{name}: angle {} pulse",
        d.angle_pulses
    );
    assert!(
        d.rmse_mm <= 0.01,
        "{name}: RMSE differs by {} mm",
        d.rmse_mm
    );
    d
}

fn builtin(name: &str) {
    compare(&Scenario::builtin(name).unwrap());
}

#[test]
fn every_builtin_scenario_is_listed_here() {
    // A new built-in must be added to the tests below.
    assert_eq!(
        sph_sim::BUILTIN_NAMES,
        [
            "paper", "flat", "downhill", "sideways", "diagonal", "turning", "uneven", "light",
            "identify"
        ]
    );
}

#[test]
fn paper() {
    builtin("paper");
    // And sp-pid, whose slow break-aways stick and slip more.
    let mut s = Scenario::paper();
    s.controller.scheme = SchemeName::SpPid;
    compare(&s);
}

#[test]
fn flat_downhill_light() {
    for name in ["flat", "downhill", "light"] {
        builtin(name);
    }
}

#[test]
fn sideways_diagonal() {
    for name in ["sideways", "diagonal"] {
        builtin(name);
    }
}

#[test]
fn turning() {
    builtin("turning");
}

#[test]
fn uneven() {
    builtin("uneven");
}

#[test]
fn identify() {
    builtin("identify");
}

/// SplitMix64: a few reproducible draws without a dependency.
struct Draws(u64);

impl Draws {
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        lo + (hi - lo) * (z >> 11) as f64 / (1u64 << 53) as f64
    }
}

#[test]
fn random_draws() {
    // As a Monte Carlo sweep draws them: slope, payload, ascent heading,
    // ±10 % per motor, ±5 ms of delay, and a turn in some.
    let mut d = Draws(13);
    for k in 0..3 {
        let mut s = Scenario::paper();
        s.name = format!("draw {k}");
        s.terrain.slope_deg = d.uniform(0.0, 15.0);
        s.terrain.ascent_heading_deg = d.uniform(-30.0, 30.0);
        s.robot.payload_kg = d.uniform(0.0, 3.0);
        s.trajectory.distance_m = d.uniform(0.3, 1.0);
        s.trajectory.rotation_deg = if k == 2 { d.uniform(-60.0, 60.0) } else { 0.0 };
        let sp = &mut s.spread;
        for i in 0..4 {
            sp.torque_constant_scale[i] = d.uniform(0.9, 1.1);
            sp.rotor_inertia_scale[i] = d.uniform(0.9, 1.1);
            sp.viscous_scale[i] = d.uniform(0.9, 1.1);
            sp.stiction_scale[i] = d.uniform(0.9, 1.1);
            sp.coulomb_scale[i] = d.uniform(0.9, 1.1);
            sp.delay_offset_s[i] = d.uniform(-0.005, 0.005);
        }
        compare(&s);
    }
}

#[test]
fn a_stuck_wheel_whose_load_reaches_its_stiction_at_an_event_breaks_away() {
    // Envelope draw 267 at the 45° heading (`sph-sim envelope --runs 1000`):
    // at t = 5.06 s a stuck wheel's load reaches its stiction exactly at an
    // event; removing its residual speed there let the load fall back
    // under the limit by rounding, the wheel stayed stuck, the same event
    // fired again at the same instant, and the exponential integrator
    // stopped with "too many stick/slip events" while RK4 ran through.
    let spec = sph_sim::envelope::EnvelopeSpec::new(Scenario::paper(), 1000);
    let mut s = spec.scenario(45.0, 267).unwrap();
    s.name = "envelope 45° run 267".into();
    s.controller.scheme = SchemeName::SpH;
    compare(&s);
}
