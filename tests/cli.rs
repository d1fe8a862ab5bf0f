//! The `sph-sim` binary: contract names, exit codes, default log.

use sph_tests::{scratch_dir, sph_sim as bin};

const KEYS: [&str; 8] = [
    "scheme",
    "scenario",
    "sse_mm",
    "rmse_mm",
    "max_error_mm",
    "hold_band_mm",
    "saturated_fraction",
    "slope_estimate_deg",
];

#[test]
fn no_arguments_compares_the_paper_and_writes_paper_mcap() {
    let dir = scratch_dir("cli-default");
    let out = bin().current_dir(&dir).output().unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    for want in [
        "sp-pid",
        "sp-h",
        "hold-load",
        "hold-last",
        "along mm",
        "rest states",
        "7.18",
        "27.54",
        "23.09",
        "paper.mcap",
    ] {
        assert!(text.contains(want), "{want} missing in\n{text}");
    }
    // The headline: sp-pid (zero), sp-h (hold-load-pulse, hold-load,
    // hold-last).
    let rows: Vec<&str> = text
        .lines()
        .filter(|l| (l.starts_with("sp-pid ") || l.starts_with("sp-h ")) && l.contains('│'))
        .collect();
    assert_eq!(rows.len(), 4, "{text}");
    for (row, rule) in rows
        .iter()
        .zip(["zero", "hold-load-pulse", "hold-load", "hold-last"])
    {
        assert_eq!(row.split_whitespace().nth(1), Some(rule), "{row}");
    }
    // One logged run per scheme.
    let log = sph_sim::read_log(&dir.join("paper.mcap")).unwrap();
    assert_eq!(log.runs.len(), 2);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn json_output_has_the_contract_keys() {
    let dir = scratch_dir("cli-json");
    let out = bin()
        .current_dir(&dir)
        .args([
            "compare",
            "paper",
            "--json",
            "--no-log",
            "--set",
            "trajectory.distance_m=0.1",
        ])
        .output()
        .unwrap();
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let runs = v["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 4);
    for (r, (scheme, rule)) in runs.iter().zip([
        ("sp-pid", "zero"),
        ("sp-h", "hold-load-pulse"),
        ("sp-h", "hold-load"),
        ("sp-h", "hold-last"),
    ]) {
        assert_eq!(r["scheme"], scheme);
        assert_eq!(r["friction"], rule);
        assert!(r["along_track_sse_mm"].as_f64().is_some());
        // The signed error is the unsigned one, up to its sign (and a
        // cross-track part the unsigned one includes).
        let (a, u) = (
            r["along_track_sse_mm"].as_f64().unwrap(),
            r["sse_mm"].as_f64().unwrap(),
        );
        assert!(a.abs() <= u + 1e-9, "{a} {u}");
    }
    for r in runs {
        for k in KEYS {
            assert!(r.get(k).is_some(), "{k}");
        }
        assert_eq!(r["scenario"], "paper");
    }
    let out = bin()
        .current_dir(&dir)
        .args([
            "run",
            "flat",
            "--scheme",
            "sp",
            "--json",
            "--set",
            "trajectory.distance_m=0.1",
        ])
        .output()
        .unwrap();
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["scheme"], "sp");
    assert_eq!(v["scenario"], "flat");
    for k in KEYS {
        assert!(v.get(k).is_some(), "{k}");
    }
    // No log unless asked for.
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_scenarios_fail_with_status_2_and_one_line_naming_the_key() {
    let dir = scratch_dir("cli-bad");
    let file = dir.join("mine.toml");
    std::fs::write(&file, "[terrain]\nslope_deg = 10\nascent = 3\n").unwrap();
    let cases: Vec<(Vec<String>, &str)> = vec![
        (
            vec!["run".into(), file.display().to_string()],
            "terrain.ascent: unknown key",
        ),
        (
            vec!["run".into(), "--set".into(), "robot.mass_kg=-2".into()],
            "robot.mass_kg: must be > 0",
        ),
        (
            vec!["run".into(), "--scheme".into(), "pid".into()],
            "controller.scheme: unknown scheme `pid`",
        ),
        (
            vec!["compare".into(), "moon".into()],
            "scenario: unknown built-in scenario `moon`",
        ),
    ];
    for (args, want) in cases {
        let out = bin().current_dir(&dir).args(&args).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8(out.stderr).unwrap();
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(err.contains(want), "{args:?}: {err}");
    }
    // A file giving only the keys it changes runs, named after the file.
    std::fs::write(
        &file,
        "[terrain]\nslope_deg = 5\n[trajectory]\ndistance_m = 0.1\n",
    )
    .unwrap();
    let out = bin()
        .current_dir(&dir)
        .args(["run", file.to_str().unwrap(), "--json"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["scenario"], "mine");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn scenario_prints_a_builtin_that_reads_back_equal() {
    for name in sph_sim::BUILTIN_NAMES {
        let out = bin().args(["scenario", name]).output().unwrap();
        assert!(out.status.success());
        let text = String::from_utf8(out.stdout).unwrap();
        let s = sph_sim::Scenario::from_toml_str(&text).unwrap();
        assert_eq!(s, sph_sim::Scenario::builtin(name).unwrap());
    }
}

/// A short run: 5 cm up the ramp, a short hold.
const SHORT: [&str; 4] = [
    "--set",
    "trajectory.distance_m=0.05",
    "--set",
    "trajectory.hold_s=0.3",
];

fn sweep_json(extra: &[&str]) -> serde_json::Value {
    let out = bin()
        .args(["sweep", "paper", "--runs", "6", "--seed", "4"])
        .args([
            "--vary",
            "terrain.slope_deg=0:20",
            "--vary",
            "spread.delay_offset_s[1]=-0.002:0.002",
        ])
        .args(SHORT)
        .args(["--json"])
        .args(extra)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn random_sweep_json_rows_and_files() {
    let v = sweep_json(&["--threads", "1"]);
    let runs = v["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 12);
    for (j, r) in runs.iter().enumerate() {
        assert_eq!(r["run"], j / 2);
        assert_eq!(r["scheme"], ["sp-pid", "sp-h"][j % 2]);
        let p = r["parameters"].as_object().unwrap();
        assert_eq!(p.len(), 2, "{p:?}");
        let slope = p["terrain.slope_deg"].as_f64().unwrap();
        assert!((0.0..=20.0).contains(&slope));
        assert!(p["spread.delay_offset_s[1]"].as_f64().unwrap().abs() <= 0.002);
        for k in KEYS {
            assert!(r.get(k).is_some(), "{k}");
        }
        assert_eq!(r["scenario"], "paper");
    }
    // Same numbers on any number of threads.
    assert_eq!(sweep_json(&["--threads", "3"]), v);
    // A row replays with `sph-sim run ... --set`.
    let r = &runs[3];
    let out = bin()
        .args(["run", "paper", "--scheme", "sp-h", "--json"])
        .args(SHORT)
        .args([
            "--set".to_string(),
            format!("terrain.slope_deg={}", r["parameters"]["terrain.slope_deg"]),
            "--set".to_string(),
            format!(
                "spread.delay_offset_s=[0, {}, 0, 0]",
                r["parameters"]["spread.delay_offset_s[1]"]
            ),
        ])
        .output()
        .unwrap();
    let one: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(one["sse_mm"], r["sse_mm"]);
    assert_eq!(one["rmse_mm"], r["rmse_mm"]);

    let dir = scratch_dir("cli-sweep");
    for ext in ["csv", "jsonl"] {
        let path = dir.join(format!("rows.{ext}"));
        let out = bin()
            .args([
                "sweep",
                "paper",
                "--runs",
                "3",
                "--vary",
                "terrain.slope_deg=0:20",
            ])
            .args(SHORT)
            .arg("--out")
            .arg(&path)
            .output()
            .unwrap();
        assert!(out.status.success());
        let text = String::from_utf8(out.stdout).unwrap();
        // The summary: one line per scheme, and a replay line for each.
        assert!(
            text.contains("in ±2 pul") && text.contains("sph-sim run paper"),
            "{text}"
        );
        let rows = std::fs::read_to_string(&path).unwrap();
        if ext == "csv" {
            let mut lines = rows.lines();
            let head: Vec<&str> = lines.next().unwrap().split(',').collect();
            assert_eq!(&head[..3], ["run", "scheme", "terrain.slope_deg"]);
            assert!(head.contains(&"sse_mm") && head.contains(&"error"));
            assert_eq!(lines.count(), 6);
        } else {
            let rows: Vec<serde_json::Value> = rows
                .lines()
                .map(|l| serde_json::from_str(l).unwrap())
                .collect();
            assert_eq!(rows.len(), 6);
            assert_eq!(rows[5]["run"], 2);
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn sweep_refusals_name_the_key_with_status_2() {
    let cases: &[(&[&str], &str)] = &[
        (
            &["--runs", "2", "--vary", "terrain.slop_deg=0:1"],
            "terrain.slop_deg: unknown key",
        ),
        (
            &["--runs", "2", "--vary", "terrain.slope_deg=0:80"],
            "terrain.slope_deg: must be in [0, 45]",
        ),
        (
            &["--runs", "2", "--vary", "terrain.slope_deg=5"],
            "terrain.slope_deg=5: expected --vary KEY=LO:HI",
        ),
        (
            &["--runs", "2", "--vary", "controller.scheme=0:1"],
            "controller.scheme: holds a string",
        ),
        (
            &["--runs", "2", "--sampling", "sobol"],
            "sampling: `sobol` is not one of uniform, latin-hypercube",
        ),
        (
            &["--runs", "2", "--out", "x.txt"],
            "--out: x.txt: write FILE.csv or FILE.jsonl",
        ),
        (
            &["--runs", "2", "--schemes", "pid"],
            "controller.scheme: unknown scheme `pid`",
        ),
    ];
    for (args, want) in cases {
        let out = bin().args(["sweep", "paper"]).args(*args).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8(out.stderr).unwrap();
        assert!(err.contains(want), "{args:?}: {err}");
    }
    // Neither form, or both: clap refuses (status 2).
    for args in [
        &["sweep"][..],
        &["sweep", "--runs", "2", "--key", "a", "--values", "1"],
    ] {
        assert_eq!(bin().args(args).output().unwrap().status.code(), Some(2));
    }
}

#[test]
fn grid_sweep_keeps_its_form() {
    let out = bin()
        .args([
            "sweep",
            "paper",
            "--key",
            "terrain.slope_deg",
            "--values",
            "0,10",
        ])
        .args(["--schemes", "sp-h", "--json"])
        .args(SHORT)
        .output()
        .unwrap();
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["key"], "terrain.slope_deg");
    let runs = v["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 2);
    assert_eq!(runs[1]["value"], "10");
    assert_eq!(runs[1]["scheme"], "sp-h");
}
