//! The input stage of every scheme: [`Tracker`] forms a [`Sample`] from
//! absolute angles or encoder counts, remembering the previous sample, and
//! refuses samples that are non-finite or that jump further than the motor
//! can move ([`FaultKind`], [`FaultStatus`]).

use crate::plant::Plant;
use crate::real::Real;
use crate::registry;

/// One sample's inputs. Positions are motor-shaft angles, rad.
///
/// The schemes only use the bounded quantities `error_rad` and the two
/// increments, so a firmware working in encoder counts can feed exact values
/// however far the robot has driven; `reference_rad`/`measured_rad` are kept
/// for diagnostics only.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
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
    /// Samples since the measurement last changed (the encoder's last
    /// edge), 0 when it changed at this sample or the input stage
    /// re-synchronised (start, reset, a refused sample); saturating at
    /// 65,535.
    pub samples_without_edge: u16,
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
        /// The motor got no encoder edge through a stated strain (at
        /// saturation, or at the top of the pulse ladder): the drive limits
        /// the voltage until the next edge ([`Drive::fault_status`](crate::Drive::fault_status)).
        Stall => "stall",
    }
}

/// The fault state of a scheme's input stage.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct FaultStatus {
    /// True while a fault is in effect: the last sample was refused (the
    /// output is the safe 0 V), or the drive holds a stalled motor
    /// ([`FaultKind::Stall`]: the output is limited).
    pub active: bool,
    /// Refused samples since construction (saturating).
    pub count: u32,
    /// The latest fault.
    pub last: Option<FaultKind>,
}

/// The previous sample the next increments are taken from.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
enum Prev<T> {
    /// None (start, reset or a refused sample): the next sample is taken
    /// with zero increments, a re-synchronisation.
    None,
    /// Absolute reference and measurement, rad.
    Rad(T, T),
    /// Reference pulses (low 32 bits) and fraction, measured pulses (low 32 bits).
    Counts(i32, T, i32),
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
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Tracker<T> {
    max_increment_rad: T,
    prev: Prev<T>,
    status: FaultStatus,
    /// What the next sample reports as its samples without an edge if its
    /// measurement has not changed: one more than this sample's, saturating
    /// (0 after a re-synchronisation of the count-based path, which then
    /// reports 0 whatever the measurement).
    next_quiet: u16,
}

impl<T: Real> Default for Tracker<T> {
    fn default() -> Self {
        Self::new()
    }
}

impl<T: Real> Tracker<T> {
    /// No previous sample (the first gives zero increments), no jump limit
    /// (the largest finite `f64` for `T = f64`, +∞ for `f32`). Host.
    pub fn new() -> Self {
        Self::with_max_increment(T::of(f64::MAX))
    }

    /// No previous sample, jump limit `max_increment_rad` (rad per sample;
    /// +∞ or NaN: no limit). No `f64`: for a controller built on the target.
    pub fn with_max_increment(max_increment_rad: T) -> Self {
        Self::of_checked(if max_increment_rad > T::ZERO {
            max_increment_rad
        } else {
            T::INFINITY
        })
    }

    /// No previous sample, jump limit `max_increment_rad` (> 0, checked).
    pub(crate) const fn of_checked(max_increment_rad: T) -> Self {
        Tracker {
            max_increment_rad,
            prev: Prev::None,
            status: FaultStatus {
                active: false,
                count: 0,
                last: None,
            },
            next_quiet: 1,
        }
    }

    /// A tracker whose jump limit is three times the largest increment the
    /// plant can make in one sample at full voltage, `(A/B)·V·Ts` (no limit
    /// when `B = 0`: the plant has no top speed). Host (`f64`).
    pub fn with_plant_limit(plant: &Plant, limit_v: f64, ts_s: f64) -> Self {
        let mut t = Self::new();
        t.set_max_increment_rad(Self::plant_limit_rad(plant, limit_v, ts_s));
        t
    }

    /// `3·(A/B)·|V|·Ts`, rad (+∞ when `B = 0`). Host (`f64`).
    pub fn plant_limit_rad(plant: &Plant, limit_v: f64, ts_s: f64) -> f64 {
        if plant.b > 0.0 {
            3.0 * plant.a / plant.b * limit_v.abs() * ts_s
        } else {
            f64::INFINITY
        }
    }

    /// Sets the largest measured increment per sample accepted, rad (> 0;
    /// a non-finite or non-positive value removes the limit). Host (`f64`).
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
        self.prev = Prev::Rad(reference_rad, measured_rad);
        self.next_quiet = 1;
    }

    /// Forgets the previous sample (the next one is taken with zero
    /// increments) and the time since the last edge; the fault counter is
    /// kept.
    pub fn reset(&mut self) {
        self.prev = Prev::None;
        self.status.active = false;
        self.next_quiet = 1;
    }

    /// Counts one sample without an edge (`moved` false) or restarts the
    /// count (true); returns [`Sample::samples_without_edge`]. For a caller
    /// that forms its [`Sample`]s itself (the samples this tracker forms
    /// count their own).
    #[inline]
    pub fn count_edge(&mut self, moved: bool) -> u16 {
        let quiet = if moved { 0 } else { self.next_quiet };
        self.next_quiet = quiet.saturating_add(1);
        quiet
    }

    /// Records a fault; the next valid sample re-synchronises. Out of line:
    /// the steps keep no register for it.
    #[cold]
    #[inline(never)]
    pub fn fault(&mut self, kind: FaultKind) -> FaultKind {
        self.status.active = true;
        self.status.count = self.status.count.saturating_add(1);
        self.status.last = Some(kind);
        self.prev = Prev::None;
        kind
    }

    #[inline]
    fn accept(&mut self, s: Sample<T>) -> core::result::Result<Sample<T>, FaultKind> {
        if s.measured_increment_rad.abs_val() > self.max_increment_rad {
            return Err(self.fault(FaultKind::EncoderJump));
        }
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
        let (dr, dy, fresh) = match self.prev {
            Prev::Rad(r0, y0) => (reference_rad - r0, measured_rad - y0, false),
            _ => (T::ZERO, T::ZERO, true),
        };
        self.prev = Prev::Rad(reference_rad, measured_rad);
        // A re-synchronisation restarts the count too (it may have moved).
        let samples_without_edge = self.count_edge(fresh || dy != T::ZERO);
        self.accept(Sample {
            reference_rad,
            measured_rad,
            error_rad: reference_rad - measured_rad,
            reference_increment_rad: dr,
            measured_increment_rad: dy,
            samples_without_edge,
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
        let (rc, yc) = (reference_counts as i32, measured_counts as i32);
        let diff = |a: i32, b: i32| T::of_i32(a.wrapping_sub(b));
        // Without a previous sample (a re-synchronisation: start, reset, a
        // refused sample), the current one stands in for it: both
        // increments are then exactly +0 (`frac` is finite), the count of
        // samples without an edge restarts (the motor may have moved) and
        // the fault ends.
        let (rc0, rf0, yc0, next_quiet) = match self.prev {
            Prev::Counts(rc0, rf0, yc0) => (rc0, rf0, yc0, self.next_quiet),
            _ => {
                self.status.active = false;
                self.prev = Prev::Counts(rc, reference_frac, yc);
                (rc, reference_frac, yc, 0)
            }
        };
        let dr = (diff(rc, rc0) + (reference_frac - rf0)) * rad_per_count;
        let dy = diff(yc, yc0) * rad_per_count;
        // An unchanged count is no edge: one integer compare.
        let samples_without_edge = if yc != yc0 { 0 } else { next_quiet };
        self.next_quiet = (u32::from(samples_without_edge) + 1).min(0xffff) as u16;
        if let Prev::Counts(rc0, rf0, yc0) = &mut self.prev {
            (*rc0, *rf0, *yc0) = (rc, reference_frac, yc);
        }
        let error_rad = (diff(rc, yc) + reference_frac) * rad_per_count;
        // Diagnostics: absolute angles modulo 2³² pulses (the reference as
        // the measurement plus the exact error, one addition).
        let measured_rad = T::of_i32(yc) * rad_per_count;
        if dy.abs_val() > self.max_increment_rad {
            return Err(self.fault(FaultKind::EncoderJump));
        }
        // No fault is active here: a fault forgets the previous sample, and
        // the sample after it re-synchronises (above).
        Ok(Sample {
            reference_rad: measured_rad + error_rad,
            measured_rad,
            error_rad,
            reference_increment_rad: dr,
            measured_increment_rad: dy,
            samples_without_edge,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_registry_index_is_the_position_in_all() {
        for (i, k) in FaultKind::ALL.iter().enumerate() {
            assert_eq!(k.index(), i, "{k}");
        }
        for (i, r) in crate::InBand::ALL.iter().enumerate() {
            assert_eq!(r.index(), i, "{r}");
        }
    }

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
