//! The Foxglove layout shipped in `docs/foxglove/sph-fig9.json` opens a
//! `sph-sim compare` log: every plotted `/topic.field` path and every 3-D
//! topic exists in a log the simulator writes (so a renamed field or topic
//! cannot silently leave a panel empty).

use serde_json::Value;
use sph_sim::SchemeName;
use sph_sim::{compare, read_log, Scenario};
use sph_tests::{read_repo, scratch_dir};

fn layout() -> Value {
    serde_json::from_str(&read_repo("docs/foxglove/sph-fig9.json")).expect("layout is JSON")
}

#[test]
fn every_panel_of_the_fig9_layout_finds_its_topic_and_field() {
    let dir = scratch_dir("foxglove");
    let path = dir.join("short.mcap");
    let s = Scenario::paper()
        .with_assignments(&["trajectory.distance_m=0.1", "trajectory.hold_s=0.5"])
        .unwrap();
    compare(&s, &[SchemeName::SpPid, SchemeName::SpH], Some(&path)).unwrap();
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
                assert_eq!(channel(topic).schema, "foxglove.PoseInFrame");
                drawn += 1;
            }
        }
    }
    assert!(
        plotted >= 10 && drawn >= 2,
        "{plotted} plotted, {drawn} drawn"
    );
    // The 3-D panel follows the frame the log's one transform defines.
    assert_eq!(log.other_channels["/tf"].schema, "foxglove.FrameTransform");
    std::fs::remove_dir_all(&dir).ok();
}
