//! The `ros2` profile of MCAP: `ros2msg` schemas (the message definition
//! with its dependent definitions after `===` lines headed `MSG:
//! pkg/Type`, as rosbag2 writes them) and CDR messages ([`super::cdr`]).
//!
//! Standard types where they fit — `sensor_msgs/msg/JointState`,
//! `geometry_msgs/msg/PoseStamped`, `geometry_msgs/msg/TwistStamped`,
//! `tf2_msgs/msg/TFMessage` — and two of sph's own, whose definitions
//! ship in `crates/sph-sim/msg/`: `sph_msgs/msg/SphControllerState` (one
//! wheel's controller signals) and `sph_msgs/msg/SphChassisState`.

use super::cdr::Writer;

/// `sph_msgs/msg/SphControllerState`, as shipped in `msg/`.
pub(crate) const CONTROLLER_STATE: &str = include_str!("../../msg/SphControllerState.msg");
/// `sph_msgs/msg/SphChassisState`, as shipped in `msg/`.
pub(crate) const CHASSIS_STATE: &str = include_str!("../../msg/SphChassisState.msg");

const TIME: &str = "int32 sec\nuint32 nanosec\n";
const HEADER: &str = "builtin_interfaces/Time stamp\nstring frame_id\n";
const JOINT_STATE: &str = "std_msgs/Header header\nstring[] name\nfloat64[] position\nfloat64[] velocity\nfloat64[] effort\n";
const POSE_STAMPED: &str = "std_msgs/Header header\nPose pose\n";
const POSE: &str = "Point position\nQuaternion orientation\n";
const POINT: &str = "float64 x\nfloat64 y\nfloat64 z\n";
const QUATERNION: &str = "float64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n";
const TWIST_STAMPED: &str = "std_msgs/Header header\nTwist twist\n";
const TWIST: &str = "Vector3 linear\nVector3 angular\n";
const VECTOR3: &str = "float64 x\nfloat64 y\nfloat64 z\n";
const TF_MESSAGE: &str = "geometry_msgs/TransformStamped[] transforms\n";
const TRANSFORM_STAMPED: &str =
    "std_msgs/Header header\nstring child_frame_id\nTransform transform\n";
const TRANSFORM: &str = "Vector3 translation\nQuaternion rotation\n";

/// The `ros2msg` schema text of `main` followed by its dependencies
/// (`(pkg/Type, definition)`), each after a line of 80 `=` and `MSG:`.
fn schema(main: &str, deps: &[(&str, &str)]) -> Vec<u8> {
    let mut s = main.to_string();
    for (name, text) in deps {
        s.push_str(&"=".repeat(80));
        s.push_str("\nMSG: ");
        s.push_str(name);
        s.push('\n');
        s.push_str(text);
    }
    s.into_bytes()
}

const DEP_HEADER: [(&str, &str); 2] = [
    ("std_msgs/Header", HEADER),
    ("builtin_interfaces/Time", TIME),
];

/// The schemas of a run log: (type name, `ros2msg` text).
pub(crate) struct Ros2Schemas;

impl Ros2Schemas {
    pub(crate) fn controller_state() -> (&'static str, Vec<u8>) {
        (
            "sph_msgs/msg/SphControllerState",
            schema(CONTROLLER_STATE, &DEP_HEADER),
        )
    }

    pub(crate) fn chassis_state() -> (&'static str, Vec<u8>) {
        (
            "sph_msgs/msg/SphChassisState",
            schema(CHASSIS_STATE, &DEP_HEADER),
        )
    }

    pub(crate) fn joint_state() -> (&'static str, Vec<u8>) {
        (
            "sensor_msgs/msg/JointState",
            schema(JOINT_STATE, &DEP_HEADER),
        )
    }

    pub(crate) fn pose_stamped() -> (&'static str, Vec<u8>) {
        let deps = [
            DEP_HEADER[0],
            DEP_HEADER[1],
            ("geometry_msgs/Pose", POSE),
            ("geometry_msgs/Point", POINT),
            ("geometry_msgs/Quaternion", QUATERNION),
        ];
        ("geometry_msgs/msg/PoseStamped", schema(POSE_STAMPED, &deps))
    }

    pub(crate) fn twist_stamped() -> (&'static str, Vec<u8>) {
        let deps = [
            DEP_HEADER[0],
            DEP_HEADER[1],
            ("geometry_msgs/Twist", TWIST),
            ("geometry_msgs/Vector3", VECTOR3),
        ];
        (
            "geometry_msgs/msg/TwistStamped",
            schema(TWIST_STAMPED, &deps),
        )
    }

    pub(crate) fn tf_message() -> (&'static str, Vec<u8>) {
        let deps = [
            ("geometry_msgs/TransformStamped", TRANSFORM_STAMPED),
            DEP_HEADER[0],
            DEP_HEADER[1],
            ("geometry_msgs/Transform", TRANSFORM),
            ("geometry_msgs/Vector3", VECTOR3),
            ("geometry_msgs/Quaternion", QUATERNION),
        ];
        ("tf2_msgs/msg/TFMessage", schema(TF_MESSAGE, &deps))
    }
}

/// Appends a `geometry_msgs/msg/PoseStamped` in frame `frame` at (x, y, 0)
/// turned by `yaw_rad` about z.
pub(crate) fn pose_stamped(out: &mut Vec<u8>, ns: u64, frame: &str, x: f64, y: f64, yaw_rad: f64) {
    let (s, c) = (0.5 * yaw_rad).sin_cos();
    Writer::new(out)
        .header(ns, frame)
        .f64(x)
        .f64(y)
        .f64(0.0)
        .f64(0.0)
        .f64(0.0)
        .f64(s)
        .f64(c);
}

/// Appends a `tf2_msgs/msg/TFMessage` of one transform `parent` -> `child`
/// (no translation, rotation `q` = x, y, z, w).
pub(crate) fn tf_message(out: &mut Vec<u8>, ns: u64, parent: &str, child: &str, q: [f64; 4]) {
    let mut w = Writer::new(out);
    w.count(1).header(ns, parent).str(child);
    w.f64(0.0).f64(0.0).f64(0.0);
    for x in q {
        w.f64(x);
    }
}

/// Appends a `sensor_msgs/msg/JointState` of the joints `names`.
pub(crate) fn joint_state(
    out: &mut Vec<u8>,
    ns: u64,
    names: &[&str],
    position: &[f64],
    velocity: &[f64],
    effort: &[f64],
) {
    Writer::new(out)
        .header(ns, "")
        .strs(names)
        .f64s(position)
        .f64s(velocity)
        .f64s(effort);
}

/// Appends a `geometry_msgs/msg/TwistStamped` in frame `frame` (linear x, y;
/// angular z).
pub(crate) fn twist_stamped(out: &mut Vec<u8>, ns: u64, frame: &str, vx: f64, vy: f64, wz: f64) {
    Writer::new(out)
        .header(ns, frame)
        .f64(vx)
        .f64(vy)
        .f64(0.0)
        .f64(0.0)
        .f64(0.0)
        .f64(wz);
}

/// Appends an `sph_msgs/msg/SphControllerState`: `t_s`, then `values` in
/// `MOTOR_FIELDS` order (`counts` as `int64`, `stuck` and `fault` as
/// `uint8`).
pub(crate) fn controller_state(out: &mut Vec<u8>, ns: u64, frame: &str, t_s: f64, values: &[f64]) {
    let mut w = Writer::new(out);
    w.header(ns, frame).f64(t_s);
    for (name, &x) in crate::series::MOTOR_FIELDS.iter().zip(values) {
        match *name {
            "counts" => w.i64(x as i64),
            "stuck" | "fault" => w.u8(x as u8),
            _ => w.f64(x),
        };
    }
}

/// Appends an `sph_msgs/msg/SphChassisState`: the header, then `values`
/// (`t_s` first) as `float64`.
pub(crate) fn chassis_state(out: &mut Vec<u8>, ns: u64, frame: &str, values: &[f64]) {
    let mut w = Writer::new(out);
    w.header(ns, frame);
    for &x in values {
        w.f64(x);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The shipped definitions name, in order, `t_s` and the series'
    /// fields: the reader rebuilds a run from them by name.
    #[test]
    fn the_shipped_definitions_hold_the_series_fields() {
        let names = |text: &str| -> Vec<String> {
            text.lines()
                .map(|l| l.split('#').next().unwrap_or("").trim())
                .filter(|l| !l.is_empty())
                .map(|l| l.split_whitespace().nth(1).unwrap_or("").to_string())
                .collect()
        };
        let mut want = vec!["header".to_string(), "t_s".to_string()];
        want.extend(crate::series::MOTOR_FIELDS.iter().map(|s| s.to_string()));
        assert_eq!(names(CONTROLLER_STATE), want);
        let mut want = vec!["header", "t_s"];
        want.extend(&crate::series::CHASSIS_FIELDS[..6]);
        want.extend(&crate::series::CHASSIS_FIELDS[6..]);
        want.push("error_mm");
        assert_eq!(names(CHASSIS_STATE), want);
    }
}
