//! Symmetric saturation `±limit_v`: the output limit of every scheme and
//! the last stage of a [`Drive`](crate::Drive).

use crate::actuation::actuator::{Actuation, Actuator, ActuatorInput};
use crate::error::{positive, rt, Result};
use crate::real::Real;

/// Symmetric saturation `±limit_v`.
#[derive(Debug, Clone, Copy)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Saturation<T> {
    pub(crate) limit_v: T,
}

impl<T: Real> Saturation<T> {
    /// `limit_v > 0` (the paper measured 8.7 V); host.
    pub fn new(limit_v: f64) -> Result<Self> {
        Ok(Saturation {
            limit_v: T::of(positive("limit_v", limit_v)?),
        })
    }

    /// `limit_v > 0`, in the run-time type.
    pub fn from_limit(limit_v: T) -> Result<Self> {
        Ok(Saturation {
            limit_v: rt::positive("limit_v", limit_v)?,
        })
    }

    /// The limit, V.
    pub fn limit_v(&self) -> T {
        self.limit_v
    }

    /// Clamps `v`; NaN becomes 0. Within the limit (the common case) one
    /// compare.
    #[inline]
    pub fn apply(&self, v: T) -> T {
        if v.abs_val() <= self.limit_v {
            v
        } else {
            v.clamp_sym(self.limit_v)
        }
    }
}

impl<T: Real> Actuator<T> for Saturation<T> {
    #[inline]
    fn actuate(&mut self, input: ActuatorInput<T>) -> Actuation<T> {
        let v = self.apply(input.command_v);
        Actuation {
            applied_v: v,
            linear_v: v,
            compensated_v: input.command_v,
        }
    }
    fn reset(&mut self) {}
}
