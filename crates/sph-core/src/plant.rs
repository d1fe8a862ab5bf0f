//! The motor model: an integrating-plus-time-delay (IPTD) plant
//! `θ(s)/V(s) = A/(s(s+B))·e^(−Ls)` (paper eq. 11/13), and the physics behind
//! A and B (eq. 7–9) so that a payload moves both.
//!
//! **Frame.** Every angle is the **motor-shaft** angle θ in radians (the
//! frame in which Table 1's `A0 = 1631.32` is physical; see
//! docs/frames-and-units.md). Travel is `x = R·θ/n`.

use crate::error::{finite, non_negative, positive, Error, Reason, Result};
use crate::sensing::encoder::Encoder;

/// Standard gravity, m/s².
pub const GRAVITY_M_S2: f64 = 9.80665;

/// Parameters of `A/(s(s+B))·e^(−Ls)` in the motor frame, and the encoder
/// that measures θ.
///
/// The encoder is the one place that knows the measurement's resolution:
/// the settling band of the linear runs (one count) and the friction
/// compensator's design rule ([`crate::friction_band_rad`]) read it from here.
/// `None` when the plant is given without one (a model of the dynamics
/// only).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Plant {
    /// Gain `A = K_m/J`, rad/(V·s²).
    pub a: f64,
    /// Pole `B = ν/J`, 1/s (0 allowed: a double integrator).
    pub b: f64,
    /// Input delay `L`, s.
    pub delay_s: f64,
    /// The encoder on the motor shaft, if known.
    pub encoder: Option<Encoder>,
}

impl Plant {
    /// Validated constructor: `a > 0`, `b ≥ 0`, `delay_s ≥ 0`, all finite;
    /// no encoder (see [`with_encoder`](Self::with_encoder)).
    pub fn new(a: f64, b: f64, delay_s: f64) -> Result<Self> {
        Ok(Plant {
            a: positive("a", a)?,
            b: non_negative("b", b)?,
            delay_s: non_negative("delay_s", delay_s)?,
            encoder: None,
        })
    }

    /// The nominal plant of Table 1 / eq. 13: `A0 = 1631.32`, `B0 = 19.97`,
    /// `L0 = 0.0539 s` (3.8 kg robot), with the paper's encoder (4 counts
    /// per motor turn).
    pub const fn paper() -> Self {
        Plant {
            a: 1631.32,
            b: 19.97,
            delay_s: 0.0539,
            encoder: Some(Encoder::paper()),
        }
    }

    /// The same rational part and encoder with another delay.
    pub fn with_delay(self, delay_s: f64) -> Result<Self> {
        Ok(Plant {
            encoder: self.encoder,
            ..Plant::new(self.a, self.b, delay_s)?
        })
    }

    /// `self`, validated as [`new`](Self::new) does, with its encoder.
    pub fn validated(&self) -> Result<Self> {
        Ok(Plant::new(self.a, self.b, self.delay_s)?.with_encoder(self.encoder))
    }

    /// The same dynamics measured by `encoder` (`None`: no encoder).
    pub const fn with_encoder(self, encoder: Option<Encoder>) -> Self {
        Plant { encoder, ..self }
    }

    /// One encoder count, motor-shaft rad (`None` without an encoder).
    pub fn rad_per_count(&self) -> Option<f64> {
        self.encoder.map(|e| e.rad_per_count())
    }

    /// Velocity gain `K = A/B`, rad/(V·s) (∞ when `b = 0`).
    pub fn velocity_gain(&self) -> f64 {
        self.a / self.b
    }
}

/// Physical parameters of one motor + gear + wheel, motor frame (eq. 3–9).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct MotorPhysics {
    /// Torque per volt of motor + servo amplifier at the motor shaft `K_m`, N·m/V.
    pub torque_constant_nm_per_v: f64,
    /// Rotor + gear inertia at the motor shaft `J_m`, kg·m².
    pub rotor_inertia_kg_m2: f64,
    /// Viscous friction at the motor shaft `ν`, N·m·s/rad.
    pub viscous_nm_s_per_rad: f64,
    /// Gear ratio `n` (motor turns per wheel turn).
    pub gear_ratio: f64,
    /// Wheel radius `R`, m.
    pub wheel_radius_m: f64,
}

impl MotorPhysics {
    /// Robot mass for which Table 1 was identified, kg.
    pub const PAPER_ROBOT_MASS_KG: f64 = 3.8;

    /// Validated constructor.
    pub fn new(
        torque_constant_nm_per_v: f64,
        rotor_inertia_kg_m2: f64,
        viscous_nm_s_per_rad: f64,
        gear_ratio: f64,
        wheel_radius_m: f64,
    ) -> Result<Self> {
        Ok(MotorPhysics {
            torque_constant_nm_per_v: positive(
                "torque_constant_nm_per_v",
                torque_constant_nm_per_v,
            )?,
            rotor_inertia_kg_m2: non_negative("rotor_inertia_kg_m2", rotor_inertia_kg_m2)?,
            viscous_nm_s_per_rad: non_negative("viscous_nm_s_per_rad", viscous_nm_s_per_rad)?,
            gear_ratio: positive("gear_ratio", gear_ratio)?,
            wheel_radius_m: positive("wheel_radius_m", wheel_radius_m)?,
        })
    }

    /// The paper's motor, derived so that a 3.8 kg robot gives exactly Table 1:
    /// `K_m = 1.74e-3 N·m/V`, `n = 75`, `R = 38 mm`, `J0 = K_m/A0`,
    /// `ν = B0·J0`, `J_m = J0 − M·R²/(4n²)` (docs/model-inputs.md).
    pub fn paper() -> Self {
        let p = Plant::paper();
        let km = 1.74e-3;
        let n = 75.0;
        let r = 0.038;
        let j0 = km / p.a;
        MotorPhysics {
            torque_constant_nm_per_v: km,
            rotor_inertia_kg_m2: j0 - Self::PAPER_ROBOT_MASS_KG * r * r / (4.0 * n * n),
            viscous_nm_s_per_rad: p.b * j0,
            gear_ratio: n,
            wheel_radius_m: r,
        }
    }

    /// Total inertia at one motor shaft for a robot of `mass_kg` shared by
    /// four wheels: `J = J_m + M·R²/(4n²)`, kg·m².
    pub fn inertia_kg_m2(&self, mass_kg: f64) -> Result<f64> {
        let m = non_negative("mass_kg", mass_kg)?;
        let r = self.wheel_radius_m;
        let n = self.gear_ratio;
        let j = self.rotor_inertia_kg_m2 + m * r * r / (4.0 * n * n);
        positive("inertia_kg_m2", j)
    }

    /// The plant for a robot of `mass_kg` (eq. 7 in the motor frame):
    /// `A = K_m/J`, `B = ν/J`.
    pub fn plant(&self, mass_kg: f64, delay_s: f64) -> Result<Plant> {
        let j = self.inertia_kg_m2(mass_kg)?;
        Plant::new(
            self.torque_constant_nm_per_v / j,
            self.viscous_nm_s_per_rad / j,
            delay_s,
        )
    }

    /// Motor-shaft angle → travel, `x = R·θ/n`, m per rad.
    pub fn travel_m_per_rad(&self) -> f64 {
        self.wheel_radius_m / self.gear_ratio
    }

    /// Slope load at each motor as an equivalent voltage (eq. 8, motor frame):
    /// `V_d = R·M·g·sin α/(4·n·K_m)`, V. Positive when climbing (it opposes).
    pub fn slope_load_v(&self, mass_kg: f64, slope_rad: f64) -> Result<f64> {
        let m = non_negative("mass_kg", mass_kg)?;
        let a = finite("slope_rad", slope_rad)?;
        Ok(self.wheel_radius_m * m * GRAVITY_M_S2 * libm::sin(a)
            / (4.0 * self.gear_ratio * self.torque_constant_nm_per_v))
    }

    /// Inverse of [`slope_load_v`](Self::slope_load_v): the terrain slope, rad,
    /// that a load voltage `load_v` implies for a robot of `mass_kg`.
    /// Errors if `|sin α|` would exceed 1.
    pub fn slope_from_load_v(&self, load_v: f64, mass_kg: f64) -> Result<f64> {
        let m = positive("mass_kg", mass_kg)?;
        let v = finite("load_v", load_v)?;
        let s = v * 4.0 * self.gear_ratio * self.torque_constant_nm_per_v
            / (self.wheel_radius_m * m * GRAVITY_M_S2);
        if !(-1.0..=1.0).contains(&s) {
            return Err(Error::new("load_v", Reason::OutOfRange, v));
        }
        Ok(libm::asin(s))
    }

    /// The terrain slope, rad, that an SP-H disturbance estimate `d_hat_v`
    /// implies for a robot of `mass_kg` (the plant is driven by `u + d`, so a
    /// climb gives `d̂ = −V_d < 0` and a positive slope): the robot learns the
    /// slope it stands on.
    pub fn slope_from_disturbance_rad(&self, d_hat_v: f64, mass_kg: f64) -> Result<f64> {
        self.slope_from_load_v(-d_hat_v, mass_kg)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_physics_reproduces_table_1_at_3_8_kg() {
        let m = MotorPhysics::paper();
        let p = m.plant(3.8, 0.0539).unwrap();
        assert!((p.a - 1631.32).abs() < 1e-9);
        assert!((p.b - 19.97).abs() < 1e-12);
    }

    #[test]
    fn payload_scales_a_and_b_by_inertia() {
        // 7.08 kg → J/J0 ≈ 1.20, A ≈ 1362, B ≈ 16.7.
        let m = MotorPhysics::paper();
        let p = m.plant(7.08, 0.0539).unwrap();
        assert!((p.a - 1362.0).abs() < 3.0, "{}", p.a);
        assert!((p.b - 16.7).abs() < 0.05, "{}", p.b);
        // A/B = K_m/ν is independent of payload.
        assert!((p.a / p.b - 1631.32 / 19.97).abs() < 1e-9);
    }

    #[test]
    fn slope_voltage_matches_eq_8_and_inverts() {
        // 15°, 7.08 kg → V_d ≈ 1.31 V.
        let m = MotorPhysics::paper();
        let v = m.slope_load_v(7.08, 15f64.to_radians()).unwrap();
        let hand = 0.038 * 7.08 * 9.80665 * 15f64.to_radians().sin() / (4.0 * 75.0 * 1.74e-3);
        assert!((v - hand).abs() < 1e-12 && (v - 1.31).abs() < 0.01);
        let back = m.slope_from_load_v(v, 7.08).unwrap();
        assert!((back - 15f64.to_radians()).abs() < 1e-12);
        assert!(m.slope_from_load_v(100.0, 7.08).is_err());
    }

    #[test]
    fn bad_parameters_are_named() {
        assert_eq!(Plant::new(f64::NAN, 1.0, 0.0).unwrap_err().param, "a");
        assert_eq!(Plant::new(1.0, -1.0, 0.0).unwrap_err().param, "b");
        assert_eq!(Plant::new(1.0, 1.0, -0.1).unwrap_err().param, "delay_s");
    }
}
