//! The input stage of every scheme: [`Tracker`] forms a [`Sample`] from
//! absolute angles or encoder counts, remembering the previous sample, and
//! refuses samples that are non-finite or that jump further than the motor
//! can move ([`FaultKind`], [`FaultStatus`]).

use crate::plant::Plant;
use crate::real::Real;
use crate::registry::registry;

/// One sample's inputs. Positions are motor-shaft angles, rad.
///
/// The schemes only use the bounded quantities `error_rad` and the two
/// increments, so a firmware working in encoder counts can feed exact values
/// however far the robot has driven; `reference_rad`/`measured_rad` are kept
/// for diagnostics only.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Sample<T> {
    /// Reference θ*, rad (diagnostic).
    pub reference_rad: T,
    /// Measured θ, rad (diagnostic).
    pub measured_rad: T,
    /// Tracking error `θ* − θ`, rad.
    pub error_rad: T,
    /// `θ*[k] − θ*[k−1]`, rad.
    pub reference_increment_rad: T,
    /// `θ[k] − θ[k−1]`, rad.
    pub measured_increment_rad: T,
}

registry! {
    /// Why a sample was refused.
    pub enum FaultKind as "fault" {
        /// The reference was NaN or ±∞.
        NonFiniteReference => "non-finite-reference",
        /// The measurement was NaN or ±∞.
        NonFiniteMeasurement => "non-finite-measurement",
        /// The measurement moved more in one sample than the motor physically can.
        EncoderJump => "encoder-jump",
        /// An internal state or the output became non-finite (the scheme was re-initialised).
        NonFiniteState => "non-finite-state",
    }
}

/// The fault state of a scheme's input stage.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct FaultStatus {
    /// True while the last sample was refused (the output is the safe 0 V).
    pub active: bool,
    /// Refused samples since construction (saturating).
    pub count: u32,
    /// The latest fault.
    pub last: Option<FaultKind>,
}

/// The input stage of every scheme: forms [`Sample`]s from absolute angles
/// or encoder counts, remembering the previous sample, and refuses samples
/// that are non-finite or that jump further than `max_increment_rad`.
///
/// A refused sample puts the scheme in a fault state:
/// [`Scheme::step_with`](crate::Scheme::step_with) outputs 0 V and leaves
/// every state untouched. The first valid sample after a fault is taken with
/// zero increments (a re-synchronisation), so the output resumes without a
/// bump.
#[derive(Debug, Clone, Copy)]
pub struct Tracker<T> {
    prev: Option<(T, T)>,
    prev_counts: Option<(i32, T, i32)>,
    resync: bool,
    max_increment_rad: T,
    status: FaultStatus,
}

impl<T: Real> Default for Tracker<T> {
    fn default() -> Self {
        Self::new()
    }
}

impl<T: Real> Tracker<T> {
    /// No previous sample (the first gives zero increments), no jump limit.
    pub fn new() -> Self {
        Tracker {
            prev: None,
            prev_counts: None,
            resync: false,
            max_increment_rad: T::of(f64::MAX),
            status: FaultStatus::default(),
        }
    }

    /// A tracker whose jump limit is three times the largest increment the
    /// plant can make in one sample at full voltage, `(A/B)·V·Ts` (no limit
    /// when `B = 0`: the plant has no top speed).
    pub fn with_plant_limit(plant: &Plant, limit_v: f64, ts_s: f64) -> Self {
        let mut t = Self::new();
        if plant.b > 0.0 {
            t.set_max_increment_rad(3.0 * plant.a / plant.b * limit_v.abs() * ts_s);
        }
        t
    }

    /// Sets the largest measured increment per sample accepted, rad (> 0;
    /// a non-finite or non-positive value removes the limit).
    pub fn set_max_increment_rad(&mut self, max_increment_rad: f64) {
        self.max_increment_rad = if max_increment_rad.is_finite() && max_increment_rad > 0.0 {
            T::of(max_increment_rad)
        } else {
            T::of(f64::MAX)
        };
    }

    /// The jump limit, rad.
    pub fn max_increment_rad(&self) -> T {
        self.max_increment_rad
    }

    /// The fault state.
    pub fn fault_status(&self) -> FaultStatus {
        self.status
    }

    /// Starts from a known previous pair (rad), for bumpless re-initialisation.
    pub fn start_at(&mut self, reference_rad: T, measured_rad: T) {
        self.prev = Some((reference_rad, measured_rad));
        self.prev_counts = None;
        self.resync = false;
    }

    /// Forgets the previous sample (the next one is taken with zero
    /// increments); the fault counter is kept.
    pub fn reset(&mut self) {
        self.prev = None;
        self.prev_counts = None;
        self.resync = false;
        self.status.active = false;
    }

    /// Records a fault; the next valid sample re-synchronises.
    pub fn fault(&mut self, kind: FaultKind) -> FaultKind {
        self.status.active = true;
        self.status.count = self.status.count.saturating_add(1);
        self.status.last = Some(kind);
        self.resync = true;
        kind
    }

    #[inline]
    fn accept(&mut self, s: Sample<T>) -> core::result::Result<Sample<T>, FaultKind> {
        if s.measured_increment_rad.abs_val() > self.max_increment_rad {
            return Err(self.fault(FaultKind::EncoderJump));
        }
        self.resync = false;
        self.status.active = false;
        Ok(s)
    }

    /// The sample for absolute `reference_rad`, `measured_rad`, or the fault
    /// that refuses it.
    #[inline]
    pub fn sample(
        &mut self,
        reference_rad: T,
        measured_rad: T,
    ) -> core::result::Result<Sample<T>, FaultKind> {
        if !reference_rad.is_finite_val() {
            return Err(self.fault(FaultKind::NonFiniteReference));
        }
        if !measured_rad.is_finite_val() {
            return Err(self.fault(FaultKind::NonFiniteMeasurement));
        }
        let (dr, dy) = match self.prev {
            Some((r0, y0)) if !self.resync => (reference_rad - r0, measured_rad - y0),
            _ => (T::ZERO, T::ZERO),
        };
        self.prev = Some((reference_rad, measured_rad));
        self.accept(Sample {
            reference_rad,
            measured_rad,
            error_rad: reference_rad - measured_rad,
            reference_increment_rad: dr,
            measured_increment_rad: dy,
        })
    }

    /// The sample for a reference of `reference_counts + reference_frac`
    /// pulses and a measurement of `measured_counts` pulses, `rad_per_count`
    /// rad each. Errors and increments are formed in integers first, so they
    /// stay exact however far the robot has driven (the absolute angles in the
    /// sample are diagnostics only). `reference_frac` must be finite.
    #[inline]
    pub fn sample_counts(
        &mut self,
        reference_counts: i64,
        reference_frac: T,
        measured_counts: i64,
        rad_per_count: T,
    ) -> core::result::Result<Sample<T>, FaultKind> {
        if !reference_frac.is_finite_val() {
            return Err(self.fault(FaultKind::NonFiniteReference));
        }
        // Differences modulo 2³² (two's-complement wrap of the low 32 bits):
        // exact whenever the true difference is within ±2³¹ pulses (1700 km
        // on the paper's robot), and cheap on a 32-bit MCU.
        let diff = |a: i64, b: i64| T::of_i32((a as i32).wrapping_sub(b as i32));
        let (dr, dy) = match self.prev_counts {
            Some((rc0, rf0, yc0)) if !self.resync => (
                (diff(reference_counts, rc0 as i64) + (reference_frac - rf0)) * rad_per_count,
                diff(measured_counts, yc0 as i64) * rad_per_count,
            ),
            _ => (T::ZERO, T::ZERO),
        };
        self.prev_counts = Some((
            reference_counts as i32,
            reference_frac,
            measured_counts as i32,
        ));
        // Diagnostics: absolute angles modulo 2³¹ pulses.
        let reference_rad = (T::of_i32(reference_counts as i32) + reference_frac) * rad_per_count;
        let measured_rad = T::of_i32(measured_counts as i32) * rad_per_count;
        self.accept(Sample {
            reference_rad,
            measured_rad,
            error_rad: (diff(reference_counts, measured_counts) + reference_frac) * rad_per_count,
            reference_increment_rad: dr,
            measured_increment_rad: dy,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fault_names_round_trip() {
        for k in FaultKind::ALL {
            assert_eq!(k.as_str().parse::<FaultKind>(), Ok(k));
        }
        assert_eq!(FaultKind::EncoderJump.as_str(), "encoder-jump");
        let e = "jump".parse::<FaultKind>().unwrap_err();
        assert_eq!((e.param, e.reason), ("fault", crate::Reason::UnknownName));
    }
}
