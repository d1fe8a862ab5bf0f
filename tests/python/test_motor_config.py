"""A motor given by its plant (``[motor] a, b, delay_s, supply_v,
counts_per_turn``) as a Python ``Scenario``: the file the firmware template
is exported from, and the same keys from a dict, with contradictions
refused naming the key."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

import sph

MOTOR_TOML = Path(__file__).resolve().parents[2] / "examples" / "template" / "motor.toml"


def test_the_templates_motor_file_is_a_scenario() -> None:
    s = sph.Scenario(MOTOR_TOML)
    d = s.to_dict()
    m = d["motor"]
    assert (m["a"], m["b"], m["delay_s"], m["supply_v"], m["counts_per_turn"]) == (
        500.0,
        8.0,
        0.12,
        12.0,
        1024,
    )
    assert d["controller"]["output_limit_v"] == 11.0
    # One delay: the physics model's delay is the motor's.
    assert d["model"]["delay_s"] == 0.12
    # A short run of it ends at rest near the target.
    short = s.with_overrides({"trajectory.distance_m": 0.05, "trajectory.hold_s": 2.0})
    r = sph.simulate(short)
    assert math.isfinite(r.metrics["sse_mm"]) and abs(r.metrics["sse_mm"]) < 1.0


def test_plain_keys_from_a_dict_and_their_rules() -> None:
    s = sph.Scenario({"motor.a": 2400, "motor.b": 30, "motor.delay_s": 0.018, "motor.supply_v": 24})
    assert s.to_dict()["motor"]["supply_v"] == 24.0
    # motor.saturation_v is read as the old name of motor.supply_v.
    assert sph.Scenario({"motor.saturation_v": 10}).to_dict()["motor"]["supply_v"] == 10.0
    for keys, name in [
        ({"motor.a": 500, "motor.b": 8, "motor.rotor_inertia_kg_m2": 1e-5}, "motor.rotor_inertia_kg_m2"),
        ({"motor.b": 8}, "motor.b"),
        ({"model.delay_s": 0.2}, "model.delay_s"),
        ({"motor.saturation_v": 10, "motor.supply_v": 12}, "motor.saturation_v"),
    ]:
        with pytest.raises(ValueError, match=name.replace(".", r"\.")):
            sph.Scenario(keys)
