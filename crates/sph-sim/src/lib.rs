//! # sph-sim
//!
//! The four-motor Mecanum robot of Mehallel et al. (*Actuators* 2024, 13, 46)
//! on an inclined plane, driven by sph-core's controllers exactly as firmware
//! would drive them; the paper's slope experiment (Section 7); MCAP logs;
//! and the `sph-sim` command line. The linear analysis of Section 6, motor
//! identification, tuning and coefficient export are sph-design's; this
//! crate feeds them from its scenarios and logs ([`design`]).
//!
//! A library first: the `sph-sim` binary (clap, indicatif) is behind the
//! default `cli` feature; `default-features = false` gives the library alone.
//!
//! | module | idea |
//! |---|---|
//! | [`scenario`] | robot, motors, terrain, trajectory, controller, friction compensator — TOML in and out, partial files over the `paper` defaults; what a scenario implies (move, duration, controller, drive) |
//! | [`names`] | the name sets: wheels, what drove a run ([`Run`]: a [`SchemeName`] or `open-loop`), reading a scheme's name |
//! | [`physics`] | the plant (rigid chassis, perfect grip, per-wheel stick/slip, exact continuous delays, RK4 with event location) |
//! | `robot_model` | the plant's parameters from a scenario ([`Scenario::robot_model`]) |
//! | [`sim`] | the closed loop through `Scheme::step_counts`, and the open-loop step tests; [`RunResult`] |
//! | [`metrics`], [`series`] | the figures of merit; every signal as `Vec<f64>` |
//! | [`rest_window`] | where sp-pid can rest outside the band (stiction), from the scenario |
//! | [`log`] | the one atomic MCAP writer (robot runs, sph-design's linear curves) and the reader ([`read_log`]) |
//! | [`random`] | counter-based random streams and keyed permutations: the faults of a run, the draws of a sweep |
//! | [`sweep`] | Monte Carlo: spec, draws, parallel runner, columnar result |
//! | [`envelope`] | the operating envelope: per slope heading and scheme, the share of runs meeting its band criterion, worst errors and runs (sweeps) |
//! | [`design`] | sph-design's inputs from a scenario (its export design) and a log (its motors, identified) |
//! | [`replay`] | the `sph-sim run` line that replays one run of a sweep or of the envelope |
//!
//! [`run`] / [`compare`] run one or several schemes, optionally logging.
//! Schemes are sph-core's [`SchemeName`]s; their names are read once, where
//! text comes in (scenario TOML, the CLI, Python: [`names::parse_scheme`]).
//!
//! **Units and frames.** Motor angles are motor-shaft radians (`x = R·θ/n`,
//! docs/frames-and-units.md); voltages in V at the servo-amplifier input;
//! positions in m (metrics in mm); time in s. Wheels are ordered FL, FR, BL,
//! BR ([`WHEEL_NAMES`]).
//!
//! ```
//! use sph_sim::{run, Run, Scenario, SchemeName};
//! // A short run: 10 cm up the paper's ramp, half a second of hold.
//! let s = Scenario::paper()
//!     .with_assignments(&["trajectory.distance_m = 0.1", "trajectory.hold_s = 0.5"])
//!     .unwrap();
//! let r = run(&s, Some(SchemeName::SpH), None).unwrap();
//! assert_eq!(r.metrics.scheme, Run::Scheme(SchemeName::SpH));
//! assert!(r.metrics.rmse_mm > 0.0 && r.metrics.rmse_mm < 100.0);
//! ```
#![forbid(unsafe_code)]
#![deny(missing_docs)]

use std::path::Path;

pub mod design;
pub mod envelope;
pub mod error;
pub mod log;
pub mod metrics;
pub mod names;
pub mod physics;
pub mod pil;
pub mod random;
pub mod replay;
pub mod rest_window;
mod robot_model;
pub mod scenario;
pub mod series;
pub mod sim;
pub mod sweep;

pub use error::{Error, Result};
pub use log::{read_log, Channel, Log, LogFormat, LoggedRun};
pub use metrics::{Metrics, PaperFigure, PAPER_FIGURES};
pub use names::{Run, OPEN_LOOP, WHEEL_NAMES};
pub use scenario::{
    ExcitationSpec, InBandChoice, IntegratorChoice, KickModelChoice, ModelPreset, ModelSource,
    ModelSpec, Scenario, BUILTIN_NAMES,
};
pub use series::{ChassisSeries, MotorSeries, Series};
pub use sim::{simulate, simulate_with, RunResult};
pub use sph_core::SchemeName;

/// Runs `scheme` (default: the scenario's `controller.scheme`) on
/// `scenario`; with `log`, writes the run to that MCAP file.
pub fn run(
    scenario: &Scenario,
    scheme: Option<SchemeName>,
    log: Option<&Path>,
) -> Result<RunResult> {
    run_with(
        scenario,
        scheme,
        pil::ControllerKind::Host,
        log,
        LogFormat::Json,
    )
}

/// [`run`] with the log (if any) in the encoding `format`.
pub fn run_as(
    scenario: &Scenario,
    scheme: Option<SchemeName>,
    log: Option<&Path>,
    format: LogFormat,
) -> Result<RunResult> {
    run_with(scenario, scheme, pil::ControllerKind::Host, log, format)
}

/// [`run`] with the controllers of `controller` (see [`pil`]) and the log
/// (if any) in the encoding `format`.
pub fn run_with(
    scenario: &Scenario,
    scheme: Option<SchemeName>,
    controller: pil::ControllerKind,
    log: Option<&Path>,
    format: LogFormat,
) -> Result<RunResult> {
    match log {
        // The log written while the run goes on.
        Some(path) => log::run_logged(scenario, scheme, controller, path, format),
        None => sim::simulate_with(scenario, scheme, controller),
    }
}

/// Runs each of `schemes` on `scenario`, in order; with `log`, writes all
/// runs to one MCAP file (each under its `/<scheme>/` topics).
pub fn compare(
    scenario: &Scenario,
    schemes: &[SchemeName],
    log: Option<&Path>,
) -> Result<Vec<RunResult>> {
    compare_as(scenario, schemes, log, LogFormat::Json)
}

/// [`compare`] with the log (if any) in the encoding `format`.
pub fn compare_as(
    scenario: &Scenario,
    schemes: &[SchemeName],
    log: Option<&Path>,
    format: LogFormat,
) -> Result<Vec<RunResult>> {
    let mut out = Vec::with_capacity(schemes.len());
    for s in schemes {
        out.push(simulate(scenario, Some(*s))?);
    }
    if let Some(path) = log {
        let refs: Vec<&RunResult> = out.iter().collect();
        log::write_log_as(path, &refs, format)?;
    }
    Ok(out)
}

/// The schemes `sph-sim` compares by default: sp-pid and SP-H, as in the
/// paper's Section 7.
pub const DEFAULT_COMPARE: [SchemeName; 2] = [SchemeName::SpPid, SchemeName::SpH];
