//! A profiling target: `n` runs of sph-sim's `paper` scenario (SP-H), with
//! an MCAP log when a path is given; or, with `linear` as the path, `n`
//! runs of the Fig. 5 linear loop (`simulate_linear`, one point per sample).
//!
//! ```text
//! valgrind --tool=callgrind target/release/examples/profile_paper 3 [log.mcap | linear]
//! ```
use std::time::Instant;

fn main() {
    let mut args = std::env::args().skip(1);
    let n: usize = args.next().and_then(|s| s.parse().ok()).unwrap_or(10);
    let log = args.next().map(std::path::PathBuf::from);
    if log.as_deref() == Some(std::path::Path::new("linear")) {
        let mut cfg = sph_design::linear::LinearConfig::fig5();
        cfg.substeps = 1;
        let t0 = Instant::now();
        let mut sse = 0.0;
        for _ in 0..n {
            sse += sph_design::linear::simulate_linear("sp-h", &cfg)
                .expect("fig5")
                .metrics
                .sse_rad;
        }
        let wall = t0.elapsed().as_secs_f64() / n.max(1) as f64;
        println!(
            "{n} Fig. 5 runs: {:.1} µs per run (sse {sse:.3e})",
            wall * 1e6
        );
        return;
    }
    let s = sph_sim::Scenario::paper();
    let t0 = Instant::now();
    let mut rmse = 0.0;
    for _ in 0..n {
        rmse += sph_sim::run(&s, Some(sph_sim::SchemeName::SpH), log.as_deref())
            .expect("run")
            .metrics
            .rmse_mm;
    }
    let wall = t0.elapsed().as_secs_f64() / n.max(1) as f64;
    let sim = s.duration_s().expect("duration");
    println!(
        "{n} paper runs: {:.3} ms per run, {:.0}x real time, rmse {:.4} mm",
        wall * 1e3,
        sim / wall,
        rmse / n.max(1) as f64
    );
}
