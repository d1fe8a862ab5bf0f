//! # sph-hal
//!
//! An [embedded-hal 1.0](embedded_hal) motor channel for sph's controllers:
//! a voltage command (V) becomes H-bridge PWM duty scaled by the supply,
//! and a wrapping hardware quadrature counter becomes the `i64` counts of
//! sph-core's count-based step. `no_std`, no heap, no panics, no `unsafe`,
//! `f32` only, no division per command.
//!
//! | item | what |
//! |---|---|
//! | [`MotorOutput`] | a bridge that takes a signed voltage, V |
//! | [`SignMagnitude`] | one PWM channel + a direction [`OutputPin`](embedded_hal::digital::OutputPin) (VNH5019, DRV8871 PH/EN, …); zero volts: duty 0 |
//! | [`TwoPwm`] | PWM on IN1 and IN2 (DRV8833, L298N, BTS7960, …) with fast or slow [`Decay`]; zero volts: coast or brake |
//! | [`LockedAntiphase`] | one PWM channel driving both legs in antiphase; duty `max/2` is 0 V |
//! | [`DutyScale`] | volts ↔ duty steps for a supply voltage |
//! | [`CountSource`] | a wrapping `u16`/`u32` counter: any `FnMut() -> u16` or `FnMut() -> u32`, or your own fallible source |
//! | [`QuadratureCount`] | the counter extended to `i64` counts, wraps handled |
//! | [`MotorChannel`] | one control period: read the count, run the controller, write the bridge |
//! | [`ConfigError`], [`DriveError`], [`ChannelError`] | typed errors |
//!
//! Every bridge reads `max_duty_cycle()` once when it is built (configure
//! the timer's frequency first) and writes nothing then: the first command
//! sets every output. A command above the supply saturates at full duty;
//! the returned voltage is the one the written duty represents, so
//! saturation and quantisation are visible to the caller. A NaN or
//! infinite command sets the zero output and returns
//! [`DriveError::NonFiniteVolts`].
//!
//! Keep the controller's output limit (SP-H's ±8.7 V) at or below the
//! supply: SP-H's models are fed the controller's voltage, so a bridge that
//! saturates first makes them predict motion the motor never got.
//! [`ChannelStep::output_v`] shows what the duty really represents.
//!
//! The difference of two counter readings is taken modulo 2ⁿ as a signed
//! number, so it is right while the counter moves less than half its range
//! between two reads: < 32 768 counts per period for a 16-bit counter
//! (1.3 M counts/s at 25 ms), < 2³¹ for a 32-bit one.
//!
//! **Units.** Volts at the motor terminals (the controller's output), the
//! supply in volts, positions in encoder counts (quadrature edges: four per
//! line of the disc in ×4 mode); convert with the controller's
//! `rad_per_count`.
//!
//! The controller comes from the record `sph-sim export MOTOR.toml --rust`
//! wrote (here the template's motor: A = 500 rad/(V·s²), B = 8 1/s,
//! L = 0.12 s, ±12 V, 1,024 counts), built in `f32` with no `f64` design on
//! the target:
//!
//! ```
//! use core::convert::Infallible;
//! use embedded_hal::digital::{ErrorType as PinErrorType, OutputPin};
//! use embedded_hal::pwm::{ErrorType as PwmErrorType, SetDutyCycle};
//! use sph_core::Scheme;
//! use sph_hal::{MotorChannel, QuadratureCount, SignMagnitude};
//!
//! include!(concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/template/src/controller_coeffs.rs"));
//!
//! // Stand-ins for a timer's PWM channel and a GPIO pin.
//! struct Pwm(u16);
//! impl PwmErrorType for Pwm { type Error = Infallible; }
//! impl SetDutyCycle for Pwm {
//!     fn max_duty_cycle(&self) -> u16 { 1000 }
//!     fn set_duty_cycle(&mut self, duty: u16) -> Result<(), Infallible> { self.0 = duty; Ok(()) }
//! }
//! struct Pin;
//! impl PinErrorType for Pin { type Error = Infallible; }
//! impl OutputPin for Pin {
//!     fn set_low(&mut self) -> Result<(), Infallible> { Ok(()) }
//!     fn set_high(&mut self) -> Result<(), Infallible> { Ok(()) }
//! }
//!
//! fn main() {
//!     // SP-H with an 8-sample line (the record needs 5: fewer fails the build).
//!     let mut ctl = controller_sph::<8>().unwrap();
//!     let mut drive = controller_drive().unwrap(); // eq. 38 + ±12 V
//!     let bridge = SignMagnitude::new(Pwm(0), Pin, 12.0).unwrap(); // 12 V supply
//!     let timer_count: u16 = 65_530; // the encoder timer's CNT register
//!     let mut motor = MotorChannel::new(bridge, QuadratureCount::start(move || timer_count));
//!
//!     // One 25 ms period: reference 100.25 counts.
//!     let step = motor
//!         .step(|measured| {
//!             ctl.step_counts(100, 0.25, measured, CONTROLLER_RAD_PER_COUNT, &mut drive)
//!                 .applied_v
//!         })
//!         .unwrap();
//!     assert_eq!(step.measured_counts, 0);
//!     assert!(step.commanded_v > 0.0 && step.output_v > 0.0);
//!     # let _ = (CONTROLLER_TS_S, CONTROLLER_DELAY_SAMPLES);
//! }
//! ```
#![no_std]
#![forbid(unsafe_code)]
#![deny(missing_docs)]

mod bridge;
mod channel;
mod duty;
mod error;
mod quadrature;

pub use bridge::{Decay, LockedAntiphase, MotorOutput, SignMagnitude, TwoPwm};
pub use channel::{ChannelStep, MotorChannel};
pub use duty::DutyScale;
pub use error::{ChannelError, ConfigError, DriveError};
pub use quadrature::{CountSource, QuadratureCount, WrappingCount};
