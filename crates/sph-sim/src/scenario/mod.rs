//! Scenarios: robot, motors, terrain, trajectory, controller, friction
//! compensator and faults, in TOML.
//!
//! A scenario file may give only the keys it changes; every other key comes
//! from the `paper` scenario (or from the built-in named by an optional
//! top-level `base = "NAME"`). An unknown key, a value of the wrong type or
//! a value out of range is an [`Error::Scenario`](crate::Error::Scenario) naming the dotted key
//! (`terrain.slope_deg`) and the reason.
//!
//! ```
//! use sph_sim::Scenario;
//! let s = Scenario::from_toml_str("[terrain]\nslope_deg = 10\n").unwrap();
//! assert_eq!(s.terrain.slope_deg, 10.0);
//! assert_eq!(s.robot.payload_kg, 3.28); // the rest is the paper's
//! let e = Scenario::from_toml_str("[terrain]\nslop_deg = 10\n").unwrap_err();
//! assert_eq!(e.to_string(), "terrain.slop_deg: unknown key");
//! ```
//!
//! **Frames.** The terrain is an inclined plane; the world frame lies in the
//! plane with its x axis along the robot's initial heading. Gravity acts
//! down the steepest descent, `terrain.ascent_heading_deg` gives the
//! direction of steepest *ascent* in that frame (0 = straight ahead is
//! uphill, 180 = downhill, 90 = uphill to the robot's left). Motor angles are
//! motor-shaft radians (`x = R·θ/n`, docs/frames-and-units.md).
//!
//! | file | idea |
//! |---|---|
//! | `spec` | the sections, their keys, units and defaults |
//! | `builtin` | the named scenarios |
//! | `toml` | TOML in and out, partial documents, dotted overrides |
//! | `validate` | every key's range |
//! | `derived` | what a scenario implies: move, duration, controller, drive |
//! | `excitation` | the open-loop protocol in time |

mod builtin;
mod derived;
mod excitation;
mod spec;
mod toml;
mod validate;

pub use self::toml::{keys, NumberKey};
pub use builtin::BUILTIN_NAMES;
pub use derived::{MotorScheme, DELAY_LINE};
pub use spec::{
    ControllerSpec, ExcitationSpec, FaultSpec, FrictionSpec, InBandChoice, IntegratorChoice,
    KickModelChoice, ModelPreset, ModelSource, ModelSpec, MotorSpec, OverrunMode, RobotSpec,
    Scenario, SimSpec, Spread, StallWheel, Terrain, TrajectorySpec,
};
pub use validate::MAX_SAMPLES;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::Error;

    #[test]
    fn every_builtin_round_trips_through_toml() {
        for name in BUILTIN_NAMES {
            let s = Scenario::builtin(name).unwrap();
            let text = s.to_toml().unwrap();
            let back = Scenario::from_toml_str(&text).unwrap();
            assert_eq!(back, s, "{name}");
            s.validate().unwrap();
        }
    }

    #[test]
    fn contract_keys_exist() {
        let k = keys(&Scenario::paper()).unwrap();
        for key in [
            "terrain.slope_deg",
            "terrain.ascent_heading_deg",
            "robot.mass_kg",
            "robot.payload_kg",
            "trajectory.distance_m",
            "trajectory.heading_deg",
            "trajectory.v_max_m_s",
            "trajectory.a_max_m_s2",
            "trajectory.hold_s",
            "controller.scheme",
            "controller.ts_s",
            "friction.in_band",
        ] {
            assert!(k.contains_key(key), "{key}");
        }
    }

    #[test]
    fn partial_file_takes_the_rest_from_paper_or_base() {
        let s =
            Scenario::from_toml_str("robot.payload_kg = 0\n[trajectory]\nhold_s = 1.5").unwrap();
        assert_eq!(s.robot.payload_kg, 0.0);
        assert_eq!(s.trajectory.hold_s, 1.5);
        assert_eq!(s.terrain.slope_deg, 15.0);
        assert_eq!(s.name, "paper");
        let s = Scenario::from_toml_str("base = \"turning\"\nterrain.slope_deg = 5").unwrap();
        assert_eq!(s.trajectory.rotation_deg, 90.0);
        assert_eq!(s.terrain.slope_deg, 5.0);
    }

    #[test]
    fn errors_name_the_key_and_reason_on_one_line() {
        let cases: &[(&str, &str)] = &[
            ("[terrain]\nslop_deg = 1", "terrain.slop_deg: unknown key"),
            (
                "[terrain]\nslope_deg = \"steep\"",
                "terrain.slope_deg: expected a number, found a string",
            ),
            (
                "terrain.slope_deg = 60",
                "terrain.slope_deg: must be in [0, 45] (got 60)",
            ),
            ("robot.mass_kg = -1", "robot.mass_kg: must be > 0 (got -1)"),
            (
                "trajectory.v_max_m_s = nan",
                "trajectory.v_max_m_s: must be finite",
            ),
            (
                "controller.scheme = \"pid\"",
                "controller.scheme: unknown scheme `pid`",
            ),
            (
                "friction.in_band = \"hold\"",
                "friction.in_band: `hold` is not one of",
            ),
            (
                "spread.stiction_scale = [1, 1]",
                "spread.stiction_scale: expected 4 values, found 2",
            ),
            (
                "motor.counts_per_turn = -4",
                "motor.counts_per_turn: must be in [0,",
            ),
            (
                "motor.counts_per_turn = 0",
                "motor.counts_per_turn: must be in [1,",
            ),
            ("base = \"moon\"", "base: unknown built-in scenario `moon`"),
            ("[bogus]\nx = 1", "bogus: unknown key"),
            ("terrain = 3", "terrain: expected a table, found an integer"),
        ];
        for (text, want) in cases {
            let e = Scenario::from_toml_str(text).unwrap_err();
            let msg = e.to_string();
            assert!(
                msg.starts_with(want),
                "{text:?}: got {msg:?}, want {want:?}"
            );
            assert!(!msg.contains('\n'), "{msg:?}");
            assert!(e.is_input_error());
        }
        let e = Scenario::from_toml_str("terrain.slope_deg = = 3").unwrap_err();
        assert!(matches!(e, Error::Parse { line: 1, .. }), "{e}");
        assert!(!e.to_string().contains('\n'));
    }

    #[test]
    fn number_keys_are_resolved_or_refused_by_name() {
        let s = Scenario::paper();
        let k = s.number_key("terrain.slope_deg").unwrap();
        assert!(!k.is_integer());
        let mut t = s.to_table().unwrap();
        k.set(&mut t, 7.5);
        let d = s.number_key("spread.delay_offset_s[2]").unwrap();
        d.set(&mut t, 0.001);
        let n = s.number_key("sim.substeps").unwrap();
        assert!(n.is_integer());
        n.set(&mut t, 9.6);
        let back = Scenario::from_table(t).unwrap();
        assert_eq!(back.terrain.slope_deg, 7.5);
        assert_eq!(back.spread.delay_offset_s, [0.0, 0.0, 0.001, 0.0]);
        assert_eq!(back.sim.substeps, 10);
        for (key, want) in [
            ("terrain.slop_deg", "terrain.slop_deg: unknown key"),
            (
                "controller.scheme",
                "controller.scheme: holds a string, not a number",
            ),
            (
                "spread.stiction_scale",
                "spread.stiction_scale: holds 4 values",
            ),
            (
                "spread.stiction_scale[4]",
                "spread.stiction_scale[4]: index 4 out of range",
            ),
            (
                "terrain.slope_deg[0]",
                "terrain.slope_deg[0]: holds a number, not an array",
            ),
            ("terrain", "terrain: holds a table, not a number"),
            ("terrain..x", "terrain..x: empty key segment"),
            (
                "spread.stiction_scale[x]",
                "spread.stiction_scale[x]: expected KEY[INDEX]",
            ),
        ] {
            let e = s.number_key(key).unwrap_err().to_string();
            assert!(e.starts_with(want), "{key}: {e}");
        }
    }

    #[test]
    fn overrides_and_assignments() {
        let s = Scenario::paper()
            .with_overrides([("terrain.slope_deg", ::toml::Value::Float(5.0))])
            .unwrap();
        assert_eq!(s.terrain.slope_deg, 5.0);
        let s = Scenario::paper()
            .with_assignments(&[
                "controller.scheme=sp-pid",
                "friction.in_band = \"hold-last\"",
                "robot.payload_kg=0",
            ])
            .unwrap();
        assert_eq!(s.controller.scheme, sph_core::SchemeName::SpPid);
        assert_eq!(s.friction.in_band, InBandChoice::HoldLast);
        assert_eq!(s.robot.payload_kg, 0.0);
        let e = Scenario::paper()
            .with_assignments(&["terrain.nope=1"])
            .unwrap_err();
        assert_eq!(e.key_name(), Some("terrain.nope"));
    }
}
