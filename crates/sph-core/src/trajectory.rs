//! Trapezoidal-velocity motion profiles (Section 7.1): accelerate at
//! `a_max`, cruise at `v_max`, decelerate, then hold. A distance too short
//! to reach `v_max` gives a triangular profile. Units are whatever the
//! caller uses consistently (m, m/s, m/s² for travel; rad, rad/s, rad/s² for
//! yaw).
//!
//! ```
//! use sph_core::Trapezoid;
//! let t = Trapezoid::new(1.0, 0.1, 0.2, 3.0).unwrap(); // the paper's profile
//! assert!((t.motion_s() - 10.5).abs() < 1e-12);
//! assert!((t.position(5.25) - 0.5).abs() < 1e-12);
//! assert_eq!(t.position(100.0), 1.0);
//! ```

use crate::error::{non_negative, positive, Result};
use crate::kinematics::Mecanum;

/// A trapezoidal profile for a signed distance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Trapezoid {
    distance: f64,
    sign: f64,
    v_peak: f64,
    accel: f64,
    t_acc: f64,
    t_flat: f64,
    hold_s: f64,
}

impl Trapezoid {
    /// `distance` (any sign), `v_max > 0`, `a_max > 0`, `hold_s ≥ 0` after the motion.
    pub fn new(distance: f64, v_max: f64, a_max: f64, hold_s: f64) -> Result<Self> {
        let d = crate::error::finite("distance", distance)?;
        let v = positive("v_max", v_max)?;
        let a = positive("a_max", a_max)?;
        let hold = non_negative("hold_s", hold_s)?;
        let dist = d.abs();
        let (v_peak, t_acc, t_flat) = if dist * a >= v * v {
            (v, v / a, (dist - v * v / a) / v)
        } else {
            let vp = libm::sqrt(dist * a);
            (vp, if a > 0.0 { vp / a } else { 0.0 }, 0.0)
        };
        Ok(Trapezoid {
            distance: d,
            sign: if d < 0.0 { -1.0 } else { 1.0 },
            v_peak,
            accel: a,
            t_acc,
            t_flat,
            hold_s: hold,
        })
    }

    /// Duration of the motion (without the hold), s.
    pub fn motion_s(&self) -> f64 {
        2.0 * self.t_acc + self.t_flat
    }

    /// Duration including the hold, s.
    pub fn total_s(&self) -> f64 {
        self.motion_s() + self.hold_s
    }

    /// The signed distance.
    pub fn distance(&self) -> f64 {
        self.distance
    }

    /// Position at time `t_s` (0 before the start, `distance` after the end).
    pub fn position(&self, t_s: f64) -> f64 {
        let (ta, tf, a, vp) = (self.t_acc, self.t_flat, self.accel, self.v_peak);
        let p = if t_s.is_nan() || t_s <= 0.0 {
            0.0
        } else if t_s < ta {
            0.5 * a * t_s * t_s
        } else if t_s < ta + tf {
            0.5 * a * ta * ta + vp * (t_s - ta)
        } else if t_s < 2.0 * ta + tf {
            let r = 2.0 * ta + tf - t_s;
            self.distance.abs() - 0.5 * a * r * r
        } else {
            self.distance.abs()
        };
        self.sign * p
    }

    /// Velocity at time `t_s`.
    pub fn velocity(&self, t_s: f64) -> f64 {
        let (ta, tf, a) = (self.t_acc, self.t_flat, self.accel);
        let v = if t_s.is_nan() || t_s <= 0.0 {
            0.0
        } else if t_s < ta {
            a * t_s
        } else if t_s < ta + tf {
            self.v_peak
        } else if t_s < 2.0 * ta + tf {
            a * (2.0 * ta + tf - t_s)
        } else {
            0.0
        };
        self.sign * v
    }
}

/// A planar move of a Mecanum robot, defined in its **body frame** as
/// firmware commands it: translate by `distance` (m) along `heading_rad`
/// (0 = forward, π/2 = left) while turning by `rotation` (rad,
/// counter-clockwise), each component with its own trapezoid, both starting
/// at `t = 0`; then hold for `hold_s`.
///
/// Positions are the *odometric* body-frame displacement — the integral of
/// the body-frame velocity — which the linear inverse kinematics turns into
/// the four motor-angle references (rad at the motor shaft). Without
/// rotation this is the straight line of Section 7.1; with rotation and
/// translation together the world path is a curve (the body frame turns
/// under the commanded heading).
///
/// ```
/// use sph_core::Mecanum;
/// use sph_core::BodyMove;
/// // The paper's run: 1 m forward, 100 mm/s, 200 mm/s², then a 3 s hold.
/// let m = BodyMove::straight(1.0, 0.0, 0.1, 0.2, 3.0).unwrap();
/// assert!((m.total_s() - 13.5).abs() < 1e-12);
/// let th = m.motor_angles_rad(&Mecanum::paper(), 100.0);
/// assert!(th.iter().all(|a| (a - 75.0 / 0.038).abs() < 1e-9)); // θ* = n·x/R
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyMove {
    translation: Trapezoid,
    rotation: Trapezoid,
    cos_h: f64,
    sin_h: f64,
    hold_s: f64,
}

impl BodyMove {
    /// A move from its two profiles (their own `hold_s` is ignored; the
    /// move holds for `hold_s ≥ 0` after the longer of the two ends).
    /// `translation` is in m, `rotation` in rad; `heading_rad` finite.
    pub fn new(
        translation: Trapezoid,
        heading_rad: f64,
        rotation: Trapezoid,
        hold_s: f64,
    ) -> Result<Self> {
        let h = crate::error::finite("heading_rad", heading_rad)?;
        let hold = non_negative("hold_s", hold_s)?;
        Ok(BodyMove {
            translation,
            rotation,
            cos_h: libm::cos(h),
            sin_h: libm::sin(h),
            hold_s: hold,
        })
    }

    /// A translation only: `distance_m` along `heading_rad` with speed limit
    /// `v_max_m_s` (> 0) and acceleration limit `a_max_m_s2` (> 0), then `hold_s`.
    pub fn straight(
        distance_m: f64,
        heading_rad: f64,
        v_max_m_s: f64,
        a_max_m_s2: f64,
        hold_s: f64,
    ) -> Result<Self> {
        let t = Trapezoid::new(distance_m, v_max_m_s, a_max_m_s2, 0.0)?;
        let r = Trapezoid::new(0.0, 1.0, 1.0, 0.0)?;
        Self::new(t, heading_rad, r, hold_s)
    }

    /// Duration of the motion (the longer component), s.
    pub fn motion_s(&self) -> f64 {
        self.translation.motion_s().max(self.rotation.motion_s())
    }

    /// Duration including the hold, s.
    pub fn total_s(&self) -> f64 {
        self.motion_s() + self.hold_s
    }

    /// Body-frame odometric displacement at `t_s`: `(x_m, y_m, yaw_rad)`.
    pub fn displacement(&self, t_s: f64) -> (f64, f64, f64) {
        let s = self.translation.position(t_s);
        (s * self.cos_h, s * self.sin_h, self.rotation.position(t_s))
    }

    /// Body-frame velocity at `t_s`: `(vx_m_s, vy_m_s, yaw_rate_rad_s)`.
    pub fn velocity(&self, t_s: f64) -> (f64, f64, f64) {
        let v = self.translation.velocity(t_s);
        (v * self.cos_h, v * self.sin_h, self.rotation.velocity(t_s))
    }

    /// The four motor-angle references (FL, FR, BL, BR), rad at the motor
    /// shaft, by inverse kinematics of [`displacement`](Self::displacement).
    pub fn motor_angles_rad(&self, kinematics: &Mecanum, t_s: f64) -> [f64; 4] {
        let (x, y, yaw) = self.displacement(t_s);
        kinematics.inverse(x, y, yaw)
    }

    /// The four motor-speed references, rad/s at the motor shaft.
    pub fn motor_speeds_rad_s(&self, kinematics: &Mecanum, t_s: f64) -> [f64; 4] {
        let (vx, vy, w) = self.velocity(t_s);
        kinematics.inverse(vx, vy, w)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn body_move_components_and_inverse_kinematics() {
        let k = Mecanum::paper();
        // Sideways 0.3 m (heading 90°) while turning 90°: the rotation is the
        // longer component and sets the motion time.
        let t = Trapezoid::new(0.3, 0.1, 0.2, 0.0).unwrap();
        let r = Trapezoid::new(core::f64::consts::FRAC_PI_2, 0.5, 1.0, 0.0).unwrap();
        let m = BodyMove::new(t, core::f64::consts::FRAC_PI_2, r, 1.0).unwrap();
        assert!((m.motion_s() - r.motion_s()).abs() < 1e-15 && r.motion_s() > t.motion_s());
        let (x, y, yaw) = m.displacement(m.total_s());
        assert!(x.abs() < 1e-15 && (y - 0.3).abs() < 1e-15);
        assert!((yaw - core::f64::consts::FRAC_PI_2).abs() < 1e-15);
        // Motor angles are the inverse kinematics of the displacement, and
        // the forward kinematics gives it back.
        let th = m.motor_angles_rad(&k, 1.3);
        let (x, y, yaw) = k.forward(th);
        let d = m.displacement(1.3);
        assert!((x - d.0).abs() < 1e-12 && (y - d.1).abs() < 1e-12 && (yaw - d.2).abs() < 1e-12);
        // Speeds are the time derivative of the angles (central difference).
        let h = 1e-6;
        let a0 = m.motor_angles_rad(&k, 0.7 - h);
        let a1 = m.motor_angles_rad(&k, 0.7 + h);
        let w = m.motor_speeds_rad_s(&k, 0.7);
        for i in 0..4 {
            assert!(((a1[i] - a0[i]) / (2.0 * h) - w[i]).abs() < 1e-5, "{i}");
        }
        assert!(BodyMove::new(t, f64::NAN, r, 0.0).is_err());
        assert!(BodyMove::straight(1.0, 0.0, 0.1, 0.2, -1.0).is_err());
    }
    #[test]
    fn velocity_integrates_to_position() {
        for &(d, v, a) in &[(1.0, 0.1, 0.2), (-0.3, 0.5, 0.2), (0.01, 0.1, 0.2)] {
            let t = Trapezoid::new(d, v, a, 1.0).unwrap();
            let n = 200_000;
            let dt = t.total_s() / n as f64;
            let mut x = 0.0;
            for k in 0..n {
                x += t.velocity((k as f64 + 0.5) * dt) * dt;
            }
            assert!((x - d).abs() < 1e-6, "{d}: {x}");
            assert!((t.position(t.total_s()) - d).abs() < 1e-15);
        }
        assert!(Trapezoid::new(1.0, 0.0, 1.0, 0.0).is_err());
    }
}
