//! `sph-sim`: the paper's slope experiment and other scenarios from the
//! command line. Without arguments it is `sph-sim compare paper`.

use std::fmt::Write as _;
use std::io::{IsTerminal, Write as _};
use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use sph_sim::metrics::paper_figure;
use sph_sim::{Error, Metrics, Result, RunResult, Scenario, BUILTIN_NAMES, DEFAULT_COMPARE};

/// The four-motor Mecanum robot on a slope, controlled by sph-core's schemes.
///
/// Without a command: `sph-sim compare paper` — the earlier scheme (sp-pid)
/// and SP-H on the paper's 15° ramp, beside the paper's figures, logged to
/// paper.mcap.
#[derive(Parser)]
#[command(name = "sph-sim", version, args_conflicts_with_subcommands = true)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    /// Without a command: `compare paper` with these options.
    #[command(flatten)]
    default: DefaultArgs,
}

/// The options of `compare` that also apply without a command (no
/// positional scenario there: a bare word is a command, e.g. the reserved
/// `paper`).
#[derive(Args)]
struct DefaultArgs {
    /// Override a scenario key (repeatable), e.g. --set terrain.slope_deg=10
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// Schemes, comma-separated [default: sp-pid,sp-h].
    #[arg(long, value_name = "A,B,...", value_delimiter = ',')]
    schemes: Vec<String>,
    /// MCAP log of all runs [default: paper.mcap].
    #[arg(long, value_name = "FILE.mcap")]
    out: Option<PathBuf>,
    /// Write no log.
    #[arg(long, conflicts_with = "out")]
    no_log: bool,
    /// Print {"runs": [...]}.
    #[arg(long)]
    json: bool,
}

#[derive(Subcommand)]
enum Command {
    /// Run one scheme on a scenario.
    Run(RunArgs),
    /// Run several schemes on a scenario, side by side.
    Compare(CompareArgs),
    /// Print a built-in scenario as TOML (without NAME: list them).
    Scenario {
        /// Built-in scenario name.
        name: Option<String>,
    },
    /// Vary one scenario key over values, for each scheme.
    Sweep(SweepArgs),
    /// List the control schemes.
    Schemes,
    /// Identify A, B, L and the friction voltages of every motor from a
    /// log of open-loop step tests (`sph-sim run identify --out id.mcap`),
    /// least squares beside the paper's eq. 10; optionally write a tuned
    /// SP-H configuration.
    Identify(IdentifyArgs),
    /// The paper's linear figures (Section 6): the Fig. 5/6 tables (nominal
    /// linear loop, step / ramp input disturbance, all six schemes) and the
    /// Fig. 7 robustness margins (J = 4·J0).
    Paper(PaperArgs),
    /// Write the scenario's SP-H and drive as coefficients for a target:
    /// Rust consts (`--rust`) or a C `sph_sph_coeffs_t` initialiser (`--c`),
    /// built there with no f64, division or libm.
    Export(ExportArgs),
}

/// `sph-sim export CONFIG.toml --rust|--c [--out FILE]`.
#[derive(Args)]
struct ExportArgs {
    #[command(flatten)]
    source: Source,
    /// Rust consts CONTROLLER_SPH, CONTROLLER_DRIVE, CONTROLLER_DELAY_SAMPLES,
    /// CONTROLLER_TS_S (for `SPH_CONTROLLER_COEFFS` of the firmware example).
    #[arg(long, required_unless_present = "c", conflicts_with = "c")]
    rust: bool,
    /// A C initialiser `static const sph_sph_coeffs_t sph_coeffs` (sph.h).
    #[arg(long)]
    c: bool,
    /// Write to this file [default: stdout].
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
}

/// `sph-sim paper <fig5|fig6|fig7>`.
#[derive(Args)]
struct PaperArgs {
    /// fig5 (step disturbance), fig6 (ramp disturbance) or fig7 (margins).
    #[arg(value_enum)]
    figure: Figure,
    /// Print {"runs": [...]} (fig5/fig6) or {"curves": [...]} (fig7).
    #[arg(long)]
    json: bool,
    /// fig5/fig6: write the curves to this MCAP file.
    #[arg(long, value_name = "FILE.mcap")]
    out: Option<PathBuf>,
}

/// The figures of `sph-sim paper`.
#[derive(Clone, Copy, clap::ValueEnum)]
enum Figure {
    /// Fig. 5: step input disturbance of 2 V at 2 s.
    Fig5,
    /// Fig. 6: ramp input disturbance of 1 V/s from 2 s.
    Fig6,
    /// Fig. 7: smallest Φ/|Δ| for J = 4·J0.
    Fig7,
}

#[derive(Args)]
struct Source {
    /// Built-in scenario name or TOML file.
    #[arg(value_name = "SCENARIO|FILE", default_value = "paper")]
    scenario: String,
    /// Apply a partial scenario file over it (repeatable), e.g. the
    /// controller configuration of `sph-sim identify --write-config`.
    #[arg(long = "config", value_name = "FILE.toml")]
    config: Vec<PathBuf>,
    /// Override a scenario key (repeatable), e.g. --set terrain.slope_deg=10
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
}

impl Source {
    fn load(&self) -> Result<Scenario> {
        let mut s = Scenario::load(&self.scenario)?;
        for c in &self.config {
            s = s.with_file(c)?;
        }
        if self.set.is_empty() {
            Ok(s)
        } else {
            s.with_assignments(&self.set)
        }
    }
}

#[derive(Args)]
struct IdentifyArgs {
    /// An sph MCAP log (e.g. from `sph-sim run identify --out id.mcap`).
    log: PathBuf,
    /// The run to identify [default: the log's only run, or `open-loop`].
    #[arg(long, value_name = "SCHEME")]
    run: Option<String>,
    /// Print {"run": ..., "motors": [{"motor": "fl", "a": ..., ...}], "mean": {...}}.
    #[arg(long)]
    json: bool,
    /// Write the tuned controller configuration (TOML) to this file.
    #[arg(long, value_name = "FILE.toml")]
    write_config: Option<PathBuf>,
    /// Controller sample time of the written configuration, s.
    #[arg(long, value_name = "S", default_value_t = 0.025)]
    ts: f64,
}

#[derive(Args)]
struct RunArgs {
    #[command(flatten)]
    source: Source,
    /// Scheme [default: the scenario's controller.scheme].
    #[arg(long, value_name = "NAME")]
    scheme: Option<String>,
    /// Write the run to this MCAP file.
    #[arg(long, value_name = "FILE.mcap")]
    out: Option<PathBuf>,
    /// Print one JSON object.
    #[arg(long)]
    json: bool,
}

#[derive(Args)]
struct CompareArgs {
    #[command(flatten)]
    source: Source,
    /// Schemes, comma-separated [default: sp-pid,sp-h].
    #[arg(long, value_name = "A,B,...", value_delimiter = ',')]
    schemes: Vec<String>,
    /// MCAP log of all runs [default: <scenario>.mcap].
    #[arg(long, value_name = "FILE.mcap")]
    out: Option<PathBuf>,
    /// Write no log.
    #[arg(long, conflicts_with = "out")]
    no_log: bool,
    /// Print {"runs": [...]}.
    #[arg(long)]
    json: bool,
}

#[derive(Args)]
struct SweepArgs {
    #[command(flatten)]
    source: Source,
    /// The key to vary, e.g. terrain.slope_deg.
    #[arg(long, value_name = "KEY")]
    key: String,
    /// Its values, comma-separated (TOML values).
    #[arg(long, value_name = "V1,V2,...", value_delimiter = ',', required = true)]
    values: Vec<String>,
    /// Schemes, comma-separated [default: sp-pid,sp-h].
    #[arg(long, value_name = "A,B,...", value_delimiter = ',')]
    schemes: Vec<String>,
    /// Print {"key": ..., "runs": [...]}.
    #[arg(long)]
    json: bool,
}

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
        Some(Command::Sweep(a)) => sweep(o, a),
        Some(Command::Identify(a)) => identify(o, a),
        Some(Command::Paper(a)) => {
            let figure = match a.figure {
                Figure::Fig5 => sph_sim::linear::LinearFigure::Fig5,
                Figure::Fig6 => sph_sim::linear::LinearFigure::Fig6,
                Figure::Fig7 => sph_sim::linear::LinearFigure::Fig7,
            };
            o.push_str(&sph_sim::linear::paper(figure, a.json, a.out.as_deref())?);
            Ok(())
        }
        Some(Command::Export(a)) => export(o, a),
        Some(Command::Schemes) => {
            for n in sph_core::SCHEME_NAMES {
                let _ = writeln!(o, "{n}");
            }
            Ok(())
        }
    }
}

/// `sph-sim export`: SP-H as the scenario configures it (`smith_config`)
/// and its drive (friction compensator and saturation, as for `sp-h`).
fn export(o: &mut String, a: ExportArgs) -> Result<()> {
    let s = a.source.load()?;
    let drive = sph_sim::sim::motor_drive(&s, "sp-h")?;
    let design = sph_sim::export::ExportDesign {
        smith: sph_sim::sim::smith_config(&s)?,
        friction: drive.friction().map(|f| f.params()),
        drive_limit_v: drive.saturation().limit_v(),
    };
    let text = if a.rust {
        sph_sim::export::rust_const(&design, "CONTROLLER")
    } else {
        sph_sim::export::c_initialiser(&design, "sph_coeffs")
    }
    .map_err(|e| Error::Core {
        context: "export".to_string(),
        source: e,
    })?;
    match &a.out {
        Some(p) => std::fs::write(p, &text).map_err(|e| Error::Io {
            path: p.clone(),
            source: e,
        }),
        None => {
            o.push_str(&text);
            Ok(())
        }
    }
}

/// `compare --json`.
#[derive(serde::Serialize)]
struct Runs<'a> {
    runs: Vec<&'a Metrics>,
}

/// `sweep --json`.
#[derive(serde::Serialize)]
struct Sweep<'a> {
    key: &'a str,
    runs: Vec<SweepRow<'a>>,
}

#[derive(serde::Serialize)]
struct SweepRow<'a> {
    value: &'a str,
    #[serde(flatten)]
    metrics: &'a Metrics,
}

fn json_out(o: &mut String, v: &impl serde::Serialize) -> Result<()> {
    let text = serde_json::to_string_pretty(v).map_err(|e| Error::Log {
        path: PathBuf::from("<stdout>"),
        reason: e.to_string(),
    })?;
    let _ = writeln!(o, "{text}");
    Ok(())
}

fn identify(o: &mut String, a: IdentifyArgs) -> Result<()> {
    let log = sph_sim::read_log(&a.log)?;
    let id = sph_sim::tune::identify_log(&log, a.run.as_deref())?;
    let config = match &a.write_config {
        Some(p) => {
            if !(a.ts.is_finite() && (1e-4..=1.0).contains(&a.ts)) {
                return Err(Error::key(
                    "--ts",
                    format!("must be in [0.0001, 1] s (got {})", a.ts),
                ));
            }
            let text = id.config_toml(a.ts)?;
            // Refuse to write a configuration scenarios would not accept.
            Scenario::paper().merged(&toml::from_str(&text).map_err(|e| Error::Log {
                path: p.clone(),
                reason: format!("generated configuration does not parse: {e}"),
            })?)?;
            std::fs::write(p, &text).map_err(|e| Error::Io {
                path: p.clone(),
                source: e,
            })?;
            Some(p)
        }
        None => None,
    };
    if a.json {
        return json_out(o, &id);
    }
    let _ = writeln!(
        o,
        "{}: run `{}`, pulse {:.4} rad — least squares │ eq. 10",
        a.log.display(),
        id.run,
        id.pulse_rad
    );
    let _ = writeln!(
        o,
        "{:5} {:>9} {:>8} {:>8} {:>8} {:>8} {:>6} {:>9} │ {:>9} {:>8} {:>8}",
        "motor", "A", "B", "L ms", "Vs V", "Vk V", "steps", "rms rad", "A", "B", "L ms"
    );
    for m in &id.motors {
        let i = &m.id;
        let _ = writeln!(
            o,
            "{:5} {:>9.2} {:>8.3} {:>8.2} {:>8.3} {:>8.4} {:>6} {:>9.4} │ {:>9.1} {:>8.2} {:>8.1}",
            m.motor,
            i.a,
            i.b,
            1e3 * i.delay_s,
            i.stiction_v,
            i.coulomb_v,
            i.steps,
            i.rms_residual_rad,
            i.eq10.a,
            i.eq10.b,
            1e3 * i.eq10.delay_s
        );
    }
    let m = &id.mean;
    let _ = writeln!(
        o,
        "{:5} {:>9.2} {:>8.3} {:>8.2} {:>8.3} {:>8.4}",
        "mean",
        m.a,
        m.b,
        1e3 * m.delay_s,
        m.stiction_v,
        m.coulomb_v
    );
    let _ = writeln!(o, "A rad/(V·s²), B 1/s, L ms; Vs stiction, Vk Coulomb (V).");
    if let Some(p) = config {
        let _ = writeln!(
            o,
            "config: {} (now: sph-sim run {})",
            p.display(),
            p.display()
        );
    }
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

fn schemes_or_default(v: &[String]) -> Vec<String> {
    if v.is_empty() {
        DEFAULT_COMPARE.iter().map(|s| s.to_string()).collect()
    } else {
        v.to_vec()
    }
}

fn progress(total: usize) -> Option<ProgressBar> {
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

fn sweep(o: &mut String, a: SweepArgs) -> Result<()> {
    let base = a.source.load()?;
    let schemes = schemes_or_default(&a.schemes);
    let pb = progress(schemes.len() * a.values.len());
    let mut rows = Vec::new();
    for v in &a.values {
        let s = base.with_assignments(&[format!("{}={}", a.key, v)])?;
        for name in &schemes {
            if let Some(pb) = &pb {
                pb.set_message(format!("{}={v} {name}", a.key));
            }
            let r = sph_sim::simulate(&s, Some(name))?;
            if let Some(pb) = &pb {
                pb.inc(1);
            }
            rows.push((v.clone(), r.metrics));
        }
    }
    if let Some(pb) = pb {
        pb.finish_and_clear();
    }
    if a.json {
        return json_out(
            o,
            &Sweep {
                key: &a.key,
                runs: rows
                    .iter()
                    .map(|(value, metrics)| SweepRow { value, metrics })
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

/// True if `s` is the paper's physical setup (whatever its controller).
fn is_paper_setup(s: &Scenario) -> bool {
    let p = Scenario::paper();
    s.terrain == p.terrain
        && s.robot == p.robot
        && s.motor == p.motor
        && s.spread == p.spread
        && s.trajectory == p.trajectory
        && s.controller.ts_s == p.controller.ts_s
}

fn print_header(o: &mut String, s: &Scenario) {
    let _ = writeln!(o, "{}: {}", s.name, s.description);
}

fn print_table(o: &mut String, s: &Scenario, runs: &[&RunResult]) {
    let paper = is_paper_setup(s);
    let _ = write!(
        o,
        "{:8} {:10} {:>8} {:>8} {:>8} {:>10} {:>9} {:>7} {:>9}",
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
    if paper {
        let _ = write!(o, " │ {:>9} {:>10}", "paper SSE", "paper RMSE");
    }
    let _ = writeln!(o);
    for r in runs {
        let m = &r.metrics;
        let _ = write!(
            o,
            "{:8} {:10} {:>8.2} {:>8.2} {:>8.2} {:>10.2} {:>9} {:>7.1} {:>9}",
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
        if paper {
            match paper_figure(&m.scheme) {
                Some(f) => {
                    let _ = write!(o, " │ {:>9.2} {:>10.2}", f.sse_mm, f.rmse_mm);
                }
                None => {
                    let _ = write!(o, " │ {:>9} {:>10}", "-", "-");
                }
            }
        }
        let _ = writeln!(o);
    }
    if paper {
        let _ = writeln!(o,
            "SSE: position error at the end of the hold; band: largest error over its last second; \
             restarts: wheel break-aways during the hold; ±2 pulses = 1.6 mm."
        );
    }
}
