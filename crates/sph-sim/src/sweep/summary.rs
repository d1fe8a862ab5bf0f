//! A sweep in a few numbers per scheme: how many runs end with a true
//! error within a band (the CLI: 2 pulses), the median and 95th percentile of SSE and RMSE, and the
//! worst run.

use serde::{Deserialize, Serialize};
use sph_core::SchemeName;

use super::table::SweepTable;

/// The summary of one scheme over a sweep's runs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SchemeSummary {
    /// The scheme (serialised as its name).
    #[serde(with = "crate::names::scheme_text")]
    pub scheme: SchemeName,
    /// Runs.
    pub runs: usize,
    /// Runs that failed (no metrics).
    pub failed: usize,
    /// Runs whose true final error `sse_mm` is within `band_mm` (the CLI:
    /// 2 pulses of travel); JSON key `in_band`.
    #[serde(rename = "in_band")]
    pub sse_within_band: usize,
    /// `sse_within_band / runs` (a failed run is not within; NaN without
    /// runs); JSON key `in_band_fraction`.
    #[serde(rename = "in_band_fraction")]
    pub sse_within_band_fraction: f64,
    /// Median SSE over the runs that did not fail, mm (NaN if none).
    pub sse_median_mm: f64,
    /// 95th percentile of SSE, mm.
    pub sse_p95_mm: f64,
    /// Median RMSE, mm.
    pub rmse_median_mm: f64,
    /// 95th percentile of RMSE, mm.
    pub rmse_p95_mm: f64,
    /// The run with the largest SSE (index in the whole sweep).
    pub worst_run: Option<usize>,
    /// Its SSE, mm.
    pub worst_sse_mm: f64,
}

/// The `q`-quantile (`0 <= q <= 1`) of ascending `sorted` values, linearly
/// interpolated between the closest ranks (numpy's default); NaN if empty.
pub fn quantile(sorted: &[f64], q: f64) -> f64 {
    match sorted.len() {
        0 => f64::NAN,
        n => {
            let x = q.clamp(0.0, 1.0) * (n - 1) as f64;
            let (i, f) = (x.floor() as usize, x - x.floor());
            let hi = sorted[(i + 1).min(n - 1)];
            sorted[i] + f * (hi - sorted[i])
        }
    }
}

impl SweepTable {
    /// Per scheme: runs, failures, runs ending with `sse_mm <= band_mm`,
    /// median and 95th percentile of SSE and RMSE, the worst run by SSE.
    pub fn summary(&self, band_mm: f64) -> Vec<SchemeSummary> {
        self.metrics
            .iter()
            .map(|m| {
                let sse = self.metric(m.scheme, "sse_mm").unwrap_or_default();
                let rmse = self.metric(m.scheme, "rmse_mm").unwrap_or_default();
                let ok = |v: &[f64]| {
                    let mut x: Vec<f64> = v.iter().copied().filter(|x| !x.is_nan()).collect();
                    x.sort_by(f64::total_cmp);
                    x
                };
                let (s, r) = (ok(sse), ok(rmse));
                let worst = sse
                    .iter()
                    .enumerate()
                    .filter(|(_, x)| !x.is_nan())
                    .max_by(|a, b| a.1.total_cmp(b.1));
                let within = sse.iter().filter(|x| **x <= band_mm).count();
                SchemeSummary {
                    scheme: m.scheme,
                    runs: self.runs,
                    failed: self
                        .failures
                        .iter()
                        .filter(|f| f.scheme == m.scheme)
                        .count(),
                    sse_within_band: within,
                    sse_within_band_fraction: within as f64 / self.runs as f64,
                    sse_median_mm: quantile(&s, 0.5),
                    sse_p95_mm: quantile(&s, 0.95),
                    rmse_median_mm: quantile(&r, 0.5),
                    rmse_p95_mm: quantile(&r, 0.95),
                    worst_run: worst.map(|(k, _)| self.first_run + k),
                    worst_sse_mm: worst.map_or(f64::NAN, |(_, x)| *x),
                }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_interpolate_like_numpy() {
        // numpy.quantile([1, 2, 3, 4], [0.5, 0.95]) = [2.5, 3.85]
        let v = [1.0, 2.0, 3.0, 4.0];
        assert_eq!(quantile(&v, 0.5), 2.5);
        assert!((quantile(&v, 0.95) - 3.85).abs() < 1e-12);
        assert_eq!(quantile(&v, 0.0), 1.0);
        assert_eq!(quantile(&v, 1.0), 4.0);
        assert_eq!(quantile(&[7.0], 0.95), 7.0);
        assert!(quantile(&[], 0.5).is_nan());
    }
}
