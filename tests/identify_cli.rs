//! The identification round trip through the binary: the `identify`
//! scenario's log, identified, gives the simulated robot's true parameters;
//! the written configuration runs a tuned SP-H.

use sph_sim::{read_log, ModelSource, Scenario};
use sph_tests::{scratch_dir, sph_sim};

/// ±2 pulses of travel, mm (2 · π/2 rad · R/n).
const BAND_MM: f64 = 2.0 * core::f64::consts::FRAC_PI_2 * 0.038 / 75.0 * 1e3;

/// The identification round trip (two commands), through the binary: `sph-sim run identify
/// --out id.mcap`, then `sph-sim identify id.mcap --json --write-config
/// ctl.toml`; then the configuration is run as a scenario.
#[test]
fn identify_scenario_log_recovers_the_robot_and_its_config_tunes_sp_h() {
    let dir = scratch_dir("identify-roundtrip");
    let out = sph_sim()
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

    let out = sph_sim()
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
    let r = sph_sim::simulate(&tuned, Some(sph_sim::SchemeName::SpH)).unwrap();
    assert!(r.metrics.sse_mm <= BAND_MM, "SSE {} mm", r.metrics.sse_mm);
    assert!(
        r.metrics.hold_band_mm <= BAND_MM,
        "band {} mm",
        r.metrics.hold_band_mm
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `--log-format ros2` writes the same run in the `ros2` encoding (profile
/// `ros2`, CDR messages), and `identify` reads it to the same parameters,
/// digit for digit, as from the JSON log; a format that is not one is
/// refused, naming the flag.
#[test]
fn identify_reads_a_ros2_log_as_the_json_log() {
    let dir = scratch_dir("identify-ros2");
    let (pj, pr) = (dir.join("id.mcap"), dir.join("id-ros2.mcap"));
    let (pj_s, pr_s) = (pj.to_str().unwrap(), pr.to_str().unwrap());
    sph_tests::stdout(&["run", "identify", "--out", pj_s]);
    sph_tests::stdout(&["run", "identify", "--out", pr_s, "--log-format", "ros2"]);
    let bytes = std::fs::read(&pr).unwrap();
    let stream: Vec<_> = mcap::MessageStream::new(&bytes)
        .unwrap()
        .map(|m| m.unwrap())
        .collect();
    assert!(stream.iter().all(|m| m.channel.message_encoding == "cdr"));
    assert!(stream.iter().any(|m| m
        .channel
        .schema
        .as_ref()
        .is_some_and(|s| s.name == "sensor_msgs/msg/JointState" && s.encoding == "ros2msg")));
    let (lj, lr) = (read_log(&pj).unwrap(), read_log(&pr).unwrap());
    assert_eq!(lr.runs[0].series().unwrap(), lj.runs[0].series().unwrap());
    let a = sph_tests::json(&["identify", pj_s, "--json"]);
    let b = sph_tests::json(&["identify", pr_s, "--json"]);
    assert_eq!(a, b);
    let (code, err) =
        sph_tests::refused(&["run", "identify", "--out", pr_s, "--log-format", "bag"]);
    assert_eq!(code, Some(2));
    assert!(err.contains("--log-format"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}
