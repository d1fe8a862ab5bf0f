//! The logged friction-compensated voltage `V_c` is what the compensator
//! computed, not a re-derivation: inside the ±2-pulse band under the default
//! `hold-load` rule, `V_c = −d̂` (before saturation), and it differs from the
//! linear command `V_r` there; in the log read back too.

use sph_sim::SchemeName;
use sph_sim::{read_log, run, Scenario};

#[test]
fn inside_the_band_under_hold_load_the_logged_vc_is_minus_d_hat() {
    let s = Scenario::paper()
        .with_assignments(&["trajectory.distance_m=0.3", "trajectory.hold_s=2.0"])
        .unwrap();
    let dir = std::env::temp_dir().join(format!("sph-sim-vc-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("vc.mcap");
    let r = run(&s, Some(SchemeName::SpH), Some(&path)).unwrap();
    let band_rad = std::f64::consts::PI; // e_min: 2 pulses of π/2 rad
    let mut inside = 0;
    let mut differs = 0;
    for m in &r.series.motors {
        for k in 0..m.compensated_v.len() {
            let e = m.reference_rad[k] - m.measured_rad[k];
            if e.abs() <= band_rad {
                assert_eq!(
                    m.compensated_v[k], -m.disturbance_estimate_v[k],
                    "sample {k}"
                );
                inside += 1;
                if (m.compensated_v[k] - m.command_v[k]).abs() > 1e-3 {
                    differs += 1;
                }
            }
        }
    }
    // The hold at the end is inside the band on every motor, and there
    // V_c = −d̂ is not the command V_r (the old log recorded V_r).
    assert!(inside > 4 * 40, "{inside} in-band samples");
    assert!(differs > 4 * 20, "{differs} in-band samples with V_c ≠ V_r");

    let log = read_log(&path).unwrap();
    let fl = &log.run(SchemeName::SpH.into()).unwrap().channels["/sp-h/motor/fl"];
    assert_eq!(fl.fields["compensated_v"], r.series.motors[0].compensated_v);
    std::fs::remove_dir_all(&dir).ok();
}
