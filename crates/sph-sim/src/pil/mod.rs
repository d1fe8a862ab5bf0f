//! Processor-in-the-loop: the closed loop's controllers, either the host's
//! (sph-core in `f64`, the simulator's own), the board's twin on the host
//! (sph-core's SP-H in `f32` built from the record `sph-sim export` writes
//! for the scenario, as the board example builds it), or the PIL image
//! itself under QEMU (`examples/firmware`, binary `sph-firmware-pil`), one
//! request and one reply over its UART per controller step.
//!
//! The image and the twin run the same code on the same inputs, so their
//! signals are the same bits. The reference is the simulator's, sent per
//! sample (whole pulses and a fraction, rounded to `f32` once): the board's
//! own trajectory generator does not run (docs/firmware.md).

mod qemu;
mod step;

pub use qemu::{Qemu, QemuError, DEFAULT_IMAGE, STEP_TIMEOUT};
pub(crate) use step::StepOut;

use sph_core::{Actuation, Drive, Held, Scheme, SchemeName, SpH};

use crate::error::{Error, Result};
use crate::scenario::{MotorScheme, Scenario};

/// Which controller drives the simulated robot.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ControllerKind {
    /// The simulator's controllers: sph-core in `f64`.
    #[default]
    Host,
    /// The board's twin: SP-H in `f32` from the exported record.
    HostF32,
    /// The PIL image under QEMU (`qemu-system-arm -M mps2-an386`).
    Qemu,
}

impl ControllerKind {
    /// Every kind, by name order.
    pub const ALL: [ControllerKind; 3] = [Self::Host, Self::HostF32, Self::Qemu];

    /// The name on the command line and in Python: `host`, `host-f32`, `qemu`.
    pub const fn as_str(self) -> &'static str {
        match self {
            Self::Host => "host",
            Self::HostF32 => "host-f32",
            Self::Qemu => "qemu",
        }
    }

    /// Parses [`Self::as_str`]; the error names `key`.
    pub fn parse(key: &str, s: &str) -> Result<Self> {
        Self::ALL
            .into_iter()
            .find(|k| k.as_str() == s)
            .ok_or_else(|| {
                Error::key(
                    key,
                    format!("unknown controller `{s}` (host, host-f32, qemu)"),
                )
            })
    }
}

impl std::fmt::Display for ControllerKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// The board's controller on the host.
type BoardSph = SpH<f32, BOARD_DELAY_LINE, ()>;

/// The board's delay line, samples (`sph_scenario::DELAY_LINE`).
const BOARD_DELAY_LINE: usize = 4;

/// The loop's four controllers.
pub(crate) enum Controllers {
    /// The simulator's.
    Host {
        schemes: Box<[MotorScheme; 4]>,
        drives: Box<[Drive<f64>; 4]>,
    },
    /// The board's twin.
    HostF32 {
        schemes: Box<[BoardSph; 4]>,
        drives: Box<[Drive<f32>; 4]>,
        rad_per_count: f32,
    },
    /// The image under QEMU.
    Qemu(Box<Qemu>),
}

/// The `f32` record the board builds for `s` (SP-H only), with its digest
/// as the image computes it (`sph_scenario::pil::record_digest`).
fn board_record(
    s: &Scenario,
    scheme: SchemeName,
) -> Result<(
    sph_core::SpHCoeffs<f32>,
    sph_core::DriveCoeffs<f32>,
    f32,
    u64,
)> {
    if scheme != SchemeName::SpH {
        return Err(Error::key(
            "controller",
            format!(
                "the board runs sp-h; `{scheme}` has no board controller (use --controller host)"
            ),
        ));
    }
    let (sph, drive, _) = s
        .export_design()?
        .coeffs()
        .map_err(|e| Error::core("controller", e))?;
    let rad_per_count = s.encoder()?.rad_per_count() as f32;
    let text = format!("{sph:?}{drive:?}{rad_per_count:?}");
    let digest = text.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    });
    Ok((sph, drive, rad_per_count, digest))
}

impl Controllers {
    /// The four controllers of `kind` for `scheme` on `s`.
    pub(crate) fn new(kind: ControllerKind, s: &Scenario, scheme: SchemeName) -> Result<Self> {
        Ok(match kind {
            ControllerKind::Host => {
                let one = s.motor_scheme(scheme)?;
                Controllers::Host {
                    schemes: Box::new([one, one, one, one]),
                    drives: Box::new([s.motor_drive(scheme)?; 4]),
                }
            }
            ControllerKind::HostF32 => {
                let (sph, drive, rad_per_count, _) = board_record(s, scheme)?;
                let one = BoardSph::from_coeffs(&sph).map_err(|e| Error::core("controller", e))?;
                let d = Drive::from_coeffs(&drive).map_err(|e| Error::core("friction", e))?;
                Controllers::HostF32 {
                    schemes: Box::new([one; 4]),
                    drives: Box::new([d; 4]),
                    rad_per_count,
                }
            }
            ControllerKind::Qemu => {
                let (_, _, _, digest) = board_record(s, scheme)?;
                Controllers::Qemu(Box::new(Qemu::start(&qemu::image_path(), digest)?))
            }
        })
    }

    /// Steps motor `i`'s controller on its reference (whole pulses and a
    /// fraction) and reading: through its drive, or under `held` (the
    /// voltage the motor kept).
    pub(crate) fn step(
        &mut self,
        i: usize,
        ref_counts: i64,
        ref_frac: f64,
        counts: i64,
        rad_per_count: f64,
        held: Option<Actuation<f64>>,
    ) -> Result<StepOut> {
        match self {
            Controllers::Host { schemes, drives } => {
                let ctl = &mut schemes[i];
                let act = match held {
                    Some(a) => {
                        ctl.step_counts(ref_counts, ref_frac, counts, rad_per_count, &mut Held(a))
                    }
                    None => {
                        ctl.step_counts(ref_counts, ref_frac, counts, rad_per_count, &mut drives[i])
                    }
                };
                let sig = ctl.signals();
                Ok(StepOut {
                    act,
                    prediction_rad: sig.prediction_rad,
                    model_error_rad: sig.model_error_rad,
                    h_v: sig.h_v,
                    command_v: sig.command_v,
                    disturbance_estimate_v: sig.disturbance_estimate_v,
                    fault: drives[i].fault_status(ctl.fault_status()),
                })
            }
            Controllers::HostF32 {
                schemes,
                drives,
                rad_per_count,
            } => {
                let ctl = &mut schemes[i];
                let frac = ref_frac as f32;
                let act = match held {
                    Some(a) => ctl.step_counts(
                        ref_counts,
                        frac,
                        counts,
                        *rad_per_count,
                        &mut Held(to_f32(a)),
                    ),
                    None => {
                        ctl.step_counts(ref_counts, frac, counts, *rad_per_count, &mut drives[i])
                    }
                };
                let sig = ctl.signals();
                Ok(StepOut {
                    act: to_f64(act),
                    prediction_rad: f64::from(sig.prediction_rad),
                    model_error_rad: f64::from(sig.model_error_rad),
                    h_v: f64::from(sig.h_v),
                    command_v: f64::from(sig.command_v),
                    disturbance_estimate_v: f64::from(sig.disturbance_estimate_v),
                    fault: drives[i].fault_status(ctl.fault_status()),
                })
            }
            Controllers::Qemu(q) => {
                Ok(q.step(i, ref_counts, ref_frac as f32, counts, held.map(to_f32))?)
            }
        }
    }

    /// Ends the run (stops QEMU); the instruction counts are not measured.
    pub(crate) fn finish(self) -> Result<()> {
        match self {
            Controllers::Qemu(q) => Ok(q.stop()?),
            _ => Ok(()),
        }
    }
}

fn to_f32(a: Actuation<f64>) -> Actuation<f32> {
    Actuation {
        applied_v: a.applied_v as f32,
        linear_v: a.linear_v as f32,
        compensated_v: a.compensated_v as f32,
    }
}

fn to_f64(a: Actuation<f32>) -> Actuation<f64> {
    Actuation {
        applied_v: f64::from(a.applied_v),
        linear_v: f64::from(a.linear_v),
        compensated_v: f64::from(a.compensated_v),
    }
}
