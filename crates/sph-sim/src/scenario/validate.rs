//! Range checks of every scenario key, each refusal naming the dotted key
//! and the reason on one line.

use super::{ModelSource, Scenario};
use crate::error::{Error, Result};
use crate::names::WHEEL_NAMES;

/// Most controller samples a run may take.
pub const MAX_SAMPLES: f64 = 1e6;

impl Scenario {
    /// Checks every value's range, naming the key at fault.
    pub fn validate(&self) -> Result<()> {
        let t = &self.terrain;
        range("terrain.slope_deg", t.slope_deg, 0.0, 45.0)?;
        finite("terrain.ascent_heading_deg", t.ascent_heading_deg)?;
        let r = &self.robot;
        positive("robot.mass_kg", r.mass_kg)?;
        non_negative("robot.payload_kg", r.payload_kg)?;
        positive("robot.yaw_inertia_kg_m2", r.yaw_inertia_kg_m2)?;
        positive("robot.lx_m", r.lx_m)?;
        positive("robot.ly_m", r.ly_m)?;
        let m = &self.motor;
        positive("motor.torque_constant_nm_per_v", m.torque_constant_nm_per_v)?;
        positive("motor.rotor_inertia_kg_m2", m.rotor_inertia_kg_m2)?;
        non_negative("motor.viscous_nm_s_per_rad", m.viscous_nm_s_per_rad)?;
        positive("motor.gear_ratio", m.gear_ratio)?;
        positive("motor.wheel_radius_m", m.wheel_radius_m)?;
        non_negative("motor.stiction_v", m.stiction_v)?;
        non_negative("motor.coulomb_v", m.coulomb_v)?;
        positive("motor.supply_v", m.supply_v)?;
        non_negative("motor.a", m.a)?;
        non_negative("motor.b", m.b)?;
        if m.a == 0.0 && m.b != 0.0 {
            return Err(Error::key(
                "motor.b",
                "needs motor.a: A and B go together (motor.a = 0 takes both from the \
                 physical constants)",
            ));
        }
        non_negative("controller.output_limit_v", self.controller.output_limit_v)?;
        range("motor.delay_s", m.delay_s, 0.0, 1.0)?;
        if m.counts_per_turn == 0 || m.counts_per_turn > 1 << 20 {
            return Err(Error::key(
                "motor.counts_per_turn",
                "must be in [1, 1048576]",
            ));
        }
        let sp = &self.spread;
        for (key, v) in [
            ("spread.torque_constant_scale", &sp.torque_constant_scale),
            ("spread.rotor_inertia_scale", &sp.rotor_inertia_scale),
        ] {
            for x in v {
                range(key, *x, 1e-3, 1e3)
                    .map_err(|_| Error::key(key, "each must be in [0.001, 1000]"))?;
            }
        }
        for (key, v) in [
            ("spread.viscous_scale", &sp.viscous_scale),
            ("spread.stiction_scale", &sp.stiction_scale),
            ("spread.coulomb_scale", &sp.coulomb_scale),
        ] {
            for x in v {
                range(key, *x, 0.0, 1e3)
                    .map_err(|_| Error::key(key, "each must be in [0, 1000]"))?;
            }
        }
        for (i, wheel) in WHEEL_NAMES.iter().enumerate() {
            let stiction = m.stiction_v * sp.stiction_scale[i];
            let coulomb = m.coulomb_v * sp.coulomb_scale[i];
            if coulomb > stiction {
                return Err(Error::key(
                    "motor.coulomb_v",
                    format!(
                        "Coulomb friction of motor {wheel} ({coulomb} V) exceeds its stiction ({stiction} V)"
                    ),
                ));
            }
            let d = m.delay_s + sp.delay_offset_s[i];
            if !(d.is_finite() && (0.0..=1.0).contains(&d)) {
                return Err(Error::key(
                    "spread.delay_offset_s",
                    format!("delay of motor {wheel} would be {d} s, outside [0, 1]"),
                ));
            }
        }
        let tr = &self.trajectory;
        range("trajectory.distance_m", tr.distance_m, -100.0, 100.0)?;
        finite("trajectory.heading_deg", tr.heading_deg)?;
        positive("trajectory.v_max_m_s", tr.v_max_m_s)?;
        positive("trajectory.a_max_m_s2", tr.a_max_m_s2)?;
        range("trajectory.rotation_deg", tr.rotation_deg, -3600.0, 3600.0)?;
        positive("trajectory.yaw_rate_max_deg_s", tr.yaw_rate_max_deg_s)?;
        positive("trajectory.yaw_accel_max_deg_s2", tr.yaw_accel_max_deg_s2)?;
        non_negative("trajectory.hold_s", tr.hold_s)?;
        let c = &self.controller;
        range("controller.ts_s", c.ts_s, 1e-4, 1.0)?;
        positive("controller.model_mass_kg", c.model_mass_kg)?;
        let f = &self.friction;
        non_negative("friction.min_v", f.min_v)?;
        non_negative("friction.coulomb_v", f.coulomb_v)?;
        non_negative("friction.band_pulses", f.band_pulses)?;
        if f.enabled && f.min_v > m.supply_v {
            return Err(Error::key(
                "friction.min_v",
                "must not exceed motor.supply_v",
            ));
        }
        if self.sim.substeps == 0 || self.sim.substeps > 1000 {
            return Err(Error::key("sim.substeps", "must be in [1, 1000]"));
        }
        let fa = &self.faults;
        let ts = self.controller.ts_s;
        if !(fa.sample_jitter_s.is_finite()
            && fa.sample_jitter_s >= 0.0
            && fa.sample_jitter_s < 0.5 * ts)
        {
            return Err(Error::key(
                "faults.sample_jitter_s",
                format!(
                    "must be in [0, controller.ts_s/2) = [0, {}) (got {})",
                    0.5 * ts,
                    fa.sample_jitter_s
                ),
            ));
        }
        if !(fa.missed_sample_rate.is_finite() && (0.0..1.0).contains(&fa.missed_sample_rate)) {
            return Err(Error::key(
                "faults.missed_sample_rate",
                format!("must be in [0, 1) (got {})", fa.missed_sample_rate),
            ));
        }
        if !(fa.missed_sample_burst.is_finite()
            && (1.0..=MAX_SAMPLES).contains(&fa.missed_sample_burst))
        {
            return Err(Error::key(
                "faults.missed_sample_burst",
                format!(
                    "must be in [1, {MAX_SAMPLES}] samples (got {})",
                    fa.missed_sample_burst
                ),
            ));
        }
        if !(fa.compute_latency_s.is_finite()
            && fa.compute_latency_s >= 0.0
            && fa.compute_latency_s < ts)
        {
            return Err(Error::key(
                "faults.compute_latency_s",
                format!(
                    "must be in [0, controller.ts_s) = [0, {ts}) (got {})",
                    fa.compute_latency_s
                ),
            ));
        }
        range(
            "faults.encoder_glitch_rate",
            fa.encoder_glitch_rate,
            0.0,
            1.0,
        )?;
        range("faults.encoder_drop_rate", fa.encoder_drop_rate, 0.0, 1.0)?;
        range(
            "faults.encoder_extra_rate",
            fa.encoder_extra_rate,
            0.0,
            1.0 - fa.encoder_drop_rate,
        )
        .map_err(|_| {
            Error::key(
                "faults.encoder_extra_rate",
                format!(
                    "must be in [0, 1 - faults.encoder_drop_rate] = [0, {}] (got {})",
                    1.0 - fa.encoder_drop_rate,
                    fa.encoder_extra_rate
                ),
            )
        })?;
        non_negative("faults.stall_from_s", fa.stall_from_s)?;
        non_negative("faults.stall_to_s", fa.stall_to_s)?;
        if fa.stall_to_s < fa.stall_from_s {
            return Err(Error::key(
                "faults.stall_to_s",
                format!(
                    "must not be before faults.stall_from_s ({} s; got {} s)",
                    fa.stall_from_s, fa.stall_to_s
                ),
            ));
        }
        range("faults.extra_delay_s", fa.extra_delay_s, 0.0, 1.0)?;
        range(
            "faults.backlash_rad",
            fa.backlash_rad,
            0.0,
            std::f64::consts::TAU,
        )?;
        for (i, wheel) in WHEEL_NAMES.iter().enumerate() {
            let d = m.delay_s + sp.delay_offset_s[i] + fa.extra_delay_s;
            if d > 1.0 {
                return Err(Error::key(
                    "faults.extra_delay_s",
                    format!("delay of motor {wheel} would be {d} s, beyond 1 s"),
                ));
            }
        }
        let md = &self.model;
        if md.source == ModelSource::Identified {
            positive("model.a", md.a)?;
            positive("model.b", md.b)?;
        } else {
            finite("model.a", md.a)?;
            finite("model.b", md.b)?;
        }
        range("model.delay_s", md.delay_s, 0.0, 1.0)?;
        positive("model.lambda_s", md.lambda_s)?;
        let ex = &self.excitation;
        range("excitation.sample_s", ex.sample_s, 1e-5, 1.0)?;
        non_negative("excitation.rest_s", ex.rest_s)?;
        non_negative("excitation.min_v", ex.min_v)?;
        positive("excitation.max_v", ex.max_v)?;
        if ex.min_v > ex.max_v {
            return Err(Error::key(
                "excitation.min_v",
                format!("must not exceed excitation.max_v ({})", ex.max_v),
            ));
        }
        if ex.max_v > m.supply_v {
            return Err(Error::key(
                "excitation.max_v",
                format!("must not exceed motor.supply_v ({})", m.supply_v),
            ));
        }
        if ex.levels == 0 || ex.levels > 100 {
            return Err(Error::key("excitation.levels", "must be in [1, 100]"));
        }
        positive("excitation.on_s", ex.on_s)?;
        non_negative("excitation.off_s", ex.off_s)?;
        range("excitation.ramp_v", ex.ramp_v, 0.0, m.supply_v)?;
        positive("excitation.ramp_s", ex.ramp_s)?;
        if ex.enabled {
            let total = ex.duration_s();
            if total > 3600.0 {
                return Err(Error::key(
                    "excitation",
                    format!("the protocol would last {total:.0} s (more than an hour)"),
                ));
            }
            let samples = total / ex.sample_s;
            if samples > MAX_SAMPLES {
                return Err(Error::key(
                    "excitation.sample_s",
                    format!("the run would need {samples:.0} samples (more than {MAX_SAMPLES})"),
                ));
            }
            return Ok(());
        }
        let total = self.duration_s()?;
        if total > 3600.0 {
            return Err(Error::key(
                "trajectory",
                format!("the run would last {total:.0} s (more than an hour)"),
            ));
        }
        let samples = total / c.ts_s;
        if samples > MAX_SAMPLES {
            return Err(Error::key(
                "controller.ts_s",
                format!("the run would need {samples:.0} samples (more than {MAX_SAMPLES})"),
            ));
        }
        Ok(())
    }
}

fn finite(key: &str, x: f64) -> Result<f64> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(Error::key(key, "must be finite"))
    }
}

fn positive(key: &str, x: f64) -> Result<f64> {
    finite(key, x)?;
    if x > 0.0 {
        Ok(x)
    } else {
        Err(Error::key(key, format!("must be > 0 (got {x})")))
    }
}

fn non_negative(key: &str, x: f64) -> Result<f64> {
    finite(key, x)?;
    if x >= 0.0 {
        Ok(x)
    } else {
        Err(Error::key(key, format!("must be >= 0 (got {x})")))
    }
}

fn range(key: &str, x: f64, lo: f64, hi: f64) -> Result<f64> {
    finite(key, x)?;
    if (lo..=hi).contains(&x) {
        Ok(x)
    } else {
        Err(Error::key(
            key,
            format!("must be in [{lo}, {hi}] (got {x})"),
        ))
    }
}
