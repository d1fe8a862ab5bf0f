//! `run` and `compare`: one scenario, one or several schemes, the log.

use std::fmt::Write as _;
use std::path::PathBuf;

use sph_sim::names::parse_scheme;
use sph_sim::{InBandChoice, Metrics, Result, Run, RunResult, Scenario, SchemeName};

use crate::args::{schemes_or_default, CompareArgs, RunArgs};
use crate::present::{json_out, print_header, print_rest_window, print_table, progress};

/// `compare --json`.
#[derive(serde::Serialize)]
struct Runs<'a> {
    runs: Vec<&'a Metrics>,
}

/// `run`: one scheme (or the open-loop step tests) on one scenario.
pub(crate) fn run(o: &mut String, a: RunArgs) -> Result<()> {
    let s = a.source.load()?;
    // `--scheme open-loop` names the open-loop scenario's own run.
    let scheme = match a.scheme.as_deref().map(str::parse::<Run>).transpose()? {
        Some(Run::OpenLoop) if s.excitation.enabled => None,
        Some(Run::OpenLoop) => Some(parse_scheme(sph_sim::OPEN_LOOP)?),
        asked => asked.and_then(Run::scheme),
    };
    let controller = sph_sim::pil::ControllerKind::parse("--controller", &a.controller)?;
    let r = sph_sim::run_with(&s, scheme, controller, a.out.as_deref(), a.log_format)?;
    if a.json {
        return json_out(o, &r.metrics);
    }
    if s.excitation.enabled {
        print_header(o, &s);
        let _ = writeln!(
            o,
            "open loop: {} samples of {} ms over {:.1} s, steps of ±{}…{} V, ramps to ±{} V",
            r.series.len(),
            1e3 * s.excitation.sample_s,
            s.excitation.duration_s(),
            s.excitation.min_v,
            s.excitation.max_v,
            s.excitation.ramp_v
        );
        match &a.out {
            Some(p) => {
                let _ = writeln!(
                    o,
                    "log: {} (now: sph-sim identify {})",
                    p.display(),
                    p.display()
                );
            }
            None => {
                let _ = writeln!(
                    o,
                    "no log written: add --out id.mcap, then sph-sim identify id.mcap"
                );
            }
        }
        return Ok(());
    }
    print_header(o, &s);
    print_table(o, &s, &[&r]);
    if let Some(p) = &a.out {
        let _ = writeln!(o, "log: {}", p.display());
    }
    Ok(())
}

/// Runs each (scenario, scheme) job in turn, with a progress bar for a
/// person watching.
pub(crate) fn simulate_each(jobs: Vec<(Scenario, SchemeName)>) -> Result<Vec<RunResult>> {
    simulate_each_with(jobs, sph_sim::pil::ControllerKind::Host)
}

/// [`simulate_each`] with the controllers of `controller`.
pub(crate) fn simulate_each_with(
    jobs: Vec<(Scenario, SchemeName)>,
    controller: sph_sim::pil::ControllerKind,
) -> Result<Vec<RunResult>> {
    let pb = progress(jobs.len());
    let mut runs = Vec::with_capacity(jobs.len());
    for (sc, scheme) in &jobs {
        if let Some(pb) = &pb {
            pb.set_message(scheme.as_str());
        }
        runs.push(sph_sim::simulate_with(sc, Some(*scheme), controller)?);
        if let Some(pb) = &pb {
            pb.inc(1);
        }
    }
    if let Some(pb) = pb {
        pb.finish_and_clear();
    }
    Ok(runs)
}

/// Where a comparison writes its log: `--out`, else `NAME.mcap` of the
/// scenario; none with `--no-log`.
pub(crate) fn log_path(no_log: bool, out: Option<PathBuf>, s: &Scenario) -> Option<PathBuf> {
    if no_log {
        None
    } else {
        Some(out.unwrap_or_else(|| PathBuf::from(format!("{}.mcap", s.name))))
    }
}

/// One row of `compare`: a scheme and the in-band rule it runs with
/// (`None`: the scenario's `friction.in_band`).
type CompareRow = (SchemeName, Option<InBandChoice>);

/// The headline of `compare` without `--schemes` (on a scenario whose
/// `friction.in_band` is left at `auto`): sp-pid as the paper
/// ran it (zero in the band), SP-H with sph's default rule
/// (hold-load-pulse), with the same rule without its pulses (hold-load) and
/// with eq. 38 as printed (hold-last). A list, so a new rule is one more row.
pub(crate) const HEADLINE_ROWS: [CompareRow; 4] = [
    (SchemeName::SpPid, Some(InBandChoice::Zero)),
    (SchemeName::SpH, Some(InBandChoice::HoldLoadPulse)),
    (SchemeName::SpH, Some(InBandChoice::HoldLoad)),
    (SchemeName::SpH, Some(InBandChoice::HoldLast)),
];

/// The rows `compare` runs: the schemes asked for under the scenario's rule,
/// or [`HEADLINE_ROWS`] (with a compensator and `friction.in_band = auto`),
/// or `DEFAULT_COMPARE`.
fn compare_rows(s: &Scenario, asked: &[String]) -> Result<Vec<CompareRow>> {
    if asked.is_empty() && s.friction.enabled && s.friction.in_band == InBandChoice::Auto {
        return Ok(HEADLINE_ROWS.to_vec());
    }
    Ok(schemes_or_default(asked)?
        .into_iter()
        .map(|n| (n, None))
        .collect())
}

/// `compare` of the scheme rows on scenario `s` (untuned: `--tuning`
/// is `tuned::compare_tuned`).
pub(crate) fn compare(o: &mut String, s: &Scenario, a: CompareArgs) -> Result<()> {
    let jobs = compare_rows(s, &a.schemes)?
        .into_iter()
        .map(|(name, rule)| {
            let mut sc = s.clone();
            if let Some(r) = rule {
                sc.friction.in_band = r;
            }
            (sc, name)
        })
        .collect();
    let controller = sph_sim::pil::ControllerKind::parse("--controller", &a.controller)?;
    let runs = simulate_each_with(jobs, controller)?;
    let out = log_path(a.no_log, a.out, s);
    // The log's topics are per scheme: the first run of each scheme is logged.
    let mut logged: Vec<&RunResult> = Vec::new();
    for r in &runs {
        if !logged.iter().any(|l| l.metrics.scheme == r.metrics.scheme) {
            logged.push(r);
        }
    }
    if let Some(p) = &out {
        sph_sim::log::write_log_as(p, &logged, a.log_format)?;
    }
    if a.json {
        return json_out(
            o,
            &Runs {
                runs: runs.iter().map(|r| &r.metrics).collect(),
            },
        );
    }
    print_header(o, s);
    let refs: Vec<&RunResult> = runs.iter().collect();
    print_table(o, s, &refs);
    if runs
        .iter()
        .any(|r| r.metrics.scheme == Run::Scheme(SchemeName::SpPid))
    {
        print_rest_window(o, s)?;
    }
    if let Some(p) = &out {
        let _ = write!(o, "log: {} ({} runs", p.display(), logged.len());
        if logged.len() < runs.len() {
            let _ = write!(o, "; one run per scheme, the first of each");
        }
        let _ = writeln!(o, ")");
    }
    Ok(())
}
