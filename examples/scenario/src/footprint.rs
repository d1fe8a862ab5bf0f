//! RAM footprint of the firmware's controller, from `core::mem::size_of`
//! on the platform that runs it.
//!
//! Two figures:
//! - **object bytes**: `SpH<f32, 4, ()>` plus `Drive<f32>` as sph-core
//!   stores them: the run-time state and the `f32` coefficients (built from
//!   a coefficient record, they keep no `f64` design record).
//! - **state bytes**: what a step writes, the part that must live in RAM
//!   (the rest is constant after construction). sph-core keeps it in
//!   private fields, so it is summed here from the types of those fields.
//!   The control law (SP-H + eq. 38, [`crate::control_law_step`]) writes:
//!
//! | owner | fields | type |
//! |---|---|---|
//! | `Predictor` | delay line | `DelayLine<f32, 4>` |
//! | `Predictor` | `omega_free`, `omega_delayed`, `delta`, `last_delayed_increment` | 4 × `f32` |
//! | `Pd` | `d`, `prev`, `started` | 3 × `f32` |
//! | `HFilter` | `h` | `f32` |
//! | Smith frame (in `SpH`) | `model_error`, `signals` | `f32`, `Signals<f32>` |
//! | `FrictionCompensator` | `last_v`; `pulses`, `strain` | `f32`; 2 × `u8` |
//!
//!   The production step ([`crate::controller_step`]) adds sph-core's input
//!   stage, the whole `Tracker<f32>` (previous samples, fault status, its
//!   jump limit and the samples since the last edge).
//!
//! The C test (`crates/sph-capi/tests/c`) checks these sums from outside:
//! it counts the bytes of the opaque C state that its steps (through the
//! input stage) ever change, which must not exceed the production figure.

use core::fmt::{self, Write};
use core::mem::size_of;
use sph_core::DelayLine;
use sph_core::{Drive, Signals, Tracker};

use crate::{Controller, DELAY_LINE};

/// The state budget of the firmware check (scripts/firmware), bytes.
pub const STATE_BUDGET_BYTES: usize = 128;

/// Sizes on the running platform, bytes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Footprint {
    /// `size_of::<SpH<f32, 4, ()>>()`.
    pub controller_object: usize,
    /// `size_of::<Drive<f32>>()`.
    pub drive_object: usize,
    /// Mutable state of the control law (the table above).
    pub control_law_state: usize,
    /// Of which `Signals<f32>` (the diagnostics of the last step).
    pub signals: usize,
    /// `size_of::<Tracker<f32>>()`: the input stage the production step adds.
    pub input_stage: usize,
}

impl Footprint {
    /// Measures on this platform.
    pub fn measure() -> Self {
        let f = size_of::<f32>();
        let predictor = size_of::<DelayLine<f32, DELAY_LINE>>() + 4 * f;
        let pd = 3 * f;
        let h = f;
        let sph = f + size_of::<Signals<f32>>();
        let friction = f + 2 * size_of::<u8>();
        Footprint {
            controller_object: size_of::<Controller>(),
            drive_object: size_of::<Drive<f32>>(),
            control_law_state: predictor + pd + h + sph + friction,
            signals: size_of::<Signals<f32>>(),
            input_stage: size_of::<Tracker<f32>>(),
        }
    }

    /// `# <label> ...` lines (platform-specific, not compared).
    pub fn write<W: Write>(&self, w: &mut W, label: &str) -> fmt::Result {
        writeln!(
            w,
            "# {label} size_of SpH<f32,{DELAY_LINE},()>: {} B, Drive<f32>: {} B, object total: {} B",
            self.controller_object,
            self.drive_object,
            self.controller_object + self.drive_object
        )?;
        writeln!(
            w,
            "# {label} state_bytes control_law: {} (signals {} B of it; budget {STATE_BUDGET_BYTES})",
            self.control_law_state, self.signals
        )?;
        writeln!(
            w,
            "# {label} state_bytes production: {} (control law + Tracker<f32> {} B)",
            self.control_law_state + self.input_stage,
            self.input_stage
        )
    }
}
