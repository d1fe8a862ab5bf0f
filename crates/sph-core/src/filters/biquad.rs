//! A second-order section `(n2 s² + n1 s + n0)/(d2 s² + d1 s + d0)`
//! discretised by Tustin, run in transposed direct form II. Used for the
//! prefilters and filters of the comparison schemes.

use crate::error::{finite, positive, rt, Error, Reason, Result};
use crate::real::Real;

/// Run-time coefficients of a biquad
/// `(b0 + b1 z⁻¹ + b2 z⁻²)/(1 + a1 z⁻¹ + a2 z⁻²)`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct BiquadCoeffs<T> {
    /// `b0, b1, b2`.
    pub b: [T; 3],
    /// `a1, a2` (`a0 = 1`).
    pub a: [T; 2],
}

impl<T: Real> BiquadCoeffs<T> {
    /// Checks: finite, and a stable denominator (Jury: `|a2| < 1`,
    /// `|a1| < 1 + a2`).
    pub(crate) fn check(&self) -> Result<()> {
        for (i, v) in self.b.iter().chain(self.a.iter()).enumerate() {
            rt::finite(["b0", "b1", "b2", "a1", "a2"][i.min(4)], *v)?;
        }
        let [a1, a2] = self.a;
        if !(a2.abs_val() < T::ONE && a1.abs_val() < T::ONE + a2) {
            return Err(Error::new("a1", Reason::Unstable, a1.to_f64()));
        }
        Ok(())
    }

    /// Tustin discretisation of `(n2 s² + n1 s + n0)/(d2 s² + d1 s + d0)` at
    /// `ts_s` (host). A first-order section is the case `n2 = d2 = 0`.
    pub fn tustin(num: [f64; 3], den: [f64; 3], ts_s: f64) -> Result<Self> {
        let ts = positive("ts_s", ts_s)?;
        let c = 2.0 / ts;
        let (n2, n1, n0) = (num[0], num[1], num[2]);
        let (d2, d1, d0) = (den[0], den[1], den[2]);
        // s = c(1 − z⁻¹)/(1 + z⁻¹): multiply through by (1 + z⁻¹)², or by
        // (1 + z⁻¹) for a first-order section (no spurious pole at z = −1).
        let (bn, an) = if n2 == 0.0 && d2 == 0.0 {
            (
                [n1 * c + n0, n0 - n1 * c, 0.0],
                [d1 * c + d0, d0 - d1 * c, 0.0],
            )
        } else {
            (
                [
                    n2 * c * c + n1 * c + n0,
                    2.0 * n0 - 2.0 * n2 * c * c,
                    n2 * c * c - n1 * c + n0,
                ],
                [
                    d2 * c * c + d1 * c + d0,
                    2.0 * d0 - 2.0 * d2 * c * c,
                    d2 * c * c - d1 * c + d0,
                ],
            )
        };
        if an[0] == 0.0 || !an[0].is_finite() {
            return Err(Error::new("den", Reason::OutOfRange, an[0]));
        }
        Self::of_f64(
            [bn[0] / an[0], bn[1] / an[0], bn[2] / an[0]],
            [an[1] / an[0], an[2] / an[0]],
        )
    }

    /// From discrete design coefficients (host; `a0` normalised to 1),
    /// checked in `f64`.
    pub fn of_f64(b: [f64; 3], a: [f64; 2]) -> Result<Self> {
        for (i, v) in b.iter().chain(a.iter()).enumerate() {
            finite(["b0", "b1", "b2", "a1", "a2"][i.min(4)], *v)?;
        }
        // Stability of 1 + a1 z⁻¹ + a2 z⁻² (Jury): |a2| < 1, |a1| < 1 + a2.
        if !(a[1].abs() < 1.0 && a[0].abs() < 1.0 + a[1]) {
            return Err(Error::new("a1", Reason::Unstable, a[0]));
        }
        Ok(BiquadCoeffs {
            b: [T::of(b[0]), T::of(b[1]), T::of(b[2])],
            a: [T::of(a[0]), T::of(a[1])],
        })
    }
}

/// Discrete biquad `(b0 + b1 z⁻¹ + b2 z⁻²)/(1 + a1 z⁻¹ + a2 z⁻²)` with state.
#[derive(Debug, Clone, Copy)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Biquad<T> {
    b: [T; 3],
    a: [T; 2],
    s: [T; 2],
}

impl<T: Real> Biquad<T> {
    /// From discrete coefficients (`a0` normalised to 1; host).
    pub fn from_coefficients(b: [f64; 3], a: [f64; 2]) -> Result<Self> {
        Self::from_coeffs(BiquadCoeffs::of_f64(b, a)?)
    }

    /// From run-time coefficients (checked: finite, stable).
    pub fn from_coeffs(c: BiquadCoeffs<T>) -> Result<Self> {
        c.check()?;
        Ok(Biquad {
            b: c.b,
            a: c.a,
            s: [T::ZERO; 2],
        })
    }

    /// The run-time coefficients.
    pub fn coeffs(&self) -> BiquadCoeffs<T> {
        BiquadCoeffs {
            b: self.b,
            a: self.a,
        }
    }

    /// Tustin discretisation of `(n2 s² + n1 s + n0)/(d2 s² + d1 s + d0)` at
    /// `ts_s` (see [`BiquadCoeffs::tustin`]).
    pub fn tustin(num: [f64; 3], den: [f64; 3], ts_s: f64) -> Result<Self> {
        Self::from_coeffs(BiquadCoeffs::tustin(num, den, ts_s)?)
    }

    /// One sample.
    #[inline]
    pub fn update(&mut self, x: T) -> T {
        let y = self.b[0] * x + self.s[0];
        self.s[0] = self.b[1] * x - self.a[0] * y + self.s[1];
        self.s[1] = self.b[2] * x - self.a[1] * y;
        y
    }

    /// Sets the state to the steady state of a constant input `x`.
    pub fn settle_at(&mut self, x: T) {
        // y = G(1)·x; s1 = b2 x − a2 y; s0 = y − b0 x.
        let g1 = self.dc_gain();
        let y = T::of(g1) * x;
        self.s[1] = self.b[2] * x - self.a[1] * y;
        self.s[0] = y - self.b[0] * x;
    }

    /// `G(z = 1)`.
    pub fn dc_gain(&self) -> f64 {
        let num = self.b[0].to_f64() + self.b[1].to_f64() + self.b[2].to_f64();
        let den = 1.0 + self.a[0].to_f64() + self.a[1].to_f64();
        num / den
    }

    /// Zero state.
    pub fn reset(&mut self) {
        self.s = [T::ZERO; 2];
    }

    /// True if the state is finite.
    pub fn is_finite(&self) -> bool {
        self.probe() == T::ZERO
    }

    /// `0` if every state is finite, NaN otherwise (one multiply, no branch).
    #[inline]
    pub fn probe(&self) -> T {
        (self.s[0] + self.s[1]).probe()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn tustin_first_order_lowpass_step() {
        // 1/(τs + 1) with τ = 0.1: Tustin step response at t = kTs against
        // the analytic bilinear recursion y[k] = p y[k−1] + g (x[k] + x[k−1]).
        let ts = 0.01;
        let tau = 0.1;
        let mut f = Biquad::<f64>::tustin([0.0, 0.0, 1.0], [0.0, tau, 1.0], ts).unwrap();
        let p = (2.0 * tau - ts) / (2.0 * tau + ts);
        let g = ts / (2.0 * tau + ts);
        let (mut y_ref, mut x_prev) = (0.0, 0.0);
        for _ in 0..200 {
            let y = f.update(1.0);
            y_ref = p * y_ref + g * (1.0 + x_prev);
            x_prev = 1.0;
            assert!((y - y_ref).abs() < 1e-14);
        }
        assert!((f.dc_gain() - 1.0).abs() < 1e-14);
        assert!(Biquad::<f64>::tustin([0.0, 0.0, 1.0], [0.0, -0.1, 1.0], ts).is_err());
    }
}
