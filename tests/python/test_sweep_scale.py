"""Monte Carlo at scale: any scenario key drawn, the same numbers for any
thread count, chunking or executor (threads, processes, a Dask cluster that
loses a worker mid-sweep), failures reported per run, results as tables."""

from __future__ import annotations

import concurrent.futures
import logging
import multiprocessing
import os
import signal
import threading
import time
from pathlib import Path
from typing import TYPE_CHECKING, Any, Dict

import numpy as np
import pytest

import sph

if TYPE_CHECKING:
    from conftest import DrawOverrides

# 5 cm up the 15° ramp and a short hold: a few ms per run.
SHORT = {"trajectory.distance_m": 0.05, "trajectory.hold_s": 0.3}
VARY = {
    "terrain.ascent_heading_deg": (0.0, 360.0),
    "trajectory.distance_m": (0.02, 0.08),
    "spread.delay_offset_s[2]": (-0.003, 0.003),
    "sim.substeps": (20, 40),
}


@pytest.fixture(scope="module")
def short() -> sph.Scenario:
    return sph.Scenario("paper", SHORT)


def kw(**extra: Any) -> Dict[str, Any]:
    return dict(seed=5, schemes=["sp-h", "sp-pid"], slope_deg=(0.0, 20.0), motor_spread=0.05, vary=VARY, **extra)


def assert_same(a: sph.SweepResult, b: sph.SweepResult) -> None:
    assert a.n == b.n and a.schemes == b.schemes and a.drawn == b.drawn
    assert set(a.parameters) == set(b.parameters)
    for k, v in a.parameters.items():
        np.testing.assert_array_equal(v, b.parameters[k], err_msg=k)
        assert v.tobytes() == b.parameters[k].tobytes(), k  # bit for bit
    for s in a.schemes:
        for k, v in a.metrics[s].items():
            assert v.tobytes() == b.metrics[s][k].tobytes(), f"{s} {k}"
    assert a.failures == b.failures


def test_vary_draws_any_key(short: sph.Scenario, draw_overrides: DrawOverrides) -> None:
    r = sph.sweep(short, 12, **kw())
    p = r.parameters
    for key, (lo, hi) in VARY.items():
        assert key in r.drawn and p[key].shape == (12,)
        assert np.all((p[key] >= lo) & (p[key] <= hi)), key
    assert np.all(p["sim.substeps"] == np.round(p["sim.substeps"]))
    assert "slope_deg" in r.drawn and "stiction_scale" in r.drawn and "payload_kg" not in r.drawn
    assert np.all(p["payload_kg"] == 3.28)
    assert r.failures == []
    # A run is a plain simulate of its drawn scenario.
    i = 7
    keys = ["slope_deg", "terrain.ascent_heading_deg", "trajectory.distance_m", "sim.substeps"]
    one = sph.simulate(short.with_overrides(draw_overrides(p, i, keys)), "sp-pid")
    assert p["delay_offset_s"][i][2] == p["spread.delay_offset_s[2]"][i]
    assert r.metrics["sp-pid"]["rmse_mm"][i] == one.metrics["rmse_mm"]
    # Latin hypercube: each of the n strata of every drawn key holds one run.
    lhs = sph.sweep(short, 10, seed=1, vary={"terrain.ascent_heading_deg": (0, 360)}, sampling="latin-hypercube")
    strata = np.floor(lhs.parameters["terrain.ascent_heading_deg"] / 36.0).astype(int)
    assert sorted(strata) == list(range(10))


def test_bad_keys_and_ranges_name_the_key_before_any_run(short: sph.Scenario) -> None:
    huge = 10**9  # a valid sweep this long would never end: the refusal comes first
    cases = [
        ({"terrain.slop_deg": (0, 1)}, "terrain.slop_deg"),
        ({"terrain.slope_deg": (0, 80)}, "terrain.slope_deg"),
        ({"terrain.ascent_heading_deg": (10, 0)}, "terrain.ascent_heading_deg"),
        ({"controller.scheme": (0, 1)}, "controller.scheme"),
        ({"spread.stiction_scale": (0.9, 1.1)}, "spread.stiction_scale"),
        ({"robot.mass_kg": (float("nan"), 1)}, "robot.mass_kg"),
    ]
    for vary, key in cases:
        t0 = time.monotonic()
        with pytest.raises(sph.ParameterError) as ei:
            sph.sweep(short, huge, vary=vary)
        assert key in str(ei.value) and ei.value.param == key, str(ei.value)
        assert time.monotonic() - t0 < 5.0
    with pytest.raises(sph.ParameterError, match="slope_deg"):
        sph.sweep(short, huge, slope_deg=(0, 10), vary={"terrain.slope_deg": (0, 5)})
    with pytest.raises(sph.ParameterError, match="sampling"):
        sph.sweep(short, huge, sampling="sobol")
    with pytest.raises(TypeError):
        sph.sweep(short, 2, vary={"terrain.slope_deg": "steep"})  # type: ignore[dict-item]
    with pytest.raises(sph.ParameterError, match="chunk_runs"):
        sph.sweep(short, 2, chunk_runs=0)
    with pytest.raises(TypeError, match="executor"):
        sph.sweep(short, 2, executor=object())


def test_same_numbers_any_threads_chunks_and_executors(short: sph.Scenario) -> None:
    n = 11
    ref = sph.sweep(short, n, threads=1, **kw())
    assert_same(ref, sph.sweep(short, n, threads=2, **kw()))
    for c in (1, 3, 11, 50):
        assert_same(ref, sph.sweep(short, n, threads=2, chunk_runs=c, **kw()))
    with concurrent.futures.ThreadPoolExecutor(3) as ex:
        assert_same(ref, sph.sweep(short, n, executor=ex, chunk_runs=2, **kw()))
        assert_same(ref, sph.sweep(short, n, executor=ex, **kw()))
    ctx = multiprocessing.get_context("spawn")
    with concurrent.futures.ProcessPoolExecutor(2, mp_context=ctx) as ex:
        assert_same(ref, sph.sweep(short, n, executor=ex, chunk_runs=4, **kw()))
    # Specs travel by pickle (their JSON) and come back equal.
    import pickle

    spec = sph._sph.sweep_spec(short, n, 5, ["sp-h"], vary=VARY)
    assert pickle.loads(pickle.dumps(spec)) == spec
    assert spec.run_scenario(3) == pickle.loads(pickle.dumps(spec)).run_scenario(3)


def test_failed_runs_are_reported_with_their_reason(short: sph.Scenario) -> None:
    # Below Ts = 6.8 ms the delay line of the paper's delay is too short: the
    # controller of those runs cannot be built; the others run.
    r = sph.sweep(short, 12, schemes=["sp-h"], vary={"controller.ts_s": (0.004, 0.03)}, sampling="latin-hypercube")
    ts = r.parameters["controller.ts_s"]
    sse = r.metrics["sp-h"]["sse_mm"]
    failed = {run for run, _, _ in r.failures}
    assert failed == {i for i in range(12) if ts[i] < 0.0539 / 8}
    assert 1 <= len(failed) <= 2
    for run, scheme, reason in r.failures:
        assert scheme == "sp-h" and "controller" in reason and np.isnan(sse[run])
    assert np.all(np.isfinite(np.delete(sse, sorted(failed))))


def test_tables(short: sph.Scenario, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    pd = pytest.importorskip("pandas")
    pytest.importorskip("pyarrow")
    r = sph.sweep(short, 5, **kw())
    df = r.to_pandas()
    assert len(df) == 5 * 2
    assert list(df["run"]) == [0, 0, 1, 1, 2, 2, 3, 3, 4, 4]
    assert list(df["scheme"][:2]) == ["sp-h", "sp-pid"]
    for col in ["terrain.ascent_heading_deg", "slope_deg", "stiction_scale[0]", "stiction_scale[3]", "sse_mm", "rmse_mm", "failure"]:
        assert col in df.columns, col
    assert "payload_kg" not in df.columns  # not drawn
    row = df[(df["run"] == 3) & (df["scheme"] == "sp-pid")].iloc[0]
    assert row["sse_mm"] == r.metrics["sp-pid"]["sse_mm"][3]
    assert row["stiction_scale[2]"] == r.parameters["stiction_scale"][3, 2]
    assert row["failure"] is None
    path = tmp_path / "sweep.parquet"
    r.to_parquet(path)
    back = pd.read_parquet(path)
    pd.testing.assert_frame_equal(back, df, check_dtype=False)
    assert r.in_band("sp-h").shape == (5,)
    np.testing.assert_array_equal(r.in_band("sp-h"), r.metrics["sp-h"]["sse_mm"] <= 2 * short.pulse_mm)

    # Without pandas: an ImportError naming the extra.
    import importlib

    real = importlib.import_module

    def missing(name: str, *a: Any) -> Any:
        if name in ("pandas", "pyarrow"):
            raise ImportError(f"No module named {name!r}")
        return real(name, *a)

    monkeypatch.setattr(importlib, "import_module", missing)
    with pytest.raises(ImportError, match=r"sph\[pandas\]"):
        r.to_pandas()
    with pytest.raises(ImportError, match=r"sph\[pandas\]"):
        r.to_parquet(tmp_path / "x.parquet")


def test_dask_cluster_loses_a_worker_mid_sweep() -> None:
    distributed = pytest.importorskip("distributed")
    # Long enough runs (20 cm, ~10 ms each) that tasks are in flight when a
    # worker is killed; short enough that the whole test takes seconds.
    scenario = sph.Scenario("paper", {"trajectory.distance_m": 0.2, "trajectory.hold_s": 0.5})
    args = dict(seed=3, schemes=["sp-h"], vary={"terrain.slope_deg": (0.0, 20.0), "terrain.ascent_heading_deg": (0.0, 360.0)})
    n = 80
    ref = sph.sweep(scenario, n, threads=2, **args)
    t_start = time.monotonic()
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None, silence_logs=logging.CRITICAL
    ) as cluster, distributed.Client(cluster) as client:
        # The default chunking, no accident.
        assert_same(ref, sph.sweep(scenario, n, executor=client, **args))
        pids = client.run(os.getpid)
        out: Dict[str, Any] = {}

        def run() -> None:
            try:
                out["result"] = sph.sweep(scenario, n, executor=client, chunk_runs=2, **args)
            except BaseException as e:  # noqa: BLE001 - reported below
                out["error"] = e

        t = threading.Thread(target=run)
        t.start()
        victim = None
        deadline = time.monotonic() + 30
        while victim is None and time.monotonic() < deadline and t.is_alive():
            busy = [w for w, tasks in client.processing().items() if tasks]
            if busy:
                victim = busy[0]
            else:
                time.sleep(0.005)
        assert victim is not None, "no task was ever in flight"
        os.kill(pids[victim], signal.SIGKILL)
        t.join(timeout=120)
        assert not t.is_alive(), "the sweep did not finish after the worker died"
        assert "error" not in out, out.get("error")
    # Every run exactly once, the same numbers as on local threads.
    assert_same(ref, out["result"])
    assert time.monotonic() - t_start < 120
