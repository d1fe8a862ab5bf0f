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
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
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

    /// As [`push`](Self::push) for a reader of at most `n` samples back:
    /// a long line (more than `WHOLE_LINE_MAX` = 16 slots: the Python
    /// bindings' holds 512) shifts its `n` newest values only, so a push
    /// costs `n` moves, not `N`; the values beyond them are left as they
    /// were and no longer read as `x[k−j]`. Short lines (the firmware's,
    /// the simulators') shift whole, with the same code as `push`.
    #[inline]
    pub fn push_newest(&mut self, value: T, n: usize) {
        if N <= WHOLE_LINE_MAX {
            return self.push(value);
        }
        if let Some(newest) = self.buf.get_mut(..n.min(N)) {
            let mut carry = value;
            for slot in newest.iter_mut() {
                carry = core::mem::replace(slot, carry);
            }
        }
    }

    /// As [`probe`](Self::probe) over the `n` newest values only (`get(1)`
    /// to `get(n)`): the ones a reader of at most `n` samples back still
    /// uses. Lines of at most `WHOLE_LINE_MAX` = 16 slots are probed whole
    /// (a fixed sum, as cheap); longer ones cost `n` reads, not `N`.
    #[inline]
    pub fn probe_newest(&self, n: usize) -> T {
        if N <= WHOLE_LINE_MAX {
            return self.probe();
        }
        let mut s = T::ZERO;
        for v in self.buf.get(..n.min(N)).unwrap_or(&[]) {
            s += *v;
        }
        s.probe()
    }
}

/// Capacity up to which [`DelayLine::push_newest`] and
/// [`DelayLine::probe_newest`] work on the whole line.
pub(crate) const WHOLE_LINE_MAX: usize = 16;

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

    #[test]
    fn push_newest_keeps_the_newest_values() {
        let mut long = DelayLine::<f64, 64>::new();
        let mut whole = DelayLine::<f64, 64>::new();
        for k in 0..200 {
            long.push_newest(k as f64, 3);
            whole.push(k as f64);
            for j in 1..=3 {
                assert_eq!(long.get(j), whole.get(j), "{k} {j}");
            }
            assert_eq!(long.pair(2, 0.5), whole.pair(2, 0.5));
            assert_eq!(long.probe_newest(3), 0.0);
        }
        // A short line shifts whole, whatever n.
        let mut short = DelayLine::<f64, 8>::new();
        for k in 0..20 {
            short.push_newest(k as f64, 1);
        }
        assert_eq!(short.get(8), 12.0);
    }

    #[test]
    fn probe_newest_sees_the_newest_values() {
        let mut d = DelayLine::<f64, 64>::new();
        d.push(f64::NAN);
        for v in 1..=3 {
            d.push(v as f64);
        }
        // The NaN is 4 samples back: seen by a reader of 4, not of 3.
        assert!(d.probe_newest(4).is_nan());
        assert_eq!(d.probe_newest(3), 0.0);
        assert!(d.probe().is_nan());
        // Against the definition, however far back the NaN sits.
        for pushes in 20..70 {
            for nan_at in 1..=20 {
                let mut d = DelayLine::<f64, 20>::new();
                for k in 0..pushes {
                    d.push(if pushes - k == nan_at {
                        f64::NAN
                    } else {
                        k as f64
                    });
                }
                for n in 0..=25 {
                    let expect = (1..=n).any(|j| d.get(j).is_nan());
                    assert_eq!(d.probe_newest(n).is_nan(), expect, "{pushes} {nan_at} {n}");
                }
            }
        }
        // A short line is probed whole.
        let mut s = DelayLine::<f64, 8>::new();
        s.push(f64::INFINITY);
        s.push(1.0);
        assert!(s.probe_newest(1).is_nan());
    }
}
