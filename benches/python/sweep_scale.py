"""Throughput of a 10,000-run SP-H sweep of the `paper` run on this
machine's threads, on a ProcessPoolExecutor and on a 2-worker Dask
LocalCluster, and the overhead of one task on each executor.

    pip install '.[dask]' && python benches/python/sweep_scale.py [--runs 10000] [--workers 2]

Prints a Markdown table (BENCHMARKS.md, "Monte Carlo at scale"). The three
results are checked bit for bit against each other before anything is
reported.
"""

from __future__ import annotations

import argparse
import concurrent.futures
import logging
import multiprocessing
import time
from typing import Any, Dict, List, Tuple

import numpy as np

import sph
from sph import _sph, _sweep

KW: Dict[str, Any] = dict(
    schemes=["sp-h"],
    slope_deg=(0.0, 15.0),
    payload_kg=(0.0, 3.0),
    motor_spread=0.1,
    delay_spread_s=0.005,
)


def overhead(executor: Any, tasks: int) -> float:
    """Seconds per task of `tasks` empty chunks (no run): ship the spec,
    schedule, run nothing in Rust, send the (empty) columns back."""
    spec = _sph.sweep_spec("paper", 1, 0, ["sp-h"])
    t0 = time.perf_counter()
    if hasattr(executor, "gather"):
        futs = executor.map(_sweep._run_chunk, [spec] * tasks, [0] * tasks, [0] * tasks, [1] * tasks, pure=False)
        executor.gather(futs)
    else:
        for f in [executor.submit(_sweep._run_chunk, spec, 0, 0, 1) for _ in range(tasks)]:
            f.result()
    return (time.perf_counter() - t0) / tasks


def same(a: sph.SweepResult, b: sph.SweepResult) -> bool:
    return all(a.metrics["sp-h"][k].tobytes() == b.metrics["sp-h"][k].tobytes() for k in a.metrics["sp-h"])


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=10_000)
    ap.add_argument("--workers", type=int, default=2)
    a = ap.parse_args()
    n, w = a.runs, a.workers
    chunk = _sweep.default_chunk_runs(n, w)
    rows: List[Tuple[str, float, int, float]] = []

    def report(name: str, wall: float, tasks: int, per: float) -> None:
        rows.append((name, wall, tasks, per))
        print(f"{name}: {wall:.1f} s, {n / wall:.0f} runs/s, {tasks} tasks, "
              f"{1e3 * per:.2f} ms per task", flush=True)

    t0 = time.perf_counter()
    ref = sph.sweep("paper", n, threads=w, **KW)
    report(f"local threads ({w})", time.perf_counter() - t0, 1, float("nan"))

    ctx = multiprocessing.get_context("spawn")
    with concurrent.futures.ProcessPoolExecutor(w, mp_context=ctx) as ex:
        overhead(ex, 4)  # start the workers
        per = overhead(ex, 200)
        t0 = time.perf_counter()
        r = sph.sweep("paper", n, executor=ex, **KW)
        report(f"ProcessPoolExecutor ({w} processes)", time.perf_counter() - t0, -(-n // chunk), per)
        assert same(ref, r), "ProcessPoolExecutor: other numbers"

    from distributed import Client, LocalCluster

    with LocalCluster(n_workers=w, threads_per_worker=1, processes=True, dashboard_address=None,
                      silence_logs=logging.ERROR) as cluster, Client(cluster) as client:
        overhead(client, 4)
        per = overhead(client, 200)
        t0 = time.perf_counter()
        r = sph.sweep("paper", n, executor=client, **KW)
        report(f"Dask LocalCluster ({w} workers × 1 thread)", time.perf_counter() - t0, -(-n // chunk), per)
        assert same(ref, r), "Dask: other numbers"

    print(f"\n{n} runs of `paper` (SP-H, 13.5 s simulated each), chunk_runs = {chunk} on the executors; "
          f"{len(ref.failures)} failed runs; all three bit-identical.\n")
    print("| engine | wall | runs/s | tasks | overhead per task |")
    print("|---|---|---|---|---|")
    for name, wall, tasks, per in rows:
        oh = "—" if np.isnan(per) else f"{1e3 * per:.2f} ms"
        print(f"| {name} | {wall:.1f} s | {n / wall:.0f} | {tasks} | {oh} |")


if __name__ == "__main__":
    main()
