"""The type stubs: `_sph.pyi` checked against the built module with mypy's
stubtest, and a typical user script type-checked with `mypy --strict`."""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

pytest.importorskip("mypy")

EXAMPLE = """
import numpy as np
import numpy.typing as npt

import sph

plant: sph.Plant = sph.Plant.for_mass(7.08, delay_s=0.0539)
ctl = sph.SPH(plant, ts=0.025, kp=None, kd=0.0, lam=0.05, friction=sph.FrictionCompensator())
volts: float = ctl.step(3.14, 0.0)
signals: dict[str, float] = ctl.signals
d_hat: float = ctl.disturbance_estimate_v
u: npt.NDArray[np.float64] = ctl.step_many(np.zeros(3), [0.0, 1.0, 2.0])
trace: dict[str, npt.NDArray[np.float64]] = ctl.run(u, u)
k: float = ctl.k
a, b = ctl.h_coefficients
m: sph.DiscreteModel = sph.discretise(plant, 0.025)
phi: npt.NDArray[np.float64] = m.phi
kp, kd = sph.pd_from_poles(plant, -10 + 2j)
pid: tuple[float, float, float, float] = sph.pid_pole_placement(plant)
others: list[sph.Controller] = [sph.SP(plant), sph.SPPID(plant), ctl.copy()]
try:
    sph.Plant(-1.0, b=1.0, delay_s=0.0)
except sph.ParameterError as e:
    name: str = e.param
"""


def _run(args: list[str], cwd: Path) -> subprocess.CompletedProcess[str]:
    env = dict(os.environ, MYPY_FORCE_COLOR="0")
    return subprocess.run(
        [sys.executable, "-m", *args], cwd=cwd, env=env, capture_output=True, text=True
    )


def test_stubtest(tmp_path: Path) -> None:
    r = _run(["mypy.stubtest", "sph._sph", "--mypy-config-file", os.devnull], tmp_path)
    assert r.returncode == 0, r.stdout + r.stderr


def test_package_type_checks_strict(tmp_path: Path) -> None:
    # The package's own Python (wrappers, results, plots) against the stubs.
    r = _run(
        ["mypy", "--strict", "--cache-dir", str(_cache_dir(tmp_path)), "--config-file", os.devnull, "-p", "sph"],
        tmp_path,
    )
    assert r.returncode == 0, r.stdout + r.stderr


def _cache_dir(tmp_path: Path) -> Path:
    # Reuse a cache under the repository's target/ when there is one (numpy's
    # stubs take mypy ~10 s cold).
    target = Path(__file__).resolve().parents[2] / "target"
    return target / "mypy-cache" if target.is_dir() else tmp_path / ".mypy"


def test_user_script_type_checks(tmp_path: Path) -> None:
    f = tmp_path / "example.py"
    f.write_text(textwrap.dedent(EXAMPLE))
    cache = _cache_dir(tmp_path)
    r = _run(
        ["mypy", "--strict", "--cache-dir", str(cache), "--config-file", os.devnull, str(f)],
        tmp_path,
    )
    assert r.returncode == 0, r.stdout + r.stderr
