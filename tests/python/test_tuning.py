"""The tuning rules (eq. 28, 36), the paper's printed numbers (eq. 37), and
sp-pid's pole placement."""

from __future__ import annotations

import numpy as np
import pytest

import sph

P = sph.Plant.paper()


def test_paper_default_is_a_p_controller() -> None:
    kp, kd = sph.pd_from_poles(P)
    assert kp == pytest.approx(P.b**2 / (4 * P.a), rel=1e-15)
    assert kd == 0.0
    assert kp == pytest.approx(0.061096, rel=5e-4)  # eq. 37 (unrounded B0)


@pytest.mark.parametrize(
    "poles",
    [(-15 + 5j, -15 - 5j), -15 + 5j, complex(-15, -5), (-12.0, -20.0), np.array([-12.0, -20.0])],
)
def test_pd_places_the_poles(poles) -> None:
    kp, kd = sph.pd_from_poles(P, poles)
    roots = np.roots([1.0, P.b + P.a * kd, P.a * kp])
    want = np.atleast_1d(poles)
    if want.size == 1:
        want = np.array([want[0], np.conj(want[0])])
    np.testing.assert_allclose(np.sort_complex(roots), np.sort_complex(want.astype(complex)), rtol=1e-9)


def test_pd_refuses_bad_poles() -> None:
    with pytest.raises(sph.ParameterError, match="p2"):
        sph.pd_from_poles(P, (-1.0, 0.5))
    with pytest.raises(sph.ParameterError, match="re"):
        sph.pd_from_poles(P, 1 + 1j)
    with pytest.raises(sph.ParameterError, match="conjugates"):
        sph.pd_from_poles(P, (-1 + 1j, -2 - 1j))
    with pytest.raises(sph.ParameterError, match="2 entries"):
        sph.pd_from_poles(P, (-1.0, -2.0, -3.0))
    with pytest.raises(sph.ParameterError, match="double pole"):
        sph.pd_from_poles(P, -3.0)
    with pytest.raises(TypeError):
        sph.pd_from_poles(P, ("a", "b"))
    with pytest.raises(TypeError):
        sph.pd_from_poles(P, object())


def test_h_gain_eq_36_and_eq_37() -> None:
    kp = P.b**2 / (4 * P.a)
    assert sph.h_gain(P) == pytest.approx(kp * P.delay_s + P.b / P.a, rel=1e-15)
    # With the 2-sample model delay, the printed k = 0.01529 (eq. 37).
    assert sph.h_gain(P, delay_s=0.05) == pytest.approx(0.01529, abs=1e-5)
    assert sph.SPH.paper().k == pytest.approx(0.01529, abs=1e-5)
    assert sph.SPH(P).k == pytest.approx(sph.h_gain(P), rel=1e-12)
    with pytest.raises(sph.ParameterError, match="kp"):
        sph.h_gain(P, kp=0.0)


def test_disturbance_scale() -> None:
    kp = 0.06
    assert sph.disturbance_scale(P, kp) == pytest.approx(1 / (1 + kp * P.a * P.delay_s / P.b))
    assert sph.disturbance_scale(P.__class__(1.0, b=0.0, delay_s=0.1), kp) == 0.0
    assert sph.SPH(P).disturbance_scale == pytest.approx(sph.disturbance_scale(P, sph.SPH(P).kp))


def test_pid_quadruple_pole_closed_forms() -> None:
    kp, ki, kd, tf = sph.pid_pole_placement(P)
    a, b = P.a, P.b
    assert kp == pytest.approx(7 * b * b / (16 * a), rel=1e-12)
    assert ki == pytest.approx(b**3 / (16 * a), rel=1e-12)
    assert kd == pytest.approx(b / (16 * a), rel=1e-12)
    assert tf == pytest.approx(1 / b)
    # Characteristic polynomial Tf·s⁴ + ... = Tf·(s + B/2)⁴.
    c = np.array([tf, 1 + b * tf, b + a * (kp * tf + kd), a * (kp + ki * tf), a * ki]) / tf
    np.testing.assert_allclose(c, np.poly([-b / 2] * 4), rtol=1e-9)
    ctl = sph.SPPID(P)
    assert (ctl.kp, ctl.ki, ctl.kd, ctl.tf) == pytest.approx((kp, ki, kd, tf))
    with pytest.raises(sph.ParameterError, match="pole_rad_s"):
        sph.pid_pole_placement(P, pole_rad_s=1.0)
    with pytest.raises(sph.ParameterError, match="b = 0"):
        sph.pid_pole_placement(sph.Plant(1.0, b=0.0, delay_s=0.0))
    assert sph.pid_pole_placement(sph.Plant(1.0, b=0.0, delay_s=0.0), -1.0, 0.5)[0] > 0


def test_controller_gains_follow_the_rules() -> None:
    ctl = sph.SPH(P, poles=(-15 + 5j, -15 - 5j), tf=0.01)
    assert (ctl.kp, ctl.kd) == pytest.approx(sph.pd_from_poles(P, -15 + 5j))
    assert ctl.tf == 0.01
    assert sph.SP(P, kp=0.1, kd=0.002).kd == 0.002
    assert sph.SPH(P, kd=0.001).kp == pytest.approx(P.b**2 / (4 * P.a))
    with pytest.raises(sph.ParameterError, match="poles"):
        sph.SPH(P, kp=0.1, poles=(-1.0, -2.0))
