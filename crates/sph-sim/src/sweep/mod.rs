//! Monte Carlo sweeps, one engine for the CLI and the Python bindings:
//! [`SweepSpec`] says what is drawn (slope, payload, motor spread, delay
//! spread, any numeric scenario key; uniform or Latin hypercube), every
//! draw a function of (seed, run index) alone ([`crate::random`]); [`SweepSpec::run_chunk`]
//! runs any contiguous chunk of runs on the threads of this process; the
//! [`SweepTable`]s of a sweep's chunks concatenate in run order into the
//! same table, bit for bit, however the runs were split.
//!
//! ```
//! use sph_sim::sweep::{Range, SweepSpec, Vary};
//! use sph_sim::Scenario;
//! let s = Scenario::paper()
//!     .with_assignments(&["trajectory.distance_m = 0.05", "trajectory.hold_s = 0.2"])
//!     .unwrap();
//! let mut spec = SweepSpec::new(s, 4);
//! spec.seed = 1;
//! spec.vary.push(Vary { key: "terrain.slope_deg".into(), range: Range::new(0.0, 10.0) });
//! let whole = spec.run(2, None).unwrap();
//! let halves = vec![spec.run_chunk(2, 2, 1, None).unwrap(), spec.run_chunk(0, 2, 1, None).unwrap()];
//! assert_eq!(sph_sim::sweep::SweepTable::concat(halves).unwrap(), whole);
//! assert!(whole.failures.is_empty());
//! ```
//!
//! | file | idea |
//! |---|---|
//! | `stream` | counter-based random numbers and keyed permutations |
//! | `spec` | what is drawn, its checks, one run's draw |
//! | `runner` | the runs of a chunk on threads |
//! | `table` | the columnar result; chunks concatenated |
//! | `summary` | per scheme: share of runs with the true error within a band, median and p95, worst run |
//! | `grid` | one key over a list of values |

mod grid;
mod runner;
mod spec;
mod summary;
mod table;

pub use grid::grid;
pub use runner::{available_threads, parallel_map};
pub(crate) use spec::SCALE_KEYS;
pub use spec::{Range, Sampling, SweepSpec, Vary};
pub use summary::{quantile, SchemeSummary};
pub use table::{Column, Failure, SchemeColumns, SweepTable};
