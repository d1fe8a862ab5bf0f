//! sph-design's inputs from the simulator's scenarios and logs: the export
//! design a scenario configures, and the identification of a logged run.
//! The work is sph-design's ([`sph_design::export`], [`sph_design::tune`]);
//! this module only reads the scenario and the log.

use sph_design::export::ExportDesign;
use sph_design::tune::{identify_motors, Identified, MotorRecord, NamedIdentification, TuneError};

use crate::error::{Error, Result};
use crate::log::{Log, LoggedRun};
use crate::names::{Run, WHEEL_NAMES};
use crate::series::Series;
use crate::Scenario;

impl From<TuneError> for Error {
    fn from(e: TuneError) -> Self {
        match e {
            TuneError::Identify { motor, reason } => Error::Identify { motor, reason },
            TuneError::Core { context, source } => Error::core(context, source),
        }
    }
}

/// SP-H as scenario `s` configures it and its drive (friction compensator
/// and saturation, as for `sp-h`), with the scenario's encoder. With
/// `friction.in_band = "auto"` the record gets SP-H's rule,
/// `hold-load-pulse`, as the simulator runs it (sph-core's
/// `InBand::default()`, the C API's presets): set the rule to export
/// another.
pub fn export_design(s: &Scenario) -> Result<ExportDesign> {
    let drive = s.motor_drive(sph_core::SchemeName::SpH)?;
    Ok(ExportDesign {
        smith: s.smith_config()?,
        friction: drive.friction().map(|f| f.params()),
        drive_limit_v: drive.saturation().limit_v(),
        rad_per_count: s.encoder()?.rad_per_count(),
    })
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
