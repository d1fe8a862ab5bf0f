//! # sph-benches
//!
//! Shared inputs of sph's criterion benchmarks (`benches/benches/*.rs`).
//!
//! A controller benchmark fed constant inputs measures what the optimiser
//! folds away, not what a firmware runs. The step benchmarks therefore replay
//! a recorded closed loop instead: SP-H with the friction-compensated drive
//! moving the paper's motor 1 m forward and back on a 15° ramp (a heavier
//! 7.08 kg robot than the 3.8 kg model, Coulomb friction in the plant, the
//! measurement quantised to the paper's π/2-rad encoder pulses). Every
//! scheme and every peer sees the same sequence of (reference, measurement)
//! pairs, one pair per call, so the branches taken (in band, kick,
//! saturation) are the ones a real run takes.
//!
//! ```
//! let inputs = sph_benches::paper_loop_inputs();
//! let mut cycle = sph_benches::Cycle::new(&inputs);
//! let first = cycle.next_input();
//! assert_eq!(first.reference_rad, inputs[0].reference_rad);
//! ```
#![forbid(unsafe_code)]
#![deny(missing_docs)]

pub mod peers;

use sph_core::Predictor;
use sph_core::Trapezoid;
use sph_core::{
    Drive, Encoder, FrictionParams, InBand, MotorPhysics, Real, Scheme, SmithConfig, SpH,
};

/// Sample time of every benchmark loop, s (the paper's 25 ms).
pub const TS_S: f64 = 0.025;

/// Mass of the simulated robot, kg (the model inside the controllers is 3.8 kg).
pub const ROBOT_MASS_KG: f64 = 7.08;

/// Ramp the robot drives on, degrees.
pub const SLOPE_DEG: f64 = 15.0;

/// One controller input: reference and measured motor-shaft angle, rad.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Input<T> {
    /// Reference θ*, rad.
    pub reference_rad: T,
    /// Measured θ (encoder-quantised), rad.
    pub measured_rad: T,
}

/// The reference of one period: 1 m forward on the paper's trapezoid
/// (0.1 m/s, 0.2 m/s², 3 s hold), then back; motor-shaft rad at `t_s`.
fn reference_rad(forward: &Trapezoid, rad_per_m: f64, t_s: f64) -> f64 {
    let leg = forward.total_s();
    let t = t_s % (2.0 * leg);
    let x_m = if t < leg {
        forward.position(t)
    } else {
        forward.distance() - forward.position(t - leg)
    };
    x_m * rad_per_m
}

/// The recorded closed loop, one period (1 m forward and back, 27 s = 1080
/// samples), taken after one period of settling so the sequence wraps
/// around without a jump. Deterministic: the same on every run.
pub fn paper_loop_inputs() -> Vec<Input<f64>> {
    let physics = MotorPhysics::paper();
    let delay_s = sph_core::Plant::paper().delay_s;
    // Valid by construction: the paper's values.
    let true_plant = physics.plant(ROBOT_MASS_KG, delay_s).expect("paper plant");
    let load_v = physics
        .slope_load_v(ROBOT_MASS_KG, SLOPE_DEG.to_radians())
        .expect("slope load");
    let forward = Trapezoid::new(1.0, 0.1, 0.2, 3.0).expect("paper trapezoid");
    let rad_per_m = 1.0 / physics.travel_m_per_rad();
    let pulse = Encoder::paper().rad_per_count();
    let coulomb_v = FrictionParams::paper(InBand::HoldLoad).coulomb_v;

    // The plant: the exact ZOH of the true plant with its fractional delay,
    // position advanced by the delayed model's increment.
    let mut plant = Predictor::<f64, 8>::new(true_plant, TS_S).expect("plant");
    let mut ctl = SpH::<f64, 4>::new(&SmithConfig::paper_exact()).expect("controller");
    let mut drive =
        Drive::<f64>::new(Some(FrictionParams::paper(InBand::HoldLoad)), 8.7).expect("drive");

    let period = (2.0 * forward.total_s() / TS_S).round() as usize;
    let mut theta = 0.0;
    let mut out = Vec::with_capacity(period);
    for k in 0..2 * period {
        let r = reference_rad(&forward, rad_per_m, k as f64 * TS_S);
        let y = (theta / pulse).round() * pulse;
        if k >= period {
            out.push(Input {
                reference_rad: r,
                measured_rad: y,
            });
        }
        let u = ctl.step_with(r, y, &mut drive).applied_v;
        // Coulomb friction opposes the motion; the slope load opposes the climb.
        let omega = plant.delayed_velocity_rad_s();
        let friction = if omega.abs() > 1e-6 {
            coulomb_v * omega.signum()
        } else {
            0.0
        };
        plant.advance(u - load_v - friction);
        theta += plant.delayed_increment_rad();
    }
    out
}

/// [`paper_loop_inputs`] converted to `T`.
pub fn paper_loop_inputs_as<T: Real>() -> Vec<Input<T>> {
    paper_loop_inputs()
        .into_iter()
        .map(|i| Input {
            reference_rad: T::of(i.reference_rad),
            measured_rad: T::of(i.measured_rad),
        })
        .collect()
}

/// Endless replay of an input sequence, one sample per call.
#[derive(Debug, Clone)]
pub struct Cycle<'a, T> {
    inputs: &'a [Input<T>],
    next: usize,
}

impl<'a, T: Copy + Default> Cycle<'a, T> {
    /// Starts at the first sample.
    pub fn new(inputs: &'a [Input<T>]) -> Self {
        Cycle { inputs, next: 0 }
    }

    /// The next sample, wrapping around at the end (zeros if empty).
    #[inline]
    pub fn next_input(&mut self) -> Input<T> {
        let i = self.inputs.get(self.next).copied().unwrap_or_default();
        self.next += 1;
        if self.next >= self.inputs.len() {
            self.next = 0;
        }
        i
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_recorded_loop_tracks_and_wraps() {
        let inputs = paper_loop_inputs();
        assert_eq!(inputs.len(), 1080);
        let max_err = inputs
            .iter()
            .map(|i| (i.reference_rad - i.measured_rad).abs())
            .fold(0.0, f64::max);
        // It moves (1974 rad of motor angle) and tracks within a few pulses.
        let top = inputs.iter().map(|i| i.reference_rad).fold(0.0, f64::max);
        assert!(top > 1900.0, "{top}");
        assert!(max_err < 60.0, "{max_err}");
        // Wraps without a jump: both ends at rest near zero.
        let (a, b) = (inputs[0], inputs[inputs.len() - 1]);
        assert!((a.measured_rad - b.measured_rad).abs() < 4.0);
    }
}
