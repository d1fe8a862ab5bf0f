//! # Firmware template: one motor under SP-H, RTIC 2, one periodic task
//!
//! The controller is the record `sph-sim export motor.toml --rust` wrote to
//! `src/controller_coeffs.rs`: SP-H and its drive (eq. 38 friction
//! compensator and the supply's saturation) as `f32` coefficients, built
//! when this firmware is compiled (`controller_sph_const::<N>()`,
//! `controller_drive_const()`): no `f64`, no division and no libm on the
//! target, and a delay line `N` ([`DELAY_LINE`]) shorter than the record
//! needs, or a bad record, fails the build.
//!
//! One hardware task bound to TIM9's update interrupt runs every sample
//! period of the record (`CONTROLLER_TS_S`, 25 ms for the template's motor):
//! read the encoder, step the controller from counts, write the bridge.
//!
//! Pins (STM32F411 "Black Pill"; change them for your board):
//! - PWM: TIM4 CH1 on PB6 at 20 kHz, direction on PB12 (a sign-magnitude
//!   bridge: VNH5019, DRV8871 PH/EN, ...; sph-hal has two-PWM and
//!   locked-antiphase bridges too), scaled by the supply [`SUPPLY_V`].
//! - Encoder: A/B on TIM3 CH1/CH2 (PA6/PA7) in encoder mode (×4), extended
//!   to `i64` counts by sph-hal's `QuadratureCount`.
//! - Log: defmt over RTT (probe-rs), once a second.
//!
//! The reference here is a move between 0 and [`TARGET_COUNTS`] every
//! [`HOLD_PERIODS`] periods: replace it with your own, in counts (whole +
//! fraction), as the controller takes it.
#![no_std]
#![no_main]
#![deny(unsafe_code)]

use defmt_rtt as _;
use panic_probe as _;

/// The exported record (`CONTROLLER_SPH`, `CONTROLLER_DRIVE`,
/// `CONTROLLER_DELAY_SAMPLES`, `CONTROLLER_TS_S`,
/// `CONTROLLER_RAD_PER_COUNT`, `controller_sph_const`, `controller_drive_const`).
mod coeffs {
    include!("controller_coeffs.rs");
}

/// Delay line of the controller, samples: at least the record's
/// `CONTROLLER_DELAY_SAMPLES` (5 for L = 0.12 s at 25 ms), or the build fails.
pub const DELAY_LINE: usize = 8;
/// Motor supply (H-bridge VIN), V: the record's drive saturates at it.
pub const SUPPLY_V: f32 = coeffs::CONTROLLER_DRIVE.limit_v;
/// PWM frequency, Hz.
pub const PWM_HZ: u32 = 20_000;
/// Counting rate of the tick timer TIM9, Hz (divides its 100 MHz clock).
pub const TICK_CLOCK_HZ: u32 = 10_000;
/// The sample period in ticks of TIM9: the record's `Ts` (25 ms: 250).
pub const PERIOD_TICKS: u32 = (coeffs::CONTROLLER_TS_S * TICK_CLOCK_HZ as f64 + 0.5) as u32;
/// Periods per second, for the once-a-second log (40 at 25 ms).
pub const PERIODS_PER_S: u32 = TICK_CLOCK_HZ / PERIOD_TICKS;
/// The move's far end, counts (4 motor turns of a 1,024-count encoder).
pub const TARGET_COUNTS: i64 = 4096;
/// Periods at each end before moving to the other (4 s at 25 ms).
pub const HOLD_PERIODS: u32 = 160;
/// HSE crystal of the Black Pill, Hz.
pub const HSE_HZ: u32 = 25_000_000;
/// Core clock, Hz.
pub const SYSCLK_HZ: u32 = 100_000_000;

// The record is for this period: a task at another rate would run a
// controller designed for the wrong Ts.
const _: () = assert!(PERIOD_TICKS as f64 == coeffs::CONTROLLER_TS_S * TICK_CLOCK_HZ as f64);

#[rtic::app(device = stm32f4xx_hal::pac, peripherals = true)]
mod app {
    use super::*;
    use sph_core::{Drive, Scheme, SpH};
    use sph_hal::{ChannelError, DriveError, MotorChannel, QuadratureCount, SignMagnitude};
    use stm32f4xx_hal::gpio::{AnyPin, Output};
    use stm32f4xx_hal::hal_02::Qei as _;
    use stm32f4xx_hal::pac::{TIM3, TIM4, TIM9};
    use stm32f4xx_hal::prelude::*;
    use stm32f4xx_hal::qei::Qei;
    use stm32f4xx_hal::rcc::Config;
    use stm32f4xx_hal::timer::{Counter, ErasedChannel, Event, Flag};

    /// The motor's H-bridge: a TIM4 channel and a direction pin.
    pub type Bridge = SignMagnitude<ErasedChannel<TIM4>, AnyPin<Output>>;
    /// The encoder: TIM3 in encoder mode, read as sph-hal's wrapping `u16`
    /// count source (`QuadratureCount` extends it to `i64`).
    pub struct Qei16(Qei<TIM3>);

    impl sph_hal::CountSource for Qei16 {
        type Raw = u16;
        type Error = core::convert::Infallible;
        #[inline]
        fn read_count(&mut self) -> Result<u16, Self::Error> {
            Ok(self.0.count())
        }
    }

    /// The motor: its channel (encoder + bridge), SP-H and the drive.
    pub struct Motor {
        channel: MotorChannel<Bridge, Qei16>,
        sph: SpH<f32, DELAY_LINE, ()>,
        drive: Drive<f32>,
    }

    #[shared]
    struct Shared {}

    #[local]
    struct Local {
        /// `None` if the bridge was refused (outputs stay at 0).
        motor: Option<Motor>,
        timer: Counter<TIM9, TICK_CLOCK_HZ>,
    }

    #[init]
    fn init(ctx: init::Context) -> (Shared, Local) {
        let dp = ctx.device;
        let mut rcc = dp
            .RCC
            .freeze(Config::hse(HSE_HZ.Hz()).sysclk(SYSCLK_HZ.Hz()));
        let gpioa = dp.GPIOA.split(&mut rcc);
        let gpiob = dp.GPIOB.split(&mut rcc);

        // PWM: TIM4 CH1 on PB6, duty 0 until the first command.
        let (_pwm, (c1, ..)) = dp.TIM4.pwm_hz(PWM_HZ.Hz(), &mut rcc);
        let mut pwm = c1.with(gpiob.pb6).erase();
        pwm.set_duty(0);
        pwm.enable();
        let dir = gpiob.pb12.into_push_pull_output().erase();
        // Encoder: A/B on TIM3 CH1/CH2 (PA6/PA7), internal pull-ups.
        let qei = Qei::new(
            dp.TIM3,
            (
                gpioa.pa6.into_alternate().internal_pull_up(true),
                gpioa.pa7.into_alternate().internal_pull_up(true),
            ),
            &mut rcc,
        );

        // The controller from the exported record, built and checked when
        // this firmware is compiled (a bad record fails the build): f32 only.
        let motor = match SignMagnitude::new(pwm, dir, SUPPLY_V) {
            Ok(bridge) => Some(Motor {
                channel: MotorChannel::new(bridge, QuadratureCount::start(Qei16(qei))),
                sph: coeffs::controller_sph_const::<DELAY_LINE>(),
                drive: coeffs::controller_drive_const(),
            }),
            Err(_) => {
                defmt::error!("bridge configuration refused");
                None
            }
        };

        // The periodic task: TIM9 at 10 kHz, an update every PERIOD_TICKS.
        let mut timer = dp.TIM9.counter::<TICK_CLOCK_HZ>(&mut rcc);
        if timer
            .start(PERIOD_TICKS.micros() * (1_000_000 / TICK_CLOCK_HZ))
            .is_err()
        {
            defmt::error!("TIM9 cannot run a {} tick period", PERIOD_TICKS);
        }
        timer.listen(Event::Update);
        defmt::info!(
            "sph template: Ts = {} ticks, supply {} V, delay line {} (record needs {})",
            PERIOD_TICKS,
            SUPPLY_V,
            DELAY_LINE,
            coeffs::CONTROLLER_DELAY_SAMPLES
        );
        (Shared {}, Local { motor, timer })
    }

    #[idle]
    fn idle(_: idle::Context) -> ! {
        loop {
            cortex_m::asm::wfi();
        }
    }

    /// One sample period: encoder → SP-H (from counts) → bridge.
    #[task(binds = TIM1_BRK_TIM9, priority = 1, local = [motor, timer, tick: u32 = 0])]
    fn control(ctx: control::Context) {
        let local = ctx.local;
        local.timer.clear_flags(Flag::Update);
        let Some(m) = local.motor.as_mut() else {
            return;
        };
        *local.tick = local.tick.wrapping_add(1);
        let reference = if (*local.tick / HOLD_PERIODS) % 2 == 1 {
            TARGET_COUNTS
        } else {
            0
        };
        let (sph, drive) = (&mut m.sph, &mut m.drive);
        let result = m.channel.step(|measured| {
            sph.step_counts(
                reference,
                0.0,
                measured,
                coeffs::CONTROLLER_RAD_PER_COUNT,
                drive,
            )
            .applied_v
        });
        if (*local.tick).is_multiple_of(PERIODS_PER_S) {
            match result {
                Ok(s) => defmt::info!(
                    "ref {} counts, at {} counts, {} V, d_hat {} V (faults {})",
                    reference,
                    s.measured_counts,
                    s.output_v,
                    m.sph.signals().disturbance_estimate_v,
                    m.sph.fault_status().count
                ),
                Err(ChannelError::Output(DriveError::NonFiniteVolts)) => {
                    defmt::warn!("non-finite command, bridge at 0 V")
                }
                // The timer's counter and the bridge cannot fail.
                Err(ChannelError::Encoder(e)) => match e {},
                Err(ChannelError::Output(DriveError::Pwm(e) | DriveError::Aux(e))) => match e {},
            }
        }
    }
}
