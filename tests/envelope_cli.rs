//! `sph-sim envelope --json`: the documented keys of every cell and of its
//! worst runs, the replay line, and the refusal of a bad scheme (the
//! envelope's numbers: crates/sph-sim/tests/envelope.rs).

use sph_tests::{json, refused};

#[test]
fn envelope_cli_json_has_the_issue_keys() {
    let v = json(&[
        "envelope",
        "--runs",
        "1",
        "--seed",
        "3",
        "--schemes",
        "sp-pid,sp-h",
        "--threads",
        "2",
        "--json",
    ]);
    let cells = v["cells"].as_array().unwrap();
    assert_eq!(cells.len(), 16, "8 headings × 2 schemes");
    for (j, c) in cells.iter().enumerate() {
        for key in [
            "ascent_heading_deg",
            "scheme",
            "runs",
            "in_band_fraction",
            "worst_encoder_sse_mm",
            "worst_sse_mm",
            "median_rmse_mm",
            "in_band_chassis",
            "worst_wheel_encoder_sse_pulses",
            "friction",
            "failed",
            "outside_runs",
            "worst_runs",
        ] {
            assert!(c.get(key).is_some(), "{key} missing in {c}");
        }
        for key in [
            "run",
            "encoder_sse_mm",
            "wheel_encoder_sse_pulses",
            "sse_mm",
            "rmse_mm",
            "in_band",
            "in_band_chassis",
            "failure",
            "replay",
        ] {
            let w = &c["worst_runs"][0];
            assert!(w.get(key).is_some(), "{key} missing in {w}");
        }
        assert!(c["in_band_fraction"].as_f64().unwrap() <= 1.0);
        assert!(c["in_band_chassis"].as_f64().unwrap() <= 1.0);
        assert_eq!(c["ascent_heading_deg"], 45.0 * (j / 2) as f64);
        assert_eq!(c["scheme"], ["sp-pid", "sp-h"][j % 2]);
        assert_eq!(c["runs"], 1);
        let replay = c["worst_runs"][0]["replay"].as_str().unwrap();
        assert!(
            replay.starts_with("sph-sim run paper --scheme "),
            "{replay}"
        );
        assert!(replay.contains("--set trajectory.heading_deg="), "{replay}");
    }
    // Bad input: one line naming what is wrong, exit 2.
    let (code, err) = refused(&["envelope", "--runs", "1", "--schemes", "sp-x"]);
    assert_eq!(code, Some(2));
    assert_eq!(err.lines().count(), 1);
}
