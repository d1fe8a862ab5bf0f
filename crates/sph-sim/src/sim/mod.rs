//! Running a scenario: the closed loop (four motors, each with its own
//! sph-core controller at `Ts`, fed its own encoder counts through
//! `Scheme::step_counts` exactly as firmware feeds it) or the open-loop
//! step tests; the result holds the metrics and every signal.
//!
//! | file | idea |
//! |---|---|
//! | `closed_loop` | the sampled loop: plant to `t_k`, encoders, controllers, commands |
//! | `faults` | the random faults' processes: bursts of missed ticks, lost and extra encoder edges |
//! | `open_loop` | the excitation protocol, no controller |
//! | `reference` | the world-frame reference pose |
//! | `result` | [`RunResult`]: what a finished run holds |

mod closed_loop;
mod faults;
mod open_loop;
mod reference;
mod result;

use closed_loop::{simulate_closed_loop, Record};
pub use open_loop::simulate_open_loop;
pub use result::RunResult;

use sph_core::SchemeName;

use crate::error::{Error, Result};
use crate::metrics::Metrics;
use crate::pil::ControllerKind;
use crate::scenario::Scenario;
use crate::series::Series;

/// Runs `scheme` (default: `controller.scheme`) on `scenario`, without a log.
/// With `excitation.enabled` it runs the open-loop step tests instead (see
/// [`simulate_open_loop`]; `scheme` must then be `None`: no scheme runs).
pub fn simulate(scenario: &Scenario, scheme: Option<SchemeName>) -> Result<RunResult> {
    simulate_observed(scenario, scheme, ControllerKind::Host, &mut |_| {})
}

/// [`simulate`] with the controllers of `controller` (the simulator's, the
/// board's `f32` twin, or the PIL image under QEMU; see [`crate::pil`]).
pub fn simulate_with(
    scenario: &Scenario,
    scheme: Option<SchemeName>,
    controller: ControllerKind,
) -> Result<RunResult> {
    simulate_observed(scenario, scheme, controller, &mut |_| {})
}

/// [`simulate`], calling `on_sample` with the series after each controller
/// sample of a closed-loop run is appended (never for the open-loop step
/// tests): how a run's log is written while the run goes on.
pub(crate) fn simulate_observed(
    scenario: &Scenario,
    scheme: Option<SchemeName>,
    controller: ControllerKind,
    on_sample: &mut dyn FnMut(&Series),
) -> Result<RunResult> {
    if scenario.excitation.enabled {
        return match scheme {
            None => simulate_open_loop(scenario),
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
        s.controller.scheme = name;
    }
    simulate_closed_loop(s, controller, Record::All, on_sample)
}

/// The metrics of [`simulate`]'s run, without recording the signals the
/// metrics do not read (what a sweep keeps of a run).
pub(crate) fn simulate_metrics(
    scenario: &Scenario,
    scheme: Option<SchemeName>,
    controller: ControllerKind,
) -> Result<Metrics> {
    if scenario.excitation.enabled {
        return simulate(scenario, scheme).map(|r| r.metrics);
    }
    let mut s = scenario.clone();
    if let Some(name) = scheme {
        s.controller.scheme = name;
    }
    simulate_closed_loop(s, controller, Record::Metrics, &mut |_| {}).map(|r| r.metrics)
}

#[cfg(test)]
mod tests {
    use super::{simulate, simulate_metrics, ControllerKind, SchemeName};
    use crate::scenario::Scenario;

    #[test]
    fn a_metrics_only_run_gives_the_same_metrics() {
        let mut cases: Vec<(Scenario, SchemeName)> = SchemeName::ALL
            .iter()
            .map(|n| (Scenario::paper(), *n))
            .collect();
        for name in crate::BUILTIN_NAMES {
            cases.push((Scenario::builtin(name).unwrap(), SchemeName::SpH));
        }
        // Every fault at once: jitter, missed samples, glitches, a stall.
        let faulty = Scenario::paper()
            .with_assignments(&[
                "faults.sample_jitter_s = 0.002",
                "faults.missed_sample_rate = 0.05",
                "faults.encoder_glitch_rate = 0.02",
                "faults.stall_wheel = \"fl\"",
                "faults.stall_from_s = 2.0",
                "faults.stall_to_s = 2.5",
            ])
            .unwrap();
        cases.push((faulty, SchemeName::SpH));
        // Overruns in bursts, each way, with a compute latency and lost and
        // extra edges.
        for mode in ["told", "late", "lost"] {
            let s = Scenario::paper()
                .with_assignments(&[
                    "faults.missed_sample_rate = 0.05",
                    "faults.missed_sample_burst = 3",
                    &format!("faults.overrun_mode = \"{mode}\""),
                    "faults.compute_latency_s = 0.005",
                    "faults.encoder_drop_rate = 0.01",
                    "faults.encoder_extra_rate = 0.01",
                ])
                .unwrap();
            cases.push((s, SchemeName::SpH));
        }
        for (s, scheme) in cases {
            let scheme = (!s.excitation.enabled).then_some(scheme);
            let full = simulate(&s, scheme).unwrap().metrics;
            let only = simulate_metrics(&s, scheme, ControllerKind::Host).unwrap();
            let bits = |m: &crate::Metrics| m.numeric().map(f64::to_bits);
            assert_eq!(bits(&only), bits(&full), "{} {scheme:?}", s.name);
            assert_eq!(only, full, "{} {scheme:?}", s.name);
        }
    }
}
