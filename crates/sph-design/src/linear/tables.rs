//! The Fig. 5/6 tables: every scheme of the paper's comparison under one
//! configuration.

use serde::{Deserialize, Serialize};
use sph_core::Result;

use super::closed_loop::{simulate_linear, LinearConfig, LinearMetrics, LinearRun};

/// A table of runs, serialised as `{"runs": [...]}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LinearTable {
    /// One row per scheme.
    pub runs: Vec<LinearMetrics>,
}

/// The six schemes of the paper's comparison, in table order.
pub const PAPER_SCHEMES: [&str; 6] = ["sp", "sp-h", "sp-pid", "sp-impact", "sp-f", "dsmc-is"];

/// Every run of `names` under `cfg`, with curves.
pub fn runs(cfg: &LinearConfig, names: &[&str]) -> Result<Vec<LinearRun>> {
    names.iter().map(|n| simulate_linear(n, cfg)).collect()
}

/// The metrics table of `names` under `cfg`.
pub fn table(cfg: &LinearConfig, names: &[&str]) -> Result<LinearTable> {
    Ok(LinearTable {
        runs: runs(cfg, names)?.into_iter().map(|r| r.metrics).collect(),
    })
}

/// The Fig. 5 table (step disturbance), all six schemes.
pub fn fig5() -> Result<LinearTable> {
    table(&LinearConfig::fig5(), &PAPER_SCHEMES)
}

/// The Fig. 6 table (ramp disturbance), all six schemes.
pub fn fig6() -> Result<LinearTable> {
    table(&LinearConfig::fig6(), &PAPER_SCHEMES)
}

/// The Fig. 5 runs with their curves.
pub fn fig5_runs() -> Result<Vec<LinearRun>> {
    runs(&LinearConfig::fig5(), &PAPER_SCHEMES)
}

/// The Fig. 6 runs with their curves.
pub fn fig6_runs() -> Result<Vec<LinearRun>> {
    runs(&LinearConfig::fig6(), &PAPER_SCHEMES)
}
