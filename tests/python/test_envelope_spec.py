"""The operating envelope's spec for Python (sph.envelope_spec, from Rust):
the one sweep draws the runs the CLI's per-heading sweeps draw, and its
bands are the ones sph.envelope_in_band applies."""

import math

import numpy as np
import pytest

import sph


def test_the_one_sweep_is_the_per_heading_sweeps_with_the_heading_drawn() -> None:
    spec, draws = sph.envelope_spec(), sph.envelope_draws()
    for k in ("slope_deg", "payload_kg", "motor_spread", "delay_spread_s"):
        assert spec[k] == draws[k], k
    assert spec["vary"] == {"terrain.ascent_heading_deg": (0.0, 360.0), **draws["vary"]}
    keywords = {k: spec[k] for k in ("slope_deg", "payload_kg", "motor_spread", "delay_spread_s")}
    n = 6
    one = sph._sph.sweep_spec("paper", n, seed=3, vary=spec["vary"], **keywords)
    headings = []
    for run in range(n):
        s = one.run_scenario(run)
        h = s.to_dict()["terrain"]["ascent_heading_deg"]
        headings.append(h)
        # Run `run` of the CLI's sweep at that heading: the same scenario.
        at_h = sph._sph.sweep_spec(
            sph.Scenario("paper", {"terrain.ascent_heading_deg": h}), n, seed=3, vary=draws["vary"], **keywords
        )
        assert at_h.run_scenario(run) == s, run
    assert len(set(headings)) == n and all(0.0 <= h <= 360.0 for h in headings)


def test_the_bands_are_the_criterions() -> None:
    band = sph.envelope_spec()["band"]
    pulse = 0.8
    wheel, true, enc = band["wheel_pulses"], band["true_pulses"], band["encoder_pulses"]
    above = lambda x: math.nextafter(x, math.inf)  # noqa: E731
    m = {
        "wheel_encoder_sse_pulses": np.array([wheel, above(wheel), 0.0, 0.0]),
        "encoder_sse_mm": np.array([enc * pulse, 0.0, above(enc * pulse), 0.0]),
        "sse_mm": np.array([true * pulse, 0.0, 0.0, above(true * pulse)]),
    }
    assert sph.envelope_in_band(m, pulse).tolist() == [True, False, True, False]
    assert sph.envelope_in_band(m, pulse, chassis=True).tolist() == [True, True, False, False]


def test_plot_takes_the_envelope_from_rust() -> None:
    plot = pytest.importorskip("sph.plot")
    assert plot.ENVELOPE_SPEC == sph.envelope_spec()
    assert plot.ENVELOPE_VARY == {"terrain.ascent_heading_deg": (0.0, 360.0), **sph.envelope_draws()["vary"]}
