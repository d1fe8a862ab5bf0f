//! The linear figures' curves (Fig. 5/6) as MCAP: topic `/<scheme>/linear`
//! (`sph.LinearSample`, one message per controller sample) and one metadata
//! record `sph-sim.linear.<scheme>` per run holding its metrics (JSON).

use std::collections::BTreeMap;
use std::path::Path;

use super::mcap_file::write_atomically;
use super::schemas::LINEAR_SAMPLE_SCHEMA;
use crate::error::Result;
use sph_design::linear::LinearRun;

/// `sph.LinearSample`.
#[derive(serde::Serialize)]
struct LinearSample {
    t_s: f64,
    reference_rad: f64,
    output_rad: f64,
    error_rad: f64,
    command_v: f64,
    disturbance_v: f64,
    disturbance_estimate_v: f64,
}

/// Writes the curves of `runs` as MCAP at `path`, atomically (temporary
/// name, then rename), through the same writer as the robot logs.
pub fn write_linear_log(path: &Path, runs: &[LinearRun]) -> Result<()> {
    write_atomically(path, |f| {
        let schema = f.schema("sph.LinearSample", LINEAR_SAMPLE_SCHEMA.as_bytes())?;
        for run in runs {
            let m = &run.metrics;
            let ch = f.channel(schema, &format!("/{}/linear", m.scheme))?;
            for k in 0..run.t_s.len() {
                let msg = LinearSample {
                    t_s: run.t_s[k],
                    reference_rad: run.reference_rad[k],
                    output_rad: run.output_rad[k],
                    error_rad: run.reference_rad[k] - run.output_rad[k],
                    command_v: run.command_v[k],
                    disturbance_v: run.disturbance_v[k],
                    disturbance_estimate_v: run.disturbance_estimate_v[k],
                };
                f.json(ch, k as u32, run.t_s[k], &msg)?;
            }
            let mut meta = BTreeMap::new();
            meta.insert("metrics".to_string(), f.to_json(m)?);
            f.metadata(&format!("sph-sim.linear.{}", m.scheme), meta)?;
        }
        Ok(())
    })
}
