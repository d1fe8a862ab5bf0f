//! What a finished run holds.

use crate::metrics::Metrics;
use crate::scenario::Scenario;
use crate::series::Series;

/// A finished run: the scenario exactly as run (its `controller.scheme`
/// set to the scheme used), its metrics and its time series.
#[derive(Debug, Clone, PartialEq)]
pub struct RunResult {
    /// The scenario as run; running it again gives the same result.
    pub scenario: Scenario,
    /// Metrics.
    pub metrics: Metrics,
    /// Time series.
    pub series: Series,
    /// Stick/slip events the plant went through.
    pub stick_slip_events: u64,
    /// Encoder edges the decoder lost (`faults.encoder_drop_rate`), per
    /// wheel (FL, FR, BL, BR).
    pub encoder_edges_lost: [u64; 4],
    /// Encoder edges the decoder counted twice (`faults.encoder_extra_rate`),
    /// per wheel.
    pub encoder_edges_added: [u64; 4],
    /// Friction-mode resolutions that found no self-consistent assignment
    /// (the least inconsistent was used); 0 in every scenario tried.
    pub mode_fallbacks: u64,
}
