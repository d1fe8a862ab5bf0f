//! A fixed-capacity ring buffer of past inputs: the integer part of the
//! predictor's delay. No heap, no panics: reads outside the capacity are
//! refused at construction (see [`crate::predictor::Predictor::new`]).

use crate::real::Real;

/// The last `N` values pushed, newest first: `get(1)` is the previous
/// sample, `get(N)` the oldest held.
#[derive(Debug, Clone, Copy)]
pub struct DelayLine<T, const N: usize> {
    buf: [T; N],
    head: usize,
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
        DelayLine {
            buf: [T::ZERO; N],
            head: 0,
        }
    }

    /// Fills every slot with `value` (V).
    pub fn fill(&mut self, value: T) {
        self.buf = [value; N];
    }

    /// `x[k−j]` for `1 ≤ j ≤ N`, where `x[k−1]` was pushed last; zero otherwise.
    #[inline]
    pub fn get(&self, j: usize) -> T {
        if j == 0 || j > N {
            return T::ZERO;
        }
        // head points at the slot of the most recent value.
        let idx = (self.head + N - (j - 1)) % N;
        self.buf.get(idx).copied().unwrap_or(T::ZERO)
    }

    /// Pushes the newest value, dropping the oldest.
    #[inline]
    pub fn push(&mut self, value: T) {
        if N == 0 {
            return;
        }
        self.head = (self.head + 1) % N;
        if let Some(slot) = self.buf.get_mut(self.head) {
            *slot = value;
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

    /// As [`probe`](Self::probe) over the `n` newest values only (`get(1)`
    /// to `get(n)`): the ones a reader of at most `n` samples back still
    /// uses. Lines of at most [`WHOLE_PROBE_MAX`] slots are probed whole
    /// (a fixed sum, as cheap); longer ones cost `n` reads, not `N`.
    #[inline]
    pub fn probe_newest(&self, n: usize) -> T {
        if N <= WHOLE_PROBE_MAX {
            return self.probe();
        }
        // The newest values are at head, head − 1, ..., 0, then N − 1, ...
        let mut s = T::ZERO;
        let mut idx = self.head;
        for _ in 0..n.min(N) {
            s += self.buf.get(idx).copied().unwrap_or(T::ZERO);
            idx = if idx == 0 { N - 1 } else { idx - 1 };
        }
        s.probe()
    }
}

/// Capacity up to which [`DelayLine::probe_newest`] sums the whole line.
pub const WHOLE_PROBE_MAX: usize = 16;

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
        let mut z = DelayLine::<f64, 0>::new();
        z.push(1.0);
        assert_eq!(z.get(1), 0.0);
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
        // Against the definition, wherever the head is and however far back
        // the NaN sits.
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
