"""The Python API surface: plants and physics, the controllers' step API,
signals, copies, pickling, the friction compensator."""

from __future__ import annotations

import copy
import math
import pickle
import threading

import numpy as np
import pytest

import sph

P = sph.Plant.paper()
SCHEMES = [sph.SP, sph.SPH, sph.SPPID, sph.SPF, sph.SPIMPACT, sph.DSMCIS]


def test_plant_paper_and_payload() -> None:
    assert (P.a, P.b, P.delay_s) == (1631.32, 19.97, 0.0539)
    assert P.velocity_gain == pytest.approx(1631.32 / 19.97)
    p38 = sph.Plant.for_mass(3.8)
    assert p38.a == pytest.approx(P.a, rel=1e-12) and p38.b == pytest.approx(P.b, rel=1e-12)
    heavy = sph.Plant.for_mass(7.08, delay_s=0.06)
    assert heavy.a == pytest.approx(1362, abs=3) and heavy.b == pytest.approx(16.7, abs=0.05)
    assert heavy.delay_s == 0.06
    assert heavy.a / heavy.b == pytest.approx(P.a / P.b)
    assert sph.MotorPhysics.paper().plant(7.08) == sph.Plant.for_mass(7.08)
    assert P == sph.Plant(1631.32, b=19.97, delay_s=0.0539, counts_per_turn=4) and P != P.with_delay(0.05)
    assert hash(P) == hash(sph.Plant(1631.32, b=19.97, delay_s=0.0539, counts_per_turn=4))
    assert len({P, sph.Plant.paper(), P.with_delay(0.0)}) == 2
    assert eval(repr(P), {"Plant": sph.Plant}) == P
    with pytest.raises(AttributeError):
        P.a = 2.0  # type: ignore[misc]


def test_motor_physics() -> None:
    m = sph.MotorPhysics.paper()
    assert m.gear_ratio == 75 and m.wheel_radius_m == 0.038
    assert m.travel_m_per_rad == pytest.approx(0.038 / 75)
    assert m.inertia_kg_m2(3.8) == pytest.approx(m.torque_constant_nm_per_v / P.a)
    v = m.slope_load_v(7.08, math.radians(15))
    assert v == pytest.approx(1.31, abs=0.01)
    assert m.slope_from_load_v(v, 7.08) == pytest.approx(math.radians(15))
    assert m.slope_from_disturbance_rad(-v, 7.08) == pytest.approx(math.radians(15))
    with pytest.raises(sph.ParameterError, match="load_v"):
        m.slope_from_load_v(100.0, 7.08)
    m2 = sph.MotorPhysics(1e-3, 1e-6, 2e-5, 50.0, 0.05)
    assert m2.plant(2.0).a == pytest.approx(1e-3 / (1e-6 + 2 * 0.05**2 / (4 * 50**2)))
    assert sph.Plant.for_mass(2.0, physics=m2) == m2.plant(2.0)
    assert sph.MotorPhysics.PAPER_ROBOT_MASS_KG == 3.8


@pytest.mark.parametrize("cls", SCHEMES)
def test_step_api(cls) -> None:
    c = cls(P)
    assert isinstance(c, sph.Controller)
    assert c.name == {
        sph.SP: "sp",
        sph.SPH: "sp-h",
        sph.SPPID: "sp-pid",
        sph.SPF: "sp-f",
        sph.SPIMPACT: "sp-impact",
        sph.DSMCIS: "dsmc-is",
    }[cls]
    assert c.ts == 0.025 and c.model == P and c.delay_samples == 3
    v = c.step(math.pi, 0.0)
    assert isinstance(v, float) and v > 0
    assert c.applied_v == v and c.reference_rad == math.pi and c.measured_rad == 0.0
    s = c.signals
    assert set(s) == {
        "reference_rad",
        "measured_rad",
        "prediction_rad",
        "model_error_rad",
        "h_v",
        "command_v",
        "applied_v",
        "linear_v",
        "disturbance_estimate_v",
    }
    for k, val in s.items():
        np.testing.assert_equal(getattr(c, k), val)  # SP's d̂: NaN in both
    assert math.isnan(s["disturbance_estimate_v"]) is (cls is sph.SP)
    c.step(math.pi, 0.1)
    c.reset()
    assert c.applied_v == 0.0
    assert c.step(math.pi, 0.0) == v  # reset is back to construction
    with pytest.raises(AttributeError):
        c.kp = 1.0  # type: ignore[misc]


def test_first_sample_is_kp_times_error() -> None:
    c = sph.SPH(P)
    assert c.step(math.pi, 0.0) == pytest.approx(c.kp * math.pi, rel=1e-12)
    assert c.kp == pytest.approx(0.0611163, rel=1e-6)


def test_sph_internal_signals_under_a_disturbance() -> None:
    # A plant at rest that does not move while the controller pushes: the
    # model error grows, H reacts, d̂ follows.
    c = sph.SPH(P)
    for _ in range(10):
        c.step(0.0, 0.0)
    assert c.h_v == 0.0 and c.model_error_rad == 0.0
    c.step(0.0, -0.5)
    assert c.model_error_rad == pytest.approx(-0.5)
    assert c.h_v == pytest.approx(c.h_coefficients[1] * -0.5)
    assert c.disturbance_estimate_v == pytest.approx(c.disturbance_scale * c.h_v)
    assert c.prediction_rad == pytest.approx(-0.5)  # δ = 0: no input yet


@pytest.mark.parametrize("cls", SCHEMES)
def test_step_many_equals_step_and_run(cls) -> None:
    rng = np.random.default_rng(3)
    r = np.cumsum(rng.normal(0, 0.5, 300))
    y = r + rng.normal(0, 0.2, 300)
    a, b, c = cls(P), cls(P), cls(P)
    v = a.step_many(r, y)
    assert v.dtype == np.float64 and v.shape == (300,)
    np.testing.assert_array_equal(v, [b.step(ri, yi) for ri, yi in zip(r, y)])
    out = c.run(list(r), y.astype(np.float32).astype(np.float64))
    assert set(out) == set(a.signals)
    np.testing.assert_array_equal(out["reference_rad"], r)
    np.testing.assert_equal(a.signals, b.signals)  # NaN-aware: SP has no d̂
    # The state carried over: the next sample agrees too.
    assert a.step(1.0, 0.0) == b.step(1.0, 0.0)
    assert len(a.step_many([], [])) == 0


def test_step_many_releases_the_gil() -> None:
    cs = [sph.SPH(P) for _ in range(4)]
    r = np.linspace(0, 100, 200_000)
    out = [None] * 4

    def work(i: int) -> None:
        out[i] = cs[i].step_many(r, r * 0.99)

    ts = [threading.Thread(target=work, args=(i,)) for i in range(4)]
    for t in ts:
        t.start()
    for t in ts:
        t.join()
    for o in out[1:]:
        np.testing.assert_array_equal(o, out[0])


@pytest.mark.parametrize("cls", SCHEMES)
def test_copy_keeps_state_and_pickle_rebuilds(cls) -> None:
    c = cls(P, friction=sph.FrictionCompensator())
    for k in range(20):
        c.step(1.0 + k, 0.5 * k)
    for d in (c.copy(), copy.copy(c), copy.deepcopy(c)):
        assert type(d) is cls
        np.testing.assert_equal(d.signals, c.signals)
        assert d.step(30.0, 12.0) == c.copy().step(30.0, 12.0)
    p = pickle.loads(pickle.dumps(c))
    assert type(p) is cls and repr(p) == repr(c)
    fresh = cls(P, friction=sph.FrictionCompensator())
    assert p.step(1.0, 0.0) == fresh.step(1.0, 0.0)


def test_reprs_round_trip() -> None:
    ns = {n: getattr(sph, n) for n in sph.__all__}
    for c in (
        sph.SP(P),
        sph.SPH(P, friction=sph.FrictionCompensator.paper()),
        sph.SPPID(P),
        sph.SPF(P, filter_s=0.07),
        sph.SPIMPACT(P, t0_s=0.04),
        sph.DSMCIS(P, kc=0.05),
    ):
        d = eval(repr(c), ns)
        assert repr(d) == repr(c)


def test_presets() -> None:
    for cls in (sph.SP, sph.SPH):
        c = cls.paper()
        assert c.model == P.with_delay(0.05) and c.delay_samples == 2
    assert sph.SPPID.paper().kp == sph.SPPID(P).kp
    h = sph.SPH.paper()
    assert h.kp == pytest.approx(P.b**2 / (4 * P.a))
    assert (h.lam, h.h_method, h.output_limit_v) == (0.05, "tustin", 8.7)


def test_sppid_details() -> None:
    c = sph.SPPID(P)
    num, den = c.prefilter
    assert len(num) == 3 and len(den) == 3
    assert c.command_limit_v == pytest.approx(8.7 - 0.2898)
    assert c.saturation_v == 8.7
    assert c.pole_rad_s == pytest.approx(-P.b / 2)
    assert c.tracking_time_s == pytest.approx(max(math.sqrt(c.kp / c.ki * c.kd / c.kp), 0.025))
    # Without friction the command limit is the output limit.
    assert c.step(1e6, 0.0) == pytest.approx(8.7 - 0.2898)
    f = sph.SPPID(P, friction=sph.FrictionCompensator(coulomb_v=0.5))
    assert f.command_limit_v == pytest.approx(8.2)
    assert f.step(1e6, 0.0) == pytest.approx(8.7)
    with pytest.raises(sph.ParameterError, match="prefilter"):
        sph.SPPID(P, pole_rad_s=-5.0, tf=0.05)


def test_saturation_and_friction_in_step() -> None:
    c = sph.SPH(P, output_limit_v=5.0)
    assert c.step(1e4, 0.0) == 5.0
    fc = sph.FrictionCompensator.paper("hold-last")
    c = sph.SPH(P, friction=fc)
    assert c.friction is not None and c.friction.in_band == "hold-last"
    v = c.step(5.0, 0.0)  # Kp·5 = 0.31 V: |V_r| + V_f^K ≤ 0.9 → the minimum kick
    assert v == pytest.approx(0.9)
    assert c.linear_v == pytest.approx(c.command_v)
    assert sph.SPH(P).friction is None
    with pytest.raises(sph.ParameterError, match="min_v"):
        sph.SPH(P, output_limit_v=0.5, friction=fc)


def test_a_blocked_wheel_is_a_stall_fault() -> None:
    # Encoder stuck at 0 counts, the reference 20 counts ahead and standing
    # still: the pulse ladder climbs to saturation, 8 saturated pulses
    # later the drive gives up (±V_f^min) and says "stall"; an edge ends it.
    c = sph.SPH(P, friction=sph.FrictionCompensator())
    v = 0.0
    for _ in range(400):
        v = c.step_counts(20, 0.0, 0)
    assert c.fault_active and c.last_fault == "stall" and c.fault_count == 0
    assert abs(v) <= 0.9
    c.step_counts(20, 0.0, 1)
    assert not c.fault_active


def test_encoder_jump_is_a_fault_not_an_error() -> None:
    c = sph.SPH(P)
    assert c.max_increment_rad == pytest.approx(3 * P.a / P.b * 8.7 * 0.025)
    c.step(0.0, 0.0)
    assert c.step(0.0, 1e3) == 0.0
    assert c.fault_active and c.fault_count == 1 and c.last_fault == "encoder-jump"
    c.step(0.0, 1e3)  # re-synchronised: accepted with zero increments
    assert not c.fault_active
    c.max_increment_rad = 0.0  # no limit
    assert c.max_increment_rad > 1e300
    c.step(0.0, -1e3)
    assert not c.fault_active and c.fault_count == 1


def test_overflow_raises_and_leaves_the_state() -> None:
    c = sph.SPH(P, output_limit_v=1e308)
    c.max_increment_rad = 0.0
    c.step(1.0, 0.0)
    before = c.signals
    with pytest.raises(ValueError, match="finite"):
        c.step(1e308, -1e308)
    np.testing.assert_equal(c.signals, before)
    with pytest.raises(ValueError, match="sample 1"):
        c.step_many([1.0, 1e308], [0.0, -1e308])
    np.testing.assert_equal(c.signals, before)


@pytest.mark.parametrize("cls", SCHEMES)
def test_a_refused_call_is_undone_after_many_accepted_ones(cls) -> None:
    # Steps work in place; a refused call is undone from a checkpoint taken
    # every so many calls plus the calls since. Whatever the number of calls
    # before it, a refused one must leave exactly the state a copy taken
    # just before it has: same signals, same outputs from then on.
    kw = {"saturation_v": 1e308, "command_limit_v": 1e308} if cls is sph.SPPID else {"output_limit_v": 1e308}
    c = cls(P, friction=sph.FrictionCompensator(), **kw)
    c.max_increment_rad = 0.0
    rng = np.random.default_rng(3)
    for calls in (1, 127, 128, 129, 300, 1023, 1024, 1025):
        for _ in range(calls):
            c.step(float(rng.normal(0, 30)), float(rng.normal(0, 30)))
        c.step_counts(int(rng.integers(-50, 50)), 0.5, int(rng.integers(-50, 50)))
        before = c.copy()
        with pytest.raises(ValueError, match="finite"):
            c.step(1e308, -1e308)
        with pytest.raises(ValueError, match="sample 2"):
            c.step_many([1.0, 2.0, 1e308], [0.0, 0.5, -1e308])
        with pytest.raises(ValueError, match="sample 1"):
            c.run([1.0, 1e308], [0.0, -1e308])
        np.testing.assert_equal(c.signals, before.signals)
        assert c.fault_count == before.fault_count
        r, y = rng.normal(0, 30, 50), rng.normal(0, 30, 50)
        np.testing.assert_array_equal(c.copy().step_many(r, y), before.copy().step_many(r, y))
    # A reset and a new jump limit are kept by a later undo.
    c.reset()
    c.max_increment_rad = 1e6
    before = c.copy()
    with pytest.raises(ValueError):
        c.step(1e308, -1e308)
    assert c.max_increment_rad == before.max_increment_rad
    assert c.step(1.0, 0.0) == before.step(1.0, 0.0)


def test_step_counts_matches_step() -> None:
    a, b = sph.SPH(P), sph.SPH(P)
    rng = np.random.default_rng(5)
    y = 0
    for k in range(100):
        y += int(rng.integers(-3, 4))
        va = a.step_counts(k, 0.25, y)
        vb = b.step((k + 0.25) * math.pi / 2, y * math.pi / 2)
        assert va == pytest.approx(vb, rel=1e-9, abs=1e-12)
    with pytest.raises(sph.ParameterError, match="rad_per_count"):
        a.step_counts(0, 0.0, 0, rad_per_count=0.0)
    # The order of sph-core and C: an old (reference, measured, frac) call
    # with an integer third argument is refused, not silently reread.
    with pytest.raises(sph.ParameterError, match="reference_frac") as ei:
        a.step_counts(3, 2, 0)
    assert ei.value.param == "reference_frac"
    with pytest.raises(TypeError, match="measured_counts"):
        a.step_counts(3, 2, 0.25)
    # rad_per_count defaults to one count of the model's encoder.
    fine = sph.Plant(P.a, b=P.b, delay_s=P.delay_s, counts_per_turn=1024)
    c, d = sph.SPH(fine), sph.SPH(fine)
    assert c.step_counts(10, 0.5, 3) == pytest.approx(d.step(10.5 * 2 * math.pi / 1024, 3 * 2 * math.pi / 1024), rel=1e-12)
    bare = sph.SPH(sph.Plant(P.a, b=P.b, delay_s=P.delay_s))
    with pytest.raises(sph.ParameterError, match="counts_per_turn") as ei:
        bare.step_counts(1, 0.0, 0)
    assert ei.value.param == "rad_per_count"
    assert bare.step_counts(1, 0.0, 0, rad_per_count=0.01) == pytest.approx(sph.SPH(bare.model).step(0.01, 0.0), rel=1e-12)


def test_friction_compensator_rows_of_eq_38() -> None:
    fc = sph.FrictionCompensator.paper("hold-last")
    assert (fc.min_v, fc.coulomb_v, fc.band_rad) == (0.9, 0.2898, math.pi)
    assert fc.compensate(0.3, 10.0) == 0.9
    assert fc.compensate(-0.3, -10.0) == -0.9
    assert fc.compensate(2.0, 10.0) == pytest.approx(2.2898)
    assert fc.compensate(0.01, 1.0) == pytest.approx(2.2898)  # hold the last
    z = sph.FrictionCompensator.paper("zero")
    assert z.compensate(2.0, 1.0) == 0.0
    ld = sph.FrictionCompensator()
    assert ld.in_band == "hold-load-pulse"
    assert ld.compensate(2.0, 1.0, -1.31) == 1.31
    fc.reset()
    assert fc.compensate(0.01, 1.0) == 0.0
    c = np.array([0.3, 2.0, 0.01, -5.0])
    e = np.array([10.0, 10.0, 1.0, -10.0])
    a, b = sph.FrictionCompensator.paper("hold-last"), sph.FrictionCompensator.paper("hold-last")
    np.testing.assert_array_equal(a.compensate_many(c, e), [b.compensate(ci, ei) for ci, ei in zip(c, e)])
    q = pickle.loads(pickle.dumps(ld))
    assert repr(q) == repr(ld)
    with pytest.raises(sph.ParameterError, match="in_band"):
        sph.FrictionCompensator(in_band="hold")


def test_pickling_values() -> None:
    for obj in (P, sph.MotorPhysics.paper()):
        assert pickle.loads(pickle.dumps(obj)) == obj
    m = sph.discretise(P)
    assert "whole=2" in repr(m)
