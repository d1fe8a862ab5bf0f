//! H-bridge outputs: a signed voltage command (V, positive = forward)
//! becomes PWM duty on the bridge's inputs, scaled by the supply.
//!
//! | type | wiring | zero volts |
//! |---|---|---|
//! | [`SignMagnitude`] | one PWM channel (speed/enable) + a direction pin (VNH5019, DRV8871 PH/EN, Cytron MD10C) | duty 0, direction left as it was |
//! | [`TwoPwm`] | two PWM channels on IN1/IN2 (DRV8833, L298N, BTS7960) with fast or slow [`Decay`] | coast (fast) or brake (slow) |
//! | [`LockedAntiphase`] | one PWM channel driving both legs in antiphase (a complementary timer output, or a bridge that inverts it) | duty `⌈max/2⌉` |
//!
//! Every bridge reads `max_duty_cycle()` once when it is built (configure
//! the timer's frequency first) and writes nothing then: the first command
//! sets every output. Commands above the supply saturate at full duty; the
//! returned voltage is the one the written duty represents, so saturation
//! and quantisation are visible to the caller. A NaN or infinite command
//! sets the zero output and returns [`DriveError::NonFiniteVolts`].

use core::convert::Infallible;

use embedded_hal::digital::{OutputPin, PinState};
use embedded_hal::pwm::SetDutyCycle;

use crate::duty::DutyScale;
use crate::error::{ConfigError, DriveError};

/// A motor output that takes a signed voltage.
pub trait MotorOutput {
    /// Error of one command.
    type Error;

    /// Applies `volts` (V at the motor terminals, positive = forward) and
    /// returns the mean voltage the written duty represents, V (saturated
    /// at `±supply_v` and rounded to one duty step).
    ///
    /// # Errors
    /// A hardware error of the PWM channel or second output, or the
    /// non-finite-command error after the zero output was set.
    fn set_volts(&mut self, volts: f32) -> Result<f32, Self::Error>;

    /// Sets the zero output (see the module table).
    ///
    /// # Errors
    /// A hardware error.
    fn stop(&mut self) -> Result<(), Self::Error>;

    /// The duty scaling in use (full scale and supply).
    fn scale(&self) -> &DutyScale;

    /// Uses a new supply reading `supply_v` (V) from the next command on.
    ///
    /// # Errors
    /// [`ConfigError::InvalidSupply`]; the old supply stays in use.
    fn set_supply_v(&mut self, supply_v: f32) -> Result<(), ConfigError>;
}

/// One PWM channel for the magnitude and a direction pin for the sign.
///
/// The direction pin is driven high for forward (see
/// [`SignMagnitude::invert_direction`]) and only written when the direction
/// changes; a reversal first sets duty 0, then the pin, then the new duty,
/// so the old duty is never applied the wrong way. Zero volts write duty 0
/// and leave the pin alone.
#[derive(Debug)]
pub struct SignMagnitude<P, D> {
    pwm: P,
    dir: D,
    scale: DutyScale,
    forward: PinState,
    /// Direction last written (`None`: unknown, write it next time).
    reverse: Option<bool>,
    /// Duty last written (assumed non-zero until written).
    duty: Option<u16>,
}

impl<P: SetDutyCycle, D: OutputPin> SignMagnitude<P, D> {
    /// A bridge on `pwm` and direction pin `dir`, fed from `supply_v` (V).
    ///
    /// # Errors
    /// [`ConfigError::ZeroMaxDuty`], [`ConfigError::InvalidSupply`].
    pub fn new(pwm: P, dir: D, supply_v: f32) -> Result<Self, ConfigError> {
        let scale = DutyScale::new(pwm.max_duty_cycle(), supply_v)?;
        Ok(SignMagnitude {
            pwm,
            dir,
            scale,
            forward: PinState::High,
            reverse: None,
            duty: None,
        })
    }

    /// Forward is the direction pin *low* (instead of high): reverses the
    /// motor without rewiring it.
    pub fn invert_direction(mut self) -> Self {
        self.forward = !self.forward;
        self.reverse = None;
        self
    }

    /// Gives the PWM channel and the pin back.
    pub fn release(self) -> (P, D) {
        (self.pwm, self.dir)
    }

    fn write_duty(&mut self, duty: u16) -> Result<(), DriveError<P::Error, D::Error>> {
        self.duty = None;
        self.pwm.set_duty_cycle(duty).map_err(DriveError::Pwm)?;
        self.duty = Some(duty);
        Ok(())
    }
}

impl<P: SetDutyCycle, D: OutputPin> MotorOutput for SignMagnitude<P, D> {
    type Error = DriveError<P::Error, D::Error>;

    fn set_volts(&mut self, volts: f32) -> Result<f32, Self::Error> {
        if !volts.is_finite() {
            self.stop()?;
            return Err(DriveError::NonFiniteVolts);
        }
        let duty = self.scale.magnitude(volts);
        if duty == 0 {
            self.write_duty(0)?;
            return Ok(0.0);
        }
        let reverse = volts < 0.0;
        if self.reverse != Some(reverse) {
            if self.reverse.is_some() && self.duty != Some(0) {
                self.write_duty(0)?;
            }
            self.reverse = None;
            let level = if reverse { !self.forward } else { self.forward };
            self.dir.set_state(level).map_err(DriveError::Aux)?;
            self.reverse = Some(reverse);
        }
        self.write_duty(duty)?;
        let v = self.scale.volts(duty);
        Ok(if reverse { -v } else { v })
    }

    fn stop(&mut self) -> Result<(), Self::Error> {
        self.write_duty(0)
    }

    fn scale(&self) -> &DutyScale {
        &self.scale
    }

    fn set_supply_v(&mut self, supply_v: f32) -> Result<(), ConfigError> {
        self.scale = self.scale.with_supply_v(supply_v)?;
        Ok(())
    }
}

/// What a [`TwoPwm`] bridge does in the off part of each PWM period.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Decay {
    /// Coast: the idle input low, the driven one PWM-ed (`IN1 = d, IN2 = 0`
    /// forward). Zero volts coast.
    Fast,
    /// Brake: the idle input high, the other PWM-ed inverted
    /// (`IN1 = max, IN2 = max − d` forward). Speed is closer to linear in
    /// duty; zero volts brake.
    Slow,
}

/// Two PWM channels on the bridge's IN1 and IN2 (forward: current from
/// OUT1 to OUT2). Both channels must have the same full scale (one timer).
/// Both are written on every command, the idle side first (IN2 when
/// forward, IN1 otherwise).
#[derive(Debug)]
pub struct TwoPwm<A, B> {
    in1: A,
    in2: B,
    scale: DutyScale,
    decay: Decay,
}

impl<A: SetDutyCycle, B: SetDutyCycle> TwoPwm<A, B> {
    /// A bridge on `in1` and `in2` with `decay`, fed from `supply_v` (V).
    ///
    /// # Errors
    /// [`ConfigError::MismatchedMaxDuty`], [`ConfigError::ZeroMaxDuty`],
    /// [`ConfigError::InvalidSupply`].
    pub fn new(in1: A, in2: B, decay: Decay, supply_v: f32) -> Result<Self, ConfigError> {
        let (m1, m2) = (in1.max_duty_cycle(), in2.max_duty_cycle());
        if m1 != m2 {
            return Err(ConfigError::MismatchedMaxDuty { in1: m1, in2: m2 });
        }
        Ok(TwoPwm {
            in1,
            in2,
            scale: DutyScale::new(m1, supply_v)?,
            decay,
        })
    }

    /// The decay mode.
    pub const fn decay(&self) -> Decay {
        self.decay
    }

    /// Gives the two channels back (IN1, IN2).
    pub fn release(self) -> (A, B) {
        (self.in1, self.in2)
    }

    fn write(
        &mut self,
        in1: u16,
        in2: u16,
        in2_first: bool,
    ) -> Result<(), DriveError<A::Error, B::Error>> {
        if in2_first {
            self.in2.set_duty_cycle(in2).map_err(DriveError::Aux)?;
            self.in1.set_duty_cycle(in1).map_err(DriveError::Pwm)
        } else {
            self.in1.set_duty_cycle(in1).map_err(DriveError::Pwm)?;
            self.in2.set_duty_cycle(in2).map_err(DriveError::Aux)
        }
    }
}

impl<A: SetDutyCycle, B: SetDutyCycle> MotorOutput for TwoPwm<A, B> {
    type Error = DriveError<A::Error, B::Error>;

    fn set_volts(&mut self, volts: f32) -> Result<f32, Self::Error> {
        if !volts.is_finite() {
            self.stop()?;
            return Err(DriveError::NonFiniteVolts);
        }
        let duty = self.scale.magnitude(volts);
        if duty == 0 {
            self.stop()?;
            return Ok(0.0);
        }
        let forward = volts > 0.0;
        let max = self.scale.max_duty();
        let (drive, idle) = match self.decay {
            Decay::Fast => (duty, 0),
            Decay::Slow => (max, max - duty),
        };
        if forward {
            self.write(drive, idle, true)?;
        } else {
            self.write(idle, drive, false)?;
        }
        let v = self.scale.volts(duty);
        Ok(if forward { v } else { -v })
    }

    fn stop(&mut self) -> Result<(), Self::Error> {
        let level = match self.decay {
            Decay::Fast => 0,
            Decay::Slow => self.scale.max_duty(),
        };
        self.write(level, level, false)
    }

    fn scale(&self) -> &DutyScale {
        &self.scale
    }

    fn set_supply_v(&mut self, supply_v: f32) -> Result<(), ConfigError> {
        self.scale = self.scale.with_supply_v(supply_v)?;
        Ok(())
    }
}

/// One PWM channel driving both legs of the bridge in antiphase: duty
/// `max/2` is 0 V, `max` full forward, `0` full reverse. Zero output is
/// duty [`DutyScale::antiphase_zero`] (the motor is actively held, not
/// coasting).
#[derive(Debug)]
pub struct LockedAntiphase<P> {
    pwm: P,
    scale: DutyScale,
}

impl<P: SetDutyCycle> LockedAntiphase<P> {
    /// A bridge on `pwm`, fed from `supply_v` (V).
    ///
    /// # Errors
    /// [`ConfigError::ZeroMaxDuty`], [`ConfigError::InvalidSupply`].
    pub fn new(pwm: P, supply_v: f32) -> Result<Self, ConfigError> {
        let scale = DutyScale::new(pwm.max_duty_cycle(), supply_v)?;
        Ok(LockedAntiphase { pwm, scale })
    }

    /// Gives the PWM channel back.
    pub fn release(self) -> P {
        self.pwm
    }
}

impl<P: SetDutyCycle> MotorOutput for LockedAntiphase<P> {
    type Error = DriveError<P::Error, Infallible>;

    fn set_volts(&mut self, volts: f32) -> Result<f32, Self::Error> {
        if !volts.is_finite() {
            self.stop()?;
            return Err(DriveError::NonFiniteVolts);
        }
        let duty = self.scale.antiphase(volts);
        self.pwm.set_duty_cycle(duty).map_err(DriveError::Pwm)?;
        Ok(self.scale.antiphase_volts(duty))
    }

    fn stop(&mut self) -> Result<(), Self::Error> {
        let zero = self.scale.antiphase_zero();
        self.pwm.set_duty_cycle(zero).map_err(DriveError::Pwm)
    }

    fn scale(&self) -> &DutyScale {
        &self.scale
    }

    fn set_supply_v(&mut self, supply_v: f32) -> Result<(), ConfigError> {
        self.scale = self.scale.with_supply_v(supply_v)?;
        Ok(())
    }
}
