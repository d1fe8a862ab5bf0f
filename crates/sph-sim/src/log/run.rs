//! Robot runs as MCAP: per run, one `sph-sim.run` metadata record (scheme,
//! scenario as TOML, metrics) and the topics under `/<scheme>/`; `/tf` tilts
//! the `slope` frame under `world` once.

use std::collections::BTreeMap;
use std::path::Path;

use serde::Serialize;

use super::json::{Obj, WriteJson};

use super::mcap_file::{ns, write_atomically, McapFile};
use super::schemas;
use crate::error::Result;
use crate::names::WHEEL_NAMES;
use crate::series::MOTOR_FIELDS;
use crate::sim::RunResult;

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
/// and `stuck` as integers).
struct MotorMsg {
    t_s: f64,
    values: [f64; MOTOR_FIELDS.len()],
}

impl WriteJson for MotorMsg {
    fn write_json(&self, out: &mut Vec<u8>) {
        let mut o = Obj::new(out);
        o.num("t_s", self.t_s);
        for (name, &x) in MOTOR_FIELDS.iter().zip(&self.values) {
            if *name == "counts" || *name == "stuck" {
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
    velocity: u16,
    state: u16,
}

/// Writes `runs` to one MCAP file at `path` (atomically: temporary name,
/// then rename).
pub fn write_log(path: &Path, runs: &[&RunResult]) -> Result<()> {
    for r in runs {
        r.series.check()?;
    }
    write_atomically(path, |f| {
        let motor = f.schema("sph.MotorSample", &schemas::motor_schema())?;
        let pose = f.schema("foxglove.PoseInFrame", &schemas::pose_schema())?;
        let tf = f.schema("foxglove.FrameTransform", &schemas::transform_schema())?;
        let ids = Schemas {
            motor,
            pose,
            velocity: f.schema("sph.ChassisVelocity", &schemas::velocity_schema())?,
            state: f.schema("sph.ChassisState", &schemas::state_schema())?,
        };
        // The tilted plane, once, at t = 0 (the first run's terrain).
        if let Some(first) = runs.first() {
            let ch = f.channel(tf, "/tf")?;
            let t = &first.scenario.terrain;
            let (a, b) = (t.slope_deg.to_radians(), t.ascent_heading_deg.to_radians());
            let (sa, ca) = (0.5 * a).sin_cos();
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
            f.json(ch, 0, 0.0, &msg)?;
        }
        for run in runs {
            write_run(f, &ids, run)?;
        }
        Ok(())
    })
}

fn write_run(f: &mut McapFile, ids: &Schemas, run: &RunResult) -> Result<()> {
    let scheme = &run.metrics.scheme;
    let prefix = format!("/{scheme}");
    let mut meta = BTreeMap::new();
    meta.insert("scheme".to_string(), scheme.clone());
    meta.insert("scenario".to_string(), run.scenario.name.clone());
    meta.insert("prefix".to_string(), prefix.clone());
    meta.insert("scenario_toml".to_string(), run.scenario.to_toml()?);
    meta.insert("metrics_json".to_string(), f.to_json(&run.metrics)?);
    meta.insert(
        "sph_sim_version".to_string(),
        env!("CARGO_PKG_VERSION").to_string(),
    );
    f.metadata(RUN_METADATA, meta)?;

    let mut motor_ch = [0u16; 4];
    for (i, wname) in WHEEL_NAMES.iter().enumerate() {
        motor_ch[i] = f.channel(ids.motor, &format!("{prefix}/motor/{wname}"))?;
    }
    let pose_ch = f.channel(ids.pose, &format!("{prefix}/chassis/pose"))?;
    let ref_ch = f.channel(ids.pose, &format!("{prefix}/chassis/reference_pose"))?;
    let vel_ch = f.channel(ids.velocity, &format!("{prefix}/chassis/velocity"))?;
    let st_ch = f.channel(ids.state, &format!("{prefix}/chassis/state"))?;

    let s = &run.series;
    let c = &s.chassis;
    let err = s.position_error_mm();
    let fields: Vec<_> = s.motors.iter().map(|m| m.fields()).collect();
    f.write_items(s.len(), |k, b| {
        let t = s.time_s[k];
        let seq = k as u32;
        for (ch, m) in motor_ch.iter().zip(&fields) {
            let msg = MotorMsg {
                t_s: t,
                values: std::array::from_fn(|j| m[j][k]),
            };
            b.push(*ch, seq, t, &msg);
        }
        b.push(
            pose_ch,
            seq,
            t,
            &pose_msg(t, c.x_m[k], c.y_m[k], c.yaw_rad[k]),
        );
        b.push(
            ref_ch,
            seq,
            t,
            &pose_msg(t, c.ref_x_m[k], c.ref_y_m[k], c.ref_yaw_rad[k]),
        );
        b.push(
            vel_ch,
            seq,
            t,
            &ChassisVelocity {
                t_s: t,
                vx_m_s: c.vx_m_s[k],
                vy_m_s: c.vy_m_s[k],
                yaw_rate_rad_s: c.yaw_rate_rad_s[k],
            },
        );
        b.push(
            st_ch,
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
                error_mm: err[k],
            },
        );
    })
}
