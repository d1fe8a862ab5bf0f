//! # sph-py
//!
//! Python bindings of **sph** (module `sph._sph`, re-exported by the `sph`
//! package). Thin glue only: every physical or control computation is done by
//! `sph-core` (and, once bound, `sph-sim`); this crate converts arguments,
//! maps errors to Python exceptions and moves sample loops out of Python.
//!
//! **Units and frame.** Angles are motor-shaft radians (Table 1's frame;
//! travel `x = R·θ/n`), voltages are volts at the servo-amplifier input,
//! times are seconds. Python argument names carry their unit where the
//! contract allows (`delay_s`, `reference_rad`, ...).
//!
//! **Errors.** Every refused parameter raises `sph.ParameterError`, a
//! `ValueError` naming the parameter; a wrong type raises `TypeError`. No
//! input reaches a Rust panic.
#![deny(missing_docs)]

mod controllers;
mod discrete;
mod error;
mod friction;
mod identify;
mod json;
mod linear;
mod plant;
mod realise;
mod sim;
mod tuning;
mod util;

use pyo3::prelude::*;

pub use controllers::{Controller, DsmcIs, Sp, SpF, SpH, SpImpact, SpPid, CAPACITY};
pub use discrete::DiscreteModel;
pub use error::ParameterError;
pub use friction::FrictionCompensator;
pub use plant::{MotorPhysics, Plant};
pub use sim::Scenario;

/// Registers every class and function of `sph._sph` in `m`.
#[pymodule]
#[pyo3(name = "_sph")]
pub fn sph_module(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("ParameterError", py.get_type::<ParameterError>())?;
    m.add("DELAY_CAPACITY", CAPACITY)?;
    m.add_class::<Plant>()?;
    m.add_class::<MotorPhysics>()?;
    m.add_class::<FrictionCompensator>()?;
    m.add_class::<DiscreteModel>()?;
    m.add_class::<Controller>()?;
    m.add_class::<Sp>()?;
    m.add_class::<SpH>()?;
    m.add_class::<SpPid>()?;
    m.add_class::<SpF>()?;
    m.add_class::<SpImpact>()?;
    m.add_class::<DsmcIs>()?;
    m.add_class::<Scenario>()?;
    m.add_function(wrap_pyfunction!(discrete::discretise, m)?)?;
    m.add_function(wrap_pyfunction!(discrete::h_coefficients, m)?)?;
    m.add_function(wrap_pyfunction!(tuning::pd_from_poles, m)?)?;
    m.add_function(wrap_pyfunction!(tuning::h_gain, m)?)?;
    m.add_function(wrap_pyfunction!(tuning::disturbance_scale, m)?)?;
    m.add_function(wrap_pyfunction!(tuning::pid_pole_placement, m)?)?;
    m.add_function(wrap_pyfunction!(sim::run::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(sim::log::read_log, m)?)?;
    m.add_function(wrap_pyfunction!(identify::identify, m)?)?;
    m.add_class::<sim::PySweepSpec>()?;
    m.add_function(wrap_pyfunction!(sim::sweep::sweep_spec, m)?)?;
    m.add_function(wrap_pyfunction!(sim::envelope::envelope_in_band, m)?)?;
    m.add_function(wrap_pyfunction!(sim::envelope::envelope_draws, m)?)?;
    m.add_function(wrap_pyfunction!(sim::envelope::envelope_spec, m)?)?;
    m.add_function(wrap_pyfunction!(linear::simulate_linear, m)?)?;
    m.add_function(wrap_pyfunction!(linear::phi, m)?)?;
    m.add_function(wrap_pyfunction!(linear::delta, m)?)?;
    m.add_function(wrap_pyfunction!(linear::inertia_mismatch, m)?)?;
    m.add_function(wrap_pyfunction!(linear::tuned_designs, m)?)?;
    m.add_function(wrap_pyfunction!(linear::margin, m)?)?;
    m.add_function(wrap_pyfunction!(linear::sampled_stability, m)?)?;
    Ok(())
}
