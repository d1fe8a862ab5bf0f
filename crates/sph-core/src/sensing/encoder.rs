//! Incremental encoders: counts to motor-shaft radians, and wrap-safe
//! differences of free-running 16- and 32-bit hardware counters.
//!
//! The paper's encoder gives 4 pulses per motor turn (300 per wheel turn
//! through the 1:75 gear): one pulse is π/2 rad at the motor, 1.2° at the
//! wheel, 0.796 mm of travel.

use crate::error::{positive, Result};
use crate::real::Real;

/// Pulses per motor turn of the paper's encoder.
pub const PAPER_COUNTS_PER_TURN: u32 = 4;

/// Signed change of a free-running 16-bit counter from `old` to `new`,
/// correct across wrap-around as long as the true change is within ±32767.
#[inline]
pub const fn wrap_diff_u16(new: u16, old: u16) -> i16 {
    new.wrapping_sub(old) as i16
}

/// Signed change of a free-running 32-bit counter from `old` to `new`,
/// correct across wrap-around as long as the true change is within ±2³¹−1.
#[inline]
pub const fn wrap_diff_u32(new: u32, old: u32) -> i32 {
    new.wrapping_sub(old) as i32
}

/// Conversion between counts and motor-shaft radians.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Encoder {
    counts_per_turn: u32,
    rad_per_count: f64,
}

impl Encoder {
    /// An encoder with `counts_per_turn` pulses per motor turn (> 0).
    pub fn new(counts_per_turn: u32) -> Result<Self> {
        positive("counts_per_turn", counts_per_turn as f64)?;
        Ok(Encoder {
            counts_per_turn,
            rad_per_count: core::f64::consts::TAU / counts_per_turn as f64,
        })
    }

    /// The paper's 4 pulses per motor turn.
    pub const fn paper() -> Self {
        Encoder {
            counts_per_turn: PAPER_COUNTS_PER_TURN,
            rad_per_count: core::f64::consts::FRAC_PI_2,
        }
    }

    /// Pulses per motor turn.
    pub const fn counts_per_turn(&self) -> u32 {
        self.counts_per_turn
    }

    /// One pulse, rad at the motor shaft.
    pub const fn rad_per_count(&self) -> f64 {
        self.rad_per_count
    }

    /// `counts` → rad (exact in `f64` for |counts| < 2⁵³).
    #[inline]
    pub fn counts_to_rad<T: Real>(&self, counts: i64) -> T {
        T::of(counts as f64 * self.rad_per_count)
    }

    /// Angle → counts, truncating toward −∞ as a quadrature decoder does.
    pub fn rad_to_counts(&self, angle_rad: f64) -> i64 {
        libm::floor(angle_rad / self.rad_per_count) as i64
    }
}

/// Accumulates a free-running hardware counter into a 64-bit position.
#[derive(Debug, Clone, Copy, Default)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct CountTracker {
    last_raw: Option<u32>,
    total: i64,
}

impl CountTracker {
    /// Starts at position 0 with the first reading.
    pub const fn new() -> Self {
        CountTracker {
            last_raw: None,
            total: 0,
        }
    }

    /// Feeds a 32-bit counter reading; returns the change since the last one.
    #[inline]
    pub fn update_u32(&mut self, raw: u32) -> i32 {
        let d = match self.last_raw {
            Some(old) => wrap_diff_u32(raw, old),
            None => 0,
        };
        self.last_raw = Some(raw);
        self.total = self.total.wrapping_add(d as i64);
        d
    }

    /// Feeds a 16-bit counter reading; returns the change since the last one.
    #[inline]
    pub fn update_u16(&mut self, raw: u16) -> i16 {
        let d = match self.last_raw {
            Some(old) => wrap_diff_u16(raw, old as u16),
            None => 0,
        };
        self.last_raw = Some(raw as u32);
        self.total = self.total.wrapping_add(d as i64);
        d
    }

    /// Accumulated position, counts.
    pub fn position_counts(&self) -> i64 {
        self.total
    }

    /// Sets the accumulated position (counts), keeping the last raw reading.
    pub fn set_position_counts(&mut self, counts: i64) {
        self.total = counts;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wraps_both_widths() {
        assert_eq!(wrap_diff_u16(2, 65534), 4);
        assert_eq!(wrap_diff_u16(65534, 2), -4);
        assert_eq!(wrap_diff_u32(1, u32::MAX), 2);
        assert_eq!(wrap_diff_u32(u32::MAX, 1), -2);
        let mut t = CountTracker::new();
        let mut raw: u16 = 65000;
        t.update_u16(raw);
        for _ in 0..1000 {
            raw = raw.wrapping_add(7);
            t.update_u16(raw);
        }
        assert_eq!(t.position_counts(), 7000);
    }

    #[test]
    fn paper_pulse_is_quarter_turn() {
        let e = Encoder::paper();
        assert_eq!(e.counts_to_rad::<f64>(2), core::f64::consts::PI);
        assert_eq!(e.rad_to_counts(-0.1), -1);
        assert_eq!(Encoder::new(4).unwrap(), e);
        assert!(Encoder::new(0).is_err());
    }
}
