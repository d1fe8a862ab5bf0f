//! `sph-sim sweep`: one key over a list of values (`--key K --values
//! a,b,...`), every scheme on every value, on sph-sim's sweep runner.

use std::fmt::Write as _;

use sph_sim::sweep::{available_threads, grid};
use sph_sim::{Metrics, Result};

use crate::args::SweepArgs;
use crate::{json_out, progress, schemes_or_default};

/// `sweep --json` of the grid form.
#[derive(serde::Serialize)]
struct Grid<'a> {
    key: &'a str,
    runs: Vec<GridRow<'a>>,
}

#[derive(serde::Serialize)]
struct GridRow<'a> {
    value: &'a str,
    #[serde(flatten)]
    metrics: &'a Metrics,
}

/// Runs `sweep`, printing into `o`.
pub(crate) fn sweep(o: &mut String, a: SweepArgs) -> Result<()> {
    let base = a.source.load()?;
    let schemes = schemes_or_default(&a.schemes);
    let pb = progress(schemes.len() * a.values.len());
    let tick = |done: usize| {
        if let Some(pb) = &pb {
            pb.set_position(done as u64);
        }
    };
    let rows = grid(
        &base,
        &a.key,
        &a.values,
        &schemes,
        available_threads(),
        Some(&tick),
    );
    if let Some(pb) = &pb {
        pb.finish_and_clear();
    }
    let rows = rows?;
    if a.json {
        return json_out(
            o,
            &Grid {
                key: &a.key,
                runs: rows
                    .iter()
                    .map(|(value, metrics)| GridRow { value, metrics })
                    .collect(),
            },
        );
    }
    let _ = writeln!(o, "{} — sweep of {}", base.name, a.key);
    let _ = writeln!(
        o,
        "{:>10}  {:8} {:10} {:>8} {:>8} {:>8} {:>10} {:>9} {:>7} {:>9}",
        "value",
        "scheme",
        "in-band",
        "SSE mm",
        "RMSE mm",
        "max mm",
        "band mm",
        "restarts",
        "sat %",
        "slope °"
    );
    for (v, m) in &rows {
        let _ = writeln!(
            o,
            "{:>10}  {:8} {:10} {:>8.2} {:>8.2} {:>8.2} {:>10.2} {:>9} {:>7.1} {:>9}",
            v,
            m.scheme,
            m.friction,
            m.sse_mm,
            m.rmse_mm,
            m.max_error_mm,
            m.hold_band_mm,
            m.hold_breakaways,
            100.0 * m.saturated_fraction,
            m.slope_estimate_deg
                .map_or("-".to_string(), |x| format!("{x:.1}")),
        );
    }
    Ok(())
}
