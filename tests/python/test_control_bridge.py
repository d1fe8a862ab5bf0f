"""The python-control and scipy bridges against sph's own simulation.

Truths: `sph.simulate_linear` (the exact continuous plant, the input
switching mid-sample, the controller's own step) for the loop closed in
python-control from `Controller.to_control()` and
`Plant.to_control(ts=...)`; `LinearResult.spectral_radius` (Ho–Kalman on the
exact loop's pulse response) for the closed-loop spectral radius, and for the
margins python-control finds: the plant's gain scaled by the gain margin,
or its delay lengthened by phase margin / crossover, puts the sampled loop
on the stability boundary (spectral radius 1).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import sph

control = pytest.importorskip("control")
signal = pytest.importorskip("scipy.signal")

PLANT = sph.Plant.paper()
BIG = 1e9


def controllers() -> list[sph.Controller]:
    """Every scheme with its output limit out of the way (linear regime)."""
    p = PLANT
    return [
        sph.SPH(p, output_limit_v=BIG),
        sph.SP(p, output_limit_v=BIG),
        sph.SPPID(p, command_limit_v=BIG, saturation_v=BIG),
        sph.SPF(p, output_limit_v=BIG),
        sph.SPIMPACT(p, output_limit_v=BIG),
        sph.DSMCIS(p, output_limit_v=BIG),
    ]


# DSMC's switching law sat(σ/δ) is linear inside its boundary layer only:
# its loop is compared on a reference and disturbance small enough to stay
# inside it; the other schemes are linear up to their output limit.
SMALL = {"dsmc-is": 1e-5}

# The realisation starts from the state after one sample at zero. A scheme
# that reads the reference's increment (SP-PID's prefilter) takes its first
# reference after reset as the starting point (a zero increment) where the
# realisation sees a step: its loop is compared from r = 0, on the
# disturbance response.
NO_REFERENCE = {"sp-pid"}


def closed_loop(ctl: sph.Controller, plant: sph.Plant) -> object:
    k = ctl.to_control()
    p = plant.to_control(ts=ctl.ts)
    p = control.ss(p.A, p.B, p.C, p.D, p.dt, inputs=["plant_v"], outputs=["measured_rad"])
    total = control.summing_junction(inputs=["command_v", "disturbance_v"], output="plant_v")
    return control.interconnect(
        [k, p, total],
        inplist=["reference_rad", "disturbance_v"],
        outlist=["measured_rad", "command_v"],
    )


@pytest.mark.parametrize("ctl", controllers(), ids=lambda c: c.name)
@pytest.mark.parametrize("plant", [PLANT, sph.inertia_mismatch(PLANT, 2.0)], ids=["nominal", "mismatch"])
def test_loop_in_python_control_equals_simulate_linear(ctl: sph.Controller, plant: sph.Plant) -> None:
    scale = SMALL.get(ctl.name, 1.0)
    r = 0.0 if ctl.name in NO_REFERENCE else math.pi * scale
    d, t_d, t_end = 2.0 * scale, 2.0, 10.0
    ref = sph.simulate_linear(
        ctl, plant, t_end_s=t_end, reference_rad=r, disturbance="step", amplitude=d, t_disturbance_s=t_d
    )
    n = len(ref.t_s)
    t = np.arange(n) * ctl.ts
    u = np.vstack([np.full(n, r), np.where(t >= t_d - 1e-12, d, 0.0)])
    resp = control.forced_response(closed_loop(ctl, plant), T=t, U=u)
    y, cmd = resp.outputs
    for name, mine, truth in [("output_rad", y, ref.output_rad), ("command_v", cmd, ref.command_v)]:
        err = np.max(np.abs(mine - truth)) / np.max(np.abs(truth))
        assert err <= 1e-9, f"{ctl.name} {name}: relative misfit {err:.2e}"


def loop_gain(ctl: sph.Controller, plant: sph.Plant) -> object:
    """The loop gain for negative feedback, L = −K_y·P, as a transfer
    function with K_y's pole–zero cancellations removed (the realisation is
    joint over both inputs: modes only the reference reaches, such as
    SP-PID's prefilter, cancel in K_y)."""
    k_y = control.minreal(control.tf(ctl.to_control()[0, 1]), tol=1e-8, verbose=False)
    return -k_y * control.tf(plant.to_control(ts=ctl.ts))


@pytest.mark.parametrize("ctl", controllers(), ids=lambda c: c.name)
@pytest.mark.filterwarnings("ignore:stability_margins")
def test_spectral_radius_and_margins_equal_sph(ctl: sph.Controller) -> None:
    loop = loop_gain(ctl, PLANT)
    cl = control.feedback(loop, 1)
    radius = float(np.max(np.abs(cl.poles())))
    run = sph.simulate_linear(ctl, PLANT, t_end_s=1.0)
    assert radius == pytest.approx(run.spectral_radius, rel=1e-6)
    assert sph.margin(ctl, PLANT).spectral_radius == pytest.approx(radius, rel=1e-6)
    assert run.stable == (radius < 1.0)

    gm, pm, _, wpc, wgc, _ = control.stability_margins(loop)
    # The gain margin: the plant's gain scaled by it puts sph's exact loop
    # on the stability boundary.
    assert math.isfinite(gm) and gm > 1.0
    at_gm = sph.Plant(PLANT.a * gm, b=PLANT.b, delay_s=PLANT.delay_s)
    assert sph.simulate_linear(ctl, at_gm, t_end_s=1.0).spectral_radius == pytest.approx(1.0, abs=1e-6)
    # The phase margin (where positive; SP-PID's and DSMC's loops cross
    # |L| = 1 more than once): as much more delay as it allows at the
    # crossover puts the loop on the boundary again (the sampled plant's
    # fractional delay is exact). python-control locates the crossover on a
    # frequency grid for these loops: 5e-3.
    if pm > 0.0:
        at_pm = PLANT.with_delay(PLANT.delay_s + math.radians(pm) / wgc)
        assert sph.simulate_linear(ctl, at_pm, t_end_s=1.0).spectral_radius == pytest.approx(1.0, abs=5e-3)


def test_sampled_plant_matches_discretise_and_scipy() -> None:
    m = sph.discretise(PLANT, 0.025)
    a, b, c, d, ts = PLANT.state_space(ts=0.025)
    assert ts == 0.025 and a.shape == (2 + m.samples, 2 + m.samples)
    np.testing.assert_array_equal(a[:2, :2], m.phi)
    sys = PLANT.to_scipy(ts=0.025)
    assert isinstance(sys, signal.dlti) and sys.dt == 0.025
    # Step response: θ at t = k·ts from the closed form with the delay.
    _, (y,) = signal.dstep(sys, n=80)
    tk = np.arange(80) * 0.025 - PLANT.delay_s
    tk = np.maximum(tk, 0.0)
    exact = PLANT.a / PLANT.b * (tk + np.expm1(-PLANT.b * tk) / PLANT.b)
    np.testing.assert_allclose(y[:, 0], exact, rtol=1e-10, atol=1e-12)


def test_pade_plant_frequency_response() -> None:
    g = PLANT.to_control(pade_order=6)
    assert g.dt == 0 or g.dt is None or not control.isdtime(g, strict=True)
    w = np.array([0.5, 2.0, 10.0])
    resp = g.frequency_response(w)
    exact = PLANT.a / (1j * w * (1j * w + PLANT.b)) * np.exp(-1j * w * PLANT.delay_s)
    np.testing.assert_allclose(resp.complex.ravel(), exact, rtol=1e-6)
    lti = PLANT.to_scipy()
    assert isinstance(lti, signal.lti)
    with pytest.raises(ValueError, match="pade_order"):
        PLANT.to_control(pade_order=11)
    with pytest.raises(ValueError, match="pade_order"):
        PLANT.state_space(pade_order=-1)
    with pytest.raises(ValueError) as ei:
        PLANT.to_control(ts=-0.025)
    assert ei.value.param == "ts"


def test_controller_scipy_twin_equals_control() -> None:
    ctl = sph.SPH.paper()
    k = ctl.to_control()
    s = ctl.to_scipy()
    assert isinstance(s, signal.dlti) and s.dt == ctl.ts
    np.testing.assert_array_equal(s.A, k.A)
    np.testing.assert_array_equal(s.D, k.D)
    assert k.input_labels == ["reference_rad", "measured_rad"]
    assert k.output_labels == ["command_v"]


def test_missing_extra_names_it(monkeypatch: pytest.MonkeyPatch) -> None:
    import builtins

    real = builtins.__import__

    def no_control(name: str, *args: object, **kwargs: object) -> object:
        if name == "control" or name.startswith("scipy"):
            raise ImportError(name)
        return real(name, *args, **kwargs)  # type: ignore[arg-type]

    monkeypatch.setattr(builtins, "__import__", no_control)
    with pytest.raises(ImportError, match=r"sph\[control\]"):
        sph.SPH.paper().to_control()
    with pytest.raises(ImportError, match=r"sph\[control\]"):
        PLANT.to_scipy(ts=0.025)


def test_bode_example_runs(tmp_path, capsys) -> None:  # type: ignore[no-untyped-def]
    pytest.importorskip("matplotlib")
    import importlib.util
    from pathlib import Path

    import matplotlib

    matplotlib.use("Agg")
    path = Path(__file__).resolve().parents[2] / "python" / "examples" / "bode.py"
    spec = importlib.util.spec_from_file_location("bode_example", path)
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    out = tmp_path / "bode.png"
    assert mod.main(["--out", str(out)]) == 0
    assert out.stat().st_size > 10_000
    printed = capsys.readouterr().out
    # The printed margins are python-control's of the same loop.
    gm, pm, _, wpc, wgc, _ = control.stability_margins(loop_gain(sph.SPH(PLANT), PLANT))
    assert f"gain margin {20 * math.log10(gm):.2f} dB" in printed
