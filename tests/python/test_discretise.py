"""The discretised model against scipy: `cont2discrete` (ZOH) for the
undelayed pair, and the matrix exponential over the two sub-intervals
f·Ts and (1−f)·Ts for the fractional delay (modified z-transform)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.linalg import expm
from scipy.signal import cont2discrete

import sph


def ss(a: float, b: float):
    A = np.array([[0.0, 1.0], [0.0, -b]])
    B = np.array([[0.0], [a]])
    return A, B, np.array([[1.0, 0.0]]), np.zeros((1, 1))


def zoh(a: float, b: float, tau: float):
    if tau == 0.0:
        return np.eye(2), np.zeros(2)
    ad, bd, *_ = cont2discrete(ss(a, b), tau, method="zoh")
    return ad, bd[:, 0]


def test_paper_plant_without_delay_matches_cont2discrete() -> None:
    p = sph.Plant.paper().with_delay(0.0)
    m = sph.discretise(p, 0.025)
    ad, bd = zoh(p.a, p.b, 0.025)
    np.testing.assert_allclose(m.phi, ad, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(m.gamma, bd, rtol=1e-12)
    np.testing.assert_allclose(m.gamma_a, bd, rtol=1e-12)
    np.testing.assert_array_equal(m.gamma_b, [0.0, 0.0])
    assert (m.whole, m.samples, m.delay_s) == (0, 0, 0.0)


def test_paper_fractional_delay_split() -> None:
    m = sph.discretise(sph.Plant.paper(), 0.025)
    assert m.whole == 2 and m.samples == 3
    assert m.frac == pytest.approx(0.156, abs=1e-12)
    assert m.delay_s == pytest.approx(0.0539, abs=1e-15)
    # An exact multiple is stored as whole = n − 1, frac = 1.
    m2 = sph.discretise(sph.Plant.paper().with_delay(0.05), 0.025)
    assert (m2.whole, m2.frac, m2.samples) == (1, 1.0, 2)


@settings(max_examples=60, deadline=None)
@given(
    a=st.floats(1.0, 1e4),
    b=st.floats(0.0, 200.0),
    ts=st.floats(1e-3, 0.1),
    delay_samples=st.floats(0.0, 8.0),
)
def test_modified_z_transform_matches_scipy(a, b, ts, delay_samples) -> None:
    p = sph.Plant(a, b=b, delay_s=delay_samples * ts)
    m = sph.discretise(p, ts)
    # Undelayed pair: cont2discrete.
    ad, bd = zoh(a, b, ts)
    np.testing.assert_allclose(m.phi, ad, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(m.gamma, bd, rtol=1e-9, atol=1e-15)
    # Delayed: u[k−n] acts for the last (1−f)·Ts, u[k−n−1] for the first f·Ts.
    f = m.frac
    a_late, g_late = zoh(a, b, (1.0 - f) * ts)
    _, g_early = zoh(a, b, f * ts)
    np.testing.assert_allclose(m.gamma_a, g_late, rtol=1e-9, atol=1e-15)
    np.testing.assert_allclose(m.gamma_b, a_late @ g_early, rtol=1e-9, atol=1e-15)
    assert (m.whole + f) * ts == pytest.approx(p.delay_s, rel=1e-9, abs=1e-15)


def test_augmented_expm_agrees_with_the_recursion() -> None:
    # Drive the recursion with a random input sequence and compare with the
    # exact solution through the augmented matrix exponential, input
    # switching at j·Ts + L.
    p = sph.Plant(1500.0, b=25.0, delay_s=0.0617)
    ts = 0.02
    m = sph.discretise(p, ts)
    rng = np.random.default_rng(1)
    u = rng.uniform(-3, 3, 40)
    n = m.whole

    def get(k: int) -> float:
        return u[k] if k >= 0 else 0.0

    x = np.zeros(2)
    M = np.zeros((3, 3))
    M[0, 1], M[1, 1], M[1, 2] = 1.0, -p.b, p.a
    z = np.zeros(3)
    t = 0.0
    switches = [(j * ts + p.delay_s, u[j]) for j in range(len(u))]
    for k in range(len(u)):
        x = m.phi @ x + m.gamma_a * get(k - n) + m.gamma_b * get(k - n - 1)
        t_end = (k + 1) * ts
        while switches and switches[0][0] <= t_end:
            ts_, uu = switches.pop(0)
            z = expm(M * (ts_ - t)) @ z
            z[2] = uu
            t = ts_
        z = expm(M * (t_end - t)) @ z
        t = t_end
        np.testing.assert_allclose(x, z[:2], rtol=1e-10, atol=1e-12)


def test_h_coefficients_every_method_keeps_the_dc_slope() -> None:
    k, lam, ts = 0.015535, 0.05, 0.025
    a, b = sph.h_coefficients(k, lam, ts)
    assert a == pytest.approx((2 * lam - ts) / (2 * lam + ts))
    assert b == pytest.approx(2 * k / (2 * lam + ts))
    for method in ("tustin", "backward-euler", "matched-pole"):
        a, b = sph.h_coefficients(k, lam, ts, method)
        # h[k] = a·h[k−1] + b·Δm: under Δm = Ts per sample h → b·Ts/(1 − a) = k.
        assert b * ts / (1 - a) == pytest.approx(k, rel=1e-12), method
    with pytest.raises(ValueError, match="h_method"):
        sph.h_coefficients(k, lam, ts, "zoh")
    with pytest.raises(ValueError, match="lam"):
        sph.h_coefficients(k, 0.0, ts)
