//! The replay line (`sph_sim::replay`): its words survive a POSIX shell as
//! they were, and the line a sweep or the envelope prints for a run, run in
//! `sh` (the `sph-sim` binary on the PATH), gives that run's metrics bit for
//! bit; the envelope as one sweep draws the per-heading sweeps' runs.

use std::path::Path;
use std::process::Command;

use sph_sim::envelope::{EnvelopeSpec, ONE_SWEEP_ASCENT_HEADING_DEG};
use sph_sim::replay::{shell_word, sweep_assignments, RunSource};
use sph_sim::sweep::{Range, SweepSpec, Vary};
use sph_sim::Scenario;
use sph_sim::SchemeName;

/// `line` run by `sh -c`, the test's `sph-sim` first on the PATH; stdout.
fn sh(line: &str) -> String {
    let bin = Path::new(env!("CARGO_BIN_EXE_sph-sim"));
    let dir = bin.parent().unwrap();
    let path = format!(
        "{}:{}",
        dir.display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let out = Command::new("sh")
        .arg("-c")
        .arg(line)
        .env("PATH", path)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{line}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

#[test]
fn shell_words_reach_the_program_as_they_were() {
    let words = [
        "plain",
        "",
        "a b",
        "it's",
        "x=[1.0, 0.95]",
        "x=[1,2]",
        "*",
        "?",
        "$HOME",
        "`true`",
        "a\"b",
        "tab\there",
        "semi;colon",
        "back\\slash",
        "~",
        "#hash",
    ];
    let line = std::iter::once("printf '%s\\n'".to_string())
        .chain(words.iter().map(|w| shell_word(w)))
        .collect::<Vec<_>>()
        .join(" ");
    let printed = sh(&line);
    let got: Vec<&str> = printed.strip_suffix('\n').unwrap().split('\n').collect();
    assert_eq!(got, words);
}

/// The metrics `sph-sim run ... --json` prints for `line`.
fn replayed(line: &str) -> serde_json::Value {
    serde_json::from_str(&sh(&format!("{line} --json"))).unwrap()
}

/// `json`'s final and RMS errors are exactly those of `scheme` run on `s`.
fn assert_same_run(json: &serde_json::Value, s: &Scenario, scheme: SchemeName, line: &str) {
    let m = sph_sim::run(s, Some(scheme), None).unwrap().metrics;
    assert_eq!(json["sse_mm"].as_f64(), Some(m.sse_mm), "{line}");
    assert_eq!(json["rmse_mm"].as_f64(), Some(m.rmse_mm), "{line}");
    assert_eq!(
        json["encoder_sse_mm"].as_f64(),
        Some(m.encoder_sse_mm),
        "{line}"
    );
}

#[test]
fn a_sweep_runs_replay_line_run_in_a_shell_is_that_run() {
    let source = RunSource {
        scenario: "paper".into(),
        config: Vec::new(),
        set: vec![
            "trajectory.hold_s=0.4".into(),
            "description=\"a run's replay\"".into(),
        ],
    };
    let base = Scenario::paper().with_assignments(&source.set).unwrap();
    let mut spec = SweepSpec::new(base, 3);
    spec.seed = 7;
    spec.slope_deg = Some(Range::new(0.0, 15.0));
    spec.payload_kg = Some(Range::new(0.0, 3.0));
    spec.motor_spread = 0.1;
    spec.delay_spread_s = 0.004;
    spec.vary = vec![
        Vary {
            key: "trajectory.distance_m".into(),
            range: Range::new(0.05, 0.1),
        },
        Vary {
            key: "terrain.ascent_heading_deg".into(),
            range: Range::new(0.0, 360.0),
        },
    ];
    for run in 0..spec.runs {
        let keys = sweep_assignments(&spec, run).unwrap();
        // Every drawn key, once: slope, payload, five scales, the delays,
        // the two `vary` keys.
        assert_eq!(keys.len(), 10, "{keys:?}");
        let s = spec.scenario(run).unwrap();
        assert_eq!(
            Scenario::paper()
                .with_assignments(&source.set)
                .unwrap()
                .with_assignments(&keys)
                .unwrap(),
            s
        );
        let line = source.line(SchemeName::SpH, &keys);
        assert!(line.starts_with("sph-sim run paper --set trajectory.hold_s=0.4 --set 'description=\"a run'\\''s replay\"' --scheme sp-h --set terrain.slope_deg="), "{line}");
        assert_same_run(&replayed(&line), &s, SchemeName::SpH, &line);
    }
}

#[test]
fn an_envelope_runs_replay_line_run_in_a_shell_is_that_run() {
    let source = RunSource {
        set: vec!["trajectory.hold_s=0.4".into()],
        ..RunSource::new("paper")
    };
    let base = Scenario::paper().with_assignments(&source.set).unwrap();
    let mut spec = EnvelopeSpec::new(base, 2);
    spec.distance_m = Range::new(0.05, 0.1);
    for heading in [45.0, 270.0] {
        for run in 0..spec.runs {
            let line = source.line(SchemeName::SpPid, &spec.replay_keys(heading, run).unwrap());
            let s = spec.scenario(heading, run).unwrap();
            assert_same_run(&replayed(&line), &s, SchemeName::SpPid, &line);
        }
    }
}

#[test]
fn the_envelope_as_one_sweep_draws_the_per_heading_runs() {
    let spec = EnvelopeSpec::new(Scenario::paper(), 16);
    let one = spec.one_sweep().unwrap();
    assert_eq!(one.vary[0].key, "terrain.ascent_heading_deg");
    assert_eq!(one.vary[0].range, ONE_SWEEP_ASCENT_HEADING_DEG);
    assert_eq!(one.vary[1..], spec.sweep(0.0).unwrap().vary[..]);
    let mut headings = Vec::new();
    for run in 0..one.runs {
        let s = one.scenario(run).unwrap();
        let h = s.terrain.ascent_heading_deg;
        assert!((0.0..=360.0).contains(&h), "{h}");
        // Run `run` of the sweep at the heading it drew, exactly.
        assert_eq!(s, spec.scenario(h, run).unwrap(), "run {run}");
        headings.push(h);
    }
    // The heading is drawn: all over the circle, not one value.
    let (lo, hi) = headings
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &h| {
            (lo.min(h), hi.max(h))
        });
    assert!(lo < 90.0 && hi > 270.0, "{headings:?}");
}
