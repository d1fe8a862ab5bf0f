//! The plant's parameters: chassis, four motors, slope; the wheel matrix
//! `K` and gravity in the body frame. Built from plain numbers
//! ([`RobotModel::new`]); nothing here knows about scenarios.

use sph_core::Mecanum;
use sph_core::GRAVITY_M_S2;

use crate::error::{Error, Result};

/// One motor, motor-shaft frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotorModel {
    /// Torque per volt `K_m`, N·m/V.
    pub torque_constant_nm_per_v: f64,
    /// Rotor + gear inertia `J_m`, kg·m².
    pub rotor_inertia_kg_m2: f64,
    /// Viscous friction `ν`, N·m·s/rad.
    pub viscous_nm_s_per_rad: f64,
    /// Stiction break-away torque `K_m·V_f^S`, N·m.
    pub stiction_nm: f64,
    /// Coulomb torque `K_m·V_f^K`, N·m.
    pub coulomb_nm: f64,
    /// Amplifier saturation, V.
    pub saturation_v: f64,
    /// Input delay, s.
    pub delay_s: f64,
    /// Backlash: the total width of the dead zone between the motor shaft
    /// (where the encoder is) and its wheel, motor-shaft rad (≥ 0; 0:
    /// rigidly geared).
    pub backlash_rad: f64,
}

/// The whole plant's parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotModel {
    /// Total mass (robot + payload), kg.
    pub mass_kg: f64,
    /// Chassis yaw inertia, kg·m².
    pub yaw_inertia_kg_m2: f64,
    /// Geometry (wheel base, radius, gear ratio).
    pub kinematics: Mecanum,
    /// The four motors, FL, FR, BL, BR.
    pub motors: [MotorModel; 4],
    /// Slope angle α, rad.
    pub slope_rad: f64,
    /// Direction of steepest ascent in the world frame, rad.
    pub ascent_heading_rad: f64,
}

/// `Ok` if `x` is finite and in `[lo, hi]`, else a typed error naming `key`.
fn check(key: &str, x: f64, lo: f64, hi: f64) -> Result<()> {
    if x.is_finite() && x >= lo && x <= hi {
        Ok(())
    } else {
        Err(Error::key(key, format!("{x} is outside [{lo}, {hi}]")))
    }
}

impl RobotModel {
    /// The plant from plain parameters: total mass `mass_kg` (> 0, kg), yaw
    /// inertia `yaw_inertia_kg_m2` (> 0, kg·m²), the geometry, the four
    /// motors (FL, FR, BL, BR), the slope `slope_rad` (in `[0, π/2)`, rad)
    /// and its ascent heading `ascent_heading_rad` (finite, rad). Each
    /// motor needs `K_m > 0`, `J_m > 0`, `ν ≥ 0`, `0 ≤ F_k ≤ F_s`, a
    /// saturation > 0, a delay in `[0, 1]` s and a backlash in `[0, 2π]`
    /// rad; anything else is a typed
    /// error naming the parameter (`motors[fl].delay_s`, ...).
    pub fn new(
        mass_kg: f64,
        yaw_inertia_kg_m2: f64,
        kinematics: Mecanum,
        motors: [MotorModel; 4],
        slope_rad: f64,
        ascent_heading_rad: f64,
    ) -> Result<Self> {
        let pos = f64::MIN_POSITIVE;
        check("mass_kg", mass_kg, pos, f64::MAX)?;
        check("yaw_inertia_kg_m2", yaw_inertia_kg_m2, pos, f64::MAX)?;
        check(
            "slope_rad",
            slope_rad,
            0.0,
            std::f64::consts::FRAC_PI_2 * (1.0 - 1e-12),
        )?;
        check("ascent_heading_rad", ascent_heading_rad, f64::MIN, f64::MAX)?;
        for (m, name) in motors.iter().zip(crate::WHEEL_NAMES) {
            let key = |field: &str| format!("motors[{name}].{field}");
            check(
                &key("torque_constant_nm_per_v"),
                m.torque_constant_nm_per_v,
                pos,
                f64::MAX,
            )?;
            check(
                &key("rotor_inertia_kg_m2"),
                m.rotor_inertia_kg_m2,
                pos,
                f64::MAX,
            )?;
            check(
                &key("viscous_nm_s_per_rad"),
                m.viscous_nm_s_per_rad,
                0.0,
                f64::MAX,
            )?;
            check(&key("stiction_nm"), m.stiction_nm, 0.0, f64::MAX)?;
            check(&key("coulomb_nm"), m.coulomb_nm, 0.0, m.stiction_nm)?;
            check(&key("saturation_v"), m.saturation_v, pos, f64::MAX)?;
            check(&key("delay_s"), m.delay_s, 0.0, 1.0)?;
            check(
                &key("backlash_rad"),
                m.backlash_rad,
                0.0,
                std::f64::consts::TAU,
            )?;
        }
        Ok(RobotModel {
            mass_kg,
            yaw_inertia_kg_m2,
            kinematics,
            motors,
            slope_rad,
            ascent_heading_rad,
        })
    }

    /// The `K` matrix: motor-shaft speeds (rad/s) per body velocity.
    pub fn wheel_matrix(&self) -> [[f64; 3]; 4] {
        let mut k = [[0.0; 3]; 4];
        for (j, unit) in [(1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)]
            .iter()
            .enumerate()
        {
            let col = self.kinematics.inverse(unit.0, unit.1, unit.2);
            for (ki, ci) in k.iter_mut().zip(col) {
                ki[j] = ci;
            }
        }
        k
    }

    /// Gravity along the slope in the body frame of a robot at yaw `yaw_rad`:
    /// `(F_x N, F_y N, 0)`.
    pub fn gravity_body(&self, yaw_rad: f64) -> [f64; 3] {
        let g = self.mass_kg * GRAVITY_M_S2 * self.slope_rad.sin();
        let a = self.ascent_heading_rad - yaw_rad;
        [-g * a.cos(), -g * a.sin(), 0.0]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn motor() -> MotorModel {
        MotorModel {
            torque_constant_nm_per_v: 1.74e-3,
            rotor_inertia_kg_m2: 1e-6,
            viscous_nm_s_per_rad: 1e-5,
            stiction_nm: 1.5e-3,
            coulomb_nm: 5e-4,
            saturation_v: 8.7,
            delay_s: 0.0539,
            backlash_rad: 0.0,
        }
    }

    fn build(mass_kg: f64, motors: [MotorModel; 4], slope_rad: f64) -> Result<RobotModel> {
        let kin = Mecanum::new(0.1, 0.1, 0.038, 75.0).unwrap();
        RobotModel::new(mass_kg, 0.05, kin, motors, slope_rad, 0.0)
    }

    #[test]
    fn bad_parameters_are_typed_errors_naming_the_parameter() {
        assert!(build(7.08, [motor(); 4], 0.26).is_ok());
        let key = |r: Result<RobotModel>| r.unwrap_err().key_name().unwrap().to_string();
        assert_eq!(key(build(0.0, [motor(); 4], 0.0)), "mass_kg");
        assert_eq!(key(build(f64::NAN, [motor(); 4], 0.0)), "mass_kg");
        assert_eq!(key(build(1.0, [motor(); 4], -0.1)), "slope_rad");
        assert_eq!(key(build(1.0, [motor(); 4], 2.0)), "slope_rad");
        let mut m = [motor(); 4];
        m[1].coulomb_nm = 2.0 * m[1].stiction_nm;
        assert_eq!(key(build(1.0, m, 0.0)), "motors[fr].coulomb_nm");
        let mut m = [motor(); 4];
        m[3].delay_s = f64::INFINITY;
        assert_eq!(key(build(1.0, m, 0.0)), "motors[br].delay_s");
        let mut m = [motor(); 4];
        m[0].rotor_inertia_kg_m2 = 0.0;
        assert_eq!(key(build(1.0, m, 0.0)), "motors[fl].rotor_inertia_kg_m2");
    }
}
