//! The one MCAP writer every sph log goes through: JSON messages with
//! JSON-Schema schemas, zstd chunks, log time = simulated time; written
//! under a temporary name in the target's directory and renamed only after
//! the footer is written and synced, so a failed write leaves no file that
//! looks complete (and no temporary file either).
//!
//! **Encoding.** Each message is a typed value (`serde::Serialize`, derived
//! or written out field by field, never a `serde_json::Value` tree)
//! serialised by serde_json straight into one buffer the writer reuses for
//! every message: no allocation per message. JSON rather than protobuf:
//! the same files as before (every reader, the Python `mcap` package with
//! plain `json.loads`, the Foxglove layout, `read_log`) stay valid without
//! compiled schemas, and with the typed writer the encoding is no longer
//! what a logged run spends its time on (`BENCHMARKS.md`).
//!
//! **Compression.** zstd level 1 in the calling thread: the sample series
//! compress about as well as at the library's default level 3
//! (`BENCHMARKS.md` gives the sizes) at a fraction of the time, and no
//! compression threads compete with a sweep's or a test run's other
//! threads for the cores.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use mcap::records::{MessageHeader, Metadata};
use mcap::{Compression, WriteOptions, Writer};
use serde::Serialize;

use crate::error::{Error, Result};

/// zstd level of the chunks (see the module docs).
const ZSTD_LEVEL: u32 = 1;

/// An MCAP file being written (see [`write_atomically`]).
pub(crate) struct McapFile {
    w: Writer<BufWriter<File>>,
    path: PathBuf,
    none: BTreeMap<String, String>,
    /// The message being encoded, reused for every message.
    buf: Vec<u8>,
}

/// An MCAP error on the file `path`; an I/O error (a full disk, a failed
/// write) as the typed [`Error::Io`] naming the file.
fn mcap_error(path: &Path, source: mcap::McapError) -> Error {
    match source {
        mcap::McapError::Io(e) => Error::io(path, e),
        source => Error::Mcap {
            path: path.to_path_buf(),
            source,
        },
    }
}

/// Simulated time `t_s` as MCAP log time, ns (negative clamps to 0).
pub(crate) fn ns(t_s: f64) -> u64 {
    (t_s * 1e9).round().max(0.0) as u64
}

impl McapFile {
    fn mcap_err(&self, source: mcap::McapError) -> Error {
        mcap_error(&self.path, source)
    }

    /// Adds a JSON-Schema schema; returns its id.
    pub(crate) fn schema(&mut self, name: &str, json_schema: &[u8]) -> Result<u16> {
        self.w
            .add_schema(name, "jsonschema", json_schema)
            .map_err(|e| self.mcap_err(e))
    }

    /// Adds a JSON channel on `topic` with schema `schema`; returns its id.
    pub(crate) fn channel(&mut self, schema: u16, topic: &str) -> Result<u16> {
        self.w
            .add_channel(schema, topic, "json", &self.none)
            .map_err(|e| self.mcap_err(e))
    }

    /// Writes `msg`, as JSON, on `channel` at simulated time `t_s`.
    pub(crate) fn json<T: Serialize + ?Sized>(
        &mut self,
        channel: u16,
        sequence: u32,
        t_s: f64,
        msg: &T,
    ) -> Result<()> {
        let t = ns(t_s);
        self.buf.clear();
        serde_json::to_writer(&mut self.buf, msg).map_err(|e| Error::Log {
            path: self.path.clone(),
            reason: e.to_string(),
        })?;
        self.w
            .write_to_known_channel(
                &MessageHeader {
                    channel_id: channel,
                    sequence,
                    log_time: t,
                    publish_time: t,
                },
                &self.buf,
            )
            .map_err(|e| self.mcap_err(e))
    }

    /// Writes a metadata record.
    pub(crate) fn metadata(
        &mut self,
        name: &str,
        metadata: BTreeMap<String, String>,
    ) -> Result<()> {
        self.w
            .write_metadata(&Metadata {
                name: name.to_string(),
                metadata,
            })
            .map_err(|e| self.mcap_err(e))
    }

    /// `v` as JSON text, or a log error naming this file.
    pub(crate) fn to_json<T: serde::Serialize>(&self, v: &T) -> Result<String> {
        serde_json::to_string(v).map_err(|e| Error::Log {
            path: self.path.clone(),
            reason: e.to_string(),
        })
    }
}

/// Writes the MCAP file `path`: `body` adds the schemas, channels, messages
/// and metadata; then the footer is written, the file synced and renamed
/// over `path`. On any error the temporary file is removed.
pub(crate) fn write_atomically(
    path: &Path,
    body: impl FnOnce(&mut McapFile) -> Result<()>,
) -> Result<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let file_name = path
        .file_name()
        .ok_or_else(|| Error::Log {
            path: path.to_path_buf(),
            reason: "not a file path".to_string(),
        })?
        .to_string_lossy()
        .into_owned();
    let tmp = dir.join(format!(".{file_name}.partial-{}", std::process::id()));
    let result = write_to(&tmp, path, body)
        .and_then(|()| std::fs::rename(&tmp, path).map_err(|e| Error::io(path, e)));
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

fn write_to(tmp: &Path, path: &Path, body: impl FnOnce(&mut McapFile) -> Result<()>) -> Result<()> {
    let file = File::create(tmp).map_err(|e| Error::io(tmp, e))?;
    let w = WriteOptions::new()
        .compression(Some(Compression::Zstd))
        .compression_level(ZSTD_LEVEL)
        .compression_threads(0)
        .profile("")
        .library(format!("sph-sim {}", env!("CARGO_PKG_VERSION")))
        .create(BufWriter::new(file))
        .map_err(|source| mcap_error(path, source))?;
    let mut f = McapFile {
        w,
        path: path.to_path_buf(),
        none: BTreeMap::new(),
        buf: Vec::with_capacity(1024),
    };
    body(&mut f)?;
    f.w.finish().map_err(|e| f.mcap_err(e))?;
    let mut buf = f.w.into_inner();
    buf.flush().map_err(|e| Error::io(tmp, e))?;
    let file = buf
        .into_inner()
        .map_err(|e| Error::io(tmp, e.into_error()))?;
    file.sync_all().map_err(|e| Error::io(tmp, e))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_failed_write_leaves_nothing() {
        let dir = std::env::temp_dir().join(format!("sph-sim-atomic-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("x.mcap");
        let e = write_atomically(&path, |_| Err(Error::key("k", "refused"))).unwrap_err();
        assert_eq!(e.to_string(), "k: refused");
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0);
        write_atomically(&path, |f| {
            let s = f.schema("t", b"{}")?;
            let c = f.channel(s, "/t")?;
            f.json(c, 0, 0.5, &serde_json::json!({"x": 1}))
        })
        .unwrap();
        let names: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, ["x.mcap"]);
        let bytes = std::fs::read(&path).unwrap();
        let msgs: Vec<_> = mcap::MessageStream::new(&bytes)
            .unwrap()
            .map(|m| m.unwrap().log_time)
            .collect();
        assert_eq!(msgs, [500_000_000]);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
