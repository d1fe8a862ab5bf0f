//! The main controller `C(s) = Kp + Kd·s/(1 + Tf·s)`: P when `Kd = 0`, PD with
//! a first-order derivative filter otherwise (paper eq. 26, with the filter
//! any real PD needs). Gains from two desired closed-loop poles by eq. 28:
//! see [`crate::tuning::pd_from_poles`].
//!
//! Discretised by backward Euler on the derivative, which keeps `C(z=1) = Kp`
//! (the DC gain the zero-offset condition of SP-H uses) and is stable for
//! every `Tf ≥ 0`. Its input is the predicted tracking error, which stays
//! bounded however far the robot drives.

use crate::error::{finite, non_negative, positive, Result};
use crate::real::Real;

/// Gains of C(s) (design values).
#[derive(Debug, Clone, Copy, PartialEq)]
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

/// Discrete `C(z)` with its state.
#[derive(Debug, Clone, Copy)]
pub struct Pd<T> {
    gains: PdGains,
    kp: T,
    /// `D[k] = a·D[k−1] + b·Δx[k]`.
    a: T,
    b: T,
    d: T,
    prev: Option<T>,
}

impl<T: Real> Pd<T> {
    /// Discretises `gains` at `ts_s`. `kp` must be > 0 (an integrating plant
    /// needs it for a stable loop); `kd` may have either sign; `tf_s ≥ 0`.
    pub fn new(gains: PdGains, ts_s: f64) -> Result<Self> {
        let ts = positive("ts_s", ts_s)?;
        positive("kp", gains.kp)?;
        finite("kd", gains.kd)?;
        let tf = non_negative("tf_s", gains.tf_s)?;
        Ok(Pd {
            gains,
            kp: T::of(gains.kp),
            a: T::of(tf / (tf + ts)),
            b: T::of(gains.kd / (tf + ts)),
            d: T::ZERO,
            prev: None,
        })
    }

    /// The design gains.
    pub fn gains(&self) -> PdGains {
        self.gains
    }

    /// Output for input `x` (rad), V. The first call after a reset takes no
    /// derivative kick.
    #[inline]
    pub fn update(&mut self, x: T) -> T {
        let dx = match self.prev {
            Some(p) => x - p,
            None => T::ZERO,
        };
        self.prev = Some(x);
        self.d = self.a * self.d + self.b * dx;
        self.kp * x + self.d
    }

    /// Clears the derivative state.
    pub fn reset(&mut self) {
        self.d = T::ZERO;
        self.prev = None;
    }

    /// True if the state is finite.
    pub fn is_finite(&self) -> bool {
        self.probe() == T::ZERO
    }

    /// `0` if every state is finite, NaN otherwise (no branch on the values).
    #[inline]
    pub fn probe(&self) -> T {
        (self.d + self.prev.unwrap_or(T::ZERO)).probe()
    }
}
