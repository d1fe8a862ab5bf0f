//! The PIL image under QEMU: started, stepped over its UART (QEMU's
//! standard input and output, `-serial stdio`), stopped. Every read has a
//! deadline, so a dead or stuck QEMU is an error naming the cause.

use std::io::{BufRead, BufReader, Read, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, Command, Stdio};
use std::sync::mpsc::{self, Receiver, RecvTimeoutError};
use std::time::{Duration, Instant};

use sph_core::{Actuation, FaultKind, FaultStatus};

use super::step::StepOut;

/// The image `cargo build --release --bin sph-firmware-pil` builds in
/// `examples/firmware` (override: environment variable `SPH_PIL_IMAGE`).
pub const DEFAULT_IMAGE: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../examples/firmware/target/thumbv7em-none-eabihf/release/sph-firmware-pil"
);

/// Longest wait for one reply (and for the start-up line).
pub const STEP_TIMEOUT: Duration = Duration::from_secs(10);

const REQUEST_BYTES: usize = 34;
const REPLY_BYTES: usize = 38;
const HELLO: &str = "sph-pil v1 record ";

/// The image to run: `SPH_PIL_IMAGE`, else [`DEFAULT_IMAGE`].
pub(crate) fn image_path() -> PathBuf {
    std::env::var_os("SPH_PIL_IMAGE")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(DEFAULT_IMAGE))
}

/// Why the image could not be run.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum QemuError {
    /// The image file does not exist.
    NoImage(String),
    /// `qemu-system-arm` could not be started.
    Spawn(String),
    /// The image answered nothing, or not the protocol, in time.
    Protocol(String),
    /// The image was built from another record than the scenario's.
    Record {
        /// Digest of the scenario's record.
        scenario: u64,
        /// Digest of the image's record.
        image: u64,
    },
}

impl std::fmt::Display for QemuError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            QemuError::NoImage(p) => write!(
                f,
                "PIL image {p} not found: build it with `cargo build --release --bin sph-firmware-pil` in examples/firmware, or set SPH_PIL_IMAGE"
            ),
            QemuError::Spawn(e) => write!(f, "cannot start qemu-system-arm: {e}"),
            QemuError::Protocol(e) => write!(f, "PIL image under QEMU: {e}"),
            QemuError::Record { scenario, image } => write!(
                f,
                "the PIL image's controller record ({image:016x}) is not the scenario's ({scenario:016x}): rebuild the image with SPH_CONTROLLER_COEFFS set to `sph-sim export --rust` of the scenario"
            ),
        }
    }
}

impl std::error::Error for QemuError {}

impl From<QemuError> for crate::error::Error {
    fn from(e: QemuError) -> Self {
        crate::error::Error::key("controller", e.to_string())
    }
}

/// A running image.
pub struct Qemu {
    child: Child,
    stdin: Option<ChildStdin>,
    rx: Receiver<Vec<u8>>,
    pending: Vec<u8>,
    stderr: std::sync::Arc<std::sync::Mutex<String>>,
}

impl Qemu {
    /// Starts `image` under `qemu-system-arm -M mps2-an386` and checks its
    /// record's digest against `digest`.
    pub fn start(image: &Path, digest: u64) -> Result<Self, QemuError> {
        if !image.is_file() {
            return Err(QemuError::NoImage(image.display().to_string()));
        }
        let mut child = Command::new("qemu-system-arm")
            .args([
                "-cpu",
                "cortex-m4",
                "-machine",
                "mps2-an386",
                "-display",
                "none",
            ])
            .args(["-monitor", "none", "-serial", "stdio"])
            .args(["-semihosting-config", "enable=on,target=native", "-kernel"])
            .arg(image)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .map_err(|e| QemuError::Spawn(e.to_string()))?;
        let (tx, rx) = mpsc::channel();
        let mut out = child
            .stdout
            .take()
            .ok_or_else(|| QemuError::Spawn("no stdout".into()))?;
        std::thread::spawn(move || {
            let mut buf = [0u8; 4096];
            while let Ok(n) = out.read(&mut buf) {
                if n == 0 || tx.send(buf[..n].to_vec()).is_err() {
                    break;
                }
            }
        });
        let stderr = std::sync::Arc::new(std::sync::Mutex::new(String::new()));
        if let Some(err) = child.stderr.take() {
            let sink = stderr.clone();
            std::thread::spawn(move || {
                for line in BufReader::new(err).lines().map_while(|l| l.ok()) {
                    if let Ok(mut s) = sink.lock() {
                        s.push_str(&line);
                        s.push('\n');
                    }
                }
            });
        }
        let stdin = child.stdin.take();
        let mut q = Qemu {
            child,
            stdin,
            rx,
            pending: Vec::new(),
            stderr,
        };
        let line = q.read_line()?;
        let image_digest = line
            .strip_prefix(HELLO)
            .and_then(|h| u64::from_str_radix(h.trim(), 16).ok())
            .ok_or_else(|| QemuError::Protocol(format!("unexpected start-up line `{line}`")))?;
        if image_digest != digest {
            return Err(QemuError::Record {
                scenario: digest,
                image: image_digest,
            });
        }
        Ok(q)
    }

    /// What QEMU said on stderr and how it ended, for an error message.
    fn why(&mut self, what: &str) -> QemuError {
        let status = match self.child.try_wait() {
            Ok(Some(s)) => format!("QEMU exited ({s})"),
            _ => "QEMU is running".to_string(),
        };
        let err = self
            .stderr
            .lock()
            .map(|s| s.trim().to_string())
            .unwrap_or_default();
        QemuError::Protocol(format!(
            "{what}; {status}{}{err}",
            if err.is_empty() { "" } else { ": " }
        ))
    }

    /// Waits for `n` bytes, at most [`STEP_TIMEOUT`].
    fn fill(&mut self, n: usize, what: &str) -> Result<(), QemuError> {
        let deadline = Instant::now() + STEP_TIMEOUT;
        while self.pending.len() < n {
            let left = deadline.saturating_duration_since(Instant::now());
            match self.rx.recv_timeout(left) {
                Ok(chunk) => self.pending.extend_from_slice(&chunk),
                Err(RecvTimeoutError::Timeout) => {
                    return Err(self.why(&format!("no {what} within {STEP_TIMEOUT:?}")))
                }
                Err(RecvTimeoutError::Disconnected) => {
                    let _ = self.child.wait();
                    return Err(self.why(&format!("output closed before the {what}")));
                }
            }
        }
        Ok(())
    }

    fn read_line(&mut self) -> Result<String, QemuError> {
        let deadline = Instant::now() + STEP_TIMEOUT;
        loop {
            if let Some(p) = self.pending.iter().position(|&b| b == b'\n') {
                let line: Vec<u8> = self.pending.drain(..=p).collect();
                return Ok(String::from_utf8_lossy(&line).trim_end().to_string());
            }
            let left = deadline.saturating_duration_since(Instant::now());
            match self.rx.recv_timeout(left) {
                Ok(chunk) => self.pending.extend_from_slice(&chunk),
                Err(RecvTimeoutError::Timeout) => {
                    return Err(self.why(&format!("no start-up line within {STEP_TIMEOUT:?}")))
                }
                Err(RecvTimeoutError::Disconnected) => {
                    let _ = self.child.wait();
                    return Err(self.why("output closed before the start-up line"));
                }
            }
        }
    }

    fn send(&mut self, req: &[u8; REQUEST_BYTES]) -> Result<(), QemuError> {
        let ok = match self.stdin.as_mut() {
            Some(w) => w.write_all(req).and_then(|_| w.flush()).is_ok(),
            None => false,
        };
        if ok {
            Ok(())
        } else {
            let _ = self.child.wait();
            Err(self.why("cannot write the request"))
        }
    }

    /// One controller step of motor `motor` (see `sph_scenario::pil`).
    pub(crate) fn step(
        &mut self,
        motor: usize,
        ref_counts: i64,
        ref_frac: f32,
        counts: i64,
        held: Option<Actuation<f32>>,
    ) -> Result<StepOut, QemuError> {
        let mut req = [0u8; REQUEST_BYTES];
        req[0] = if held.is_some() { b'H' } else { b'S' };
        req[1] = motor as u8;
        req[2..10].copy_from_slice(&ref_counts.to_le_bytes());
        req[10..14].copy_from_slice(&ref_frac.to_le_bytes());
        req[14..22].copy_from_slice(&counts.to_le_bytes());
        let h = held.unwrap_or_default();
        req[22..26].copy_from_slice(&h.applied_v.to_le_bytes());
        req[26..30].copy_from_slice(&h.linear_v.to_le_bytes());
        req[30..34].copy_from_slice(&h.compensated_v.to_le_bytes());
        self.send(&req)?;
        self.fill(REPLY_BYTES, "reply")?;
        let r: Vec<u8> = self.pending.drain(..REPLY_BYTES).collect();
        let w = |i: usize| {
            f64::from(f32::from_le_bytes([
                r[4 * i],
                r[4 * i + 1],
                r[4 * i + 2],
                r[4 * i + 3],
            ]))
        };
        let last = match r[32] {
            255 => None,
            k => Some(
                *FaultKind::ALL
                    .get(usize::from(k))
                    .ok_or_else(|| self.why(&format!("fault index {k} out of range")))?,
            ),
        };
        Ok(StepOut {
            act: Actuation {
                applied_v: w(0),
                linear_v: w(1),
                compensated_v: w(2),
            },
            prediction_rad: w(3),
            model_error_rad: w(4),
            h_v: w(5),
            command_v: w(6),
            disturbance_estimate_v: w(7),
            fault: FaultStatus {
                active: r[33] != 0,
                count: u32::from_le_bytes([r[34], r[35], r[36], r[37]]),
                last,
            },
        })
    }

    /// Ends the run: the image exits QEMU with status 0.
    pub fn stop(mut self) -> Result<(), QemuError> {
        let mut req = [0u8; REQUEST_BYTES];
        req[0] = b'Q';
        self.send(&req)?;
        self.stdin = None;
        let deadline = Instant::now() + STEP_TIMEOUT;
        loop {
            match self.child.try_wait() {
                Ok(Some(s)) if s.success() => return Ok(()),
                Ok(Some(_)) => return Err(self.why("the image failed at the end of the run")),
                Ok(None) if Instant::now() < deadline => {
                    std::thread::sleep(Duration::from_millis(2))
                }
                _ => return Err(self.why("QEMU did not exit at the end of the run")),
            }
        }
    }
}

impl Drop for Qemu {
    fn drop(&mut self) {
        if let Ok(None) = self.child.try_wait() {
            let _ = self.child.kill();
            let _ = self.child.wait();
        }
    }
}
