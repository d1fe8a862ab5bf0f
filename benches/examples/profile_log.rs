//! A profiling target for the MCAP log alone: one `paper` run (SP-H), then
//! `n` writes of its log (`write_log`: the JSON text on a second thread,
//! the `mcap` writer on this one) to `path` (default: the system's
//! temporary directory); prints the median and best wall time per write.
//! A run with its log written as it goes (`sph_sim::run` with a path, all
//! in) is `profile_paper n path`.
//!
//! ```text
//! cargo build --release -p sph-benches --example profile_log
//! target/release/examples/profile_log 50 /dev/shm/x.mcap
//! # per thread; (I3 - I1)/2 of each thread is one log write's share:
//! valgrind --tool=callgrind --separate-threads=yes target/release/examples/profile_log 1 /dev/shm/x.mcap
//! valgrind --tool=callgrind --separate-threads=yes target/release/examples/profile_log 3 /dev/shm/x.mcap
//! ```
use std::time::Instant;

fn main() {
    let mut args = std::env::args().skip(1);
    let n: usize = args.next().and_then(|s| s.parse().ok()).unwrap_or(20);
    let path = args
        .next()
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| {
            std::env::temp_dir().join(format!("sph-profile-log-{}.mcap", std::process::id()))
        });
    let r = sph_sim::run(&sph_sim::Scenario::paper(), Some("sp-h"), None).expect("run");
    let mut wall = Vec::with_capacity(n);
    for _ in 0..n {
        let t0 = Instant::now();
        sph_sim::log::write_log(&path, &[&r]).expect("log");
        wall.push(t0.elapsed().as_secs_f64());
    }
    wall.sort_by(f64::total_cmp);
    let bytes = std::fs::metadata(&path).map(|m| m.len()).unwrap_or(0);
    println!(
        "{n} log writes of the paper run: median {:.3} ms, best {:.3} ms; {bytes} bytes",
        wall[n / 2] * 1e3,
        wall[0] * 1e3
    );
    let _ = std::fs::remove_file(&path);
}
