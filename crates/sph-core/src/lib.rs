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
//! are private, one idea each:
//!
//! | file | idea |
//! |---|---|
//! | `sph.rs` | [`SpH`]: the SP-H step, top to bottom |
//! | `sp.rs`, `sp_pid.rs`, `sp_impact.rs`, `sp_f.rs`, `dsmc_is.rs` | the other schemes' laws: [`Sp`], [`SpPid`], [`SpImpact`], [`SpF`], [`DsmcIs`] |
//! | `frame.rs` | the Smith frame they share: predictor, model error, input stage, limit, signals |
//! | `scheme.rs` | the [`Scheme`] trait (step API, fault guard) |
//! | `any.rs` | [`SchemeName`] and [`AnyScheme`]: a scheme by name |
//! | `input.rs` | the input stage: [`Tracker`], [`Sample`], [`FaultKind`], [`FaultStatus`] |
//! | `actuator.rs` | [`Actuator`], [`ActuatorInput`], [`Actuation`] |
//! | `friction.rs` | eq. 38: [`FrictionCompensator`], [`FrictionParams`], [`InBand`], [`KickModelInput`] |
//! | `drive.rs` | [`Saturation`] and [`Drive`] (compensator + saturation) |
//! | `signals.rs` | [`Signals`] and [`SignalName`] |
//! | `registry.rs` | the one macro behind every name set (`as_str`, `FromStr`, `ALL`) |
//! | `predictor.rs`, `delay.rs` | the two models in bounded form, the delay line |
//! | `zoh.rs` | exact ZOH discretisation with fractional delay |
//! | `compensator.rs`, `controller.rs` | H(z), C(z) |
//! | `iir.rs`, `biquad.rs` | the fixed-order filters of the comparison schemes |
//! | `config.rs`, `tuning.rs` | [`SmithConfig`]; eq. 28 and 36 |
//! | `plant.rs`, `encoder.rs`, `trajectory.rs`, `kinematics.rs` | physics (eq. 7–9), encoders, trajectories, Mecanum kinematics |
//! | `real.rs`, `error.rs` | the scalar trait, the error type |
//!
//! ```
//! use sph_core::{Scheme, SmithConfig, SpH};
//! // The paper's plant, exact 53.9 ms delay, Ts = 25 ms; delay line of 4 samples.
//! let mut ctl = SpH::<f32, 4>::new(&SmithConfig::paper_exact()).unwrap();
//! let volts = ctl.step(1.0, 0.0);
//! assert!(volts > 0.0);
//! ```
#![no_std]
#![forbid(unsafe_code)]
#![deny(missing_docs)]

mod registry;

mod actuator;
mod any;
mod biquad;
mod compensator;
mod config;
mod controller;
mod delay;
mod drive;
mod dsmc_is;
mod encoder;
mod error;
mod frame;
mod friction;
mod iir;
mod input;
mod kinematics;
mod plant;
mod predictor;
mod real;
mod scheme;
mod signals;
mod sp;
mod sp_f;
mod sp_impact;
mod sp_pid;
mod sph;
mod trajectory;
mod tuning;
mod zoh;

pub use actuator::{Actuation, Actuator, ActuatorInput, Held};
pub use any::{AnyScheme, SchemeName, SCHEME_NAMES};
pub use biquad::{Biquad, BiquadCoeffs};
pub use compensator::{HCoeffs, HDesign, HDiscretisation, HFilter};
pub use config::{SmithConfig, PAPER_LAMBDA_S, PAPER_SATURATION_V, PAPER_TS_S};
pub use controller::{Pd, PdCoeffs, PdGains};
pub use delay::DelayLine;
pub use drive::{Drive, DriveCoeffs, Saturation};
pub use dsmc_is::{
    DsmcIs, DsmcIsCoeffs, DsmcIsConfig, DSMC_MAX_SWITCHING_GAIN_V, DSMC_REACHING_POLE_PER_S,
};
pub use encoder::{wrap_diff_u16, wrap_diff_u32, CountTracker, Encoder, PAPER_COUNTS_PER_TURN};
pub use error::{Error, Reason, Result};
pub use frame::FrameCoeffs;
pub use friction::{
    rest_samples_for, FrictionCoeffs, FrictionCompensator, FrictionParams, InBand, KickModelInput,
    PAPER_REST_SAMPLES, PULSE_MAX_MIN_V, PULSE_PERIOD_SAMPLES, PULSE_STEP_V, STALL_STRAIN_SAMPLES,
};
pub use iir::{tustin, tustin_over_difference, Iir3, Iir3Coeffs, Poly, IIR_MAX_ORDER};
pub use input::{FaultKind, FaultStatus, Sample, Tracker};
pub use kinematics::Mecanum;
pub use plant::{MotorPhysics, Plant, GRAVITY_M_S2};
pub use predictor::{ModelCoeffs, Predictor};
pub use real::Real;
pub use scheme::Scheme;
pub use signals::{SignalName, Signals};
pub use sp::{Sp, SpCoeffs};
pub use sp_f::{SpF, SpFCoeffs, SpFConfig};
pub use sp_impact::{SpImpact, SpImpactCoeffs, SpImpactConfig, IMPACT_ORDER};
pub use sp_pid::{SpPid, SpPidCoeffs, SpPidConfig};
pub use sph::{SpH, SpHCoeffs};
pub use trajectory::{BodyMove, BodyMoveCoeffs, Shuttle, Trapezoid, TrapezoidCoeffs};
pub use tuning::{disturbance_scale, h_gain, pd_from_poles, pid_pole_placement, PidGains, Poles};
pub use zoh::{DelaySplit, DiscreteModel, Interval};
