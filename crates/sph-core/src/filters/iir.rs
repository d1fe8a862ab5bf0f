//! Fixed-order IIR filters without heap, and their Tustin design from
//! `s`-domain rational functions of order ≤ 3. Used by the comparison
//! schemes ([`SpF`](crate::SpF), [`SpImpact`](crate::SpImpact)).
//!
//! Design is done in `f64` at construction; the run-time filter only
//! multiplies and adds in `T`.
//!
//! **DC slope.** A filter `F(s) = s·R(s)` acting on a signal that ramps (the
//! model error `m` under a constant disturbance) is run as
//! `F(z)/(1 − z⁻¹)` on the signal's increment: [`tustin_over_difference`]
//! builds that quotient exactly (the `(1 − z⁻¹)` factor of every `s^i`,
//! `i ≥ 1`, is removed symbolically, not by numerical deflation). Tustin keeps
//! `dF(z)/dz|₁ = F'(0)/Ts`, so the zero-offset conditions derived in `s`
//! (`F(0) = 0`, `F'(0) = k`) hold in `z` to rounding (docs/comparison-schemes.md).

use crate::error::{finite, positive, rt, Error, Reason, Result};
use crate::real::Real;

/// Largest order the IIR designs accept.
pub const IIR_MAX_ORDER: usize = 3;

/// A polynomial in `z⁻¹` (or in `s`), ascending powers, order ≤ 3.
pub type Poly = [f64; IIR_MAX_ORDER + 1];

fn mul(a: &Poly, b: &Poly) -> Poly {
    let mut r = [0.0; IIR_MAX_ORDER + 1];
    for (i, ai) in a.iter().enumerate() {
        for (j, bj) in b.iter().enumerate() {
            if let Some(slot) = r.get_mut(i + j) {
                *slot += ai * bj;
            }
        }
    }
    r
}

/// `(1 − z⁻¹)^i·(1 + z⁻¹)^j`, `i + j ≤ 3`.
fn basis(i: usize, j: usize) -> Poly {
    let mut p: Poly = [1.0, 0.0, 0.0, 0.0];
    for _ in 0..i {
        p = mul(&p, &[1.0, -1.0, 0.0, 0.0]);
    }
    for _ in 0..j {
        p = mul(&p, &[1.0, 1.0, 0.0, 0.0]);
    }
    p
}

/// Order of the rational function `num/den` (ascending powers of `s`):
/// the larger of the two degrees.
fn order(num: &Poly, den: &Poly) -> usize {
    let deg = |p: &Poly| p.iter().rposition(|c| *c != 0.0).unwrap_or(0);
    deg(num).max(deg(den))
}

fn check(num: &Poly, den: &Poly) -> Result<()> {
    for c in num {
        finite("num", *c)?;
    }
    for c in den {
        finite("den", *c)?;
    }
    // Continuous stability for order ≤ 3 (Routh–Hurwitz on den, ascending):
    // all coefficients of the same sign, and d1·d2 > d0·d3 for a cubic.
    let deg = |p: &Poly| p.iter().rposition(|c| *c != 0.0).unwrap_or(0);
    if deg(num) > deg(den) {
        return Err(Error::new("num", Reason::OutOfRange, num[deg(num)]));
    }
    let n = deg(den);
    let d = den;
    let same_sign =
        d.iter().take(n + 1).all(|c| *c > 0.0) || d.iter().take(n + 1).all(|c| *c < 0.0);
    if !same_sign || (n == 3 && d[1] * d[2] <= d[0] * d[3]) {
        return Err(Error::new("den", Reason::Unstable, d[0]));
    }
    Ok(())
}

fn normalise(b: Poly, a: Poly) -> Result<(Poly, Poly)> {
    let a0 = a[0];
    if a0 == 0.0 || !a0.is_finite() {
        return Err(Error::new("den", Reason::OutOfRange, a0));
    }
    let mut bn = [0.0; 4];
    let mut an = [0.0; 4];
    for i in 0..4 {
        bn[i] = b[i] / a0;
        an[i] = a[i] / a0;
    }
    Ok((bn, an))
}

/// Tustin `s = (2/Ts)(1 − z⁻¹)/(1 + z⁻¹)` of `num(s)/den(s)` (ascending
/// powers of `s`, proper, stable denominator). Returns `(b, a)` in ascending
/// powers of `z⁻¹` with `a[0] = 1`.
pub fn tustin(num: &Poly, den: &Poly, ts_s: f64) -> Result<(Poly, Poly)> {
    let ts = positive("ts_s", ts_s)?;
    check(num, den)?;
    let n = order(num, den);
    let c = 2.0 / ts;
    let mut b = [0.0; 4];
    let mut a = [0.0; 4];
    let mut ci = 1.0;
    for i in 0..=n {
        let p = basis(i, n - i);
        for k in 0..4 {
            b[k] += num[i] * ci * p[k];
            a[k] += den[i] * ci * p[k];
        }
        ci *= c;
    }
    normalise(b, a)
}

/// Tustin of `num(s)/den(s)` divided by `(1 − z⁻¹)`, for `num(0) = 0`
/// (a filter with a zero at `s = 0`, to be driven by increments). The
/// factor is removed exactly: `s^i ↦ c^i (1 − z⁻¹)^(i−1) (1 + z⁻¹)^(n−i)`.
pub fn tustin_over_difference(num: &Poly, den: &Poly, ts_s: f64) -> Result<(Poly, Poly)> {
    let ts = positive("ts_s", ts_s)?;
    check(num, den)?;
    if num[0] != 0.0 {
        return Err(Error::new("num0", Reason::OutOfRange, num[0]));
    }
    let n = order(num, den);
    let c = 2.0 / ts;
    let mut b = [0.0; 4];
    let mut a = [0.0; 4];
    let mut ci = 1.0;
    for i in 0..=n {
        let pa = basis(i, n - i);
        for k in 0..4 {
            a[k] += den[i] * ci * pa[k];
        }
        if i >= 1 {
            let pb = basis(i - 1, n - i);
            for k in 0..4 {
                b[k] += num[i] * ci * pb[k];
            }
        }
        ci *= c;
    }
    normalise(b, a)
}

/// `p(z⁻¹)` at `z = 1`.
pub(crate) fn at_one(p: &Poly) -> f64 {
    p.iter().sum()
}

/// `d p/dz` at `z = 1` for `p` in ascending powers of `z⁻¹`: `−Σ i·p_i`.
#[cfg(test)]
pub(crate) fn slope_at_one(p: &Poly) -> f64 {
    -p.iter().enumerate().map(|(i, c)| i as f64 * c).sum::<f64>()
}

/// Run-time coefficients of a third-order (or lower) IIR
/// `(b0 + … + b3 z⁻³)/(1 + a1 z⁻¹ + … + a3 z⁻³)`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Iir3Coeffs<T> {
    /// `b0 … b3`.
    pub b: [T; 4],
    /// `a0 … a3` (`a0 = 1`).
    pub a: [T; 4],
}

impl<T: Real> Iir3Coeffs<T> {
    /// From discrete design coefficients (host; `a[0]` must be 1).
    pub fn of_f64(b: Poly, a: Poly) -> Result<Self> {
        for c in b.iter().chain(a.iter()) {
            finite("coefficient", *c)?;
        }
        if a[0] != 1.0 {
            return Err(Error::new("a0", Reason::OutOfRange, a[0]));
        }
        Ok(Iir3Coeffs {
            b: b.map(T::of),
            a: a.map(T::of),
        })
    }

    /// Checks a record built elsewhere: finite, `a0 = 1`.
    pub(crate) fn check(&self) -> Result<()> {
        for c in self.b.iter().chain(self.a.iter()) {
            rt::finite("coefficient", *c)?;
        }
        if self.a[0] != T::ONE {
            return Err(Error::new("a0", Reason::OutOfRange, self.a[0].to_f64()));
        }
        Ok(())
    }
}

/// A third-order (or lower) IIR `(b0 + … + b3 z⁻³)/(1 + a1 z⁻¹ + … + a3 z⁻³)`,
/// transposed direct form II.
#[derive(Debug, Clone, Copy)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Iir3<T> {
    b: [T; 4],
    a: [T; 4],
    s: [T; 3],
}

impl<T: Real> Iir3<T> {
    /// From discrete coefficients (host; `a[0]` must be 1).
    pub fn new(b: Poly, a: Poly) -> Result<Self> {
        Self::from_coeffs(Iir3Coeffs::of_f64(b, a)?)
    }

    /// From run-time coefficients (checked: finite, `a0 = 1`).
    pub fn from_coeffs(c: Iir3Coeffs<T>) -> Result<Self> {
        c.check()?;
        Ok(Iir3 {
            b: c.b,
            a: c.a,
            s: [T::ZERO; 3],
        })
    }

    /// The run-time coefficients.
    pub fn coeffs(&self) -> Iir3Coeffs<T> {
        Iir3Coeffs {
            b: self.b,
            a: self.a,
        }
    }

    /// The coefficients `(b, a)` in `f64` (exact: the design values for `T = f64`).
    pub fn coefficients(&self) -> (Poly, Poly) {
        (self.b.map(T::to_f64), self.a.map(T::to_f64))
    }

    /// The direct feed-through `b0`.
    pub fn feedthrough(&self) -> T {
        self.b[0]
    }

    /// Output for input `x` (units of the filter), one sample.
    #[inline]
    pub fn update(&mut self, x: T) -> T {
        let y = self.b[0] * x + self.s[0];
        self.s[0] = self.b[1] * x - self.a[1] * y + self.s[1];
        self.s[1] = self.b[2] * x - self.a[2] * y + self.s[2];
        self.s[2] = self.b[3] * x - self.a[3] * y;
        y
    }

    /// The output the next [`update`](Self::update) gives for input 0
    /// (the state's contribution), without advancing.
    #[inline]
    pub fn pending(&self) -> T {
        self.s[0]
    }

    /// `G(z = 1)`, in `f64`.
    pub fn dc_gain(&self) -> f64 {
        let (b, a) = self.coefficients();
        at_one(&b) / at_one(&a)
    }

    /// Zero state.
    pub fn reset(&mut self) {
        self.s = [T::ZERO; 3];
    }

    /// True if the state is finite.
    pub fn is_finite(&self) -> bool {
        self.probe() == T::ZERO
    }

    /// `0` if every state is finite, NaN otherwise (no branch).
    #[inline]
    pub fn probe(&self) -> T {
        (self.s[0] + self.s[1] + self.s[2]).probe()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tustin_matches_biquad_for_second_order() {
        let ts = 0.025;
        let num = [1.0, 0.3, 0.0, 0.0];
        let den = [1.0, 0.1, 0.0025, 0.0];
        let (b, a) = tustin(&num, &den, ts).unwrap();
        let mut f = Iir3::<f64>::new(b, a).unwrap();
        let mut g =
            crate::filters::biquad::Biquad::<f64>::tustin([0.0, 0.3, 1.0], [0.0025, 0.1, 1.0], ts)
                .unwrap();
        for k in 0..100 {
            let x = (k as f64 * 0.37).sin();
            assert!((f.update(x) - g.update(x)).abs() < 1e-12);
        }
        assert!((f.dc_gain() - 1.0).abs() < 1e-14);
    }

    #[test]
    fn over_difference_equals_tustin_times_accumulator() {
        // F(s) = s(2 + s)/(1 + 0.1 s)^2 ... driven by increments must equal
        // Tustin(F) driven by the accumulated signal.
        let ts = 0.02;
        let num = [0.0, 2.0, 1.0, 0.0];
        let den = [1.0, 0.3, 0.03, 0.001];
        let (b1, a1) = tustin(&num, &den, ts).unwrap();
        let (b2, a2) = tustin_over_difference(&num, &den, ts).unwrap();
        let mut f = Iir3::<f64>::new(b1, a1).unwrap();
        let mut g = Iir3::<f64>::new(b2, a2).unwrap();
        let mut acc = 0.0;
        for k in 0..200 {
            let dx = (k as f64 * 0.21).cos();
            acc += dx;
            let (yf, yg) = (f.update(acc), g.update(dx));
            assert!(
                (yf - yg).abs() < 1e-9 * (1.0 + yf.abs()),
                "k={k}: {yf} {yg}"
            );
        }
        // DC slope kept: (F/(1−z⁻¹))(1) = F'(0)/Ts.
        assert!((g.dc_gain() - 2.0 / ts).abs() < 1e-9);
    }

    #[test]
    fn refuses_unstable_or_improper_input() {
        assert!(tustin(&[1.0, 0.0, 0.0, 0.0], &[1.0, -0.1, 0.0, 0.0], 0.01).is_err());
        assert!(tustin(&[1.0, 0.0, 0.0, 0.0], &[1.0, 1.0, 1.0, 5.0], 0.01).is_err());
        assert!(
            tustin_over_difference(&[1.0, 1.0, 0.0, 0.0], &[1.0, 1.0, 0.0, 0.0], 0.01).is_err()
        );
        assert!(tustin(&[f64::NAN, 0.0, 0.0, 0.0], &[1.0, 1.0, 0.0, 0.0], 0.01).is_err());
    }
}
