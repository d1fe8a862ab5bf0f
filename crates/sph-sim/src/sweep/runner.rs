//! Running a sweep: the runs of a chunk spread over threads (each thread
//! takes the next run index; results are placed by index, so neither the
//! thread count nor the order of completion changes anything), each run's
//! outcome recorded — metrics, or the reason it failed.

use std::sync::atomic::{AtomicUsize, Ordering};

use super::spec::{Prepared, SweepSpec, SCALE_KEYS};
use super::table::{Column, Failure, SchemeColumns, SweepTable};
use crate::error::{Error, Result};
use crate::metrics::{friction_rule, Metrics};
use crate::names::Run;
use crate::sim::simulate_metrics;

/// Every core of this machine (1 if unknown).
pub fn available_threads() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// `f(0), …, f(count − 1)` on up to `threads` threads, in index order;
/// `progress` is called once after each item with the number done so far.
pub fn parallel_map<R, F>(
    count: usize,
    threads: usize,
    progress: Option<&(dyn Fn(usize) + Sync)>,
    f: F,
) -> Vec<R>
where
    R: Send,
    F: Fn(usize) -> R + Sync,
{
    let threads = threads.clamp(1, count.max(1));
    let next = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    let work = || {
        let mut out = Vec::new();
        loop {
            let i = next.fetch_add(1, Ordering::Relaxed);
            if i >= count {
                break;
            }
            out.push((i, f(i)));
            let d = done.fetch_add(1, Ordering::Relaxed) + 1;
            if let Some(p) = progress {
                p(d);
            }
        }
        out
    };
    let mut all: Vec<(usize, R)> = if threads == 1 {
        work()
    } else {
        std::thread::scope(|sc| {
            let handles: Vec<_> = (0..threads).map(|_| sc.spawn(work)).collect();
            handles
                .into_iter()
                .flat_map(|h| match h.join() {
                    Ok(v) => v,
                    Err(panic) => std::panic::resume_unwind(panic),
                })
                .collect()
        })
    };
    all.sort_unstable_by_key(|(i, _)| *i);
    all.into_iter().map(|(_, r)| r).collect()
}

/// What one run gave: the classic parameters (NaN if its scenario was
/// refused), the drawn values, and per scheme the metrics or the reason.
struct Outcome {
    classic: Option<[f64; 26]>,
    values: Vec<f64>,
    schemes: Vec<std::result::Result<[f64; Metrics::NUMERIC.len()], String>>,
}

impl SweepSpec {
    /// Runs `first .. first + count` of this sweep on `threads` threads
    /// (validating the spec first; a refused spec runs nothing). A run whose
    /// scenario is refused, or a scheme that fails on a run, is recorded in
    /// [`SweepTable::failures`] with its reason and NaN metrics.
    /// `progress(done)` is called after each run.
    pub fn run_chunk(
        &self,
        first: usize,
        count: usize,
        threads: usize,
        progress: Option<&(dyn Fn(usize) + Sync)>,
    ) -> Result<SweepTable> {
        let p = self.prepare()?;
        let end = first.checked_add(count).filter(|e| *e <= self.runs);
        if end.is_none() {
            return Err(Error::key(
                "chunk",
                format!(
                    "runs {first}..{} outside the sweep's 0..{}",
                    first.saturating_add(count),
                    self.runs
                ),
            ));
        }
        let outcomes = parallel_map(count, threads, progress, |k| self.run_one(&p, first + k));
        Ok(self.assemble(&p, first, outcomes))
    }

    /// Runs the whole sweep (see [`run_chunk`](Self::run_chunk)).
    pub fn run(
        &self,
        threads: usize,
        progress: Option<&(dyn Fn(usize) + Sync)>,
    ) -> Result<SweepTable> {
        self.run_chunk(0, self.runs, threads, progress)
    }

    fn run_one(&self, p: &Prepared<'_>, run: usize) -> Outcome {
        let d = p.draw(run);
        match d.scenario {
            Ok(s) => {
                let mut classic = [0.0; 26];
                classic[0] = s.terrain.slope_deg;
                classic[1] = s.robot.payload_kg;
                let sp = &s.spread;
                let arrays = [
                    &sp.torque_constant_scale,
                    &sp.rotor_inertia_scale,
                    &sp.viscous_scale,
                    &sp.stiction_scale,
                    &sp.coulomb_scale,
                    &sp.delay_offset_s,
                ];
                for (f, a) in arrays.iter().enumerate() {
                    classic[2 + 4 * f..6 + 4 * f].copy_from_slice(&a[..]);
                }
                let schemes = self
                    .schemes
                    .iter()
                    .map(|name| {
                        simulate_metrics(&s, Some(*name), crate::pil::ControllerKind::Host)
                            .map(|m| m.numeric())
                            .map_err(|e| e.to_string())
                    })
                    .collect();
                Outcome {
                    classic: Some(classic),
                    values: d.values,
                    schemes,
                }
            }
            Err(e) => {
                let reason = format!("scenario refused: {e}");
                Outcome {
                    classic: None,
                    values: d.values,
                    schemes: self.schemes.iter().map(|_| Err(reason.clone())).collect(),
                }
            }
        }
    }

    fn assemble(&self, p: &Prepared<'_>, first: usize, outcomes: Vec<Outcome>) -> SweepTable {
        let n = outcomes.len();
        let mut parameters = Vec::new();
        let classic = |name: &str, width: usize, at: usize, drawn: bool| {
            let mut values = Vec::with_capacity(width * n);
            for o in &outcomes {
                match &o.classic {
                    Some(c) => values.extend_from_slice(&c[at..at + width]),
                    None => values.extend(std::iter::repeat_n(f64::NAN, width)),
                }
            }
            Column {
                name: name.to_string(),
                width,
                drawn,
                values,
            }
        };
        parameters.push(classic("slope_deg", 1, 0, self.slope_deg.is_some()));
        parameters.push(classic("payload_kg", 1, 1, self.payload_kg.is_some()));
        for (f, name) in SCALE_KEYS.iter().enumerate() {
            parameters.push(classic(name, 4, 2 + 4 * f, self.motor_spread > 0.0));
        }
        parameters.push(classic("delay_offset_s", 4, 22, self.delay_spread_s > 0.0));
        for (j, (k, _, _)) in p.keys.iter().enumerate() {
            parameters.push(Column {
                name: k.key().to_string(),
                width: 1,
                drawn: true,
                values: outcomes.iter().map(|o| o.values[j]).collect(),
            });
        }
        let mut failures = Vec::new();
        let metrics = self
            .schemes
            .iter()
            .enumerate()
            .map(|(j, name)| {
                let mut columns = vec![Vec::with_capacity(n); Metrics::NUMERIC.len()];
                for (k, o) in outcomes.iter().enumerate() {
                    match &o.schemes[j] {
                        Ok(v) => {
                            for (c, x) in columns.iter_mut().zip(v) {
                                c.push(*x);
                            }
                        }
                        Err(reason) => {
                            for c in columns.iter_mut() {
                                c.push(f64::NAN);
                            }
                            failures.push(Failure {
                                run: first + k,
                                scheme: *name,
                                reason: reason.clone(),
                            });
                        }
                    }
                }
                SchemeColumns {
                    scheme: *name,
                    friction: friction_rule(&self.scenario, Run::Scheme(*name)).to_string(),
                    columns,
                }
            })
            .collect();
        failures.sort_by_key(|f| f.run);
        SweepTable {
            scenario: self.scenario.name.clone(),
            first_run: first,
            runs: n,
            parameters,
            metrics,
            failures,
        }
    }
}
