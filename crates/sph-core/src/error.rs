//! The one error type of sph-core: every constructor returns it, naming the
//! parameter at fault and why.

use core::fmt;

/// Why a parameter was refused.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Reason {
    /// NaN or ±∞.
    NotFinite,
    /// Must be strictly positive.
    NotPositive,
    /// Must be zero or positive.
    Negative,
    /// Larger than the delay line's capacity (in samples) allows.
    ExceedsCapacity,
    /// The closed loop it implies is unstable (a pole with non-negative real part).
    Unstable,
    /// Outside its physically meaningful range.
    OutOfRange,
    /// Not one of the names of its registry (a scheme, an in-band rule, ...;
    /// the value is NaN: the text is not kept).
    UnknownName,
}

impl Reason {
    /// A short human-readable phrase.
    pub const fn as_str(self) -> &'static str {
        match self {
            Reason::NotFinite => "must be finite",
            Reason::NotPositive => "must be > 0",
            Reason::Negative => "must be >= 0",
            Reason::ExceedsCapacity => "exceeds the delay line's capacity",
            Reason::Unstable => "gives an unstable closed loop",
            Reason::OutOfRange => "is out of range",
            Reason::UnknownName => "is not a known name",
        }
    }
}

/// The two sizes behind a [`Reason::ExceedsCapacity`] refusal: what the
/// model's delay needs and what the delay line holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Capacity {
    /// Past inputs the delayed model reads, samples: `⌈L0/Ts⌉` (the
    /// smallest delay line that holds the delay).
    pub needed_samples: usize,
    /// Past inputs the delay line holds (its capacity `N`), samples.
    pub held_samples: usize,
}

/// A refused parameter: `param` is its public name (with its unit suffix).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Error {
    /// The parameter's name, e.g. `"delay_s"`.
    pub param: &'static str,
    /// Why it was refused.
    pub reason: Reason,
    /// The offending value (as `f64`).
    pub value: f64,
    /// For [`Reason::ExceedsCapacity`] from a delay line: the samples the
    /// delay needs and the samples the line holds (`None` otherwise).
    pub capacity: Option<Capacity>,
}

impl Error {
    /// Builds an error.
    pub const fn new(param: &'static str, reason: Reason, value: f64) -> Self {
        Error {
            param,
            reason,
            value,
            capacity: None,
        }
    }

    /// A delay that needs a line of `needed_samples` refused by a line of
    /// `held_samples` ([`Reason::ExceedsCapacity`]).
    pub const fn exceeds_capacity(
        param: &'static str,
        value: f64,
        needed_samples: usize,
        held_samples: usize,
    ) -> Self {
        Error {
            param,
            reason: Reason::ExceedsCapacity,
            value,
            capacity: Some(Capacity {
                needed_samples,
                held_samples,
            }),
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.capacity {
            Some(c) => write!(
                f,
                "{} = {} needs a delay line of {} samples, but the line holds {} samples: \
                 use a line of at least {} samples (Rust: the N of SpH<T, N>; C: build \
                 sph-capi with its delay-line-32 or delay-line-64 feature), a longer \
                 sample time or a shorter model delay",
                self.param, self.value, c.needed_samples, c.held_samples, c.needed_samples
            ),
            None => write!(
                f,
                "{} = {} {}",
                self.param,
                self.value,
                self.reason.as_str()
            ),
        }
    }
}

impl core::error::Error for Error {}

/// Result alias of sph-core.
pub type Result<T> = core::result::Result<T, Error>;

/// `Ok(x)` if finite and `> 0`.
pub(crate) fn positive(param: &'static str, x: f64) -> Result<f64> {
    finite(param, x)?;
    if x > 0.0 {
        Ok(x)
    } else {
        Err(Error::new(param, Reason::NotPositive, x))
    }
}

/// `Ok(x)` if finite and `>= 0`.
pub(crate) fn non_negative(param: &'static str, x: f64) -> Result<f64> {
    finite(param, x)?;
    if x >= 0.0 {
        Ok(x)
    } else {
        Err(Error::new(param, Reason::Negative, x))
    }
}

/// `Ok(x)` if finite.
pub(crate) fn finite(param: &'static str, x: f64) -> Result<f64> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(Error::new(param, Reason::NotFinite, x))
    }
}

/// The run-time checks of the coefficient records, in the run-time type
/// (no `f64` arithmetic: the value is converted only for the error).
pub(crate) mod rt {
    use super::{Error, Reason, Result};
    use crate::real::Real;

    /// `Ok(x)` if finite.
    #[inline]
    pub(crate) fn finite<T: Real>(param: &'static str, x: T) -> Result<T> {
        if x.is_finite_val() {
            Ok(x)
        } else {
            Err(Error::new(param, Reason::NotFinite, x.to_f64()))
        }
    }

    /// `Ok(x)` if finite and `> 0`.
    #[inline]
    pub(crate) fn positive<T: Real>(param: &'static str, x: T) -> Result<T> {
        if finite(param, x)? > T::ZERO {
            Ok(x)
        } else {
            Err(Error::new(param, Reason::NotPositive, x.to_f64()))
        }
    }

    /// `Ok(x)` if finite and `>= 0`.
    #[inline]
    pub(crate) fn non_negative<T: Real>(param: &'static str, x: T) -> Result<T> {
        if finite(param, x)? >= T::ZERO {
            Ok(x)
        } else {
            Err(Error::new(param, Reason::Negative, x.to_f64()))
        }
    }

    /// `Ok(a)` if `|a| < 1`: the pole of a first-order recursion
    /// `y[k] = a·y[k−1] + …` that stays bounded.
    #[inline]
    pub(crate) fn stable_pole<T: Real>(param: &'static str, a: T) -> Result<T> {
        if finite(param, a)?.abs_val() < T::ONE {
            Ok(a)
        } else {
            Err(Error::new(param, Reason::Unstable, a.to_f64()))
        }
    }
}
