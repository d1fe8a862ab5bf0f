//! sph-design's identification of the simulator's logged runs: the work is
//! [`sph_design::tune`]'s; this module only reads the log. (The export
//! design a scenario configures is [`crate::Scenario::export_design`].)

use sph_design::tune::{identify_motors, Identified, MotorRecord, NamedIdentification, TuneError};

use crate::error::{Error, Result};
use crate::log::{Log, LoggedRun};
use crate::names::{Run, WHEEL_NAMES};
use crate::series::Series;

impl From<TuneError> for Error {
    fn from(e: TuneError) -> Self {
        match e {
            TuneError::Identify { motor, reason } => Error::Identify { motor, reason },
            TuneError::Core { context, source } => Error::core(context, source),
        }
    }
}

/// Identifies the four motors of `series` (applied voltage and measured
/// angle), encoder pulse `pulse_rad`, one thread per motor. An error names
/// the (first failing) motor.
pub fn identify_series(series: &Series, pulse_rad: f64) -> Result<Vec<NamedIdentification>> {
    series.check()?;
    let records: Vec<MotorRecord<'_>> = WHEEL_NAMES
        .iter()
        .zip(&series.motors)
        .map(|(name, m)| MotorRecord {
            motor: name,
            voltage_v: &m.applied_v,
            angle_rad: &m.measured_rad,
        })
        .collect();
    Ok(identify_motors(&series.time_s, &records, pulse_rad)?)
}

/// Identifies every motor of one logged run (its pulse from the stored
/// scenario's `motor.counts_per_turn`).
pub fn identify_run(run: &LoggedRun) -> Result<Identified> {
    let pulse_rad = run.scenario.encoder()?.rad_per_count();
    let motors = identify_series(&run.series()?, pulse_rad)?;
    Ok(Identified::new(run.scheme.to_string(), pulse_rad, motors))
}

/// Identifies the run `scheme` of `log` (default: its only run; with
/// several runs, the `open-loop` one if any, else a name is required).
pub fn identify_log(log: &Log, scheme: Option<&str>) -> Result<Identified> {
    let names: Vec<&str> = log.runs.iter().map(|r| r.scheme.as_str()).collect();
    let fail = |reason: String| Error::Identify {
        motor: "log".to_string(),
        reason,
    };
    let run = match scheme {
        Some(s) => s.parse().ok().and_then(|r| log.run(r)).ok_or_else(|| {
            fail(format!(
                "no run `{s}` in the log (runs: {})",
                names.join(", ")
            ))
        })?,
        None => match log.runs.as_slice() {
            [] => return Err(fail("the log holds no run".to_string())),
            [only] => only,
            _ => log.run(Run::OpenLoop).ok_or_else(|| {
                fail(format!(
                    "the log holds several runs ({}): choose one with --run",
                    names.join(", ")
                ))
            })?,
        },
    };
    identify_run(run)
}
