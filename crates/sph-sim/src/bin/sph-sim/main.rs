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
//! | `envelope` | `envelope` |
//! | `export` | `export CONFIG.toml --rust|--c` |

mod args;
mod envelope;
mod export;
mod identify;
mod paper;
mod present;
mod sweep;

use std::fmt::Write as _;
use std::io::{IsTerminal, Write as _};
use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use sph_sim::names::scheme_names;
use sph_sim::{Error, Metrics, Result, RunResult, Scenario, BUILTIN_NAMES, DEFAULT_COMPARE};

use args::{Cli, Command, CompareArgs, DefaultArgs, RunArgs, Source};
use present::{print_header, print_table};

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
        Some(Command::Paper(a)) => {
            o.push_str(&paper::paper(&a)?);
            Ok(())
        }
        Some(Command::Export(a)) => export::export(o, a),
        Some(Command::Schemes) => {
            for n in scheme_names() {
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
    let r = sph_sim::run(&s, a.scheme.as_deref(), a.out.as_deref())?;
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

/// The schemes asked for, or `DEFAULT_COMPARE`.
pub(crate) fn schemes_or_default(v: &[String]) -> Vec<String> {
    if v.is_empty() {
        DEFAULT_COMPARE.iter().map(|s| s.to_string()).collect()
    } else {
        v.to_vec()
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

fn compare(o: &mut String, a: CompareArgs) -> Result<()> {
    let s = a.source.load()?;
    let schemes = schemes_or_default(&a.schemes);
    let pb = progress(schemes.len());
    let mut runs: Vec<RunResult> = Vec::new();
    for name in &schemes {
        if let Some(pb) = &pb {
            pb.set_message(name.clone());
        }
        runs.push(sph_sim::simulate(&s, Some(name))?);
        if let Some(pb) = &pb {
            pb.inc(1);
        }
    }
    if let Some(pb) = pb {
        pb.finish_and_clear();
    }
    let out = if a.no_log {
        None
    } else {
        Some(
            a.out
                .unwrap_or_else(|| PathBuf::from(format!("{}.mcap", s.name))),
        )
    };
    if let Some(p) = &out {
        let refs: Vec<&RunResult> = runs.iter().collect();
        sph_sim::log::write_log(p, &refs)?;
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
    if let Some(p) = &out {
        let _ = writeln!(o, "log: {} ({} runs)", p.display(), runs.len());
    }
    Ok(())
}
