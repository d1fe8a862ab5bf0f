//! `DutyScale` against the definition `duty = round_half_up(|v|·max/supply)`
//! (and `(v/supply + 1)·max/2` for locked antiphase), evaluated in `f64`.

use proptest::prelude::*;
use sph_hal::{ConfigError, DutyScale};

#[test]
fn refuses_invalid_configurations() {
    assert_eq!(DutyScale::new(0, 12.0), Err(ConfigError::ZeroMaxDuty));
    for bad in [0.0, -0.0, -12.0, f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
        assert!(
            matches!(
                DutyScale::new(1000, bad),
                Err(ConfigError::InvalidSupply { .. })
            ),
            "{bad}"
        );
    }
    // So small that 1000 steps per supply overflow f32.
    let tiny = f32::from_bits(1); // 1.4e-45 V
    assert_eq!(
        DutyScale::new(1000, tiny),
        Err(ConfigError::InvalidSupply { supply_v: tiny })
    );
    let s = DutyScale::new(1000, 12.0).unwrap();
    assert!(s.with_supply_v(f32::NAN).is_err());
    assert_eq!(s.with_supply_v(24.0).unwrap().supply_v(), 24.0);
}

#[test]
fn sign_magnitude_points() {
    let s = DutyScale::new(1000, 10.0).unwrap();
    assert_eq!(s.magnitude(5.0), 500);
    assert_eq!(s.magnitude(-5.0), 500);
    assert_eq!(s.magnitude(10.0), 1000);
    assert_eq!(s.magnitude(-1e30), 1000);
    assert_eq!(s.magnitude(0.0), 0);
    assert_eq!(s.magnitude(0.004), 0); // 0.4 step
    assert_eq!(s.magnitude(0.006), 1); // 0.6 step
    assert_eq!(s.magnitude(f32::NAN), 0);
    assert_eq!(s.volts(500), 5.0);
    assert_eq!(s.volts_per_step(), 0.01);
    assert_eq!(s.max_duty(), 1000);
}

#[test]
fn antiphase_points() {
    let s = DutyScale::new(1000, 12.0).unwrap();
    assert_eq!(s.antiphase(0.0), 500);
    assert_eq!(s.antiphase(6.0), 750);
    assert_eq!(s.antiphase(-6.0), 250);
    assert_eq!(s.antiphase(12.0), 1000);
    assert_eq!(s.antiphase(-100.0), 0);
    assert_eq!(s.antiphase(f32::NAN), 500);
    assert_eq!(s.antiphase_volts(750), 6.0);
    assert_eq!(s.antiphase_volts(0), -12.0);
    // Odd full scale: 0 V rounds up to one step above the middle.
    let odd = DutyScale::new(999, 12.0).unwrap();
    assert_eq!(odd.antiphase_zero(), 500);
    assert_eq!(odd.antiphase(0.0), 500);
    assert!((odd.antiphase_volts(500) - 12.0 / 999.0).abs() < 1e-6);
}

/// Round half up in f64, clamped to `0..=max`; `None` near a tie, where
/// the f32 product may fall either side (its relative error is a few f32
/// ulps, 6e-8 each: the tie zone grows with the duty).
fn reference_duty(x: f64, max: u16) -> Option<u16> {
    let x = x.clamp(0.0, max as f64);
    if (x - x.floor() - 0.5).abs() < 1e-3 + 1e-6 * x {
        return None;
    }
    Some((x + 0.5).floor() as u16)
}

proptest! {
    #[test]
    fn magnitude_matches_definition(
        v in -30.0f32..30.0,
        max in 1u16..=u16::MAX,
        supply in 1.0f32..48.0,
    ) {
        let s = DutyScale::new(max, supply).unwrap();
        let exact = (v as f64).abs() * max as f64 / supply as f64;
        if let Some(want) = reference_duty(exact, max) {
            let d = s.magnitude(v);
            prop_assert_eq!(d, want);
            // The represented voltage is within half a step of the
            // command, saturated at the supply.
            let clamped = (v as f64).abs().min(supply as f64);
            let step = supply as f64 / max as f64;
            prop_assert!((s.volts(d) as f64 - clamped).abs() <= 0.5 * step + 1e-5 * supply as f64);
        }
    }

    #[test]
    fn antiphase_matches_definition(
        v in -30.0f32..30.0,
        max in 1u16..=u16::MAX,
        supply in 1.0f32..48.0,
    ) {
        let s = DutyScale::new(max, supply).unwrap();
        let exact = (v as f64 / supply as f64 + 1.0) * max as f64 / 2.0;
        if let Some(want) = reference_duty(exact, max) {
            let d = s.antiphase(v);
            prop_assert_eq!(d, want);
            let clamped = (v as f64).clamp(-(supply as f64), supply as f64);
            let step = supply as f64 / max as f64;
            prop_assert!((s.antiphase_volts(d) as f64 - clamped).abs() <= step + 1e-5 * supply as f64);
        }
    }
}
