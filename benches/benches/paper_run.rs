//! The `paper` robot run (sph-sim's `Scenario::paper()`: four motors, the
//! whole 1 m trajectory up the ramp and the hold, SP-H) with and without
//! MCAP logging: wall time per run (criterion) and, printed after the
//! group, simulated seconds per wall second. Also the Fig. 5 linear loop
//! (`sph_sim::linear::simulate_linear`, what `sph.simulate_linear` runs)
//! with the default metrics grid (25 points per sample) and without it.
//!
//! ```text
//! cargo bench -p sph-benches --bench paper_run
//! ```
#![allow(missing_docs)] // criterion's macros generate undocumented items

use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use criterion::{criterion_group, criterion_main, Criterion};
use sph_sim::linear::{simulate_linear, LinearConfig};
use sph_sim::{run, Scenario};

const SCHEME: &str = "sp-h";

/// A log file for this process in the system's temporary directory.
fn log_path() -> PathBuf {
    std::env::temp_dir().join(format!("sph-bench-paper-{}.mcap", std::process::id()))
}

fn one_run(s: &Scenario, log: Option<&Path>) {
    let r = run(black_box(s), Some(SCHEME), log).expect("paper run");
    black_box(r.metrics.rmse_mm);
}

/// Median wall time of `n` runs, s.
fn median_wall_s(s: &Scenario, log: Option<&Path>, n: usize) -> f64 {
    let mut t: Vec<f64> = (0..n)
        .map(|_| {
            let t0 = Instant::now();
            one_run(s, log);
            t0.elapsed().as_secs_f64()
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[t.len() / 2]
}

fn paper_run(c: &mut Criterion) {
    let s = Scenario::paper();
    let simulated_s = s.duration_s().expect("duration");
    let log = log_path();
    let mut g = c.benchmark_group("paper_run");
    g.bench_function("sp-h/no-log", |b| b.iter(|| one_run(&s, None)));
    g.bench_function("sp-h/mcap-log", |b| b.iter(|| one_run(&s, Some(&log))));
    g.finish();

    // The ratio, from a plain median of its own runs (criterion does not
    // hand its estimates back); one run each in `--test` mode.
    let test_mode = std::env::args().any(|a| a == "--test");
    let n = if test_mode { 1 } else { 21 };
    for (name, l) in [("no log", None), ("MCAP log", Some(log.as_path()))] {
        let wall = median_wall_s(&s, l, n);
        println!(
            "paper run ({SCHEME}, 4 motors, {simulated_s:.2} s simulated, {name}): \
             {:.3} ms wall (median of {n}), {:.0}× real time",
            wall * 1e3,
            simulated_s / wall
        );
    }
    let _ = std::fs::remove_file(&log);
}

fn fig5_linear(c: &mut Criterion) {
    let mut g = c.benchmark_group("fig5_linear");
    for substeps in [25, 1] {
        let mut cfg = LinearConfig::fig5();
        cfg.substeps = substeps;
        g.bench_function(format!("sp-h/substeps-{substeps}"), |b| {
            b.iter(|| {
                let r = simulate_linear("sp-h", black_box(&cfg)).expect("fig5");
                black_box(r.metrics.sse_rad)
            })
        });
    }
    g.finish();
}

fn config() -> Criterion {
    Criterion::default()
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(5))
        .sample_size(20)
}

criterion_group! {
    name = benches;
    config = config();
    targets = paper_run, fig5_linear
}
criterion_main!(benches);
