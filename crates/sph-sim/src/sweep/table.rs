//! A sweep's result as columns: the parameters of every run, every numeric
//! metric of every scheme, and the runs that failed with their reasons.
//! Chunks of one sweep concatenate, in run order, into the whole.

use serde::{Deserialize, Serialize};
use sph_core::SchemeName;

use crate::error::{Error, Result};
use crate::metrics::Metrics;
use crate::names::Run;

/// One parameter of every run: `width` values per run (1, or 4 for the
/// per-motor quantities, wheels FL, FR, BL, BR), runs after one another.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Column {
    /// Name: the classic ones `slope_deg`, `payload_kg`, the five
    /// `*_scale` and `delay_offset_s` (each run's scenario value, drawn or
    /// not); every `vary` key under its dotted name.
    pub name: String,
    /// Values per run.
    pub width: usize,
    /// True if the sweep draws it (false: the scenario's value throughout).
    pub drawn: bool,
    /// `width × runs` values (NaN where a run's scenario was refused).
    pub values: Vec<f64>,
}

/// The numeric metrics of one scheme over the runs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SchemeColumns {
    /// The scheme (serialised as its name).
    #[serde(with = "crate::names::scheme_text")]
    pub scheme: SchemeName,
    /// The friction compensator's in-band rule it ran with (as in
    /// [`Metrics::friction`]).
    pub friction: String,
    /// One column per [`Metrics::NUMERIC`] name, one value per run (NaN
    /// where the run failed).
    pub columns: Vec<Vec<f64>>,
}

/// A run that produced no metrics, and why.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Failure {
    /// Run index (in the whole sweep).
    pub run: usize,
    /// The scheme that failed on it (serialised as its name).
    #[serde(with = "crate::names::scheme_text")]
    pub scheme: SchemeName,
    /// The reason, one line.
    pub reason: String,
}

/// The result of runs `first_run .. first_run + runs` of a sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepTable {
    /// Scenario name (the `scenario` of every run's metrics).
    pub scenario: String,
    /// Index of the first run.
    pub first_run: usize,
    /// Number of runs.
    pub runs: usize,
    /// Parameters, classic first, then the `vary` keys in order.
    pub parameters: Vec<Column>,
    /// Metrics per scheme, in the spec's order.
    pub metrics: Vec<SchemeColumns>,
    /// Failed (run, scheme) pairs, by run then scheme.
    pub failures: Vec<Failure>,
}

impl SweepTable {
    /// The column called `name`.
    pub fn parameter(&self, name: &str) -> Option<&Column> {
        self.parameters.iter().find(|c| c.name == name)
    }

    /// The metric columns of `scheme`.
    pub fn scheme(&self, scheme: SchemeName) -> Option<&SchemeColumns> {
        self.metrics.iter().find(|m| m.scheme == scheme)
    }

    /// The metric `name` (one of [`Metrics::NUMERIC`]) of `scheme`, per run.
    pub fn metric(&self, scheme: SchemeName, name: &str) -> Option<&[f64]> {
        let j = Metrics::NUMERIC.iter().position(|m| *m == name)?;
        self.scheme(scheme).map(|s| s.columns[j].as_slice())
    }

    /// The failure of (`run`, `scheme`), if it failed.
    pub fn failure(&self, run: usize, scheme: SchemeName) -> Option<&Failure> {
        self.failures
            .iter()
            .find(|f| f.run == run && f.scheme == scheme)
    }

    /// The metrics of run `run` (index in the whole sweep) under `scheme`,
    /// as [`crate::simulate`] reported them, or `None` if that run failed.
    pub fn run_metrics(&self, run: usize, scheme: SchemeName) -> Option<Metrics> {
        let k = run.checked_sub(self.first_run).filter(|k| *k < self.runs)?;
        let s = self.scheme(scheme)?;
        if self.failure(run, scheme).is_some() {
            return None;
        }
        let mut v = [0.0; Metrics::NUMERIC.len()];
        for (x, c) in v.iter_mut().zip(&s.columns) {
            *x = c[k];
        }
        Some(Metrics::from_numeric(
            Run::Scheme(scheme),
            &self.scenario,
            &s.friction,
            v,
        ))
    }

    /// Appends `next`, the chunk that follows this one, keeping run order.
    pub fn append(&mut self, next: SweepTable) -> Result<()> {
        let mismatch = |what: &str| Error::key("chunk", format!("does not fit: {what}"));
        if next.first_run != self.first_run + self.runs {
            return Err(mismatch(&format!(
                "it starts at run {}, the table ends before run {}",
                next.first_run,
                self.first_run + self.runs
            )));
        }
        let names = |t: &SweepTable| -> Vec<(String, usize)> {
            t.parameters
                .iter()
                .map(|c| (c.name.clone(), c.width))
                .collect()
        };
        let schemes =
            |t: &SweepTable| -> Vec<SchemeName> { t.metrics.iter().map(|m| m.scheme).collect() };
        if names(self) != names(&next) || schemes(self) != schemes(&next) {
            return Err(mismatch("other parameters or schemes"));
        }
        for (a, b) in self.parameters.iter_mut().zip(next.parameters) {
            a.values.extend(b.values);
        }
        for (a, b) in self.metrics.iter_mut().zip(next.metrics) {
            for (x, y) in a.columns.iter_mut().zip(b.columns) {
                x.extend(y);
            }
        }
        self.failures.extend(next.failures);
        self.runs += next.runs;
        Ok(())
    }

    /// Concatenates the chunks of one sweep (in any order) into one table.
    pub fn concat(mut chunks: Vec<SweepTable>) -> Result<SweepTable> {
        chunks.sort_by_key(|c| c.first_run);
        let mut it = chunks.into_iter();
        let mut out = it
            .next()
            .ok_or_else(|| Error::key("chunk", "no chunks to concatenate"))?;
        for c in it {
            out.append(c)?;
        }
        Ok(out)
    }
}
