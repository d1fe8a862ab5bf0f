"""Running a sweep's chunks: on this process's threads, on a
``concurrent.futures.Executor`` or on a ``dask.distributed.Client``.

Each task ships only (spec, first run, count): the spec is a small
picklable :class:`sph._sph.SweepSpec` (scenario, schemes, what is drawn,
the seed); the task runs those runs in Rust with the GIL released and sends
back columns of numpy arrays. Every draw is a function of (seed, run index)
alone, so the assembled result is bit for bit the same for any chunking,
thread count or number of workers.
"""

from __future__ import annotations

import concurrent.futures
import math
import os
from typing import Any, Dict, List, Optional, Sequence, Tuple

import numpy as np

from sph import _sph

Chunk = Dict[str, Any]


def _run_chunk(spec: _sph.SweepSpec, first: int, count: int, threads: Optional[int]) -> Chunk:
    """One task: runs ``first .. first + count`` of ``spec`` (in a worker)."""
    return spec.run_chunk(first, count, threads)


def _is_dask_client(executor: Any) -> bool:
    mod = type(executor).__module__ or ""
    return mod.split(".")[0] == "distributed" and hasattr(executor, "gather")


def _workers(executor: Any) -> int:
    """How many tasks ``executor`` runs at once (a guess if it does not say)."""
    if _is_dask_client(executor):
        info = executor.scheduler_info()
        n = sum(int(w.get("nthreads", 1)) for w in info.get("workers", {}).values())
        return max(1, n)
    m = getattr(executor, "_max_workers", None)
    return m if isinstance(m, int) and m > 0 else max(1, os.cpu_count() or 1)


def chunks(n: int, chunk_runs: int) -> List[Tuple[int, int]]:
    """``(first, count)`` of every chunk of ``chunk_runs`` runs (the last shorter)."""
    return [(first, min(chunk_runs, n - first)) for first in range(0, n, chunk_runs)]


def default_chunk_runs(n: int, workers: int) -> int:
    """Four chunks per worker: enough to balance uneven runs and to lose
    little when a worker dies, few enough that a task's overhead (a few ms
    on Dask) stays small beside its runs."""
    return max(1, math.ceil(n / (4 * max(1, workers))))


def run(
    spec: _sph.SweepSpec,
    threads: Optional[int],
    executor: Any,
    chunk_runs: Optional[int],
) -> Chunk:
    """Runs every chunk of ``spec`` and assembles them in run order."""
    n = spec.runs
    if chunk_runs is not None:
        if isinstance(chunk_runs, bool) or not isinstance(chunk_runs, int):
            raise TypeError(f"chunk_runs must be an int, not {type(chunk_runs).__name__}")
        if chunk_runs < 1:
            e = _sph.ParameterError(f"chunk_runs = {chunk_runs} must be >= 1")
            e.param, e.reason, e.value = "chunk_runs", "must be >= 1", float(chunk_runs)
            raise e
    if executor is None:
        size = chunk_runs if chunk_runs is not None else max(1, n)
        parts = [spec.run_chunk(f, c, threads) for f, c in chunks(n, size)]
    else:
        size = chunk_runs if chunk_runs is not None else default_chunk_runs(n, _workers(executor))
        todo = chunks(n, size)
        per_task = 1 if threads is None else threads
        if _is_dask_client(executor):
            futures = executor.map(
                _run_chunk,
                [spec] * len(todo),
                [f for f, _ in todo],
                [c for _, c in todo],
                [per_task] * len(todo),
                pure=False,
            )
            parts = executor.gather(futures)
        elif isinstance(executor, concurrent.futures.Executor):
            futs = [executor.submit(_run_chunk, spec, f, c, per_task) for f, c in todo]
            parts = [f.result() for f in futs]
        else:
            raise TypeError(
                "executor must be a concurrent.futures.Executor or a dask.distributed.Client, "
                f"not {type(executor).__name__}"
            )
    return assemble(spec, parts)


def assemble(spec: _sph.SweepSpec, parts: Sequence[Chunk]) -> Chunk:
    """The chunks of one sweep concatenated in run order; every run exactly
    once (a gap or an overlap is an error)."""
    parts = sorted(parts, key=lambda p: int(p["first_run"]))
    expect = 0
    for p in parts:
        if p["first_run"] != expect:
            raise RuntimeError(
                f"sweep chunks do not tile the runs: expected run {expect}, got {p['first_run']}"
            )
        expect += int(p["runs"])
    if expect != spec.runs:
        raise RuntimeError(f"sweep chunks cover {expect} runs of {spec.runs}")
    if not parts:
        return spec.run_chunk(0, 0, 1)
    first = parts[0]
    parameters = {
        k: np.concatenate([p["parameters"][k] for p in parts]) for k in first["parameters"]
    }
    metrics = {
        s: {m: np.concatenate([p["metrics"][s][m] for p in parts]) for m in first["metrics"][s]}
        for s in first["metrics"]
    }
    failures = [f for p in parts for f in p["failures"]]
    return {
        "first_run": 0,
        "runs": spec.runs,
        "drawn": first["drawn"],
        "parameters": parameters,
        "metrics": metrics,
        "failures": failures,
    }
