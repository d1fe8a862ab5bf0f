//! Volts ↔ duty steps for a given supply: the one place where the
//! controller's voltage meets the timer's compare register.
//!
//! A bridge fed from `supply_v` that is switched on for a fraction `d/max`
//! of each PWM period applies a mean `d/max · supply_v` to the motor
//! (sign-magnitude), or `(2d/max − 1) · supply_v` (locked antiphase). The
//! scale keeps `max/supply_v` and `supply_v/max`, so a command costs one
//! multiply and no division; a new supply reading ([`DutyScale::with_supply_v`])
//! costs two divisions.

use crate::error::ConfigError;

/// Duty scaling of one PWM channel on one supply.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DutyScale {
    max_duty: u16,
    supply_v: f32,
    duty_per_v: f32,
    v_per_duty: f32,
}

/// `|x|` without libm.
#[inline]
fn abs(x: f32) -> f32 {
    if x < 0.0 {
        -x
    } else {
        x
    }
}

/// Rounds `x` to the nearest duty step in `0..=max` (half up); NaN → 0.
#[inline]
fn to_duty(x: f32, max: u16) -> u16 {
    let top = max as f32;
    if x >= top {
        max
    } else if x > 0.0 {
        // `as` saturates and is exact for these magnitudes (< 65536 + 0.5).
        (x + 0.5) as u16
    } else {
        0
    }
}

impl DutyScale {
    /// A channel whose full scale (`SetDutyCycle::max_duty_cycle`) is
    /// `max_duty` steps, on a supply of `supply_v` volts.
    ///
    /// # Errors
    /// [`ConfigError::ZeroMaxDuty`] for `max_duty == 0`;
    /// [`ConfigError::InvalidSupply`] unless `supply_v` is finite and
    /// positive (and not so small that `max_duty / supply_v` overflows).
    pub fn new(max_duty: u16, supply_v: f32) -> Result<Self, ConfigError> {
        if max_duty == 0 {
            return Err(ConfigError::ZeroMaxDuty);
        }
        let top = max_duty as f32;
        let duty_per_v = top / supply_v;
        // `supply_v > 0` is false for NaN; the quotient catches subnormals.
        if !(supply_v.is_finite() && supply_v > 0.0 && duty_per_v.is_finite()) {
            return Err(ConfigError::InvalidSupply { supply_v });
        }
        Ok(DutyScale {
            max_duty,
            supply_v,
            duty_per_v,
            v_per_duty: supply_v / top,
        })
    }

    /// The same channel on a new supply reading `supply_v` (V), e.g. a
    /// battery measured by the ADC.
    ///
    /// # Errors
    /// As [`DutyScale::new`]; `self` is unchanged then.
    pub fn with_supply_v(&self, supply_v: f32) -> Result<Self, ConfigError> {
        DutyScale::new(self.max_duty, supply_v)
    }

    /// Full-scale duty (100 %), steps.
    pub const fn max_duty(&self) -> u16 {
        self.max_duty
    }

    /// Supply voltage, V.
    pub const fn supply_v(&self) -> f32 {
        self.supply_v
    }

    /// One duty step, V (`supply_v / max_duty`): the output resolution.
    pub const fn volts_per_step(&self) -> f32 {
        self.v_per_duty
    }

    /// Duty for a magnitude of `volts` (V, sign ignored), rounded to the
    /// nearest step and saturated at full scale (`|volts| ≥ supply_v`);
    /// NaN gives 0.
    #[inline]
    pub fn magnitude(&self, volts: f32) -> u16 {
        to_duty(abs(volts) * self.duty_per_v, self.max_duty)
    }

    /// Mean voltage of `duty` steps, V (`duty · supply_v / max_duty`).
    #[inline]
    pub fn volts(&self, duty: u16) -> f32 {
        duty as f32 * self.v_per_duty
    }

    /// Locked-antiphase duty for `volts` (V, signed): `max/2` is 0 V, `0`
    /// full reverse, `max` full forward; rounded to the nearest step and
    /// saturated at `±supply_v`; NaN gives [`DutyScale::antiphase_zero`].
    #[inline]
    pub fn antiphase(&self, volts: f32) -> u16 {
        if volts.is_nan() {
            return self.antiphase_zero();
        }
        let half = 0.5 * self.max_duty as f32;
        to_duty(half + volts * (0.5 * self.duty_per_v), self.max_duty)
    }

    /// Locked-antiphase duty of 0 V rounded half up: `⌈max/2⌉`. Exactly
    /// 0 V for an even `max_duty`, one step (`+volts_per_step`) above it
    /// for an odd one.
    #[inline]
    pub const fn antiphase_zero(&self) -> u16 {
        self.max_duty / 2 + self.max_duty % 2
    }

    /// Mean voltage of a locked-antiphase `duty`, V
    /// (`(2·duty − max) · supply_v / max`).
    #[inline]
    pub fn antiphase_volts(&self, duty: u16) -> f32 {
        (2 * duty as i32 - self.max_duty as i32) as f32 * self.v_per_duty
    }
}
