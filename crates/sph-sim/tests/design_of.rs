//! `robustness::design_of` gives back the design a built scheme implements:
//! Φ(ω) of the rebuilt configuration equals Φ(ω) of the configuration the
//! scheme was built from, and designs `phi` cannot rebuild are refused.

use sph_core::{AnyScheme, DsmcIs, DsmcIsConfig, SmithConfig, SpPid, SpPidConfig, SCHEME_NAMES};
use sph_design::robustness::{design_of, phi};

#[test]
fn every_default_design_is_rebuilt() {
    let cfg = SmithConfig::paper_exact();
    for &name in SCHEME_NAMES {
        let scheme = AnyScheme::<f64, 8>::by_name(name, &cfg).unwrap();
        let (got, back) = design_of(&scheme).unwrap();
        assert_eq!(got, name);
        for w in [0.05, 0.5, 5.0, 50.0, 500.0] {
            let a = phi(name, &cfg, w).unwrap();
            let b = phi(name, &back, w).unwrap();
            assert!(
                (a - b).abs() <= 1e-12 * a,
                "{name} at {w} rad/s: {a} vs {b}"
            );
        }
    }
}

#[test]
fn other_pid_and_sliding_mode_designs_are_refused() {
    let mut pid = SpPidConfig::paper_exact().unwrap();
    pid.gains.kp *= 1.5;
    let s = AnyScheme::<f64, 8>::SpPid(SpPid::new(&pid).unwrap());
    assert_eq!(design_of(&s).unwrap_err().param, "gains");

    let mut d = DsmcIsConfig::from_smith(&SmithConfig::paper_exact()).unwrap();
    d.switching_gain_v *= 2.0;
    let s = AnyScheme::<f64, 8>::DsmcIs(DsmcIs::new(&d).unwrap());
    assert_eq!(design_of(&s).unwrap_err().param, "compensator");
}
