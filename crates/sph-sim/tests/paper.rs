//! The paper's experiment (Section 7) on the simulated robot: what the issue
//! says it must show, against the ±2-pulse band (2 × 0.796 mm).

use sph_sim::SchemeName;
use sph_sim::{simulate, InBandChoice, Scenario};

/// ±2 encoder pulses of travel, mm: 2·(π/2 rad)·R/n.
const BAND_MM: f64 = 2.0 * std::f64::consts::FRAC_PI_2 * 38.0 / 75.0;

#[test]
fn sph_ends_inside_the_band_the_earlier_scheme_outside_and_sph_tracks_better() {
    assert!((BAND_MM - 1.59).abs() < 0.01);
    let s = Scenario::paper();
    let sph = simulate(&s, Some(SchemeName::SpH)).unwrap().metrics;
    let pid = simulate(&s, Some(SchemeName::SpPid)).unwrap().metrics;
    // sph's default for SP-H (docs/in-band-rules.md): hold the load, and
    // pulse out of stiction just outside the band.
    assert_eq!(sph.friction, "hold-load-pulse");
    assert_eq!(pid.friction, "zero");
    assert!(sph.sse_mm <= BAND_MM, "SP-H SSE {} mm", sph.sse_mm);
    assert!(
        sph.hold_band_mm <= BAND_MM,
        "SP-H hold band {} mm",
        sph.hold_band_mm
    );
    assert_eq!(sph.hold_breakaways, 0, "SP-H hunts");
    assert!(pid.sse_mm > BAND_MM, "sp-pid SSE {} mm", pid.sse_mm);
    // sp-pid stops short of the target (uphill).
    assert!(pid.along_track_sse_mm > BAND_MM);
    assert!(
        sph.rmse_mm < pid.rmse_mm,
        "RMSE {} vs {}",
        sph.rmse_mm,
        pid.rmse_mm
    );
    // Neither saturates on this run (the paper's point about the PID's
    // saturation is about steps, not this trapezoid).
    assert_eq!(sph.saturated_fraction, 0.0);
    // Holding still, SP-H's disturbance estimate is the load that holds
    // the robot: the slope within a few degrees of the true 15°.
    let slope = sph.slope_estimate_deg.unwrap();
    assert!((slope - 15.0).abs() < 3.0, "slope estimate {slope}°");
}

#[test]
fn the_printed_compensator_hunts_and_hold_load_stops() {
    // Eq. 38 as printed holds the last voltage inside the band: with
    // V_f^min = 0.9 V above the 0.85 V break-away it keeps kicking the robot
    // through the band (docs/in-band-rules.md#hunting). Holding the load stops it for good,
    // however long the hold.
    let mut s = Scenario::paper();
    s.trajectory.hold_s = 8.0;
    s.friction.in_band = InBandChoice::HoldLast;
    let printed = simulate(&s, Some(SchemeName::SpH)).unwrap();
    s.friction.in_band = InBandChoice::HoldLoad;
    let load = simulate(&s, Some(SchemeName::SpH)).unwrap();
    assert!(
        printed.metrics.hold_band_mm > BAND_MM,
        "{}",
        printed.metrics.hold_band_mm
    );
    assert!(
        load.metrics.hold_band_mm <= BAND_MM,
        "{}",
        load.metrics.hold_band_mm
    );
    assert!(
        printed.metrics.hold_breakaways > 10,
        "{}",
        printed.metrics.hold_breakaways
    );
    assert_eq!(load.metrics.hold_breakaways, 0);
    // After the hold has begun: every motor of the load-holding run stays
    // stuck; the printed one keeps slipping.
    let t_stop = 10.5 + 1.0;
    let slips = |r: &sph_sim::RunResult| {
        let k0 = r.series.time_s.iter().position(|t| *t >= t_stop).unwrap();
        r.series.motors[0].stuck[k0..]
            .iter()
            .filter(|x| **x == 0.0)
            .count()
    };
    assert_eq!(slips(&load), 0);
    assert!(slips(&printed) > 10, "{}", slips(&printed));
}

#[test]
fn closed_loop_converges_far_below_a_pulse() {
    // The RK4 reference at half the default step (and so the integration
    // itself) moves the final position by far less than a pulse (0.796 mm).
    let mut s = Scenario::paper();
    s.trajectory.distance_m = 0.3;
    s.trajectory.hold_s = 1.0;
    let a = simulate(&s, Some(SchemeName::SpH)).unwrap();
    s.sim.integrator = sph_sim::IntegratorChoice::Rk4;
    s.sim.substeps = 100;
    let b = simulate(&s, Some(SchemeName::SpH)).unwrap();
    let n = a.series.len();
    let d = (a.series.chassis.x_m[n - 1] - b.series.chassis.x_m[n - 1])
        .hypot(a.series.chassis.y_m[n - 1] - b.series.chassis.y_m[n - 1]);
    assert!(d < 1e-3 * 0.796e-3, "final position moved by {d} m");
    assert_eq!(a.series.motors[0].counts, b.series.motors[0].counts);
}

#[test]
fn straight_runs_keep_the_four_motors_identical_and_the_chassis_straight() {
    // Identical motors, straight along x: every wheel sees the same thing,
    // and the robot neither drifts sideways nor turns (also through the
    // slow break-aways of sp-pid, where a pivot about one side
    // would be a self-consistent but unphysical friction mode).
    for scheme in [SchemeName::SpH, SchemeName::SpPid] {
        let r = simulate(&Scenario::paper(), Some(scheme)).unwrap();
        let m = &r.series.motors;
        for i in 1..4 {
            assert_eq!(m[i].angle_rad, m[0].angle_rad, "{scheme}");
        }
        let c = &r.series.chassis;
        assert!(c.y_m.iter().all(|y| *y == 0.0), "{scheme}");
        assert!(c.yaw_rad.iter().all(|y| *y == 0.0), "{scheme}");
        assert!(r.stick_slip_events > 0);
        assert_eq!(r.mode_fallbacks, 0);
    }
}

#[test]
fn diagonal_travel_leaves_the_idle_wheels_at_rest() {
    // At 45° the front-left and back-right references are zero. On flat
    // ground those wheels must never turn: stiction holds them while the
    // others drive. (On the 15° ramp they cannot: the force along their
    // diagonal needs 1.31 V-equivalent each, above the 0.85 V break-away,
    // so their own controllers have to push.)
    let mut s = Scenario::builtin("diagonal").unwrap();
    s.terrain.slope_deg = 0.0;
    s.trajectory.distance_m = 0.2;
    s.trajectory.hold_s = 0.5;
    let r = simulate(&s, Some(SchemeName::SpH)).unwrap();
    for i in [0, 3] {
        assert!(r.series.motors[i]
            .reference_rad
            .iter()
            .all(|x| x.abs() < 1e-9));
        assert!(
            r.series.motors[i].angle_rad.iter().all(|x| x.abs() < 1e-9),
            "motor {i}"
        );
    }
    assert!(r.metrics.sse_mm <= BAND_MM * 2.0, "{}", r.metrics.sse_mm);
}
