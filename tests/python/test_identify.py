"""sph.identify: least squares (and the paper's eq. 10) on the log of the
open-loop `identify` scenario recover the simulated robot's A, B, L."""

from __future__ import annotations

import math

import numpy as np
import pytest

import sph


def test_identify_recovers_the_simulated_robot() -> None:
    r = sph.simulate("identify")
    t = r.time_s
    assert np.allclose(np.diff(t), 0.001)
    # The scenario is the 3.8-kg robot on flat ground: by construction of
    # the nominal motor (J_m derived from Table 1), Table 1's plant.
    a_true, l_true = 1631.32, 0.0539
    id_ = sph.identify(t, r["motor.fl.applied_v"], r["motor.fl.measured_rad"])
    assert set(id_) >= {"a", "b", "delay_s", "stiction_v", "coulomb_v", "eq10"}
    assert id_["a"] == pytest.approx(a_true, rel=0.02)
    assert id_["b"] == pytest.approx(19.97, rel=0.02)
    assert abs(id_["delay_s"] - l_true) < 0.002
    assert id_["coulomb_v"] == pytest.approx(0.2898, abs=0.03)
    assert id_["stiction_v"] == pytest.approx(0.85, abs=0.03)
    assert set(id_["eq10"]) == {"a", "b", "delay_s"}
    assert math.isfinite(id_["eq10"]["a"])


def test_identify_errors_are_parameter_errors() -> None:
    t = np.arange(20) * 0.001
    with pytest.raises(sph.ParameterError, match="same length"):
        sph.identify(t, t, t[:5])
    with pytest.raises(sph.ParameterError) as ei:
        sph.identify(t, t, np.zeros(20), pulse_rad=0.0)
    assert ei.value.param == "pulse_rad"
    with pytest.raises(sph.ParameterError, match="no voltage step"):
        sph.identify(t, np.ones(20), np.zeros(20))
    with pytest.raises(sph.ParameterError):
        sph.identify(t, t, np.full(20, np.nan))
    with pytest.raises((TypeError, ValueError)):
        sph.identify(t, "volts", t)
