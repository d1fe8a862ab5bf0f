//! The Smith frame every scheme of sph-core shares: the predictor (the
//! delay-free and the delayed model), the accumulated model error
//! `m = y − ŷ_L`, the input stage ([`Tracker`]), the scheme's own output
//! limit, and the [`Signals`] of the last step. A scheme adds only its law:
//! what it computes from the model-error increment `Δm` and the prediction
//! correction `δ = ŷ − ŷ_L`, handed back as a [`LawOutput`].
//!
//! One sample of any scheme reads:
//! 1. [`SmithFrame::model_error_increment`]: `Δm = Δy − Δŷ_L`, `m += Δm`;
//! 2. the law, from `Δm`, `m`, `δ` ([`SmithFrame::delta_rad`]) and the sample;
//! 3. [`SmithFrame::actuate`]: the actuator, then both models advanced by the
//!    linear-equivalent voltage that really reached the plant, then the
//!    signals recorded.

use crate::actuation::actuator::{Actuation, Actuator, ActuatorInput};
use crate::actuation::saturation::Saturation;
use crate::error::{positive, rt, Error, Reason, Result};
use crate::filters::zoh::DiscreteModel;
use crate::plant::Plant;
use crate::real::Real;
use crate::schemes::predictor::{ModelCoeffs, Predictor};
use crate::sensing::input::{Sample, Tracker};
use crate::signals::Signals;

/// Run-time coefficients of the Smith frame every scheme shares.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct FrameCoeffs<T> {
    /// The two models of the predictor.
    pub model: ModelCoeffs<T>,
    /// Output limit of [`Scheme::step`](crate::Scheme::step), V (> 0).
    pub limit_v: T,
    /// The input stage's jump limit, rad per sample (+∞: none).
    pub max_increment_rad: T,
}

impl<T: Real> FrameCoeffs<T> {
    /// The frame of `model` (discretised, its plant's delay included) with
    /// output limit `limit_v` (host); the jump limit follows from the plant
    /// ([`Tracker::with_plant_limit`]).
    pub fn design(model: &DiscreteModel, limit_v: f64) -> Result<Self> {
        let limit_v = positive("limit_v", limit_v)?;
        let jump = Tracker::<T>::plant_limit_rad(&model.plant, limit_v, model.ts_s);
        let mut tracker = Tracker::<T>::new();
        tracker.set_max_increment_rad(jump);
        Ok(FrameCoeffs {
            model: ModelCoeffs::of_model(model),
            limit_v: T::of(limit_v),
            max_increment_rad: tracker.max_increment_rad(),
        })
    }

    /// `model` discretised at `ts_s` for a delay line of `n` samples (host):
    /// a delay that needs more is refused, naming `delay_s`.
    pub(crate) fn discretise(model: Plant, ts_s: f64, n: usize) -> Result<DiscreteModel> {
        let m = DiscreteModel::new(model, ts_s)?;
        if m.split.samples() > n {
            return Err(Error::exceeds_capacity(
                "delay_s",
                model.delay_s,
                m.split.samples(),
                n,
            ));
        }
        Ok(m)
    }
}

/// What a scheme's law computed for one sample.
#[derive(Debug, Clone, Copy)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub(crate) struct LawOutput<T> {
    /// The command `V_r`, V.
    pub command_v: T,
    /// The output of H or of the scheme's disturbance path, V (a signal).
    pub h_v: T,
    /// The disturbance estimate `d̂` the actuator is told, V.
    pub disturbance_estimate_v: T,
}

/// The shared part of every Smith-predictor scheme (see the module docs).
#[derive(Debug, Clone, Copy)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub(crate) struct SmithFrame<T, const N: usize> {
    /// Delay-free and delayed model.
    pub predictor: Predictor<T, N>,
    /// The input stage.
    pub tracker: Tracker<T>,
    /// The output limit of [`crate::Scheme::step`].
    pub limit: Saturation<T>,
    model_error: T,
    signals: Signals<T>,
}

impl<T: Real, const N: usize> SmithFrame<T, N> {
    /// The frame of run-time coefficients `c` (checked: model within the
    /// line, limit > 0, jump limit > 0).
    pub fn from_coeffs(c: &FrameCoeffs<T>) -> Result<Self> {
        if c.max_increment_rad.is_nan_val() || c.max_increment_rad <= T::ZERO {
            return Err(Error::new(
                "max_increment_rad",
                Reason::NotPositive,
                c.max_increment_rad.to_f64(),
            ));
        }
        Predictor::<T, N>::from_coeffs(c.model)?;
        Saturation::from_limit(rt::positive("limit_v", c.limit_v)?)?;
        Ok(Self::of_checked(c))
    }

    /// From coefficients already checked, at rest.
    pub(crate) const fn of_checked(c: &FrameCoeffs<T>) -> Self {
        SmithFrame {
            predictor: Predictor::of_checked(c.model),
            tracker: Tracker::of_checked(c.max_increment_rad),
            limit: Saturation { limit_v: c.limit_v },
            model_error: T::ZERO,
            signals: Signals::zero(),
        }
    }

    /// The run-time coefficients.
    pub fn coeffs(&self) -> FrameCoeffs<T> {
        FrameCoeffs {
            model: self.predictor.coeffs(),
            limit_v: self.limit.limit_v(),
            max_increment_rad: self.tracker.max_increment_rad(),
        }
    }

    /// `Δm = Δy − Δŷ_L` (the delayed model's last step), accumulated into
    /// the model error `m`; returns `Δm`, rad.
    #[inline]
    pub fn model_error_increment(&mut self, s: &Sample<T>) -> T {
        let dm = s.measured_increment_rad - self.predictor.delayed_increment_rad();
        self.model_error += dm;
        dm
    }

    /// The model error `m = y − ŷ_L`, rad.
    #[inline]
    pub fn model_error_rad(&self) -> T {
        self.model_error
    }

    /// `δ = ŷ − ŷ_L` at the current sample, rad.
    #[inline]
    pub fn delta_rad(&self) -> T {
        self.predictor.delta_rad()
    }

    /// Actuates `law` through `actuator`, advances both models with the
    /// linear-equivalent voltage that reached the plant, and records the
    /// signals.
    #[inline]
    pub fn actuate<A: Actuator<T>>(
        &mut self,
        s: &Sample<T>,
        law: LawOutput<T>,
        actuator: &mut A,
    ) -> Actuation<T> {
        let act = self.actuate_only(s, law, actuator);
        self.predictor.advance(act.linear_v);
        act
    }

    /// As [`actuate`](Self::actuate), for the schemes whose models see only
    /// the set-point part of the input: they are advanced with the linear
    /// voltage plus `d̂` (the part the disturbance path added is taken out).
    #[inline]
    pub fn actuate_set_point_part<A: Actuator<T>>(
        &mut self,
        s: &Sample<T>,
        law: LawOutput<T>,
        actuator: &mut A,
    ) -> Actuation<T> {
        let act = self.actuate_only(s, law, actuator);
        self.predictor
            .advance(act.linear_v + law.disturbance_estimate_v);
        act
    }

    #[inline]
    fn actuate_only<A: Actuator<T>>(
        &mut self,
        s: &Sample<T>,
        law: LawOutput<T>,
        actuator: &mut A,
    ) -> Actuation<T> {
        let act = actuator.actuate(ActuatorInput {
            command_v: law.command_v,
            error_rad: s.error_rad,
            disturbance_estimate_v: law.disturbance_estimate_v,
            reference_increment_rad: s.reference_increment_rad,
            samples_without_edge: s.samples_without_edge,
        });
        self.signals = Signals {
            reference_rad: s.reference_rad,
            measured_rad: s.measured_rad,
            prediction_rad: s.measured_rad + self.predictor.delta_rad(),
            model_error_rad: self.model_error,
            h_v: law.h_v,
            command_v: law.command_v,
            applied_v: act.applied_v,
            linear_v: act.linear_v,
            disturbance_estimate_v: law.disturbance_estimate_v,
        };
        act
    }

    /// The signals of the last step.
    #[inline]
    pub fn signals(&self) -> &Signals<T> {
        &self.signals
    }

    /// Models at rest, model error zero, tracker without a previous sample,
    /// signals cleared (the fault counter is kept).
    pub fn reset(&mut self) {
        self.predictor.reset();
        self.tracker.reset();
        self.model_error = T::ZERO;
        self.signals = Signals::default();
    }

    /// `0` if every state of the frame is finite, NaN otherwise.
    #[inline]
    pub fn probe(&self) -> T {
        self.predictor.probe() + self.model_error.probe()
    }

    /// The sum of the frame's states that a step can make non-finite (see
    /// [`Scheme::step_sum`](crate::Scheme::step_sum)): the model
    /// velocities, `δ` and the model error. (The delay line holds only
    /// inputs the guard has checked.)
    #[inline]
    pub fn step_sum(&self) -> T {
        self.predictor.velocity_delta_sum() + self.model_error
    }
}

/// The [`crate::Scheme`] methods every scheme takes from its `frame` field:
/// `step` through the frame's output limit, `signals`, `tracker` and
/// `fault_status`.
macro_rules! frame_accessors {
    () => {
        fn step(&mut self, reference_rad: T, measured_rad: T) -> T {
            let mut limit = self.frame.limit;
            self.step_with(reference_rad, measured_rad, &mut limit)
                .applied_v
        }

        fn signals(&self) -> &$crate::Signals<T> {
            self.frame.signals()
        }

        fn tracker(&mut self) -> &mut $crate::Tracker<T> {
            &mut self.frame.tracker
        }

        fn fault_status(&self) -> $crate::FaultStatus {
            self.frame.tracker.fault_status()
        }
    };
}
pub(crate) use frame_accessors;
