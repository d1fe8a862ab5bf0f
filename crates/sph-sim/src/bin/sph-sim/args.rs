//! The command line: every command, its arguments and their help.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};
use sph_sim::names::parse_scheme;
use sph_sim::{Result, Scenario, SchemeName, DEFAULT_COMPARE};

/// The four-motor Mecanum robot on a slope, controlled by sph-core's schemes.
///
/// Without a command: `sph-sim compare paper` — sp-pid
/// and SP-H on the paper's 15° ramp, beside the paper's figures, logged to
/// paper.mcap.
#[derive(Parser)]
#[command(name = "sph-sim", version, args_conflicts_with_subcommands = true)]
pub(crate) struct Cli {
    #[command(subcommand)]
    pub(crate) command: Option<Command>,
    /// Without a command: `compare paper` with these options.
    #[command(flatten)]
    pub(crate) default: DefaultArgs,
}

/// The options of `compare` that also apply without a command (no
/// positional scenario there: a bare word is a command, e.g. the reserved
/// `paper`).
#[derive(Args)]
pub(crate) struct DefaultArgs {
    /// Override a scenario key (repeatable), e.g. --set terrain.slope_deg=10
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub(crate) set: Vec<String>,
    /// Schemes, comma-separated [default: sp-pid,sp-h].
    #[arg(long, value_name = "A,B,...", value_delimiter = ',')]
    pub(crate) schemes: Vec<String>,
    /// MCAP log of all runs [default: paper.mcap].
    #[arg(long, value_name = "FILE.mcap")]
    pub(crate) out: Option<PathBuf>,
    /// Write no log.
    #[arg(long, conflicts_with = "out")]
    pub(crate) no_log: bool,
    /// Encoding of the log's messages: json (JSON-Schema) or ros2
    /// (ros2msg schemas, CDR: ROS 2 tools); the same topics and fields, the
    /// Foxglove layout docs/foxglove/sph-fig9.json opens either.
    #[arg(long, value_name = "json|ros2", default_value = "json")]
    pub(crate) log_format: sph_sim::LogFormat,
    /// Run the comparison schemes with their free parameters tuned as
    /// `sph-sim paper --tuning` sets them (matched to SP-H's margin at
    /// J = 4·J0 on this scenario's model, or lambda), one in-band rule for
    /// all (friction.in_band; `auto` means hold-load here), and print the
    /// RMS of the command's sample-to-sample change [default schemes:
    /// sp-pid,sp-h,sp-f,sp-impact,dsmc-is].
    #[arg(long, value_enum, value_name = "matched|lambda")]
    pub(crate) tuning: Option<TuningArg>,
    /// Print {"runs": [...]}.
    #[arg(long)]
    pub(crate) json: bool,
}

#[derive(Subcommand)]
pub(crate) enum Command {
    /// Run one scheme on a scenario.
    Run(RunArgs),
    /// Run several schemes on a scenario, side by side.
    Compare(CompareArgs),
    /// Print a built-in scenario as TOML (without NAME: list them).
    Scenario {
        /// Built-in scenario name.
        name: Option<String>,
    },
    /// Monte Carlo: N random runs drawing scenario keys (--runs N --vary
    /// KEY=LO:HI ...), summarised per scheme; or one key over a list of
    /// values (--key KEY --values a,b,...).
    Sweep(SweepArgs),
    /// The operating envelope: N random runs at each of 8 slope headings
    /// (0°, 45°, … 315°; slope 0–20°, payload 0–3.28 kg, ±10 % motor and
    /// ±5 ms delay spread, trajectories of 0.3–2 m at any heading), per
    /// heading and scheme the fraction ending inside the band, the worst
    /// errors, the median RMSE and the worst runs with the line replaying each.
    Envelope(EnvelopeArgs),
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
    #[command(name = "paper")]
    LinearFigures(LinearFiguresArgs),
    /// Write the scenario's SP-H and drive as coefficients for a target:
    /// Rust consts (`--rust`) or a C `sph_sph_coeffs_t` initialiser (`--c`),
    /// built there with no f64, division or libm.
    Export(ExportArgs),
}

/// `sph-sim export CONFIG.toml --rust|--c [--out FILE]`.
#[derive(Args)]
pub(crate) struct ExportArgs {
    #[command(flatten)]
    pub(crate) source: Source,
    /// Rust consts CONTROLLER_SPH, CONTROLLER_DRIVE, CONTROLLER_DELAY_SAMPLES,
    /// CONTROLLER_TS_S (for `SPH_CONTROLLER_COEFFS` of the firmware example).
    #[arg(long, required_unless_present = "c", conflicts_with = "c")]
    pub(crate) rust: bool,
    /// A C initialiser `static const sph_sph_coeffs_t sph_coeffs` (sph.h).
    #[arg(long)]
    pub(crate) c: bool,
    /// Write to this file [default: stdout].
    #[arg(long, value_name = "FILE")]
    pub(crate) out: Option<PathBuf>,
}

/// `sph-sim paper <fig5|fig6|fig7>`.
#[derive(Args)]
pub(crate) struct LinearFiguresArgs {
    /// fig5 (step disturbance), fig6 (ramp disturbance), fig7 (margins) or
    /// summary (the README's comparison tables and rankings, Markdown).
    #[arg(value_enum)]
    pub(crate) figure: Figure,
    /// Print {"tuning", "inertia_factor", "runs": [...]} (fig5/fig6) or
    /// {..., "curves": [...]} (fig7).
    #[arg(long)]
    pub(crate) json: bool,
    /// fig5/fig6: write the curves to this MCAP file.
    #[arg(long, value_name = "FILE.mcap")]
    pub(crate) out: Option<PathBuf>,
    /// matched: each comparison scheme's free parameter (SP-IMPACT T0, SP-F
    /// T_f, DSMC-IS's inner-PD Kd) set so that its min Φ/|Δ| at
    /// J = F·J0 equals SP-H's; lambda: every filter at λ = 50 ms.
    #[arg(long, value_enum, default_value = "matched")]
    pub(crate) tuning: TuningArg,
    /// F of the inertia mismatch J = F·J0 the margins are taken at (the
    /// paper's 4; the real 7.08-kg robot is ≈ 1.2).
    #[arg(long, value_name = "F", default_value_t = 4.0)]
    pub(crate) inertia_factor: f64,
}

/// `--tuning` of `sph-sim paper`.
#[derive(Clone, Copy, clap::ValueEnum)]
pub(crate) enum TuningArg {
    /// Matched robustness (the default).
    Matched,
    /// λ = 50 ms for every filter.
    Lambda,
}

/// The figures of `sph-sim paper`.
#[derive(Clone, Copy, clap::ValueEnum)]
pub(crate) enum Figure {
    /// Fig. 5: step input disturbance of 2 V at 2 s.
    Fig5,
    /// Fig. 6: ramp input disturbance of 1 V/s from 2 s.
    Fig6,
    /// Fig. 7: smallest Φ/|Δ| for J = F·J0.
    Fig7,
    /// The Markdown summary README.md and docs/comparison.md carry (every
    /// tuning and root; ignores --tuning, --inertia-factor, --json).
    Summary,
}

#[derive(Args)]
pub(crate) struct Source {
    /// Built-in scenario name or TOML file.
    #[arg(value_name = "SCENARIO|FILE", default_value = "paper")]
    pub(crate) scenario: String,
    /// Apply a partial scenario file over it (repeatable), e.g. the
    /// controller configuration of `sph-sim identify --write-config`.
    #[arg(long = "config", value_name = "FILE.toml")]
    pub(crate) config: Vec<PathBuf>,
    /// Override a scenario key (repeatable), e.g. --set terrain.slope_deg=10
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub(crate) set: Vec<String>,
}

impl Source {
    /// The source as a replayed run's `sph-sim run` line starts.
    pub(crate) fn run_source(&self) -> sph_sim::replay::RunSource {
        sph_sim::replay::RunSource {
            scenario: self.scenario.clone(),
            config: self.config.clone(),
            set: self.set.clone(),
        }
    }

    pub(crate) fn load(&self) -> Result<Scenario> {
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
pub(crate) struct IdentifyArgs {
    /// An sph MCAP log (e.g. from `sph-sim run identify --out id.mcap`).
    pub(crate) log: PathBuf,
    /// The run to identify [default: the log's only run, or `open-loop`].
    #[arg(long, value_name = "SCHEME")]
    pub(crate) run: Option<String>,
    /// Print {"run": ..., "motors": [{"motor": "fl", "a": ..., ...}], "mean": {...}}.
    #[arg(long)]
    pub(crate) json: bool,
    /// Write the tuned controller configuration (TOML) to this file.
    #[arg(long, value_name = "FILE.toml")]
    pub(crate) write_config: Option<PathBuf>,
    /// Controller sample time of the written configuration, s.
    #[arg(long, value_name = "S", default_value_t = 0.025)]
    pub(crate) ts: f64,
}

#[derive(Args)]
pub(crate) struct RunArgs {
    #[command(flatten)]
    pub(crate) source: Source,
    /// Scheme [default: the scenario's controller.scheme].
    #[arg(long, value_name = "NAME")]
    pub(crate) scheme: Option<String>,
    /// Write the run to this MCAP file.
    #[arg(long, value_name = "FILE.mcap")]
    pub(crate) out: Option<PathBuf>,
    /// Controller: host (the simulator's, f64), host-f32 (the board's twin
    /// on the host) or qemu (the PIL image under qemu-system-arm; image:
    /// SPH_PIL_IMAGE or examples/firmware's release build).
    #[arg(long, value_name = "host|host-f32|qemu", default_value = "host")]
    pub(crate) controller: String,
    /// Encoding of the log's messages: json (JSON-Schema) or ros2
    /// (ros2msg schemas, CDR: ROS 2 tools); the same topics and fields, the
    /// Foxglove layout docs/foxglove/sph-fig9.json opens either.
    #[arg(long, value_name = "json|ros2", default_value = "json")]
    pub(crate) log_format: sph_sim::LogFormat,
    /// Print one JSON object.
    #[arg(long)]
    pub(crate) json: bool,
}

#[derive(Args)]
pub(crate) struct CompareArgs {
    #[command(flatten)]
    pub(crate) source: Source,
    /// Schemes, comma-separated [default: sp-pid,sp-h].
    #[arg(long, value_name = "A,B,...", value_delimiter = ',')]
    pub(crate) schemes: Vec<String>,
    /// MCAP log of all runs [default: <scenario>.mcap].
    #[arg(long, value_name = "FILE.mcap")]
    pub(crate) out: Option<PathBuf>,
    /// Write no log.
    #[arg(long, conflicts_with = "out")]
    pub(crate) no_log: bool,
    /// Encoding of the log's messages: json (JSON-Schema) or ros2
    /// (ros2msg schemas, CDR: ROS 2 tools); the same topics and fields, the
    /// Foxglove layout docs/foxglove/sph-fig9.json opens either.
    #[arg(long, value_name = "json|ros2", default_value = "json")]
    pub(crate) log_format: sph_sim::LogFormat,
    /// Run the comparison schemes with their free parameters tuned as
    /// `sph-sim paper --tuning` sets them (matched to SP-H's margin at
    /// J = 4·J0 on this scenario's model, or lambda), one in-band rule for
    /// all (friction.in_band; `auto` means hold-load here), and print the
    /// RMS of the command's sample-to-sample change [default schemes:
    /// sp-pid,sp-h,sp-f,sp-impact,dsmc-is].
    #[arg(long, value_enum, value_name = "matched|lambda")]
    pub(crate) tuning: Option<TuningArg>,
    /// Controller: host, host-f32 or qemu (as for `run`; the board runs
    /// sp-h only, so host-f32 and qemu need --schemes sp-h).
    #[arg(long, value_name = "host|host-f32|qemu", default_value = "host")]
    pub(crate) controller: String,
    /// Print {"runs": [...]}.
    #[arg(long)]
    pub(crate) json: bool,
}

#[derive(Args)]
pub(crate) struct SweepArgs {
    #[command(flatten)]
    pub(crate) source: Source,
    /// Random form: the number of runs, each drawing every --vary key.
    #[arg(long, value_name = "N", required_unless_present = "key")]
    pub(crate) runs: Option<usize>,
    /// Random form: seed of the draws (run i depends only on the seed and i).
    #[arg(long, value_name = "S", default_value_t = 0, requires = "runs")]
    pub(crate) seed: u64,
    /// Random form: a numeric scenario key drawn in [LO, HI] (repeatable),
    /// e.g. --vary terrain.slope_deg=0:20 --vary spread.delay_offset_s[0]=-0.003:0.003
    #[arg(long = "vary", value_name = "KEY=LO:HI", requires = "runs")]
    pub(crate) vary: Vec<String>,
    /// Random form: uniform or latin-hypercube draws.
    #[arg(
        long,
        value_name = "uniform|latin-hypercube",
        default_value = "uniform",
        requires = "runs"
    )]
    pub(crate) sampling: String,
    /// Random form: write one row per (run, scheme) to FILE.csv or FILE.jsonl.
    #[arg(long, value_name = "FILE.csv|FILE.jsonl", requires = "runs")]
    pub(crate) out: Option<PathBuf>,
    /// Threads [default: every core].
    #[arg(long, value_name = "N")]
    pub(crate) threads: Option<usize>,
    /// Grid form: the key to vary, e.g. terrain.slope_deg.
    #[arg(long, value_name = "KEY", requires = "values", conflicts_with = "runs")]
    pub(crate) key: Option<String>,
    /// Grid form: its values, comma-separated (TOML values).
    #[arg(
        long,
        value_name = "V1,V2,...",
        value_delimiter = ',',
        requires = "key"
    )]
    pub(crate) values: Vec<String>,
    /// Schemes, comma-separated [default: sp-pid,sp-h].
    #[arg(long, value_name = "A,B,...", value_delimiter = ',')]
    pub(crate) schemes: Vec<String>,
    /// Print {"runs": [...]} (grid form: {"key": ..., "runs": [...]}).
    #[arg(long)]
    pub(crate) json: bool,
}

/// `sph-sim envelope [--runs N] [--seed S] [--schemes A,B] [--json]`.
#[derive(Args)]
pub(crate) struct EnvelopeArgs {
    #[command(flatten)]
    pub(crate) source: Source,
    /// Runs per heading.
    #[arg(long, value_name = "N", default_value_t = 1000)]
    pub(crate) runs: usize,
    /// Seed of the draws (the same draws at every heading).
    #[arg(long, value_name = "S", default_value_t = 0)]
    pub(crate) seed: u64,
    /// Schemes, comma-separated [default: sp-pid,sp-h].
    #[arg(long, value_name = "A,B,...", value_delimiter = ',')]
    pub(crate) schemes: Vec<String>,
    /// Threads [default: every core].
    #[arg(long, value_name = "N")]
    pub(crate) threads: Option<usize>,
    /// Print {"cells": [...]}.
    #[arg(long)]
    pub(crate) json: bool,
}

/// The schemes asked for (their names read here), or `DEFAULT_COMPARE`.
pub(crate) fn schemes_or_default(v: &[String]) -> Result<Vec<SchemeName>> {
    if v.is_empty() {
        Ok(DEFAULT_COMPARE.to_vec())
    } else {
        v.iter().map(|n| parse_scheme(n)).collect()
    }
}
