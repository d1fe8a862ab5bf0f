"""The robot simulator bindings: scenarios, runs, MCAP logs (read back with
the `mcap` PyPI package and with `sph.read_log`) and Monte Carlo sweeps."""

from __future__ import annotations

import json
import math
import pickle
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import sph

if TYPE_CHECKING:
    from conftest import DrawOverrides

# A short version of the paper's experiment: 10 cm up the 15° ramp.
SHORT = {"trajectory.distance_m": 0.1, "trajectory.hold_s": 0.5}
METRIC_KEYS = {
    "scheme",
    "scenario",
    "friction",
    "sse_mm",
    "rmse_mm",
    "max_error_mm",
    "hold_band_mm",
    "saturated_fraction",
    "slope_estimate_deg",
    "along_track_sse_mm",
    "encoder_sse_mm",
    "yaw_sse_deg",
    "wheel_encoder_sse_pulses",
    "wheel_in_band_fraction",
    "hold_breakaways",
    "duration_s",
}


@pytest.fixture(scope="module")
def short() -> sph.Scenario:
    return sph.Scenario("paper", SHORT)


def test_scenarios() -> None:
    assert "paper" in sph.Scenario.BUILTIN_NAMES and "flat" in sph.Scenario.BUILTIN_NAMES
    p = sph.Scenario()
    assert p == sph.Scenario("paper") and p.name == "paper" and p.scheme == "sp-h"
    assert p.total_mass_kg == pytest.approx(7.08)
    assert p.duration_s == pytest.approx(13.5, abs=0.1)  # 10.5 s of motion + 3 s hold
    flat = sph.Scenario("flat")
    assert flat.to_dict()["terrain"]["slope_deg"] == 0.0
    d = sph.Scenario({"base": "flat", "terrain": {"slope_deg": 5.0}, "robot.payload_kg": 1.0})
    assert d.to_dict()["terrain"]["slope_deg"] == 5.0 and d.total_mass_kg == pytest.approx(4.8)
    o = p.with_overrides({"terrain.slope_deg": 10, "controller": {"scheme": "sp-pid"}})
    assert o.to_dict()["terrain"]["slope_deg"] == 10.0 and o.scheme == "sp-pid"
    assert p.to_dict()["terrain"]["slope_deg"] == 15.0  # immutable
    assert sph.Scenario(toml=o.to_toml()) == o
    assert pickle.loads(pickle.dumps(o)) == o
    assert sph.Scenario(o) == o
    np_override = p.with_overrides({"spread.torque_constant_scale": np.array([1.0, 1.1, 0.9, 1.0])})
    assert np_override.to_dict()["spread"]["torque_constant_scale"][1] == pytest.approx(1.1)


def test_scenario_from_a_toml_file(tmp_path: Path) -> None:
    f = tmp_path / "steep.toml"
    f.write_text('base = "light"\n[terrain]\nslope_deg = 20.0\n')
    s = sph.Scenario(f)
    assert s.name == "steep" and s.to_dict()["terrain"]["slope_deg"] == 20.0
    assert s.total_mass_kg == pytest.approx(3.8)
    assert sph.Scenario(str(f)) == s
    with pytest.raises(FileNotFoundError):
        sph.Scenario(tmp_path / "missing.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text("[terrain\nslope_deg = 1\n")
    with pytest.raises(sph.ParameterError, match="bad.toml:1"):
        sph.Scenario(bad)


def test_scenario_errors_name_the_key() -> None:
    cases = [
        ({"terrain.slope_deg": 60.0}, "terrain.slope_deg"),
        ({"terrain": {"slop_deg": 1.0}}, "terrain"),
        ({"controller.scheme": "pid"}, "scheme"),
        ({"robot.mass_kg": -1.0}, "robot.mass_kg"),
        ({"base": "nowhere"}, "scenario"),
        ({"friction.in_band": "sometimes"}, "friction.in_band"),
    ]
    for d, key in cases:
        with pytest.raises(sph.ParameterError) as ei:
            sph.simulate(sph.Scenario(d) if "scheme" not in key else d)
        assert key in str(ei.value), (d, str(ei.value))
    with pytest.raises(sph.ParameterError, match="unknown built-in"):
        sph.Scenario("no-such-scenario")
    with pytest.raises(TypeError):
        sph.Scenario(3.5)
    with pytest.raises(TypeError):
        sph.Scenario({"terrain": {"slope_deg": object()}})
    with pytest.raises(TypeError):
        sph.Scenario({1: 2})
    with pytest.raises(sph.ParameterError, match="toml"):
        sph.Scenario("paper", toml="x = 1")


def test_simulate(short: sph.Scenario) -> None:
    r = sph.simulate(short, "sp-h")
    assert isinstance(r, sph.SimResult) and r.scheme == "sp-h"
    assert set(r.metrics) == METRIC_KEYS
    assert r.scenario == short.with_overrides({"controller.scheme": "sp-h"})
    t = r.time_s
    assert np.allclose(np.diff(t), 0.025)
    n = len(t)
    assert all(len(v) == n for v in r.signals.values())
    assert {"motor.fl.applied_v", "motor.br.disturbance_estimate_v", "chassis.x_m"} <= set(r.signals)
    assert np.all(np.abs(r["motor.fl.applied_v"]) <= 8.7)
    # Up a 15° ramp the robot learns the slope from SP-H's d̂.
    assert r.metrics["slope_estimate_deg"] == pytest.approx(15.0, abs=1.0)
    assert abs(r.metrics["sse_mm"]) < 2.0
    # By name, by dict, the scenario's default scheme; picklable result.
    assert sph.simulate(dict(SHORT), "sp-h").metrics == r.metrics
    assert sph.simulate(short).scheme == "sp-h"
    assert sph.simulate(short, "sp-pid").scheme == "sp-pid"
    q = pickle.loads(pickle.dumps(r))
    np.testing.assert_array_equal(q["chassis.x_m"], r["chassis.x_m"])
    with pytest.raises(sph.ParameterError, match="scheme"):
        sph.simulate(short, "nope")


def test_log_round_trip_with_the_mcap_package(tmp_path: Path, short: sph.Scenario) -> None:
    mcap_reader = pytest.importorskip("mcap.reader")
    out = tmp_path / "run.mcap"
    r = sph.simulate(short, "sp-h", out=out)
    assert out.exists()
    # 1. The mcap package: integrity (CRCs), summary and every message.
    with open(out, "rb") as f:
        sr = mcap_reader.SeekingReader(f, validate_crcs=True)
        summary = sr.get_summary()
        assert summary is not None and summary.statistics is not None
        topics = {c.topic for c in summary.channels.values()}
        assert "/sp-h/motor/fl" in topics and "/tf" in topics
        counts = summary.statistics.channel_message_counts
        by_topic = {summary.channels[cid].topic: k for cid, k in counts.items()}
        n = len(r.time_s)
        for w in ("fl", "fr", "bl", "br"):
            assert by_topic[f"/sp-h/motor/{w}"] == n
        meta = [m for m in sr.iter_metadata() if m.name == "sph-sim.run"]
        assert len(meta) == 1
    with open(out, "rb") as f:
        applied = []
        times = []
        for _schema, channel, message in mcap_reader.make_reader(f).iter_messages(
            topics=["/sp-h/motor/fl"]
        ):
            d = json.loads(message.data)
            applied.append(d["applied_v"])
            times.append(message.log_time / 1e9)
    np.testing.assert_allclose(applied, r["motor.fl.applied_v"], rtol=0, atol=1e-12)
    np.testing.assert_allclose(times, r.time_s, atol=1e-9)
    # 2. sph.read_log: the same run, its scenario and metrics.
    log = sph.read_log(out)
    assert isinstance(log, sph.Log) and list(log.runs) == ["sp-h"] and "/tf" in log.channels
    lr = log.runs["sp-h"]
    assert lr.scenario == r.scenario and lr.metrics == r.metrics
    assert set(lr.signals) == set(r.signals)
    for k, v in r.signals.items():
        np.testing.assert_allclose(lr.signals[k], v, rtol=0, atol=1e-12, err_msg=k)
    ch = lr.channels["/sp-h/motor/fl"]
    assert ch["schema"] == "sph.MotorSample"
    np.testing.assert_allclose(ch["applied_v"], applied, atol=1e-12)
    np.testing.assert_allclose(ch["log_time_s"], r.time_s, atol=1e-9)


def test_read_log_errors(tmp_path: Path) -> None:
    with pytest.raises(FileNotFoundError):
        sph.read_log(tmp_path / "nothing.mcap")
    junk = tmp_path / "junk.mcap"
    junk.write_bytes(b"not an mcap file at all")
    with pytest.raises(ValueError, match="junk.mcap"):
        sph.read_log(junk)
    with pytest.raises(TypeError):
        sph.read_log(3)  # type: ignore[arg-type]


def test_sweep(short: sph.Scenario, draw_overrides: DrawOverrides) -> None:
    kw = dict(
        seed=7,
        schemes=["sp-h", "sp-pid"],
        slope_deg=(0.0, 20.0),
        payload_kg=(0.0, 3.28),
        motor_spread=0.1,
        delay_spread_s=0.002,
    )
    a = sph.sweep(short, 6, threads=1, **kw)
    b = sph.sweep(short, 6, threads=2, **kw)
    assert isinstance(a, sph.SweepResult) and a.n == 6 and a.schemes == ["sp-h", "sp-pid"]
    for k, v in a.parameters.items():
        np.testing.assert_array_equal(v, b.parameters[k], err_msg=k)
    for s in a.schemes:
        for k, v in a.metrics[s].items():
            np.testing.assert_array_equal(v, b.metrics[s][k], err_msg=f"{s} {k}")
    p = a.parameters
    assert p["slope_deg"].shape == (6,) and p["torque_constant_scale"].shape == (6, 4)
    assert np.all((p["slope_deg"] >= 0) & (p["slope_deg"] <= 20))
    assert np.all((p["payload_kg"] >= 0) & (p["payload_kg"] <= 3.28))
    assert np.all(np.abs(p["rotor_inertia_scale"] - 1) <= 0.1)
    assert np.all(np.abs(p["delay_offset_s"]) <= 0.002)
    assert len(np.unique(p["slope_deg"])) == 6
    assert a.failures == []
    assert np.all(np.isfinite(a.metrics["sp-h"]["rmse_mm"]))
    # A draw is one run of that scenario: the sweep agrees with simulate.
    one = sph.simulate(short.with_overrides(draw_overrides(p, 2, ["slope_deg", "payload_kg"])), "sp-pid")
    assert a.metrics["sp-pid"]["rmse_mm"][2] == pytest.approx(one.metrics["rmse_mm"], rel=1e-12)
    # Another seed, other draws; results pickle.
    c = sph.sweep(short, 6, threads=2, **{**kw, "seed": 8})
    assert not np.array_equal(c.parameters["slope_deg"], a.parameters["slope_deg"])
    q = pickle.loads(pickle.dumps(a))
    np.testing.assert_array_equal(q.metrics["sp-h"]["sse_mm"], a.metrics["sp-h"]["sse_mm"])
    assert sph.sweep(short, 0).n == 0


def test_sweep_errors(short: sph.Scenario) -> None:
    with pytest.raises(sph.ParameterError, match="slope_deg"):
        sph.sweep(short, 2, slope_deg=(10.0, 5.0))
    with pytest.raises(sph.ParameterError, match="terrain.slope_deg"):
        sph.sweep(short, 2, slope_deg=(0.0, 80.0))
    with pytest.raises(sph.ParameterError, match="motor_spread"):
        sph.sweep(short, 2, motor_spread=1.5)
    with pytest.raises(sph.ParameterError, match="scheme"):
        sph.sweep(short, 2, schemes=["nope"])
    with pytest.raises(sph.ParameterError, match="schemes"):
        sph.sweep(short, 2, schemes=[])
    with pytest.raises(TypeError):
        sph.sweep(short, 2.5)  # type: ignore[arg-type]


values = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(-(10**20), 10**20),
    st.text(max_size=4),
    st.booleans(),
    st.lists(st.floats(-2, 2), max_size=5),
)
keys = st.sampled_from(
    [
        "terrain.slope_deg",
        "robot.mass_kg",
        "robot.payload_kg",
        "motor.delay_s",
        "motor.saturation_v",
        "motor.counts_per_turn",
        "trajectory.distance_m",
        "trajectory.v_max_m_s",
        "controller.ts_s",
        "controller.scheme",
        "friction.min_v",
        "spread.delay_offset_s",
        "sim.substeps",
        "nonsense.key",
    ]
)


@settings(max_examples=60, deadline=None)
@given(overrides=st.dictionaries(keys, values, max_size=3))
def test_any_scenario_override_is_an_error_or_a_run(overrides) -> None:
    base = dict(SHORT)
    base["trajectory.hold_s"] = 0.1
    base.update(overrides)
    try:
        s = sph.Scenario(base)
        if s.duration_s > 5.0 or s.to_dict()["controller"]["ts_s"] < 0.005:
            return  # valid but slow: not what this test is about
        r = sph.simulate(s)
    except (ValueError, TypeError) as e:
        assert str(e)
    else:
        assert set(r.metrics) == METRIC_KEYS
