//! A motor given by its plant (`[motor] a, b, delay_s, supply_v,
//! counts_per_turn`), not by physical constants: the simulator runs exactly
//! that plant, the controller's model is it, the controller's limit is
//! separate from the supply, old key names still read, contradictions are
//! refused naming the key (`run` / `export --rust|--c` of the file, and
//! the template's committed record: tests/motor_config.rs at the top).
//! Two motors: the one of `examples/template/motor.toml` (A = 500, B = 8,
//! L = 0.12 s, Ts = 25 ms, ±12 V, 1,024 counts) and a faster one of this
//! test's choosing.

use sph_sim::Scenario;
use sph_sim::SchemeName;

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");

fn template_motor() -> Scenario {
    Scenario::from_path(std::path::Path::new(&format!(
        "{ROOT}/examples/template/motor.toml"
    )))
    .unwrap()
}

/// A second motor: A = 2400 rad/(V·s²), B = 30 1/s, L = 0.018 s at
/// Ts = 5 ms (3.6 samples), ±24 V, 4,096 counts, on flat ground.
const FAST: &str = "
[terrain]
slope_deg = 0
[motor]
a = 2400
b = 30
delay_s = 0.018
supply_v = 24
counts_per_turn = 4096
[controller]
ts_s = 0.005
";

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn the_simulated_plant_and_the_model_are_the_given_motor() {
    for (s, a, b, l, supply, limit, counts) in [
        (template_motor(), 500.0, 8.0, 0.12, 12.0, 11.0, 1024),
        (
            Scenario::from_toml_str(FAST).unwrap(),
            2400.0,
            30.0,
            0.018,
            24.0,
            24.0,
            4096,
        ),
    ] {
        // The physics each wheel integrates: eq. 7 at the total mass gives
        // back A and B (J_m and ν were derived for it).
        let p = s.motor_physics().unwrap();
        let plant = p.plant(s.total_mass_kg(), s.motor.delay_s).unwrap();
        assert!(
            rel(plant.a, a) < 1e-12 && rel(plant.b, b) < 1e-12,
            "{plant:?}"
        );
        let m = s.robot_model().unwrap();
        assert_eq!(m.motors[0].rotor_inertia_kg_m2, s.motor.rotor_inertia_kg_m2);
        assert_eq!(m.motors[0].saturation_v, supply);
        assert_eq!(m.motors[0].delay_s, l);
        // The controller's model is the motor itself, its limit its own.
        let cfg = s.smith_config().unwrap();
        assert_eq!((cfg.model.a, cfg.model.b, cfg.model.delay_s), (a, b, l));
        assert_eq!(cfg.output_limit_v, limit);
        let drive = s.motor_drive(SchemeName::SpH).unwrap();
        assert_eq!(drive.saturation().limit_v(), supply);
        // One delay key: model.delay_s holds motor.delay_s.
        assert_eq!(s.model.delay_s, l);
        let enc = s.encoder().unwrap();
        assert!(rel(enc.rad_per_count(), std::f64::consts::TAU / counts as f64) < 1e-15);
        // Written and read back: the same scenario.
        let back = Scenario::from_toml_str(&s.to_toml().unwrap()).unwrap();
        assert_eq!(back, s);
    }
}

#[test]
fn old_keys_read_and_contradictions_are_refused_by_name() {
    // motor.saturation_v is the old name of motor.supply_v.
    let s = Scenario::from_toml_str("motor.saturation_v = 10").unwrap();
    assert_eq!(s.motor.supply_v, 10.0);
    assert_eq!(s.smith_config().unwrap().output_limit_v, 10.0);
    // model.delay_s with an identified model is that model's delay.
    let s = Scenario::from_toml_str(
        "[model]\nsource = \"identified\"\na = 1500\nb = 18\ndelay_s = 0.06\n",
    )
    .unwrap();
    assert_eq!(s.smith_config().unwrap().model.delay_s, 0.06);
    // A physics model follows motor.delay_s, which model.delay_s holds.
    let s = Scenario::from_toml_str("motor.delay_s = 0.07\nmodel.delay_s = 0.07").unwrap();
    assert_eq!(s.smith_config().unwrap().model.delay_s, 0.07);
    for (text, want) in [
        (
            "[motor]\nsaturation_v = 10\nsupply_v = 12",
            "motor.saturation_v: the old name of motor.supply_v",
        ),
        (
            "model.delay_s = 0.2",
            "model.delay_s: read only with model.source = \"identified\"; the delay is motor.delay_s",
        ),
        (
            "[motor]\na = 500\nb = 8\nrotor_inertia_kg_m2 = 1e-5",
            "motor.rotor_inertia_kg_m2: derived from motor.a and motor.b",
        ),
        ("motor.b = 8", "motor.b: needs motor.a"),
        ("motor.a = -1", "motor.a: must be >= 0"),
        (
            "controller.output_limit_v = -1",
            "controller.output_limit_v: must be >= 0",
        ),
        // A = 1e6 would need a negative rotor inertia with this robot.
        ("motor.a = 1e6", "motor.a: A = 1000000 rad/(V·s²) needs a rotor inertia"),
    ] {
        let e = Scenario::from_toml_str(text).unwrap_err().to_string();
        assert!(e.starts_with(want), "{text:?}: {e}");
        assert!(!e.contains('\n'), "{e}");
    }
    // Giving the derived constants with their derived values is accepted
    // (what a written scenario holds).
    let s = template_motor();
    let again = Scenario::paper()
        .with_overrides([
            ("motor.a", toml::Value::Float(500.0)),
            ("motor.b", toml::Value::Float(8.0)),
            (
                "motor.rotor_inertia_kg_m2",
                toml::Value::Float(s.motor.rotor_inertia_kg_m2),
            ),
        ])
        .unwrap();
    assert_eq!(again.motor.rotor_inertia_kg_m2, s.motor.rotor_inertia_kg_m2);
}
