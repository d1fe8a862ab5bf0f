//! `MotorChannel`: one period's order of operations against mocks, and
//! sph-core's SP-H closing the loop through sph-hal around a simulated
//! motor (Table 1's plant `A0/(s(s+B0))·e^(−L0·s)`, integrated here
//! independently of sph-core with a fine semi-implicit Euler step).

use std::cell::Cell;
use std::convert::Infallible;
use std::io::ErrorKind;
use std::rc::Rc;

use embedded_hal::digital::{ErrorType as PinErrorType, OutputPin};
use embedded_hal::pwm::{ErrorType as PwmErrorType, SetDutyCycle};
use embedded_hal_mock::eh1::digital::{Mock as PinMock, State, Transaction as Pin};
use embedded_hal_mock::eh1::pwm::{Mock as PwmMock, Transaction as Pwm};
use embedded_hal_mock::eh1::MockError;
use sph_core::{Drive, Scheme, SmithConfig, SpH};
use sph_hal::{
    ChannelError, CountSource, DriveError, MotorChannel, MotorOutput, QuadratureCount,
    SignMagnitude,
};

#[test]
fn one_period_reads_controls_writes() {
    let pwm = PwmMock::new(&[Pwm::max_duty_cycle(1000), Pwm::set_duty_cycle(250)]);
    let dir = PinMock::new(&[Pin::set(State::Low)]);
    let raw = Rc::new(Cell::new(65_535u16));
    let r = raw.clone();
    let enc = QuadratureCount::start(move || r.get());
    let mut ch = MotorChannel::new(SignMagnitude::new(pwm, dir, 12.0).unwrap(), enc);
    raw.set(3); // +4 counts across the wrap
    let step = ch
        .step(|m| {
            assert_eq!(m, 4);
            -3.0
        })
        .unwrap();
    assert_eq!(step.measured_counts, 4);
    assert_eq!(step.commanded_v, -3.0);
    assert_eq!(step.output_v, -3.0);
    assert_eq!(ch.encoder().counts(), 4);
    assert_eq!(ch.output().scale().supply_v(), 12.0);
    let (b, _) = ch.release();
    let (mut p, mut d) = b.release();
    p.done();
    d.done();
}

#[test]
fn non_finite_command_zeroes_the_bridge() {
    let pwm = PwmMock::new(&[Pwm::max_duty_cycle(1000), Pwm::set_duty_cycle(0)]);
    let dir = PinMock::new(&[]);
    let mut ch = MotorChannel::new(
        SignMagnitude::new(pwm, dir, 12.0).unwrap(),
        QuadratureCount::start(|| 0u32),
    );
    assert_eq!(
        ch.step(|_| f32::NAN),
        Err(ChannelError::Output(DriveError::NonFiniteVolts))
    );
    let (b, _) = ch.release();
    let (mut p, mut d) = b.release();
    p.done();
    d.done();
}

/// Fails on the second read.
struct FailsOnce(u32);

impl CountSource for FailsOnce {
    type Raw = u16;
    type Error = &'static str;
    fn read_count(&mut self) -> Result<u16, &'static str> {
        self.0 += 1;
        if self.0 == 2 {
            Err("encoder")
        } else {
            Ok(0)
        }
    }
}

#[test]
fn encoder_failure_stops_without_running_the_controller() {
    let pwm = PwmMock::new(&[Pwm::max_duty_cycle(1000), Pwm::set_duty_cycle(0)]);
    let dir = PinMock::new(&[]);
    let enc = QuadratureCount::new(FailsOnce(0)).unwrap();
    let mut ch = MotorChannel::new(SignMagnitude::new(pwm, dir, 12.0).unwrap(), enc);
    let called = Cell::new(false);
    let r = ch.step(|_| {
        called.set(true);
        1.0
    });
    assert_eq!(r, Err(ChannelError::Encoder("encoder")));
    assert!(!called.get());
    let (b, _) = ch.release();
    let (mut p, mut d) = b.release();
    p.done();
    d.done();
}

#[test]
fn encoder_failure_and_failed_stop_report_the_bridge() {
    let io = MockError::Io(ErrorKind::Other);
    let pwm = PwmMock::new(&[
        Pwm::max_duty_cycle(1000),
        Pwm::set_duty_cycle(0).with_error(io.clone()),
    ]);
    let dir = PinMock::new(&[]);
    let enc = QuadratureCount::new(FailsOnce(0)).unwrap();
    let mut ch = MotorChannel::new(SignMagnitude::new(pwm, dir, 12.0).unwrap(), enc);
    assert_eq!(
        ch.step(|_| 1.0),
        Err(ChannelError::Output(DriveError::Pwm(io)))
    );
    let (b, _) = ch.release();
    let (mut p, mut d) = b.release();
    p.done();
    d.done();
}

/// The bridge's hardware, seen by the motor: duty register and DIR level.
#[derive(Default)]
struct Hw {
    duty: Cell<u16>,
    dir_high: Cell<bool>,
}

const MAX_DUTY: u16 = 4200; // 84 MHz timer clock, 20 kHz PWM
const SUPPLY_V: f32 = 12.0;

struct HwPwm(Rc<Hw>);
impl PwmErrorType for HwPwm {
    type Error = Infallible;
}
impl SetDutyCycle for HwPwm {
    fn max_duty_cycle(&self) -> u16 {
        MAX_DUTY
    }
    fn set_duty_cycle(&mut self, duty: u16) -> Result<(), Infallible> {
        self.0.duty.set(duty);
        Ok(())
    }
}
struct HwDir(Rc<Hw>);
impl PinErrorType for HwDir {
    type Error = Infallible;
}
impl OutputPin for HwDir {
    fn set_low(&mut self) -> Result<(), Infallible> {
        self.0.dir_high.set(false);
        Ok(())
    }
    fn set_high(&mut self) -> Result<(), Infallible> {
        self.0.dir_high.set(true);
        Ok(())
    }
}

#[test]
fn sph_closes_the_loop_through_the_bridge_and_counter() {
    // Table 1: A0 = 1631.32 rad/(V·s²), B0 = 19.97 1/s, L0 = 53.9 ms;
    // 4 pulses per turn (π/2 rad per count), Ts = 25 ms.
    let (a, b, delay_s, ts_s) = (1631.32f64, 19.97f64, 0.0539f64, 0.025f64);
    let rad_per_count = core::f64::consts::FRAC_PI_2;
    let config = SmithConfig::paper_exact();
    let mut ctl = SpH::<f32, 4>::new(&config).unwrap();
    let mut drive = Drive::<f32>::new(None, 8.7).unwrap();

    let hw = Rc::new(Hw::default());
    let theta = Rc::new(Cell::new(0.0f64));
    let counts_of = |th: f64| (th / rad_per_count).floor() as i64;
    let th = theta.clone();
    let register = move || counts_of(th.get()).rem_euclid(1 << 16) as u16;
    let bridge = SignMagnitude::new(HwPwm(hw.clone()), HwDir(hw.clone()), SUPPLY_V).unwrap();
    let mut motor = MotorChannel::new(bridge, QuadratureCount::start(register));

    // 150 counts ahead (beyond the 8.7 V limit at first), from rest.
    let reference_counts = 150i64;
    let substeps = 250; // 0.1 ms
    let h = ts_s / substeps as f64;
    let mut omega = 0.0f64;
    let mut applied: Vec<f64> = Vec::new(); // motor voltage per sample, V
    let mut last_second = Vec::new();
    for k in 0..200 {
        let step = motor
            .step(|m| {
                ctl.step_counts(reference_counts, 0.0, m, rad_per_count as f32, &mut drive)
                    .applied_v
            })
            .unwrap();
        // The counter the controller saw is the plant's truncated angle.
        assert_eq!(step.measured_counts, counts_of(theta.get()));
        // What the bridge applies, decoded from its registers.
        let sign = if hw.dir_high.get() { 1.0 } else { -1.0 };
        let u = sign * hw.duty.get() as f64 * SUPPLY_V as f64 / MAX_DUTY as f64;
        let half_step = 0.5 * SUPPLY_V as f64 / MAX_DUTY as f64;
        assert!(
            (u - step.commanded_v as f64).abs() <= half_step + 1e-6,
            "k={k}: bridge {u} V for command {} V",
            step.commanded_v
        );
        assert!((u - step.output_v as f64).abs() < 1e-6);
        applied.push(u);
        // The motor over one period, the input delayed by L0.
        for i in 0..substeps {
            let t = k as f64 * ts_s + i as f64 * h;
            let j = ((t - delay_s) / ts_s).floor();
            let v = if j < 0.0 { 0.0 } else { applied[j as usize] };
            omega += h * (a * v - b * omega);
            theta.set(theta.get() + h * omega);
        }
        if k >= 160 {
            last_second.push(counts_of(theta.get()));
        }
    }
    // Saturated at first, at the reference (to one count) after 4 s.
    assert!(applied[0] > 8.6, "{}", applied[0]);
    for c in last_second {
        assert!((c - reference_counts).abs() <= 1, "{c}");
    }
}
