"""The `ros2` log (ros2msg schemas, CDR messages) read by readers sph did
not write — `rosbags` (AnyReader) and `mcap-ros2-support` — carries the
same values as the JSON log of the same run, read with the `mcap` package
and `json.loads`; `sph.read_log` reads both to the same run."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any, Dict, List, Tuple

import numpy as np
import pytest

import sph

SHORT = {"trajectory.distance_m": 0.1, "trajectory.hold_s": 0.5}
WHEELS = ("fl", "fr", "bl", "br")


@pytest.fixture(scope="module")
def logs(tmp_path_factory: pytest.TempPathFactory) -> Tuple[Path, Path, sph.SimResult]:
    d = tmp_path_factory.mktemp("ros2")
    s = sph.Scenario("paper", SHORT)
    r = sph.simulate(s, "sp-h", out=d / "run-json.mcap")
    r2 = sph.simulate(s, "sp-h", out=d / "run-ros2.mcap", log_format="ros2")
    assert r2.metrics == r.metrics
    return d / "run-json.mcap", d / "run-ros2.mcap", r


def json_messages(path: Path) -> Dict[str, List[Dict[str, Any]]]:
    reader = pytest.importorskip("mcap.reader")
    out: Dict[str, List[Dict[str, Any]]] = {}
    with open(path, "rb") as f:
        for _schema, channel, message in reader.make_reader(f).iter_messages(log_time_order=False):
            out.setdefault(channel.topic, []).append(json.loads(message.data))
    return out


def test_rosbags_reads_every_message_as_the_json_log(logs: Tuple[Path, Path, sph.SimResult]) -> None:
    anyreader = pytest.importorskip("rosbags.highlevel")
    typesys = pytest.importorskip("rosbags.typesys")
    pj, pr, r = logs
    js = json_messages(pj)
    got: Dict[str, List[Any]] = {}
    store = typesys.get_typestore(typesys.Stores.ROS2_HUMBLE)
    with anyreader.AnyReader([pr], default_typestore=store) as reader:
        types = {c.topic: c.msgtype for c in reader.connections}
        for conn, _t, raw in reader.messages():
            got.setdefault(conn.topic, []).append(reader.deserialize(raw, conn.msgtype))
    n = len(r.signals["time_s"])
    assert types["/tf"] == "tf2_msgs/msg/TFMessage"
    assert types["/sp-h/joint_states"] == "sensor_msgs/msg/JointState"
    assert types["/sp-h/chassis/pose"] == "geometry_msgs/msg/PoseStamped"
    assert types["/sp-h/motor/fl"] == "sph_msgs/msg/SphControllerState"
    assert all(len(v) == n for k, v in got.items() if k != "/tf")
    # Every wheel's controller signals, field by field, as in the JSON log.
    for w in WHEELS:
        for mr, mj in zip(got[f"/sp-h/motor/{w}"], js[f"/sp-h/motor/{w}"]):
            for key, x in mj.items():
                assert getattr(mr, key) == x, (w, key)
    # JointState: measured angle, true speed, applied voltage.
    for i, w in enumerate(WHEELS):
        js_msgs = got["/sp-h/joint_states"]
        assert [m.name[i] for m in js_msgs[:1]] == [w]
        np.testing.assert_array_equal([m.position[i] for m in js_msgs], r.signals[f"motor.{w}.measured_rad"])
        np.testing.assert_array_equal([m.velocity[i] for m in js_msgs], r.signals[f"motor.{w}.speed_rad_s"])
        np.testing.assert_array_equal([m.effort[i] for m in js_msgs], r.signals[f"motor.{w}.applied_v"])
    # Poses and their stamps as the JSON log's foxglove.PoseInFrame.
    for topic in ("/sp-h/chassis/pose", "/sp-h/chassis/reference_pose"):
        for mr, mj in zip(got[topic], js[topic]):
            assert mr.header.frame_id == mj["frame_id"]
            assert (mr.header.stamp.sec, mr.header.stamp.nanosec) == (
                mj["timestamp"]["sec"],
                mj["timestamp"]["nsec"],
            )
            for k in "xyz":
                assert getattr(mr.pose.position, k) == mj["pose"]["position"][k]
            for k in "xyzw":
                assert getattr(mr.pose.orientation, k) == mj["pose"]["orientation"][k]
    for mr, mj in zip(got["/sp-h/chassis/velocity"], js["/sp-h/chassis/velocity"]):
        assert (mr.twist.linear.x, mr.twist.linear.y, mr.twist.angular.z) == (
            mj["vx_m_s"],
            mj["vy_m_s"],
            mj["yaw_rate_rad_s"],
        )
    for mr, mj in zip(got["/sp-h/chassis/state"], js["/sp-h/chassis/state"]):
        for key, x in mj.items():
            assert getattr(mr, key) == x, key
    (tf,) = got["/tf"]
    (tfj,) = js["/tf"]
    (t,) = tf.transforms
    assert (t.header.frame_id, t.child_frame_id) == (tfj["parent_frame_id"], tfj["child_frame_id"])
    for k in "xyzw":
        assert getattr(t.transform.rotation, k) == tfj["rotation"][k]


def test_mcap_ros2_support_decodes_every_message(logs: Tuple[Path, Path, sph.SimResult]) -> None:
    reader = pytest.importorskip("mcap.reader")
    decoder = pytest.importorskip("mcap_ros2.decoder")
    pj, pr, _r = logs
    js = json_messages(pj)
    counts: Dict[str, int] = {}
    with open(pr, "rb") as f:
        mr = reader.make_reader(f, decoder_factories=[decoder.DecoderFactory()])
        assert mr.get_header().profile == "ros2"
        for schema, channel, _message, msg in mr.iter_decoded_messages(log_time_order=False):
            assert schema.encoding == "ros2msg" and channel.message_encoding == "cdr"
            k = counts.get(channel.topic, 0)
            counts[channel.topic] = k + 1
            if "/motor/" in channel.topic or channel.topic.endswith("/chassis/state"):
                for key, x in js[channel.topic][k].items():
                    assert getattr(msg, key) == x, (channel.topic, key)
    # Every message: the JSON log's topics (one JointState more per sample).
    assert {t: len(v) for t, v in js.items()} == {t: c for t, c in counts.items() if t != "/sp-h/joint_states"}
    assert counts["/sp-h/joint_states"] == counts["/sp-h/motor/fl"]


def test_read_log_reads_both_encodings_alike(logs: Tuple[Path, Path, sph.SimResult]) -> None:
    pj, pr, r = logs
    lj, lr = sph.read_log(pj), sph.read_log(pr)
    a, b = lj.runs["sp-h"], lr.runs["sp-h"]
    assert a.metrics == b.metrics == r.metrics
    assert a.signals.keys() == b.signals.keys()
    for k, v in a.signals.items():
        np.testing.assert_array_equal(b.signals[k], v, err_msg=k)
    assert b.channels["/sp-h/chassis/pose"]["schema"] == "geometry_msgs/msg/PoseStamped"


def test_a_bad_log_format_is_a_value_error_naming_it(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="log_format"):
        sph.simulate(sph.Scenario("paper", SHORT), "sp-h", out=tmp_path / "x.mcap", log_format="rosbag")
    assert not (tmp_path / "x.mcap").exists()
