//! The plant (`sph_sim::physics`) against closed forms: eq. 7 for straight
//! travel, the break-away threshold of a parked robot, coasting to a stop
//! under Coulomb friction, diagonal travel, and convergence in the step.

use sph_core::GRAVITY_M_S2;
use sph_sim::physics::{Integrator, Robot, RobotModel, WheelMode};
use sph_sim::Scenario;

fn model(slope_deg: f64, payload_kg: f64) -> RobotModel {
    let mut s = Scenario::paper();
    s.terrain.slope_deg = slope_deg;
    s.robot.payload_kg = payload_kg;
    s.robot_model().unwrap()
}

/// Every test runs on both integrators: the default (exponential) and the
/// RK4 reference at step `h_max_s`.
fn both(h_max_s: f64) -> [Integrator; 2] {
    [Integrator::Exponential, Integrator::Rk4 { h_max_s }]
}

/// Eq. 7 in the motor frame for straight travel from rest under a constant
/// net torque `tau` (N·m): `J θ̈ + ν θ̇ = tau`, θ(0) = θ̇(0) = 0.
fn eq7_angle(j: f64, nu: f64, tau: f64, t: f64) -> f64 {
    let b = nu / j;
    let a = tau / j;
    (a / b) * (t - (1.0 - (-b * t).exp()) / b)
}

#[test]
fn straight_climb_reduces_to_eq_7() {
    // 3.8 kg on 15°: the load (0.70 V) is below stiction, so the robot
    // waits at rest through the delay; then 3 V drives it up the slope.
    let m = model(15.0, 0.0);
    let mot = m.motors[0];
    let (km, n, r) = (mot.torque_constant_nm_per_v, 75.0, 0.038);
    let j = mot.rotor_inertia_kg_m2 + 3.8 * r * r / (4.0 * n * n);
    let load = r * 3.8 * GRAVITY_M_S2 * 15f64.to_radians().sin() / (4.0 * n);
    let tau = km * 3.0 - mot.coulomb_nm - load;
    for integ in both(0.025 / 50.0) {
        let mut robot = Robot::new(m.clone(), integ).unwrap();
        robot.command([3.0; 4]);
        for &t in &[0.03, 0.0539, 0.06, 0.2, 0.5, 1.0] {
            robot.advance_to(t).unwrap();
            let want = eq7_angle(j, mot.viscous_nm_s_per_rad, tau, (t - 0.0539).max(0.0));
            for (i, th) in robot.motor_angles_rad().iter().enumerate() {
                assert!(
                    (th - want).abs() <= 1e-9 * (1.0 + want.abs()),
                    "t={t} motor {i}: {th} vs eq.7 {want}"
                );
            }
            // Chassis travel is R·θ/n; no drift, no turn.
            let p = robot.pose();
            assert!(
                (p[0] - r * want / n).abs() < 1e-11 && p[1].abs() < 1e-12 && p[2].abs() < 1e-12
            );
        }
    }
}

#[test]
fn break_away_just_above_stiction_is_symmetric() {
    // 3.8 kg on 15° holds at rest (0.70 V load < 0.85 V). Four equal
    // voltages just above load + stiction break all four wheels free
    // together: the robot goes straight, it does not pivot about one
    // side (an asymmetric mode is also self-consistent for the rigid
    // friction problem, but not the limit of any compliant contact).
    for (extra, integ) in [0.001, 0.05, 0.3]
        .into_iter()
        .flat_map(|e| both(5e-4).map(|i| (e, i)))
    {
        let m = model(15.0, 0.0);
        let v = m.motors[0].torque_constant_nm_per_v;
        let load = 0.038 * 3.8 * GRAVITY_M_S2 * 15f64.to_radians().sin() / (4.0 * 75.0 * v);
        let mut robot = Robot::new(m, integ).unwrap();
        robot.command([load + 0.85 + extra; 4]);
        robot.advance_to(0.5).unwrap();
        let th = robot.motor_angles_rad();
        assert!(th[0] > 0.0, "{extra}: did not move");
        for t in th {
            assert_eq!(t, th[0], "{extra}: {th:?}");
        }
        assert_eq!(robot.pose()[2], 0.0, "{extra}: turned");
    }
}

#[test]
fn parked_robot_slides_back_only_on_a_slope_steeper_than_stiction() {
    // 7.08 kg, gravity straight along the body x (or y) axis: the load
    // V_d = R·M·g·sin α/(4·n·K_m) equals the 0.85 V break-away at 9.68°.
    let mass = 7.08;
    let km = 1.74e-3;
    let sin0 = 0.85 * 4.0 * 75.0 * km / (0.038 * mass * GRAVITY_M_S2);
    assert!((sin0.asin().to_degrees() - 9.68).abs() < 0.01);
    // Locked Mecanum wheels hold a force F only while
    // |F_x| + |F_y| ≤ 4·n·F_s/R (a force along a diagonal is resisted by
    // two wheels only; the other two roll on their rollers), so the
    // threshold for ascent heading β is sin α = sin α0/(|cos β| + |sin β|).
    for heading in [0.0f64, 90.0, 180.0, -90.0, 33.0, 45.0, 150.0] {
        let b = heading.to_radians();
        let threshold = (sin0 / (b.cos().abs() + b.sin().abs())).asin().to_degrees();
        for ((delta, slides), integ) in [(-0.2, false), (0.2, true)]
            .into_iter()
            .flat_map(|d| both(5e-4).map(|i| (d, i)))
        {
            let mut s = Scenario::paper();
            s.terrain.ascent_heading_deg = heading;
            s.terrain.slope_deg = threshold + delta;
            let mut robot = Robot::new(s.robot_model().unwrap(), integ).unwrap();
            robot.advance_to(1.0).unwrap();
            let p = robot.pose();
            if slides {
                // Downhill, at least a pulse (0.8 mm) in a second.
                let down = -(p[0] * b.cos() + p[1] * b.sin());
                assert!(down > 1e-3, "heading {heading}: did not slide ({p:?})");
            } else {
                assert_eq!(p, [0.0; 3], "heading {heading}: moved on a gentle slope");
                assert!(robot.wheel_modes().iter().all(|m| *m == WheelMode::Stuck));
            }
            assert_eq!(robot.fallback_count(), 0);
        }
    }
    // Steeper, straight ahead uphill: slides back, every motor following
    // eq. 7 with the net torque −(load − Coulomb).
    let alpha = sin0.asin().to_degrees() + 2.0;
    let m = model(alpha, 3.28);
    let mot = m.motors[0];
    let j = mot.rotor_inertia_kg_m2 + mass * 0.038f64.powi(2) / (4.0 * 75.0f64.powi(2));
    let load = 0.038 * mass * GRAVITY_M_S2 * alpha.to_radians().sin() / 300.0;
    for integ in both(5e-4) {
        let mut robot = Robot::new(m.clone(), integ).unwrap();
        robot.advance_to(0.5).unwrap();
        let want = eq7_angle(j, mot.viscous_nm_s_per_rad, -(load - mot.coulomb_nm), 0.5);
        assert!(want < -20.0);
        for th in robot.motor_angles_rad() {
            assert!((th - want).abs() < 1e-9 * want.abs(), "{th} vs {want}");
        }
    }
}

#[test]
fn coasting_robot_stops_where_coulomb_friction_says_and_stays() {
    // Flat ground: drive at 4 V until t = 0.5 s, then 0 V. After the
    // switch J·ω̇ = −ν·ω − F_k: it stops at t* = ln(1 + ν·ω0/F_k)·J/ν and
    // then stays stuck (no chatter, no creep).
    let m = model(0.0, 3.28);
    let mot = m.motors[0];
    let j = mot.rotor_inertia_kg_m2 + 7.08 * 0.038f64.powi(2) / (4.0 * 75.0f64.powi(2));
    for integ in both(5e-4) {
        let mut robot = Robot::new(m.clone(), integ).unwrap();
        robot.command([4.0; 4]);
        robot.advance_to(0.5 - mot.delay_s).unwrap();
        robot.command([0.0; 4]);
        robot.advance_to(0.5).unwrap();
        let w0 = robot.motor_speeds_rad_s()[0];
        let th0 = robot.motor_angles_rad()[0];
        let b = mot.viscous_nm_s_per_rad / j;
        let c = mot.coulomb_nm / j;
        let t_stop = (1.0 + b * w0 / c).ln() / b;
        let th_stop = th0 + (w0 + c / b) * (1.0 - (-b * t_stop).exp()) / b - c / b * t_stop;
        robot.advance_to(0.5 + t_stop + 0.5).unwrap();
        assert!(robot.wheel_modes().iter().all(|m| *m == WheelMode::Stuck));
        assert!(
            robot.event_count() >= 1 && robot.event_count() <= 4,
            "{}",
            robot.event_count()
        );
        for th in robot.motor_angles_rad() {
            assert!((th - th_stop).abs() < 1e-6, "{th} vs {th_stop}");
        }
        let p = robot.pose();
        robot.advance_to(5.0).unwrap();
        assert_eq!(robot.pose(), p);
        assert_eq!(robot.fallback_count(), 0);
    }
}

#[test]
fn diagonal_drive_keeps_the_idle_pair_stuck() {
    // FR and BL driven forward, FL and BR unpowered: the chassis moves
    // along the 45° diagonal, FL and BR never turn.
    for integ in both(5e-4) {
        let mut robot = Robot::new(model(0.0, 0.0), integ).unwrap();
        robot.command([0.0, 3.0, 3.0, 0.0]);
        robot.advance_to(1.0).unwrap();
        let th = robot.motor_angles_rad();
        assert_eq!(th[0], 0.0);
        assert_eq!(th[3], 0.0);
        assert!(th[1] > 100.0 && (th[1] - th[2]).abs() < 1e-9 * th[1]);
        let p = robot.pose();
        assert!((p[0] - p[1]).abs() < 1e-12 && p[0] > 0.01 && p[2].abs() < 1e-12);
        assert_eq!(robot.wheel_modes()[0], WheelMode::Stuck);
        assert_eq!(robot.wheel_modes()[3], WheelMode::Stuck);
    }
}

#[test]
fn integration_converges_far_below_a_pulse() {
    // Open loop with delays, break-away, reversal and sticking, on the
    // slope, turning: halve the RK4 step and compare the end pose; the
    // exponential integrator lands on the same pose.
    let run = |integ: Integrator| {
        let mut s = Scenario::paper();
        s.terrain.ascent_heading_deg = 30.0;
        let mut robot = Robot::new(s.robot_model().unwrap(), integ).unwrap();
        for k in 0..120 {
            let t = k as f64 * 0.025;
            robot.advance_to(t).unwrap();
            let a = 4.0 * (t * 2.0).sin();
            robot.command([a + 1.0, a + 2.0, a + 1.5, a + 0.5]);
        }
        robot.advance_to(3.5).unwrap();
        (robot.pose(), robot.motor_angles_rad(), robot.event_count())
    };
    let (p1, th1, e1) = run(Integrator::Rk4 {
        h_max_s: 0.025 / 25.0,
    });
    let (p2, th2, e2) = run(Integrator::Rk4 {
        h_max_s: 0.025 / 50.0,
    });
    let (p3, th3, e3) = run(Integrator::Exponential);
    assert!(e1 > 2 && e1 == e2 && e3 == e2, "{e1} {e2} {e3}");
    for (p, th) in [(p1, th1), (p3, th3)] {
        let d = ((p[0] - p2[0]).powi(2) + (p[1] - p2[1]).powi(2)).sqrt();
        // A pulse is 0.796 mm of travel; ask for a thousandth of it.
        assert!(d < 1e-3 * 0.796e-3, "end position moved by {d} m");
        for i in 0..4 {
            assert!((th[i] - th2[i]).abs() < 1e-6, "{} {}", th[i], th2[i]);
        }
    }
}

#[test]
fn the_scenario_chooses_the_integrator() {
    let s = Scenario::paper();
    assert_eq!(s.integrator(0.025), Integrator::Exponential);
    let s = s
        .with_assignments(&["sim.integrator = \"rk4\"", "sim.substeps = 10"])
        .unwrap();
    assert_eq!(s.integrator(0.025), Integrator::Rk4 { h_max_s: 0.0025 });
    // A sampling period shorter than Ts/substeps bounds the step.
    assert_eq!(s.integrator(0.001), Integrator::Rk4 { h_max_s: 0.001 });
    let e = Scenario::paper()
        .with_assignments(&["sim.integrator = \"euler\""])
        .unwrap_err();
    assert_eq!(e.key_name(), Some("sim.integrator"), "{e}");
    let e = Robot::new(s.robot_model().unwrap(), Integrator::Rk4 { h_max_s: 0.0 }).unwrap_err();
    assert!(e.key_name().is_some(), "{e}");
}

#[test]
fn a_compute_latency_delays_each_switch_by_exactly_that_time() {
    // 3 V computed at 0, 5 V at 25 ms, each reaching the amplifier 7 ms
    // after its sample and the motor 53.9 ms after that: the flat-ground
    // motion is eq. 7 driven by the two steps, each shifted by L + c
    // (the equation is linear while every wheel slips forward).
    let m = model(0.0, 0.0);
    let mot = m.motors[0];
    let (km, n, r) = (mot.torque_constant_nm_per_v, 75.0, 0.038);
    let j = mot.rotor_inertia_kg_m2 + 3.8 * r * r / (4.0 * n * n);
    let (l, c) = (mot.delay_s, 0.007);
    let tau1 = km * 3.0 - mot.coulomb_nm;
    let tau2 = km * 2.0;
    for integ in both(0.025 / 50.0) {
        let mut robot = Robot::new(m.clone(), integ).unwrap();
        robot.command_after([3.0; 4], c);
        robot.advance_to(0.025).unwrap();
        robot.command_after([5.0; 4], c);
        // Just before and at the first switch.
        robot.advance_to(l + c - 1e-9).unwrap();
        assert_eq!(robot.terminal_voltages_v(), [0.0; 4]);
        robot.advance_to(l + c).unwrap();
        assert_eq!(robot.terminal_voltages_v(), [3.0; 4]);
        robot.advance_to(0.025 + l + c - 1e-9).unwrap();
        assert_eq!(robot.terminal_voltages_v(), [3.0; 4]);
        for &t in &[0.025 + l + c, 0.1, 0.2, 0.5, 1.0] {
            robot.advance_to(t).unwrap();
            let nu = mot.viscous_nm_s_per_rad;
            let want = eq7_angle(j, nu, tau1, (t - l - c).max(0.0))
                + eq7_angle(j, nu, tau2, (t - 0.025 - l - c).max(0.0));
            assert_eq!(robot.terminal_voltages_v(), [5.0; 4]);
            for (i, th) in robot.motor_angles_rad().iter().enumerate() {
                assert!(
                    (th - want).abs() <= 1e-9 * (1.0 + want.abs()),
                    "t={t} motor {i}: {th} vs eq.7 {want}"
                );
            }
        }
    }
}
