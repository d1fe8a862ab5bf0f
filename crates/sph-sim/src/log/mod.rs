//! MCAP logs: readable by Foxglove and the `mcap` Python package; read back
//! by [`read_log`].
//!
//! **Layout.** Messages are JSON with JSON-Schema schemas, zstd-compressed
//! indexed chunks, log time = simulated time (ns from the start). Every run's topics
//! sit under `/<scheme>/` (a `run` file holds one run, a `compare` file one
//! per scheme):
//!
//! | topic | schema | content, one message per controller sample |
//! |---|---|---|
//! | `/<scheme>/motor/<fl\|fr\|bl\|br>` | `sph.MotorSample` | reference, counts, measured angle, prediction, model error, H output, controller / compensated / applied / linear voltage, disturbance estimate, true angle and speed, terminal voltage, stuck, active fault (0 none, 5 stall: the C API's `SPH_FAULT_*`) |
//! | `/<scheme>/chassis/pose` | `foxglove.PoseInFrame` | pose in frame `slope` (the 3D panel draws it) |
//! | `/<scheme>/chassis/reference_pose` | `foxglove.PoseInFrame` | reference pose |
//! | `/<scheme>/chassis/velocity` | `sph.ChassisVelocity` | body-frame velocities |
//! | `/<scheme>/chassis/state` | `sph.ChassisState` | exact pose, reference and position error |
//!
//! `/tf` holds one `foxglove.FrameTransform` from `world` (z up) to the
//! tilted `slope` frame. One metadata record `sph-sim.run` per run stores
//! the scheme, the scenario as TOML (which reproduces the run:
//! `Scenario::from_toml_str` then `run`), and the metrics.
//!
//! **Atomicity.** The file is written under a temporary name in the same
//! directory and renamed only after the MCAP footer is written and synced:
//! a run that fails leaves no file that looks complete.
//!
//! **Speed.** [`crate::run`] with a log writes it while the run goes on:
//! the simulation and the messages' JSON text on a second thread, the
//! `mcap` writer's compression on the caller's (`mcap_file`); the
//! metadata record then follows the messages (readers find it by its
//! index). [`write_log`] of finished runs encodes on a second thread too.
//!
//! **The `ros2` encoding** ([`LogFormat::Ros2`]): the same topics and
//! fields as `ros2msg` schemas and CDR messages (profile `ros2`), standard
//! ROS 2 types where they fit (`sensor_msgs/msg/JointState` on
//! `/<scheme>/joint_states`, `geometry_msgs/msg/PoseStamped`,
//! `geometry_msgs/msg/TwistStamped`, `tf2_msgs/msg/TFMessage`) and sph's
//! own `sph_msgs/msg/SphControllerState` and `SphChassisState`
//! (`crates/sph-sim/msg/`); [`read_log`] decodes CDR by the schema.
//!
//! The linear figures' curves (`sph-sim paper fig5 --out`) go through the
//! same writer: [`write_linear_log`].
//!
//! | file | idea |
//! |---|---|
//! | `mcap_file` | the one atomic MCAP writer (the `mcap` crate's `Writer`) |
//! | `json` | the per-sample messages' JSON text, written in place |
//! | `schemas` | the JSON Schemas of the messages |
//! | `run` | robot runs as MCAP |
//! | `linear` | the linear loop's curves as MCAP |
//! | `ros2` | the `ros2` encoding's message types and schemas |
//! | `cdr` | CDR: written in place, decoded by a `ros2msg` definition |
//! | `read` | reading a log back |

mod cdr;
mod format;
mod json;
mod linear;
mod mcap_file;
mod read;
mod ros2;
mod run;
mod schemas;

pub use format::LogFormat;
pub use linear::write_linear_log;
pub use read::{read_log, Channel, Log, LoggedRun};
pub(crate) use run::run_logged;
pub use run::{run_topics, write_log, write_log_as, RUN_METADATA};
