//! Quadrature counts from a wrapping hardware counter, extended to `i64`.
//!
//! sph has one count extender, sph-core's `CountTracker`; [`QuadratureCount`]
//! is its sph-hal form: the same arithmetic (its counts equal
//! `CountTracker`'s, tested) plus the counter's read (a register closure or
//! a fallible source) and the direction, which [`MotorChannel`](crate::MotorChannel)
//! needs. Use `QuadratureCount` with sph-hal's channel, `CountTracker` where
//! the firmware reads the counter itself.
//!
//! A timer in encoder mode (or any counter chip) gives a 16- or 32-bit
//! register that wraps. [`QuadratureCount`] reads it once per control
//! period and adds the wrapped difference to an `i64` count, the input of
//! sph-core's count-based step (`Scheme::step_counts(reference_counts,
//! reference_frac, measured_counts, rad_per_count, actuator)`), so the
//! position is exact over any distance.
//!
//! The difference of two readings is taken modulo 2ⁿ as a signed number,
//! so it is right as long as the counter moves less than half its range
//! between two reads: < 32 768 counts per period for a 16-bit counter
//! (1.3 M counts/s at 25 ms), < 2³¹ for a 32-bit one.

use core::convert::Infallible;

mod sealed {
    pub trait Sealed {}
    impl Sealed for u16 {}
    impl Sealed for u32 {}
}

/// A raw counter value that wraps at 2ⁿ: `u16` or `u32`.
pub trait WrappingCount: Copy + core::fmt::Debug + sealed::Sealed {
    /// `self − earlier` modulo 2ⁿ, as a signed count in `[−2ⁿ⁻¹, 2ⁿ⁻¹)`.
    fn wrapping_delta(self, earlier: Self) -> i64;
}

// The arithmetic of sph-core's `wrap_diff_u16` / `wrap_diff_u32` (the tests
// check that the extended counts equal `CountTracker`'s).
impl WrappingCount for u16 {
    #[inline]
    fn wrapping_delta(self, earlier: Self) -> i64 {
        self.wrapping_sub(earlier) as i16 as i64
    }
}

impl WrappingCount for u32 {
    #[inline]
    fn wrapping_delta(self, earlier: Self) -> i64 {
        self.wrapping_sub(earlier) as i32 as i64
    }
}

/// Something that reads a wrapping quadrature counter.
///
/// Implemented for every closure `FnMut() -> u16` or `FnMut() -> u32`
/// (infallible: a timer register), e.g. `|| tim3_counter()`; implement it
/// yourself for a fallible source such as a counter chip on SPI.
pub trait CountSource {
    /// Width of the counter: `u16` or `u32`.
    type Raw: WrappingCount;
    /// Error of one read.
    type Error;
    /// Reads the counter, counts (wrapping).
    ///
    /// # Errors
    /// The source's read error.
    fn read_count(&mut self) -> Result<Self::Raw, Self::Error>;
}

impl<F, R> CountSource for F
where
    F: FnMut() -> R,
    R: WrappingCount,
{
    type Raw = R;
    type Error = Infallible;
    #[inline]
    fn read_count(&mut self) -> Result<R, Infallible> {
        Ok(self())
    }
}

/// A wrapping counter extended to `i64` counts.
#[derive(Debug, Clone)]
pub struct QuadratureCount<S: CountSource> {
    source: S,
    last: S::Raw,
    counts: i64,
    reversed: bool,
}

impl<S: CountSource> QuadratureCount<S> {
    /// Starts at 0 counts at the counter's present reading.
    ///
    /// # Errors
    /// The source's read error.
    pub fn new(mut source: S) -> Result<Self, S::Error> {
        let last = source.read_count()?;
        Ok(QuadratureCount {
            source,
            last,
            counts: 0,
            reversed: false,
        })
    }

    /// Counts down when the counter counts up (an encoder mounted the other
    /// way round), from now on.
    pub fn reversed(mut self) -> Self {
        self.reversed = !self.reversed;
        self
    }

    /// Reads the counter and returns the extended count. Call it at least
    /// once per half counter range of motion (see the module docs).
    ///
    /// # Errors
    /// The source's read error; the count is unchanged then.
    #[inline]
    pub fn update(&mut self) -> Result<i64, S::Error> {
        let raw = self.source.read_count()?;
        let d = raw.wrapping_delta(self.last);
        self.last = raw;
        self.counts = self.counts.wrapping_add(if self.reversed { -d } else { d });
        Ok(self.counts)
    }

    /// The count at the last read, counts.
    pub const fn counts(&self) -> i64 {
        self.counts
    }

    /// Sets the count to `counts` (e.g. 0 at a homing switch); the next
    /// [`QuadratureCount::update`] adds the motion since the last read.
    pub fn set_counts(&mut self, counts: i64) {
        self.counts = counts;
    }

    /// Gives the source back.
    pub fn release(self) -> S {
        self.source
    }
}

impl<S: CountSource<Error = Infallible>> QuadratureCount<S> {
    /// [`QuadratureCount::new`] for an infallible source (a closure).
    pub fn start(source: S) -> Self {
        match Self::new(source) {
            Ok(q) => q,
            Err(e) => match e {},
        }
    }

    /// [`QuadratureCount::update`] for an infallible source: reads the
    /// counter and returns the extended count.
    #[inline]
    pub fn poll(&mut self) -> i64 {
        match self.update() {
            Ok(c) => c,
            Err(e) => match e {},
        }
    }
}
