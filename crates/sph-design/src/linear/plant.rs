//! The plant `θ(s) = A/(s(s+B))` in continuous time, advanced in closed
//! form under an input `u0 + ρ·t` (see the module table in [`super`]).

/// One encoder pulse at the motor shaft, rad (4 pulses per turn).
pub const PULSE_RAD: f64 = core::f64::consts::FRAC_PI_2;

/// `g_k(x) = Σ_j (−x)^j/(j+k)!` for `k = 1, 2, 3`, accurate for all `x ≥ 0`.
fn g(k: u32, x: f64) -> f64 {
    if x < 1.0 {
        // 24 terms: truncation < 1/27! for x < 1.
        let mut fact = 1.0;
        for i in 1..=k {
            fact *= i as f64;
        }
        let mut term = 1.0 / fact;
        let mut sum = 0.0;
        for j in 0..24 {
            sum += term;
            term *= -x / (j as f64 + k as f64 + 1.0);
        }
        sum
    } else {
        let em = (-x).exp_m1(); // e^(−x) − 1
        match k {
            1 => -em / x,
            2 => (x + em) / (x * x),
            _ => (x * x / 2.0 - x - em) / (x * x * x),
        }
    }
}

/// The plant `A/(s(s+B))` in continuous time: angle (rad) and velocity (rad/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExactPlant {
    /// Gain A, rad/(V·s²).
    pub a: f64,
    /// Pole B, 1/s.
    pub b: f64,
    /// Angle θ, rad.
    pub theta_rad: f64,
    /// Velocity ω, rad/s.
    pub omega_rad_s: f64,
}

impl ExactPlant {
    /// At rest at θ = 0.
    pub fn new(a: f64, b: f64) -> Self {
        ExactPlant {
            a,
            b,
            theta_rad: 0.0,
            omega_rad_s: 0.0,
        }
    }

    /// The state after `tau_s` (≥ 0) under the input `u0_v + rho_v_s·t`.
    pub fn peek(&self, tau_s: f64, u0_v: f64, rho_v_s: f64) -> (f64, f64) {
        self.peek_over(&Interval::new(self.b, tau_s), u0_v, rho_v_s)
    }

    /// Advances by `tau_s` under the input `u0_v + rho_v_s·t`.
    pub fn advance(&mut self, tau_s: f64, u0_v: f64, rho_v_s: f64) {
        self.advance_over(&Interval::new(self.b, tau_s), u0_v, rho_v_s);
    }

    /// As [`peek`](Self::peek) over an interval whose closed forms are
    /// already evaluated (for this plant's B).
    #[inline]
    pub(crate) fn peek_over(&self, iv: &Interval, u0_v: f64, rho_v_s: f64) -> (f64, f64) {
        if iv.tau_s <= 0.0 {
            return (self.theta_rad, self.omega_rad_s);
        }
        let w = iv.decay * self.omega_rad_s + self.a * (u0_v * iv.e1 + rho_v_s * iv.e2);
        let th =
            self.theta_rad + iv.e1 * self.omega_rad_s + self.a * (u0_v * iv.e2 + rho_v_s * iv.e3);
        (th, w)
    }

    /// As [`advance`](Self::advance) over an evaluated interval.
    #[inline]
    pub(crate) fn advance_over(&mut self, iv: &Interval, u0_v: f64, rho_v_s: f64) {
        let (th, w) = self.peek_over(iv, u0_v, rho_v_s);
        self.theta_rad = th;
        self.omega_rad_s = w;
    }
}

/// The closed forms of one interval `τ` for a pole B: `e1, e2, e3` and
/// `e^(−Bτ)`, which depend on `τ` and B only.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Interval {
    tau_s: f64,
    e1: f64,
    e2: f64,
    e3: f64,
    decay: f64,
}

impl Interval {
    /// Evaluates the closed forms for `tau_s` (s) and the pole `b` (1/s).
    pub(crate) fn new(b: f64, tau_s: f64) -> Self {
        let x = b * tau_s;
        Interval {
            tau_s,
            e1: tau_s * g(1, x),
            e2: tau_s * tau_s * g(2, x),
            e3: tau_s * tau_s * tau_s * g(3, x),
            decay: (-x).exp(),
        }
    }
}

/// Evaluated intervals of one run, for a pole B: the loop advances the
/// plant over the same few interval lengths sample after sample (the
/// offset of the delayed switch inside a sample is fixed, and so are the
/// points of the metrics grid), so each is evaluated once. Direct-mapped on
/// the bits of `τ`; a hit returns exactly what [`Interval::new`] would.
pub(crate) struct IntervalCache {
    b: f64,
    slots: [Option<Interval>; 64],
}

impl IntervalCache {
    /// An empty cache for the pole `b` (1/s).
    pub(crate) fn new(b: f64) -> Self {
        IntervalCache {
            b,
            slots: [None; 64],
        }
    }

    /// The interval of `tau_s`, evaluated once.
    #[inline]
    pub(crate) fn get(&mut self, tau_s: f64) -> Interval {
        let bits = tau_s.to_bits();
        // Fibonacci hashing of the bits: the top 6 bits of the product.
        let slot = (bits.wrapping_mul(0x9E37_79B9_7F4A_7C15) >> 58) as usize;
        match self.slots.get_mut(slot) {
            Some(Some(iv)) if iv.tau_s.to_bits() == bits => *iv,
            Some(entry) => {
                let iv = Interval::new(self.b, tau_s);
                *entry = Some(iv);
                iv
            }
            None => Interval::new(self.b, tau_s),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix4, Vector4};

    /// Independent truth: the matrix exponential of `[θ, ω, u, ρ]` with
    /// `u̇ = ρ`.
    fn expm(a: f64, b: f64, tau: f64, x: [f64; 2], u0: f64, rho: f64) -> [f64; 2] {
        #[rustfmt::skip]
        let m = Matrix4::new(
            0.0, 1.0, 0.0, 0.0,
            0.0, -b, a, 0.0,
            0.0, 0.0, 0.0, 1.0,
            0.0, 0.0, 0.0, 0.0,
        ) * tau;
        let y = m.exp() * Vector4::new(x[0], x[1], u0, rho);
        [y[0], y[1]]
    }

    #[test]
    fn closed_forms_match_the_matrix_exponential() {
        for &(a, b) in &[
            (1631.32, 19.97),
            (407.83, 4.9925),
            (500.0, 0.0),
            (100.0, 300.0),
        ] {
            for &tau in &[1e-6, 0.001, 0.0039, 0.025, 0.3] {
                let mut p = ExactPlant::new(a, b);
                p.theta_rad = 0.7;
                p.omega_rad_s = -3.0;
                let (th, w) = p.peek(tau, 1.3, -2.1);
                let t = expm(a, b, tau, [0.7, -3.0], 1.3, -2.1);
                let rel = |x: f64, y: f64| (x - y).abs() / y.abs().max(1e-3);
                assert!(
                    rel(th, t[0]) < 1e-12,
                    "a={a} b={b} tau={tau}: {th} {}",
                    t[0]
                );
                assert!(rel(w, t[1]) < 1e-12, "a={a} b={b} tau={tau}: {w} {}", t[1]);
            }
        }
    }

    #[test]
    fn the_cache_returns_what_it_would_compute() {
        let mut c = IntervalCache::new(19.97);
        for _ in 0..3 {
            for k in 0..200 {
                let tau = 1e-4 * k as f64 + 1e-7;
                assert_eq!(c.get(tau), Interval::new(19.97, tau));
            }
        }
    }

    #[test]
    fn series_and_closed_form_agree_at_the_switch() {
        for k in 1..=3 {
            let lo = g(k, 1.0 - 1e-12);
            let hi = g(k, 1.0 + 1e-12);
            assert!((lo - hi).abs() < 1e-11, "g{k}: {lo} {hi}");
        }
    }
}
