//! The plant a scenario describes: the one place that turns a [`Scenario`]
//! into a [`RobotModel`], so that [`physics`](crate::physics) needs nothing
//! from the scenario module.

use sph_core::kinematics::Mecanum;

use crate::error::{Error, Result};
use crate::physics::{Integrator, MotorModel, RobotModel};
use crate::scenario::{IntegratorChoice, Scenario};

impl Scenario {
    /// The plant this scenario describes (the nominal motor × `spread`,
    /// robot plus payload, the terrain's slope), after [`Scenario::validate`].
    pub fn robot_model(&self) -> Result<RobotModel> {
        self.validate()?;
        let m = &self.motor;
        let sp = &self.spread;
        let kinematics = Mecanum::new(
            self.robot.lx_m,
            self.robot.ly_m,
            m.wheel_radius_m,
            m.gear_ratio,
        )
        .map_err(|e| Error::core("robot", e))?;
        let motor = |i: usize| {
            let km = m.torque_constant_nm_per_v * sp.torque_constant_scale[i];
            MotorModel {
                torque_constant_nm_per_v: km,
                rotor_inertia_kg_m2: m.rotor_inertia_kg_m2 * sp.rotor_inertia_scale[i],
                viscous_nm_s_per_rad: m.viscous_nm_s_per_rad * sp.viscous_scale[i],
                stiction_nm: km * m.stiction_v * sp.stiction_scale[i],
                coulomb_nm: km * m.coulomb_v * sp.coulomb_scale[i],
                saturation_v: m.saturation_v,
                delay_s: m.delay_s + sp.delay_offset_s[i],
            }
        };
        RobotModel::new(
            self.total_mass_kg(),
            self.robot.yaw_inertia_kg_m2,
            kinematics,
            [motor(0), motor(1), motor(2), motor(3)],
            self.terrain.slope_deg.to_radians(),
            self.terrain.ascent_heading_deg.to_radians(),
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
