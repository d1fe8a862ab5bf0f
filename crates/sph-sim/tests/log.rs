//! MCAP logs: message counts, read-back reproduces the metrics, the stored
//! scenario reproduces the run, and a failed write leaves nothing.

use std::path::PathBuf;

use sph_sim::log::{read_log, run_topics};
use sph_sim::SchemeName;
use sph_sim::{compare, run, Scenario};

fn scratch_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sph-sim-test-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn short() -> Scenario {
    Scenario::paper()
        .with_assignments(&["trajectory.distance_m=0.15", "trajectory.hold_s=1.0"])
        .unwrap()
}

#[test]
fn a_compare_log_holds_every_sample_and_reads_back_to_the_same_metrics() {
    let dir = scratch_dir("compare");
    let path = dir.join("short.mcap");
    let s = short();
    let runs = compare(&s, &[SchemeName::SpPid, SchemeName::SpH], Some(&path)).unwrap();
    // Only the final file: the temporary one was renamed.
    let names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names, vec![std::ffi::OsString::from("short.mcap")]);

    let log = read_log(&path).unwrap();
    assert_eq!(log.runs.len(), 2);
    assert_eq!(log.other_channels["/tf"].len(), 1);
    assert_eq!(log.other_channels["/tf"].schema, "foxglove.FrameTransform");
    for r in &runs {
        let n = r.series.len();
        // 0.15 m: 0.5 s up to 0.1 m/s, 1 s cruise, 0.5 s down, 1 s hold;
        // at 25 ms that is samples k = 0..=120.
        assert_eq!(n, 121);
        let lr = log.run(r.metrics.scheme).unwrap();
        assert_eq!(lr.channels.len(), run_topics().len());
        for t in run_topics() {
            let ch = lr.channel(&t).unwrap();
            assert_eq!(ch.len(), n, "{t}");
            // Log time is simulated time.
            for (k, lt) in ch.log_time_s.iter().enumerate() {
                assert!((lt - r.series.time_s[k]).abs() < 1e-9);
            }
        }
        assert_eq!(
            lr.channel("chassis/pose").unwrap().schema,
            "foxglove.PoseInFrame"
        );
        let pose = lr.channel("chassis/pose").unwrap();
        assert_eq!(
            pose.field("pose.position.x").unwrap(),
            &r.series.chassis.x_m
        );
        // Every signal comes back bit for bit, and so do the metrics.
        assert_eq!(&lr.series().unwrap(), &r.series);
        assert_eq!(lr.metrics().unwrap(), r.metrics);
        assert_eq!(lr.stored_metrics, r.metrics);
        // The stored scenario alone reproduces the run.
        let again = run(&lr.scenario, None, None).unwrap();
        assert_eq!(again.metrics, r.metrics);
        assert_eq!(again.series, r.series);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_failed_write_leaves_no_file() {
    let dir = scratch_dir("fail");
    let path = dir.join("missing-dir").join("x.mcap");
    assert!(run(&short(), Some(SchemeName::SpH), Some(&path)).is_err());
    assert!(!path.exists());
    // A run refused before it starts writes nothing either.
    let bad = dir.join("bad.mcap");
    let mut refused = short();
    refused.controller.ts_s = -1.0;
    assert!(run(&refused, Some(SchemeName::SpH), Some(&bad)).is_err());
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_truncated_log_is_refused() {
    let dir = scratch_dir("trunc");
    let path = dir.join("t.mcap");
    run(&short(), Some(SchemeName::SpH), Some(&path)).unwrap();
    let bytes = std::fs::read(&path).unwrap();
    std::fs::write(&path, &bytes[..bytes.len() / 2]).unwrap();
    assert!(read_log(&path).is_err());
    std::fs::remove_dir_all(&dir).unwrap();
}
