//! # sph-capi
//!
//! The C API of sph-core: SP-H (`SpH<f32, DELAY_LINE>`) followed by the friction
//! compensator of eq. 38 and saturation, behind an opaque state of fixed
//! size that C code allocates itself (static, stack or heap: no allocator
//! is used). The header is `include/sph.h`; build the static library with
//!
//! ```text
//! cargo build -p sph-capi --release                          # host, links std
//! cargo build -p sph-capi --release --target thumbv7em-none-eabihf \
//!     --no-default-features --features panic-handler         # Cortex-M4F
//! ```
//!
//! and link `libsph_capi.a` (host: add `-lpthread -ldl -lm`).
//!
//! **Delay-line capacity.** The controller's delay line holds
//! [`DELAY_LINE`] samples, chosen when the library is built: 16 by
//! default, 32 or 64 with the cargo feature `delay-line-32` or
//! `delay-line-64` (the largest enabled wins). A model delay `L0` needs
//! `⌈L0/Ts⌉` samples (0.12 s at 25 ms: 5); `sph_capacity()` reports the
//! capacity of the linked library and `sph_delay_samples()` what a delay
//! needs. The opaque state is [`STATE_SIZE`] bytes for every capacity.
//!
//! **For code generators.** Host tools that write C for this API (sph-design's
//! `export`) read its layout here, not from a copy: the builds and their
//! capacities ([`DELAY_LINE_BUILDS`]) and the fields of `sph_sph_coeffs_t`
//! with their values ([`COEFFS_FIELDS`], [`CoeffsC::fields`]).
//!
//! **Units.** Angles are motor-shaft radians, voltages volts, times seconds
//! (sph-core's conventions: see its crate docs).
//!
//! This module is the safe half: the state type and the operations on it.
//! [`ffi`] holds the `extern "C"` functions, the only `unsafe` code.
#![cfg_attr(not(feature = "std"), no_std)]

pub mod ffi;

use core::mem::{align_of, size_of};
use sph_core::{
    Actuation, DelaySplit, Drive, DriveCoeffs, Error, FaultKind, FaultStatus, FrameCoeffs,
    FrictionCoeffs, FrictionParams, HCoeffs, HDiscretisation, InBand, KickModelInput, ModelCoeffs,
    PdCoeffs, PdGains, Plant, Reason, Sample, Scheme, Signals, SmithConfig, SpH, SpHCoeffs,
};

/// One delay-line capacity the C API can be built with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct DelayLineBuild {
    /// Samples the controller's delay line holds in this build.
    pub samples: usize,
    /// The cargo feature that selects it (`None`: the default build).
    pub feature: Option<&'static str>,
}

/// Every delay-line capacity the C API can be built with, smallest first:
/// the default build, then one per `delay-line-*` feature.
pub const DELAY_LINE_BUILDS: [DelayLineBuild; 3] = [
    DelayLineBuild {
        samples: 16,
        feature: None,
    },
    DelayLineBuild {
        samples: 32,
        feature: Some("delay-line-32"),
    },
    DelayLineBuild {
        samples: 64,
        feature: Some("delay-line-64"),
    },
];

/// Delay-line capacity of the default build (no `delay-line-*` feature), samples.
pub const DEFAULT_DELAY_LINE: usize = DELAY_LINE_BUILDS[0].samples;

/// The largest delay-line capacity any build has (`delay-line-64`), samples.
pub const MAX_DELAY_LINE: usize = DELAY_LINE_BUILDS[DELAY_LINE_BUILDS.len() - 1].samples;

/// Delay-line capacity of this build of the C API's controller, samples
/// (`sph_capacity()`): [`DEFAULT_DELAY_LINE`], or that of the largest
/// enabled `delay-line-*` feature ([`DELAY_LINE_BUILDS`]).
pub const DELAY_LINE: usize = if cfg!(feature = "delay-line-64") {
    DELAY_LINE_BUILDS[2].samples
} else if cfg!(feature = "delay-line-32") {
    DELAY_LINE_BUILDS[1].samples
} else {
    DEFAULT_DELAY_LINE
};

/// Size of the opaque C state `sph_sph_t`, bytes (`SPH_STATE_SIZE`).
pub const STATE_SIZE: usize = 640;

/// Alignment of `sph_sph_t` (that of `uint64_t`), bytes.
pub const STATE_ALIGN: usize = 8;

/// Version of the C ABI (`SPH_ABI_VERSION`): bumped on any change of a
/// struct layout, constant or signature in `sph.h`.
pub const ABI_VERSION: u32 = 2;

/// Marks an initialised state ("SPH1").
const MAGIC: u32 = 0x5350_4831;

/// Result codes of the C API (`SPH_OK`, `SPH_ERR_*`).
pub mod code {
    /// Success.
    pub const OK: i32 = 0;
    /// A parameter is NaN or infinite.
    pub const NOT_FINITE: i32 = -1;
    /// A parameter must be > 0.
    pub const NOT_POSITIVE: i32 = -2;
    /// A parameter must be ≥ 0.
    pub const NEGATIVE: i32 = -3;
    /// The model delay needs more samples than the delay line holds
    /// ([`DELAY_LINE`](crate::DELAY_LINE)).
    pub const EXCEEDS_CAPACITY: i32 = -4;
    /// The design gives an unstable loop.
    pub const UNSTABLE: i32 = -5;
    /// A parameter is out of its meaningful range.
    pub const OUT_OF_RANGE: i32 = -6;
    /// A pointer argument is NULL.
    pub const NULL_POINTER: i32 = -7;
    /// An enumeration field has an unknown value.
    pub const BAD_ENUM: i32 = -8;
    /// The state was not initialised by `sph_sph_init`.
    pub const NOT_INITIALISED: i32 = -9;
}

/// `h_method` values (`SPH_H_*`).
pub mod h_method {
    /// Tustin (default).
    pub const TUSTIN: i32 = 0;
    /// Backward Euler.
    pub const BACKWARD_EULER: i32 = 1;
    /// Matched pole.
    pub const MATCHED_POLE: i32 = 2;
}

/// `friction_in_band` values (`SPH_IN_BAND_*`).
pub mod in_band {
    /// Zero inside the band (sp-pid).
    pub const ZERO: i32 = 0;
    /// Hold the last output (eq. 38 as printed).
    pub const HOLD_LAST: i32 = 1;
    /// Hold the load-equivalent voltage −d̂.
    pub const HOLD_LOAD: i32 = 2;
    /// Hold −d̂, and pulse out of stiction just outside the band (the
    /// default: SP-H's rule everywhere).
    pub const HOLD_LOAD_PULSE: i32 = 3;
}

/// `sph_fault_t.last` values (`SPH_FAULT_*`).
pub mod fault {
    /// No fault since construction.
    pub const NONE: i32 = 0;
    /// The reference was NaN or ±∞.
    pub const NON_FINITE_REFERENCE: i32 = 1;
    /// The measurement was NaN or ±∞.
    pub const NON_FINITE_MEASUREMENT: i32 = 2;
    /// The measurement jumped further than the motor can move in a sample.
    pub const ENCODER_JUMP: i32 = 3;
    /// A state or the output became non-finite; the controller was re-initialised.
    pub const NON_FINITE_STATE: i32 = 4;
    /// The motor is stalled: no encoder edge through the drive's strain
    /// limit; the voltage is limited until the next edge.
    pub const STALL: i32 = 5;
}

// The C values are the registries' indices (`index()`).
const _: () = {
    use HDiscretisation as H;
    assert!(matches!(H::ALL[h_method::TUSTIN as usize], H::Tustin));
    assert!(matches!(
        H::ALL[h_method::BACKWARD_EULER as usize],
        H::BackwardEuler
    ));
    assert!(matches!(
        H::ALL[h_method::MATCHED_POLE as usize],
        H::MatchedPole
    ));
    assert!(H::ALL.len() == 3);
    assert!(matches!(InBand::ALL[in_band::ZERO as usize], InBand::Zero));
    assert!(matches!(
        InBand::ALL[in_band::HOLD_LAST as usize],
        InBand::HoldLast
    ));
    assert!(matches!(
        InBand::ALL[in_band::HOLD_LOAD as usize],
        InBand::HoldLoad
    ));
    assert!(matches!(
        InBand::ALL[in_band::HOLD_LOAD_PULSE as usize],
        InBand::HoldLoadPulse
    ));
    assert!(InBand::ALL.len() == 4);
    use FaultKind as F;
    assert!(matches!(
        F::ALL[fault::NON_FINITE_REFERENCE as usize - 1],
        F::NonFiniteReference
    ));
    assert!(matches!(
        F::ALL[fault::NON_FINITE_MEASUREMENT as usize - 1],
        F::NonFiniteMeasurement
    ));
    assert!(matches!(
        F::ALL[fault::ENCODER_JUMP as usize - 1],
        F::EncoderJump
    ));
    assert!(matches!(
        F::ALL[fault::NON_FINITE_STATE as usize - 1],
        F::NonFiniteState
    ));
    assert!(matches!(F::ALL[fault::STALL as usize - 1], F::Stall));
    assert!(F::ALL.len() == 5);
};

/// Fault state of the input stage and the drive (`sph_fault_t`); see
/// [`sph_core::FaultStatus`]. While `active`, the steps output 0 V (a
/// refused sample) or a voltage limited to `±V_f^min` (`SPH_FAULT_STALL`).
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct FaultC {
    /// Non-zero while the last sample was refused or the motor is stalled.
    pub active: i32,
    /// Refused samples since init (saturating).
    pub count: u32,
    /// The latest fault: one of [`fault`].
    pub last: i32,
    /// Reserved (0).
    pub reserved: i32,
}

impl From<FaultStatus> for FaultC {
    fn from(f: FaultStatus) -> Self {
        FaultC {
            active: i32::from(f.active),
            count: f.count,
            // SPH_FAULT_* = 1 + the kind's index in FaultKind::ALL.
            last: f.last.map_or(fault::NONE, |k| 1 + k.index() as i32),
            reserved: 0,
        }
    }
}

/// Design of the controller (`sph_config_t`). Design values are `double`,
/// as sph-core computes the discretisation in `f64` once at init.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Config {
    /// Model gain A0 inside the predictor, rad/(V·s²).
    pub a: f64,
    /// Model pole B0, 1/s.
    pub b: f64,
    /// Model delay L0, s (at most [`DELAY_LINE`] samples of `ts_s`).
    pub delay_s: f64,
    /// Sample time, s.
    pub ts_s: f64,
    /// C(s) proportional gain, V/rad.
    pub kp: f64,
    /// C(s) derivative gain, V·s/rad.
    pub kd: f64,
    /// C(s) derivative filter time constant, s.
    pub tf_s: f64,
    /// H(s) time constant λ, s.
    pub lambda_s: f64,
    /// Output limit ±V_sat, V.
    pub output_limit_v: f64,
    /// Friction compensator: minimum kick V_f^min, V.
    pub friction_min_v: f64,
    /// Friction compensator: Coulomb offset V_f^K, V.
    pub friction_coulomb_v: f64,
    /// Friction compensator: error band e_min, rad.
    pub friction_band_rad: f64,
    /// H(z) discretisation: one of [`h_method`].
    pub h_method: i32,
    /// Non-zero: friction compensator on.
    pub friction_enabled: i32,
    /// In-band rule: one of [`in_band`].
    pub friction_in_band: i32,
    /// Reserved, set to 0.
    pub reserved: i32,
}

impl Config {
    /// The paper's plant with its exact 53.9 ms delay, Ts = 25 ms, paper
    /// tuning, friction compensator on with [`in_band::HOLD_LOAD_PULSE`].
    pub fn paper_exact() -> Self {
        Self::from_core(
            &SmithConfig::paper_exact(),
            Some(FrictionParams::paper(InBand::HoldLoadPulse)),
        )
    }

    /// As [`Config::paper_exact`] with the 2-sample model delay that eq. 37
    /// implies (the `paper` preset).
    pub fn paper() -> Self {
        Self::from_core(
            &SmithConfig::paper(),
            Some(FrictionParams::paper(InBand::HoldLoadPulse)),
        )
    }

    /// From sph-core's types.
    pub fn from_core(c: &SmithConfig, friction: Option<FrictionParams>) -> Self {
        let f = friction.unwrap_or(FrictionParams::paper(InBand::HoldLoadPulse));
        Config {
            a: c.model.a,
            b: c.model.b,
            delay_s: c.model.delay_s,
            ts_s: c.ts_s,
            kp: c.gains.kp,
            kd: c.gains.kd,
            tf_s: c.gains.tf_s,
            lambda_s: c.lambda_s,
            output_limit_v: c.output_limit_v,
            friction_min_v: f.min_v,
            friction_coulomb_v: f.coulomb_v,
            friction_band_rad: f.band_rad,
            h_method: c.h_method.index() as i32,
            friction_enabled: i32::from(friction.is_some()),
            friction_in_band: f.in_band.index() as i32,
            reserved: 0,
        }
    }

    /// To sph-core's types; an unknown enumeration value is [`code::BAD_ENUM`].
    pub fn to_core(&self) -> core::result::Result<(SmithConfig, Option<FrictionParams>), i32> {
        let method = at_index(&HDiscretisation::ALL, self.h_method)?;
        let rule = at_index(&InBand::ALL, self.friction_in_band)?;
        let smith = SmithConfig {
            model: Plant::new(self.a, self.b, self.delay_s).map_err(|e| error_code(&e))?,
            ts_s: self.ts_s,
            gains: PdGains {
                kp: self.kp,
                kd: self.kd,
                tf_s: self.tf_s,
            },
            lambda_s: self.lambda_s,
            h_method: method,
            output_limit_v: self.output_limit_v,
        };
        // The rest time from the model and the paper's 4-count encoder.
        let friction = match self.friction_enabled != 0 {
            true => Some(
                FrictionParams {
                    min_v: self.friction_min_v,
                    coulomb_v: self.friction_coulomb_v,
                    band_rad: self.friction_band_rad,
                    in_band: rule,
                    kick_model_input: KickModelInput::Command,
                    rest_samples: sph_core::PAPER_REST_SAMPLES,
                }
                .with_encoder(&smith.model, smith.ts_s, core::f64::consts::FRAC_PI_2)
                .map_err(|e| error_code(&e))?,
            ),
            false => None,
        };
        Ok((smith, friction))
    }
}

/// Run-time coefficients of SP-H and the drive (`sph_sph_coeffs_t`),
/// `float` only: what [`sph_core::SpHCoeffs`] and [`sph_core::DriveCoeffs`]
/// hold, flattened. The host computes them (`sph_sph_coeffs`, or
/// `sph-sim export CONFIG --c`); `sph_sph_init_coeffs` builds the controller
/// from them with no `double`, no division and no libm.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct CoeffsC {
    /// Predictor: `Φ₁₂`, s.
    pub phi12: f32,
    /// Predictor: `Φ₂₂ = e^(−B·Ts)`.
    pub phi22: f32,
    /// Predictor: `Γθ` of a full sample, rad/V.
    pub g_th: f32,
    /// Predictor: `Γω` of a full sample, rad/(V·s).
    pub g_om: f32,
    /// Predictor: weight of `u[k−whole]` on θ, rad/V.
    pub ga_th: f32,
    /// Predictor: weight of `u[k−whole]` on ω, rad/(V·s).
    pub ga_om: f32,
    /// Predictor: weight of `u[k−whole−1]` on θ, rad/V.
    pub gb_th: f32,
    /// Predictor: weight of `u[k−whole−1]` on ω, rad/(V·s).
    pub gb_om: f32,
    /// Whole samples of the model delay (at most [`DELAY_LINE`] − 1).
    pub delay_whole: u32,
    /// SP-H's own output limit, V.
    pub output_limit_v: f32,
    /// Input stage's jump limit, rad per sample (`INFINITY`: none).
    pub max_increment_rad: f32,
    /// C(z): `Kp`, V/rad.
    pub kp: f32,
    /// C(z): derivative pole.
    pub pd_a: f32,
    /// C(z): derivative gain, V/rad.
    pub pd_b: f32,
    /// H(z): pole.
    pub h_a: f32,
    /// H(z): gain, V/rad.
    pub h_b: f32,
    /// `d̂ = d_scale·h`.
    pub d_scale: f32,
    /// Drive: saturation ±V, V.
    pub drive_limit_v: f32,
    /// Drive: eq. 38 minimum kick `V_f^min`, V.
    pub friction_min_v: f32,
    /// Drive: eq. 38 Coulomb offset `V_f^K`, V.
    pub friction_coulomb_v: f32,
    /// Drive: eq. 38 error band `e_min`, rad.
    pub friction_band_rad: f32,
    /// Non-zero: friction compensator on.
    pub friction_enabled: i32,
    /// In-band rule: one of [`in_band`].
    pub friction_in_band: i32,
    /// Samples without an encoder edge after which a motor outside the band
    /// is held by stiction (≥ 1; `sph-sim export` computes it).
    pub friction_rest_samples: i32,
}

impl CoeffsC {
    /// From sph-core's records.
    pub fn from_core(sph: &SpHCoeffs<f32>, drive: &DriveCoeffs<f32>) -> Self {
        let m = &sph.frame.model;
        let f = drive.friction.unwrap_or(FrictionCoeffs {
            min_v: 0.0,
            coulomb_v: 0.0,
            band_rad: 0.0,
            in_band: InBand::HoldLoadPulse,
            kick_model_input: KickModelInput::Command,
            rest_samples: sph_core::PAPER_REST_SAMPLES,
        });
        CoeffsC {
            phi12: m.phi12,
            phi22: m.phi22,
            g_th: m.g_th,
            g_om: m.g_om,
            ga_th: m.ga_th,
            ga_om: m.ga_om,
            gb_th: m.gb_th,
            gb_om: m.gb_om,
            delay_whole: m.whole,
            output_limit_v: sph.frame.limit_v,
            max_increment_rad: sph.frame.max_increment_rad,
            kp: sph.c.kp,
            pd_a: sph.c.a,
            pd_b: sph.c.b,
            h_a: sph.h.a,
            h_b: sph.h.b,
            d_scale: sph.d_scale,
            drive_limit_v: drive.limit_v,
            friction_min_v: f.min_v,
            friction_coulomb_v: f.coulomb_v,
            friction_band_rad: f.band_rad,
            friction_enabled: i32::from(drive.friction.is_some()),
            friction_in_band: f.in_band.index() as i32,
            friction_rest_samples: i32::from(f.rest_samples),
        }
    }

    /// To sph-core's records (no `f64`); an unknown in-band rule is
    /// [`code::BAD_ENUM`]. The records are checked when the controller is
    /// built from them.
    pub fn to_core(&self) -> core::result::Result<(SpHCoeffs<f32>, DriveCoeffs<f32>), i32> {
        let rule = at_index(&InBand::ALL, self.friction_in_band)?;
        let sph = SpHCoeffs {
            frame: FrameCoeffs {
                model: ModelCoeffs {
                    phi12: self.phi12,
                    phi22: self.phi22,
                    g_th: self.g_th,
                    g_om: self.g_om,
                    ga_th: self.ga_th,
                    ga_om: self.ga_om,
                    gb_th: self.gb_th,
                    gb_om: self.gb_om,
                    whole: self.delay_whole,
                },
                limit_v: self.output_limit_v,
                max_increment_rad: self.max_increment_rad,
            },
            c: PdCoeffs {
                kp: self.kp,
                a: self.pd_a,
                b: self.pd_b,
            },
            h: HCoeffs {
                a: self.h_a,
                b: self.h_b,
            },
            d_scale: self.d_scale,
        };
        let drive = DriveCoeffs {
            friction: (self.friction_enabled != 0).then_some(FrictionCoeffs {
                min_v: self.friction_min_v,
                coulomb_v: self.friction_coulomb_v,
                band_rad: self.friction_band_rad,
                in_band: rule,
                kick_model_input: KickModelInput::Command,
                // Out of range (0, negative, > 65,535): refused when built.
                rest_samples: u16::try_from(self.friction_rest_samples).unwrap_or(0),
            }),
            limit_v: self.drive_limit_v,
        };
        Ok((sph, drive))
    }

    /// The coefficients of a C configuration (host: the `f64` design).
    pub fn design(config: &Config) -> core::result::Result<Self, i32> {
        let (smith, friction) = config.to_core()?;
        let sph = SpH::<f32, DELAY_LINE>::new(&smith).map_err(|e| error_code(&e))?;
        let drive =
            DriveCoeffs::design(friction, smith.output_limit_v).map_err(|e| error_code(&e))?;
        Ok(Self::from_core(&sph.coeffs(), &drive))
    }
}

/// The value of one field of `sph_sph_coeffs_t`, typed as the C field.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CoeffValue {
    /// A `float` field.
    F32(f32),
    /// A `uint32_t` field.
    U32(u32),
    /// An `int32_t` field.
    I32(i32),
}

impl From<f32> for CoeffValue {
    fn from(x: f32) -> Self {
        CoeffValue::F32(x)
    }
}

impl From<u32> for CoeffValue {
    fn from(x: u32) -> Self {
        CoeffValue::U32(x)
    }
}

impl From<i32> for CoeffValue {
    fn from(x: i32) -> Self {
        CoeffValue::I32(x)
    }
}

/// The field list of [`CoeffsC`], written once: the names
/// ([`COEFFS_FIELDS`]), the values by name ([`CoeffsC::fields`]), and a
/// build-time proof that the list is the whole struct in declaration order
/// (every field is 4 bytes: field `i` at byte `4·i`, nothing after the last).
macro_rules! coeffs_fields {
    ($($field:ident),* $(,)?) => {
        /// The fields of `sph_sph_coeffs_t` ([`CoeffsC`]), in declaration
        /// order: the designators of a C initialiser.
        pub const COEFFS_FIELDS: [&str; COEFFS_FIELD_COUNT] = [$(stringify!($field)),*];

        impl CoeffsC {
            /// Every field with its value, in [`COEFFS_FIELDS`] order.
            pub fn fields(&self) -> [(&'static str, CoeffValue); COEFFS_FIELD_COUNT] {
                [$((stringify!($field), CoeffValue::from(self.$field))),*]
            }
        }

        const _: () = {
            let offsets = [$(core::mem::offset_of!(CoeffsC, $field)),*];
            let mut i = 0;
            while i < offsets.len() {
                assert!(offsets[i] == 4 * i);
                i += 1;
            }
            assert!(size_of::<CoeffsC>() == 4 * offsets.len());
        };
    };
}

/// Fields of `sph_sph_coeffs_t`.
pub const COEFFS_FIELD_COUNT: usize = 24;

coeffs_fields!(
    phi12,
    phi22,
    g_th,
    g_om,
    ga_th,
    ga_om,
    gb_th,
    gb_om,
    delay_whole,
    output_limit_v,
    max_increment_rad,
    kp,
    pd_a,
    pd_b,
    h_a,
    h_b,
    d_scale,
    drive_limit_v,
    friction_min_v,
    friction_coulomb_v,
    friction_band_rad,
    friction_enabled,
    friction_in_band,
    friction_rest_samples,
);

/// One sample's inputs (`sph_sample_t`), motor-shaft radians; see
/// [`sph_core::Sample`]. Increments let firmware feed exact encoder
/// differences however far the robot has driven.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct SampleC {
    /// Reference θ*, rad (diagnostic only).
    pub reference_rad: f32,
    /// Measured θ, rad (diagnostic only).
    pub measured_rad: f32,
    /// Tracking error θ* − θ, rad.
    pub error_rad: f32,
    /// `θ*[k] − θ*[k−1]`, rad.
    pub reference_increment_rad: f32,
    /// `θ[k] − θ[k−1]`, rad.
    pub measured_increment_rad: f32,
}

/// Internal signals of the last step (`sph_signals_t`); see
/// [`sph_core::Signals`].
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct SignalsC {
    /// Reference θ*, rad.
    pub reference_rad: f32,
    /// Measured θ, rad.
    pub measured_rad: f32,
    /// Predicted delay-free output, rad.
    pub prediction_rad: f32,
    /// Model error m = θ − ŷ_L, rad.
    pub model_error_rad: f32,
    /// Output of H, V.
    pub h_v: f32,
    /// Linear command V_r, V.
    pub command_v: f32,
    /// Applied voltage, V.
    pub applied_v: f32,
    /// Linear-equivalent voltage fed to the models, V.
    pub linear_v: f32,
    /// Input-disturbance estimate d̂, V.
    pub disturbance_estimate_v: f32,
}

impl From<&Signals<f32>> for SignalsC {
    fn from(s: &Signals<f32>) -> Self {
        SignalsC {
            reference_rad: s.reference_rad,
            measured_rad: s.measured_rad,
            prediction_rad: s.prediction_rad,
            model_error_rad: s.model_error_rad,
            h_v: s.h_v,
            command_v: s.command_v,
            applied_v: s.applied_v,
            linear_v: s.linear_v,
            disturbance_estimate_v: s.disturbance_estimate_v,
        }
    }
}

/// The controller behind the opaque state (built on the host design or
/// from coefficients, it keeps no `f64` design record).
#[derive(Debug, Clone, Copy)]
pub struct Controller {
    magic: u32,
    sph: SpH<f32, DELAY_LINE, ()>,
    drive: Drive<f32>,
}

impl Controller {
    /// Builds from a C configuration (the `f64` design); errors are
    /// [`code`] values.
    pub fn new(config: &Config) -> core::result::Result<Self, i32> {
        let (smith, friction) = config.to_core()?;
        let sph = SpH::new(&smith).map_err(|e| error_code(&e))?;
        let drive = Drive::new(friction, smith.output_limit_v).map_err(|e| error_code(&e))?;
        Ok(Controller {
            magic: MAGIC,
            sph: sph.without_design(),
            drive,
        })
    }

    /// Builds from run-time coefficients, with `float` operations only;
    /// errors are [`code`] values.
    pub fn from_coeffs(coeffs: &CoeffsC) -> core::result::Result<Self, i32> {
        let (sph, drive) = coeffs.to_core()?;
        Ok(Controller {
            magic: MAGIC,
            sph: SpH::from_coeffs(&sph).map_err(|e| error_code(&e))?,
            drive: Drive::from_coeffs(&drive).map_err(|e| error_code(&e))?,
        })
    }

    /// The run-time coefficients of this controller.
    pub fn coeffs(&self) -> CoeffsC {
        CoeffsC::from_core(&self.sph.coeffs(), &self.drive.coeffs())
    }

    /// One sample from absolute angles (rad) through sph-core's input stage
    /// ([`Scheme::step_with`]: NaN/jump guard); returns the applied voltage.
    #[inline]
    pub fn step(&mut self, reference_rad: f32, measured_rad: f32) -> f32 {
        self.sph
            .step_with(reference_rad, measured_rad, &mut self.drive)
            .applied_v
    }

    /// One sample from encoder counts through sph-core's input stage
    /// ([`Scheme::step_counts`]: exact over any distance); returns the
    /// applied voltage.
    #[inline]
    pub fn step_counts(
        &mut self,
        reference_counts: i64,
        reference_frac: f32,
        measured_counts: i64,
        rad_per_count: f32,
    ) -> f32 {
        self.sph
            .step_counts(
                reference_counts,
                reference_frac,
                measured_counts,
                rad_per_count,
                &mut self.drive,
            )
            .applied_v
    }

    /// Fault state of the input stage.
    pub fn fault(&self) -> FaultC {
        FaultC::from(self.drive.fault_status(self.sph.fault_status()))
    }

    /// One prepared sample straight into the control law
    /// ([`Scheme::step_sample`]: no input stage, no guard); returns the
    /// applied voltage.
    #[inline]
    pub fn step_sample(&mut self, s: &SampleC) -> f32 {
        // The input stage counts the samples since the last edge.
        let samples_without_edge = self
            .sph
            .tracker()
            .count_edge(s.measured_increment_rad != 0.0);
        let sample = Sample {
            reference_rad: s.reference_rad,
            measured_rad: s.measured_rad,
            error_rad: s.error_rad,
            reference_increment_rad: s.reference_increment_rad,
            measured_increment_rad: s.measured_increment_rad,
            samples_without_edge,
        };
        let act: Actuation<f32> = self.sph.step_sample(&sample, &mut self.drive);
        act.applied_v
    }

    /// Back to the state after construction.
    pub fn reset(&mut self) {
        self.sph.reset();
        sph_core::Actuator::reset(&mut self.drive);
    }

    /// Signals of the last step.
    pub fn signals(&self) -> SignalsC {
        SignalsC::from(self.sph.signals())
    }

    /// True if the state carries the init marker.
    pub fn is_initialised(&self) -> bool {
        self.magic == MAGIC
    }
}

/// `sph_sph_t`: [`Controller`] padded to [`STATE_SIZE`] bytes. (If sph-core
/// grows past it, the padding length underflows and the build fails: raise
/// `STATE_SIZE` here and `SPH_STATE_SIZE` in `sph.h`, and bump the ABI version.)
#[repr(C, align(8))]
#[derive(Debug, Clone, Copy)]
pub struct State {
    controller: Controller,
    _pad: [u8; STATE_SIZE - size_of::<Controller>()],
}

// The header promises exactly this size and at most this alignment.
const _: () = assert!(size_of::<State>() == STATE_SIZE);
const _: () = assert!(align_of::<State>() == STATE_ALIGN);

impl State {
    /// Wraps a controller.
    pub fn new(controller: Controller) -> Self {
        State {
            controller,
            _pad: [0; STATE_SIZE - size_of::<Controller>()],
        }
    }

    /// The controller.
    pub fn controller(&self) -> &Controller {
        &self.controller
    }

    /// The controller, mutably.
    pub fn controller_mut(&mut self) -> &mut Controller {
        &mut self.controller
    }
}

/// Bytes of [`State`] the controller really uses (the rest is padding).
pub const USED_STATE_SIZE: usize = size_of::<Controller>();

/// Past inputs a model delay of `delay_s` at sample time `ts_s` needs the
/// delay line to hold, `⌈delay_s/ts_s⌉` (sph-core's [`DelaySplit`]
/// rounding: a ratio within 1e-9 of an integer is that integer); errors are
/// [`code`] values.
pub fn delay_samples(delay_s: f64, ts_s: f64) -> core::result::Result<u32, i32> {
    let split = DelaySplit::new(delay_s, ts_s).map_err(|e| error_code(&e))?;
    u32::try_from(split.samples()).map_err(|_| code::EXCEEDS_CAPACITY)
}

/// The C result code of an sph-core error.
pub fn error_code(e: &Error) -> i32 {
    match e.reason {
        Reason::NotFinite => code::NOT_FINITE,
        Reason::NotPositive => code::NOT_POSITIVE,
        Reason::Negative => code::NEGATIVE,
        Reason::ExceedsCapacity => code::EXCEEDS_CAPACITY,
        Reason::Unstable => code::UNSTABLE,
        Reason::UnknownName => code::BAD_ENUM,
        _ => code::OUT_OF_RANGE,
    }
}

/// The registry entry of C value `c`, or [`code::BAD_ENUM`].
fn at_index<E: Copy>(all: &[E], c: i32) -> core::result::Result<E, i32> {
    usize::try_from(c)
        .ok()
        .and_then(|i| all.get(i).copied())
        .ok_or(code::BAD_ENUM)
}

/// A static NUL-terminated description of a result code.
pub fn code_name(c: i32) -> &'static [u8] {
    match c {
        code::OK => b"ok\0",
        code::NOT_FINITE => b"a parameter is not finite\0",
        code::NOT_POSITIVE => b"a parameter must be > 0\0",
        code::NEGATIVE => b"a parameter must be >= 0\0",
        code::EXCEEDS_CAPACITY => {
            b"the model delay needs more samples (sph_delay_samples) than the delay line holds \
              (sph_capacity): build sph-capi with its delay-line-32 or delay-line-64 feature, \
              or lengthen ts_s, or shorten delay_s\0"
        }
        code::UNSTABLE => b"the design gives an unstable loop\0",
        code::OUT_OF_RANGE => b"a parameter is out of range\0",
        code::NULL_POINTER => b"a pointer argument is NULL\0",
        code::BAD_ENUM => b"an enumeration field has an unknown value\0",
        code::NOT_INITIALISED => b"the state was not initialised by sph_sph_init\0",
        _ => b"unknown result code\0",
    }
}

#[cfg(all(feature = "panic-handler", not(feature = "std")))]
#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    loop {
        core::hint::spin_loop();
    }
}

/// README.md's Rust example, compiled and run as a doctest (its other
/// blocks are not Rust; the C blocks are run by `tests/c_programs.rs`).
#[cfg(doctest)]
#[doc = include_str!("../../../README.md")]
pub struct ReadmeDoctests;
