//! The one API every control scheme implements, as firmware calls it:
//! [`Scheme::step`] once per sample with the reference and the measured
//! motor angle (rad), getting back the voltage to apply (V); or
//! [`Scheme::step_with`] / [`Scheme::step_counts`] through an
//! [`Actuator`] of its own.

use crate::actuation::actuator::{Actuation, Actuator};
use crate::real::Real;
use crate::schemes::scheme_name::SchemeName;
use crate::sensing::input::{FaultKind, FaultStatus, Sample, Tracker};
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
        match sample {
            Ok(s) => {
                let a = self.step_sample(&s, actuator);
                // One probe and one compare for both voltages and the
                // states a step can make non-finite (see `Real::probe`).
                if (a.applied_v + a.linear_v + self.step_sum()).is_finite_val() {
                    a
                } else {
                    self.recover(actuator)
                }
            }
            Err(_) => Actuation::default(),
        }
    }

    /// After a step that left a non-finite state: re-initialises the scheme
    /// and `actuator`, records [`FaultKind::NonFiniteState`] and returns the
    /// safe output. Out of line: the step itself keeps no registers for it.
    #[cold]
    #[inline(never)]
    fn recover<A: Actuator<T>>(&mut self, actuator: &mut A) -> Actuation<T> {
        self.reset();
        actuator.reset();
        self.tracker().fault(FaultKind::NonFiniteState);
        Actuation::default()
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

    /// `0` if every internal state is finite, NaN otherwise (see
    /// [`Real::probe`]).
    fn probe(&self) -> T;

    /// True if every internal state is finite.
    fn is_finite(&self) -> bool {
        self.probe() == T::ZERO
    }

    /// What the fault guard checks after each step, with the applied and
    /// linear voltages: a sum over the states that a step can make
    /// non-finite, finite exactly when they all are (a sum that overflows
    /// also reads as non-finite). By default every state ([`Scheme::probe`]).
    #[inline]
    fn step_sum(&self) -> T {
        self.probe()
    }
}
