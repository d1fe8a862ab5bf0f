//! What stands between a scheme's command and the motor: the [`Actuator`]
//! trait, what it is told each sample ([`ActuatorInput`]) and what it
//! reports back ([`Actuation`]).
//!
//! A scheme computes a *command* `V_r`; an actuator turns it into the
//! voltage applied to the motor (friction compensation, saturation: see
//! [`Drive`](crate::Drive)) and reports the *linear-equivalent* voltage that
//! really reached the plant, which is what drives the predictor's models
//! (docs/model-inputs.md). So saturation cannot desynchronise model and
//! plant.

/// What an [`Actuator`] is told each sample.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct ActuatorInput<T> {
    /// The scheme's linear command `V_r`, V.
    pub command_v: T,
    /// Raw tracking error `θ* − θ`, rad (eq. 38 uses it, not the predicted one).
    pub error_rad: T,
    /// The scheme's estimate of the input disturbance, V (0 if it has none).
    pub disturbance_estimate_v: T,
    /// `θ*[k] − θ*[k−1]`, rad (zero: the reference stands still).
    pub reference_increment_rad: T,
    /// Samples since the measurement last changed — the encoder's last
    /// edge — 0 when it changed at this sample (the compensator's rest and
    /// stall detection; [`Sample::samples_without_edge`](crate::Sample::samples_without_edge)).
    pub samples_without_edge: u16,
}

/// What an [`Actuator`] did.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Actuation<T> {
    /// Voltage applied to the motor amplifier, V.
    pub applied_v: T,
    /// Linear-equivalent voltage that reached the plant (applied minus the
    /// compensator's offset), V: the predictor's input.
    pub linear_v: T,
    /// `V_c`, the voltage as the friction compensator computed it, before
    /// saturation, V (the command itself when there is no compensator).
    pub compensated_v: T,
}

/// Turns a command into an applied voltage.
pub trait Actuator<T> {
    /// One sample.
    fn actuate(&mut self, input: ActuatorInput<T>) -> Actuation<T>;
    /// Clears any memory.
    fn reset(&mut self);
}

/// An actuator that changes nothing: whatever it is commanded, it reports
/// the [`Actuation`] it holds. For a sample whose control task did not run
/// (an overrun): the motor keeps the last voltage, and stepping the scheme
/// through `Held(last)` tells it that one sample passed under that voltage
/// (its models advance with what the plant really got; the command it
/// computes is dropped).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Held<T>(pub Actuation<T>);

impl<T: Copy> Actuator<T> for Held<T> {
    #[inline]
    fn actuate(&mut self, _input: ActuatorInput<T>) -> Actuation<T> {
        self.0
    }
    fn reset(&mut self) {}
}
