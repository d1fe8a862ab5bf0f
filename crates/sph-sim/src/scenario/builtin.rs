//! The built-in scenarios: the paper's experiment and its variations, by
//! name; and [`Scenario::load`], which takes a built-in name or a file.

use std::path::Path;

use super::Scenario;
use crate::error::{Error, Result};

/// Names accepted by [`Scenario::builtin`].
pub const BUILTIN_NAMES: &[&str] = &[
    "paper", "flat", "downhill", "sideways", "diagonal", "turning", "uneven", "light", "identify",
];

impl Scenario {
    /// The paper's experiment (Section 7); every other scenario starts here.
    pub fn paper() -> Self {
        Scenario::default()
    }

    /// A built-in scenario by name (see [`BUILTIN_NAMES`]).
    pub fn builtin(name: &str) -> Result<Self> {
        let mut s = Scenario::paper();
        let described = |s: &mut Scenario, d: &str| {
            s.name = name.to_string();
            s.description = d.to_string();
        };
        match name {
            "paper" => {}
            "flat" => {
                described(&mut s, "the paper's run on flat ground (7.08 kg, no slope)");
                s.terrain.slope_deg = 0.0;
            }
            "downhill" => {
                described(&mut s, "1 m straight down the 15° ramp, 7.08 kg");
                s.terrain.ascent_heading_deg = 180.0;
            }
            "sideways" => {
                described(
                    &mut s,
                    "1 m to the left, straight up the 15° ramp (the robot stands across it)",
                );
                s.trajectory.heading_deg = 90.0;
                s.terrain.ascent_heading_deg = 90.0;
            }
            "diagonal" => {
                described(
                    &mut s,
                    "1 m at 45° (front-left/back-right wheels idle), 15° ramp ahead",
                );
                s.trajectory.heading_deg = 45.0;
            }
            "turning" => {
                described(&mut s, "a 90° turn in place on the 15° ramp, 7.08 kg");
                s.trajectory.distance_m = 0.0;
                s.trajectory.rotation_deg = 90.0;
            }
            "uneven" => {
                described(
                    &mut s,
                    "the paper's run with four different motors (±10 % gain, ±15 % friction, delay spread)",
                );
                s.spread.torque_constant_scale = [1.1, 0.9, 1.0, 0.95];
                s.spread.rotor_inertia_scale = [1.0, 1.1, 0.9, 1.05];
                s.spread.viscous_scale = [0.9, 1.1, 1.05, 1.0];
                s.spread.stiction_scale = [1.15, 0.85, 1.0, 1.1];
                s.spread.coulomb_scale = [1.1, 0.9, 0.95, 1.15];
                s.spread.delay_offset_s = [0.0, 0.004, -0.003, 0.002];
            }
            "identify" => {
                described(
                    &mut s,
                    "open-loop step tests (Section 4.2) on flat ground, 3.8 kg, logged at 1 ms: \
                     feed the log to `sph-sim identify`",
                );
                s.terrain.slope_deg = 0.0;
                s.robot.payload_kg = 0.0;
                s.excitation.enabled = true;
            }
            "light" => {
                described(
                    &mut s,
                    "the paper's run without the trailer (3.8 kg on the 15° ramp)",
                );
                s.robot.payload_kg = 0.0;
            }
            _ => {
                return Err(Error::key(
                    "scenario",
                    format!(
                        "unknown built-in scenario `{name}` (known: {})",
                        BUILTIN_NAMES.join(", ")
                    ),
                ))
            }
        }
        Ok(s)
    }

    /// A built-in name, or else a path to a TOML file.
    pub fn load(name_or_path: &str) -> Result<Self> {
        if BUILTIN_NAMES.contains(&name_or_path) {
            return Scenario::builtin(name_or_path);
        }
        let p = Path::new(name_or_path);
        if p.exists() || name_or_path.ends_with(".toml") {
            return Scenario::from_path(p);
        }
        Scenario::builtin(name_or_path)
    }
}
