//! What a scenario implies, as methods of [`Scenario`]: the reference move
//! and its length, the geometry and encoder, and each motor's controller
//! and drive exactly as firmware builds them from the same numbers.

use sph_core::Mecanum;
use sph_core::{
    AnyScheme, Drive, Encoder, FrictionParams, MotorPhysics, Plant, SchemeName, SmithConfig,
};
use sph_core::{BodyMove, Trapezoid};

use super::{ModelPreset, ModelSource, Scenario};
use crate::error::{Error, Result};
use sph_design::export::ExportDesign;

/// Capacity of each controller's delay line, samples (`⌈L0/Ts⌉ ≤ 8`: down
/// to `Ts = 6.8 ms` with the paper's delay).
pub const DELAY_LINE: usize = 8;

/// The scheme type every motor runs.
pub type MotorScheme = AnyScheme<f64, DELAY_LINE>;

impl Scenario {
    /// SP-H as this scenario configures it and its drive (friction compensator
    /// and saturation, as for `sp-h`), with the scenario's encoder. With
    /// `friction.in_band = "auto"` the record gets SP-H's rule,
    /// `hold-load-pulse`, as the simulator runs it (sph-core's
    /// `InBand::default()`, the C API's presets): set the rule to export
    /// another.
    pub fn export_design(&self) -> Result<ExportDesign> {
        let s = self;
        let drive = s.motor_drive(sph_core::SchemeName::SpH)?;
        Ok(ExportDesign {
            smith: s.smith_config()?,
            friction: drive.friction().map(|f| f.params()),
            drive_limit_v: drive.saturation().limit_v(),
            rad_per_count: s.encoder()?.rad_per_count(),
        })
    }

    /// Total robot mass (robot + payload), kg.
    pub fn total_mass_kg(&self) -> f64 {
        self.robot.mass_kg + self.robot.payload_kg
    }

    /// The reference move: a trapezoid of `trajectory.distance_m` along
    /// `trajectory.heading_deg` (body frame), a rotation, then the hold.
    pub fn body_move(&self) -> Result<BodyMove> {
        let t = &self.trajectory;
        let tr = Trapezoid::new(t.distance_m, t.v_max_m_s, t.a_max_m_s2, 0.0)
            .map_err(|e| Error::core("trajectory", e))?;
        let rot = Trapezoid::new(
            t.rotation_deg.to_radians(),
            t.yaw_rate_max_deg_s.to_radians(),
            t.yaw_accel_max_deg_s2.to_radians(),
            0.0,
        )
        .map_err(|e| Error::core("trajectory", e))?;
        BodyMove::new(tr, t.heading_deg.to_radians(), rot, t.hold_s)
            .map_err(|e| Error::core("trajectory", e))
    }

    /// How long a closed-loop run lasts (motion + hold), s. (An open-loop
    /// run lasts [`ExcitationSpec::duration_s`](super::ExcitationSpec::duration_s).)
    pub fn duration_s(&self) -> Result<f64> {
        Ok(self.body_move()?.total_s())
    }

    /// The Mecanum geometry: half wheel base and track, wheel radius, gear.
    pub fn kinematics(&self) -> Result<Mecanum> {
        Mecanum::new(
            self.robot.lx_m,
            self.robot.ly_m,
            self.motor.wheel_radius_m,
            self.motor.gear_ratio,
        )
        .map_err(|e| Error::core("robot", e))
    }

    /// Each motor's encoder (`motor.counts_per_turn`, truncating).
    pub fn encoder(&self) -> Result<Encoder> {
        Encoder::new(self.motor.counts_per_turn).map_err(|e| Error::core("motor", e))
    }

    /// One encoder pulse as chassis travel along a wheel, mm
    /// (`R·(2π/counts)/n`: 0.796 mm on the paper's robot).
    pub fn pulse_mm(&self) -> Result<f64> {
        let m = &self.motor;
        Ok(1e3 * m.wheel_radius_m * self.encoder()?.rad_per_count() / m.gear_ratio)
    }

    /// The nominal motor's physical constants: as given, or — with
    /// `motor.a > 0` — the rotor inertia `J_m = K_m/A − M·R²/(4n²)` and
    /// viscous friction `ν = B·K_m/A` that make the plant at the scenario's
    /// total mass `M` exactly `(motor.a, motor.b)` (eq. 7), with the given
    /// `K_m`, gear and wheel. Refused, naming `motor.a`, if that inertia is
    /// not positive (the robot alone would be slower than `A` says).
    pub fn motor_physics(&self) -> Result<MotorPhysics> {
        let m = &self.motor;
        let (j_m, nu) = if m.a > 0.0 {
            let j = m.torque_constant_nm_per_v / m.a;
            let r = m.wheel_radius_m;
            let n = m.gear_ratio;
            let j_m = j - self.total_mass_kg() * r * r / (4.0 * n * n);
            if !(j_m > 0.0 && j_m.is_finite()) {
                return Err(Error::key(
                    "motor.a",
                    format!(
                        "A = {} rad/(V·s²) needs a rotor inertia K_m/A − M·R²/(4n²) > 0 \
                         (got {j_m:e} kg·m²): lower motor.a or raise \
                         motor.torque_constant_nm_per_v",
                        m.a
                    ),
                ));
            }
            (j_m, m.b * j)
        } else {
            (m.rotor_inertia_kg_m2, m.viscous_nm_s_per_rad)
        };
        MotorPhysics::new(
            m.torque_constant_nm_per_v,
            j_m,
            nu,
            m.gear_ratio,
            m.wheel_radius_m,
        )
        .map_err(|e| Error::core("motor", e))
    }

    /// Writes what other keys imply into the keys that hold it, so the
    /// scenario reads and writes one set of values: with `motor.a > 0`, the
    /// derived `motor.rotor_inertia_kg_m2` and `motor.viscous_nm_s_per_rad`;
    /// with `model.source = "physics"`, `model.delay_s = motor.delay_s`.
    pub(crate) fn normalise(&mut self) -> Result<()> {
        if self.motor.a > 0.0 {
            let p = self.motor_physics()?;
            self.motor.rotor_inertia_kg_m2 = p.rotor_inertia_kg_m2;
            self.motor.viscous_nm_s_per_rad = p.viscous_nm_s_per_rad;
        }
        if self.model.source == ModelSource::Physics {
            self.model.delay_s = self.motor.delay_s;
        }
        Ok(())
    }

    /// The controller's own output limit, V: `controller.output_limit_v`,
    /// or the supply `motor.supply_v` when that is 0.
    pub fn controller_limit_v(&self) -> f64 {
        match self.controller.output_limit_v {
            v if v > 0.0 => v,
            _ => self.motor.supply_v,
        }
    }

    /// The design each motor's controller is built from: the model of
    /// `model.source` (`physics`: the plain motor `(motor.a, motor.b)`, or
    /// the nominal motor's constants at `controller.model_mass_kg`;
    /// `identified`: `model.a`, `model.b`, `model.delay_s`), with the model
    /// delay of `controller.model` (`exact`: `motor.delay_s`, or
    /// `model.delay_s` for an identified model), the paper's tuning (double
    /// pole at −B0/2, λ = `model.lambda_s`, Tustin H), output limit
    /// [`controller_limit_v`](Self::controller_limit_v).
    pub fn smith_config(&self) -> Result<SmithConfig> {
        let m = &self.motor;
        let c = &self.controller;
        let plant = match self.model.source {
            ModelSource::Physics => {
                let delay = match c.model {
                    ModelPreset::Exact => m.delay_s,
                    ModelPreset::TwoSampleDelay => 2.0 * c.ts_s,
                };
                if m.a > 0.0 {
                    Plant::new(m.a, m.b, delay).map_err(|e| Error::core("motor", e))?
                } else {
                    self.motor_physics()?
                        .plant(c.model_mass_kg, delay)
                        .map_err(|e| Error::core("controller", e))?
                }
            }
            ModelSource::Identified => {
                let delay = match c.model {
                    ModelPreset::Exact => self.model.delay_s,
                    ModelPreset::TwoSampleDelay => 2.0 * c.ts_s,
                };
                Plant::new(self.model.a, self.model.b, delay)
                    .map_err(|e| Error::core("model", e))?
            }
        };
        let mut cfg =
            SmithConfig::exact(plant, c.ts_s).map_err(|e| Error::core("controller", e))?;
        cfg.lambda_s = self.model.lambda_s;
        cfg.output_limit_v = self.controller_limit_v();
        Ok(cfg)
    }

    /// One motor's controller running `scheme`, as firmware builds it.
    pub fn motor_scheme(&self, scheme: SchemeName) -> Result<MotorScheme> {
        MotorScheme::new(scheme, &self.smith_config()?).map_err(|e| Error::core("controller", e))
    }

    /// The friction compensator's parameters for `scheme` (eq. 38, the
    /// in-band rule resolved for it; the band converted from pulses to
    /// rad; the rest time from the controller's model and
    /// `motor.counts_per_turn`, `sph_core::rest_samples_for`), or `None`
    /// with `friction.enabled = false`.
    pub fn friction_params(&self, scheme: SchemeName) -> Result<Option<FrictionParams>> {
        let f = &self.friction;
        if !f.enabled {
            return Ok(None);
        }
        let enc = self.encoder()?;
        let cfg = self.smith_config()?;
        FrictionParams {
            min_v: f.min_v,
            coulomb_v: f.coulomb_v,
            band_rad: f.band_pulses * enc.rad_per_count(),
            in_band: f.in_band.resolve(scheme),
            kick_model_input: f.kick_model_input.to_core(),
            rest_samples: sph_core::PAPER_REST_SAMPLES,
        }
        .with_encoder(&cfg.model, cfg.ts_s, enc.rad_per_count())
        .map(Some)
        .map_err(|e| Error::core("friction", e))
    }

    /// One motor's drive for `scheme`: friction compensator and saturation.
    pub fn motor_drive(&self, scheme: SchemeName) -> Result<Drive<f64>> {
        Drive::new(self.friction_params(scheme)?, self.motor.supply_v)
            .map_err(|e| Error::core("friction", e))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use sph_core::Scheme;

    #[test]
    fn the_paper_run_lasts_its_motion_and_hold() {
        // 1 m at 0.1 m/s with 0.2 m/s²: two 0.5-s ramps and 9.5 s of
        // cruise (10.5 s), then the 3-s hold.
        let s = Scenario::paper();
        assert!((s.duration_s().unwrap() - 13.5).abs() < 1e-9);
        assert!((s.pulse_mm().unwrap() - 0.7958).abs() < 1e-4);
        assert!((s.total_mass_kg() - 7.08).abs() < 1e-12);
    }

    #[test]
    fn controllers_are_built_from_the_scenario() {
        let s = Scenario::paper();
        let cfg = s.smith_config().unwrap();
        assert_eq!(cfg.output_limit_v, 8.7);
        assert_eq!(cfg.model.delay_s, s.motor.delay_s);
        let p = s.friction_params(SchemeName::SpPid).unwrap().unwrap();
        assert_eq!(p.in_band, sph_core::InBand::Zero);
        assert!((p.band_rad - std::f64::consts::PI).abs() < 1e-15);
        for n in SchemeName::ALL {
            assert_eq!(s.motor_scheme(n).unwrap().scheme_name(), n);
        }
    }
}
