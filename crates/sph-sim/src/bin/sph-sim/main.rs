//! `sph-sim`: the paper's slope experiment and other scenarios from the
//! command line. Without arguments it is `sph-sim compare paper`.
//!
//! | file | idea |
//! |---|---|
//! | `args` | the commands and their arguments |
//! | `present` | what the commands print: headers, tables, JSON, progress |
//! | `runs` | `run` and `compare`: one scenario, one or several schemes, the log |
//! | `linear_figures` | `paper fig5|fig6|fig7|summary` |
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
mod runs;
mod sweep;
mod tuned;

use std::fmt::Write as _;
use std::io::Write as _;
use std::process::ExitCode;

use clap::Parser;
use sph_sim::{Result, Scenario, SchemeName, BUILTIN_NAMES};

use args::{Cli, Command, CompareArgs, DefaultArgs, Source};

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
                controller: sph_sim::pil::ControllerKind::Host.as_str().to_string(),
                json: d.json,
            },
        ),
        Some(Command::Run(a)) => runs::run(o, a),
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

/// `compare`: the tuned comparison with `--tuning`, else the scheme rows.
fn compare(o: &mut String, a: CompareArgs) -> Result<()> {
    let s = a.source.load()?;
    match a.tuning {
        Some(t) => tuned::compare_tuned(o, &s, &a, t),
        None => runs::compare(o, &s, a),
    }
}
