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

/// Geometry of a Mecanum chassis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mecanum {
    /// Half wheel base (centre to axle, along x), m.
    pub lx_m: f64,
    /// Half track (centre to wheel, along y), m.
    pub ly_m: f64,
    /// Wheel radius, m.
    pub wheel_radius_m: f64,
    /// Gear ratio (motor turns per wheel turn).
    pub gear_ratio: f64,
}

impl Mecanum {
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

    /// Body motion `(x, y, yaw)` → the four motor quantities (FL, FR, BL, BR):
    /// velocities (m/s, m/s, rad/s → rad/s) or displacements (m, m, rad → rad).
    pub fn inverse(&self, x: f64, y: f64, yaw: f64) -> [f64; 4] {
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
    pub fn forward(&self, w: [f64; 4]) -> (f64, f64, f64) {
        let l = self.lx_m + self.ly_m;
        let k = self.wheel_radius_m / (4.0 * self.gear_ratio);
        let x = k * (w[0] + w[1] + w[2] + w[3]);
        let y = k * (-w[0] + w[1] + w[2] - w[3]);
        let yaw = if l > 0.0 {
            k * (-w[0] + w[1] - w[2] + w[3]) / l
        } else {
            0.0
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
}
