//! Typed errors: [`ConfigError`] for a bad configuration (found when a
//! bridge is built or its supply is changed, before any hardware is
//! touched) and [`DriveError`] for one command, [`ChannelError`] for one
//! control period of a [`crate::MotorChannel`].

use core::fmt;

/// A configuration the crate refuses.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum ConfigError {
    /// The supply voltage is not finite and positive, or so small that
    /// one volt exceeds the `f32` range of duty steps; `supply_v` in V.
    InvalidSupply {
        /// The refused supply voltage, V.
        supply_v: f32,
    },
    /// The PWM channel reports `max_duty_cycle() == 0`: no duty resolution.
    ZeroMaxDuty,
    /// The two channels of a [`crate::TwoPwm`] bridge have different full
    /// scales (they must run from the same timer period).
    MismatchedMaxDuty {
        /// `max_duty_cycle()` of IN1.
        in1: u16,
        /// `max_duty_cycle()` of IN2.
        in2: u16,
    },
}

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ConfigError::InvalidSupply { supply_v } => {
                write!(f, "supply voltage {supply_v} V is not finite and positive")
            }
            ConfigError::ZeroMaxDuty => f.write_str("PWM channel has max_duty_cycle() == 0"),
            ConfigError::MismatchedMaxDuty { in1, in2 } => write!(
                f,
                "IN1 and IN2 have different max duty ({in1} and {in2}): use one timer"
            ),
        }
    }
}

impl core::error::Error for ConfigError {}

/// Why one voltage command failed.
///
/// `A` is the error of the bridge's PWM channel (the only one of
/// [`crate::SignMagnitude`] and [`crate::LockedAntiphase`], IN1 of
/// [`crate::TwoPwm`]); `B` that of its second output (the direction pin of
/// [`crate::SignMagnitude`], IN2 of [`crate::TwoPwm`];
/// [`core::convert::Infallible`] where there is none).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DriveError<A, B> {
    /// The command was NaN or ±∞. The bridge was set to its zero output
    /// first (the error is returned only once that succeeded).
    NonFiniteVolts,
    /// The PWM channel (IN1) failed.
    Pwm(A),
    /// The second output (direction pin or IN2) failed.
    Aux(B),
}

impl<A: fmt::Debug, B: fmt::Debug> fmt::Display for DriveError<A, B> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            DriveError::NonFiniteVolts => {
                f.write_str("non-finite voltage command: bridge set to zero output")
            }
            DriveError::Pwm(e) => write!(f, "PWM channel failed: {e:?}"),
            DriveError::Aux(e) => write!(f, "second bridge output failed: {e:?}"),
        }
    }
}

impl<A: fmt::Debug, B: fmt::Debug> core::error::Error for DriveError<A, B> {}

/// Why one control period of a [`crate::MotorChannel`] failed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ChannelError<E, O> {
    /// The counter could not be read. The bridge was stopped (and that
    /// succeeded); the controller was not run.
    Encoder(E),
    /// The bridge failed (on the command, or on the stop after a failed
    /// counter read).
    Output(O),
}

impl<E: fmt::Debug, O: fmt::Debug> fmt::Display for ChannelError<E, O> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ChannelError::Encoder(e) => write!(f, "counter read failed (bridge stopped): {e:?}"),
            ChannelError::Output(e) => write!(f, "bridge failed: {e:?}"),
        }
    }
}

impl<E: fmt::Debug, O: fmt::Debug> core::error::Error for ChannelError<E, O> {}
