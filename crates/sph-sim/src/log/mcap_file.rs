//! The one MCAP writer every sph log goes through: JSON messages with
//! JSON-Schema schemas, zstd chunks, log time = simulated time; written
//! under a temporary name in the target's directory and renamed only after
//! the footer is written and the data synced, so a failed write leaves no
//! file that looks complete (and no temporary file either).
//!
//! **Encoding.** Each message is a typed value — the per-sample messages
//! write their own JSON text ([`WriteJson`]), the rare ones go through
//! `serde::Serialize`, never a `serde_json::Value` tree — serialised into
//! reused buffers: no allocation per message. JSON rather than protobuf:
//! the files stay what they were (every reader — the Python `mcap` package
//! with plain `json.loads`, the Foxglove layout,
//! [`read_log`](super::read_log) — keeps working without compiled schemas),
//! and with the typed writer the encoding is no longer the larger part of a
//! logged run (`BENCHMARKS.md`).
//!
//! **The records** — header, schemas, channels, zstd chunks with their
//! message indexes, metadata, chunk and metadata indexes, statistics, the
//! summary and its offsets, the CRCs — are written by the `mcap` crate's
//! [`Writer`]; this module only hands it the message bytes. Chunks of
//! 1 MiB uncompressed, zstd level 1 in the writing thread (no zstd worker
//! threads): the sample series compress about as well as at zstd's default
//! level 3 (`BENCHMARKS.md` gives the sizes) at a fraction of the time.
//!
//! **Two threads.** The crate's writer hands every field of every record to
//! the compressor as a separate write, so compressing is the larger half
//! of a log (≈ 30 M instructions for a `paper` run, against ≈ 13 M for
//! the JSON text). [`McapFile::pipeline`] runs the encoding — and, for a
//! run logged as it goes ([`run_logged`](super::run::run_logged)), the
//! simulation too — on a second thread, in batches of [`ITEMS_PER_BATCH`]
//! samples, while the writer compresses the previous batches: a logged
//! run takes the longer of the two halves, not their sum. The writer
//! builds the file in memory and writes it in one `write_all` before the
//! `fdatasync`: an I/O error (a full disk) surfaces there, as
//! [`Error::Io`] naming the target.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::{Cursor, Write};
use std::path::{Path, PathBuf};

use mcap::records::{MessageHeader, Metadata};
use mcap::{Compression, WriteOptions, Writer};
use serde::Serialize;

use super::json::WriteJson;
use crate::error::{Error, Result};

/// zstd level of the chunks (see the module docs).
const ZSTD_LEVEL: u32 = 1;

/// The in-memory file's first capacity, bytes (a `paper` run's log is
/// 181 KB).
const FILE_CAPACITY: usize = 1 << 18;

/// A chunk is closed once its uncompressed records reach this size, bytes.
const CHUNK_SIZE: u64 = 1 << 20;

/// Items (a run's samples) encoded per batch by [`McapFile::write_items`]:
/// 16 samples of a run are 128 messages, ≈ 45 KB of JSON.
const ITEMS_PER_BATCH: usize = 16;

/// Encoded batches waiting for the writer at most.
const BATCHES_IN_FLIGHT: usize = 4;

/// Messages encoded ahead of the writer ([`McapFile::write_items`]): their
/// bytes back to back and, per message, where it ends and its header.
#[derive(Default)]
pub(crate) struct Batch {
    bytes: Vec<u8>,
    msgs: Vec<Entry>,
}

/// One message of a [`Batch`].
struct Entry {
    channel: u16,
    sequence: u32,
    log_time: u64,
    /// End of its bytes in [`Batch::bytes`].
    end: usize,
}

impl Batch {
    fn clear(&mut self) {
        self.bytes.clear();
        self.msgs.clear();
    }

    /// Appends `msg` (its own JSON text) on `channel` at simulated time `t_s`.
    pub(crate) fn push<T: WriteJson>(&mut self, channel: u16, sequence: u32, t_s: f64, msg: &T) {
        self.push_with(channel, sequence, t_s, |out| msg.write_json(out));
    }

    /// Appends the message `encode` writes (in any encoding) on `channel`
    /// at simulated time `t_s`.
    pub(crate) fn push_with(
        &mut self,
        channel: u16,
        sequence: u32,
        t_s: f64,
        encode: impl FnOnce(&mut Vec<u8>),
    ) {
        encode(&mut self.bytes);
        self.msgs.push(Entry {
            channel,
            sequence,
            log_time: ns(t_s),
            end: self.bytes.len(),
        });
    }
}

/// The producing side of [`McapFile::pipeline`]: messages go into the
/// current batch, which goes to the writer every [`ITEMS_PER_BATCH`] items.
pub(crate) struct BatchSender {
    tx: std::sync::mpsc::SyncSender<Batch>,
    /// Batches the writer is done with.
    back: std::sync::mpsc::Receiver<Batch>,
    batch: Batch,
    items: usize,
    stopped: bool,
}

impl BatchSender {
    /// The batch being filled.
    pub(crate) fn batch(&mut self) -> &mut Batch {
        &mut self.batch
    }

    /// Ends an item (a sample's messages); every [`ITEMS_PER_BATCH`] items
    /// the batch goes to the writer.
    pub(crate) fn end_item(&mut self) {
        self.items += 1;
        if self.items >= ITEMS_PER_BATCH {
            self.send();
        }
    }

    /// True once the writer has stopped (it failed): what is sent now is
    /// dropped.
    pub(crate) fn stopped(&self) -> bool {
        self.stopped
    }

    fn send(&mut self) {
        self.items = 0;
        if self.stopped || self.batch.msgs.is_empty() {
            return;
        }
        let mut next = self.back.try_recv().unwrap_or_default();
        next.clear();
        let full = std::mem::replace(&mut self.batch, next);
        self.stopped = self.tx.send(full).is_err();
    }
}

/// An MCAP file being written (see [`write_atomically`]).
pub(crate) struct McapFile {
    w: Writer<Cursor<Vec<u8>>>,
    /// The target's path (errors name it).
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
        self.channel_as(schema, topic, "json")
    }

    /// Adds a schema of `encoding` (`jsonschema`, `ros2msg`); returns its id.
    pub(crate) fn schema_as(&mut self, name: &str, encoding: &str, data: &[u8]) -> Result<u16> {
        self.w
            .add_schema(name, encoding, data)
            .map_err(|e| self.mcap_err(e))
    }

    /// Adds a channel of `message_encoding` (`json`, `cdr`) on `topic`
    /// with schema `schema`; returns its id.
    pub(crate) fn channel_as(
        &mut self,
        schema: u16,
        topic: &str,
        message_encoding: &str,
    ) -> Result<u16> {
        self.w
            .add_channel(schema, topic, message_encoding, &self.none)
            .map_err(|e| self.mcap_err(e))
    }

    /// Writes the message `encode` writes on `channel` at simulated time
    /// `t_s`.
    pub(crate) fn encoded(
        &mut self,
        channel: u16,
        sequence: u32,
        t_s: f64,
        encode: impl FnOnce(&mut Vec<u8>),
    ) -> Result<()> {
        self.buf.clear();
        encode(&mut self.buf);
        self.write_buf(channel, sequence, t_s)
    }

    /// Writes `msg`, as JSON by serde, on `channel` at simulated time `t_s`.
    pub(crate) fn json<T: Serialize + ?Sized>(
        &mut self,
        channel: u16,
        sequence: u32,
        t_s: f64,
        msg: &T,
    ) -> Result<()> {
        self.buf.clear();
        if let Err(e) = serde_json::to_writer(&mut self.buf, msg) {
            return Err(Error::Log {
                path: self.path.clone(),
                reason: e.to_string(),
            });
        }
        self.write_buf(channel, sequence, t_s)
    }

    /// Writes the encoded message in the buffer on `channel` at simulated
    /// time `t_s`.
    fn write_buf(&mut self, channel: u16, sequence: u32, t_s: f64) -> Result<()> {
        let t = ns(t_s);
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
            .map_err(|e| mcap_error(&self.path, e))
    }

    /// Writes the messages of a [`Batch`], in order.
    fn write_batch(&mut self, b: &Batch) -> Result<()> {
        let mut start = 0;
        for m in &b.msgs {
            self.w
                .write_to_known_channel(
                    &MessageHeader {
                        channel_id: m.channel,
                        sequence: m.sequence,
                        log_time: m.log_time,
                        publish_time: m.log_time,
                    },
                    &b.bytes[start..m.end],
                )
                .map_err(|e| mcap_error(&self.path, e))?;
            start = m.end;
        }
        Ok(())
    }

    /// Writes the messages of `n` items (a run's samples) in order:
    /// `encode(k, batch)` appends item `k`'s messages to `batch`. With more
    /// than one core, a second thread encodes them ([`Self::pipeline`]).
    /// The file is the same byte for byte as when one thread does both.
    pub(crate) fn write_items(
        &mut self,
        n: usize,
        encode: impl Fn(usize, &mut Batch) + Sync,
    ) -> Result<()> {
        let two_cores = std::thread::available_parallelism().is_ok_and(|p| p.get() > 1);
        if !two_cores || n <= ITEMS_PER_BATCH {
            return self.write_items_here(n, &encode);
        }
        let encode = &encode;
        self.pipeline(|out| {
            for k in 0..n {
                if out.stopped() {
                    break;
                }
                encode(k, out.batch());
                out.end_item();
            }
        })
    }

    /// Runs `produce` on a second thread while this one writes the batches
    /// it sends (a run's messages, [`ITEMS_PER_BATCH`] samples a batch):
    /// encoding (and the simulation itself, for
    /// [`run_logged`](super::run::run_logged)) overlaps compressing and
    /// writing instead of adding to it (`BENCHMARKS.md`). Returns what
    /// `produce` returned once every batch is written. If the writer fails,
    /// it stops taking batches (`produce` sees [`BatchSender::stopped`]) and
    /// its error is returned once `produce` is done.
    pub(crate) fn pipeline<R: Send>(
        &mut self,
        produce: impl FnOnce(&mut BatchSender) -> R + Send,
    ) -> Result<R> {
        std::thread::scope(|scope| {
            let (tx, rx) = std::sync::mpsc::sync_channel::<Batch>(BATCHES_IN_FLIGHT);
            // Written batches go back to the producer for reuse.
            let (back_tx, back_rx) = std::sync::mpsc::channel::<Batch>();
            let producer = std::thread::Builder::new()
                .name("sph-log-encode".to_string())
                .spawn_scoped(scope, move || {
                    let mut out = BatchSender {
                        tx,
                        back: back_rx,
                        batch: Batch::default(),
                        items: 0,
                        stopped: false,
                    };
                    let r = produce(&mut out);
                    out.send();
                    r
                })
                .map_err(|e| Error::io(&self.path, e))?;
            let written = (move || {
                for b in rx {
                    self.write_batch(&b)?;
                    let _ = back_tx.send(b);
                }
                Ok(())
            })();
            let r = producer
                .join()
                .unwrap_or_else(|panic| std::panic::resume_unwind(panic));
            written.map(|()| r)
        })
    }

    /// [`Self::write_items`] in this thread alone.
    fn write_items_here(&mut self, n: usize, encode: &impl Fn(usize, &mut Batch)) -> Result<()> {
        let mut b = Batch::default();
        for k1 in (0..n).step_by(ITEMS_PER_BATCH) {
            b.clear();
            for k in k1..(k1 + ITEMS_PER_BATCH).min(n) {
                encode(k, &mut b);
            }
            self.write_batch(&b)?;
        }
        Ok(())
    }

    /// Writes a metadata record (the crate's writer closes the chunk being
    /// built first).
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
/// over `path`. On any error — a full disk included, as [`Error::Io`]
/// naming `path` — the temporary file is removed and `path` is untouched.
pub(crate) fn write_atomically(
    path: &Path,
    body: impl FnOnce(&mut McapFile) -> Result<()>,
) -> Result<()> {
    write_profiled(path, "", body)
}

/// [`write_atomically`] with the header's `profile` (`ros2` for a log of
/// CDR messages: ROS 2 readers check it).
pub(crate) fn write_profiled(
    path: &Path,
    profile: &str,
    body: impl FnOnce(&mut McapFile) -> Result<()>,
) -> Result<()> {
    let tmp = temp_path(path)?;
    let result = write_to(&tmp, path, profile, body)
        .and_then(|()| std::fs::rename(&tmp, path).map_err(|e| Error::io(path, e)));
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// The temporary name `path` is written under: `.<name>.partial-<pid>` in
/// the same directory.
pub(crate) fn temp_path(path: &Path) -> Result<PathBuf> {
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
    Ok(dir.join(format!(".{file_name}.partial-{}", std::process::id())))
}

fn write_to(
    tmp: &Path,
    path: &Path,
    profile: &str,
    body: impl FnOnce(&mut McapFile) -> Result<()>,
) -> Result<()> {
    let file = File::create(tmp).map_err(|e| Error::io(path, e))?;
    let w = WriteOptions::new()
        .compression(Some(Compression::Zstd))
        .compression_level(ZSTD_LEVEL)
        .compression_threads(0)
        .chunk_size(Some(CHUNK_SIZE))
        .profile(profile)
        .library(format!("sph-sim {}", env!("CARGO_PKG_VERSION")))
        .create(Cursor::new(Vec::with_capacity(FILE_CAPACITY)))
        .map_err(|source| mcap_error(path, source))?;
    let mut f = McapFile {
        w,
        path: path.to_path_buf(),
        none: BTreeMap::new(),
        buf: Vec::with_capacity(1024),
    };
    body(&mut f)?;
    f.w.finish().map_err(|e| f.mcap_err(e))?;
    // The whole file, built in memory, in one write.
    let bytes = f.w.into_inner().into_inner();
    let mut file = file;
    file.write_all(&bytes).map_err(|e| Error::io(path, e))?;
    // The data (and the size, which fdatasync includes) before the rename.
    file.sync_data().map_err(|e| Error::io(path, e))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch_dir(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("sph-sim-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn a_failed_write_leaves_nothing() {
        let dir = scratch_dir("atomic");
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

    /// The file through the `mcap` crate's indexed reader: summary,
    /// statistics, every chunk index and message index pointing at the
    /// message it names (a sample of them), metadata by its index; chunks split at
    /// [`CHUNK_SIZE`] and around metadata.
    #[test]
    fn the_summary_and_indexes_find_every_message() {
        let dir = scratch_dir("indexed");
        let path = dir.join("y.mcap");
        let n = 6000u32;
        let (mut a, mut b) = (0, 0);
        write_atomically(&path, |f| {
            let s = f.schema("sph.T", br#"{"type":"object"}"#)?;
            a = f.channel(s, "/a")?;
            b = f.channel(s, "/b")?;
            let pad = "p".repeat(200);
            for k in 0..n {
                let t = 0.01 * f64::from(k);
                f.json(a, k, t, &serde_json::json!({"k": k, "pad": pad}))?;
                if k % 2 == 0 {
                    f.json(b, k / 2, t, &serde_json::json!({"k": k}))?;
                }
                if k == 10 {
                    let mut m = BTreeMap::new();
                    m.insert("key".to_string(), "value".to_string());
                    f.metadata("meta", m)?;
                }
            }
            Ok(())
        })
        .unwrap();
        let bytes = std::fs::read(&path).unwrap();
        let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
        let stats = summary.stats.as_ref().unwrap();
        assert_eq!(stats.message_count, u64::from(n + n / 2));
        assert_eq!(stats.channel_message_counts[&a], u64::from(n));
        assert_eq!(stats.channel_message_counts[&b], u64::from(n / 2));
        assert_eq!(stats.message_end_time, 10_000_000 * u64::from(n - 1));
        assert_eq!(summary.channels.len(), 2);
        assert_eq!(summary.schemas.len(), 1);
        // 1.4 MB of messages: a chunk before the metadata, then two.
        assert!(
            summary.chunk_indexes.len() >= 3,
            "{}",
            summary.chunk_indexes.len()
        );
        let mut seen = 0;
        for ci in &summary.chunk_indexes {
            assert_eq!(ci.compression, "zstd");
            let indexes = summary.read_message_indexes(&bytes, ci).unwrap();
            for (channel, entries) in indexes {
                assert!(entries.windows(2).all(|w| w[0].log_time <= w[1].log_time));
                for (j, e) in entries.iter().enumerate() {
                    seen += 1;
                    // Seeking decompresses the chunk: a sample of them.
                    if j % 250 != 0 && j + 1 != entries.len() {
                        continue;
                    }
                    let m = summary.seek_message(&bytes, ci, e).unwrap();
                    assert_eq!(m.channel.id, channel.id);
                    assert_eq!(m.log_time, e.log_time);
                    let v: serde_json::Value = serde_json::from_slice(&m.data).unwrap();
                    let k = v["k"].as_u64().unwrap();
                    assert_eq!(m.log_time, 10_000_000 * k);
                }
            }
        }
        assert_eq!(seen, n + n / 2);
        assert_eq!(summary.metadata_indexes.len(), 1);
        let md = mcap::read::metadata(&bytes, &summary.metadata_indexes[0]).unwrap();
        assert_eq!(md.metadata["key"], "value");
        // The linear reader, CRCs checked, sees them in order.
        let times: Vec<u64> = mcap::MessageStream::new(&bytes)
            .unwrap()
            .map(|m| m.unwrap().log_time)
            .collect();
        assert_eq!(times.len() as u32, n + n / 2);
        assert!(times.windows(2).all(|w| w[0] <= w[1]));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// A test message: `{"k":k,"x":x}`.
    struct K(u32, f64);

    impl WriteJson for K {
        fn write_json(&self, out: &mut Vec<u8>) {
            super::super::json::Obj::new(out)
                .int("k", i64::from(self.0))
                .num("x", self.1)
                .end();
        }
    }

    /// `n` items of two messages each through [`McapFile::write_items`]
    /// (`threaded`) or [`McapFile::write_items_here`].
    fn write_k(path: &Path, n: usize, threaded: bool) -> Result<()> {
        write_atomically(path, |f| {
            let s = f.schema("t", b"{}")?;
            let (a, b) = (f.channel(s, "/a")?, f.channel(s, "/b")?);
            let encode = |k: usize, batch: &mut Batch| {
                let t = 0.025 * k as f64;
                batch.push(a, k as u32, t, &K(k as u32, 1.0 / (k as f64 + 3.0)));
                batch.push(b, k as u32, t, &K(k as u32, -t));
            };
            if threaded {
                f.write_items(n, encode)
            } else {
                f.write_items_here(n, &encode)
            }
        })
    }

    /// The encoding thread changes no byte of the file: the same file as
    /// one thread writes, every message in order with its own text.
    #[test]
    fn the_second_thread_writes_the_same_file() {
        let dir = scratch_dir("pipelined");
        let n = 20 * ITEMS_PER_BATCH + 5; // several batches in flight, a partial last one
        let (p1, p2) = (dir.join("one.mcap"), dir.join("two.mcap"));
        write_k(&p1, n, false).unwrap();
        write_k(&p2, n, true).unwrap();
        let (b1, b2) = (std::fs::read(&p1).unwrap(), std::fs::read(&p2).unwrap());
        assert!(b1 == b2, "the files differ");
        let msgs: Vec<(u64, Vec<u8>)> = mcap::MessageStream::new(&b2)
            .unwrap()
            .map(|m| {
                let m = m.unwrap();
                (m.log_time, m.data.to_vec())
            })
            .collect();
        assert_eq!(msgs.len(), 2 * n);
        for (j, (t, data)) in msgs.iter().enumerate() {
            let k = j / 2;
            assert_eq!(*t, ns(0.025 * k as f64));
            let x = if j % 2 == 0 {
                1.0 / (k as f64 + 3.0)
            } else {
                -0.025 * k as f64
            };
            let want = serde_json::json!({"k": k, "x": x});
            let got: serde_json::Value = serde_json::from_slice(data).unwrap();
            assert_eq!(got, want);
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// A producer that fails after some batches (a simulation that fails
    /// mid-run): its error comes back, and no file is left.
    #[test]
    fn a_producer_failing_midway_leaves_nothing() {
        let dir = scratch_dir("midway");
        let path = dir.join("m.mcap");
        let e = write_atomically(&path, |f| {
            let s = f.schema("t", b"{}")?;
            let c = f.channel(s, "/t")?;
            f.pipeline(|out| {
                for k in 0..10 * ITEMS_PER_BATCH {
                    out.batch().push(c, k as u32, k as f64, &K(k as u32, 0.5));
                    out.end_item();
                }
                Err(Error::key("k", "failed midway"))
            })?
        })
        .unwrap_err();
        assert_eq!(e.to_string(), "k: failed midway");
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// The writer failing midway (a message on a channel it does not
    /// know): the producer sees it stop, and its error comes back.
    #[test]
    fn a_writer_failing_midway_stops_the_producer() {
        let dir = scratch_dir("writer-fails");
        let path = dir.join("w.mcap");
        let saw_stop = std::sync::atomic::AtomicBool::new(false);
        let e = write_atomically(&path, |f| {
            let s = f.schema("t", b"{}")?;
            let c = f.channel(s, "/t")?;
            f.pipeline(|out| {
                for k in 0..1000 * ITEMS_PER_BATCH {
                    if out.stopped() {
                        saw_stop.store(true, std::sync::atomic::Ordering::Relaxed);
                        return;
                    }
                    let channel = if k == 3 * ITEMS_PER_BATCH { 999 } else { c };
                    out.batch()
                        .push(channel, k as u32, k as f64, &K(k as u32, 0.5));
                    out.end_item();
                }
            })
        })
        .unwrap_err();
        assert!(matches!(e, Error::Mcap { .. }), "{e:?}");
        assert!(
            saw_stop.into_inner(),
            "the producer did not see the writer stop"
        );
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// A full disk: the temporary name is a link to `/dev/full`, so every
    /// write fails with ENOSPC once the buffer is flushed. The error is
    /// the typed I/O error naming the target; neither the target nor the
    /// temporary file exists afterwards, and a file already at the target
    /// is left as it was.
    #[cfg(unix)]
    #[test]
    fn a_full_disk_is_an_io_error_naming_the_file_and_leaves_nothing() {
        if !Path::new("/dev/full").exists() {
            return;
        }
        let dir = scratch_dir("full");
        for old in [None, Some(&b"the previous log"[..])] {
            let path = dir.join("z.mcap");
            if let Some(old) = old {
                std::fs::write(&path, old).unwrap();
            }
            let tmp = temp_path(&path).unwrap();
            std::os::unix::fs::symlink("/dev/full", &tmp).unwrap();
            let e = write_atomically(&path, |f| {
                let s = f.schema("t", b"{}")?;
                let c = f.channel(s, "/t")?;
                for k in 0..100_000u32 {
                    f.json(c, k, f64::from(k), &serde_json::json!({"k": k}))?;
                }
                Ok(())
            })
            .unwrap_err();
            check(&path, &tmp, old, e);
            // The same through the encoding thread: the writer's error
            // stops the encoder and comes back as the same typed error.
            let tmp = temp_path(&path).unwrap();
            std::os::unix::fs::symlink("/dev/full", &tmp).unwrap();
            let e = write_k(&path, 50_000, true).unwrap_err();
            check(&path, &tmp, old, e);
            let _ = std::fs::remove_file(&path);
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// The checks of a write to a full disk (see the test above).
    #[cfg(unix)]
    fn check(path: &Path, tmp: &Path, old: Option<&[u8]>, e: Error) {
        match &e {
            Error::Io { path: p, source } => {
                assert_eq!(p, path);
                assert_eq!(source.raw_os_error(), Some(28), "{source}"); // ENOSPC
            }
            other => panic!("not an I/O error: {other:?}"),
        }
        assert!(e.to_string().contains("z.mcap"), "{e}");
        assert!(std::fs::symlink_metadata(tmp).is_err(), "temporary left");
        match old {
            None => assert!(!path.exists()),
            Some(old) => assert_eq!(std::fs::read(path).unwrap(), old),
        }
    }
}
