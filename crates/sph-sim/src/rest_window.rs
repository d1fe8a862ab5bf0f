//! The rest-state window of sp-pid (zero inside the
//! band): where on the scenario's slope it can stop for good.
//!
//! sp-pid can rest outside the friction compensator's band
//! because the wheels stay stuck while the net voltage is under the stiction
//! break-away. At rest (wheel stopped, every state constant) with a PID
//! command `V_r`:
//! - the PID's integrator is constant, so its input `e − δ` is zero, and the
//!   model fed with `V_r` turns at `(A0/B0)·V_r`, so `δ = ŷ − ŷ_L =
//!   (A0/B0)·L0·V_r`: the measured error is `e = (A0/B0)·L0·V_r`;
//! - outside the band (`|e| > e_min`) the compensator outputs `V_c(V_r)`
//!   (eq. 38, rows 2 and 3), and the wheel stays stuck while
//!   `|V_c − V_d| ≤ V_s` (`V_d` the slope load along the travel, `V_s` the
//!   stiction break-away).
//!
//! So the rest states are the errors `e = (A0/B0)·L0·V_r` with `|e| > e_min`
//! and `|V_c(V_r) − V_d| ≤ V_s`. On the paper's setup (15°, 7.08 kg:
//! `V_d = 1.31 V`, `V_f^K = 0.2898 V`, `V_s = 0.85 V`) that is a measured
//! error in `(π, 8.22]` rad; the encoder truncates, so the true position is
//! up to one pulse closer: 0.80–4.17 mm short of the target. Where in it a
//! run stops depends on the approach. Computed from the scenario's model
//! (the predictor's A0, B0, L0), friction and load values; the in-band rule
//! is irrelevant (it acts only inside the band).

use serde::{Deserialize, Serialize};

use crate::{Error, Result, Scenario};

/// sp-pid's rest states outside the band.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RestWindow {
    /// Slope load along the direction of travel at each motor, V (> 0:
    /// opposes the motion).
    pub load_v: f64,
    /// Smallest measured error of a rest state, rad (exclusive when it is
    /// the band edge).
    pub measured_min_rad: f64,
    /// Largest measured error of a rest state, rad.
    pub measured_max_rad: f64,
    /// The same window as true position error along the travel, mm (> 0:
    /// short of the target): the truncating encoder reads up to one pulse
    /// behind a forward-moving wheel, so the lower end is one pulse lower.
    pub position_min_mm: f64,
    /// Largest true position error, mm.
    pub position_max_mm: f64,
}

/// The interval `[lo, hi]` of `V_r > 0` (then mirrored) in which the wheel
/// stays stuck, for one compensator row.
fn clip(lo: f64, hi: f64, a: f64, b: f64) -> Option<(f64, f64)> {
    let (l, h) = (lo.max(a), hi.min(b));
    (l <= h).then_some((l, h))
}

impl Scenario {
    /// sp-pid's rest-state window on this scenario (see the
    /// module docs), or `None` without a friction compensator or when no
    /// rest state lies outside the band (e.g. on flat ground with
    /// `V_f^K + V_s` under the band's PID command).
    pub fn rest_window(&self) -> Result<Option<RestWindow>> {
        let f = &self.friction;
        if !f.enabled {
            return Ok(None);
        }
        let cfg = self.smith_config()?;
        let m = cfg.model;
        let gain = m.a / m.b * m.delay_s; // e per volt of V_r at rest, rad/V
        let motor = &self.motor;
        let physics = sph_core::MotorPhysics::new(
            motor.torque_constant_nm_per_v,
            motor.rotor_inertia_kg_m2,
            motor.viscous_nm_s_per_rad,
            motor.gear_ratio,
            motor.wheel_radius_m,
        )
        .map_err(|e| Error::core("motor", e))?;
        let t = &self.trajectory;
        let along = (self.terrain.ascent_heading_deg - t.heading_deg)
            .to_radians()
            .cos()
            * t.distance_m.signum();
        let load = physics
            .slope_load_v(self.total_mass_kg(), self.terrain.slope_deg.to_radians())
            .map_err(|e| Error::core("terrain", e))?
            * along;
        let band = f.band_pulses * self.encoder()?.rad_per_count();
        let (vs, vk, vmin) = (motor.stiction_v, f.coulomb_v, f.min_v);
        let knee = (vmin - vk).max(0.0);
        // V_r intervals (V) where the wheel stays stuck, by row.
        let mut vr: Vec<(f64, f64)> = Vec::new();
        let big = f64::INFINITY;
        // V_r > 0: row 3 (V_c = V_r + V_fK) above the knee, row 2 (V_fmin) below.
        if let Some(i) = clip(load - vk - vs, load - vk + vs, knee, big) {
            vr.push(i);
        }
        if (vmin - load).abs() <= vs && knee > 0.0 {
            vr.push((0.0, knee));
        }
        // V_r < 0: row 3 (V_c = V_r − V_fK) below −knee, row 2 (−V_fmin).
        if let Some(i) = clip(load + vk - vs, load + vk + vs, -big, -knee) {
            vr.push(i);
        }
        if (-vmin - load).abs() <= vs && knee > 0.0 {
            vr.push((-knee, 0.0));
        }
        // As errors, outside the band: the hull of what is left.
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        for (a, b) in vr {
            let (ea, eb) = (gain * a, gain * b);
            if eb > band {
                lo = lo.min(ea.max(band));
                hi = hi.max(eb);
            }
            if ea < -band {
                lo = lo.min(ea);
                hi = hi.max(eb.min(-band));
            }
        }
        if lo > hi {
            return Ok(None);
        }
        let pulse = self.encoder()?.rad_per_count();
        let mm = 1e3 * physics.travel_m_per_rad();
        Ok(Some(RestWindow {
            load_v: load,
            measured_min_rad: lo,
            measured_max_rad: hi,
            position_min_mm: (lo - pulse) * mm,
            position_max_mm: hi * mm,
        }))
    }
}
