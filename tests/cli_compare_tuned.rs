//! `sph-sim compare paper --schemes … --tuning matched|lambda`: the
//! comparison schemes on the robot with the free parameters `sph-sim paper`
//! gives them, one in-band rule for all, and the command-change RMS.

use sph_tests::{json, refused};

#[test]
fn tuned_robot_runs_use_the_linear_tuning_and_one_rule() {
    let schemes = "sp-pid,sp-h,sp-f,sp-impact,dsmc-is";
    for tuning in ["matched", "lambda"] {
        let v = json(&[
            "compare",
            "paper",
            "--schemes",
            schemes,
            "--tuning",
            tuning,
            "--no-log",
            "--json",
        ]);
        assert_eq!(v["tuning"], tuning);
        assert_eq!(v["in_band"], "hold-load");
        let runs = v["runs"].as_array().unwrap();
        let names: Vec<&str> = runs.iter().map(|r| r["scheme"].as_str().unwrap()).collect();
        assert_eq!(names.join(","), schemes);
        // The free values are those of `paper fig7 --tuning` (the paper
        // scenario's controller model is the paper's).
        let f7 = json(&["paper", "fig7", "--json", "--tuning", tuning]);
        for r in runs {
            assert_eq!(r["friction"], "hold-load", "{r}");
            assert!(r["command_step_rms_v"].as_f64().unwrap() > 0.0);
            let same = f7["curves"]
                .as_array()
                .unwrap()
                .iter()
                .find(|c| c["scheme"] == r["scheme"])
                .unwrap();
            assert_eq!(r["free_value"], same["free_value"], "{r}");
            if ["sp-f", "sp-impact"].contains(&r["scheme"].as_str().unwrap()) {
                assert_eq!(r["run_value"], r["free_value"]);
            }
        }
    }
    // The rule is overridable, and the same for every scheme.
    let v = json(&[
        "compare",
        "paper",
        "--schemes",
        "sp-h,sp-f",
        "--tuning",
        "matched",
        "--no-log",
        "--json",
        "--set",
        "friction.in_band=hold-last",
    ]);
    for r in v["runs"].as_array().unwrap() {
        assert_eq!(r["friction"], "hold-last");
    }
    // A scheme outside the comparison is refused by name.
    let (code, err) = refused(&[
        "compare",
        "paper",
        "--schemes",
        "sp-h,nope",
        "--tuning",
        "matched",
        "--no-log",
    ]);
    assert_eq!(code, Some(2));
    assert!(err.contains("schemes"));
}
