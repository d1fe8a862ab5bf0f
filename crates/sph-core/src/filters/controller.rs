//! The main controller `C(s) = Kp + Kd·s/(1 + Tf·s)`: P when `Kd = 0`, PD with
//! a first-order derivative filter otherwise (paper eq. 26, with the filter
//! any real PD needs). Gains from two desired closed-loop poles by eq. 28:
//! see [`pd_from_poles`](crate::pd_from_poles).
//!
//! Discretised by backward Euler on the derivative, which keeps `C(z=1) = Kp`
//! (the DC gain the zero-offset condition of SP-H uses) and is stable for
//! every `Tf ≥ 0`. Its input is the predicted tracking error, which stays
//! bounded however far the robot drives.

use crate::error::{finite, non_negative, positive, rt, Result};
use crate::real::Real;

/// Gains of C(s) (design values).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct PdGains {
    /// Proportional gain `Kp`, V/rad.
    pub kp: f64,
    /// Derivative gain `Kd`, V·s/rad.
    pub kd: f64,
    /// Derivative filter time constant `Tf`, s.
    pub tf_s: f64,
}

impl PdGains {
    /// A P controller.
    pub const fn p(kp: f64) -> Self {
        PdGains {
            kp,
            kd: 0.0,
            tf_s: 0.0,
        }
    }
}

/// Run-time coefficients of `C(z)`: `u = kp·x + D`,
/// `D[k] = a·D[k−1] + b·(x[k] − x[k−1])`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct PdCoeffs<T> {
    /// `Kp`, V/rad.
    pub kp: T,
    /// Derivative pole `Tf/(Tf + Ts)` (`|a| < 1`).
    pub a: T,
    /// Derivative gain `Kd/(Tf + Ts)`, V/rad (0: a P controller).
    pub b: T,
}

impl<T: Real> PdCoeffs<T> {
    /// Discretises `gains` at `ts_s` (host, `f64`). `kp` must be > 0 (an
    /// integrating plant needs it for a stable loop); `kd` may have either
    /// sign; `tf_s ≥ 0`.
    pub fn design(gains: PdGains, ts_s: f64) -> Result<Self> {
        let ts = positive("ts_s", ts_s)?;
        positive("kp", gains.kp)?;
        finite("kd", gains.kd)?;
        let tf = non_negative("tf_s", gains.tf_s)?;
        Ok(PdCoeffs {
            kp: T::of(gains.kp),
            a: T::of(tf / (tf + ts)),
            b: T::of(gains.kd / (tf + ts)),
        })
    }

    /// Checks a record built elsewhere: all finite, `kp > 0`, `|a| < 1`.
    pub(crate) fn check(&self) -> Result<()> {
        rt::positive("kp", self.kp)?;
        rt::stable_pole("pd_a", self.a)?;
        rt::finite("pd_b", self.b)?;
        Ok(())
    }
}

/// Discrete `C(z)` with its state.
#[derive(Debug, Clone, Copy)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Pd<T> {
    c: PdCoeffs<T>,
    /// Derivative path present (`b ≠ 0`).
    has_d: bool,
    d: T,
    prev: T,
    /// 0 right after a reset (no derivative kick on the first input), else 1.
    started: T,
}

impl<T: Real> Pd<T> {
    /// Discretises `gains` at `ts_s` (see [`PdCoeffs::design`]).
    pub fn new(gains: PdGains, ts_s: f64) -> Result<Self> {
        Self::from_coeffs(PdCoeffs::design(gains, ts_s)?)
    }

    /// From run-time coefficients (checked: finite, `kp > 0`, `|a| < 1`).
    pub fn from_coeffs(c: PdCoeffs<T>) -> Result<Self> {
        c.check()?;
        Ok(Self::of_checked(c, c.b != T::ZERO))
    }

    /// From coefficients already checked, at rest; `has_d` is `b ≠ 0`.
    pub(crate) const fn of_checked(c: PdCoeffs<T>, has_d: bool) -> Self {
        Pd {
            c,
            has_d,
            d: T::ZERO,
            prev: T::ZERO,
            started: T::ZERO,
        }
    }

    /// The run-time coefficients.
    pub fn coeffs(&self) -> PdCoeffs<T> {
        self.c
    }

    /// Output for input `x` (rad), V. The first call after a reset takes no
    /// derivative kick.
    #[inline]
    pub fn update(&mut self, x: T) -> T {
        if self.has_d {
            let dx = (x - self.prev) * self.started;
            self.prev = x;
            self.started = T::ONE;
            self.d = self.c.a * self.d + self.c.b * dx;
            self.c.kp * x + self.d
        } else {
            // C = Kp: the derivative state stays at rest.
            self.c.kp * x
        }
    }

    /// Clears the derivative state.
    pub fn reset(&mut self) {
        self.d = T::ZERO;
        self.prev = T::ZERO;
        self.started = T::ZERO;
    }

    /// True if the state is finite.
    pub fn is_finite(&self) -> bool {
        self.probe() == T::ZERO
    }

    /// `0` if every state is finite, NaN otherwise (no branch on the values).
    #[inline]
    pub fn probe(&self) -> T {
        (self.d + self.prev).probe()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn backward_euler_pd_against_its_recursion() {
        // Kp = 2, Kd = 0.5, Tf = 0.1, Ts = 0.025: D[k] = a·D[k−1] + b·Δx,
        // a = Tf/(Tf+Ts) = 0.8, b = Kd/(Tf+Ts) = 4; no kick at k = 0.
        let g = PdGains {
            kp: 2.0,
            kd: 0.5,
            tf_s: 0.1,
        };
        let mut pd = Pd::<f64>::new(g, 0.025).unwrap();
        let xs = [1.0, 1.5, 1.25, -0.5, 0.0];
        let (mut d, mut prev) = (0.0, 1.0);
        for (k, &x) in xs.iter().enumerate() {
            let u = pd.update(x);
            if k > 0 {
                d = 0.8 * d + 4.0 * (x - prev);
            }
            prev = x;
            assert!((u - (2.0 * x + d)).abs() < 1e-12, "k={k}: {u}");
        }
        pd.reset();
        assert_eq!(pd.update(3.0), 6.0);
        // P only: the derivative path is skipped.
        let mut p = Pd::<f32>::new(PdGains::p(0.5), 0.025).unwrap();
        assert_eq!((p.update(2.0), p.update(-4.0)), (1.0, -2.0));
        assert!(Pd::<f64>::from_coeffs(PdCoeffs {
            kp: 1.0,
            a: 1.0,
            b: 0.0
        })
        .is_err());
    }
}
