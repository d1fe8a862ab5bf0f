//! The four encoder timers under one type, so that the four motors are one
//! array: sph-hal's `CountSource` implemented for the board's `Qei`s.
//!
//! TIM2 and TIM5 are 32-bit, TIM1 and TIM3 16-bit; all four are read as
//! their low 16 bits, which wrap exactly like a 16-bit counter, and
//! `QuadratureCount` extends them to `i64` (right while a motor turns less
//! than 32 768 counts per 25 ms period: 1.3 M counts/s).

use core::convert::Infallible;

use sph_hal::CountSource;
use stm32f4xx_hal::hal_02::Qei as _;
use stm32f4xx_hal::pac::{TIM1, TIM2, TIM3, TIM5};
use stm32f4xx_hal::qei::Qei;

/// One motor's encoder timer.
pub enum QeiCounter {
    /// TIM1 (16-bit), FL.
    Tim1(Qei<TIM1>),
    /// TIM2 (32-bit), FR.
    Tim2(Qei<TIM2>),
    /// TIM3 (16-bit), BL.
    Tim3(Qei<TIM3>),
    /// TIM5 (32-bit), BR.
    Tim5(Qei<TIM5>),
}

impl CountSource for QeiCounter {
    type Raw = u16;
    type Error = Infallible;

    #[inline]
    fn read_count(&mut self) -> Result<u16, Infallible> {
        Ok(match self {
            QeiCounter::Tim1(q) => q.count(),
            QeiCounter::Tim2(q) => q.count() as u16,
            QeiCounter::Tim3(q) => q.count(),
            QeiCounter::Tim5(q) => q.count() as u16,
        })
    }
}
