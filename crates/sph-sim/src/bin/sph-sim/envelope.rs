//! `sph-sim envelope [--runs N] [--seed S] [--schemes A,B] [--json]`: the
//! operating envelope (sph_sim::envelope) per heading and scheme, with the
//! worst runs and the line that replays each.

use std::fmt::Write as _;

use serde::Serialize;
use sph_sim::envelope::{
    Envelope, EnvelopeSpec, BAND_ENCODER_PULSES, BAND_TRUE_PULSES, BAND_WHEEL_PULSES,
};
use sph_sim::sweep::available_threads;
use sph_sim::{Result, SchemeName};

use crate::args::schemes_or_default;
use crate::args::EnvelopeArgs;
use crate::present::{json_out, progress};

/// `--json`: the cells, the envelope's own keys first.
#[derive(Serialize)]
struct Cells<'a> {
    cells: Vec<Cell<'a>>,
}

#[derive(Serialize)]
struct Cell<'a> {
    ascent_heading_deg: f64,
    scheme: &'a str,
    runs: usize,
    in_band_fraction: f64,
    worst_encoder_sse_mm: f64,
    worst_sse_mm: f64,
    median_rmse_mm: f64,
    in_band_chassis: f64,
    worst_wheel_encoder_sse_pulses: f64,
    friction: &'a str,
    failed: usize,
    outside_runs: &'a [usize],
    worst_runs: Vec<Worst<'a>>,
}

#[derive(Serialize)]
struct Worst<'a> {
    run: usize,
    encoder_sse_mm: f64,
    sse_mm: f64,
    rmse_mm: f64,
    in_band: bool,
    wheel_encoder_sse_pulses: f64,
    in_band_chassis: bool,
    failure: Option<&'a str>,
    replay: String,
}

/// The `sph-sim run ... --set` line that replays `run` of `scheme` at `heading_deg`.
fn replay_line(
    a: &EnvelopeArgs,
    spec: &EnvelopeSpec,
    heading_deg: f64,
    run: usize,
    scheme: SchemeName,
) -> Result<String> {
    Ok(a.source
        .run_source()
        .line(scheme, &spec.replay_keys(heading_deg, run)?))
}

pub(crate) fn envelope(o: &mut String, a: EnvelopeArgs) -> Result<()> {
    let base = a.source.load()?;
    let mut spec = EnvelopeSpec::new(base, a.runs);
    spec.seed = a.seed;
    if !a.schemes.is_empty() {
        spec.schemes = schemes_or_default(&a.schemes)?;
    }
    spec.validate()?;
    let total = spec.runs * spec.headings_deg.len();
    let pb = progress(total);
    let tick = |done: usize| {
        if let Some(pb) = &pb {
            pb.set_position(done as u64);
        }
    };
    let threads = a.threads.unwrap_or_else(available_threads);
    let e = spec.run(threads, Some(&tick));
    if let Some(pb) = &pb {
        pb.finish_and_clear();
    }
    let e = e?;
    if a.json {
        return json(o, &a, &spec, &e);
    }
    let _ = writeln!(
        o,
        "{} — envelope: {} runs a heading (seed {}): slope {}–{}°, payload {}–{} kg, \
         motor spread ±{} %, delay spread ±{} ms, trajectory {}–{} m at {}–{}°",
        spec.scenario.name,
        spec.runs,
        spec.seed,
        spec.slope_deg.lo,
        spec.slope_deg.hi,
        spec.payload_kg.lo,
        spec.payload_kg.hi,
        100.0 * spec.motor_spread,
        1e3 * spec.delay_spread_s,
        spec.distance_m.lo,
        spec.distance_m.hi,
        spec.travel_heading_deg.lo,
        spec.travel_heading_deg.hi
    );
    let _ = writeln!(
        o,
        "{:>8} {:8} {:16} {:>6} {:>9} {:>9} {:>10} {:>12} {:>10} {:>10}",
        "heading",
        "scheme",
        "in-band rule",
        "runs",
        "in band",
        "chassis",
        "worst pul",
        "worst enc mm",
        "worst mm",
        "RMSE med"
    );
    for c in &e.cells {
        let _ = writeln!(
            o,
            "{:>7}° {:8} {:16} {:>6} {:>8.2}% {:>8.2}% {:>10.2} {:>12.2} {:>10.2} {:>10.2}",
            c.ascent_heading_deg,
            c.scheme.as_str(),
            c.friction,
            c.runs,
            100.0 * c.band_criterion_fraction,
            100.0 * c.chassis_criterion_fraction,
            c.worst_wheel_encoder_sse_pulses,
            c.worst_encoder_sse_mm,
            c.worst_sse_mm,
            c.median_rmse_mm
        );
    }
    let _ = writeln!(
        o,
        "in band: every wheel's measured error (reference − encoder) at the end within \
         ±{BAND_WHEEL_PULSES} pulses, and the true error within {BAND_TRUE_PULSES} pulses \
         ({:.2} mm); chassis: the chassis odometry error within ±{BAND_ENCODER_PULSES} pulses \
         ({:.2} mm) and the true error within {BAND_TRUE_PULSES}. worst pul: largest final \
         wheel error, pulses. Worst run of each cell (every run outside the band with --json):",
        BAND_TRUE_PULSES * e.pulse_mm,
        BAND_ENCODER_PULSES * e.pulse_mm,
    );
    for c in &e.cells {
        if let Some(w) = c.worst_runs.first() {
            let what = match &w.failure {
                Some(reason) => format!("failed: {reason}"),
                None => format!(
                    "wheel {:.2} pulses, {:.2} / {:.2} mm{}",
                    w.wheel_encoder_sse_pulses,
                    w.encoder_sse_mm,
                    w.sse_mm,
                    if w.meets_band_criterion {
                        ""
                    } else {
                        ", outside"
                    }
                ),
            };
            let _ = writeln!(
                o,
                "  {}° {} run {} ({what}): {}",
                c.ascent_heading_deg,
                c.scheme,
                w.run,
                replay_line(&a, &spec, c.ascent_heading_deg, w.run, c.scheme)?
            );
        }
    }
    Ok(())
}

fn json(o: &mut String, a: &EnvelopeArgs, spec: &EnvelopeSpec, e: &Envelope) -> Result<()> {
    let mut cells = Vec::with_capacity(e.cells.len());
    for c in &e.cells {
        let mut worst = Vec::with_capacity(c.worst_runs.len());
        for w in &c.worst_runs {
            worst.push(Worst {
                run: w.run,
                encoder_sse_mm: w.encoder_sse_mm,
                sse_mm: w.sse_mm,
                rmse_mm: w.rmse_mm,
                in_band: w.meets_band_criterion,
                wheel_encoder_sse_pulses: w.wheel_encoder_sse_pulses,
                in_band_chassis: w.meets_chassis_criterion,
                failure: w.failure.as_deref(),
                replay: replay_line(a, spec, c.ascent_heading_deg, w.run, c.scheme)?,
            });
        }
        cells.push(Cell {
            ascent_heading_deg: c.ascent_heading_deg,
            scheme: c.scheme.as_str(),
            runs: c.runs,
            in_band_fraction: c.band_criterion_fraction,
            worst_encoder_sse_mm: c.worst_encoder_sse_mm,
            worst_sse_mm: c.worst_sse_mm,
            median_rmse_mm: c.median_rmse_mm,
            in_band_chassis: c.chassis_criterion_fraction,
            worst_wheel_encoder_sse_pulses: c.worst_wheel_encoder_sse_pulses,
            friction: &c.friction,
            failed: c.failed,
            outside_runs: &c.outside_runs,
            worst_runs: worst,
        });
    }
    json_out(o, &Cells { cells })
}
