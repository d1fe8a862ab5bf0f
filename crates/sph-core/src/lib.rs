//! # sph-core
//!
//! The `no_std`, heap-free control core of **sph**: the modified Smith
//! predictor **SP-H** of Mehallel, Mérida-Calvo, Rivas-Perez and Feliu-Batlle
//! (*Actuators* 2024, 13, 46) for DC-motor actuators modelled as
//! integrating-plus-time-delay plants `A/(s(s+B))·e^(−Ls)`, with the schemes
//! it is compared against, friction compensation, saturation, encoders and
//! tuning rules.
//!
//! **Units and frame.** Angles are motor-shaft radians (the frame of the
//! paper's Table 1), voltages are volts at the servo-amplifier input, time
//! in seconds (docs/frames-and-units.md). Names carry their unit (`_rad`,
//! `_v`, `_s`).
//!
//! **Layout.** Every item is exported here, at the crate root; the modules
//! are private, one idea each, grouped in folders:
//!
//! | module | idea |
//! |---|---|
//! | `schemes/` | the control schemes |
//! | `schemes/scheme.rs`, `schemes/scheme_name.rs` | the [`Scheme`] trait (step API, fault guard); [`SchemeName`], the schemes' names |
//! | `schemes/sph.rs` | [`SpH`]: the SP-H step, top to bottom |
//! | `schemes/sp.rs`, `sp_pid.rs`, `sp_impact.rs`, `sp_f.rs`, `dsmc_is.rs` | the other schemes' laws: [`Sp`], [`SpPid`], [`SpImpact`], [`SpF`], [`DsmcIs`] |
//! | `schemes/smith_frame.rs` | the Smith frame they share: predictor, model error, input stage, limit, signals ([`FrameCoeffs`]) |
//! | `schemes/predictor.rs` | [`Predictor`]: the two models in bounded form |
//! | `schemes/any.rs` | [`AnyScheme`]: a scheme chosen by name |
//! | `filters/` | discrete-time blocks |
//! | `filters/zoh.rs`, `filters/delay.rs` | exact ZOH discretisation with fractional delay; the delay line |
//! | `filters/compensator.rs`, `filters/controller.rs` | H(z), C(z) |
//! | `filters/iir.rs`, `filters/biquad.rs` | the fixed-order filters of the comparison schemes |
//! | `actuation/` | command to motor voltage |
//! | `actuation/actuator.rs` | [`Actuator`], [`ActuatorInput`], [`Actuation`] |
//! | `actuation/friction.rs`, `actuation/friction_design.rs` | eq. 38: [`FrictionCompensator`], [`FrictionParams`], [`InBand`], [`KickModelInput`]; its design rules |
//! | `actuation/saturation.rs`, `actuation/drive.rs` | [`Saturation`]; [`Drive`] (compensator + saturation) |
//! | `sensing/` | measurement to control sample |
//! | `sensing/input.rs` | the input stage: [`Tracker`], [`Sample`], [`FaultKind`], [`FaultStatus`] |
//! | `sensing/encoder.rs` | [`Encoder`], [`CountTracker`] |
//! | `motion/` | trajectories ([`Trapezoid`], [`BodyMove`]) and Mecanum kinematics ([`Mecanum`]) |
//! | `config.rs`, `tuning.rs` | [`SmithConfig`]; eq. 28 and 36 |
//! | `plant.rs` | physics (eq. 7–9): [`Plant`], [`MotorPhysics`] |
//! | `signals.rs` | [`Signals`] and [`SignalName`] |
//! | `registry.rs` | [`registry!`], the one macro behind every name set of sph-core and its host crates (`as_str`, `FromStr`, `ALL`) |
//! | `real.rs`, `error.rs` | the scalar trait, the error type |
//! | `const_build.rs` | compile-time construction from `const` records ([`const_unwrap!`]) |
//!
//! ```
//! use sph_core::{Scheme, SmithConfig, SpH};
//! // The paper's plant, exact 53.9 ms delay, Ts = 25 ms; delay line of 4 samples.
//! let mut ctl = SpH::<f32, 4>::new(&SmithConfig::paper_exact()).unwrap();
//! let volts = ctl.step(1.0, 0.0);
//! assert!(volts > 0.0);
//! ```
//!
//! ## On the target: the exported record
//!
//! Design on the host, run `f32` on the target. `sph-sim export
//! MOTOR.toml --rust` writes the design as `const` coefficient records
//! ([`SpHCoeffs`], [`DriveCoeffs`]) with the delay line they need, the
//! sample period, `RAD_PER_COUNT` and two builders; the target builds its
//! controller from them with `f32` multiplies and compares only (no `f64`,
//! no division, no libm: `scripts/firmware` scans the image). The builder
//! `controller_sph::<N>()` fails the *build* when `N` is below the record's
//! `CONTROLLER_DELAY_SAMPLES`; [`SpH::from_coeffs`] checks the same at run
//! time and says the samples needed and held ([`Capacity`]). For a
//! `static` or `const` controller, [`SpH::from_coeffs_const`] and
//! [`Drive::from_coeffs_const`] run the same checks as `const fn`s and
//! [`const_unwrap!`] evaluates them when the firmware is compiled (the
//! record's `controller_sph_const::<N>()`, `controller_drive_const()`): a
//! bad record fails the build, no `Option`, no run-time panic.
//!
//! ```
//! // What `sph-sim export examples/template/motor.toml --rust` wrote:
//! // A = 500 rad/(V·s²), B = 8 1/s, L = 0.12 s (5 samples of 25 ms), ±12 V,
//! // a 1,024-count encoder.
//! include!(concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/template/src/controller_coeffs.rs"));
//! use sph_core::Scheme;
//! fn main() -> sph_core::Result<()> {
//!     let mut ctl = controller_sph::<8>()?;   // SpH<f32, 8, ()>
//!     let mut drive = controller_drive()?;    // Drive<f32>: eq. 38 + ±12 V
//!     // Every 25 ms: reference in counts (whole + fraction), the encoder count.
//!     let volts = ctl
//!         .step_counts(2048, 0.5, 0, CONTROLLER_RAD_PER_COUNT, &mut drive)
//!         .applied_v;
//!     assert!(volts > 0.0 && volts <= 12.0);
//!     // The same controller, built when this program was compiled.
//!     const CTL: sph_core::SpH<f32, 8, ()> = controller_sph_const::<8>();
//!     let mut c = CTL;
//!     let mut d = controller_drive_const();
//!     let again = c.step_counts(2048, 0.5, 0, CONTROLLER_RAD_PER_COUNT, &mut d);
//!     assert_eq!(again.applied_v.to_bits(), volts.to_bits());
//!     # let _ = (CONTROLLER_TS_S, CONTROLLER_DELAY_SAMPLES);
//!     Ok(())
//! }
//! ```
//!
//! ## In an interrupt, `Send` and `Sync`
//!
//! A controller is a plain `Copy` value with no interior mutability, no
//! allocation and no global state: every scheme, drive and tracker is
//! `Send` and `Sync` when its number type is (`f32`, `f64`; checked by
//! `tests/embedded.rs`), so it can be moved into an interrupt handler or an
//! RTIC task's local resource, or shared behind a
//! `critical_section::Mutex<RefCell<_>>`. A step runs a bounded number of
//! instructions (its only loops run over the fixed-length delay line; no
//! division; docs/firmware.md counts them) and never allocates, blocks or
//! panics, so calling it from the timer interrupt of the control period is
//! the intended use. One controller belongs to one
//! context: step it from one interrupt (or task) only, and read its
//! [`Signals`] there or after copying them out. Construction from a record
//! ([`SpH::from_coeffs`]) is cheap and may run in `init`; the `f64` design
//! ([`SpH::new`]) is host work (soft-float on an M4F).
//!
//! ## Counting encoder pulses
//!
//! The count-based step ([`Scheme::step_counts`]) takes the encoder's
//! position as an `i64` count. [`CountTracker`] is the one count extender:
//! it turns a wrapping 16- or 32-bit hardware counter into that `i64`
//! (exact over any distance while the counter moves less than half its
//! range per read). sph-hal's `QuadratureCount` is its form for sph-hal's
//! motor channel: the same arithmetic ([`wrap_diff_u16`], [`wrap_diff_u32`];
//! sph-hal's tests check the counts agree) plus the counter's read and the
//! direction. Use `QuadratureCount` with sph-hal's channel and
//! [`CountTracker`] everywhere else.
//!
//! ## Features and MSRV
//!
//! | feature | default | what |
//! |---|---|---|
//! | `defmt` | off | `defmt::Format` for the public types (records, configurations, errors, signals, names) |
//!
//! No feature is needed on a target: the crate is `no_std` and allocation
//! free as it stands. The minimum supported Rust is 1.85 (the workspace's
//! `rust-version`); the exported records' build-time capacity check uses
//! inline `const` blocks (1.79).
#![no_std]
#![forbid(unsafe_code)]
#![deny(missing_docs)]

mod registry;

mod actuation;
mod config;
mod const_build;
mod error;
mod filters;
mod motion;
mod plant;
mod real;
mod schemes;
mod sensing;
mod signals;
mod tuning;

pub use actuation::actuator::{Actuation, Actuator, ActuatorInput, Held};
pub use actuation::drive::{Drive, DriveCoeffs};
pub use actuation::friction::{
    rest_samples_for, FrictionCoeffs, FrictionCompensator, FrictionParams, InBand, KickModelInput,
    PAPER_REST_SAMPLES, PULSE_MAX_MIN_V, PULSE_PERIOD_SAMPLES, PULSE_STEP_V, STALL_STRAIN_SAMPLES,
};
pub use actuation::friction_design::{
    friction_band_rad, kick_extent, kick_travel_rad, max_kick_v, KickDesign,
};
pub use actuation::saturation::Saturation;
pub use config::{SmithConfig, PAPER_LAMBDA_S, PAPER_SATURATION_V, PAPER_TS_S};
#[doc(hidden)]
pub use const_build::ErrorText;
pub use error::{Capacity, Error, Reason, Result};
pub use filters::biquad::{Biquad, BiquadCoeffs};
pub use filters::compensator::{HCoeffs, HDesign, HDiscretisation, HFilter};
pub use filters::controller::{Pd, PdCoeffs, PdGains};
pub use filters::delay::DelayLine;
pub use filters::iir::{tustin, tustin_over_difference, Iir3, Iir3Coeffs, Poly, IIR_MAX_ORDER};
pub use filters::zoh::{DelaySplit, DiscreteModel, Interval};
pub use motion::kinematics::Mecanum;
pub use motion::trajectory::{BodyMove, BodyMoveCoeffs, Shuttle, Trapezoid, TrapezoidCoeffs};
pub use plant::{MotorPhysics, Plant, GRAVITY_M_S2};
pub use real::Real;
pub use schemes::any::AnyScheme;
pub use schemes::dsmc_is::{
    DsmcIs, DsmcIsCoeffs, DsmcIsConfig, DSMC_MAX_SWITCHING_GAIN_V, DSMC_REACHING_POLE_PER_S,
};
pub use schemes::predictor::{ModelCoeffs, Predictor};
pub use schemes::scheme::Scheme;
pub use schemes::scheme_name::{SchemeName, SCHEME_NAMES};
pub use schemes::smith_frame::FrameCoeffs;
pub use schemes::sp::{Sp, SpCoeffs};
pub use schemes::sp_f::{SpF, SpFCoeffs, SpFConfig};
pub use schemes::sp_impact::{SpImpact, SpImpactCoeffs, SpImpactConfig, IMPACT_ORDER};
pub use schemes::sp_pid::{SpPid, SpPidCoeffs, SpPidConfig};
pub use schemes::sph::{SpH, SpHCoeffs};
pub use sensing::encoder::{
    wrap_diff_u16, wrap_diff_u32, CountTracker, Encoder, PAPER_COUNTS_PER_TURN,
};
pub use sensing::input::{FaultKind, FaultStatus, Sample, Tracker};
pub use signals::{SignalName, Signals};
pub use tuning::{disturbance_scale, h_gain, pd_from_poles, pid_pole_placement, PidGains, Poles};
