"""The comparison schemes (SP-F, SP-IMPACT, DSMC-IS), the nominal linear
loop of Fig. 5/6 run in Rust (`simulate_linear`), and the robustness
functions Φ (eq. 25) and Δ (eq. 24) — each against an independent numpy
computation."""

from __future__ import annotations

import math
import pickle

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import sph
from numpy_plant import NumpyPlant, closed_loop

P = sph.Plant.paper()
TS = 0.025
BIG = 1e9  # no saturation: the paper's Section 6 comparison is linear


def numpy_run(ctl, plant, t_end_s=20.0, kind="step", amp=2.0, through_delay=False):
    """The numpy loop; `through_delay`: the disturbance enters with the
    control and goes through the plant's delay (eq. 15/20, as sph-design's
    linear loop has it), i.e. it starts L after its onset."""
    p = NumpyPlant(plant.a, plant.b, plant.delay_s, TS)
    onset = 2.0 + (plant.delay_s if through_delay else 0.0)
    return closed_loop(ctl, p, t_end_s, disturbance=(onset, kind, amp))


@pytest.mark.parametrize("cls", [sph.SPF, sph.SPIMPACT])
def test_spf_and_spimpact_reject_a_step(cls) -> None:
    res = numpy_run(cls(P, output_limit_v=BIG), P, 20.0)
    assert abs(res["r"][-1] - res["y"][-1]) < 1e-8


def test_dsmcis_reduces_but_keeps_the_offset() -> None:
    c = sph.DSMCIS(P, output_limit_v=BIG)
    # The final-value theorem in the linear regime: (A0/B0)·(L0 − Kc/Ki),
    # Ki = (K_D/δ)·λ0; the default Kc = Ki·L0/2 halves the SP+PI offset.
    ki = c.switching_gain_v / c.boundary_rad_s * c.lambda0_per_s2
    assert c.step_offset_per_v == pytest.approx(P.a / P.b * (P.delay_s - c.kc / ki), rel=1e-12)
    assert c.step_offset_per_v == pytest.approx(P.a / P.b * P.delay_s / 2, rel=1e-9)
    # The reaching pole is slow (0.05 1/s): at 400 s the loop has settled.
    long = sph.simulate_linear(c, t_end_s=400.0)
    assert -long.sse_rad == pytest.approx(2.0 * c.step_offset_per_v, rel=1e-6)
    # λ1 = B0 + A0·Kd, λ0 = A0·Kp with the paper's P controller.
    assert c.lambda1_per_s == pytest.approx(P.b)
    assert c.lambda0_per_s2 == pytest.approx(P.b**2 / 4)


def test_comparison_schemes_share_the_set_point_response() -> None:
    # Before the disturbance every linear scheme equals SP-H (the seed: "all
    # of them provide the same response to a set-point change").
    k = int(2.0 / TS)
    ref = numpy_run(sph.SPH(P, output_limit_v=BIG), P, 2.5)["y"][:k]
    for cls in (sph.SP, sph.SPF, sph.SPIMPACT):
        y = numpy_run(cls(P, output_limit_v=BIG), P, 2.5)["y"][:k]
        np.testing.assert_allclose(y, ref, atol=1e-9, err_msg=cls.__name__)


@pytest.mark.parametrize(
    "make",
    [
        lambda: sph.SP(P, output_limit_v=BIG),
        lambda: sph.SPH(P, output_limit_v=BIG),
        lambda: sph.SPPID(P, command_limit_v=BIG),
        lambda: sph.SPF(P, output_limit_v=BIG),
        lambda: sph.SPIMPACT(P, output_limit_v=BIG),
        lambda: sph.DSMCIS(P, output_limit_v=BIG),
    ],
)
@pytest.mark.parametrize("kind", ["step", "ramp"])
def test_simulate_linear_equals_the_numpy_loop(make, kind) -> None:
    # The Rust simulator and the numpy plant integrate the same continuous
    # loop exactly, independently: the sampled outputs agree to rounding.
    ctl = make()
    r = sph.simulate_linear(ctl, t_end_s=8.0, disturbance=kind, amplitude=2.0 if kind == "step" else 1.0)
    ref = numpy_run(make(), P, 8.0, kind=kind, amp=2.0 if kind == "step" else 1.0, through_delay=True)
    assert r.scheme == ctl.name
    np.testing.assert_allclose(r.t_s, ref["t"], atol=1e-12)
    scale = max(1.0, float(np.max(np.abs(ref["y"]))))
    np.testing.assert_allclose(r.output_rad, ref["y"], rtol=0, atol=1e-9 * scale)
    np.testing.assert_allclose(r.command_v, ref["u"], rtol=0, atol=1e-9 * scale)
    np.testing.assert_allclose(r.disturbance_estimate_v, ref["d_hat"], rtol=0, atol=1e-9 * scale)
    # The error at the end of the run is the metric's sse (the exact plant
    # state at t_end, one sample past the last one recorded).
    assert r.error_rad[-1] == pytest.approx(ref["r"][-1] - ref["y"][-1], abs=1e-9 * scale)


def test_simulate_linear_fig5_metrics() -> None:
    sp = sph.simulate_linear(sph.SP(P, output_limit_v=BIG))
    sh = sph.simulate_linear(sph.SPH(P, output_limit_v=BIG))
    pid = sph.simulate_linear(sph.SPPID(P, command_limit_v=BIG))
    kp = P.b**2 / (4 * P.a)
    assert -sp.sse_rad == pytest.approx(2 * (1 / kp + P.a * P.delay_s / P.b), rel=1e-6)
    assert -pid.sse_rad == pytest.approx(2 * P.a * P.delay_s / P.b, rel=1e-6)
    assert abs(sh.sse_rad) < 1e-9 and sh.settling_s is not None and sp.settling_s is None
    assert sh.peak_error_rad < sp.peak_error_rad
    assert sh.iae_rad_s < pid.iae_rad_s < sp.iae_rad_s
    assert sh.disturbance_v[-1] == 2.0 and sh.disturbance_v[0] == 0.0
    assert sh.metrics["scheme"] == "sp-h" and set(sh.to_dict()) >= set(sh.metrics)
    # Results are picklable and the controller was not touched.
    q = pickle.loads(pickle.dumps(sh))
    np.testing.assert_array_equal(q.output_rad, sh.output_rad)
    c = sph.SPH(P)
    c.step(1.0, 0.0)
    before = c.signals
    sph.simulate_linear(c)
    assert c.signals == before


def test_simulate_linear_mismatched_plant_and_shapes() -> None:
    heavy = sph.Plant.for_mass(7.08, delay_s=0.06)
    r = sph.simulate_linear(sph.SPH(P, output_limit_v=BIG), heavy, t_end_s=15.0)
    assert abs(r.sse_rad) < 1e-6  # zero offset depends on the model only
    n = sph.simulate_linear(sph.SPH(P), disturbance="none", t_end_s=5.0)
    assert np.all(n.disturbance_v == 0.0) and n.t_s.shape == (200,)
    p = sph.simulate_linear(sph.SPH(P), disturbance="pulse", amplitude=1.0, width_s=0.5)
    assert p.disturbance_v.max() == 1.0 and p.disturbance_v[-1] == 0.0
    with pytest.raises(sph.ParameterError, match="width_s"):
        sph.simulate_linear(sph.SPH(P), disturbance="pulse")
    with pytest.raises(sph.ParameterError, match="disturbance"):
        sph.simulate_linear(sph.SPH(P), disturbance="sine")
    with pytest.raises(sph.ParameterError, match="t_end_s"):
        sph.simulate_linear(sph.SPH(P), t_end_s=0.0)
    with pytest.raises(sph.ParameterError, match="t_disturbance_s"):
        sph.simulate_linear(sph.SPH(P), t_disturbance_s=-1.0)
    with pytest.raises(sph.ParameterError, match="amplitude"):
        sph.simulate_linear(sph.SPH(P), amplitude=math.inf)


def numpy_phi(kp, kd, h, model, w):
    s = 1j * np.asarray(w, dtype=float)
    g0 = model.a / (s * (s + model.b))
    c = kp + kd * s
    hs = h(s)
    return np.abs(1 + c * g0) / np.abs((c + hs) * g0)


def test_phi_is_eq_25() -> None:
    w = np.logspace(-2, 3, 50)
    sh = sph.SPH(P)
    k = sph.h_gain(P)
    np.testing.assert_allclose(
        sph.phi(sh, w), numpy_phi(sh.kp, 0.0, lambda s: k * s / (1 + sh.lam * s), P, w), rtol=1e-10
    )
    sp = sph.SP(P)
    np.testing.assert_allclose(sph.phi(sp, w), numpy_phi(sp.kp, 0.0, lambda s: 0 * s, P, w), rtol=1e-10)
    pid = sph.SPPID(P)
    s = 1j * w
    cp = pid.kp + pid.ki / s + pid.kd * s / (1 + pid.tf * s)
    g0 = P.a / (s * (s + P.b))
    np.testing.assert_allclose(sph.phi(pid, w), np.abs(1 + cp * g0) / np.abs(cp * g0), rtol=1e-10)
    # Shapes follow omega; every scheme has a Φ.
    assert sph.phi(sh, 1.0).shape == ()
    assert sph.phi(sh, w.reshape(5, 10)).shape == (5, 10)
    for c in (sph.SPF(P), sph.SPIMPACT(P), sph.DSMCIS(P)):
        v = sph.phi(c, w)
        assert np.all(np.isfinite(v)) and np.all(v > 0)
    # Fig. 7: SP-H is the least robust, and all three pass J = 4·J0.
    heavy = sph.inertia_mismatch(P, 4.0)
    d = np.abs(sph.delta(heavy, P, w))
    for c in (sp, pid, sh):
        assert np.all(sph.phi(c, w) > d)
    assert np.min(sph.phi(sh, w)) < np.min(sph.phi(sp, w))
    with pytest.raises(ValueError, match="default tuning"):
        sph.phi(sph.SPPID(P, kp=0.2), w)
    with pytest.raises(sph.ParameterError, match="omega"):
        sph.phi(sh, [1.0, math.nan])


def test_delta_is_eq_24() -> None:
    w = np.logspace(-2, 3, 40)
    heavy = sph.inertia_mismatch(P, 4.0)
    assert (heavy.a, heavy.b, heavy.delay_s) == pytest.approx((P.a / 4, P.b / 4, P.delay_s))
    true = sph.Plant(1500.0, b=25.0, delay_s=0.07)
    s = 1j * w
    g = true.a / (s * (s + true.b)) * np.exp(-s * true.delay_s)
    g0 = P.a / (s * (s + P.b)) * np.exp(-s * P.delay_s)
    d = sph.delta(true, P, w)
    assert d.dtype == np.complex128
    np.testing.assert_allclose(d, (g - g0) / g0, rtol=1e-10, atol=1e-14)
    assert np.all(sph.delta(P, P, w) == 0)
    with pytest.raises(sph.ParameterError, match="factor"):
        sph.inertia_mismatch(P, 0.0)


@settings(max_examples=100, deadline=None)
@given(
    t_end=st.floats(allow_nan=True, allow_infinity=True),
    ref=st.floats(allow_nan=True, allow_infinity=True),
    amp=st.floats(allow_nan=True, allow_infinity=True),
    td=st.floats(allow_nan=True, allow_infinity=True),
    kind=st.sampled_from(["step", "ramp", "pulse", "none", "x"]),
    width=st.one_of(st.none(), st.floats(allow_nan=True, allow_infinity=True)),
    substeps=st.integers(-(10**30), 10**30),
)
def test_simulate_linear_bad_arguments_never_panic(t_end, ref, amp, td, kind, width, substeps) -> None:
    # Keep the valid runs short: at most 2 s.
    if math.isfinite(t_end) and t_end > 2.0:
        t_end = 2.0
    try:
        r = sph.simulate_linear(sph.SPH(P), None, t_end, ref, kind, amp, td, width, substeps)
    except (ValueError, TypeError) as e:
        assert str(e)
    else:
        assert np.all(np.isfinite(r.output_rad))


def test_tuned_designs_match_sph_margin_as_the_cli_does() -> None:
    # "matched": each comparison scheme's free parameter gives it SP-H's
    # min Φ/|Δ| at J = 4·J0 within 0.5 %; the controller built with that
    # keyword has that margin, evaluated here on a grid of our own.
    designs = {d["scheme"]: d for d in sph.tuned_designs("matched", 4.0)}
    assert set(designs) == {"sp", "sp-pid", "sp-h", "sp-f", "sp-impact", "dsmc-is"}
    target = designs["sp-h"]["min_margin"]
    assert designs["sp"]["free_parameter"] is None and designs["sp"]["free_value"] is None
    w = np.logspace(-2, 3, 4000)
    d = np.abs(sph.delta(sph.inertia_mismatch(P, 4.0), P, w))
    sph_margin = np.min(sph.phi(sph.SPH(P), w) / d)
    assert sph_margin == pytest.approx(target, rel=2e-3)
    for name, cls, key in (("sp-impact", sph.SPIMPACT, "t0_s"), ("sp-f", sph.SPF, "filter_s")):
        dz = designs[name]
        assert dz["free_parameter"] == key
        assert dz["min_margin"] == pytest.approx(target, rel=5e-3)
        ctl = cls(P, **{key: dz["free_value"]})
        assert np.min(sph.phi(ctl, w) / d) == pytest.approx(target, rel=6e-3)
    assert designs["dsmc-is"]["free_parameter"] == "compensator_kd"
    assert designs["dsmc-is"]["min_margin"] == pytest.approx(target, rel=5e-3)
    # "lambda": every filter 50 ms; SP-IMPACT then fails eq. 23 at 4·J0.
    lam = {d["scheme"]: d for d in sph.tuned_designs("lambda", schemes=["sp-impact", "sp-h"])}
    assert lam["sp-impact"]["free_value"] == pytest.approx(0.05)
    assert lam["sp-impact"]["min_margin"] < 1.0 < lam["sp-h"]["min_margin"]
    with pytest.raises(sph.ParameterError, match="tuning"):
        sph.tuned_designs("fast")
    with pytest.raises(sph.ParameterError, match="schemes"):
        sph.tuned_designs(schemes=["pid"])


# --- Noise sensitivity: an independent frequency-domain computation -------------

PULSE_RAD = math.pi / 2  # one encoder pulse at the motor shaft


def delayed_plant_ss(plant, ts):
    """The exact sampled plant A/(s(s+B))·e^(−Ls) under a ZOH, as one
    discrete state space (scipy's ZOH on the two pieces of the sample the
    delayed edge splits): x = [θ, ω, u[j−1], …, u[j−d−1]], y = θ(j·Ts)."""
    from scipy.signal import cont2discrete

    a = np.array([[0.0, 1.0], [0.0, -plant.b]])
    b = np.array([[0.0], [plant.a]])
    c = np.array([[1.0, 0.0]])
    d_whole = int(math.floor(plant.delay_s / ts))
    tau = plant.delay_s - d_whole * ts  # the old input acts over [0, tau)
    phi_late, gam_late = cont2discrete((a, b, c, np.zeros((1, 1))), ts - tau, "zoh")[:2]
    phi_tau, gam_tau = cont2discrete((a, b, c, np.zeros((1, 1))), tau, "zoh")[:2] if tau > 0 else (np.eye(2), np.zeros((2, 1)))
    phi = phi_late @ phi_tau
    g_new = gam_late  # u[j−d] over [tau, Ts)
    g_old = phi_late @ gam_tau  # u[j−d−1] over [0, tau)
    m = d_whole + 1  # registers u[j−1] … u[j−d−1]
    n = 2 + m
    ad = np.zeros((n, n))
    bd = np.zeros((n, 1))
    ad[:2, :2] = phi
    # u[j−k] is register k (k ≥ 1) or the input itself (k = 0).
    for k, g in ((d_whole, g_new), (d_whole + 1, g_old)):
        if k == 0:
            bd[:2] += g
        else:
            ad[:2, 2 + k - 1 : 2 + k] += g
    bd[2, 0] = 1.0
    for k in range(1, m):
        ad[2 + k, 2 + k - 1] = 1.0
    cd = np.zeros((1, n))
    cd[0, 0] = 1.0
    return ad, bd, cd


ONSET = 8  # the impulse's sample: at the first, the input stage has no previous angle


def controller_parts(cls, kw, plant):
    """The controller's command (V) for a 1-rad impulse on its measurement
    at sample ONSET, open loop (r = 0), split as k[i] = f[i] + c: a decaying
    part f (an FIR) and the constant c its integrator leaves (the model's
    integrator, or the PID's), i.e. K(z) = F(z) + c/(1 − z⁻¹). Checked
    time-invariant: an impulse one sample later gives the same response.
    Long enough that f has died out (DSMC-IS's reaching mode is slow)."""

    def response(onset, n):
        ctl = cls(plant, **kw)
        return np.array([ctl.step(0.0, 1.0 if i == onset else 0.0) for i in range(n + onset)])[onset:]

    for n in (4000, 16000, 64000):
        k = response(ONSET, n)
        c = k[-1]
        f = k - c
        big = np.max(np.abs(k))
        if np.max(np.abs(f[-n // 4 :])) < 1e-10 * big:
            break
    else:
        raise AssertionError("controller response is not FIR + step")
    np.testing.assert_allclose(response(ONSET + 1, n), k, rtol=0, atol=1e-12 * big)
    return f, float(c)


def loop_decays(cls, kw, plant, ts, n=40000) -> bool:
    """The noise loop closed in the time domain on the plant above (a fresh
    controller, a 1-rad impulse on the measurement): True if the command
    dies out, i.e. the loop the frequency-domain figures describe is stable."""
    ap, bp, cp = delayed_plant_ss(plant, ts)
    ctl = cls(plant, **kw)
    x = np.zeros((ap.shape[0], 1))
    us = np.empty(n)
    for j in range(n):
        us[j] = ctl.step(0.0, float((cp @ x)[0, 0]) + (1.0 if j == ONSET else 0.0))
        x = ap @ x + bp * us[j]
    return bool(np.max(np.abs(us[-n // 4 :])) < 1e-8 * np.max(np.abs(us)))


def independent_noise(cls, kw, plant=P, ts=TS):
    """Peak gain (V/rad) and quantisation RMS (V) of the loop from
    measurement noise to command, in the frequency domain: the plant's
    response C·(zI − A)⁻¹·B by a solve per frequency, the controller's by
    scipy.signal.freqz of its
    decaying part plus its integrator, T = K/(1 − K·P); the peak of |T| over
    0 < ω ≤ π/Ts, and the variance σ²·(1/π)∫₀^π |T|² dθ (Parseval)."""
    from scipy.integrate import trapezoid

    assert loop_decays(cls, kw, plant, ts)
    ap, bp, cp = delayed_plant_ss(plant, ts)
    f, cst = controller_parts(cls, kw, plant)
    m = 1 << 17
    th = math.pi * np.arange(1, m + 1) / m  # rad/sample, 0 < θ ≤ π
    z = np.exp(1j * th)
    # (scipy's dfreqresp goes through a transfer function, ill-conditioned
    # for this integrator with a delay line; the resolvent is exact.)
    res = np.linalg.solve(z[:, None, None] * np.eye(ap.shape[0]) - ap, np.broadcast_to(bp, (len(th),) + bp.shape))
    p = (cp @ res)[:, 0, 0]
    fz = np.fft.rfft(f, n=2 * m)[1:]  # Σ f[i]·e^(−jθi) at θ = π·(1…m)/m
    k = fz + cst / (1.0 - np.exp(-1j * th))
    t = k / (1.0 - k * p)
    gain = float(np.max(np.abs(t)))
    # |T| → 0 as θ → 0 (both integrators): the integral from 0.
    var = trapezoid(np.r_[0.0, np.abs(t) ** 2], np.r_[0.0, th]) / math.pi
    return gain, PULSE_RAD / math.sqrt(12.0) * math.sqrt(var)


def test_noise_columns_match_an_independent_frequency_domain_computation() -> None:
    # The gain from measurement noise to command and the RMS command from
    # ±½-pulse quantisation (variance q²/12) of `sph.tuned_designs`, against
    # scipy: the plant discretised here (scipy's ZOH with the fractional
    # delay), the controller's measured impulse response as
    # an FIR plus an integrator, the loop closed in the frequency domain; the
    # RMS by Parseval's integral (Rust sums the time response instead).
    designs = {d["scheme"]: d for d in sph.tuned_designs("matched", 4.0)}
    spf = designs["sp-f"]
    assert [round(r["free_value"] * 1e3, 1) for r in spf["roots"]] == [8.4, 77.6]
    # Stationary figures (an impulse at the first sample instead reads
    # 0.61, 0.69, 0.51 V/rad and 0.148, 0.254, 0.086 V: the increment-based
    # parts miss it there).
    cases = [(sph.SPH, {"output_limit_v": BIG}, designs["sp-h"], 0.372, 0.156)]
    for r, gain, rms in zip(spf["roots"], (0.994, 0.200), (0.317, 0.040)):
        cases.append((sph.SPF, {"filter_s": r["free_value"], "output_limit_v": BIG}, r, gain, rms))
    for name in ("sp", "sp-pid", "sp-impact", "dsmc-is"):
        d = designs[name]
        cls = {"sp": sph.SP, "sp-pid": sph.SPPID, "sp-impact": sph.SPIMPACT, "dsmc-is": sph.DSMCIS}[name]
        kw = {} if d["free_parameter"] is None else {d["free_parameter"]: d["free_value"]}
        # A 1-rad impulse asks for well under a volt: no limit is reached.
        if name != "sp-pid":
            kw["output_limit_v"] = BIG
        cases.append((cls, kw, d, None, None))
    for cls, kw, row, gain_known, rms_known in cases:
        gain, rms = independent_noise(cls, kw)
        assert row["noise_gain_v_per_rad"] == pytest.approx(gain, rel=2e-3), row
        assert row["noise_rms_v"] == pytest.approx(rms, rel=1e-4), row
        if gain_known is not None:
            assert gain == pytest.approx(gain_known, abs=0.002)
            assert rms == pytest.approx(rms_known, abs=0.001)
    # The matched tuning uses SP-F's root with the lower noise gain.
    low = min(spf["roots"], key=lambda r: r["noise_gain_v_per_rad"])
    assert spf["free_value"] == low["free_value"]
