//! The robot simulator of `sph-sim`, one module per idea, glue only (no
//! draws, runner or criterion here):
//!
//! | module | idea |
//! |---|---|
//! | `scenario` | `sph.Scenario`: built-in, TOML or dict sources, overrides |
//! | `run` | `sph.simulate`: one run, with the GIL released, as a dict |
//! | `log` | `sph.read_log`: an MCAP log as dicts of arrays |
//! | `sweep` | `sph.SweepSpec`, `sph.sweep_spec`: Monte Carlo draws and chunks |
//! | `table` | a sweep chunk's columns as numpy arrays |
//! | `envelope` | the operating envelope's draws, one-sweep spec and criterion |

pub(crate) mod envelope;
pub(crate) mod log;
pub(crate) mod run;
pub(crate) mod scenario;
pub(crate) mod sweep;
pub(crate) mod table;

pub use scenario::Scenario;
pub use sweep::PySweepSpec;
