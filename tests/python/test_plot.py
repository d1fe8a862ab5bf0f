"""The figures: drawn from live runs, written by `python -m sph.figures`."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import pytest

import sph

if TYPE_CHECKING:
    from conftest import DrawOverrides

mpl = pytest.importorskip("matplotlib")
from sph import plot  # noqa: E402

SHORT = sph.Scenario("paper", {"trajectory.distance_m": 0.1, "trajectory.hold_s": 0.5})


def test_fig9_plots_the_runs() -> None:
    runs = [sph.simulate(SHORT, s) for s in ("sp-pid", "sp-h")]
    fig = plot.fig9(runs)
    axes = fig.get_axes()
    assert len(axes) == 3
    lines = axes[0].get_lines()
    assert len(lines) == 3  # reference + two schemes
    np.testing.assert_allclose(lines[0].get_ydata(), runs[0]["chassis.ref_x_m"])
    np.testing.assert_allclose(lines[2].get_ydata(), runs[1]["chassis.x_m"])
    np.testing.assert_allclose(axes[2].get_lines()[1].get_ydata(), runs[1]["motor.fl.applied_v"])
    assert "SSE" in lines[1].get_label()


def test_fig5_and_fig6_plot_simulate_linear() -> None:
    runs = plot.linear_runs("step", t_end_s=4.0)
    assert [r.scheme for r in runs] == list(plot.LINEAR_SCHEMES)
    fig = plot.fig5(runs)
    ax_y, ax_u = fig.get_axes()
    lines = ax_y.get_lines()
    assert len(lines) == 1 + len(runs)
    for line, r in zip(lines[1:], runs):
        np.testing.assert_array_equal(line.get_ydata(), r.output_rad)
    for line, r in zip(ax_u.get_lines(), runs):
        np.testing.assert_array_equal(line.get_ydata(), r.command_v)
    ramp = plot.linear_runs("ramp", t_end_s=4.0)
    assert ramp[0].disturbance_v[-1] > 1.5
    assert len(plot.fig6(ramp).get_axes()) == 2
    # The linear comparison runs unsaturated, as the paper's Section 6.
    assert max(abs(r.command_v).max() for r in runs) > 0


def test_fig7_plots_phi_and_delta() -> None:
    w = np.logspace(-1, 2, 50)
    fig = plot.fig7(w)
    (ax,) = fig.get_axes()
    lines = ax.get_lines()
    assert len(lines) == len(plot.ROBUST_SCHEMES) + 1
    for line, s in zip(lines, plot.ROBUST_SCHEMES):
        np.testing.assert_allclose(line.get_ydata(), sph.phi(plot.controller(s), w))
    d = np.abs(sph.delta(sph.inertia_mismatch(sph.Plant.paper(), 4.0), sph.Plant.paper(), w))
    np.testing.assert_allclose(lines[-1].get_ydata(), d)


def test_figures_cli_writes_pngs(tmp_path: Path) -> None:
    env = dict(os.environ, MPLBACKEND="Agg")
    r = subprocess.run(
        [sys.executable, "-m", "sph.figures", "--out", str(tmp_path), "--dpi", "50"],
        env=env,
        capture_output=True,
        text=True,
        cwd=tmp_path,
    )
    assert r.returncode == 0, r.stderr
    written = [Path(p) for p in r.stdout.split()]
    assert {p.name for p in written} == {f"{n}.png" for n in plot.FIGURES}
    from matplotlib.image import imread

    for p in written:
        img = imread(p)
        assert img.ndim == 3 and img.shape[0] > 100 and img.shape[1] > 100
        assert img.std() > 0.01  # not blank
    bad = subprocess.run(
        [sys.executable, "-m", "sph.figures", "--out", str(tmp_path), "--only", "fig99"],
        env=env,
        capture_output=True,
        text=True,
    )
    assert bad.returncode == 2 and "invalid choice" in bad.stderr


def test_envelope_plots_a_live_sweep_and_counts_the_band_as_the_cli(draw_overrides: DrawOverrides) -> None:
    r = plot.envelope_sweep(6, seed=2, threads=2)
    assert r.schemes == ["sp-pid", "sp-h"]
    ok = plot.envelope_in_band(r, "sp-h")
    ok_chassis = plot.envelope_in_band(r, "sp-h", chassis=True)
    pulse = float(r.scenario.pulse_mm)
    m = r.metrics["sp-h"]
    p = r.parameters
    for i in range(r.n):
        # Each run again, from its drawn keys, through sph.simulate: the
        # band as the envelope counts it (every wheel's measured error ±2
        # pulses, true ±3), and the chassis criterion (odometry ±2, true ±3).
        one = sph.simulate(
            sph.Scenario(
                "paper",
                draw_overrides(
                    p,
                    i,
                    [
                        "slope_deg",
                        "payload_kg",
                        "terrain.ascent_heading_deg",
                        "trajectory.distance_m",
                        "trajectory.heading_deg",
                    ],
                ),
            ),
            "sp-h",
        )
        inside = one.metrics["wheel_encoder_sse_pulses"] <= 2 and one.metrics["sse_mm"] <= 3 * pulse
        assert bool(ok[i]) == inside, i
        inside = one.metrics["encoder_sse_mm"] <= 2 * pulse and one.metrics["sse_mm"] <= 3 * pulse
        assert bool(ok_chassis[i]) == inside, i
        assert bool(sph.envelope_in_band(one.metrics, pulse)) == bool(ok[i])
        assert one.metrics["sse_mm"] == m["sse_mm"][i]
    assert 0.3 <= r.parameters["trajectory.distance_m"].min() <= r.parameters["trajectory.distance_m"].max() <= 2.0
    fig = plot.envelope(r)
    a1, a2 = fig.axes[:2]
    assert len(a1.lines) == 2 and len(a2.lines) == 2
    assert "SP-H" in a1.get_legend().get_texts()[1].get_text()


def test_envelope_in_band_is_the_rust_criterion_and_refuses_bad_input() -> None:
    # 0.5 mm a pulse: the wheels' band is 2 pulses, the odometry's 1 mm,
    # the true error's 1.5 mm. A failed run (NaN) is outside.
    m = {
        "wheel_encoder_sse_pulses": np.array([2.0, 2.9, 1.45, np.nan, 0.0]),
        "encoder_sse_mm": np.array([1.0, 0.9, 1.1, 0.0, 0.0]),
        "sse_mm": np.array([1.5, 1.0, 1.0, 0.0, 1.6]),
    }
    assert sph.envelope_in_band(m, 0.5).tolist() == [True, False, True, False, False]
    assert sph.envelope_in_band(m, 0.5, chassis=True).tolist() == [True, True, False, True, False]
    one = {k: float(v[1]) for k, v in m.items()}
    assert sph.envelope_in_band(one, 0.5).shape == () and not sph.envelope_in_band(one, 0.5)
    with pytest.raises(sph.ParameterError) as e:
        sph.envelope_in_band({"sse_mm": 1.0}, 0.5)
    assert e.value.param == "wheel_encoder_sse_pulses"
    with pytest.raises(sph.ParameterError) as e:
        sph.envelope_in_band(m, 0.0)
    assert e.value.param == "pulse_mm"
    with pytest.raises(sph.ParameterError):
        sph.envelope_in_band({**m, "sse_mm": np.zeros(2)}, 0.5)
    d = sph.envelope_draws()
    assert d["slope_deg"] == (0.0, 20.0) and d["payload_kg"] == (0.0, 3.28)
    assert d["headings_deg"] == [45.0 * k for k in range(8)]
    assert d["vary"] == {"trajectory.distance_m": (0.3, 2.0), "trajectory.heading_deg": (0.0, 360.0)}


def test_faults_pass_through_scenario_overrides() -> None:
    s = sph.Scenario("paper", {"faults.encoder_glitch_rate": 0.05, "faults.stall_wheel": "fl"})
    d = s.to_dict()["faults"]
    assert d["encoder_glitch_rate"] == 0.05 and d["stall_wheel"] == "fl"
    with pytest.raises(sph.ParameterError, match="faults.missed_sample_rate"):
        sph.Scenario("paper", {"faults.missed_sample_rate": 1.0})


def test_overrun_latency_and_edge_faults_pass_through_scenario_overrides() -> None:
    keys = {
        "faults.missed_sample_rate": 0.02,
        "faults.missed_sample_burst": 3.0,
        "faults.overrun_mode": "lost",
        "faults.compute_latency_s": 0.005,
        "faults.encoder_drop_rate": 0.001,
        "faults.encoder_extra_rate": 0.002,
    }
    d = sph.Scenario("paper", keys).to_dict()["faults"]
    for k, v in keys.items():
        assert d[k.split(".")[1]] == v, k
    for key, bad in [
        ("faults.overrun_mode", "fast"),
        ("faults.missed_sample_burst", 0.5),
        ("faults.compute_latency_s", 0.025),
        ("faults.encoder_drop_rate", 2.0),
        ("faults.encoder_extra_rate", -1.0),
    ]:
        with pytest.raises(sph.ParameterError, match=key):
            sph.Scenario("paper", {key: bad})
