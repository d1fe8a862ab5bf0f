"""Closed loops: a plant written in numpy (exact ZOH, fractional delay, the
input switching mid-sample) drives the bindings' `step`.

Nominal loop of the paper's Fig. 5: π rad reference at t = 0, a 2 V input
step disturbance at t = 2 s (docs/comparison-schemes.md#steady-state-offsets):
- SP-H: zero steady-state error;
- SP: offset d·(1/Kp + A·L/B) = 41.5 rad;
- SP-PID: offset d·A·L/B = 8.81 rad, whatever the gains.
"""

from __future__ import annotations

import math
import pickle

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import sph
from numpy_plant import NumpyPlant, closed_loop

TS = 0.025
D = 2.0
T_D = 2.0


def run(ctl, plant: sph.Plant, t_end_s: float, kind: str = "step", amp: float = D, ts: float = TS):
    p = NumpyPlant(plant.a, plant.b, plant.delay_s, ts)
    return closed_loop(ctl, p, t_end_s, disturbance=(T_D, kind, amp))


def final_error(res) -> float:
    return float(res["r"][-1] - res["y"][-1])


def test_sph_zero_steady_state_error() -> None:
    p = sph.Plant.paper()
    res = run(sph.SPH(p), p, 15.0)
    assert abs(final_error(res)) < 1e-9
    # d̂ converges to the input disturbance (the plant is driven by u + d).
    assert res["d_hat"][-1] == pytest.approx(D, rel=1e-9)
    # It did react: the transient error is not negligible.
    assert np.max(np.abs(res["r"] - res["y"])[int(T_D / TS) :]) > 0.1


def test_sp_offset_is_analytic() -> None:
    p = sph.Plant.paper()
    ctl = sph.SP(p)
    res = run(ctl, p, 30.0)
    expected = D * (1.0 / ctl.kp + p.a * p.delay_s / p.b)
    assert expected == pytest.approx(41.5, abs=0.05)
    # The disturbance pushes the output past the reference: e = r − y < 0.
    assert -final_error(res) == pytest.approx(expected, rel=1e-6)


def test_sppid_offset_is_analytic_whatever_the_gains() -> None:
    p = sph.Plant.paper()
    expected = D * p.a * p.delay_s / p.b
    assert expected == pytest.approx(8.81, abs=0.005)
    for ctl in (sph.SPPID(p), sph.SPPID(p, pole_rad_s=-8.0, tf=0.03)):
        res = run(ctl, p, 40.0)
        assert -final_error(res) == pytest.approx(expected, rel=1e-6), ctl


def test_sp_and_sph_identical_before_the_disturbance() -> None:
    p = sph.Plant.paper()
    a = run(sph.SP(p), p, 4.0)
    b = run(sph.SPH(p), p, 4.0)
    k = int(T_D / TS)
    np.testing.assert_allclose(a["u"][:k], b["u"][:k], rtol=0, atol=1e-12)
    np.testing.assert_allclose(a["y"][: k + 1], b["y"][: k + 1], rtol=0, atol=1e-12)
    assert not np.allclose(a["u"][k + 3 :], b["u"][k + 3 :])


def test_sph_set_point_response_is_the_delay_free_design() -> None:
    # Nominal: y = a²/(s+a)² e^(−Ls) π with a = B/2 (double pole), sampled.
    p = sph.Plant.paper()
    res = run(sph.SPH(p), p, 1.9)
    t = res["t"] - p.delay_s
    a = p.b / 2
    tt = np.clip(t, 0.0, None)
    ideal = math.pi * (1.0 - np.exp(-a * tt) * (1.0 + a * tt))
    # The sampled P loop is not the continuous one, but close at 25 ms.
    assert np.max(np.abs(res["y"] - ideal)) < 0.05 * math.pi


def test_paper_preset_rejects_the_slope_on_the_true_plant() -> None:
    # The preset's model delay is 2 samples (0.05 s) while the plant has
    # 0.0539 s: the zero-offset condition depends only on the model.
    p = sph.Plant.paper()
    ctl = sph.SPH.paper()
    assert ctl.model.delay_s == pytest.approx(0.05)
    res = run(ctl, p, 20.0)
    assert abs(final_error(res)) < 1e-8


def test_sph_unit_ramp_leaves_a_constant_offset() -> None:
    # The linear loop of Fig. 6: no saturation in reach (d reaches 18 V).
    p = sph.Plant.paper()
    res = run(sph.SPH(p, output_limit_v=1e3), p, 20.0, kind="ramp", amp=1.0)
    e = res["r"] - res["y"]
    tail = e[-80:]
    assert np.ptp(tail) < 1e-9
    sp = run(sph.SP(p, output_limit_v=1e3), p, 20.0, kind="ramp", amp=1.0)
    # SP's error under a ramp grows without bound; SP-H's stays put.
    assert abs(sp["r"][-1] - sp["y"][-1]) > 10 * abs(tail[-1])


def test_step_many_replays_the_closed_loop() -> None:
    # step_many is not a closed loop: replaying the recorded measurements
    # reproduces the recorded voltages exactly.
    p = sph.Plant.paper()
    res = run(sph.SPH(p), p, 5.0)
    v = sph.SPH(p).step_many(res["r"], res["y"])
    np.testing.assert_array_equal(v, res["u"])
    sig = sph.SPH(p).run(res["r"], res["y"])
    np.testing.assert_array_equal(sig["applied_v"], res["u"])
    np.testing.assert_array_equal(sig["disturbance_estimate_v"], res["d_hat"])


def test_friction_compensator_in_the_loop_keeps_the_linear_equivalent() -> None:
    # With the compensator, the plant sees V_c = V_r + V_f^K·sign(V_r); if the
    # numpy plant subtracts the same Coulomb voltage, the loop is the linear
    # one outside the band (docs/model-inputs.md: the models are driven by V_r).
    p = sph.Plant.paper()
    fc = sph.FrictionCompensator(min_v=0.0, coulomb_v=0.3, band_rad=0.0)
    ctl = sph.SPH(p, friction=fc)
    lin = sph.SPH(p)
    plant = NumpyPlant(p.a, p.b, p.delay_s, TS)
    ref = NumpyPlant(p.a, p.b, p.delay_s, TS)
    y = yr = 0.0
    for _ in range(60):
        u = ctl.step(math.pi, y)
        ul = lin.step(math.pi, yr)
        assert u == pytest.approx(ul + 0.3 * np.sign(ul), abs=1e-12)
        plant.apply(u - 0.3 * np.sign(u))
        ref.apply(ul)
        y, yr = plant.advance(), ref.advance()
        assert ctl.linear_v == pytest.approx(ul, abs=1e-12)


def test_kick_model_input_picks_what_the_models_see_in_the_kick_row() -> None:
    # Every command below min_v − coulomb_v is a minimum kick (band 0): the
    # plant gets min_v; the models get V_r ("command") or min_v − V_f^K
    # ("plant"), docs/model-inputs.md.
    p = sph.Plant.paper()
    kw = dict(min_v=5.0, coulomb_v=0.3, band_rad=0.0)
    cmd = sph.SPH(p, friction=sph.FrictionCompensator(**kw))
    plant = sph.SPH(p, friction=sph.FrictionCompensator(**kw, kick_model_input="plant"))
    vr = sph.SPH(p).step(1.0, 0.0)
    assert 0.0 < vr < 4.7
    assert cmd.step(1.0, 0.0) == plant.step(1.0, 0.0) == 5.0
    assert cmd.linear_v == pytest.approx(vr, abs=1e-12)
    assert plant.linear_v == pytest.approx(4.7, abs=1e-12)
    fc = sph.FrictionCompensator(kick_model_input="plant")
    assert fc.kick_model_input == "plant" and sph.FrictionCompensator().kick_model_input == "command"
    assert pickle.loads(pickle.dumps(fc)).kick_model_input == "plant"
    with pytest.raises(ValueError, match="kick_model_input"):
        sph.FrictionCompensator(kick_model_input="applied")


@settings(max_examples=12, deadline=None)
@given(
    a=st.floats(200.0, 4000.0),
    b=st.floats(2.0, 60.0),
    delay_samples=st.floats(0.0, 5.0),
    lam=st.floats(0.01, 0.2),
    d=st.floats(-3.0, 3.0).filter(lambda x: abs(x) > 0.1),
    method=st.sampled_from(["tustin", "backward-euler", "matched-pole"]),
)
def test_sph_zero_offset_over_random_plants(a, b, delay_samples, lam, d, method) -> None:
    ts = 0.01
    p = sph.Plant(a, b=b, delay_s=delay_samples * ts)
    # A slow, well-damped design so every random case settles in 30 s and
    # the output stays within the limit.
    pole = -min(b / 2.0, 0.25 / max(p.delay_s, ts))
    ctl = sph.SPH(p, ts=ts, lam=lam, h_method=method, poles=(pole, pole), output_limit_v=1e6)
    res = run(ctl, p, 30.0, amp=d, ts=ts)
    assert abs(final_error(res)) < 1e-6 * max(1.0, abs(d) * a / b)
