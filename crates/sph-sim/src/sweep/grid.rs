//! The grid form of a sweep: one scenario key over a list of values, every
//! scheme on every value, on the same parallel runner.

use sph_core::SchemeName;

use super::runner::parallel_map;
use crate::error::Result;
use crate::metrics::Metrics;
use crate::scenario::Scenario;
use crate::sim::simulate_metrics;

/// Runs every scheme of `schemes` on `base` with `key` set to each of
/// `values` (TOML values, a bare word being a string), on `threads`
/// threads. Every value is checked before any run; the metrics come back
/// value by value, schemes in order; the first failed run (in that order)
/// is the error. `progress(done)` is called after each run.
pub fn grid(
    base: &Scenario,
    key: &str,
    values: &[String],
    schemes: &[SchemeName],
    threads: usize,
    progress: Option<&(dyn Fn(usize) + Sync)>,
) -> Result<Vec<(String, Metrics)>> {
    let scenarios: Vec<Scenario> = values
        .iter()
        .map(|v| base.with_assignments(&[format!("{key}={v}")]))
        .collect::<Result<_>>()?;
    for s in &scenarios {
        for name in schemes {
            s.motor_scheme(*name)?;
        }
    }
    let m = schemes.len();
    parallel_map(scenarios.len() * m, threads, progress, |j| {
        simulate_metrics(
            &scenarios[j / m],
            Some(schemes[j % m]),
            crate::pil::ControllerKind::Host,
        )
    })
    .into_iter()
    .enumerate()
    .map(|(j, r)| r.map(|metrics| (values[j / m].clone(), metrics)))
    .collect()
}
