//! The floating-point scalar the run-time code is generic over.
//!
//! Design arithmetic (discretisation, tuning) is done in `f64` on the host,
//! once, and the resulting coefficients are converted to the run-time type
//! `T` (the coefficient records, e.g. [`SpHCoeffs`](crate::SpHCoeffs)). A
//! controller built from such a record, and its per-sample `step`, only use
//! `+`, `-`, `*` and comparisons in `T`: no `f64`, no division, no libm
//! call, no soft-float on an FPU-equipped MCU when `T = f32`.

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
    /// +∞.
    const INFINITY: Self;
    /// Converts from `f64` (rounding to nearest for `f32`; host-side design code).
    fn of(x: f64) -> Self;
    /// Converts to `f64`, exactly. For `f32` by integer operations on the
    /// bits, so that it pulls in no soft-float helper on an MCU with a
    /// single-precision FPU (it only runs on error paths there).
    fn to_f64(self) -> f64;
    /// Converts from `i32` (one instruction on an FPU; exact below 2²⁴ for `f32`).
    fn of_i32(x: i32) -> Self;
    /// Converts to `i32` toward zero, saturating (NaN gives 0): Rust's `as`,
    /// one instruction on an FPU.
    fn trunc_i32(self) -> i32;
    /// True unless NaN or ±∞. From the bits of the probe `x − x` (`+0`
    /// exactly when `x` is finite): one subtraction, one move to an integer
    /// register and one compare with zero.
    fn is_finite_val(self) -> bool;
    /// True if NaN.
    fn is_nan_val(self) -> bool;
    /// `0` if finite, NaN if NaN or ±∞: `x − x`, no branch and no constant.
    /// Every finiteness check of sph-core sums the values it covers, probes
    /// the sum and compares the probe with zero once (a sum that overflows
    /// also reads as non-finite, which is right).
    #[inline]
    #[allow(clippy::eq_op)] // `x − x` is the point: 0, or NaN for NaN and ±∞
    fn probe(self) -> Self {
        self - self
    }
    /// Absolute value: the sign bit cleared (one instruction, no libm call).
    fn abs_val(self) -> Self;
    /// The magnitude of `self` with the sign of `sign` (bit operations).
    fn copysign_val(self, sign: Self) -> Self;
    /// `x` clamped to `[-limit, limit]`; NaN maps to zero. `limit ≥ 0`.
    #[inline]
    fn clamp_sym(self, limit: Self) -> Self {
        if self > limit {
            limit
        } else if self >= -limit {
            self
        } else if self < -limit {
            -limit
        } else {
            // NaN fails every comparison above.
            Self::ZERO
        }
    }
    /// True if the sign bit is clear and the value is not zero: a positive
    /// value (or a NaN with the sign bit clear). One integer compare of the
    /// bits, where a floating-point compare needs a compare and a transfer
    /// of its flags.
    fn is_positive_bits(self) -> bool;
    /// True if the sign bit is set and the value is not −0: a negative
    /// value (or a NaN with the sign bit set). One integer compare of the
    /// bits.
    fn is_negative_bits(self) -> bool;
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
    const INFINITY: Self = f64::INFINITY;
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
    fn trunc_i32(self) -> i32 {
        self as i32
    }
    #[inline]
    fn is_finite_val(self) -> bool {
        self.probe().to_bits() == 0
    }
    #[inline]
    fn is_nan_val(self) -> bool {
        self.is_nan()
    }
    #[inline]
    fn abs_val(self) -> Self {
        f64::from_bits(self.to_bits() & !(1 << 63))
    }
    #[inline]
    fn copysign_val(self, sign: Self) -> Self {
        f64::from_bits((self.to_bits() & !(1 << 63)) | (sign.to_bits() & (1 << 63)))
    }
    #[inline]
    fn is_positive_bits(self) -> bool {
        (self.to_bits() as i64) > 0
    }
    #[inline]
    fn is_negative_bits(self) -> bool {
        self.to_bits() > 0x8000_0000_0000_0000
    }
}

impl Real for f32 {
    const ZERO: Self = 0.0;
    const ONE: Self = 1.0;
    const INFINITY: Self = f32::INFINITY;
    #[inline]
    fn of(x: f64) -> Self {
        x as f32
    }
    fn to_f64(self) -> f64 {
        f32_to_f64(self)
    }
    #[inline]
    fn of_i32(x: i32) -> Self {
        x as f32
    }
    #[inline]
    fn trunc_i32(self) -> i32 {
        self as i32
    }
    #[inline]
    fn is_finite_val(self) -> bool {
        self.probe().to_bits() == 0
    }
    #[inline]
    fn is_nan_val(self) -> bool {
        self.is_nan()
    }
    #[inline]
    fn abs_val(self) -> Self {
        f32::from_bits(self.to_bits() & !(1 << 31))
    }
    #[inline]
    fn copysign_val(self, sign: Self) -> Self {
        f32::from_bits((self.to_bits() & !(1 << 31)) | (sign.to_bits() & (1 << 31)))
    }
    #[inline]
    fn is_positive_bits(self) -> bool {
        (self.to_bits() as i32) > 0
    }
    #[inline]
    fn is_negative_bits(self) -> bool {
        self.to_bits() > 0x8000_0000
    }
}

/// `x as f64`, exactly, from the bits with 32-bit integer operations only.
pub(crate) const fn f32_to_f64(x: f32) -> f64 {
    let b = x.to_bits();
    let sign = b & 0x8000_0000;
    let exp = (b >> 23) & 0xff;
    let man = b & 0x007f_ffff;
    // (high word without the sign, low word) of the f64.
    let (hi, lo) = if exp == 0xff {
        // ±∞ or NaN (payload kept, quiet bit included).
        (0x7ff0_0000 | (man >> 3), man << 29)
    } else if exp == 0 {
        if man == 0 {
            (0, 0)
        } else {
            // Subnormal: man·2⁻¹⁴⁹ with the leading 1 at bit p (0..=22)
            // is 2^(p−149)·(1 + fraction), a normal f64.
            let p = 31 - man.leading_zeros();
            let frac = (man << (23 - p)) & 0x007f_ffff;
            (((p + 874) << 20) | (frac >> 3), frac << 29)
        }
    } else {
        (((exp + 896) << 20) | (man >> 3), man << 29)
    };
    f64::from_bits((((sign | hi) as u64) << 32) | lo as u64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn f32_to_f64_is_the_exact_conversion() {
        let check = |x: f32| {
            let (mine, want) = (x.to_f64(), x as f64);
            if x.is_nan() {
                assert!(mine.is_nan(), "{:08x}", x.to_bits());
            } else {
                assert_eq!(mine.to_bits(), want.to_bits(), "{:08x}", x.to_bits());
            }
        };
        for x in [
            0.0f32,
            -0.0,
            1.0,
            -1.5,
            f32::MIN_POSITIVE,
            f32::MAX,
            f32::MIN,
            f32::EPSILON,
            f32::INFINITY,
            f32::NEG_INFINITY,
            f32::from_bits(1),
            f32::from_bits(0x8000_0001),
            f32::from_bits(0x007f_ffff),
            f32::from_bits(0x0040_0000),
            0.1,
            8.7,
            core::f32::consts::PI,
        ] {
            check(x);
        }
        // A sweep over the bit patterns (every exponent, many mantissas,
        // subnormals, both signs, NaNs).
        let mut b: u32 = 0;
        while b < u32::MAX - 40_000 {
            check(f32::from_bits(b));
            b += 39_119;
        }
    }

    #[test]
    fn sign_bit_operations() {
        assert_eq!((-2.5f32).abs_val(), 2.5);
        assert_eq!((-0.0f32).abs_val().to_bits(), 0);
        assert_eq!(2.0f32.copysign_val(-0.0), -2.0);
        assert_eq!((-3.0f64).copysign_val(1.0), 3.0);
        assert_eq!((-3.0f64).abs_val(), 3.0);
        assert!(f32::NAN.abs_val().is_nan());
    }

    #[test]
    fn bit_level_tests_agree_with_the_float_classification() {
        let check = |x: f32| {
            assert_eq!(x.is_finite_val(), x.is_finite(), "{:08x}", x.to_bits());
            let pos = x > 0.0 || (x.is_nan() && x.is_sign_positive());
            let neg = x < 0.0 || (x.is_nan() && x.is_sign_negative());
            assert_eq!(x.is_positive_bits(), pos, "{:08x}", x.to_bits());
            assert_eq!(x.is_negative_bits(), neg, "{:08x}", x.to_bits());
            let y = f64::from(x);
            assert_eq!(y.is_finite_val(), y.is_finite(), "{y:e}");
            assert_eq!(y.is_positive_bits(), pos, "{y:e}");
            assert_eq!(y.is_negative_bits(), neg, "{y:e}");
        };
        for x in [0.0f32, -0.0, 1.0, -1.0, f32::MAX, f32::MIN, f32::INFINITY] {
            check(x);
            check(-x);
        }
        check(f32::NAN);
        check(-f32::NAN);
        check(f32::from_bits(1));
        check(f32::from_bits(0x8000_0001));
        let mut b: u32 = 0;
        while b < u32::MAX - 40_000 {
            check(f32::from_bits(b));
            b += 39_119;
        }
    }

    #[test]
    fn clamp_maps_nan_to_zero() {
        assert_eq!(f32::NAN.clamp_sym(8.7), 0.0);
        assert_eq!(9.0f32.clamp_sym(8.7), 8.7);
        assert_eq!((-9.0f32).clamp_sym(8.7), -8.7);
        assert_eq!(f32::INFINITY.clamp_sym(f32::INFINITY), f32::INFINITY);
        assert_eq!(1.0f64.clamp_sym(8.7), 1.0);
    }
}
