//! sp-pid's rest-state window (`Scenario::rest_window`) against
//! an independent computation: a scan of the PID command `V_r` through
//! sph-core's own friction compensator (eq. 38) and the stiction test on the
//! net voltage, with the rest error `e = (A0/B0)·L0·V_r` from the model
//! parameters; and the paper run of `sp-pid`, which must stop inside it.

use sph_core::{FrictionCompensator, FrictionParams, InBand};
use sph_sim::Scenario;
use sph_sim::SchemeName;

/// (min, max) of the rest errors outside the band found by scanning `V_r`.
fn scan(s: &Scenario) -> Option<(f64, f64)> {
    let cfg = s.smith_config().unwrap();
    let gain = cfg.model.a / cfg.model.b * cfg.model.delay_s;
    let m = &s.motor;
    // Slope load at each motor, V, written out (eq. 8, motor frame).
    let mass = s.robot.mass_kg + s.robot.payload_kg;
    let load = m.wheel_radius_m * mass * 9.80665 * s.terrain.slope_deg.to_radians().sin()
        / (4.0 * m.gear_ratio * m.torque_constant_nm_per_v);
    let band = s.friction.band_pulses * 2.0 * std::f64::consts::PI / m.counts_per_turn as f64;
    let mut fc = FrictionCompensator::<f64>::new(FrictionParams {
        min_v: s.friction.min_v,
        coulomb_v: s.friction.coulomb_v,
        band_rad: band,
        in_band: InBand::Zero,
        kick_model_input: sph_core::KickModelInput::Command,
        rest_samples: sph_core::PAPER_REST_SAMPLES,
    })
    .unwrap();
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    let n = 2_000_000;
    for i in 0..=n {
        let vr = -8.0 + 16.0 * i as f64 / n as f64;
        let e = gain * vr;
        if e.abs() <= band {
            continue;
        }
        let vc = fc.compensate(vr, e, 0.0);
        if (vc - load).abs() <= m.stiction_v {
            lo = lo.min(e);
            hi = hi.max(e);
        }
    }
    (lo <= hi).then_some((lo, hi))
}

#[test]
fn paper_window_matches_the_scan_and_the_run() {
    let s = Scenario::paper();
    let w = s.rest_window().unwrap().unwrap();
    let (lo, hi) = scan(&s).unwrap();
    let step = 16.0 / 2e6 * 4.403; // the scan's resolution in e, rad
    assert!(
        (w.measured_min_rad - lo).abs() <= step,
        "{} vs {lo}",
        w.measured_min_rad
    );
    assert!(
        (w.measured_max_rad - hi).abs() <= step,
        "{} vs {hi}",
        w.measured_max_rad
    );
    // The paper's values: (π, 8.22] rad, 0.80–4.17 mm, load 1.31 V.
    assert!((w.measured_min_rad - std::f64::consts::PI).abs() < 1e-12);
    assert!(
        (w.measured_max_rad - 8.225).abs() < 0.01,
        "{}",
        w.measured_max_rad
    );
    assert!((w.load_v - 1.31).abs() < 0.01);
    assert!((w.position_min_mm - 0.796).abs() < 0.01 && (w.position_max_mm - 4.17).abs() < 0.01);
    // The paper's 7.18 mm is not a rest state of this model.
    assert!(7.18 > w.position_max_mm);
    // The run stops inside the window.
    let mut sc = s.clone();
    sc.friction.in_band = sph_sim::InBandChoice::Zero;
    let r = sph_sim::simulate(&sc, Some(SchemeName::SpPid)).unwrap();
    let a = r.metrics.along_track_sse_mm;
    assert!(
        a > w.position_min_mm && a <= w.position_max_mm + 1e-9,
        "{a} outside {w:?}"
    );
}

#[test]
fn other_slopes_and_flat_ground() {
    for slope in [0.0, 5.0, 10.0, 20.0] {
        let mut s = Scenario::paper();
        s.terrain.slope_deg = slope;
        let got = s.rest_window().unwrap();
        let want = scan(&s);
        match (got, want) {
            (None, None) => {}
            (Some(w), Some((lo, hi))) => {
                let step = 16.0 / 2e6 * 4.403;
                assert!(
                    (w.measured_min_rad - lo).abs() <= step,
                    "{slope}°: {w:?} vs {lo}"
                );
                assert!(
                    (w.measured_max_rad - hi).abs() <= step,
                    "{slope}°: {w:?} vs {hi}"
                );
            }
            (g, w) => panic!("{slope}°: {g:?} vs {w:?}"),
        }
    }
    let mut s = Scenario::paper();
    s.friction.enabled = false;
    assert!(s.rest_window().unwrap().is_none());
}
