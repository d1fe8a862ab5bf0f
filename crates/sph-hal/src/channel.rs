//! One motor: a counter, a controller and a bridge, in the order a
//! control period needs them.

use crate::bridge::MotorOutput;
use crate::error::ChannelError;
use crate::quadrature::{CountSource, QuadratureCount};

/// What one control period measured and applied.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChannelStep {
    /// Extended counter reading the controller saw, counts.
    pub measured_counts: i64,
    /// The controller's voltage command, V.
    pub commanded_v: f32,
    /// Mean voltage the written duty represents, V (saturated at the
    /// supply, quantised to one duty step).
    pub output_v: f32,
}

/// A motor's quadrature counter and H-bridge.
#[derive(Debug)]
pub struct MotorChannel<O, S: CountSource> {
    output: O,
    encoder: QuadratureCount<S>,
}

impl<O: MotorOutput, S: CountSource> MotorChannel<O, S> {
    /// A channel from its bridge and its counter.
    pub fn new(output: O, encoder: QuadratureCount<S>) -> Self {
        MotorChannel { output, encoder }
    }

    /// One control period: reads the counter, calls `control` with the
    /// extended count (counts) for a voltage command (V), writes it to the
    /// bridge. With sph-core, `control` is
    /// `|m| ctl.step_counts(r_counts, r_frac, m, rad_per_count, &mut drive).applied_v`.
    ///
    /// # Errors
    /// [`ChannelError::Encoder`] if the counter read failed (the bridge is
    /// then stopped and `control` not called); [`ChannelError::Output`] if
    /// the bridge failed or the command was not finite (the bridge is then
    /// at its zero output).
    pub fn step<F: FnOnce(i64) -> f32>(
        &mut self,
        control: F,
    ) -> Result<ChannelStep, ChannelError<S::Error, O::Error>> {
        let measured_counts = match self.encoder.update() {
            Ok(c) => c,
            Err(e) => {
                self.output.stop().map_err(ChannelError::Output)?;
                return Err(ChannelError::Encoder(e));
            }
        };
        let commanded_v = control(measured_counts);
        let output_v = self
            .output
            .set_volts(commanded_v)
            .map_err(ChannelError::Output)?;
        Ok(ChannelStep {
            measured_counts,
            commanded_v,
            output_v,
        })
    }

    /// The bridge.
    pub fn output(&self) -> &O {
        &self.output
    }

    /// The bridge, mutably (to stop it or set a new supply).
    pub fn output_mut(&mut self) -> &mut O {
        &mut self.output
    }

    /// The counter.
    pub fn encoder(&self) -> &QuadratureCount<S> {
        &self.encoder
    }

    /// The counter, mutably (to re-home it).
    pub fn encoder_mut(&mut self) -> &mut QuadratureCount<S> {
        &mut self.encoder
    }

    /// Gives the bridge and the counter back.
    pub fn release(self) -> (O, QuadratureCount<S>) {
        (self.output, self.encoder)
    }
}
