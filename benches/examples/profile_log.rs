//! A profiling target for the MCAP log alone: one `paper` run (SP-H), then
//! `n` writes of its log (`write_log`: the JSON text on a second thread,
//! the `mcap` writer on this one) to `path` (default: the system's
//! temporary directory); prints the median and best wall time per write
//! and the writing thread's CPU time. With `run` as third argument, `n`
//! whole logged runs instead (`sph_sim::run` with the path: the log
//! written as the run goes, all in). With `ros2` as fourth argument, the
//! log in the `ros2` encoding (CDR) instead of JSON.
//!
//! ```text
//! cargo build --release -p sph-benches --example profile_log
//! target/release/examples/profile_log 50 /dev/shm/x.mcap
//! target/release/examples/profile_log 50 /dev/shm/x.mcap run
//! target/release/examples/profile_log 50 /dev/shm/x.mcap run ros2
//! # per thread; (I3 - I1)/2 of each thread is one log write's share:
//! valgrind --tool=callgrind --separate-threads=yes target/release/examples/profile_log 1 /dev/shm/x.mcap
//! valgrind --tool=callgrind --separate-threads=yes target/release/examples/profile_log 3 /dev/shm/x.mcap
//! ```
use std::time::Instant;

/// This thread's time on a CPU so far, s (Linux `schedstat`; 0 elsewhere).
fn thread_cpu_s() -> f64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next()?.parse::<f64>().ok())
        .map_or(0.0, |ns| ns * 1e-9)
}

fn main() {
    let mut args = std::env::args().skip(1);
    let n: usize = args.next().and_then(|s| s.parse().ok()).unwrap_or(20);
    let path = args
        .next()
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| {
            std::env::temp_dir().join(format!("sph-profile-log-{}.mcap", std::process::id()))
        });
    // `run`: the whole logged run (`sph_sim::run` with the path, the log
    // written as the run goes) instead of the log of a finished run.
    let live = args.next().as_deref() == Some("run");
    let format = match args.next().as_deref() {
        Some("ros2") => sph_sim::LogFormat::Ros2,
        _ => sph_sim::LogFormat::Json,
    };
    let paper = sph_sim::Scenario::paper();
    let r = sph_sim::run(&paper, Some(sph_sim::SchemeName::SpH), None).expect("run");
    let (mut wall, mut cpu) = (Vec::with_capacity(n), Vec::with_capacity(n));
    for _ in 0..n {
        let (t0, c0) = (Instant::now(), thread_cpu_s());
        if live {
            sph_sim::run_as(&paper, Some(sph_sim::SchemeName::SpH), Some(&path), format)
                .expect("logged run");
        } else {
            sph_sim::log::write_log_as(&path, &[&r], format).expect("log");
        }
        wall.push(t0.elapsed().as_secs_f64());
        cpu.push(thread_cpu_s() - c0);
    }
    wall.sort_by(f64::total_cmp);
    cpu.sort_by(f64::total_cmp);
    let bytes = std::fs::metadata(&path).map(|m| m.len()).unwrap_or(0);
    println!(
        "{n} {} ({format}) of the paper run: median {:.3} ms, best {:.3} ms wall; \
         this (the writing) thread on a CPU: median {:.3} ms; {bytes} bytes",
        if live { "logged runs" } else { "log writes" },
        wall[n / 2] * 1e3,
        wall[0] * 1e3,
        cpu[n / 2] * 1e3,
    );
    let _ = std::fs::remove_file(&path);
}
