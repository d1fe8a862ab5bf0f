//! `sph-sim compare SCENARIO --schemes … --tuning matched|lambda`: the
//! comparison schemes on the simulated robot, each with its free parameter
//! as `sph-sim paper --tuning` sets it, under one in-band rule, with the
//! RMS of the command's sample-to-sample change beside SSE and RMSE.

use std::fmt::Write as _;

use sph_design::linear::PAPER_SCHEMES;
use sph_design::robustness::{tuned_designs, Tuning, DEFAULT_INERTIA_FACTOR};
use sph_sim::{Error, InBandChoice, Metrics, Result, RunResult, Scenario};

use crate::args::{CompareArgs, TuningArg};
use crate::present::json_out;
use crate::present::{print_header, print_table};
use crate::runs::{log_path, simulate_each};

/// The schemes `--tuning` runs without `--schemes`.
pub(crate) const TUNED_SCHEMES: [&str; 5] = ["sp-pid", "sp-h", "sp-f", "sp-impact", "dsmc-is"];

/// The in-band rule every scheme runs with when the scenario leaves it at
/// `auto`: hold the load-equivalent voltage `−d̂` inside the band (every
/// scheme has a disturbance estimate), without SP-H's pulses, so that no
/// scheme gets a rule the others lack.
pub(crate) const TUNED_IN_BAND: InBandChoice = InBandChoice::HoldLoad;

/// One robot run of a tuned scheme.
#[derive(serde::Serialize)]
struct TunedRobotRun<'a> {
    #[serde(flatten)]
    metrics: &'a Metrics,
    /// The free parameter (`t0_s`, `filter_s`, `compensator_kd`,
    /// `lambda_s`), `null` without one.
    free_parameter: Option<String>,
    /// The value the tuning gives it.
    free_value: Option<f64>,
    /// The value the robot's controller runs with (DSMC-IS: its default
    /// inner-PD gain, which the scenario does not set).
    run_value: Option<f64>,
    /// RMS over the run and the four motors of the applied voltage's change
    /// from one controller sample to the next, V.
    command_step_rms_v: f64,
}

/// `compare --json` with `--tuning`.
#[derive(serde::Serialize)]
struct TunedRobotRuns<'a> {
    tuning: &'static str,
    inertia_factor: f64,
    in_band: String,
    runs: Vec<TunedRobotRun<'a>>,
}

/// RMS of `v[k] − v[k−1]` over every motor's applied voltage, V.
pub(crate) fn command_step_rms_v(r: &RunResult) -> f64 {
    let (mut sum, mut n) = (0.0, 0usize);
    for m in &r.series.motors {
        for w in m.applied_v.windows(2) {
            let d = w[1] - w[0];
            sum += d * d;
            n += 1;
        }
    }
    if n == 0 {
        0.0
    } else {
        (sum / n as f64).sqrt()
    }
}

pub(crate) fn compare_tuned(
    o: &mut String,
    s: &Scenario,
    a: &CompareArgs,
    t: TuningArg,
) -> Result<()> {
    let tuning = match t {
        TuningArg::Matched => Tuning::Matched,
        TuningArg::Lambda => Tuning::Lambda,
    };
    let names: Vec<String> = if a.schemes.is_empty() {
        TUNED_SCHEMES.iter().map(|n| n.to_string()).collect()
    } else {
        a.schemes.clone()
    };
    for n in &names {
        if !PAPER_SCHEMES.contains(&n.as_str()) {
            return Err(Error::key(
                "schemes",
                format!(
                    "`{n}` is not a scheme of the comparison ({})",
                    PAPER_SCHEMES.join(", ")
                ),
            ));
        }
    }
    let refs: Vec<&str> = names.iter().map(String::as_str).collect();
    let design = s.smith_config()?;
    let designs =
        tuned_designs(&refs, &design, tuning, DEFAULT_INERTIA_FACTOR).map_err(|e| Error::Core {
            context: "tuning".to_string(),
            source: e,
        })?;
    let rule = if s.friction.in_band == InBandChoice::Auto {
        TUNED_IN_BAND
    } else {
        s.friction.in_band
    };
    let mut jobs = Vec::with_capacity(designs.len());
    let mut used: Vec<Option<f64>> = Vec::with_capacity(designs.len());
    for d in &designs {
        let mut sc = s.clone();
        sc.friction.in_band = rule;
        // SP-F's T_f and SP-IMPACT's T0 are the design's λ (as
        // `AnyScheme::by_name` reads it); SP-H keeps the scenario's λ.
        let run_value = match (d.scheme.as_str(), d.free_value) {
            ("sp-f" | "sp-impact", Some(v)) => {
                sc.model.lambda_s = v;
                Some(v)
            }
            ("sp-h", _) => Some(sc.model.lambda_s),
            ("dsmc-is", _) => match sc.motor_scheme(sph_sim::SchemeName::DsmcIs)? {
                sph_core::AnyScheme::DsmcIs(m) => Some(m.config().compensator.kd),
                _ => None,
            },
            _ => None,
        };
        used.push(run_value);
        jobs.push((sc, sph_sim::names::parse_scheme(&d.scheme)?));
    }
    let runs = simulate_each(jobs)?;
    let out = log_path(a.no_log, a.out.clone(), s);
    if let Some(p) = &out {
        let refs: Vec<&RunResult> = runs.iter().collect();
        sph_sim::log::write_log_as(p, &refs, a.log_format)?;
    }
    if a.json {
        return json_out(
            o,
            &TunedRobotRuns {
                tuning: tuning.as_str(),
                inertia_factor: DEFAULT_INERTIA_FACTOR,
                in_band: rule.to_string(),
                runs: designs
                    .iter()
                    .zip(&runs)
                    .zip(&used)
                    .map(|((d, r), u)| TunedRobotRun {
                        metrics: &r.metrics,
                        free_parameter: d.free_parameter.clone(),
                        free_value: d.free_value,
                        run_value: *u,
                        command_step_rms_v: command_step_rms_v(r),
                    })
                    .collect(),
            },
        );
    }
    print_header(o, s);
    let refs: Vec<&RunResult> = runs.iter().collect();
    print_table(o, s, &refs);
    let _ = writeln!(
        o,
        "tuning {}: free parameters as `sph-sim paper --tuning {}` sets them on this scenario's model \
         (margins at J = {}·J0); in-band rule {} for every scheme (--set friction.in_band=… to change)",
        tuning.as_str(),
        tuning.as_str(),
        DEFAULT_INERTIA_FACTOR,
        rule
    );
    let _ = writeln!(
        o,
        "scheme     free parameter           run with      SSE mm  RMSE mm  Δu RMS V"
    );
    for ((d, r), u) in designs.iter().zip(&runs).zip(&used) {
        let free = match (&d.free_parameter, d.free_value) {
            (Some(p), Some(v)) => format!("{p}={v:.5}"),
            _ => "-".to_string(),
        };
        let _ = writeln!(
            o,
            "{:<10} {:<24} {:>8} {:>11.2} {:>8.2} {:>9.4}",
            d.scheme,
            free,
            u.map_or_else(|| "-".to_string(), |v| format!("{v:.5}")),
            r.metrics.sse_mm,
            r.metrics.rmse_mm,
            command_step_rms_v(r)
        );
    }
    if let Some(p) = &out {
        let _ = writeln!(o, "log: {} ({} runs)", p.display(), runs.len());
    }
    Ok(())
}
