//! `sph-sim paper fig5|fig6|fig7 [--tuning matched|lambda]
//! [--inertia-factor F] [--json] [--out F.mcap]`: the documented JSON keys,
//! the matched margins, the MCAP curves, and the refusals.

use sph_tests::{json, refused, scratch_dir, stdout};

#[test]
fn fig5_json_and_mcap() {
    let dir = scratch_dir("cli-paper");
    let path = dir.join("fig5.mcap");
    let v = json(&["paper", "fig5", "--json", "--out", path.to_str().unwrap()]);
    let runs = v["runs"].as_array().unwrap();
    let names: Vec<&str> = runs.iter().map(|r| r["scheme"].as_str().unwrap()).collect();
    assert_eq!(
        names,
        ["sp", "sp-h", "sp-pid", "sp-impact", "sp-f", "dsmc-is"]
    );
    for r in runs {
        for k in ["sse_rad", "peak_error_rad", "iae_rad_s", "settling_s"] {
            assert!(r.get(k).is_some(), "{k}");
        }
    }
    let bytes = std::fs::read(&path).unwrap();
    let n = mcap::MessageStream::new(&bytes).unwrap().count();
    assert_eq!(n, 6 * 800);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn fig7_json_has_every_robust_scheme_and_fig6_text_one_line_each() {
    let j = json(&["paper", "fig7", "--json"]);
    assert_eq!(
        j["curves"].as_array().unwrap().len(),
        sph_design::robustness::ROBUST_SCHEMES.len()
    );
    let text = stdout(&["paper", "fig6"]);
    // Two header lines and one per scheme, then the roots block: two header
    // lines and one per root (SP-F two, SP-IMPACT and DSMC-IS one each).
    let lines: Vec<&str> = text.lines().collect();
    assert!(
        text.contains("sp-impact") && text.contains("tuning matched") && lines.len() == 8 + 2 + 4,
        "{text}"
    );
    assert!(
        lines[8].starts_with("roots of the matched tuning"),
        "{text}"
    );
    assert_eq!(
        lines[10..].iter().filter(|l| l.contains(" * ")).count(),
        3,
        "{text}"
    );
}

/// Every Fig. 5/6/7 row carries the sampled spectral radius and the noise
/// columns, and each comparison scheme its roots with the documented keys.
#[test]
fn rows_carry_roots_noise_and_spectral_radius() {
    for (fig, key, radius) in [
        ("fig5", "runs", "spectral_radius"),
        ("fig6", "runs", "spectral_radius"),
        ("fig7", "curves", "sampled_spectral_radius"),
    ] {
        for tuning in ["matched", "lambda"] {
            let v = json(&["paper", fig, "--json", "--tuning", tuning]);
            for r in rows(&v, key) {
                for k in [radius, "noise_gain_v_per_rad", "noise_rms_v"] {
                    assert!(r[k].as_f64().unwrap() > 0.0, "{fig} {tuning} {k}: {r}");
                }
                let roots = r["roots"].as_array().unwrap();
                let has_free =
                    ["sp-impact", "sp-f", "dsmc-is"].contains(&r["scheme"].as_str().unwrap());
                assert_eq!(!roots.is_empty(), has_free, "{r}");
                for x in roots {
                    for k in [
                        "free_value",
                        "min_margin",
                        "peak_rad",
                        "iae_rad_s",
                        "noise_gain_v_per_rad",
                        "noise_rms_v",
                        "spectral_radius",
                    ] {
                        assert!(x[k].as_f64().unwrap().is_finite(), "{k}: {x}");
                    }
                }
                if tuning == "matched" && has_free {
                    assert!(roots.iter().any(|x| x["free_value"] == r["free_value"]));
                }
            }
        }
    }
}

#[test]
fn fig7_text_and_refusals() {
    let text = stdout(&["paper", "fig7"]);
    assert!(text.contains("min_margin") && text.contains("sp-h"));
    assert_eq!(refused(&["paper", "fig7", "--out", "x.mcap"]).0, Some(2));
    assert_eq!(refused(&["paper", "fig9"]).0, Some(2));
}

fn rows<'a>(v: &'a serde_json::Value, key: &str) -> &'a Vec<serde_json::Value> {
    v[key].as_array().unwrap()
}

fn find<'a>(rows: &'a [serde_json::Value], name: &str) -> &'a serde_json::Value {
    rows.iter().find(|r| r["scheme"] == name).unwrap()
}

/// `matched` (the default): every comparison scheme's min Φ/|Δ| equals
/// SP-H's within 0.5 %, at the paper's J = 4·J0 and at the real robot's
/// 1.2·J0; `lambda`: every free parameter at 50 ms (DSMC-IS's Kd = SP-H's
/// k). Fig. 5 rows carry the same design as the Fig. 7 rows.
#[test]
fn matched_and_lambda_tunings() {
    for f in ["4", "1.2"] {
        let v = json(&["paper", "fig7", "--json", "--inertia-factor", f]);
        assert_eq!(v["tuning"], "matched");
        assert_eq!(
            v["inertia_factor"].as_f64().unwrap(),
            f.parse::<f64>().unwrap()
        );
        let c = rows(&v, "curves");
        let sph = find(c, "sp-h")["min_margin"].as_f64().unwrap();
        for (name, param) in [
            ("sp-impact", "t0_s"),
            ("sp-f", "filter_s"),
            ("dsmc-is", "compensator_kd"),
        ] {
            let r = find(c, name);
            assert_eq!(r["free_parameter"], param);
            let m = r["min_margin"].as_f64().unwrap();
            assert!(
                (m / sph - 1.0).abs() <= 0.005,
                "{name} at F = {f}: {m} vs {sph}"
            );
        }
        for name in ["sp", "sp-pid"] {
            assert!(find(c, name)["free_parameter"].is_null());
            assert!(find(c, name)["free_value"].is_null());
        }
        let fig5 = json(&["paper", "fig5", "--json", "--inertia-factor", f]);
        for r in rows(&fig5, "runs") {
            let same = find(c, r["scheme"].as_str().unwrap());
            for k in ["free_parameter", "free_value", "min_margin"] {
                assert_eq!(r[k], same[k], "{k}");
            }
            assert!(r.get("sse_rad").is_some());
        }
    }
    let v = json(&["paper", "fig7", "--json", "--tuning", "lambda"]);
    assert_eq!(v["tuning"], "lambda");
    let c = rows(&v, "curves");
    for name in ["sp-h", "sp-impact", "sp-f"] {
        assert_eq!(find(c, name)["free_value"].as_f64().unwrap(), 0.05);
    }
    // SP-IMPACT at T0 = 50 ms fails eq. 23 at J = 4·J0 (margin 0.85) and
    // its sampled loop is unstable there; at the matched T0 it is stable.
    let m = find(c, "sp-impact")["min_margin"].as_f64().unwrap();
    assert!((m - 0.851).abs() < 2e-3, "{m}");
    let z = |v: &serde_json::Value| {
        find(rows(v, "curves"), "sp-impact")["sampled_spectral_radius"]
            .as_f64()
            .unwrap()
    };
    assert!(z(&v) > 1.0, "{}", z(&v));
    assert!(z(&json(&["paper", "fig7", "--json"])) < 1.0);
    for bad in [
        &["paper", "fig7", "--tuning", "best"][..],
        &["paper", "fig7", "--inertia-factor", "0"][..],
        &["paper", "fig5", "--inertia-factor", "nan"][..],
    ] {
        assert_eq!(refused(bad).0, Some(2), "{bad:?}");
    }
}
