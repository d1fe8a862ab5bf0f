//! The one MCAP writer every sph log goes through: JSON messages with
//! JSON-Schema schemas, zstd chunks, log time = simulated time; written
//! under a temporary name in the target's directory and renamed only after
//! the footer is written and synced, so a failed write leaves no file that
//! looks complete (and no temporary file either).
//!
//! **Encoding.** Each message is a typed value (`serde::Serialize`, derived
//! or written out field by field, never a `serde_json::Value` tree)
//! serialised by serde_json straight into the chunk being built: no
//! allocation and no copy per message. JSON rather than protobuf: the
//! files stay what they were (every reader — the Python `mcap` package with
//! plain `json.loads`, the Foxglove layout, [`read_log`](super::read_log) —
//! keeps working without compiled schemas), and with the typed writer the
//! encoding is no longer the larger part of a logged run (`BENCHMARKS.md`).
//!
//! **The records** follow the MCAP specification (version 0): header; the
//! data section of chunks, each followed by its message indexes, schema and
//! channel records inside the chunk before the first message that uses
//! them, metadata records between chunks; the summary section (schemas,
//! channels, statistics, metadata and chunk indexes) with its summary
//! offsets; the footer. The CRCs of every chunk, the data section and the
//! summary are written. The records are laid out here rather than by the
//! `mcap` crate's writer: that writer feeds every field of every record to
//! the compressor as a separate small write (seven per message), which cost
//! more than compressing; here a chunk is built uncompressed in memory and
//! compressed once, by zstd level 1 (a reused context, in the calling
//! thread). The `mcap` crate reads the files back (the tests and
//! [`read_log`](super::read_log)).

use std::collections::BTreeMap;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use serde::Serialize;

use super::json::WriteJson;
use crate::error::{Error, Result};

/// zstd level of the chunks (see the module docs).
const ZSTD_LEVEL: i32 = 1;

/// A chunk is closed once its uncompressed records reach this size, bytes.
const CHUNK_SIZE: usize = 1 << 20;

/// The MCAP magic, at both ends of the file.
const MAGIC: &[u8; 8] = b"\x89MCAP0\r\n";

/// Record opcodes (MCAP specification).
mod op {
    pub const HEADER: u8 = 0x01;
    pub const FOOTER: u8 = 0x02;
    pub const SCHEMA: u8 = 0x03;
    pub const CHANNEL: u8 = 0x04;
    pub const MESSAGE: u8 = 0x05;
    pub const CHUNK: u8 = 0x06;
    pub const MESSAGE_INDEX: u8 = 0x07;
    pub const CHUNK_INDEX: u8 = 0x08;
    pub const STATISTICS: u8 = 0x0B;
    pub const METADATA: u8 = 0x0C;
    pub const METADATA_INDEX: u8 = 0x0D;
    pub const SUMMARY_OFFSET: u8 = 0x0E;
    pub const DATA_END: u8 = 0x0F;
}

/// Little-endian record fields appended to a byte buffer.
trait Put {
    fn u8(&mut self, x: u8);
    fn u16(&mut self, x: u16);
    fn u32(&mut self, x: u32);
    fn u64(&mut self, x: u64);
    /// A `uint32` length-prefixed string (or byte array).
    fn str(&mut self, s: &[u8]);
    /// A record: opcode, `uint64` length, then what `body` appends.
    fn record(&mut self, opcode: u8, body: impl FnOnce(&mut Vec<u8>));
    /// A `uint32` byte-length-prefixed map or array.
    fn prefixed32(&mut self, body: impl FnOnce(&mut Vec<u8>));
}

impl Put for Vec<u8> {
    fn u8(&mut self, x: u8) {
        self.push(x);
    }
    fn u16(&mut self, x: u16) {
        self.extend_from_slice(&x.to_le_bytes());
    }
    fn u32(&mut self, x: u32) {
        self.extend_from_slice(&x.to_le_bytes());
    }
    fn u64(&mut self, x: u64) {
        self.extend_from_slice(&x.to_le_bytes());
    }
    fn str(&mut self, s: &[u8]) {
        self.u32(s.len() as u32);
        self.extend_from_slice(s);
    }
    fn record(&mut self, opcode: u8, body: impl FnOnce(&mut Vec<u8>)) {
        self.push(opcode);
        let at = self.len();
        self.u64(0);
        body(self);
        let len = (self.len() - at - 8) as u64;
        self[at..at + 8].copy_from_slice(&len.to_le_bytes());
    }
    fn prefixed32(&mut self, body: impl FnOnce(&mut Vec<u8>)) {
        let at = self.len();
        self.u32(0);
        body(self);
        let len = (self.len() - at - 4) as u32;
        self[at..at + 4].copy_from_slice(&len.to_le_bytes());
    }
}

/// A `map<string, string>` field.
fn put_map(out: &mut Vec<u8>, map: &BTreeMap<String, String>) {
    out.prefixed32(|o| {
        for (k, v) in map {
            o.str(k.as_bytes());
            o.str(v.as_bytes());
        }
    });
}

/// Simulated time `t_s` as MCAP log time, ns (negative clamps to 0).
pub(crate) fn ns(t_s: f64) -> u64 {
    (t_s * 1e9).round().max(0.0) as u64
}

/// The chunk being built.
struct Chunk {
    /// Its records, uncompressed.
    records: Vec<u8>,
    /// Log time range of its messages, ns.
    start_ns: u64,
    end_ns: u64,
    /// Whether it holds a message yet.
    has_messages: bool,
    /// Per channel id, (log time, offset in `records`) of each message.
    index: Vec<Vec<(u64, u64)>>,
    /// The compressed records, reused.
    compressed: Vec<u8>,
}

/// An MCAP file being written (see [`write_atomically`]).
pub(crate) struct McapFile {
    out: BufWriter<File>,
    /// The target's path (errors name it).
    path: PathBuf,
    /// Bytes written so far.
    pos: u64,
    /// CRC of the data section so far.
    data_crc: crc32fast::Hasher,
    chunk: Chunk,
    zstd: zstd::bulk::Compressor<'static>,
    /// Schema and channel records, for the summary.
    schemas: Vec<u8>,
    channels: Vec<u8>,
    schema_count: u16,
    /// Per channel id: its message count.
    channel_messages: Vec<u64>,
    chunk_indexes: Vec<u8>,
    chunk_count: u32,
    metadata_indexes: Vec<u8>,
    metadata_count: u32,
    message_count: u64,
    time_range_ns: Option<(u64, u64)>,
    /// A scratch record buffer.
    scratch: Vec<u8>,
}

impl McapFile {
    fn io_err(&self, e: std::io::Error) -> Error {
        Error::io(&self.path, e)
    }

    /// Appends `bytes` to the file (data section).
    fn emit_data(&mut self, bytes: &[u8]) -> Result<()> {
        self.data_crc.update(bytes);
        self.out
            .write_all(bytes)
            .map_err(|e| Error::io(&self.path, e))?;
        self.pos += bytes.len() as u64;
        Ok(())
    }

    /// Adds a JSON-Schema schema; returns its id.
    pub(crate) fn schema(&mut self, name: &str, json_schema: &[u8]) -> Result<u16> {
        self.schema_count += 1;
        let id = self.schema_count;
        let mut rec = std::mem::take(&mut self.scratch);
        rec.clear();
        rec.record(op::SCHEMA, |o| {
            o.u16(id);
            o.str(name.as_bytes());
            o.str(b"jsonschema");
            o.str(json_schema);
        });
        self.chunk.records.extend_from_slice(&rec);
        self.schemas.extend_from_slice(&rec);
        self.scratch = rec;
        Ok(id)
    }

    /// Adds a JSON channel on `topic` with schema `schema`; returns its id.
    pub(crate) fn channel(&mut self, schema: u16, topic: &str) -> Result<u16> {
        let id = u16::try_from(self.channel_messages.len()).map_err(|_| Error::Log {
            path: self.path.clone(),
            reason: "more than 65,535 channels".to_string(),
        })?;
        self.channel_messages.push(0);
        self.chunk.index.push(Vec::new());
        let mut rec = std::mem::take(&mut self.scratch);
        rec.clear();
        rec.record(op::CHANNEL, |o| {
            o.u16(id);
            o.u16(schema);
            o.str(topic.as_bytes());
            o.str(b"json");
            put_map(o, &BTreeMap::new());
        });
        self.chunk.records.extend_from_slice(&rec);
        self.channels.extend_from_slice(&rec);
        self.scratch = rec;
        Ok(id)
    }

    /// Writes `msg`, as JSON by serde, on `channel` at simulated time `t_s`.
    pub(crate) fn json<T: Serialize + ?Sized>(
        &mut self,
        channel: u16,
        sequence: u32,
        t_s: f64,
        msg: &T,
    ) -> Result<()> {
        self.message(channel, sequence, t_s, |out| {
            serde_json::to_writer(out, msg)
        })
    }

    /// Writes `msg` (its own JSON text) on `channel` at simulated time `t_s`.
    pub(crate) fn json_fast<T: WriteJson>(
        &mut self,
        channel: u16,
        sequence: u32,
        t_s: f64,
        msg: &T,
    ) -> Result<()> {
        self.message(channel, sequence, t_s, |out| {
            msg.write_json(out);
            Ok(())
        })
    }

    /// Writes a message record whose data `data` appends, on `channel` at
    /// simulated time `t_s`.
    fn message(
        &mut self,
        channel: u16,
        sequence: u32,
        t_s: f64,
        data: impl FnOnce(&mut Vec<u8>) -> serde_json::Result<()>,
    ) -> Result<()> {
        let t = ns(t_s);
        let Some(count) = self.channel_messages.get_mut(usize::from(channel)) else {
            return Err(Error::Log {
                path: self.path.clone(),
                reason: format!("message on unknown channel {channel}"),
            });
        };
        *count += 1;
        let c = &mut self.chunk;
        let at = c.records.len();
        c.records.push(op::MESSAGE);
        c.records.u64(0);
        c.records.u16(channel);
        c.records.u32(sequence);
        c.records.u64(t);
        c.records.u64(t);
        if let Err(e) = data(&mut c.records) {
            c.records.truncate(at);
            return Err(Error::Log {
                path: self.path.clone(),
                reason: e.to_string(),
            });
        }
        let len = (c.records.len() - at - 9) as u64;
        c.records[at + 1..at + 9].copy_from_slice(&len.to_le_bytes());
        if c.has_messages {
            c.start_ns = c.start_ns.min(t);
            c.end_ns = c.end_ns.max(t);
        } else {
            (c.start_ns, c.end_ns, c.has_messages) = (t, t, true);
        }
        c.index[usize::from(channel)].push((t, at as u64));
        self.message_count += 1;
        self.time_range_ns = Some(match self.time_range_ns {
            None => (t, t),
            Some((a, b)) => (a.min(t), b.max(t)),
        });
        if c.records.len() >= CHUNK_SIZE {
            self.finish_chunk()?;
        }
        Ok(())
    }

    /// Compresses and writes the chunk being built (if it holds anything),
    /// then its message indexes.
    fn finish_chunk(&mut self) -> Result<()> {
        if self.chunk.records.is_empty() {
            return Ok(());
        }
        let mut c = std::mem::replace(
            &mut self.chunk,
            Chunk {
                records: Vec::new(),
                start_ns: 0,
                end_ns: 0,
                has_messages: false,
                index: Vec::new(),
                compressed: Vec::new(),
            },
        );
        let crc = crc32fast::hash(&c.records);
        c.compressed.clear();
        c.compressed
            .reserve(zstd::zstd_safe::compress_bound(c.records.len()));
        self.zstd
            .compress_to_buffer(&c.records, &mut c.compressed)
            .map_err(|e| self.io_err(e))?;
        let (start, end) = if c.has_messages {
            (c.start_ns, c.end_ns)
        } else {
            (0, 0)
        };
        let chunk_start = self.pos;
        let mut rec = std::mem::take(&mut self.scratch);
        rec.clear();
        rec.record(op::CHUNK, |o| {
            o.u64(start);
            o.u64(end);
            o.u64(c.records.len() as u64);
            o.u32(crc);
            o.str(b"zstd");
            o.u64(c.compressed.len() as u64);
            o.extend_from_slice(&c.compressed);
        });
        let chunk_len = rec.len() as u64;
        self.emit_data(&rec)?;
        // The message indexes, one record per channel with messages.
        let index_start = self.pos;
        let mut offsets = Vec::new();
        rec.clear();
        for (ch, entries) in c.index.iter().enumerate() {
            if entries.is_empty() {
                continue;
            }
            let ch = ch as u16;
            offsets.push((ch, index_start + rec.len() as u64));
            rec.record(op::MESSAGE_INDEX, |o| {
                o.u16(ch);
                o.prefixed32(|o| {
                    for (t, off) in entries {
                        o.u64(*t);
                        o.u64(*off);
                    }
                });
            });
        }
        let index_len = rec.len() as u64;
        self.emit_data(&rec)?;
        self.scratch = rec;
        self.chunk_indexes.record(op::CHUNK_INDEX, |o| {
            o.u64(start);
            o.u64(end);
            o.u64(chunk_start);
            o.u64(chunk_len);
            o.prefixed32(|o| {
                for (ch, off) in &offsets {
                    o.u16(*ch);
                    o.u64(*off);
                }
            });
            o.u64(index_len);
            o.str(b"zstd");
            o.u64(c.compressed.len() as u64);
            o.u64(c.records.len() as u64);
        });
        self.chunk_count += 1;
        // Reuse the buffers for the next chunk.
        c.records.clear();
        c.has_messages = false;
        for v in &mut c.index {
            v.clear();
        }
        self.chunk = c;
        Ok(())
    }

    /// Writes a metadata record (between chunks: the chunk being built is
    /// written first).
    pub(crate) fn metadata(
        &mut self,
        name: &str,
        metadata: BTreeMap<String, String>,
    ) -> Result<()> {
        self.finish_chunk()?;
        let offset = self.pos;
        let mut rec = std::mem::take(&mut self.scratch);
        rec.clear();
        rec.record(op::METADATA, |o| {
            o.str(name.as_bytes());
            put_map(o, &metadata);
        });
        let len = rec.len() as u64;
        self.emit_data(&rec)?;
        self.scratch = rec;
        self.metadata_indexes.record(op::METADATA_INDEX, |o| {
            o.u64(offset);
            o.u64(len);
            o.str(name.as_bytes());
        });
        self.metadata_count += 1;
        Ok(())
    }

    /// `v` as JSON text, or a log error naming this file.
    pub(crate) fn to_json<T: serde::Serialize>(&self, v: &T) -> Result<String> {
        serde_json::to_string(v).map_err(|e| Error::Log {
            path: self.path.clone(),
            reason: e.to_string(),
        })
    }

    /// Writes the last chunk, the data end, the summary section, its
    /// offsets and the footer; returns the file.
    fn finish(mut self) -> Result<File> {
        self.finish_chunk()?;
        let mut rec = Vec::new();
        let crc = self.data_crc.clone().finalize();
        rec.record(op::DATA_END, |o| o.u32(crc));
        self.emit_data(&rec)?;
        // Summary: the groups, then their offsets, then the footer.
        let summary_start = self.pos;
        let mut s = Vec::new();
        let mut groups = Vec::new();
        let (t0, t1) = self.time_range_ns.unwrap_or((0, 0));
        let stats = {
            let mut v = Vec::new();
            v.record(op::STATISTICS, |o| {
                o.u64(self.message_count);
                o.u16(self.schema_count);
                o.u32(self.channel_messages.len() as u32);
                o.u32(0);
                o.u32(self.metadata_count);
                o.u32(self.chunk_count);
                o.u64(t0);
                o.u64(t1);
                o.prefixed32(|o| {
                    for (ch, n) in self.channel_messages.iter().enumerate() {
                        o.u16(ch as u16);
                        o.u64(*n);
                    }
                });
            });
            v
        };
        for (opcode, group) in [
            (op::SCHEMA, &self.schemas),
            (op::CHANNEL, &self.channels),
            (op::STATISTICS, &stats),
            (op::METADATA_INDEX, &self.metadata_indexes),
            (op::CHUNK_INDEX, &self.chunk_indexes),
        ] {
            if !group.is_empty() {
                groups.push((opcode, summary_start + s.len() as u64, group.len() as u64));
                s.extend_from_slice(group);
            }
        }
        let offsets_start = summary_start + s.len() as u64;
        for (opcode, start, len) in groups {
            s.record(op::SUMMARY_OFFSET, |o| {
                o.u8(opcode);
                o.u64(start);
                o.u64(len);
            });
        }
        // Footer: its CRC covers the summary through `summary_offset_start`.
        s.push(op::FOOTER);
        s.u64(8 + 8 + 4);
        s.u64(summary_start);
        s.u64(offsets_start);
        let crc = crc32fast::hash(&s);
        s.u32(crc);
        s.extend_from_slice(MAGIC);
        self.out.write_all(&s).map_err(|e| self.io_err(e))?;
        let path = self.path;
        self.out
            .into_inner()
            .map_err(|e| Error::io(&path, e.into_error()))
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
    let tmp = temp_path(path)?;
    let result = write_to(&tmp, path, body)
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

fn write_to(tmp: &Path, path: &Path, body: impl FnOnce(&mut McapFile) -> Result<()>) -> Result<()> {
    let file = File::create(tmp).map_err(|e| Error::io(path, e))?;
    let zstd = zstd::bulk::Compressor::new(ZSTD_LEVEL).map_err(|e| Error::io(path, e))?;
    let mut f = McapFile {
        out: BufWriter::with_capacity(1 << 16, file),
        path: path.to_path_buf(),
        pos: 0,
        data_crc: crc32fast::Hasher::new(),
        chunk: Chunk {
            records: Vec::with_capacity(CHUNK_SIZE + (64 << 10)),
            start_ns: 0,
            end_ns: 0,
            has_messages: false,
            index: Vec::new(),
            compressed: Vec::new(),
        },
        zstd,
        schemas: Vec::new(),
        channels: Vec::new(),
        schema_count: 0,
        channel_messages: Vec::new(),
        chunk_indexes: Vec::new(),
        chunk_count: 0,
        metadata_indexes: Vec::new(),
        metadata_count: 0,
        message_count: 0,
        time_range_ns: None,
        scratch: Vec::new(),
    };
    let mut header = MAGIC.to_vec();
    header.record(op::HEADER, |o| {
        o.str(b"");
        o.str(format!("sph-sim {}", env!("CARGO_PKG_VERSION")).as_bytes());
    });
    f.emit_data(&header)?;
    body(&mut f)?;
    let file = f.finish()?;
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
        write_atomically(&path, |f| {
            let s = f.schema("sph.T", br#"{"type":"object"}"#)?;
            let a = f.channel(s, "/a")?;
            let b = f.channel(s, "/b")?;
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
        assert_eq!(stats.channel_message_counts[&0], u64::from(n));
        assert_eq!(stats.channel_message_counts[&1], u64::from(n / 2));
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
            match &e {
                Error::Io { path: p, source } => {
                    assert_eq!(p, &path);
                    assert_eq!(source.raw_os_error(), Some(28), "{source}"); // ENOSPC
                }
                other => panic!("not an I/O error: {other:?}"),
            }
            assert!(e.to_string().contains("z.mcap"), "{e}");
            assert!(std::fs::symlink_metadata(&tmp).is_err(), "temporary left");
            match old {
                None => assert!(!path.exists()),
                Some(old) => assert_eq!(std::fs::read(&path).unwrap(), old),
            }
            let _ = std::fs::remove_file(&path);
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
