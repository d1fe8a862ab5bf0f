//! Backlash (`faults.backlash_rad`, `MotorModel::backlash_rad`) against
//! closed forms: a free rotor's first-order response across its gap, the
//! plastic impact conserving momentum through the gear, separation when the
//! drive reverses; the default integrator against the RK4 reference with
//! the gap; a closed-loop run ending in band; and no backlash giving today's
//! physics bit for bit.

use std::f64::consts::FRAC_PI_2;

use sph_sim::physics::{Integrator, Robot, RobotModel};
use sph_sim::{simulate, Scenario, SchemeName};

/// One encoder pulse of travel, mm: (π/2 rad)·R/n.
const PULSE_MM: f64 = FRAC_PI_2 * 38.0 / 75.0;
const N: f64 = 75.0;
const R: f64 = 0.038;

fn both(h_max_s: f64) -> [Integrator; 2] {
    [Integrator::Exponential, Integrator::Rk4 { h_max_s }]
}

/// FNV-1a over the bits of a whole trajectory under a deterministic,
/// uneven command sequence (starts, reversals, pauses), 3 s.
fn trajectory_hash(m: RobotModel, integ: Integrator) -> u64 {
    let mut robot = Robot::new(m, integ).unwrap();
    let mut h = 0xcbf2_9ce4_8422_2325u64;
    let mut eat = |x: f64| {
        for b in x.to_bits().to_le_bytes() {
            h = (h ^ u64::from(b)).wrapping_mul(0x100_0000_01b3);
        }
    };
    let mut s = 0x2545_f491_4f6c_dd1du64;
    for k in 0..120 {
        let mut v = [0.0; 4];
        for vi in &mut v {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            let u = (s >> 11) as f64 / (1u64 << 53) as f64;
            *vi = if k % 40 > 30 { 0.0 } else { 12.0 * u - 5.0 };
        }
        robot.command(v);
        robot.advance_to(0.025 * f64::from(k + 1)).unwrap();
        robot.pose().into_iter().for_each(&mut eat);
        robot.body_velocity().into_iter().for_each(&mut eat);
        robot.motor_angles_rad().into_iter().for_each(&mut eat);
        robot.motor_speeds_rad_s().into_iter().for_each(&mut eat);
    }
    eat(robot.event_count() as f64);
    h
}

#[test]
fn no_backlash_is_the_rigid_gear_physics_bit_for_bit() {
    // The hashes of the rigidly geared plant, recorded with the physics
    // before backlash existed (x86-64), for four plants and both
    // integrators: zero backlash (the key given, and the default) is that
    // physics to the last bit.
    let want = [
        ("paper", 0x110e_3295_211a_e17bu64, 0x8716_e0f3_d8d8_49f3u64),
        ("uneven", 0xa0c7_18a0_ec46_0588, 0x5738_e21c_90eb_cc57),
        ("sideways", 0xd46b_d033_2fc7_1505, 0xd779_c265_ed5e_4fab),
        ("flat", 0x9387_e369_497b_c3cd, 0x8bf8_9640_1714_c45c),
    ];
    for (name, exp, rk4) in want {
        let s = Scenario::builtin(name)
            .unwrap()
            .with_assignments(&["faults.backlash_rad=0"])
            .unwrap();
        let m = s.robot_model().unwrap();
        assert_eq!(
            trajectory_hash(m.clone(), Integrator::Exponential),
            exp,
            "{name}"
        );
        assert_eq!(
            trajectory_hash(m, Integrator::Rk4 { h_max_s: 5e-4 }),
            rk4,
            "{name} rk4"
        );
    }
}

/// The paper's plant on flat ground without friction or delay, backlash
/// `b` on every motor.
fn frictionless(b: f64) -> RobotModel {
    let mut s = Scenario::builtin("flat").unwrap();
    s.faults.backlash_rad = b;
    let mut m = s.robot_model().unwrap();
    for mo in &mut m.motors {
        mo.stiction_nm = 0.0;
        mo.coulomb_nm = 0.0;
        mo.delay_s = 0.0;
    }
    m
}

/// `J·ω̇ + ν·ω = τ` from `ω₀`: speed and angle turned after `t`.
fn first_order(j: f64, nu: f64, tau: f64, w0: f64, t: f64) -> (f64, f64) {
    let a = nu / j;
    let ws = tau / nu;
    let e = (-a * t).exp();
    (ws + (w0 - ws) * e, ws * t + (w0 - ws) * (1.0 - e) / a)
}

/// The root of `f` in `[lo, hi]` by bisection (`f(lo) < 0 < f(hi)`).
fn root(f: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

#[test]
fn a_free_rotor_crosses_its_gap_then_engages_conserving_momentum() {
    let b = FRAC_PI_2;
    let m = frictionless(b);
    let mo = m.motors[0];
    let (j, nu, km) = (
        mo.rotor_inertia_kg_m2,
        mo.viscous_nm_s_per_rad,
        mo.torque_constant_nm_per_v,
    );
    let volts = 2.0;
    // The rotor starts mid-gap: first-order response until it has turned
    // b/2, the chassis at rest.
    let t_hit = root(
        |t| first_order(j, nu, km * volts, 0.0, t).1 - 0.5 * b,
        0.0,
        1.0,
    );
    let w_hit = first_order(j, nu, km * volts, 0.0, t_hit).0;
    // Plastic impact: J·ω⁻ = J_eff·ω⁺ in the motor frame (four equal
    // motors, straight travel), then eq. 7 with all of J_eff.
    let j_eff = j + m.mass_kg * R * R / (4.0 * N * N);
    let w_after = j * w_hit / j_eff;
    for integ in both(1e-4) {
        let mut robot = Robot::new(m.clone(), integ).unwrap();
        assert_eq!(robot.engaged(), [false; 4]);
        robot.command([volts; 4]);
        for t in [0.2 * t_hit, 0.7 * t_hit, 0.999 * t_hit] {
            robot.advance_to(t).unwrap();
            let (w, th) = first_order(j, nu, km * volts, 0.0, t);
            for i in 0..4 {
                assert!(
                    (robot.motor_angles_rad()[i] - th).abs() < 1e-10,
                    "{integ:?} t={t}"
                );
                assert!((robot.motor_speeds_rad_s()[i] - w).abs() < 1e-8 * w.abs());
                assert!((robot.gap_rad()[i] - th).abs() < 1e-10);
            }
            assert_eq!(robot.pose(), [0.0; 3], "the chassis gets no torque");
            assert_eq!(robot.engaged(), [false; 4]);
        }
        // Just after the impact: engaged at the forward edge at ω⁺.
        robot.advance_to(t_hit + 1e-9).unwrap();
        assert_eq!(robot.engaged(), [true; 4], "{integ:?}");
        let u = robot.body_velocity()[0];
        assert!(
            (u * N / R - w_after).abs() < 1e-6 * w_after,
            "{integ:?}: {} vs {w_after}",
            u * N / R
        );
        for t in [t_hit + 0.01, t_hit + 0.1, t_hit + 0.5] {
            robot.advance_to(t).unwrap();
            let (w, th) = first_order(j_eff, nu, km * volts, w_after, t - t_hit);
            for i in 0..4 {
                let got = robot.motor_angles_rad()[i];
                assert!(
                    (got - (0.5 * b + th)).abs() < 1e-8 * (1.0 + th),
                    "{integ:?} t={t}: {got} vs {}",
                    0.5 * b + th
                );
                assert!((robot.motor_speeds_rad_s()[i] - w).abs() < 1e-8 * w);
                assert_eq!(robot.gap_rad()[i], 0.5 * b);
            }
            // The wheel lags the encoder by half the gap.
            assert!((robot.pose()[0] - R * th / N).abs() < 1e-12);
        }
    }
}

#[test]
fn reversing_the_drive_separates_and_the_rotor_crosses_the_whole_gap() {
    let b = 2.0 * FRAC_PI_2;
    let m = frictionless(b);
    let mo = m.motors[0];
    let (j, nu, km) = (
        mo.rotor_inertia_kg_m2,
        mo.viscous_nm_s_per_rad,
        mo.torque_constant_nm_per_v,
    );
    for integ in both(1e-4) {
        let mut robot = Robot::new(m.clone(), integ).unwrap();
        robot.command([3.0; 4]);
        robot.advance_to(0.5).unwrap();
        assert_eq!(robot.engaged(), [true; 4]);
        let (w0, th0, u0) = (
            robot.motor_speeds_rad_s()[0],
            robot.motor_angles_rad()[0],
            robot.body_velocity()[0],
        );
        // −3 V pulls: the motors leave their wheels at once; without
        // friction the chassis coasts at u0, the rotors brake and reverse
        // on their own and meet the back edges after the gap's width.
        robot.command([-3.0; 4]);
        let wheel = u0 * N / R;
        let rel = |t: f64| first_order(j, nu, -3.0 * km, w0, t).1 - wheel * t;
        let t_hit = root(|t| -(rel(t) + b), 1e-6, 1.0);
        for t in [0.3 * t_hit, 0.99 * t_hit] {
            robot.advance_to(0.5 + t).unwrap();
            assert_eq!(robot.engaged(), [false; 4], "{integ:?}");
            let (w, th) = first_order(j, nu, -3.0 * km, w0, t);
            assert!((robot.motor_angles_rad()[0] - (th0 + th)).abs() < 1e-9);
            assert!((robot.motor_speeds_rad_s()[0] - w).abs() < 1e-7 * w0);
            assert!((robot.body_velocity()[0] - u0).abs() < 1e-12 * u0);
            assert!((robot.gap_rad()[0] - (0.5 * b + rel(t))).abs() < 1e-9);
        }
        robot.advance_to(0.5 + t_hit + 1e-9).unwrap();
        assert_eq!(robot.engaged(), [true; 4], "{integ:?}");
        assert_eq!(robot.gap_rad()[0], -0.5 * b);
        // Momentum through the gear: 4·J·ω_r + M·u (motor frame) kept.
        let (w_hit, _) = first_order(j, nu, -3.0 * km, w0, t_hit);
        let j_eff = j + m.mass_kg * R * R / (4.0 * N * N);
        let p_before = j * w_hit + (j_eff - j) * wheel;
        let w_after = robot.body_velocity()[0] * N / R;
        assert!(
            (j_eff * w_after - p_before).abs() < 1e-6 * p_before.abs(),
            "{integ:?}: {} vs {p_before}",
            j_eff * w_after
        );
    }
}

/// Motor angles, chassis pose and contacts through 3 s of uneven commands.
fn run(m: &RobotModel, integ: Integrator) -> Vec<([f64; 4], [f64; 3], [bool; 4])> {
    let mut robot = Robot::new(m.clone(), integ).unwrap();
    let mut out = Vec::new();
    let mut s = 0x9e37_79b9_7f4a_7c15u64;
    for k in 0..120 {
        let mut v = [0.0; 4];
        for vi in &mut v {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            let u = (s >> 11) as f64 / (1u64 << 53) as f64;
            // Reversals every 10 samples, uneven between the motors.
            let sign = if (k / 10) % 2 == 0 { 1.0 } else { -1.0 };
            *vi = sign * (2.0 + 4.0 * u);
        }
        robot.command(v);
        robot.advance_to(0.025 * f64::from(k + 1)).unwrap();
        out.push((robot.motor_angles_rad(), robot.pose(), robot.engaged()));
    }
    out
}

#[test]
fn the_default_integrator_agrees_with_fine_rk4_through_the_gaps() {
    // The paper's robot on its 15° ramp (stiction, Coulomb, the slope
    // load), and the uneven plant, with a gap of one pulse.
    for name in ["paper", "uneven", "turning"] {
        let mut s = Scenario::builtin(name).unwrap();
        s.faults.backlash_rad = FRAC_PI_2;
        let m = s.robot_model().unwrap();
        let fast = run(&m, Integrator::Exponential);
        let slow = run(&m, Integrator::Rk4 { h_max_s: 2e-5 });
        let mut separations = 0;
        // Uneven voltages turn the chassis: the default integrator's
        // Lawson steps are good to ~1e-6 pulse there with or without
        // backlash (tests/accuracy.rs); 1e-5 rad is 6e-6 pulse.
        for (k, (a, b)) in fast.iter().zip(&slow).enumerate() {
            assert_eq!(a.2, b.2, "{name} sample {k}: the same contacts");
            for i in 0..4 {
                assert!(
                    (a.0[i] - b.0[i]).abs() < 1e-5,
                    "{name} sample {k} motor {i}: {} vs {}",
                    a.0[i],
                    b.0[i]
                );
            }
            for c in 0..3 {
                assert!((a.1[c] - b.1[c]).abs() < 1e-7, "{name} sample {k}");
            }
            separations += a.2.iter().filter(|e| !**e).count();
        }
        assert!(separations > 0, "{name}: the gaps were crossed");
    }
}

#[test]
fn sp_h_ends_in_band_with_half_a_pulse_of_backlash() {
    let s = Scenario::paper()
        .with_assignments(&["faults.backlash_rad=0.785398"])
        .unwrap();
    let r = simulate(&s, Some(SchemeName::SpH)).unwrap();
    let m = &r.metrics;
    assert!(
        m.encoder_sse_mm <= 2.0 * PULSE_MM && m.sse_mm <= 3.0 * PULSE_MM,
        "{m:?}"
    );
}

#[test]
fn a_bad_backlash_is_refused_naming_the_key() {
    for bad in ["-0.1", "7", "nan", "inf"] {
        let e = Scenario::paper()
            .with_assignments(&[&format!("faults.backlash_rad={bad}")])
            .and_then(|s| s.validate())
            .unwrap_err();
        assert!(e.to_string().contains("faults.backlash_rad"), "{bad}: {e}");
    }
    let mut m = Scenario::paper().robot_model().unwrap();
    m.motors[2].backlash_rad = -1.0;
    let e = RobotModel::new(
        m.mass_kg,
        m.yaw_inertia_kg_m2,
        m.kinematics,
        m.motors,
        m.slope_rad,
        m.ascent_heading_rad,
    )
    .unwrap_err();
    assert_eq!(e.key_name(), Some("motors[bl].backlash_rad"));
}

#[test]
fn two_motors_driving_one_diagonal_share_their_contacts_without_chatter() {
    // An envelope draw (135°, seed 0, run 2): downhill along a diagonal the
    // two driving motors ride at their edges with the idle pair stuck; each
    // impact of one rotor meets the other riding. Both engage together and
    // the stuck wheels hold through the impact: the run completes, in band.
    let keys = [
        "faults.backlash_rad=0.785398",
        "terrain.ascent_heading_deg=135.0",
        "terrain.slope_deg=4.31643936683267",
        "robot.payload_kg=1.136625590751595",
        "spread.torque_constant_scale=[0.9427274726007292,0.9213488139508417,0.965597255291891,0.9458793974546965]",
        "spread.rotor_inertia_scale=[1.0803891511580892,0.9186678948520204,0.9480111525132733,0.9580042903788106]",
        "spread.viscous_scale=[0.9910999530878843,1.0850204800381191,1.0218063086521878,1.0511104930526591]",
        "spread.stiction_scale=[0.9165981084468552,1.002351675329825,0.967340014589445,1.0082685127258888]",
        "spread.coulomb_scale=[0.9952918744332355,1.0355931137762895,0.9474803222624661,1.0776988469228062]",
        "spread.delay_offset_s=[-0.004651242759827466,-0.0021986822673134877,-0.00003976289541887234,-0.0035116167889321596]",
        "trajectory.distance_m=1.293853341140898",
        "trajectory.heading_deg=333.5546163070785",
    ];
    let s = Scenario::paper().with_assignments(&keys).unwrap();
    for scheme in [SchemeName::SpH, SchemeName::SpPid] {
        let r = simulate(&s, Some(scheme)).unwrap();
        if scheme == SchemeName::SpH {
            let m = &r.metrics;
            assert!(
                m.encoder_sse_mm <= 2.0 * PULSE_MM && m.sse_mm <= 3.0 * PULSE_MM,
                "{m:?}"
            );
        }
    }
}

#[test]
fn a_rotor_tipping_the_stuck_chassis_past_its_stiction_is_let_go_without_chatter() {
    // An envelope draw (315°, seed 0, run 0) in its hold: the chassis stuck
    // on a 19.7° slope, BL's rotor at its edge pressing with 0.2 V. Engaged,
    // it tips the rest past stiction (FL and BL break away) and its contact
    // then pulls on its faster wheel; let go, the friction rule alone finds
    // the chassis at rest and the rotor pressing again. The consistent
    // answer is the break-away with BL let go: found, the run completes
    // with every contact and mode consistent (no fallback).
    let keys = [
        "faults.backlash_rad=0.785398",
        "terrain.ascent_heading_deg=315.0",
        "terrain.slope_deg=19.68064332088423",
        "robot.payload_kg=2.9539391138955495",
        "spread.torque_constant_scale=[0.9647583990814583,1.0014674994036918,0.9532285438736626,1.0919193204788094]",
        "spread.rotor_inertia_scale=[0.9051235692779789,0.9521648591241665,0.9266278382372481,0.9466146198760309]",
        "spread.viscous_scale=[1.0646138191128272,0.9546741008665581,1.0040604964477045,1.0440561215724289]",
        "spread.stiction_scale=[0.9403281159121367,0.9819401132983211,1.0021456139672618,1.0842231146197698]",
        "spread.coulomb_scale=[1.0812120846992954,0.9804890886362483,1.0937866200713893,0.9676987078834893]",
        "spread.delay_offset_s=[-0.001715589503971633,-0.002027260049564895,0.00235111821612908,-0.00047621739612905157]",
        "trajectory.distance_m=0.736855512849969",
        "trajectory.heading_deg=148.40249484569696",
    ];
    let s = Scenario::paper().with_assignments(&keys).unwrap();
    let r = simulate(&s, Some(SchemeName::SpH)).unwrap();
    assert_eq!(r.mode_fallbacks, 0);
}
