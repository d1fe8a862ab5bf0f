//! The floating-point scalar the run-time code is generic over.
//!
//! Design arithmetic (discretisation, tuning) is always done in `f64` at
//! construction time and the resulting coefficients are converted to the
//! run-time type `T`. The per-sample `step` code then only uses `+`, `-`,
//! `*` and comparisons in `T`: no division, no libm call, no soft-float on an
//! FPU-equipped MCU when `T = f32`.

use core::fmt::Debug;
use core::ops::{Add, AddAssign, Mul, Neg, Sub, SubAssign};

/// A real scalar: implemented for `f32` and `f64`.
pub trait Real:
    Copy
    + Debug
    + Default
    + PartialOrd
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
    + Send
    + Sync
    + 'static
{
    /// Zero.
    const ZERO: Self;
    /// One.
    const ONE: Self;
    /// Converts from `f64` (rounding to nearest for `f32`).
    fn of(x: f64) -> Self;
    /// Converts to `f64` (exact).
    fn to_f64(self) -> f64;
    /// Converts from `i32` (one instruction on an FPU; exact below 2²⁴ for `f32`).
    fn of_i32(x: i32) -> Self;
    /// True unless NaN or ±∞.
    fn is_finite_val(self) -> bool;
    /// `0` if finite, NaN if NaN or ±∞: `x·0`, no branch. Every finiteness
    /// check of sph-core sums the probes of the values it covers and
    /// compares the sum with zero once (a sum that overflows also reads as
    /// non-finite, which is right).
    #[inline]
    fn probe(self) -> Self {
        self * Self::ZERO
    }
    /// Absolute value (a sign-bit operation, no libm call).
    #[inline]
    fn abs_val(self) -> Self {
        if self < Self::ZERO {
            -self
        } else {
            self
        }
    }
    /// `x` clamped to `[-limit, limit]`; NaN maps to zero. `limit ≥ 0`.
    #[inline]
    fn clamp_sym(self, limit: Self) -> Self {
        if self > limit {
            limit
        } else if self < -limit {
            -limit
        } else if self.is_finite_val() || self.abs_val() <= limit {
            // Finite (or an infinite limit): already inside the band.
            self
        } else {
            // NaN: fails every comparison above.
            Self::ZERO
        }
    }
    /// Sign with `sign(0) = 0`.
    #[inline]
    fn signum0(self) -> Self {
        if self > Self::ZERO {
            Self::ONE
        } else if self < Self::ZERO {
            -Self::ONE
        } else {
            Self::ZERO
        }
    }
}

impl Real for f64 {
    const ZERO: Self = 0.0;
    const ONE: Self = 1.0;
    #[inline]
    fn of(x: f64) -> Self {
        x
    }
    #[inline]
    fn to_f64(self) -> f64 {
        self
    }
    #[inline]
    fn of_i32(x: i32) -> Self {
        x as f64
    }
    #[inline]
    fn is_finite_val(self) -> bool {
        self.is_finite()
    }
}

impl Real for f32 {
    const ZERO: Self = 0.0;
    const ONE: Self = 1.0;
    #[inline]
    fn of(x: f64) -> Self {
        x as f32
    }
    #[inline]
    fn to_f64(self) -> f64 {
        self as f64
    }
    #[inline]
    fn of_i32(x: i32) -> Self {
        x as f32
    }
    #[inline]
    fn is_finite_val(self) -> bool {
        self.is_finite()
    }
}
