//! A profiling target: the Monte Carlo sweep of `benches/python/bench.py`
//! (`paper`, SP-H; slope 0–15°, payload 0–3 kg, ±10 % motor spread, ±5 ms
//! delay spread, seed 7) in Rust, `runs` runs on `threads` threads; prints
//! runs per second.
//!
//! ```text
//! cargo build --release -p sph-benches --example profile_sweep
//! target/release/examples/profile_sweep 1000 2
//! valgrind --tool=callgrind target/release/examples/profile_sweep 25 1
//! valgrind --tool=callgrind target/release/examples/profile_sweep 5 1
//! ```
//!
//! Instructions per run: (I₂₅ − I₅)/20 (the setup cancels).
use std::time::Instant;

use sph_sim::sweep::{Range, SweepSpec};

fn main() {
    let mut args = std::env::args().skip(1);
    let runs: usize = args.next().and_then(|s| s.parse().ok()).unwrap_or(200);
    let threads: usize = args.next().and_then(|s| s.parse().ok()).unwrap_or(1);
    let mut spec = SweepSpec::new(sph_sim::Scenario::paper(), runs);
    spec.seed = 7;
    spec.schemes = vec![sph_sim::SchemeName::SpH];
    spec.slope_deg = Some(Range::new(0.0, 15.0));
    spec.payload_kg = Some(Range::new(0.0, 3.0));
    spec.motor_spread = 0.1;
    spec.delay_spread_s = 0.005;
    let t0 = Instant::now();
    let table = spec.run(threads, None).expect("sweep");
    let wall = t0.elapsed().as_secs_f64();
    println!(
        "{runs} sweep runs on {threads} thread(s): {wall:.3} s, {:.0} runs/s, {:.3} ms per run-thread, {} failed",
        runs as f64 / wall,
        wall * threads as f64 / runs as f64 * 1e3,
        table.failures.len()
    );
}
