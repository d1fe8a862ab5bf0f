//! The fault guard after each step checks only what can diverge (for SP-H:
//! the applied, linear and command voltages). Its completeness is checked
//! here against the full state probe: after every step either every state
//! is finite or the step was refused and the scheme re-initialised.

use proptest::prelude::*;
use sph_core::{Drive, FaultKind, FrictionParams, InBand, Scheme, SmithConfig, SpH, SpHCoeffs};

fn garbage32() -> impl Strategy<Value = f32> {
    prop_oneof![
        4 => -1e4f32..1e4,
        1 => Just(f32::NAN),
        1 => Just(f32::INFINITY),
        1 => Just(f32::MAX),
        1 => Just(-f32::MAX),
        1 => Just(1e30f32),
        1 => Just(-1e30f32),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 128, .. ProptestConfig::default() })]

    #[test]
    fn every_state_stays_finite_or_the_step_is_refused(
        seq in prop::collection::vec((garbage32(), garbage32()), 1..150),
    ) {
        let cfg = SmithConfig::paper_exact();
        let mut c = SpH::<f32, 4>::new(&cfg).unwrap();
        let mut d = Drive::<f32>::new(Some(FrictionParams::paper(InBand::HoldLast)), 8.7).unwrap();
        for &(r, y) in &seq {
            let a = c.step_with(r, y, &mut d);
            prop_assert!(a.applied_v.is_finite() && a.applied_v.abs() <= 8.7);
            prop_assert!(c.is_finite(), "r={r} y={y}: a state is not finite");
            if !c.fault_status().active {
                prop_assert!(a.linear_v.is_finite() && c.signals().command_v.is_finite());
            }
        }
    }
}

#[test]
fn an_overflowing_error_is_a_non_finite_state_fault_and_recovers() {
    // Two finite f32 angles whose difference overflows: the command is
    // infinite, the guard re-initialises the scheme and outputs 0 V.
    let k = SpHCoeffs::<f32>::design(&SmithConfig::paper_exact()).unwrap();
    let mut c = SpH::<f32, 4, ()>::from_coeffs(&k).unwrap();
    let mut d = Drive::<f32>::new(Some(FrictionParams::paper(InBand::HoldLoad)), 8.7).unwrap();
    assert!(c.step_with(10.0, 0.0, &mut d).applied_v > 0.0);
    // A first sample (no increments, so no encoder-jump refusal).
    c.reset();
    let a = c.step_with(3e38, -3e38, &mut d);
    assert_eq!((a.applied_v, a.linear_v), (0.0, 0.0));
    let f = c.fault_status();
    assert!(f.active && f.last == Some(FaultKind::NonFiniteState));
    assert!(c.is_finite());
    // Re-initialised: the next sample is a first sample again.
    let mut fresh = SpH::<f32, 4, ()>::from_coeffs(&k).unwrap();
    let mut fd = Drive::<f32>::new(Some(FrictionParams::paper(InBand::HoldLoad)), 8.7).unwrap();
    let want = fresh.step_with(2.0, 0.5, &mut fd);
    assert_eq!(c.step_with(2.0, 0.5, &mut d), want);
    assert!(!c.fault_status().active);
}
