//! Issue 9: the `identify` scenario's log, identified, gives the simulated
//! robot's true parameters; the written configuration runs a tuned SP-H.

use std::path::PathBuf;
use std::process::Command;

use sph_sim::tune::identify_log;
use sph_sim::SchemeName;
use sph_sim::{read_log, ModelSource, Scenario};

fn scratch_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sph-sim-tune-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// ±2 pulses of travel, mm (2 · π/2 rad · R/n).
const BAND_MM: f64 = 2.0 * core::f64::consts::FRAC_PI_2 * 0.038 / 75.0 * 1e3;

/// The identification round trip (two commands), through the binary: `sph-sim run identify
/// --out id.mcap`, then `sph-sim identify id.mcap --json --write-config
/// ctl.toml`; then the configuration is run as a scenario.
#[test]
fn identify_scenario_log_recovers_the_robot_and_its_config_tunes_sp_h() {
    let dir = scratch_dir("roundtrip");
    let bin = || Command::new(env!("CARGO_BIN_EXE_sph-sim"));
    let out = bin()
        .current_dir(&dir)
        .args(["run", "identify", "--out", "id.mcap"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let log = read_log(&dir.join("id.mcap")).unwrap();
    assert_eq!(log.runs.len(), 1);
    let s = log.runs[0].scenario.clone();
    assert_eq!(s, Scenario::builtin("identify").unwrap());
    // Its metrics read back as stored; no compensator acted.
    assert_eq!(log.runs[0].stored_metrics.friction, "none");
    assert_eq!(log.runs[0].metrics().unwrap(), log.runs[0].stored_metrics);
    let t = &log.runs[0]
        .channel("motor/fl")
        .unwrap()
        .field("t_s")
        .unwrap()
        .clone();
    assert!((t[1] - t[0] - 0.001).abs() < 1e-12, "logged at 1 ms");

    // The truth, by hand from the scenario's numbers (eq. 7, motor frame):
    // J = J_m + M·R²/(4·n²) with the robot's mass shared by the 4 wheels.
    let m = &s.motor;
    let mass = s.robot.mass_kg + s.robot.payload_kg;
    let j = m.rotor_inertia_kg_m2
        + mass * m.wheel_radius_m * m.wheel_radius_m / (4.0 * m.gear_ratio * m.gear_ratio);
    let (a, b, l) = (
        m.torque_constant_nm_per_v / j,
        m.viscous_nm_s_per_rad / j,
        m.delay_s,
    );
    // Table 1 (3.8 kg): A0 = 1631.32, B0 = 19.97.
    assert!(
        (a - 1631.32).abs() < 0.5 && (b - 19.97).abs() < 0.01,
        "{a} {b}"
    );

    let out = bin()
        .current_dir(&dir)
        .args([
            "identify",
            "id.mcap",
            "--json",
            "--write-config",
            "ctl.toml",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["run"], "open-loop");
    let motors = v["motors"].as_array().unwrap();
    assert_eq!(motors.len(), 4);
    for (mo, name) in motors.iter().zip(["fl", "fr", "bl", "br"]) {
        assert_eq!(mo["motor"], name);
        let f = |k: &str| mo[k].as_f64().unwrap_or_else(|| panic!("{name}.{k}"));
        let g = |k: &str| {
            mo["eq10"][k]
                .as_f64()
                .unwrap_or_else(|| panic!("{name}.eq10.{k}"))
        };
        let (ea, eb, el) = ((f("a") - a) / a, (f("b") - b) / b, f("delay_s") - l);
        eprintln!(
            "{name}: true A {a:.2} B {b:.3} L {l:.4} | LS A {:.2} ({:+.2} %) B {:.3} ({:+.2} %) L {:.4} ({:+.2} ms) Vs {:.3} Vk {:.4} | eq10 A {:.1} ({:+.1} %) B {:.2} ({:+.1} %) L {:.4}",
            f("a"), 1e2 * ea, f("b"), 1e2 * eb, f("delay_s"), 1e3 * el, f("stiction_v"), f("coulomb_v"),
            g("a"), 1e2 * (g("a") - a) / a, g("b"), 1e2 * (g("b") - b) / b, g("delay_s")
        );
        assert!(ea.abs() < 0.02, "{name}: A off by {:.2} %", 1e2 * ea);
        assert!(eb.abs() < 0.02, "{name}: B off by {:.2} %", 1e2 * eb);
        assert!(el.abs() < 0.002, "{name}: L off by {:.2} ms", 1e3 * el);
        assert!((f("coulomb_v") - m.coulomb_v).abs() < 0.03);
        assert!((f("stiction_v") - m.stiction_v).abs() < 0.03);
        assert_eq!(f("steps") as u32, 2 * s.excitation.levels);
        // The paper's eq. 10 method is reported beside it, and is worse.
        assert!(((g("a") - a) / a).abs() > ea.abs());
    }
    let mean = |k: &str| v["mean"][k].as_f64().unwrap();

    // The written configuration round-trips into a scenario ...
    let cfg_path = dir.join("ctl.toml");
    let tuned = Scenario::from_path(&cfg_path).unwrap();
    assert_eq!(tuned.model.source, ModelSource::Identified);
    assert_eq!(tuned.model.a, mean("a"));
    assert_eq!(tuned.model.b, mean("b"));
    assert_eq!(tuned.model.delay_s, mean("delay_s"));
    assert_eq!(tuned.friction.coulomb_v, mean("coulomb_v"));
    assert_eq!(tuned.terrain, Scenario::paper().terrain);
    let applied = Scenario::paper().with_file(&cfg_path).unwrap();
    assert_eq!(applied.model, tuned.model);
    // ... the controller is built on the identified model with the paper's gains ...
    let cfg = tuned.smith_config().unwrap();
    assert_eq!(cfg.model.a, mean("a"));
    let kp = mean("b") * mean("b") / (4.0 * mean("a"));
    assert!((cfg.gains.kp - kp).abs() < 1e-12 * kp);
    // ... and SP-H on the paper's ramp ends inside the ±2-pulse band.
    let r = sph_sim::simulate(&tuned, Some(SchemeName::SpH)).unwrap();
    assert!(r.metrics.sse_mm <= BAND_MM, "SSE {} mm", r.metrics.sse_mm);
    assert!(
        r.metrics.hold_band_mm <= BAND_MM,
        "band {} mm",
        r.metrics.hold_band_mm
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn unsuitable_logs_and_bad_keys_are_errors() {
    let dir = scratch_dir("errors");
    // A closed-loop run holds no voltage step from rest.
    let p = dir.join("closed.mcap");
    let s = Scenario::paper()
        .with_assignments(&["trajectory.distance_m = 0.05", "trajectory.hold_s = 0.2"])
        .unwrap();
    sph_sim::run(&s, Some(SchemeName::SpH), Some(&p)).unwrap();
    let log = read_log(&p).unwrap();
    let e = identify_log(&log, None).unwrap_err();
    assert!(e.is_input_error(), "{e}");
    assert!(e.to_string().starts_with("identify "), "{e}");
    let e = identify_log(&log, Some("sp-pid")).unwrap_err();
    assert!(e.to_string().contains("no run `sp-pid`"), "{e}");

    // Scenario keys of the open-loop mode and the model are validated.
    for (text, want) in [
        ("excitation.max_v = 9", "excitation.max_v: must not exceed"),
        ("excitation.levels = 0", "excitation.levels: must be in"),
        ("excitation.sample_s = 0", "excitation.sample_s: must be in"),
        ("excitation.min_v = 7", "excitation.min_v: must not exceed"),
        (
            "model.source = \"identified\"\nmodel.a = 0",
            "model.a: must be > 0",
        ),
        (
            "model.source = \"guessed\"",
            "model.source: `guessed` is not one of",
        ),
        ("model.lambda_s = -1", "model.lambda_s: must be > 0"),
    ] {
        let e = Scenario::from_toml_str(text).unwrap_err();
        assert!(e.to_string().starts_with(want), "{text:?}: {e}");
    }
    // An open-loop scenario runs no scheme.
    let e = sph_sim::simulate(
        &Scenario::builtin("identify").unwrap(),
        Some(SchemeName::SpH),
    )
    .unwrap_err();
    assert_eq!(e.key_name(), Some("excitation.enabled"));
    // A --config file may not name a base.
    let c = dir.join("based.toml");
    std::fs::write(&c, "base = \"flat\"\n").unwrap();
    assert_eq!(
        Scenario::paper().with_file(&c).unwrap_err().key_name(),
        Some("base")
    );

    // The CLI: clear one-line errors, exit 2 for unsuitable input, 1 for unreadable files.
    let bin = || Command::new(env!("CARGO_BIN_EXE_sph-sim"));
    let out = bin().arg("identify").arg(&p).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(
        err.starts_with("sph-sim: error: identify ") && err.lines().count() == 1,
        "{err}"
    );
    let junk = dir.join("junk.mcap");
    std::fs::write(&junk, b"not an mcap").unwrap();
    let out = bin().arg("identify").arg(&junk).output().unwrap();
    assert_eq!(out.status.code(), Some(1));
    let out = bin()
        .args(["compare", "identify", "--no-log"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    std::fs::remove_dir_all(&dir).unwrap();
}
