//! # sph on an STM32F411 "Black Pill": four motors, RTIC 2, 25 ms task
//!
//! Four DC motors (the wheels of the paper's Mecanum robot: FL, FR, BL,
//! BR) each under sph-core's SP-H (`SpH<f32, 4>`, `SmithConfig::paper_exact()`,
//! eq. 38 with `InBand::HoldLoadPulse`, ±8.7 V) on the paper's trapezoid move,
//! in one hardware task bound to TIM9's update interrupt at 40 Hz.
//!
//! - PWM: TIM4 CH1–CH4 at 20 kHz (PB6–PB9), one per motor, through
//!   sph-hal's [`SignMagnitude`] bridge with a direction pin (PB12–PB15),
//!   scaled by the 12 V motor supply ([`SUPPLY_V`]).
//! - Encoders: TIM1, TIM2, TIM3, TIM5 in encoder mode (×4), read each period through
//!   sph-hal's [`QuadratureCount`] (wraps extended to `i64` counts).
//! - Log: defmt over RTT (probe-rs), once a second: the worst task time in
//!   cycles, the ticks lost to overruns, and each motor's reference, count
//!   and voltage.
//! - Overruns: TIM9's update is one pending flag, so the ticks that fall
//!   while the task is held up merge into one late run. The task measures
//!   the time since its last run on the cycle counter and tells the robot
//!   how many ticks were lost ([`robot::Robot::tick`]): the reference and
//!   the controllers' models advance through them (`sph-sim`'s
//!   `faults.overrun_mode = "lost"`).
//!
//! Pins, flashing and why RTIC: see README.md.
#![no_std]
#![no_main]
#![deny(unsafe_code)]

mod counter;
mod robot;

use defmt_rtt as _;
use panic_probe as _;

use sph_hal::{QuadratureCount, SignMagnitude};

/// Motor supply (H-bridge VIN), V. Measure it (ADC) and call
/// `set_supply_v` on the bridges if it varies (a battery).
pub const SUPPLY_V: f32 = 12.0;
/// PWM frequency, Hz.
pub const PWM_HZ: u32 = 20_000;
/// Control rate, Hz (Ts = 25 ms).
pub const TICK_HZ: u32 = 40;
/// Counting rate of the tick timer TIM9, Hz (divides its 100 MHz clock).
pub const TICK_CLOCK_HZ: u32 = 10_000;
/// HSE crystal of the Black Pill, Hz.
pub const HSE_HZ: u32 = 25_000_000;
/// Core clock, Hz.
pub const SYSCLK_HZ: u32 = 100_000_000;
/// Core cycles per control tick.
pub const CYCLES_PER_TICK: u32 = SYSCLK_HZ / TICK_HZ;

#[rtic::app(device = stm32f4xx_hal::pac, peripherals = true)]
mod app {
    use super::*;
    use crate::counter::QeiCounter;
    use crate::robot::{Robot, WHEELS};
    use cortex_m::peripheral::DWT;
    use sph_hal::{ChannelError, DriveError, MotorChannel};
    use stm32f4xx_hal::gpio::{AnyPin, Output, PC13};
    use stm32f4xx_hal::pac::{TIM4, TIM9};
    use stm32f4xx_hal::prelude::*;
    use stm32f4xx_hal::qei::Qei;
    use stm32f4xx_hal::rcc::Config;
    use stm32f4xx_hal::timer::{Counter, ErasedChannel, Event, Flag};

    /// One motor's H-bridge: a TIM4 channel and a direction pin.
    pub type Bridge = SignMagnitude<ErasedChannel<TIM4>, AnyPin<Output>>;

    #[shared]
    struct Shared {}

    #[local]
    struct Local {
        /// `None` if the configuration was refused (outputs stay at 0).
        robot: Option<Robot<Bridge, QeiCounter>>,
        timer: Counter<TIM9, TICK_CLOCK_HZ>,
        led: PC13<Output>,
    }

    #[init]
    fn init(ctx: init::Context) -> (Shared, Local) {
        let dp = ctx.device;
        let mut cp = ctx.core;
        cp.DCB.enable_trace();
        cp.DWT.enable_cycle_counter();
        // Keep the debug port (RTT) alive while idle sleeps in WFI.
        dp.DBGMCU.cr().modify(|_, w| w.dbg_sleep().set_bit());

        let mut rcc = dp
            .RCC
            .freeze(Config::hse(HSE_HZ.Hz()).sysclk(SYSCLK_HZ.Hz()));
        let gpioa = dp.GPIOA.split(&mut rcc);
        let gpiob = dp.GPIOB.split(&mut rcc);
        let gpioc = dp.GPIOC.split(&mut rcc);
        let led = gpioc.pc13.into_push_pull_output();

        // PWM: TIM4 CH1–CH4 on PB6–PB9, duty 0 until the first command.
        let (_pwm, (c1, c2, c3, c4)) = dp.TIM4.pwm_hz(PWM_HZ.Hz(), &mut rcc);
        let mut pwm = [
            c1.with(gpiob.pb6).erase(),
            c2.with(gpiob.pb7).erase(),
            c3.with(gpiob.pb8).erase(),
            c4.with(gpiob.pb9).erase(),
        ];
        for p in &mut pwm {
            p.set_duty(0);
            p.enable();
        }
        let [p1, p2, p3, p4] = pwm;

        // Direction: PB12–PB15, low until the first command.
        let dir = [
            gpiob.pb12.into_push_pull_output().erase(),
            gpiob.pb13.into_push_pull_output().erase(),
            gpiob.pb14.into_push_pull_output().erase(),
            gpiob.pb15.into_push_pull_output().erase(),
        ];
        let [d1, d2, d3, d4] = dir;

        // Encoders: A/B on CH1/CH2 of TIM1 (PA8/PA9), TIM2 (PA15/PB3),
        // TIM3 (PA6/PA7), TIM5 (PA0/PA1); internal pull-ups for open-
        // collector Hall sensors.
        let e1 = QeiCounter::Tim1(Qei::new(
            dp.TIM1,
            (
                gpioa.pa8.into_alternate().internal_pull_up(true),
                gpioa.pa9.into_alternate().internal_pull_up(true),
            ),
            &mut rcc,
        ));
        let e2 = QeiCounter::Tim2(Qei::new(
            dp.TIM2,
            (
                gpioa.pa15.into_alternate().internal_pull_up(true),
                gpiob.pb3.into_alternate().internal_pull_up(true),
            ),
            &mut rcc,
        ));
        let e3 = QeiCounter::Tim3(Qei::new(
            dp.TIM3,
            (
                gpioa.pa6.into_alternate().internal_pull_up(true),
                gpioa.pa7.into_alternate().internal_pull_up(true),
            ),
            &mut rcc,
        ));
        let e4 = QeiCounter::Tim5(Qei::new(
            dp.TIM5,
            (
                gpioa.pa0.into_alternate().internal_pull_up(true),
                gpioa.pa1.into_alternate().internal_pull_up(true),
            ),
            &mut rcc,
        ));

        let channel = |pwm, dir, enc| {
            SignMagnitude::new(pwm, dir, SUPPLY_V)
                .map(|b| MotorChannel::new(b, QuadratureCount::start(enc)))
        };
        let robot = match (
            channel(p1, d1, e1),
            channel(p2, d2, e2),
            channel(p3, d3, e3),
            channel(p4, d4, e4),
        ) {
            (Ok(a), Ok(b), Ok(c), Ok(d)) => match Robot::new([a, b, c, d]) {
                Ok(r) => Some(r),
                Err(e) => {
                    defmt::error!(
                        "controller refused {=str} = {}: {=str}",
                        e.param,
                        e.value,
                        e.reason.as_str()
                    );
                    None
                }
            },
            _ => {
                defmt::error!("bridge configuration refused");
                None
            }
        };

        // The 25 ms task: TIM9 counting at 10 kHz (100 MHz / 10 000), an
        // update every 250 counts: exactly 25 ms.
        let mut timer = dp.TIM9.counter::<TICK_CLOCK_HZ>(&mut rcc);
        if timer.start((1000 / TICK_HZ).millis()).is_err() {
            defmt::error!("TIM9 cannot run at {} Hz", TICK_HZ);
        }
        timer.listen(Event::Update);
        defmt::info!(
            "sph board: 4 motors, {} Hz, PWM {} Hz, supply {} V",
            TICK_HZ,
            PWM_HZ,
            SUPPLY_V
        );
        (Shared {}, Local { robot, timer, led })
    }

    #[idle]
    fn idle(_: idle::Context) -> ! {
        loop {
            cortex_m::asm::wfi();
        }
    }

    /// The control period: all four motors, then once a second the log.
    #[task(binds = TIM1_BRK_TIM9, priority = 1,
           local = [robot, timer, led, tick: u32 = 0, worst_cycles: u32 = 0,
                    last_start: Option<u32> = None, lost_ticks: u32 = 0])]
    fn control(ctx: control::Context) {
        let local = ctx.local;
        local.timer.clear_flags(Flag::Update);
        let Some(robot) = local.robot.as_mut() else {
            // Refused configuration: blink fast, outputs stay at duty 0.
            local.led.toggle();
            return;
        };
        let start = DWT::cycle_count();
        // Ticks since the last run, to the nearest (the interrupt's latency
        // varies by far less than a period); the cycle counter wraps after
        // 42 s, so an overrun longer than that is seen modulo it.
        let lost = local.last_start.map_or(0, |last| {
            let ticks = (start.wrapping_sub(last) + CYCLES_PER_TICK / 2) / CYCLES_PER_TICK;
            ticks.saturating_sub(1)
        });
        *local.last_start = Some(start);
        *local.lost_ticks = local.lost_ticks.saturating_add(lost);
        let results = robot.tick(lost);
        let cycles = DWT::cycle_count().wrapping_sub(start);
        *local.worst_cycles = (*local.worst_cycles).max(cycles);
        *local.tick += 1;
        if (*local.tick).is_multiple_of(TICK_HZ) {
            local.led.toggle();
            defmt::info!(
                "t={}s worst={} cycles ({} us), {} ticks lost",
                *local.tick / TICK_HZ,
                *local.worst_cycles,
                *local.worst_cycles / (SYSCLK_HZ / 1_000_000),
                *local.lost_ticks
            );
            let faults = robot.faults();
            for (((name, r), result), fault) in WHEELS
                .iter()
                .zip(robot.references())
                .zip(&results)
                .zip(faults)
            {
                match result {
                    Ok(s) => defmt::info!(
                        "{}: ref {} counts, at {} counts, {} V (faults {})",
                        name,
                        r.counts,
                        s.measured_counts,
                        s.output_v,
                        fault.count
                    ),
                    Err(ChannelError::Output(DriveError::NonFiniteVolts)) => {
                        defmt::warn!("{}: non-finite command, bridge at 0 V", name)
                    }
                    // The board's counters and bridges cannot fail.
                    Err(ChannelError::Encoder(e)) => match *e {},
                    Err(ChannelError::Output(DriveError::Pwm(e) | DriveError::Aux(e))) => {
                        match *e {}
                    }
                }
            }
        }
    }
}
