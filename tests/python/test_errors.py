"""Every bad argument raises ValueError (sph.ParameterError) or TypeError
with a clear message; no input reaches a Rust panic.

A Rust panic would surface as pyo3's PanicException, which derives from
BaseException, not Exception: the property tests below only accept
ValueError and TypeError, so a panic (or any other exception) fails them.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import sph

P = sph.Plant.paper()

# Anything a caller might pass where a number is expected.
floats = st.floats(allow_nan=True, allow_infinity=True)
numbers = st.one_of(
    floats,
    st.integers(min_value=-(10**400), max_value=10**400),
    st.sampled_from([0.0, -0.0, 1e-300, -1e-300, 1e308, -1e308, 5e-324]),
)
anything = st.one_of(
    numbers,
    st.none(),
    st.text(max_size=5),
    st.booleans(),
    st.complex_numbers(allow_nan=True, allow_infinity=True),
    st.lists(st.floats(), max_size=3),
)
maybe_number = st.one_of(st.none(), numbers)
small_ok = st.floats(1e-3, 1e3)

SETTINGS = settings(
    max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow]
)


def call(f, *args, **kwargs):
    """Calls f; returns the result, or None if it raised ValueError/TypeError
    with a non-empty message. Anything else propagates and fails the test."""
    try:
        return f(*args, **kwargs)
    except (ValueError, TypeError) as e:
        assert str(e), f"empty message from {f}"
        return None


@SETTINGS
@given(a=anything, b=anything, d=anything)
def test_plant_constructor(a, b, d) -> None:
    p = call(sph.Plant, a, b=b, delay_s=d)
    if p is not None:
        assert p.a > 0 and p.b >= 0 and p.delay_s >= 0
        assert all(math.isfinite(x) for x in (p.a, p.b, p.delay_s))


@SETTINGS
@given(m=anything, d=anything)
def test_for_mass(m, d) -> None:
    call(sph.Plant.for_mass, m, delay_s=d)
    mp = sph.MotorPhysics.paper()
    call(mp.slope_load_v, m, d)
    call(mp.slope_from_load_v, m, d)
    call(mp.slope_from_disturbance_rad, m, d)
    call(mp.inertia_kg_m2, m)


@SETTINGS
@given(args=st.lists(anything, min_size=5, max_size=5))
def test_motor_physics_constructor(args) -> None:
    call(sph.MotorPhysics, *args)


@SETTINGS
@given(
    a=st.one_of(small_ok, numbers),
    b=st.one_of(st.floats(0, 100), numbers),
    d=st.one_of(st.floats(0, 0.2), numbers),
    ts=st.one_of(st.floats(1e-3, 0.1), numbers),
    kp=maybe_number,
    kd=numbers,
    lam=st.one_of(st.floats(1e-3, 1), numbers),
    tf=numbers,
    limit=numbers,
    method=st.sampled_from(["tustin", "backward-euler", "matched-pole", "zoh", ""]),
    poles=st.one_of(st.none(), st.tuples(numbers, numbers), st.complex_numbers(), anything),
)
def test_sph_constructor(a, b, d, ts, kp, kd, lam, tf, limit, method, poles) -> None:
    plant = call(sph.Plant, a, b=b, delay_s=d)
    if plant is None:
        return
    kw = dict(ts=ts, kp=kp, kd=kd, lam=lam, tf=tf, h_method=method, output_limit_v=limit)
    if poles is not None:
        kw.update(kp=None, kd=0.0, poles=poles)
    c = call(sph.SPH, plant, **kw)
    if c is not None:
        v = call(c.step, 1.0, 0.0)
        assert v is None or math.isfinite(v)
    call(sph.SP, plant, ts=ts, kp=kp, kd=kd, tf=tf, output_limit_v=limit)


@SETTINGS
@given(
    b=st.one_of(st.floats(0, 100), numbers),
    ts=st.one_of(st.floats(1e-3, 0.1), numbers),
    gains=st.lists(maybe_number, min_size=7, max_size=7),
    sat=numbers,
    with_friction=st.booleans(),
)
def test_sppid_constructor(b, ts, gains, sat, with_friction) -> None:
    plant = call(sph.Plant, 1631.32, b=b, delay_s=0.0539)
    if plant is None:
        return
    fc = sph.FrictionCompensator() if with_friction else None
    c = call(sph.SPPID, plant, ts, *gains, saturation_v=sat, friction=fc)
    if c is not None:
        v = call(c.step, 1.0, 0.0)
        assert v is None or math.isfinite(v)


@SETTINGS
@given(
    r=st.lists(numbers, min_size=1, max_size=30),
    y=st.lists(numbers, min_size=1, max_size=30),
    cls=st.sampled_from([sph.SP, sph.SPH, sph.SPPID, sph.SPF, sph.SPIMPACT, sph.DSMCIS]),
    limit=st.sampled_from([8.7, 1e300]),
    jump=st.sampled_from([None, 0.0, 1e-3]),
)
def test_steps_never_panic(r, y, cls, limit, jump) -> None:
    kw = {"saturation_v": limit} if cls is sph.SPPID else {"output_limit_v": limit}
    c = cls(P, friction=sph.FrictionCompensator(), **kw)
    if jump is not None:
        c.max_increment_rad = jump
    for ri, yi in zip(r, y):
        v = call(c.step, ri, yi)
        assert v is None or (math.isfinite(v) and abs(v) <= limit)
    out = call(c.step_many, r, y)
    if out is not None:
        assert np.all(np.isfinite(out)) and np.all(np.abs(out) <= limit)
    call(c.run, r, y)
    call(c.step_counts, int(len(r)), 0.5, -int(len(y)))
    for attr in ("prediction_rad", "model_error_rad", "h_v", "disturbance_estimate_v"):
        # SP has no disturbance estimate: NaN by design.
        assert math.isfinite(getattr(c, attr)) or (attr == "disturbance_estimate_v" and c.name == "sp")


@SETTINGS
@given(args=st.lists(maybe_number, min_size=8, max_size=8), t0=numbers, f=numbers)
def test_comparison_constructors(args, t0, f) -> None:
    kp, kd, l1, l0, kdsw, delta, kc, td = args
    call(sph.SPF, P, 0.025, kp, kd if kd is not None else 0.0, 0.0, f)
    call(sph.SPIMPACT, P, 0.025, kp, 0.0, 0.0, t0)
    c = call(
        sph.DSMCIS, P, 0.025, kp, 0.0, l1, l0, kdsw, delta, kc, kd, td, 8.7
    )
    if c is not None:
        v = call(c.step, 1.0, 0.0)
        assert v is None or math.isfinite(v)
        call(sph.phi, c, [0.1, 1.0])


@SETTINGS
@given(x=anything, y=anything, z=anything, w=anything)
def test_other_entry_points(x, y, z, w) -> None:
    c = sph.SPH(P)
    call(c.step, x, y)
    call(c.step_counts, x, y, z, rad_per_count=w)
    call(c.step_many, x, y)
    call(c.run, x, y)
    try:
        c.max_increment_rad = x
    except (ValueError, TypeError):
        pass
    call(sph.discretise, P, x)
    call(sph.h_coefficients, x, y, z)
    call(sph.h_coefficients, 0.01, 0.05, 0.025, x)
    call(sph.h_gain, P, x, y)
    call(sph.disturbance_scale, P, x, y)
    call(sph.pid_pole_placement, P, x, y)
    call(sph.pd_from_poles, P, x)
    call(sph.pd_from_poles, P, (x, y))
    fc = call(sph.FrictionCompensator, x, y, z)
    if fc is not None:
        call(fc.compensate, x, y, z)
        call(fc.compensate_many, [x], [y])
    call(sph.FrictionCompensator, in_band=x)
    call(sph.SPH, x)
    call(sph.SPH, P, friction=x)
    call(P.with_delay, x)
    call(sph.phi, c, x)
    call(sph.delta, P, P, x)
    call(sph.inertia_mismatch, P, x)
    call(sph.simulate_linear, c, None, x if isinstance(x, float) and abs(x) < 2 else 1.0, y)


def test_messages_name_the_parameter() -> None:
    cases = [
        (lambda: sph.Plant(float("nan"), b=1, delay_s=0), "a", "finite"),
        (lambda: sph.Plant(1, b=-1, delay_s=0), "b", ">= 0"),
        (lambda: sph.Plant(1, b=1, delay_s=-0.1), "delay_s", ">= 0"),
        (lambda: sph.SPH(P, ts=0.0), "ts", "> 0"),
        (lambda: sph.SPH(P, kp=-1.0), "kp", "> 0"),
        (lambda: sph.SPH(P, lam=0.0), "lam", "> 0"),
        (lambda: sph.SPH(P, tf=-1.0), "tf", ">= 0"),
        (lambda: sph.SPH(P, output_limit_v=0.0), "output_limit_v", "> 0"),
        (lambda: sph.SPH(P, h_method="zoh"), "h_method", "tustin"),
        (lambda: sph.SPH(P, ts=1e-4), "delay_s", "512 samples"),
        (lambda: sph.SPPID(P, saturation_v=-1.0), "saturation_v", "> 0"),
        (lambda: sph.SPPID(P, ki=0.0), "ki", "> 0"),
        (lambda: sph.SPPID(sph.Plant(1.0, b=0.0, delay_s=0.0)), "b", "pass it explicitly"),
        (lambda: sph.SPH(P).step(float("inf"), 0.0), "reference_rad", "finite"),
        (lambda: sph.SPH(P).step(0.0, float("nan")), "measured_rad", "finite"),
        (lambda: sph.SPH(P).step_many([0.0, np.nan], [0.0, 0.0]), "reference_rad", "[1]"),
        (lambda: sph.SPH(P).step_many([0.0], [0.0, 0.0]), "measured_rad", "same length"),
        (lambda: sph.FrictionCompensator(min_v=-1.0), "min_v", ">= 0"),
        (lambda: sph.Plant(10**400, b=1.0, delay_s=0.0), "a", "too large"),
    ]
    for f, param, text in cases:
        with pytest.raises(sph.ParameterError) as ei:
            f()
        assert isinstance(ei.value, ValueError)
        assert ei.value.param == param, (ei.value, param)
        assert text in str(ei.value), (str(ei.value), text)
        assert str(ei.value).startswith(param), (str(ei.value), param)


def test_type_errors() -> None:
    with pytest.raises(TypeError):
        sph.Plant("1", b=2, delay_s=3)  # type: ignore[arg-type]
    with pytest.raises(TypeError):
        sph.SPH(object())  # type: ignore[arg-type]
    with pytest.raises(TypeError):
        sph.SPH(P, friction=3)  # type: ignore[arg-type]
    with pytest.raises(TypeError):
        sph.SPH(P).step_many(np.zeros((2, 2)), np.zeros((2, 2)))
    with pytest.raises(TypeError):
        sph.SPH(P).step_counts(1.5, 0)  # type: ignore[arg-type]
    with pytest.raises(TypeError):
        sph.Controller()  # type: ignore[call-arg]
