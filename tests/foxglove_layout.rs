//! The Foxglove layout shipped in `docs/foxglove/sph-fig9.json` opens a
//! `sph-sim compare` log: every plotted `/topic.field` path and every 3-D
//! topic exists in a log the simulator writes (so a renamed field or topic
//! cannot silently leave a panel empty), in either encoding: the `ros2` log
//! has the same topics and fields (standard ROS 2 types where the JSON log
//! has Foxglove's), so one layout opens both.

use serde_json::Value;
use sph_sim::SchemeName;
use sph_sim::{compare_as, read_log, LogFormat, Scenario};
use sph_tests::{read_repo, scratch_dir};

fn layout() -> Value {
    serde_json::from_str(&read_repo("docs/foxglove/sph-fig9.json")).expect("layout is JSON")
}

#[test]
fn every_panel_of_the_fig9_layout_finds_its_topic_and_field() {
    check_layout(
        LogFormat::Json,
        "foxglove.PoseInFrame",
        "foxglove.FrameTransform",
    );
}

#[test]
fn every_panel_of_the_fig9_layout_finds_its_topic_and_field_in_a_ros2_log() {
    check_layout(
        LogFormat::Ros2,
        "geometry_msgs/msg/PoseStamped",
        "tf2_msgs/msg/TFMessage",
    );
}

fn check_layout(format: LogFormat, pose_schema: &str, tf_schema: &str) {
    let dir = scratch_dir(&format!("foxglove-{format}"));
    let path = dir.join("short.mcap");
    let s = Scenario::paper()
        .with_assignments(&["trajectory.distance_m=0.1", "trajectory.hold_s=0.5"])
        .unwrap();
    compare_as(
        &s,
        &[SchemeName::SpPid, SchemeName::SpH],
        Some(&path),
        format,
    )
    .unwrap();
    let log = read_log(&path).unwrap();
    let channel = |topic: &str| {
        log.runs
            .iter()
            .find_map(|r| r.channels.get(topic))
            .or_else(|| log.other_channels.get(topic))
            .unwrap_or_else(|| panic!("layout topic {topic} is not in the log"))
    };

    let l = layout();
    let panels = l["configById"].as_object().expect("configById");
    let (mut plotted, mut drawn) = (0, 0);
    for (id, cfg) in panels {
        if id.starts_with("Plot!") {
            for p in cfg["paths"].as_array().expect("paths") {
                let value = p["value"].as_str().expect("path value");
                let (topic, field) = value.split_once('.').expect("/topic.field");
                let ch = channel(topic);
                assert!(
                    ch.fields.contains_key(field),
                    "{value}: field {field} not in {topic} (has {:?})",
                    ch.fields.keys().collect::<Vec<_>>()
                );
                assert!(!ch.is_empty());
                plotted += 1;
            }
        } else if id.starts_with("3D!") {
            assert_eq!(cfg["followTf"], "slope");
            for topic in cfg["topics"].as_object().expect("topics").keys() {
                assert_eq!(channel(topic).schema, pose_schema);
                drawn += 1;
            }
        }
    }
    assert!(
        plotted >= 10 && drawn >= 2,
        "{plotted} plotted, {drawn} drawn"
    );
    // The 3-D panel follows the frame the log's one transform defines.
    assert_eq!(log.other_channels["/tf"].schema, tf_schema);
    std::fs::remove_dir_all(&dir).ok();
}
