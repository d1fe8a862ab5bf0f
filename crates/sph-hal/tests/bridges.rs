//! The three bridges against embedded-hal-mock expectations (what is
//! written to which output, in which order) and a recorder for the order
//! of writes across two channels.

use std::cell::RefCell;
use std::convert::Infallible;
use std::io::ErrorKind;
use std::rc::Rc;

use embedded_hal::pwm::{ErrorType, SetDutyCycle};
use embedded_hal_mock::eh1::digital::{Mock as PinMock, State, Transaction as Pin};
use embedded_hal_mock::eh1::pwm::{Mock as PwmMock, Transaction as Pwm};
use embedded_hal_mock::eh1::MockError;
use sph_hal::{
    ConfigError, Decay, DriveError, LockedAntiphase, MotorOutput, SignMagnitude, TwoPwm,
};

fn io_error() -> MockError {
    MockError::Io(ErrorKind::Other)
}

#[test]
fn sign_magnitude_sequence() {
    let mut pwm = PwmMock::new(&[
        Pwm::max_duty_cycle(1000),
        // +6 V on 12 V: direction first (unknown before), then 50 %.
        Pwm::set_duty_cycle(500),
        // +3 V: same direction, duty only.
        Pwm::set_duty_cycle(250),
        // −3 V: reversal: zero, flip, duty.
        Pwm::set_duty_cycle(0),
        Pwm::set_duty_cycle(250),
        // 0 V: duty 0, pin untouched.
        Pwm::set_duty_cycle(0),
        // −1 V: 83.3 steps → 83; still reverse, pin untouched.
        Pwm::set_duty_cycle(83),
        // NaN: zero output, then the error.
        Pwm::set_duty_cycle(0),
        // +20 V: reversal from duty 0 (no extra zero), saturated.
        Pwm::set_duty_cycle(1000),
    ]);
    let mut dir = PinMock::new(&[
        Pin::set(State::High),
        Pin::set(State::Low),
        Pin::set(State::High),
    ]);
    let mut b = SignMagnitude::new(pwm.clone(), dir.clone(), 12.0).unwrap();
    assert_eq!(b.set_volts(6.0), Ok(6.0));
    assert_eq!(b.set_volts(3.0), Ok(3.0));
    assert_eq!(b.set_volts(-3.0), Ok(-3.0));
    assert_eq!(b.set_volts(0.0), Ok(0.0));
    assert_eq!(b.set_volts(-1.0), Ok(-83.0 * 0.012));
    assert_eq!(b.set_volts(f32::NAN), Err(DriveError::NonFiniteVolts));
    assert_eq!(b.set_volts(20.0), Ok(12.0));
    pwm.done();
    dir.done();
}

#[test]
fn sign_magnitude_inverted_direction_and_supply() {
    let pwm = PwmMock::new(&[
        Pwm::max_duty_cycle(1000),
        Pwm::set_duty_cycle(500),
        // After the supply doubles, 6 V is a quarter.
        Pwm::set_duty_cycle(250),
        Pwm::set_duty_cycle(0),
    ]);
    let dir = PinMock::new(&[Pin::set(State::Low)]);
    let mut b = SignMagnitude::new(pwm.clone(), dir.clone(), 12.0)
        .unwrap()
        .invert_direction();
    assert_eq!(b.set_volts(6.0), Ok(6.0));
    assert!(matches!(
        b.set_supply_v(-1.0),
        Err(ConfigError::InvalidSupply { .. })
    ));
    assert_eq!(b.scale().supply_v(), 12.0);
    b.set_supply_v(24.0).unwrap();
    assert_eq!(b.set_volts(6.0), Ok(6.0));
    assert_eq!(b.set_volts(f32::INFINITY), Err(DriveError::NonFiniteVolts));
    let (mut p, mut d) = b.release();
    // Clones share their expectations: one `done` checks both.
    p.done();
    d.done();
    drop((pwm, dir));
}

#[test]
fn sign_magnitude_hardware_errors() {
    let mut pwm = PwmMock::new(&[
        Pwm::max_duty_cycle(1000),
        Pwm::set_duty_cycle(500),
        Pwm::set_duty_cycle(500).with_error(io_error()),
        // After a failed duty write the duty is unknown: a reversal zeroes.
        Pwm::set_duty_cycle(0),
        Pwm::set_duty_cycle(500),
    ]);
    let mut dir = PinMock::new(&[
        Pin::set(State::High).with_error(io_error()),
        // The pin failed: its state is unknown, so it is written again.
        Pin::set(State::High),
        Pin::set(State::Low),
    ]);
    let mut b = SignMagnitude::new(pwm.clone(), dir.clone(), 12.0).unwrap();
    assert_eq!(b.set_volts(6.0), Err(DriveError::Aux(io_error())));
    assert_eq!(b.set_volts(6.0), Ok(6.0));
    assert_eq!(b.set_volts(6.0), Err(DriveError::Pwm(io_error())));
    assert_eq!(b.set_volts(-6.0), Ok(-6.0));
    pwm.done();
    dir.done();
}

#[test]
fn refuses_bad_configuration() {
    let mut pwm = PwmMock::new(&[Pwm::max_duty_cycle(0)]);
    let mut dir = PinMock::new(&[]);
    assert!(matches!(
        SignMagnitude::new(pwm.clone(), dir.clone(), 12.0),
        Err(ConfigError::ZeroMaxDuty)
    ));
    pwm.done();
    dir.done();
    let mut pwm = PwmMock::new(&[Pwm::max_duty_cycle(1000)]);
    assert!(matches!(
        LockedAntiphase::new(pwm.clone(), f32::NAN),
        Err(ConfigError::InvalidSupply { .. })
    ));
    pwm.done();
    let mut a = PwmMock::new(&[Pwm::max_duty_cycle(1000)]);
    let mut c = PwmMock::new(&[Pwm::max_duty_cycle(999)]);
    assert!(matches!(
        TwoPwm::new(a.clone(), c.clone(), Decay::Fast, 12.0),
        Err(ConfigError::MismatchedMaxDuty {
            in1: 1000,
            in2: 999
        })
    ));
    a.done();
    c.done();
}

/// Writes in order: `(channel, duty)`.
type Log = Rc<RefCell<Vec<(&'static str, u16)>>>;

/// A PWM channel that logs `(name, duty)` into a shared list.
struct Recorder {
    name: &'static str,
    log: Log,
}

impl ErrorType for Recorder {
    type Error = Infallible;
}

impl SetDutyCycle for Recorder {
    fn max_duty_cycle(&self) -> u16 {
        1000
    }
    fn set_duty_cycle(&mut self, duty: u16) -> Result<(), Infallible> {
        self.log.borrow_mut().push((self.name, duty));
        Ok(())
    }
}

fn two_pwm(decay: Decay) -> (TwoPwm<Recorder, Recorder>, Log) {
    let log = Rc::new(RefCell::new(Vec::new()));
    let in1 = Recorder {
        name: "in1",
        log: log.clone(),
    };
    let in2 = Recorder {
        name: "in2",
        log: log.clone(),
    };
    (TwoPwm::new(in1, in2, decay, 12.0).unwrap(), log)
}

#[test]
fn two_pwm_fast_decay() {
    let (mut b, log) = two_pwm(Decay::Fast);
    assert_eq!(b.decay(), Decay::Fast);
    assert_eq!(b.set_volts(6.0), Ok(6.0));
    assert_eq!(b.set_volts(-3.0), Ok(-3.0));
    assert_eq!(b.set_volts(0.0), Ok(0.0));
    assert_eq!(b.set_volts(-20.0), Ok(-12.0));
    assert_eq!(b.set_volts(f32::NAN), Err(DriveError::NonFiniteVolts));
    let want: Vec<(&str, u16)> = vec![
        ("in2", 0),
        ("in1", 500), // forward: idle IN2 first
        ("in1", 0),
        ("in2", 250), // reverse: idle IN1 first
        ("in1", 0),
        ("in2", 0), // coast
        ("in1", 0),
        ("in2", 1000),
        ("in1", 0),
        ("in2", 0), // NaN: coast
    ];
    assert_eq!(*log.borrow(), want);
}

#[test]
fn two_pwm_slow_decay() {
    let (mut b, log) = two_pwm(Decay::Slow);
    assert_eq!(b.set_volts(6.0), Ok(6.0));
    assert_eq!(b.set_volts(-3.0), Ok(-3.0));
    assert_eq!(b.set_volts(0.0), Ok(0.0));
    assert_eq!(b.set_volts(12.0), Ok(12.0));
    b.stop().unwrap();
    let want: Vec<(&str, u16)> = vec![
        ("in2", 500),
        ("in1", 1000), // forward, brake in the off time
        ("in1", 750),
        ("in2", 1000), // reverse
        ("in1", 1000),
        ("in2", 1000), // brake
        ("in2", 0),
        ("in1", 1000), // full forward
        ("in1", 1000),
        ("in2", 1000),
    ];
    assert_eq!(*log.borrow(), want);
    let (a, c) = b.release();
    assert_eq!((a.name, c.name), ("in1", "in2"));
}

#[test]
fn two_pwm_errors_name_the_channel() {
    let mut a = PwmMock::new(&[
        Pwm::max_duty_cycle(100),
        Pwm::set_duty_cycle(50).with_error(io_error()),
    ]);
    let mut c = PwmMock::new(&[
        Pwm::max_duty_cycle(100),
        Pwm::set_duty_cycle(0),
        Pwm::set_duty_cycle(0).with_error(io_error()),
    ]);
    let mut b = TwoPwm::new(a.clone(), c.clone(), Decay::Fast, 10.0).unwrap();
    assert_eq!(b.set_volts(5.0), Err(DriveError::Pwm(io_error())));
    assert_eq!(b.set_volts(5.0), Err(DriveError::Aux(io_error())));
    a.done();
    c.done();
}

#[test]
fn locked_antiphase_sequence() {
    let pwm = PwmMock::new(&[
        Pwm::max_duty_cycle(1000),
        Pwm::set_duty_cycle(750),
        Pwm::set_duty_cycle(0),
        Pwm::set_duty_cycle(500),
        Pwm::set_duty_cycle(500),
        Pwm::set_duty_cycle(500),
    ]);
    let mut b = LockedAntiphase::new(pwm.clone(), 12.0).unwrap();
    assert_eq!(b.set_volts(6.0), Ok(6.0));
    assert_eq!(b.set_volts(-100.0), Ok(-12.0));
    assert_eq!(b.set_volts(0.0), Ok(0.0));
    assert_eq!(b.set_volts(f32::NAN), Err(DriveError::NonFiniteVolts));
    b.stop().unwrap();
    let mut p = b.release();
    p.done();
    drop(pwm);
}
