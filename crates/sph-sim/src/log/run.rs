//! Robot runs as MCAP: per run, one `sph-sim.run` metadata record (scheme,
//! scenario as TOML, metrics) and the topics under `/<scheme>/`; `/tf` tilts
//! the `slope` frame under `world` once.

use std::collections::BTreeMap;
use std::path::Path;

use serde::Serialize;

use super::json::{Obj, WriteJson};

use super::format::LogFormat;
use super::mcap_file::{ns, write_profiled, Batch, McapFile};
use super::ros2::{self, Ros2Schemas};
use super::schemas;
use crate::error::{Error, Result};
use crate::names::{Run, WHEEL_NAMES};
use crate::scenario::{Scenario, Terrain};
use crate::series::{Series, MOTOR_FIELDS};
use crate::sim::{simulate, simulate_observed, RunResult};

/// Name of the per-run metadata record.
pub const RUN_METADATA: &str = "sph-sim.run";

/// Topic suffixes of a run, under `/<scheme>`.
pub fn run_topics() -> Vec<String> {
    let mut t: Vec<String> = WHEEL_NAMES.iter().map(|w| format!("motor/{w}")).collect();
    for c in ["pose", "reference_pose", "velocity", "state"] {
        t.push(format!("chassis/{c}"));
    }
    t
}

/// Foxglove `time`.
#[derive(Serialize)]
struct Stamp {
    sec: u64,
    nsec: u64,
}

fn stamp(t_s: f64) -> Stamp {
    let n = ns(t_s);
    Stamp {
        sec: n / 1_000_000_000,
        nsec: n % 1_000_000_000,
    }
}

/// Foxglove `Vector3`.
#[derive(Serialize)]
struct Vector3 {
    x: f64,
    y: f64,
    z: f64,
}

/// Foxglove `Quaternion`.
#[derive(Serialize)]
struct Quaternion {
    x: f64,
    y: f64,
    z: f64,
    w: f64,
}

/// Foxglove `Pose`.
struct Pose {
    position: Vector3,
    orientation: Quaternion,
}

/// Foxglove `PoseInFrame`.
struct PoseInFrame {
    timestamp: Stamp,
    frame_id: &'static str,
    pose: Pose,
}

/// Foxglove `FrameTransform`.
#[derive(Serialize)]
struct FrameTransform {
    timestamp: Stamp,
    parent_frame_id: &'static str,
    child_frame_id: &'static str,
    translation: Vector3,
    rotation: Quaternion,
}

fn pose_msg(t_s: f64, x: f64, y: f64, yaw: f64) -> PoseInFrame {
    let (s, c) = (0.5 * yaw).sin_cos();
    PoseInFrame {
        timestamp: stamp(t_s),
        frame_id: "slope",
        pose: Pose {
            position: Vector3 { x, y, z: 0.0 },
            orientation: Quaternion {
                x: 0.0,
                y: 0.0,
                z: s,
                w: c,
            },
        },
    }
}

/// `sph.MotorSample`: `t_s`, then the [`MOTOR_FIELDS`] in order (`counts`
/// `stuck` and `fault` as integers).
struct MotorMsg {
    t_s: f64,
    values: [f64; MOTOR_FIELDS.len()],
}

impl WriteJson for MotorMsg {
    fn write_json(&self, out: &mut Vec<u8>) {
        let mut o = Obj::new(out);
        o.num("t_s", self.t_s);
        for (name, &x) in MOTOR_FIELDS.iter().zip(&self.values) {
            if *name == "counts" || *name == "stuck" || *name == "fault" {
                o.int(name, x as i64);
            } else {
                o.num(name, x);
            }
        }
        o.end();
    }
}

impl WriteJson for PoseInFrame {
    fn write_json(&self, out: &mut Vec<u8>) {
        let p = &self.pose;
        Obj::new(out)
            .obj("timestamp", |o| {
                o.int("sec", self.timestamp.sec as i64)
                    .int("nsec", self.timestamp.nsec as i64);
            })
            .str("frame_id", self.frame_id)
            .obj("pose", |o| {
                o.obj("position", |o| {
                    o.num("x", p.position.x)
                        .num("y", p.position.y)
                        .num("z", p.position.z);
                })
                .obj("orientation", |o| {
                    let q = &p.orientation;
                    o.num("x", q.x).num("y", q.y).num("z", q.z).num("w", q.w);
                });
            })
            .end();
    }
}

impl WriteJson for ChassisVelocity {
    fn write_json(&self, out: &mut Vec<u8>) {
        Obj::new(out)
            .num("t_s", self.t_s)
            .num("vx_m_s", self.vx_m_s)
            .num("vy_m_s", self.vy_m_s)
            .num("yaw_rate_rad_s", self.yaw_rate_rad_s)
            .end();
    }
}

impl WriteJson for ChassisState {
    fn write_json(&self, out: &mut Vec<u8>) {
        Obj::new(out)
            .num("t_s", self.t_s)
            .num("x_m", self.x_m)
            .num("y_m", self.y_m)
            .num("yaw_rad", self.yaw_rad)
            .num("ref_x_m", self.ref_x_m)
            .num("ref_y_m", self.ref_y_m)
            .num("ref_yaw_rad", self.ref_yaw_rad)
            .num("error_mm", self.error_mm)
            .end();
    }
}

/// `sph.ChassisVelocity`.
struct ChassisVelocity {
    t_s: f64,
    vx_m_s: f64,
    vy_m_s: f64,
    yaw_rate_rad_s: f64,
}

/// `sph.ChassisState`.
struct ChassisState {
    t_s: f64,
    x_m: f64,
    y_m: f64,
    yaw_rad: f64,
    ref_x_m: f64,
    ref_y_m: f64,
    ref_yaw_rad: f64,
    error_mm: f64,
}

/// The schema ids of a run log.
struct Schemas {
    motor: u16,
    pose: u16,
    transform: u16,
    velocity: u16,
    state: u16,
}

/// The schema ids of a `ros2` run log.
struct Ros2Ids {
    controller: u16,
    joints: u16,
    pose: u16,
    twist: u16,
    chassis: u16,
    tf: u16,
}

/// The schema ids of a log in either encoding.
enum Ids {
    Json(Schemas),
    Ros2(Ros2Ids),
}

fn add_schemas(f: &mut McapFile, format: LogFormat) -> Result<Ids> {
    match format {
        LogFormat::Json => Ok(Ids::Json(add_json_schemas(f)?)),
        LogFormat::Ros2 => {
            let mut add = |(name, text): (&str, Vec<u8>)| f.schema_as(name, "ros2msg", &text);
            Ok(Ids::Ros2(Ros2Ids {
                controller: add(Ros2Schemas::controller_state())?,
                joints: add(Ros2Schemas::joint_state())?,
                pose: add(Ros2Schemas::pose_stamped())?,
                twist: add(Ros2Schemas::twist_stamped())?,
                chassis: add(Ros2Schemas::chassis_state())?,
                tf: add(Ros2Schemas::tf_message())?,
            }))
        }
    }
}

fn add_json_schemas(f: &mut McapFile) -> Result<Schemas> {
    Ok(Schemas {
        motor: f.schema("sph.MotorSample", &schemas::motor_schema())?,
        pose: f.schema("foxglove.PoseInFrame", &schemas::pose_schema())?,
        transform: f.schema("foxglove.FrameTransform", &schemas::transform_schema())?,
        velocity: f.schema("sph.ChassisVelocity", &schemas::velocity_schema())?,
        state: f.schema("sph.ChassisState", &schemas::state_schema())?,
    })
}

/// `/tf`: the tilted plane of `terrain`, once, at t = 0.
fn write_tf(f: &mut McapFile, ids: &Ids, terrain: &Terrain) -> Result<()> {
    let (a, b) = (
        terrain.slope_deg.to_radians(),
        terrain.ascent_heading_deg.to_radians(),
    );
    let (sa, ca) = (0.5 * a).sin_cos();
    let ids = match ids {
        Ids::Json(ids) => ids,
        Ids::Ros2(ids) => {
            let ch = f.channel_as(ids.tf, "/tf", "cdr")?;
            let q = [b.sin() * sa, -b.cos() * sa, 0.0, ca];
            return f.encoded(ch, 0, 0.0, |out| {
                ros2::tf_message(out, 0, "world", "slope", q)
            });
        }
    };
    let ch = f.channel(ids.transform, "/tf")?;
    let msg = FrameTransform {
        timestamp: stamp(0.0),
        parent_frame_id: "world",
        child_frame_id: "slope",
        translation: Vector3 {
            x: 0.0,
            y: 0.0,
            z: 0.0,
        },
        rotation: Quaternion {
            x: b.sin() * sa,
            y: -b.cos() * sa,
            z: 0.0,
            w: ca,
        },
    };
    f.json(ch, 0, 0.0, &msg)
}

/// Writes `runs` to one MCAP file at `path` (atomically: temporary name,
/// then rename), in the `json` encoding.
pub fn write_log(path: &Path, runs: &[&RunResult]) -> Result<()> {
    write_log_as(path, runs, LogFormat::Json)
}

/// Writes `runs` to one MCAP file at `path` in the encoding `format`
/// (atomically: temporary name, then rename).
pub fn write_log_as(path: &Path, runs: &[&RunResult], format: LogFormat) -> Result<()> {
    for r in runs {
        r.series.check()?;
    }
    write_profiled(path, format.profile(), |f| {
        let ids = add_schemas(f, format)?;
        // The tilted plane: the first run's terrain.
        if let Some(first) = runs.first() {
            write_tf(f, &ids, &first.scenario.terrain)?;
        }
        for run in runs {
            write_metadata(f, run)?;
            let ch = add_channels(f, &ids, run.metrics.scheme)?;
            let s = &run.series;
            f.write_items(s.len(), |k, b| encode_sample(b, &ch, s, k))?;
        }
        Ok(())
    })
}

/// Runs `scheme` (default: the scenario's) on `scenario` and writes its log
/// to `path` while it runs: the simulation and the messages' encoding on a
/// second thread, compressing and writing on this one
/// ([`McapFile::pipeline`]). The same log as [`write_log`] of the result,
/// but for the metadata record, which follows the messages here (readers
/// find it by its index). Open-loop runs are simulated, then written.
/// On any error — the simulation's, or the file's as [`Error::Io`](crate::Error::Io) naming
/// `path` — no file is left.
pub(crate) fn run_logged(
    scenario: &Scenario,
    scheme: Option<sph_core::SchemeName>,
    controller: crate::pil::ControllerKind,
    path: &Path,
    format: LogFormat,
) -> Result<RunResult> {
    if scenario.excitation.enabled {
        let r = simulate(scenario, scheme)?;
        write_log_as(path, &[&r], format)?;
        return Ok(r);
    }
    let name = Run::Scheme(scheme.unwrap_or(scenario.controller.scheme));
    let mut done = None;
    write_profiled(path, format.profile(), |f| {
        let ids = add_schemas(f, format)?;
        write_tf(f, &ids, &scenario.terrain)?;
        let ch = add_channels(f, &ids, name)?;
        let run = f.pipeline(|out| {
            let mut k = 0;
            simulate_observed(scenario, scheme, controller, &mut |s: &Series| {
                if !out.stopped() {
                    encode_sample(out.batch(), &ch, s, k);
                    out.end_item();
                }
                k += 1;
            })
        })??;
        run.series.check()?;
        if run.metrics.scheme != name {
            return Err(Error::Log {
                path: path.to_path_buf(),
                reason: format!(
                    "the run's scheme `{}` is not the log's `{name}`",
                    run.metrics.scheme
                ),
            });
        }
        write_metadata(f, &run)?;
        done = Some(run);
        Ok(())
    })?;
    done.ok_or_else(|| Error::Log {
        path: path.to_path_buf(),
        reason: "no run".to_string(),
    })
}

/// The run's `sph-sim.run` metadata record.
fn write_metadata(f: &mut McapFile, run: &RunResult) -> Result<()> {
    let scheme = run.metrics.scheme;
    let mut meta = BTreeMap::new();
    meta.insert("scheme".to_string(), scheme.to_string());
    meta.insert("scenario".to_string(), run.scenario.name.clone());
    meta.insert("prefix".to_string(), format!("/{scheme}"));
    meta.insert("scenario_toml".to_string(), run.scenario.to_toml()?);
    meta.insert("metrics_json".to_string(), f.to_json(&run.metrics)?);
    meta.insert(
        "sph_sim_version".to_string(),
        env!("CARGO_PKG_VERSION").to_string(),
    );
    f.metadata(RUN_METADATA, meta)
}

/// The channel ids of one run's topics.
struct RunChannels {
    motor: [u16; 4],
    pose: u16,
    reference: u16,
    velocity: u16,
    state: u16,
}

/// The channel ids of one run's topics in the `ros2` encoding.
struct Ros2Channels {
    motor: [u16; 4],
    joints: u16,
    pose: u16,
    reference: u16,
    velocity: u16,
    state: u16,
}

/// The channel ids of one run in either encoding.
enum Channels {
    Json(RunChannels),
    Ros2(Ros2Channels),
}

/// Adds the channels of the run of `scheme` (under `/<scheme>/`).
fn add_channels(f: &mut McapFile, ids: &Ids, scheme: Run) -> Result<Channels> {
    let ids = match ids {
        Ids::Json(ids) => return Ok(Channels::Json(add_json_channels(f, ids, scheme)?)),
        Ids::Ros2(ids) => ids,
    };
    let prefix = format!("/{scheme}");
    let mut motor = [0u16; 4];
    for (i, wname) in WHEEL_NAMES.iter().enumerate() {
        motor[i] = f.channel_as(ids.controller, &format!("{prefix}/motor/{wname}"), "cdr")?;
    }
    Ok(Channels::Ros2(Ros2Channels {
        motor,
        joints: f.channel_as(ids.joints, &format!("{prefix}/joint_states"), "cdr")?,
        pose: f.channel_as(ids.pose, &format!("{prefix}/chassis/pose"), "cdr")?,
        reference: f.channel_as(ids.pose, &format!("{prefix}/chassis/reference_pose"), "cdr")?,
        velocity: f.channel_as(ids.twist, &format!("{prefix}/chassis/velocity"), "cdr")?,
        state: f.channel_as(ids.chassis, &format!("{prefix}/chassis/state"), "cdr")?,
    }))
}

/// Appends sample `k`'s messages to `b`.
fn encode_sample(b: &mut Batch, ch: &Channels, s: &Series, k: usize) {
    match ch {
        Channels::Json(ch) => encode_json_sample(b, ch, s, k),
        Channels::Ros2(ch) => encode_ros2_sample(b, ch, s, k),
    }
}

/// The wheels' joint names in `JointState` messages.
const JOINT_NAMES: [&str; 4] = ["fl", "fr", "bl", "br"];

/// Appends sample `k`'s nine CDR messages to `b`.
fn encode_ros2_sample(b: &mut Batch, ch: &Ros2Channels, s: &Series, k: usize) {
    let c = &s.chassis;
    let t = s.time_s[k];
    let n = ns(t);
    let seq = k as u32;
    for ((&channel, m), w) in ch.motor.iter().zip(&s.motors).zip(WHEEL_NAMES) {
        let m = m.fields();
        let values: [f64; MOTOR_FIELDS.len()] = std::array::from_fn(|j| m[j][k]);
        b.push_with(channel, seq, t, |out| {
            ros2::controller_state(out, n, w, t, &values)
        });
    }
    let position: [f64; 4] = std::array::from_fn(|i| s.motors[i].measured_rad[k]);
    let velocity: [f64; 4] = std::array::from_fn(|i| s.motors[i].speed_rad_s[k]);
    let effort: [f64; 4] = std::array::from_fn(|i| s.motors[i].applied_v[k]);
    b.push_with(ch.joints, seq, t, |out| {
        ros2::joint_state(out, n, &JOINT_NAMES, &position, &velocity, &effort)
    });
    b.push_with(ch.pose, seq, t, |out| {
        ros2::pose_stamped(out, n, "slope", c.x_m[k], c.y_m[k], c.yaw_rad[k])
    });
    b.push_with(ch.reference, seq, t, |out| {
        ros2::pose_stamped(
            out,
            n,
            "slope",
            c.ref_x_m[k],
            c.ref_y_m[k],
            c.ref_yaw_rad[k],
        )
    });
    b.push_with(ch.velocity, seq, t, |out| {
        ros2::twist_stamped(
            out,
            n,
            "base_link",
            c.vx_m_s[k],
            c.vy_m_s[k],
            c.yaw_rate_rad_s[k],
        )
    });
    let error_mm = 1e3 * (c.ref_x_m[k] - c.x_m[k]).hypot(c.ref_y_m[k] - c.y_m[k]);
    let cf = c.fields();
    let mut values = [0.0; 2 + 9];
    values[0] = t;
    for (j, col) in cf.iter().enumerate() {
        values[1 + j] = col[k];
    }
    values[10] = error_mm;
    b.push_with(ch.state, seq, t, |out| {
        ros2::chassis_state(out, n, "slope", &values)
    });
}

/// Adds the JSON channels of the run of `scheme` (under `/<scheme>/`).
fn add_json_channels(f: &mut McapFile, ids: &Schemas, scheme: Run) -> Result<RunChannels> {
    let prefix = format!("/{scheme}");
    let mut motor = [0u16; 4];
    for (i, wname) in WHEEL_NAMES.iter().enumerate() {
        motor[i] = f.channel(ids.motor, &format!("{prefix}/motor/{wname}"))?;
    }
    Ok(RunChannels {
        motor,
        pose: f.channel(ids.pose, &format!("{prefix}/chassis/pose"))?,
        reference: f.channel(ids.pose, &format!("{prefix}/chassis/reference_pose"))?,
        velocity: f.channel(ids.velocity, &format!("{prefix}/chassis/velocity"))?,
        state: f.channel(ids.state, &format!("{prefix}/chassis/state"))?,
    })
}

/// Appends sample `k`'s eight JSON messages to `b`.
fn encode_json_sample(b: &mut Batch, ch: &RunChannels, s: &Series, k: usize) {
    let c = &s.chassis;
    let t = s.time_s[k];
    let seq = k as u32;
    for (&channel, m) in ch.motor.iter().zip(&s.motors) {
        let m = m.fields();
        let msg = MotorMsg {
            t_s: t,
            values: std::array::from_fn(|j| m[j][k]),
        };
        b.push(channel, seq, t, &msg);
    }
    b.push(
        ch.pose,
        seq,
        t,
        &pose_msg(t, c.x_m[k], c.y_m[k], c.yaw_rad[k]),
    );
    b.push(
        ch.reference,
        seq,
        t,
        &pose_msg(t, c.ref_x_m[k], c.ref_y_m[k], c.ref_yaw_rad[k]),
    );
    b.push(
        ch.velocity,
        seq,
        t,
        &ChassisVelocity {
            t_s: t,
            vx_m_s: c.vx_m_s[k],
            vy_m_s: c.vy_m_s[k],
            yaw_rate_rad_s: c.yaw_rate_rad_s[k],
        },
    );
    // As `Series::position_error_mm` computes it, digit for digit.
    let error_mm = 1e3 * (c.ref_x_m[k] - c.x_m[k]).hypot(c.ref_y_m[k] - c.y_m[k]);
    b.push(
        ch.state,
        seq,
        t,
        &ChassisState {
            t_s: t,
            x_m: c.x_m[k],
            y_m: c.y_m[k],
            yaw_rad: c.yaw_rad[k],
            ref_x_m: c.ref_x_m[k],
            ref_y_m: c.ref_y_m[k],
            ref_yaw_rad: c.ref_yaw_rad[k],
            error_mm,
        },
    );
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::log::mcap_file::temp_path;

    fn scratch_dir(name: &str) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!("sph-sim-run-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    fn short() -> Scenario {
        Scenario::paper()
            .with_assignments(&["trajectory.distance_m=0.15", "trajectory.hold_s=1.0"])
            .unwrap()
    }

    /// Every message (topic, sequence, log time, bytes) in file order.
    fn messages(bytes: &[u8]) -> Vec<(String, u32, u64, Vec<u8>)> {
        mcap::MessageStream::new(bytes)
            .unwrap()
            .map(|m| {
                let m = m.unwrap();
                (
                    m.channel.topic.clone(),
                    m.sequence,
                    m.log_time,
                    m.data.to_vec(),
                )
            })
            .collect()
    }

    fn metadata(bytes: &[u8]) -> Vec<(String, BTreeMap<String, String>)> {
        let summary = mcap::Summary::read(bytes).unwrap().unwrap();
        summary
            .metadata_indexes
            .iter()
            .map(|i| {
                let m = mcap::read::metadata(bytes, i).unwrap();
                (m.name, m.metadata)
            })
            .collect()
    }

    /// The log written while the run goes on holds, message for message
    /// and byte for byte, what `write_log` writes of the finished run, and
    /// the same metadata; the run itself is the one `simulate` gives.
    #[test]
    fn a_log_written_while_running_is_the_finished_runs_log() {
        let dir = scratch_dir("streamed");
        let (p1, p2) = (dir.join("live.mcap"), dir.join("after.mcap"));
        let s = short();
        let sph = Some(sph_core::SchemeName::SpH);
        let r = run_logged(
            &s,
            sph,
            crate::pil::ControllerKind::Host,
            &p1,
            LogFormat::Json,
        )
        .unwrap();
        assert_eq!(r, simulate(&s, sph).unwrap());
        write_log(&p2, &[&r]).unwrap();
        let (b1, b2) = (std::fs::read(&p1).unwrap(), std::fs::read(&p2).unwrap());
        let m1 = messages(&b1);
        assert_eq!(m1.len(), 1 + 8 * r.series.len());
        assert!(m1 == messages(&b2), "the messages differ");
        let md = metadata(&b1);
        assert_eq!(md.len(), 1);
        assert_eq!(md[0].0, RUN_METADATA);
        assert_eq!(md, metadata(&b2));
        // The default scheme (the scenario's own) names the topics too.
        let r = run_logged(
            &s,
            None,
            crate::pil::ControllerKind::Host,
            &p1,
            LogFormat::Json,
        )
        .unwrap();
        assert_eq!(r.metrics.scheme, Run::Scheme(s.controller.scheme));
        let topic = format!("/{}/chassis/state", s.controller.scheme);
        let m1 = messages(&std::fs::read(&p1).unwrap());
        assert_eq!(m1.iter().filter(|m| m.0 == topic).count(), r.series.len());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// A `ros2` log read back gives the run's series exactly and the
    /// metrics the JSON log gives; its JointState and PoseStamped carry
    /// the same values as the series.
    #[test]
    fn a_ros2_log_reads_back_as_the_run() {
        let dir = scratch_dir("ros2");
        let (pj, pr) = (dir.join("run.mcap"), dir.join("run-ros2.mcap"));
        let s = short();
        let sph = Some(sph_core::SchemeName::SpH);
        let r = run_logged(
            &s,
            sph,
            crate::pil::ControllerKind::Host,
            &pr,
            LogFormat::Ros2,
        )
        .unwrap();
        assert_eq!(r, simulate(&s, sph).unwrap());
        write_log(&pj, &[&r]).unwrap();
        let (lj, lr) = (crate::read_log(&pj).unwrap(), crate::read_log(&pr).unwrap());
        let (rj, rr) = (&lj.runs[0], &lr.runs[0]);
        assert_eq!(rr.series().unwrap(), r.series);
        assert_eq!(rr.series().unwrap(), rj.series().unwrap());
        assert_eq!(rr.metrics().unwrap(), rj.metrics().unwrap());
        assert_eq!(rr.stored_metrics, r.metrics);
        let js = rr.channel("joint_states").unwrap();
        for (i, m) in r.series.motors.iter().enumerate() {
            assert_eq!(js.field(&format!("position.{i}")).unwrap(), &m.measured_rad);
            assert_eq!(js.field(&format!("velocity.{i}")).unwrap(), &m.speed_rad_s);
            assert_eq!(js.field(&format!("effort.{i}")).unwrap(), &m.applied_v);
        }
        let pose = rr.channel("chassis/pose").unwrap();
        assert_eq!(
            pose.field("pose.position.x").unwrap(),
            &r.series.chassis.x_m
        );
        assert_eq!(pose.schema, "geometry_msgs/msg/PoseStamped");
        let tf = &lr.other_channels["/tf"];
        let tfj = &lj.other_channels["/tf"];
        assert_eq!(
            tf.field("transforms.0.transform.rotation.y").unwrap(),
            tfj.field("rotation.y").unwrap()
        );
        let bytes = std::fs::read(&pr).unwrap();
        assert_eq!(messages(&bytes).len(), 1 + 9 * r.series.len());
        assert_eq!(metadata(&bytes), metadata(&std::fs::read(&pj).unwrap()));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// A full disk while the run goes on: the typed I/O error naming the
    /// target, no file and no temporary file left.
    #[cfg(unix)]
    #[test]
    fn a_full_disk_while_running_is_an_io_error_and_leaves_nothing() {
        if !Path::new("/dev/full").exists() {
            return;
        }
        let dir = scratch_dir("full");
        let path = dir.join("run.mcap");
        let tmp = temp_path(&path).unwrap();
        std::os::unix::fs::symlink("/dev/full", &tmp).unwrap();
        match run_logged(
            &short(),
            Some(sph_core::SchemeName::SpH),
            crate::pil::ControllerKind::Host,
            &path,
            LogFormat::Json,
        )
        .unwrap_err()
        {
            Error::Io { path: p, source } => {
                assert_eq!(p, path);
                assert_eq!(source.raw_os_error(), Some(28), "{source}"); // ENOSPC
            }
            other => panic!("not an I/O error: {other:?}"),
        }
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
