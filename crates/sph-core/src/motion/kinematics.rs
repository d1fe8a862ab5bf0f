//! Mecanum kinematics, X configuration with 45° rollers (docs/frames-and-units.md),
//! wheels ordered FL, FR, BL, BR (paper eq. 2). Body frame: x forward,
//! y left, yaw counter-clockwise. Wheel speeds are **motor-shaft** rad/s
//! (wheel rad/s × gear ratio).
//!
//! Inverse kinematics, `l = lx + ly`:
//! `FL = (vx − vy − l·ω)/R`, `FR = (vx + vy + l·ω)/R`,
//! `BL = (vx + vy − l·ω)/R`, `BR = (vx − vy + l·ω)/R`.
//! The map is linear, so it converts body-frame displacements (m, m, rad)
//! into motor angles as well as velocities into motor speeds.

use crate::error::{non_negative, positive, Result};
use crate::real::Real;
use core::ops::Div;

/// Geometry of a Mecanum chassis, in the scalar `T` (`f64` by default; a
/// target uses `Mecanum<f32>`, from [`Mecanum::cast`] on the host).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Mecanum<T: Real = f64> {
    /// Half wheel base (centre to axle, along x), m.
    pub lx_m: T,
    /// Half track (centre to wheel, along y), m.
    pub ly_m: T,
    /// Wheel radius, m.
    pub wheel_radius_m: T,
    /// Gear ratio (motor turns per wheel turn).
    pub gear_ratio: T,
}

impl Mecanum<f64> {
    /// Validated constructor.
    pub fn new(lx_m: f64, ly_m: f64, wheel_radius_m: f64, gear_ratio: f64) -> Result<Self> {
        Ok(Mecanum {
            lx_m: non_negative("lx_m", lx_m)?,
            ly_m: non_negative("ly_m", ly_m)?,
            wheel_radius_m: positive("wheel_radius_m", wheel_radius_m)?,
            gear_ratio: positive("gear_ratio", gear_ratio)?,
        })
    }

    /// The paper's robot: R = 38 mm, n = 75. The paper gives no wheel base;
    /// sph assumes lx = 0.10 m, ly = 0.12 m (a ~0.25 × 0.3 m, 3.8 kg chassis).
    pub const fn paper() -> Self {
        Mecanum {
            lx_m: 0.10,
            ly_m: 0.12,
            wheel_radius_m: 0.038,
            gear_ratio: 75.0,
        }
    }

    /// The geometry in `U`, each value rounded once (host side).
    pub fn cast<U: Real>(&self) -> Mecanum<U> {
        Mecanum {
            lx_m: U::of(self.lx_m),
            ly_m: U::of(self.ly_m),
            wheel_radius_m: U::of(self.wheel_radius_m),
            gear_ratio: U::of(self.gear_ratio),
        }
    }
}

impl<T: Real + Div<Output = T>> Mecanum<T> {
    /// Body motion `(x, y, yaw)` → the four motor quantities (FL, FR, BL, BR):
    /// velocities (m/s, m/s, rad/s → rad/s) or displacements (m, m, rad → rad).
    pub fn inverse(&self, x: T, y: T, yaw: T) -> [T; 4] {
        let l = self.lx_m + self.ly_m;
        let k = self.gear_ratio / self.wheel_radius_m;
        [
            k * (x - y - l * yaw),
            k * (x + y + l * yaw),
            k * (x + y - l * yaw),
            k * (x - y + l * yaw),
        ]
    }

    /// Least-squares forward kinematics: motor quantities → body `(x, y, yaw)`.
    pub fn forward(&self, w: [T; 4]) -> (T, T, T) {
        let l = self.lx_m + self.ly_m;
        let k = self.wheel_radius_m / (T::of(4.0) * self.gear_ratio);
        let x = k * (w[0] + w[1] + w[2] + w[3]);
        let y = k * (-w[0] + w[1] + w[2] - w[3]);
        let yaw = if l > T::ZERO {
            k * (-w[0] + w[1] - w[2] + w[3]) / l
        } else {
            T::ZERO
        };
        (x, y, yaw)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn forward_inverts_inverse() {
        let m = Mecanum::paper();
        let w = m.inverse(0.3, -0.2, 0.7);
        let (x, y, r) = m.forward(w);
        assert!((x - 0.3).abs() < 1e-12 && (y + 0.2).abs() < 1e-12 && (r - 0.7).abs() < 1e-12);
        // Straight along x: every motor turns n·x/R.
        let w = m.inverse(1.0, 0.0, 0.0);
        assert!(w.iter().all(|v| (v - 75.0 / 0.038).abs() < 1e-9));
    }

    #[test]
    fn f32_geometry_agrees_with_the_f64_design() {
        let m = Mecanum::paper();
        let m32: Mecanum<f32> = m.cast();
        assert_eq!(m32.gear_ratio, 75.0);
        assert_eq!(m32.wheel_radius_m, 0.038f32);
        let (w, w32) = (m.inverse(0.3, -0.2, 0.7), m32.inverse(0.3, -0.2, 0.7));
        for (a, b) in w.iter().zip(w32) {
            // f32 rounding of the inputs and of four operations: < 1e-6 relative.
            assert!((a - b as f64).abs() < 1e-6 * a.abs().max(1.0), "{a} {b}");
        }
        let (x, y, r) = m32.forward(w32);
        assert!((x - 0.3).abs() < 1e-6 && (y + 0.2).abs() < 1e-6 && (r - 0.7).abs() < 1e-5);
    }
}
