//! `sph-sim`: the paper's slope experiment and other scenarios from the
//! command line. Without arguments it is `sph-sim compare paper`.
//!
//! | file | idea |
//! |---|---|
//! | `args` | the commands and their arguments |
//! | `present` | the text tables |
//! | `paper` | `paper fig5|fig6|fig7` |
//! | `identify` | `identify LOG.mcap` |
//! | `sweep` | `sweep` |
//! | `tuned` | `compare --tuning`: the comparison schemes tuned, on the robot |
//! | `envelope` | `envelope` |
//! | `export` | `export CONFIG.toml --rust|--c` |

mod args;
mod envelope;
mod export;
mod identify;
mod linear_figures;
mod present;
mod sweep;
mod tuned;

use std::fmt::Write as _;
use std::io::{IsTerminal, Write as _};
use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use sph_sim::names::parse_scheme;
use sph_sim::{
    Error, InBandChoice, Metrics, Result, Run, RunResult, Scenario, SchemeName, BUILTIN_NAMES,
    DEFAULT_COMPARE,
};

use args::{Cli, Command, CompareArgs, DefaultArgs, RunArgs, Source};
use present::{print_header, print_rest_window, print_table};

fn main() -> ExitCode {
    let cli = Cli::parse();
    let mut o = String::new();
    let result = dispatch(&mut o, cli.command, cli.default);
    // Output goes out in one piece; a reader that went away (`| head`) is
    // not an error.
    let mut stdout = std::io::stdout().lock();
    if let Err(e) = stdout.write_all(o.as_bytes()).and_then(|()| stdout.flush()) {
        if e.kind() != std::io::ErrorKind::BrokenPipe {
            let _ = writeln!(std::io::stderr(), "sph-sim: error: stdout: {e}");
            return ExitCode::from(1);
        }
    }
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            let _ = writeln!(std::io::stderr(), "sph-sim: error: {e}");
            ExitCode::from(if e.is_input_error() { 2 } else { 1 })
        }
    }
}

fn dispatch(o: &mut String, command: Option<Command>, d: DefaultArgs) -> Result<()> {
    match command {
        None => compare(
            o,
            CompareArgs {
                source: Source {
                    scenario: "paper".to_string(),
                    config: Vec::new(),
                    set: d.set,
                },
                schemes: d.schemes,
                out: d.out,
                no_log: d.no_log,
                log_format: d.log_format,
                tuning: d.tuning,
                json: d.json,
            },
        ),
        Some(Command::Run(a)) => run(o, a),
        Some(Command::Compare(a)) => compare(o, a),
        Some(Command::Scenario { name: None }) => {
            for n in BUILTIN_NAMES {
                let s = Scenario::builtin(n)?;
                let _ = writeln!(o, "{n:10} {}", s.description);
            }
            Ok(())
        }
        Some(Command::Scenario { name: Some(n) }) => {
            let s = Scenario::builtin(&n)?;
            let _ = write!(o, "{}", s.to_toml()?);
            Ok(())
        }
        Some(Command::Sweep(a)) => sweep::sweep(o, a),
        Some(Command::Envelope(a)) => envelope::envelope(o, a),
        Some(Command::Identify(a)) => identify::identify(o, a),
        Some(Command::LinearFigures(a)) => {
            o.push_str(&linear_figures::linear_figures(&a)?);
            Ok(())
        }
        Some(Command::Export(a)) => export::export(o, a),
        Some(Command::Schemes) => {
            for n in SchemeName::NAMES {
                let _ = writeln!(o, "{n}");
            }
            Ok(())
        }
    }
}

/// `compare --json`.
#[derive(serde::Serialize)]
struct Runs<'a> {
    runs: Vec<&'a Metrics>,
}

/// `v` as pretty JSON.
pub(crate) fn pretty_json(v: &impl serde::Serialize) -> Result<String> {
    serde_json::to_string_pretty(v).map_err(|e| Error::Log {
        path: PathBuf::from("<stdout>"),
        reason: e.to_string(),
    })
}

/// Prints `v` as pretty JSON and a newline.
pub(crate) fn json_out(o: &mut String, v: &impl serde::Serialize) -> Result<()> {
    let text = pretty_json(v)?;
    let _ = writeln!(o, "{text}");
    Ok(())
}

fn run(o: &mut String, a: RunArgs) -> Result<()> {
    let s = a.source.load()?;
    // `--scheme open-loop` names the open-loop scenario's own run.
    let scheme = match a.scheme.as_deref().map(str::parse::<Run>).transpose()? {
        Some(Run::OpenLoop) if s.excitation.enabled => None,
        Some(Run::OpenLoop) => Some(parse_scheme(sph_sim::OPEN_LOOP)?),
        asked => asked.and_then(Run::scheme),
    };
    let r = sph_sim::run_as(&s, scheme, a.out.as_deref(), a.log_format)?;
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

/// The schemes asked for (their names read here), or `DEFAULT_COMPARE`.
pub(crate) fn schemes_or_default(v: &[String]) -> Result<Vec<SchemeName>> {
    if v.is_empty() {
        Ok(DEFAULT_COMPARE.to_vec())
    } else {
        v.iter().map(|n| parse_scheme(n)).collect()
    }
}

/// A progress bar on stderr for `total` runs, when a person is watching.
pub(crate) fn progress(total: usize) -> Option<ProgressBar> {
    // Only long work, and only for a person watching.
    if total < 4 || !std::io::stdout().is_terminal() {
        return None;
    }
    let pb = ProgressBar::with_draw_target(Some(total as u64), ProgressDrawTarget::stderr());
    if let Ok(style) = ProgressStyle::with_template("{bar:40} {pos}/{len} runs  {msg}") {
        pb.set_style(style);
    }
    Some(pb)
}

/// Runs each (scenario, scheme) job in turn, with a progress bar for a
/// person watching.
pub(crate) fn simulate_each(jobs: Vec<(Scenario, SchemeName)>) -> Result<Vec<RunResult>> {
    let pb = progress(jobs.len());
    let mut runs = Vec::with_capacity(jobs.len());
    for (sc, scheme) in &jobs {
        if let Some(pb) = &pb {
            pb.set_message(scheme.as_str());
        }
        runs.push(sph_sim::simulate(sc, Some(*scheme))?);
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

fn compare(o: &mut String, a: CompareArgs) -> Result<()> {
    let s = a.source.load()?;
    if let Some(t) = a.tuning {
        return tuned::compare_tuned(o, &s, &a, t);
    }
    let jobs = compare_rows(&s, &a.schemes)?
        .into_iter()
        .map(|(name, rule)| {
            let mut sc = s.clone();
            if let Some(r) = rule {
                sc.friction.in_band = r;
            }
            (sc, name)
        })
        .collect();
    let runs = simulate_each(jobs)?;
    let out = log_path(a.no_log, a.out, &s);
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
    print_header(o, &s);
    let refs: Vec<&RunResult> = runs.iter().collect();
    print_table(o, &s, &refs);
    if runs
        .iter()
        .any(|r| r.metrics.scheme == Run::Scheme(SchemeName::SpPid))
    {
        print_rest_window(o, &s)?;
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
