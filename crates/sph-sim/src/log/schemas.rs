//! The JSON Schemas of sph's MCAP messages (`sph.MotorSample`,
//! `sph.ChassisVelocity`, `sph.ChassisState`, `sph.LinearSample`, and the
//! Foxglove pose and transform schemas the 3D panel draws).

use serde_json::{json, Map};

use crate::series::MOTOR_FIELDS;

pub(super) fn number_schema(title: &str, description: &str, fields: &[(&str, &str)]) -> Vec<u8> {
    let mut props = Map::new();
    props.insert(
        "t_s".into(),
        json!({"type": "number", "description": "simulated time, s"}),
    );
    for (f, d) in fields {
        props.insert((*f).into(), json!({"type": "number", "description": d}));
    }
    json!({"title": title, "description": description, "type": "object", "properties": props})
        .to_string()
        .into_bytes()
}

pub(super) fn motor_schema() -> Vec<u8> {
    let d = [
        "reference θ*, rad (motor shaft)",
        "encoder counts (truncating)",
        "measured angle, rad",
        "predicted delay-free output, rad",
        "model error θ − ŷ_L, rad",
        "H output, V",
        "controller voltage V_r, V",
        "friction-compensated voltage V_c, V",
        "applied (saturated) voltage, V",
        "linear-equivalent voltage fed to the predictor, V",
        "disturbance estimate d̂, V",
        "true angle, rad",
        "true speed, rad/s",
        "voltage at the motor terminals (delayed), V",
        "1 while held by stiction",
        "active fault: 0 none, else SPH_FAULT_* (1 + index in sph_core::FaultKind::ALL; 5 stall)",
    ];
    let fields: Vec<(&str, &str)> = MOTOR_FIELDS.iter().copied().zip(d).collect();
    number_schema(
        "sph.MotorSample",
        "One motor at one controller sample",
        &fields,
    )
}

pub(super) fn pose_schema() -> Vec<u8> {
    let vec3 = json!({"title": "foxglove.Vector3", "type": "object", "properties": {
        "x": {"type": "number"}, "y": {"type": "number"}, "z": {"type": "number"}}});
    let quat = json!({"title": "foxglove.Quaternion", "type": "object", "properties": {
        "x": {"type": "number"}, "y": {"type": "number"}, "z": {"type": "number"}, "w": {"type": "number"}}});
    json!({
        "title": "foxglove.PoseInFrame",
        "description": "A timestamped pose for an object or reference frame in 3D space",
        "type": "object",
        "properties": {
            "timestamp": {"type": "object", "title": "time", "properties": {
                "sec": {"type": "integer", "minimum": 0},
                "nsec": {"type": "integer", "minimum": 0, "maximum": 999_999_999}}},
            "frame_id": {"type": "string"},
            "pose": {"title": "foxglove.Pose", "type": "object", "properties": {
                "position": vec3, "orientation": quat}}
        }
    })
    .to_string()
    .into_bytes()
}

pub(super) fn transform_schema() -> Vec<u8> {
    let vec3 = json!({"title": "foxglove.Vector3", "type": "object", "properties": {
        "x": {"type": "number"}, "y": {"type": "number"}, "z": {"type": "number"}}});
    let quat = json!({"title": "foxglove.Quaternion", "type": "object", "properties": {
        "x": {"type": "number"}, "y": {"type": "number"}, "z": {"type": "number"}, "w": {"type": "number"}}});
    json!({
        "title": "foxglove.FrameTransform",
        "description": "A transform between two reference frames in 3D space",
        "type": "object",
        "properties": {
            "timestamp": {"type": "object", "title": "time", "properties": {
                "sec": {"type": "integer", "minimum": 0},
                "nsec": {"type": "integer", "minimum": 0, "maximum": 999_999_999}}},
            "parent_frame_id": {"type": "string"},
            "child_frame_id": {"type": "string"},
            "translation": vec3,
            "rotation": quat
        }
    })
    .to_string()
    .into_bytes()
}

/// `sph.ChassisVelocity`: body-frame velocities.
pub(super) fn velocity_schema() -> Vec<u8> {
    number_schema(
        "sph.ChassisVelocity",
        "Chassis velocity in the body frame",
        &[
            ("vx_m_s", "forward speed, m/s"),
            ("vy_m_s", "leftward speed, m/s"),
            ("yaw_rate_rad_s", "yaw rate, rad/s"),
        ],
    )
}

/// `sph.ChassisState`: pose, reference pose and position error.
pub(super) fn state_schema() -> Vec<u8> {
    number_schema(
        "sph.ChassisState",
        "Chassis pose, reference pose (world/plane frame) and position error",
        &[
            ("x_m", "x, m"),
            ("y_m", "y, m"),
            ("yaw_rad", "yaw, rad"),
            ("ref_x_m", "reference x, m"),
            ("ref_y_m", "reference y, m"),
            ("ref_yaw_rad", "reference yaw, rad"),
            ("error_mm", "position error |p* − p|, mm"),
        ],
    )
}

/// `sph.LinearSample`: one controller sample of the linear loop.
pub(super) const LINEAR_SAMPLE_SCHEMA: &str = r#"{"type":"object","title":"sph.LinearSample","properties":{"t_s":{"type":"number"},"reference_rad":{"type":"number"},"output_rad":{"type":"number"},"error_rad":{"type":"number"},"command_v":{"type":"number"},"disturbance_v":{"type":"number"},"disturbance_estimate_v":{"type":"number"}}}"#;
