//! The `paper` robot run (sph-sim's `Scenario::paper()`: four motors, the
//! whole 1 m trajectory up the ramp and the hold, SP-H) with and without
//! MCAP logging (JSON messages and the `ros2` encoding, CDR): wall time per
//! run (criterion) and, printed after the group, simulated seconds per wall
//! second (and per thread-CPU second) and each log's size.
//! The run is timed with the default plant integrator (exponential, exact
//! between events) and, beside it, with the RK4 reference at the step the
//! simulator used before (`Ts/50`). Also the Fig. 5 linear loop
//! (`sph_design::linear::simulate_linear`, what `sph.simulate_linear` runs)
//! with the default metrics grid (25 points per sample) and without it.
//! And the Monte Carlo sweep of `benches/python/bench.py` (`sph.sweep`'s
//! engine: slope 0–15°, payload 0–3 kg, ±10 % motors, ±5 ms delays, SP-H),
//! 50 runs on both cores and on one, with its runs per second.
//!
//! ```text
//! cargo bench -p sph-benches --bench paper_run
//! ```
#![allow(missing_docs)] // criterion's macros generate undocumented items

use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use criterion::{criterion_group, criterion_main, Criterion};
use sph_design::linear::{simulate_linear, LinearConfig};
use sph_sim::sweep::{Range, SweepSpec};
use sph_sim::{run_as, IntegratorChoice, LogFormat, Scenario, SchemeName};

const SCHEME: SchemeName = SchemeName::SpH;

/// A log file for this process in the system's temporary directory.
fn log_path() -> PathBuf {
    std::env::temp_dir().join(format!("sph-bench-paper-{}.mcap", std::process::id()))
}

fn one_run(s: &Scenario, log: Option<(&Path, LogFormat)>) {
    let (path, format) = match log {
        Some((p, f)) => (Some(p), f),
        None => (None, LogFormat::Json),
    };
    let r = run_as(black_box(s), Some(SCHEME), path, format).expect("paper run");
    black_box(r.metrics.rmse_mm);
}

/// The benchmarked thread's CPU time, s.
fn thread_cpu_s() -> f64 {
    let t = rustix::time::clock_gettime(rustix::time::ClockId::ThreadCPUTime);
    t.tv_sec as f64 + 1e-9 * t.tv_nsec as f64
}

/// Median wall time and median thread CPU time of `n` runs, s.
fn median_s(s: &Scenario, log: Option<(&Path, LogFormat)>, n: usize) -> (f64, f64) {
    let mut wall = Vec::with_capacity(n);
    let mut cpu = Vec::with_capacity(n);
    for _ in 0..n {
        let (t0, c0) = (Instant::now(), thread_cpu_s());
        one_run(s, log);
        cpu.push(thread_cpu_s() - c0);
        wall.push(t0.elapsed().as_secs_f64());
    }
    wall.sort_by(f64::total_cmp);
    cpu.sort_by(f64::total_cmp);
    (wall[n / 2], cpu[n / 2])
}

/// The paper scenario integrated by the RK4 reference at `Ts/50`, the
/// simulator's method before the exponential integrator.
fn paper_rk4() -> Scenario {
    let mut s = Scenario::paper();
    s.sim.integrator = IntegratorChoice::Rk4;
    s.sim.substeps = 50;
    s
}

fn paper_run(c: &mut Criterion) {
    let s = Scenario::paper();
    let s_rk4 = paper_rk4();
    let simulated_s = s.duration_s().expect("duration");
    let log = log_path();
    let mut g = c.benchmark_group("paper_run");
    g.bench_function("sp-h/no-log", |b| b.iter(|| one_run(&s, None)));
    g.bench_function("sp-h/no-log/rk4-ts50", |b| b.iter(|| one_run(&s_rk4, None)));
    let json = Some((log.as_path(), LogFormat::Json));
    let ros2 = Some((log.as_path(), LogFormat::Ros2));
    g.bench_function("sp-h/mcap-log", |b| b.iter(|| one_run(&s, json)));
    g.bench_function("sp-h/mcap-log-ros2", |b| b.iter(|| one_run(&s, ros2)));
    g.finish();

    // The ratio, from a plain median of its own runs (criterion does not
    // hand its estimates back); one run each in `--test` mode.
    let test_mode = std::env::args().any(|a| a == "--test");
    let n = if test_mode { 1 } else { 21 };
    for (name, sc, l) in [
        ("no log", &s, None),
        ("no log, RK4 at Ts/50", &s_rk4, None),
        ("MCAP log", &s, json),
        ("MCAP log, ros2", &s, ros2),
    ] {
        let (wall, cpu) = median_s(sc, l, n);
        let size = match l {
            Some((p, _)) => std::fs::metadata(p).map_or(0, |m| m.len()),
            None => 0,
        };
        println!(
            "paper run ({SCHEME}, 4 motors, {simulated_s:.2} s simulated, {name}): \
             {:.3} ms wall, {:.3} ms thread CPU (medians of {n}), {:.0}× real time \
             ({:.0}× per CPU second), log {size} bytes",
            wall * 1e3,
            cpu * 1e3,
            simulated_s / wall,
            simulated_s / cpu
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

/// The sweep of `benches/python/bench.py`, `runs` runs.
fn sweep_spec(runs: usize) -> SweepSpec {
    let mut spec = SweepSpec::new(Scenario::paper(), runs);
    spec.seed = 7;
    spec.schemes = vec![SCHEME];
    spec.slope_deg = Some(Range::new(0.0, 15.0));
    spec.payload_kg = Some(Range::new(0.0, 3.0));
    spec.motor_spread = 0.1;
    spec.delay_spread_s = 0.005;
    spec
}

fn sweep(c: &mut Criterion) {
    const RUNS: usize = 50;
    let spec = sweep_spec(RUNS);
    let mut g = c.benchmark_group("sweep");
    g.sample_size(10);
    for threads in [2, 1] {
        g.bench_function(format!("sp-h/{RUNS}-runs/{threads}-threads"), |b| {
            b.iter(|| {
                let t = spec.run(threads, None).expect("sweep");
                assert!(t.failures.is_empty(), "{:?}", t.failures);
                black_box(t.runs)
            })
        });
    }
    g.finish();
    let test_mode = std::env::args().any(|a| a == "--test");
    let reps = if test_mode { 1 } else { 5 };
    for threads in [2, 1] {
        let mut best = f64::INFINITY;
        for _ in 0..reps {
            let t0 = Instant::now();
            black_box(spec.run(threads, None).expect("sweep"));
            best = best.min(t0.elapsed().as_secs_f64());
        }
        println!(
            "sweep ({SCHEME}, {RUNS} runs, {threads} thread(s)): best of {reps} {:.1} ms, {:.0} runs/s",
            best * 1e3,
            RUNS as f64 / best
        );
    }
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
    targets = paper_run, fig5_linear, sweep
}
criterion_main!(benches);
