//! Reading an sph MCAP log back: every run (from its metadata) and every
//! channel as numeric arrays; a run's [`Series`] and metrics rebuilt.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde_json::Value;

use super::cdr::Definitions;
use super::run::RUN_METADATA;
use crate::error::{Error, Result};
use crate::metrics::{self, Metrics};
use crate::names::{Run, WHEEL_NAMES};
use crate::scenario::Scenario;
use crate::series::{Series, CHASSIS_FIELDS, MOTOR_FIELDS};

fn mcap_err(path: &Path) -> impl Fn(mcap::McapError) -> Error + '_ {
    move |source| Error::Mcap {
        path: path.to_path_buf(),
        source,
    }
}

/// One channel read back: every numeric leaf of its messages (JSON, or
/// CDR decoded by the channel's `ros2msg` schema) as an array (nested keys
/// joined by `.`, e.g. `pose.position.x`; array elements as `position.0`,
/// `position.1`, ...; booleans 0/1; strings skipped; a missing value is
/// NaN).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Channel {
    /// Topic.
    pub topic: String,
    /// Schema name.
    pub schema: String,
    /// Log time of each message, s.
    pub log_time_s: Vec<f64>,
    /// Numeric fields, one value per message.
    pub fields: BTreeMap<String, Vec<f64>>,
}

impl Channel {
    /// Number of messages.
    pub fn len(&self) -> usize {
        self.log_time_s.len()
    }

    /// True if the channel has no message.
    pub fn is_empty(&self) -> bool {
        self.log_time_s.is_empty()
    }

    /// A field, or an error naming it.
    pub fn field(&self, name: &str) -> Result<&Vec<f64>> {
        self.fields.get(name).ok_or_else(|| Error::Log {
            path: PathBuf::from(&self.topic),
            reason: format!("no field `{name}`"),
        })
    }
}

/// One run in a log.
#[derive(Debug, Clone, PartialEq)]
pub struct LoggedRun {
    /// What drove the run (its name, the scheme's or `open-loop`, is the
    /// metadata's `scheme`).
    pub scheme: Run,
    /// Topic prefix (`/<scheme>`).
    pub prefix: String,
    /// The scenario as run.
    pub scenario: Scenario,
    /// The same, as the TOML text stored in the file.
    pub scenario_toml: String,
    /// The metrics the writer computed (stored in the metadata).
    pub stored_metrics: Metrics,
    /// This run's channels, keyed by topic.
    pub channels: BTreeMap<String, Channel>,
}

impl LoggedRun {
    /// A channel by its topic suffix (`motor/fl`, `chassis/state`, ...).
    pub fn channel(&self, suffix: &str) -> Result<&Channel> {
        let topic = format!("{}/{suffix}", self.prefix);
        self.channels.get(&topic).ok_or_else(|| Error::Log {
            path: PathBuf::from(&topic),
            reason: "missing channel".to_string(),
        })
    }

    /// The run's [`Series`], rebuilt from its channels.
    pub fn series(&self) -> Result<Series> {
        let mut s = Series::default();
        let fl = self.channel("motor/fl")?;
        s.time_s = fl.field("t_s")?.clone();
        for (i, w) in WHEEL_NAMES.iter().enumerate() {
            let ch = self.channel(&format!("motor/{w}"))?;
            for (name, dst) in MOTOR_FIELDS.iter().zip(s.motors[i].fields_mut()) {
                *dst = ch.field(name)?.clone();
            }
        }
        let st = self.channel("chassis/state")?;
        let vel = self.channel("chassis/velocity")?;
        for (name, dst) in CHASSIS_FIELDS.iter().zip(s.chassis.fields_mut()) {
            // A `ros2` log's state message holds the velocities too.
            let ch = if st.fields.contains_key(*name) {
                st
            } else if name.starts_with('v') || name.starts_with("yaw_rate") {
                vel
            } else {
                st
            };
            *dst = ch.field(name)?.clone();
        }
        s.check()?;
        Ok(s)
    }

    /// The metrics recomputed from the logged signals and the stored scenario.
    pub fn metrics(&self) -> Result<Metrics> {
        metrics::compute(&self.scenario, self.scheme, &self.series()?)
    }
}

/// A log read back.
#[derive(Debug, Clone, PartialEq)]
pub struct Log {
    /// The runs, in the order written.
    pub runs: Vec<LoggedRun>,
    /// Channels outside any run (`/tf`).
    pub other_channels: BTreeMap<String, Channel>,
}

impl Log {
    /// The run of `scheme`.
    pub fn run(&self, scheme: Run) -> Option<&LoggedRun> {
        self.runs.iter().find(|r| r.scheme == scheme)
    }
}

fn flatten(prefix: &str, v: &Value, out: &mut Vec<(String, f64)>) {
    let key = |k: &str| {
        if prefix.is_empty() {
            k.to_string()
        } else {
            format!("{prefix}.{k}")
        }
    };
    match v {
        Value::Object(m) => {
            for (k, x) in m {
                flatten(&key(k), x, out);
            }
        }
        Value::Number(n) => out.push((prefix.to_string(), n.as_f64().unwrap_or(f64::NAN))),
        Value::Bool(b) => out.push((prefix.to_string(), if *b { 1.0 } else { 0.0 })),
        _ => {}
    }
}

/// Reads an MCAP file written by sph-sim: runs (from their metadata) and
/// every channel as numeric arrays.
pub fn read_log(path: &Path) -> Result<Log> {
    let buf = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    let me = mcap_err(path);
    let bad = |reason: String| Error::Log {
        path: path.to_path_buf(),
        reason,
    };
    let summary = mcap::Summary::read(&buf)
        .map_err(&me)?
        .ok_or_else(|| bad("no summary section (incomplete file?)".to_string()))?;
    let mut runs = Vec::new();
    for idx in &summary.metadata_indexes {
        if idx.name != RUN_METADATA {
            continue;
        }
        let md = mcap::read::metadata(&buf, idx).map_err(&me)?;
        let get = |k: &str| {
            md.metadata
                .get(k)
                .cloned()
                .ok_or_else(|| bad(format!("metadata `{RUN_METADATA}` lacks `{k}`")))
        };
        let toml_text = get("scenario_toml")?;
        let scenario = Scenario::from_toml_str(&toml_text)?;
        let stored_metrics: Metrics = serde_json::from_str(&get("metrics_json")?)
            .map_err(|e| bad(format!("metrics_json: {e}")))?;
        runs.push(LoggedRun {
            scheme: get("scheme")?
                .parse()
                .map_err(|e: Error| bad(format!("metadata `{RUN_METADATA}`: {e}")))?,
            prefix: get("prefix")?,
            scenario,
            scenario_toml: toml_text,
            stored_metrics,
            channels: BTreeMap::new(),
        });
    }
    let mut channels: BTreeMap<String, Channel> = BTreeMap::new();
    let mut flat = Vec::new();
    // The parsed `ros2msg` definitions of the CDR channels, by channel id.
    let mut cdr_defs: BTreeMap<u16, Definitions> = BTreeMap::new();
    for msg in mcap::MessageStream::new(&buf).map_err(&me)? {
        let msg = msg.map_err(&me)?;
        let topic = &msg.channel.topic;
        if msg.channel.message_encoding == "cdr" {
            if let std::collections::btree_map::Entry::Vacant(slot) = cdr_defs.entry(msg.channel.id)
            {
                let schema = msg
                    .channel
                    .schema
                    .as_ref()
                    .filter(|s| s.encoding == "ros2msg")
                    .ok_or_else(|| bad(format!("{topic}: CDR without a `ros2msg` schema")))?;
                let text = std::str::from_utf8(&schema.data)
                    .map_err(|e| bad(format!("{topic}: schema `{}`: {e}", schema.name)))?;
                let defs = Definitions::parse(&schema.name, text)
                    .map_err(|e| bad(format!("{topic}: schema `{}`: {e}", schema.name)))?;
                slot.insert(defs);
            }
        }
        let defs = cdr_defs.get(&msg.channel.id);
        let ch = channels.entry(topic.clone()).or_insert_with(|| Channel {
            topic: topic.clone(),
            schema: msg
                .channel
                .schema
                .as_ref()
                .map(|s| s.name.clone())
                .unwrap_or_default(),
            ..Channel::default()
        });
        flat.clear();
        match defs {
            Some(defs) => defs
                .decode(&msg.data, &mut flat)
                .map_err(|e| bad(format!("{topic}: message {}: {e}", ch.len())))?,
            None => {
                let value: Value = serde_json::from_slice(&msg.data)
                    .map_err(|e| bad(format!("{topic}: message {}: {e}", ch.len())))?;
                flatten("", &value, &mut flat);
            }
        }
        let k = ch.len();
        for (name, x) in flat.drain(..) {
            let col = ch.fields.entry(name).or_default();
            col.resize(k, f64::NAN);
            col.push(x);
        }
        ch.log_time_s.push(msg.log_time as f64 * 1e-9);
    }
    for ch in channels.values_mut() {
        let n = ch.len();
        for col in ch.fields.values_mut() {
            col.resize(n, f64::NAN);
        }
    }
    let mut other = BTreeMap::new();
    for (topic, ch) in channels {
        match runs
            .iter_mut()
            .find(|r| topic.starts_with(&format!("{}/", r.prefix)))
        {
            Some(r) => {
                r.channels.insert(topic, ch);
            }
            None => {
                other.insert(topic, ch);
            }
        }
    }
    Ok(Log {
        runs,
        other_channels: other,
    })
}
