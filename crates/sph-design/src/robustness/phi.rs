//! The continuous robustness test of eq. 23: Φ(ω) of each scheme, the
//! mismatch Δ(jω) of eq. 24, and the inertia mismatch of Fig. 7.

use num_complex::Complex64;
use serde::{Deserialize, Serialize};
use sph_core::h_gain;
use sph_core::{
    DsmcIsConfig, Error, Plant, Reason, SmithConfig, SpFConfig, SpImpactConfig, SpPidConfig,
};

use crate::linear::Result;

/// A log-spaced frequency grid, rad/s.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FrequencyGrid {
    /// Lowest frequency, rad/s (> 0).
    pub min_rad_s: f64,
    /// Highest frequency, rad/s.
    pub max_rad_s: f64,
    /// Number of points (≥ 2).
    pub points: usize,
}

impl Default for FrequencyGrid {
    /// 0.01–1000 rad/s, 4001 points (200 per decade).
    fn default() -> Self {
        FrequencyGrid {
            min_rad_s: 1e-2,
            max_rad_s: 1e3,
            points: 4001,
        }
    }
}

impl FrequencyGrid {
    /// The frequencies, rad/s.
    pub fn omegas(&self) -> Result<Vec<f64>> {
        if !(self.min_rad_s.is_finite() && self.min_rad_s > 0.0) {
            return Err(Error::new("min_rad_s", Reason::NotPositive, self.min_rad_s));
        }
        if !(self.max_rad_s.is_finite() && self.max_rad_s > self.min_rad_s) {
            return Err(Error::new("max_rad_s", Reason::OutOfRange, self.max_rad_s));
        }
        if self.points < 2 || self.points > 10_000_000 {
            return Err(Error::new("points", Reason::OutOfRange, self.points as f64));
        }
        let (a, b) = (self.min_rad_s.ln(), self.max_rad_s.ln());
        let n = self.points - 1;
        Ok((0..=n)
            .map(|i| (a + (b - a) * i as f64 / n as f64).exp())
            .collect())
    }
}

/// The plant with inertia `factor·J0` (A and B divided by `factor`), same delay.
pub fn inertia_mismatch(model: &Plant, factor: f64) -> Result<Plant> {
    if !(factor.is_finite() && factor > 0.0) {
        return Err(Error::new("factor", Reason::NotPositive, factor));
    }
    Ok(Plant::new(model.a / factor, model.b / factor, model.delay_s)?.with_encoder(model.encoder))
}

fn jw(omega: f64) -> Complex64 {
    Complex64::new(0.0, omega)
}

/// `Ĝ(s) = A/(s(s+B))`.
fn g_hat(p: &Plant, s: Complex64) -> Complex64 {
    p.a / (s * (s + p.b))
}

/// `Δ(jω)` of eq. 24 for the true `plant` against `model`.
pub fn delta(model: &Plant, plant: &Plant, omega_rad_s: f64) -> Complex64 {
    let s = jw(omega_rad_s);
    let ratio = g_hat(plant, s) / g_hat(model, s);
    ratio * (-s * (plant.delay_s - model.delay_s)).exp() - 1.0
}

/// `Kp + Kd·s/(1 + Tf·s)`.
fn pd(g: &sph_core::PdGains, s: Complex64) -> Complex64 {
    g.kp + g.kd * s / (1.0 + g.tf_s * s)
}

/// Φ(ω) of `scheme` (see the module table) with the design of `cfg`.
pub fn phi(scheme: &str, cfg: &SmithConfig, omega_rad_s: f64) -> Result<f64> {
    let m = &cfg.model;
    let s = jw(omega_rad_s);
    let g0 = g_hat(m, s);
    let c = pd(&cfg.gains, s);
    let v = match scheme {
        "sp" => (1.0 + c * g0).norm() / (c * g0).norm(),
        "sp-h" => {
            let k = h_gain(m, cfg.gains.kp, m.delay_s)?;
            let h = k * s / (1.0 + cfg.lambda_s * s);
            (1.0 + c * g0).norm() / ((c + h) * g0).norm()
        }
        "sp-pid" => {
            let p = SpPidConfig::exact(*m, cfg.ts_s)?.gains;
            let cp = p.kp + p.ki / s + p.kd * s / (1.0 + p.tf_s * s);
            (1.0 + cp * g0).norm() / (cp * g0).norm()
        }
        "sp-f" => {
            let f = SpFConfig::from_smith(cfg)?;
            let (num, den) = f.fr_minus_one(m.delay_s);
            let fr = 1.0 + eval(&num, s) / eval(&den, s);
            (1.0 + c * g0).norm() / (c * fr * g0).norm()
        }
        "sp-impact" => {
            let f = SpImpactConfig::from_smith(cfg)?;
            let (num, den) = f.w(m.delay_s);
            1.0 / (eval(&num, s) / eval(&den, s)).norm()
        }
        "dsmc-is" => phi_dsmc_is(&DsmcIsConfig::from_smith(cfg)?, omega_rad_s)?,
        _ => return Err(Error::new("scheme", Reason::OutOfRange, f64::NAN)),
    };
    if v.is_finite() {
        Ok(v)
    } else {
        Err(Error::new("omega_rad_s", Reason::OutOfRange, omega_rad_s))
    }
}

/// Φ(ω) of DSMC-IS with configuration `d`, in its linear regime: the
/// sliding-mode controller is then the feedback `C_x(s) = c_e + g·λ1 +
/// g·λ0/s + (g − c_w)·s` on the prediction x (`g = K_D/δ`, `c_e = λ0/A0`,
/// `c_w = (B0 − λ1)/A0`), the inner PD `H_PD` acts on the model error, so
/// as for SP-H `Φ = |1 + C_x Ĝ0| / |(C_x + H_PD) Ĝ0|`.
pub fn phi_dsmc_is(d: &DsmcIsConfig, omega_rad_s: f64) -> Result<f64> {
    let m = &d.model;
    let s = jw(omega_rad_s);
    let g0 = g_hat(m, s);
    let g = d.switching_gain_v / d.boundary_rad_s;
    let c_e = d.lambda0_per_s2 / m.a;
    let c_w = (m.b - d.lambda1_per_s) / m.a;
    let cx = c_e + g * d.lambda1_per_s + g * d.lambda0_per_s2 / s + (g - c_w) * s;
    let h = pd(&d.compensator, s);
    let v = (1.0 + cx * g0).norm() / ((cx + h) * g0).norm();
    if v.is_finite() {
        Ok(v)
    } else {
        Err(Error::new("omega_rad_s", Reason::OutOfRange, omega_rad_s))
    }
}

/// A polynomial in s, ascending powers.
fn eval(p: &[f64; 4], s: Complex64) -> Complex64 {
    p.iter()
        .rev()
        .fold(Complex64::new(0.0, 0.0), |acc, c| acc * s + c)
}
