//! Sine and cosine of the small angles the plant meets at every step (the
//! yaw's change over a Lawson stage, a chassis that has barely turned):
//! their Taylor polynomials, about a tenth of `sin_cos`'s cost.
//!
//! For `|x| ≤ 2⁻⁹` the polynomials below truncate at below 1e-26 of the
//! result, and each is evaluated as one rounding of `x + x·(x²·P)` (or
//! `1 + x²·Q`), whose correction term is below 1e-6 of the result: so the
//! result is the correctly rounded value except within ~1e-23 of a
//! rounding midpoint. glibc's `sin_cos`, which evaluates the same Taylor
//! form there, is the same number in all but about one case in 10⁷ (one
//! unit in the last place apart; `tests` bound it over a million draws).
//! Larger angles go to `sin_cos`.

/// The largest |angle| taken by the polynomials, rad.
const SMALL_RAD: f64 = 1.0 / 512.0;

/// `(sin x, cos x)`.
#[inline]
pub(super) fn sin_cos(x: f64) -> (f64, f64) {
    if x.abs() > SMALL_RAD {
        return x.sin_cos();
    }
    if x == 0.0 {
        // ±0: the sine keeps the sign.
        return (x, 1.0);
    }
    let x2 = x * x;
    let s = x + x * (x2 * (-1.0 / 6.0 + x2 * (1.0 / 120.0 - x2 * (1.0 / 5040.0))));
    let c = 1.0 + x2 * (-0.5 + x2 * (1.0 / 24.0 - x2 * (1.0 / 720.0)));
    (s, c)
}

#[cfg(test)]
mod tests {
    use super::{sin_cos, SMALL_RAD};

    #[test]
    fn small_angles_agree_with_the_library_to_the_last_bit_but_rarely() {
        // A million angles, uniform in |x| ≤ 2⁻⁹ and spread over 12 decades
        // down to 1e-15, both signs; and the exact zeros.
        let bits = |(s, c): (f64, f64)| (s.to_bits(), c.to_bits());
        assert_eq!(bits(sin_cos(0.0)), bits(0.0f64.sin_cos()));
        assert_eq!(bits(sin_cos(-0.0)), bits((-0.0f64).sin_cos()));
        let mut z = 0x9E37_79B9_7F4A_7C15u64;
        let mut differ = 0;
        for k in 0..1_000_000u32 {
            z = z
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            let u = (z >> 11) as f64 / (1u64 << 53) as f64;
            let x = (2.0 * u - 1.0) * SMALL_RAD * 10f64.powi(-((k % 13) as i32));
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            // At most one unit in the last place apart, and that rarely.
            let ulp = |a: f64, b: f64| (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs();
            assert!(
                ulp(s, s0) <= 1 && ulp(c, c0) <= 1,
                "{x:e}: {s:e} {s0:e}, {c:e} {c0:e}"
            );
            differ += usize::from(s != s0 || c != c0);
        }
        assert!(differ <= 5, "{differ} of 1e6 differ in the last bit");
        // Beyond the polynomials' range: the library's own.
        assert_eq!(sin_cos(0.01), 0.01f64.sin_cos());
        assert_eq!(sin_cos(-2.5), (-2.5f64).sin_cos());
    }
}
