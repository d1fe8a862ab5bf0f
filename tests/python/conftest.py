"""Shared fixtures of sph's Python suite (run by scripts/python-tests; the
tests import the installed package `sph`, never the source tree)."""

from __future__ import annotations

from typing import Any, Callable, Dict, Iterable, Mapping

import pytest

# The per-wheel spread keys a sweep draws (each a list of four values).
SPREAD_KEYS = (
    "torque_constant_scale",
    "rotor_inertia_scale",
    "viscous_scale",
    "stiction_scale",
    "coulomb_scale",
    "delay_offset_s",
)

# Sweep parameter names that are not scenario keys, with their scenario key.
PARAMETER_KEYS = {"slope_deg": "terrain.slope_deg", "payload_kg": "robot.payload_kg"}

# Scenario keys that hold whole numbers.
INTEGER_KEYS = frozenset({"sim.substeps"})

DrawOverrides = Callable[[Mapping[str, Any], int, Iterable[str]], Dict[str, Any]]


def _draw_overrides(parameters: Mapping[str, Any], i: int, keys: Iterable[str]) -> Dict[str, Any]:
    out: Dict[str, Any] = {}
    for name in keys:
        key = PARAMETER_KEYS.get(name, name)
        value = parameters[name][i]
        out[key] = int(value) if key in INTEGER_KEYS else float(value)
    out["spread"] = {k: [float(x) for x in parameters[k][i]] for k in SPREAD_KEYS}
    return out


@pytest.fixture(scope="session")
def draw_overrides() -> DrawOverrides:
    """`draw_overrides(result.parameters, i, keys)`: run `i` of a sweep as
    scenario overrides (`Scenario(..., overrides)` or `with_overrides`): the
    drawn `keys` (sweep parameter names such as `slope_deg`, or scenario
    keys) under their scenario key, and the drawn per-wheel spread."""
    return _draw_overrides
