//! Tuning rules: C(s) from two closed-loop poles (eq. 27–28), `k` of H(s)
//! (eq. 36), and the PID of sp-pid by pole placement
//! (docs/comparison-schemes.md).

use crate::error::{finite, positive, Error, Reason, Result};
use crate::filters::controller::PdGains;
use crate::plant::Plant;

/// Two desired closed-loop poles, 1/s.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Poles {
    /// Two real poles `p1, p2 < 0`.
    Real(f64, f64),
    /// A complex pair `re ± j·im`, `re < 0`.
    Complex {
        /// Real part, 1/s (< 0).
        re: f64,
        /// Imaginary part, rad/s.
        im: f64,
    },
}

impl Poles {
    /// The paper's default: the double pole at `−B0/2` (critically damped,
    /// `Kd = 0`, a P controller).
    pub fn paper_default(plant: &Plant) -> Self {
        Poles::Real(-plant.b / 2.0, -plant.b / 2.0)
    }

    /// `(p1 + p2, p1·p2)`, validated: both poles strictly in the left half-plane.
    pub fn sum_product(&self) -> Result<(f64, f64)> {
        match *self {
            Poles::Real(p1, p2) => {
                for (name, p) in [("p1", p1), ("p2", p2)] {
                    finite(name, p)?;
                    if p >= 0.0 {
                        return Err(Error::new(name, Reason::Unstable, p));
                    }
                }
                Ok((p1 + p2, p1 * p2))
            }
            Poles::Complex { re, im } => {
                finite("im", im)?;
                finite("re", re)?;
                if re >= 0.0 {
                    return Err(Error::new("re", Reason::Unstable, re));
                }
                Ok((2.0 * re, re * re + im * im))
            }
        }
    }
}

/// Eq. 28: `Kp = p1·p2/A0`, `Kd = −(p1 + p2 + B0)/A0` for the loop
/// `s² + (B0 + A0·Kd)s + A0·Kp` (eq. 27). `tf_s` is the derivative filter's
/// time constant (ignored when `Kd = 0`).
pub fn pd_from_poles(model: &Plant, poles: Poles, tf_s: f64) -> Result<PdGains> {
    let (sum, prod) = poles.sum_product()?;
    let kp = prod / model.a;
    let kd = -(sum + model.b) / model.a;
    // Round-off of the double pole at −B/2 leaves |Kd| ~ 1e-19: call it zero.
    let kd = if kd.abs() < 1e-12 * kp.abs() { 0.0 } else { kd };
    Ok(PdGains { kp, kd, tf_s })
}

/// Eq. 36: `k = Kp·L0 + B0/A0`, V·s/rad, with `L0` the delay the model
/// really implements.
pub fn h_gain(model: &Plant, kp: f64, model_delay_s: f64) -> Result<f64> {
    positive("kp", kp)?;
    Ok(kp * model_delay_s + model.b / model.a)
}

/// Disturbance-estimate scale: in steady state under a constant input
/// disturbance d, SP-H's H output is `h = d·(1 + Kp·A·L/B)` (model values),
/// so `d̂ = h / (1 + Kp·A·L/B)`. Returns `1/(1 + Kp·A·L/B)`; for `B = 0` the
/// model velocity under a constant input never settles and the scale is 0.
pub fn disturbance_scale(model: &Plant, kp: f64, model_delay_s: f64) -> f64 {
    if model.b > 0.0 {
        1.0 / (1.0 + kp * model.a * model_delay_s / model.b)
    } else {
        0.0
    }
}

/// Gains of sp-pid's PID `C = Kp + Ki/s + Kd·s/(1 + Tf·s)`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct PidGains {
    /// Proportional, V/rad.
    pub kp: f64,
    /// Integral, V/(rad·s).
    pub ki: f64,
    /// Derivative, V·s/rad.
    pub kd: f64,
    /// Derivative filter, s.
    pub tf_s: f64,
}

/// Pole placement of the PID on `A/(s(s+B))`: closed loop `(s+a)²(s+b)²`
/// with `a = −pole_rad_s` (the dominant double pole the prefilter keeps) and
/// `b = 1/(2·Tf)` (forced by the `s³` coefficient). `Tf = 1/B` gives the
/// quadruple pole at `−B/2` (docs/comparison-schemes.md; the default).
pub fn pid_pole_placement(model: &Plant, pole_rad_s: f64, tf_s: f64) -> Result<PidGains> {
    finite("pole_rad_s", pole_rad_s)?;
    if pole_rad_s >= 0.0 {
        return Err(Error::new("pole_rad_s", Reason::Unstable, pole_rad_s));
    }
    let tf = positive("tf_s", tf_s)?;
    let a = -pole_rad_s;
    let b = 1.0 / (2.0 * tf);
    let am = model.a;
    let ki = tf * a * a * b * b / am;
    let kp = 2.0 * tf * a * b * (a + b) / am - ki * tf;
    let kd = (tf * (a * a + 4.0 * a * b + b * b) - model.b) / am - kp * tf;
    Ok(PidGains {
        kp,
        ki,
        kd,
        tf_s: tf,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_gains_match_eq_37() {
        let p = Plant::paper();
        let g = pd_from_poles(&p, Poles::paper_default(&p), 0.0).unwrap();
        // B0²/(4A0) = 0.061116 (the paper prints 0.061096 from unrounded B0).
        assert!((g.kp - 19.97f64.powi(2) / (4.0 * 1631.32)).abs() < 1e-15);
        assert!((g.kp - 0.061096).abs() / 0.061096 < 5e-4);
        assert_eq!(g.kd, 0.0);
        // With the 2-sample model delay, k matches the printed 0.01529.
        let k = h_gain(&p, g.kp, 0.05).unwrap();
        assert!((k - 0.01529).abs() < 1e-5, "{k}");
    }

    #[test]
    fn pd_places_the_requested_poles() {
        let p = Plant::paper();
        let g = pd_from_poles(&p, Poles::Complex { re: -15.0, im: 5.0 }, 0.0).unwrap();
        // s² + (B + A Kd)s + A Kp = (s+15)² + 25
        assert!((p.b + p.a * g.kd - 30.0).abs() < 1e-12);
        assert!((p.a * g.kp - 250.0).abs() < 1e-9);
        assert!(pd_from_poles(&p, Poles::Real(-1.0, 0.5), 0.0).is_err());
    }

    #[test]
    fn pid_quadruple_pole_matches_closed_forms() {
        let p = Plant::paper();
        let g = pid_pole_placement(&p, -p.b / 2.0, 1.0 / p.b).unwrap();
        let (a, b) = (p.a, p.b);
        assert!((g.kp - 7.0 * b * b / (16.0 * a)).abs() < 1e-12);
        assert!((g.ki - b * b * b / (16.0 * a)).abs() < 1e-12);
        assert!((g.kd - b / (16.0 * a)).abs() < 1e-12);
        // Characteristic polynomial /Tf equals (s + B/2)^4.
        let tf = g.tf_s;
        let c3 = (1.0 + b * tf) / tf;
        let c2 = (b + a * (g.kp * tf + g.kd)) / tf;
        let c1 = a * (g.kp + g.ki * tf) / tf;
        let c0 = a * g.ki / tf;
        let h = b / 2.0;
        assert!((c3 - 4.0 * h).abs() < 1e-9);
        assert!((c2 - 6.0 * h * h).abs() < 1e-9);
        assert!((c1 - 4.0 * h * h * h).abs() < 1e-7);
        assert!((c0 - h.powi(4)).abs() < 1e-6);
    }
}
