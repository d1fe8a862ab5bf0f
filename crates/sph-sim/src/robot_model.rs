//! The plant a scenario describes: the nominal motor times each wheel's
//! spread, the chassis, the slope — the parameters [`physics`](crate::physics)
//! integrates, built here so that the physics knows nothing of scenarios.

use crate::error::Result;
use crate::physics::{Integrator, MotorModel, RobotModel};
use crate::scenario::{IntegratorChoice, Scenario};

impl Scenario {
    /// The plant of this scenario (validated first): total mass, yaw
    /// inertia, geometry, four motors (nominal × `spread`, torques from the
    /// friction voltages through each `K_m`), slope and its heading in rad.
    pub fn robot_model(&self) -> Result<RobotModel> {
        let s = self;
        s.validate()?;
        let m = &s.motor;
        let sp = &s.spread;
        // The physical constants, or those derived from `motor.a`, `motor.b`.
        let p = s.motor_physics()?;
        let motor = |i: usize| {
            let km = p.torque_constant_nm_per_v * sp.torque_constant_scale[i];
            MotorModel {
                torque_constant_nm_per_v: km,
                rotor_inertia_kg_m2: p.rotor_inertia_kg_m2 * sp.rotor_inertia_scale[i],
                viscous_nm_s_per_rad: p.viscous_nm_s_per_rad * sp.viscous_scale[i],
                stiction_nm: km * m.stiction_v * sp.stiction_scale[i],
                coulomb_nm: km * m.coulomb_v * sp.coulomb_scale[i],
                saturation_v: m.supply_v,
                delay_s: m.delay_s + sp.delay_offset_s[i],
                backlash_rad: s.faults.backlash_rad,
            }
        };
        RobotModel::new(
            s.total_mass_kg(),
            s.robot.yaw_inertia_kg_m2,
            s.kinematics()?,
            [motor(0), motor(1), motor(2), motor(3)],
            s.terrain.slope_deg.to_radians(),
            s.terrain.ascent_heading_deg.to_radians(),
        )
    }

    /// The integrator `sim` asks for, for a run sampled every `sample_s`
    /// (s): `rk4` steps at most `min(sample_s, controller.ts_s/substeps)`.
    pub fn integrator(&self, sample_s: f64) -> Integrator {
        match self.sim.integrator {
            IntegratorChoice::Exponential => Integrator::Exponential,
            IntegratorChoice::Rk4 => Integrator::Rk4 {
                h_max_s: sample_s.min(self.controller.ts_s / f64::from(self.sim.substeps.max(1))),
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spread_scales_each_motor() {
        let mut s = Scenario::builtin("uneven").unwrap();
        s.motor.delay_s = 0.05;
        let m = s.robot_model().unwrap();
        let p = Scenario::paper();
        let km = p.motor.torque_constant_nm_per_v;
        assert!((m.motors[0].torque_constant_nm_per_v - 1.1 * km).abs() < 1e-15);
        // Stiction torque: K_m of that motor × V_f^S × its scale.
        let want = 1.1 * km * p.motor.stiction_v * 1.15;
        assert!((m.motors[0].stiction_nm - want).abs() < 1e-15);
        assert!((m.motors[1].delay_s - 0.054).abs() < 1e-15);
        assert!((m.mass_kg - 7.08).abs() < 1e-12);
        assert!((m.slope_rad - 15f64.to_radians()).abs() < 1e-15);
    }
}
