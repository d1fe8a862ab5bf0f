//! Running a scenario: the closed loop (four motors, each with its own
//! sph-core controller at `Ts`, fed its own encoder counts through
//! `Scheme::step_counts` exactly as firmware feeds it) or the open-loop
//! step tests; the result holds the metrics and every signal.
//!
//! | file | idea |
//! |---|---|
//! | `closed_loop` | the sampled loop: plant to `t_k`, encoders, controllers, commands |
//! | `open_loop` | the excitation protocol, no controller |
//! | `reference` | the world-frame reference pose |

mod closed_loop;
mod open_loop;
mod reference;

use closed_loop::simulate_closed_loop;
pub use open_loop::simulate_open_loop;

use crate::error::{Error, Result};
use crate::metrics::Metrics;
use crate::names::OPEN_LOOP;
use crate::scenario::Scenario;
use crate::series::Series;

/// A finished run: the scenario exactly as run (its `controller.scheme`
/// set to the scheme used), its metrics and its time series.
#[derive(Debug, Clone, PartialEq)]
pub struct RunResult {
    /// The scenario as run; running it again gives the same result.
    pub scenario: Scenario,
    /// Metrics.
    pub metrics: Metrics,
    /// Time series.
    pub series: Series,
    /// Stick/slip events the plant went through.
    pub stick_slip_events: u64,
    /// Friction-mode resolutions that found no self-consistent assignment
    /// (the least inconsistent was used); 0 in every scenario tried.
    pub mode_fallbacks: u64,
}

/// Runs `scheme` (default: `controller.scheme`) on `scenario`, without a log.
/// With `excitation.enabled` it runs the open-loop step tests instead (see
/// [`simulate_open_loop`]; `scheme` must then be `None` or [`OPEN_LOOP`]).
pub fn simulate(scenario: &Scenario, scheme: Option<&str>) -> Result<RunResult> {
    simulate_observed(scenario, scheme, &mut |_| {})
}

/// [`simulate`], calling `on_sample` with the series after each controller
/// sample of a closed-loop run is appended (never for the open-loop step
/// tests): how a run's log is written while the run goes on.
pub(crate) fn simulate_observed(
    scenario: &Scenario,
    scheme: Option<&str>,
    on_sample: &mut dyn FnMut(&Series),
) -> Result<RunResult> {
    if scenario.excitation.enabled {
        return match scheme {
            None | Some(OPEN_LOOP) => simulate_open_loop(scenario),
            Some(other) => Err(Error::key(
                "excitation.enabled",
                format!(
                    "an open-loop scenario runs no controller (asked for `{other}`); \
                     set excitation.enabled = false to run a scheme"
                ),
            )),
        };
    }
    let mut s = scenario.clone();
    if let Some(name) = scheme {
        s.controller.scheme = name.to_string();
    }
    simulate_closed_loop(s, on_sample)
}
