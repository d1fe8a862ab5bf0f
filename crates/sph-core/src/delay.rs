//! A fixed-capacity line of past inputs: the integer part of the
//! predictor's delay. No heap, no panics: reads outside the capacity give
//! zero, and the delays that need them are refused at construction (see
//! [`Predictor::new`](crate::Predictor::new)).
//!
//! Stored newest first and shifted on every push: for the few samples a
//! delay line holds (4 on the paper's robot) a shift is cheaper than a ring
//! buffer's index arithmetic, and every read is one indexed load.

use crate::real::Real;

/// The last `N` values pushed, newest first: `get(1)` is the previous
/// sample, `get(N)` the oldest held.
#[derive(Debug, Clone, Copy)]
pub struct DelayLine<T, const N: usize> {
    /// `buf[i] = x[k−1−i]`.
    buf: [T; N],
}

impl<T: Real, const N: usize> Default for DelayLine<T, N> {
    fn default() -> Self {
        Self::new()
    }
}

impl<T: Real, const N: usize> DelayLine<T, N> {
    /// Capacity in samples.
    pub const CAPACITY: usize = N;

    /// An all-zero line.
    pub const fn new() -> Self {
        DelayLine { buf: [T::ZERO; N] }
    }

    /// Fills every slot with `value` (V).
    pub fn fill(&mut self, value: T) {
        self.buf = [value; N];
    }

    /// `x[k−j]` for `1 ≤ j ≤ N`, where `x[k−1]` was pushed last; zero otherwise.
    #[inline]
    pub fn get(&self, j: usize) -> T {
        match j.checked_sub(1) {
            Some(i) => self.buf.get(i).copied().unwrap_or(T::ZERO),
            None => T::ZERO,
        }
    }

    /// `(x[k−n], x[k−n−1])` with `x[k] = newest` (not pushed yet), for
    /// `n + 1 ≤ N` (beyond the capacity the missing values read as zero).
    #[inline]
    pub fn pair(&self, n: usize, newest: T) -> (T, T) {
        match n.checked_sub(1) {
            None => (newest, self.buf.first().copied().unwrap_or(T::ZERO)),
            // The delays of the paper's robots (1 to 3 whole samples) read
            // at constant offsets: no index arithmetic, no bounds check.
            Some(0) => self.at(0),
            Some(1) => self.at(1),
            Some(2) => self.at(2),
            Some(i) => self.at(i),
        }
    }

    /// `(buf[i], buf[i + 1])`, zero where the line holds no value.
    #[inline]
    fn at(&self, i: usize) -> (T, T) {
        let v = |j: usize| self.buf.get(j).copied().unwrap_or(T::ZERO);
        (v(i), v(i + 1))
    }

    /// Pushes the newest value, dropping the oldest.
    #[inline]
    pub fn push(&mut self, value: T) {
        let mut carry = value;
        for slot in self.buf.iter_mut() {
            carry = core::mem::replace(slot, carry);
        }
    }

    /// True if every held value is finite.
    pub fn is_finite(&self) -> bool {
        self.probe() == T::ZERO
    }

    /// `0` if every held value is finite, NaN otherwise (no branch).
    #[inline]
    pub fn probe(&self) -> T {
        let mut s = T::ZERO;
        for v in &self.buf {
            s += *v;
        }
        s.probe()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn newest_first_and_bounded() {
        let mut d = DelayLine::<f64, 3>::new();
        for v in 1..=5 {
            d.push(v as f64);
        }
        assert_eq!([d.get(1), d.get(2), d.get(3)], [5.0, 4.0, 3.0]);
        assert_eq!(d.get(0), 0.0);
        assert_eq!(d.get(4), 0.0);
        assert_eq!(d.pair(0, 6.0), (6.0, 5.0));
        assert_eq!(d.pair(1, 6.0), (5.0, 4.0));
        assert_eq!(d.pair(2, 6.0), (4.0, 3.0));
        assert_eq!(d.pair(3, 6.0), (3.0, 0.0));
        assert_eq!(d.pair(9, 6.0), (0.0, 0.0));
        let one = DelayLine::<f64, 1>::new();
        assert_eq!(
            (one.pair(0, 6.0), one.pair(1, 6.0)),
            ((6.0, 0.0), (0.0, 0.0))
        );
        let mut z = DelayLine::<f64, 0>::new();
        z.push(1.0);
        assert_eq!((z.get(1), z.pair(0, 2.0)), (0.0, (2.0, 0.0)));
    }
}
