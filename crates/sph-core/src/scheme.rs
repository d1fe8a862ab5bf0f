//! The one API every control scheme implements, as firmware calls it:
//! [`Scheme::step`] once per sample with the reference and the measured
//! motor angle (rad), getting back the voltage to apply (V); or
//! [`Scheme::step_with`] / [`Scheme::step_counts`] through an
//! [`Actuator`] of its own.

use crate::actuator::{Actuation, Actuator};
use crate::any::SchemeName;
use crate::input::{FaultKind, FaultStatus, Sample, Tracker};
use crate::real::Real;
use crate::signals::Signals;

/// A control scheme with the step API.
pub trait Scheme<T: Real> {
    /// Which scheme this is.
    fn scheme_name(&self) -> SchemeName;

    /// The scheme's name as the simulator selects it (`"sp-h"`, ...).
    fn name(&self) -> &'static str {
        self.scheme_name().as_str()
    }

    /// One sample from a prepared [`Sample`] through `actuator`; returns
    /// what was applied.
    fn step_sample<A: Actuator<T>>(&mut self, sample: &Sample<T>, actuator: &mut A)
        -> Actuation<T>;

    /// One sample from absolute angles (rad) through `actuator`; returns
    /// what was applied. A refused input (see [`Tracker`]) or a non-finite
    /// result gives the safe output 0 V and a fault ([`Scheme::fault_status`]).
    #[inline]
    fn step_with<A: Actuator<T>>(
        &mut self,
        reference_rad: T,
        measured_rad: T,
        actuator: &mut A,
    ) -> Actuation<T> {
        let s = self.tracker().sample(reference_rad, measured_rad);
        self.guarded(s, actuator)
    }

    /// One sample from encoder counts through `actuator` (see
    /// [`Tracker::sample_counts`]): exact over any distance, in f32 too.
    #[inline]
    fn step_counts<A: Actuator<T>>(
        &mut self,
        reference_counts: i64,
        reference_frac: T,
        measured_counts: i64,
        rad_per_count: T,
        actuator: &mut A,
    ) -> Actuation<T> {
        let s = self.tracker().sample_counts(
            reference_counts,
            reference_frac,
            measured_counts,
            rad_per_count,
        );
        self.guarded(s, actuator)
    }

    /// Runs a prepared sample, or the safe output for a refused one, and
    /// re-initialises the scheme if its state stopped being finite.
    #[inline]
    fn guarded<A: Actuator<T>>(
        &mut self,
        sample: core::result::Result<Sample<T>, FaultKind>,
        actuator: &mut A,
    ) -> Actuation<T> {
        let safe = Actuation::default();
        match sample {
            Ok(s) => {
                let a = self.step_sample(&s, actuator);
                // `x·0 == 0` exactly when x is finite: one compare for both voltages.
                let volts_ok = (a.applied_v + a.linear_v).probe() == T::ZERO;
                if volts_ok && self.is_finite() {
                    a
                } else {
                    self.reset();
                    actuator.reset();
                    self.tracker().fault(FaultKind::NonFiniteState);
                    safe
                }
            }
            Err(_) => safe,
        }
    }

    /// The fault state of the input stage.
    fn fault_status(&self) -> FaultStatus;

    /// One sample from absolute angles (rad) with the scheme's own output
    /// limit only (no friction compensation); returns the applied voltage, V.
    fn step(&mut self, reference_rad: T, measured_rad: T) -> T;

    /// Back to the state at construction.
    fn reset(&mut self);

    /// Signals of the last step.
    fn signals(&self) -> &Signals<T>;

    /// The tracker that turns absolute angles into increments.
    fn tracker(&mut self) -> &mut Tracker<T>;

    /// True if every internal state is finite.
    fn is_finite(&self) -> bool;
}
