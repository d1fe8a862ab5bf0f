//! Processor-in-the-loop protocol: the firmware's four controllers (the
//! board example's, built from the exported record) driven sample by sample
//! by the host simulator (`sph-sim run --controller qemu`).
//!
//! Channel: UART0 of the MPS2 board (CMSDK APB UART at `0x4000_4000`),
//! which QEMU connects to its standard input and output (`-serial stdio`):
//! the image's end of two pipes whose other ends are the host process.
//! Semihosting stays for the exit status only (its console input returns
//! empty reads or stalls under QEMU 7.2).
//!
//! - At start-up the image writes one text line, [`hello_line`]:
//!   `sph-pil v{PIL_VERSION} record {digest:016x}`, the FNV-1a 64 of the
//!   `Debug` text of its coefficient record ([`record_digest`]); the host
//!   refuses a scenario whose exported record has another digest.
//! - Then per controller step the host sends a [`Request`] of
//!   [`REQUEST_BYTES`] bytes (little-endian) and the image answers a
//!   [`Reply`] of [`REPLY_BYTES`] bytes. The reference is sent per sample
//!   (whole pulses and fraction, as the simulator's body move gives it), so
//!   the image runs exactly the input stage and control law the board runs,
//!   on the host's reference: the trajectory generator is the host's.
//! - Op `b'Q'` ends the run: the image exits QEMU with status 0.

use core::fmt::{self, Write};

use sph_core::{Actuation, Drive, FaultStatus, Held, Scheme};

use crate::{Controller, CONTROLLER_DRIVE, CONTROLLER_RAD_PER_COUNT, CONTROLLER_SPH};

/// Protocol version of the hello line.
pub const PIL_VERSION: u32 = 1;

/// Motors (controllers) the image holds.
pub const MOTORS: usize = 4;

/// Bytes of one [`Request`].
pub const REQUEST_BYTES: usize = 34;

/// Bytes of one [`Reply`].
pub const REPLY_BYTES: usize = 38;

/// Step with the drive (friction compensator and saturation).
pub const OP_STEP: u8 = b'S';
/// Step under the voltage the motor kept ([`Held`]).
pub const OP_HELD: u8 = b'H';
/// End of the run.
pub const OP_QUIT: u8 = b'Q';

/// One controller step the host asks for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Request {
    /// [`OP_STEP`], [`OP_HELD`] or [`OP_QUIT`].
    pub op: u8,
    /// Motor index, `0..MOTORS`.
    pub motor: u8,
    /// Reference, whole pulses.
    pub reference_counts: i64,
    /// Reference, fraction of a pulse in `[0, 1)`.
    pub reference_frac: f32,
    /// Encoder reading, pulses.
    pub measured_counts: i64,
    /// The actuation the motor kept (read with [`OP_HELD`]).
    pub held: Actuation<f32>,
}

fn f32_at(b: &[u8; REQUEST_BYTES], at: usize) -> f32 {
    let mut w = [0u8; 4];
    w.copy_from_slice(&b[at..at + 4]);
    f32::from_le_bytes(w)
}

fn i64_at(b: &[u8; REQUEST_BYTES], at: usize) -> i64 {
    let mut w = [0u8; 8];
    w.copy_from_slice(&b[at..at + 8]);
    i64::from_le_bytes(w)
}

impl Request {
    /// Decodes the wire form: op, motor, reference counts (i64), fraction
    /// (f32), measured counts (i64), held applied, linear, compensated
    /// voltages (f32).
    pub fn decode(b: &[u8; REQUEST_BYTES]) -> Self {
        Request {
            op: b[0],
            motor: b[1],
            reference_counts: i64_at(b, 2),
            reference_frac: f32_at(b, 10),
            measured_counts: i64_at(b, 14),
            held: Actuation {
                applied_v: f32_at(b, 22),
                linear_v: f32_at(b, 26),
                compensated_v: f32_at(b, 30),
            },
        }
    }
}

/// What one controller step produced.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Reply {
    /// The actuation (applied, linear-equivalent, compensated), V.
    pub act: Actuation<f32>,
    /// SP-H's prediction, rad.
    pub prediction_rad: f32,
    /// Model error, rad.
    pub model_error_rad: f32,
    /// Output of H, V.
    pub h_v: f32,
    /// Linear command, V.
    pub command_v: f32,
    /// Disturbance estimate, V.
    pub disturbance_estimate_v: f32,
    /// Fault status of scheme and drive: the last fault's index in
    /// [`sph_core::FaultKind::ALL`] (255: none).
    pub fault_last: u8,
    /// Whether that fault is active.
    pub fault_active: bool,
    /// Faults counted so far.
    pub fault_count: u32,
}

impl Reply {
    /// The wire form: the eight voltages and angles (f32), then the fault
    /// status (last, active, count).
    pub fn encode(&self) -> [u8; REPLY_BYTES] {
        let mut out = [0u8; REPLY_BYTES];
        let words = [
            self.act.applied_v,
            self.act.linear_v,
            self.act.compensated_v,
            self.prediction_rad,
            self.model_error_rad,
            self.h_v,
            self.command_v,
            self.disturbance_estimate_v,
        ];
        for (i, w) in words.iter().enumerate() {
            out[4 * i..4 * i + 4].copy_from_slice(&w.to_le_bytes());
        }
        out[32] = self.fault_last;
        out[33] = u8::from(self.fault_active);
        out[34..38].copy_from_slice(&self.fault_count.to_le_bytes());
        out
    }
}

/// The four controllers and drives of the image.
pub struct Pil {
    ctl: [Controller; MOTORS],
    drive: [Drive<f32>; MOTORS],
}

impl Pil {
    /// Builds the four controllers from the record.
    pub fn new() -> sph_core::Result<Self> {
        let (c, d) = crate::build_controller()?;
        Ok(Pil {
            ctl: [c; MOTORS],
            drive: [d; MOTORS],
        })
    }

    /// Runs one request (`None` for an unknown op or motor).
    pub fn step(&mut self, r: &Request) -> Option<Reply> {
        let i = usize::from(r.motor);
        let (ctl, drive) = (self.ctl.get_mut(i)?, self.drive.get_mut(i)?);
        let act = match r.op {
            OP_STEP => ctl.step_counts(
                r.reference_counts,
                r.reference_frac,
                r.measured_counts,
                CONTROLLER_RAD_PER_COUNT,
                drive,
            ),
            OP_HELD => ctl.step_counts(
                r.reference_counts,
                r.reference_frac,
                r.measured_counts,
                CONTROLLER_RAD_PER_COUNT,
                &mut Held(r.held),
            ),
            _ => return None,
        };
        let sig = ctl.signals();
        let f: FaultStatus = drive.fault_status(ctl.fault_status());
        Some(Reply {
            act,
            prediction_rad: sig.prediction_rad,
            model_error_rad: sig.model_error_rad,
            h_v: sig.h_v,
            command_v: sig.command_v,
            disturbance_estimate_v: sig.disturbance_estimate_v,
            fault_last: f.last.map_or(255, |k| k.index() as u8),
            fault_active: f.active,
            fault_count: f.count,
        })
    }
}

/// FNV-1a 64 over written text.
struct FnvText(u64);

impl Write for FnvText {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        for b in s.bytes() {
            self.0 = (self.0 ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3);
        }
        Ok(())
    }
}

/// FNV-1a 64 of the `Debug` text of the SP-H record, the drive record and
/// the encoder pulse (`{:?}{:?}{:?}`): the host computes the same of the
/// record it exports for its scenario.
pub fn record_digest() -> u64 {
    let mut h = FnvText(0xcbf2_9ce4_8422_2325);
    let _ = write!(
        h,
        "{:?}{:?}{:?}",
        CONTROLLER_SPH, CONTROLLER_DRIVE, CONTROLLER_RAD_PER_COUNT
    );
    h.0
}

/// The start-up line.
pub fn hello_line<W: Write>(w: &mut W) -> fmt::Result {
    writeln!(w, "sph-pil v{PIL_VERSION} record {:016x}", record_digest())
}
