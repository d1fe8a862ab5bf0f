//! Identification's refusals: logs it cannot identify, bad keys of the
//! open-loop mode and the model, and their CLI exit codes (the round trip
//! through the binary: tests/identify_cli.rs at the top).

use std::path::PathBuf;
use std::process::Command;

use sph_sim::design::identify_log;
use sph_sim::{read_log, Scenario, SchemeName};

fn scratch_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sph-sim-tune-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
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
