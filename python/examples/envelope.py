"""The operating envelope of SP-H against the earlier scheme, on a local
Dask cluster: the paper's 1-m run over random slopes (0–25°) and directions
of the slope (0–360°, 0 = straight uphill), with ±5 % motor-to-motor spread
and ±3 ms of delay spread; the fraction of runs that end inside the
±2-pulse band, against slope and against heading, for sp-pid and sp-h.

    pip install 'sph[dask,plot]'
    python python/examples/envelope.py [--runs 2000] [--workers 2] [--out docs/figures/envelope.png]

Every run is drawn from (seed, run index) alone: the same command gives the
same picture on a laptop's threads or on any cluster.
"""

from __future__ import annotations

import argparse
import logging
import time
from typing import List, Optional

import numpy as np

import sph

SCHEMES = ["sp-pid", "sp-h"]


def binned(x: np.ndarray, ok: np.ndarray, edges: np.ndarray) -> np.ndarray:
    """The in-band fraction of the runs in each bin of ``x``."""
    idx = np.clip(np.digitize(x, edges) - 1, 0, len(edges) - 2)
    return np.array([ok[idx == b].mean() if np.any(idx == b) else np.nan for b in range(len(edges) - 1)])


def main(argv: Optional[List[str]] = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=2000, help="random runs (default 2000)")
    ap.add_argument("--workers", type=int, default=2, help="Dask worker processes (default 2)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--out", default="docs/figures/envelope.png", help="PNG to write")
    a = ap.parse_args(argv)

    from distributed import Client, LocalCluster

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    with LocalCluster(n_workers=a.workers, threads_per_worker=1, processes=True,
                      dashboard_address=None, silence_logs=logging.CRITICAL) as cluster, Client(cluster) as client:
        t0 = time.perf_counter()
        r = sph.sweep(
            "paper",
            a.runs,
            seed=a.seed,
            schemes=SCHEMES,
            motor_spread=0.05,
            delay_spread_s=0.003,
            vary={"terrain.slope_deg": (0.0, 25.0), "terrain.ascent_heading_deg": (0.0, 360.0)},
            sampling="latin-hypercube",
            executor=client,
        )
        wall = time.perf_counter() - t0
    print(f"{a.runs} runs x {len(SCHEMES)} schemes on {a.workers} Dask workers: {wall:.1f} s, "
          f"{len(r.failures)} failed")

    slope = r.parameters["terrain.slope_deg"]
    heading = r.parameters["terrain.ascent_heading_deg"]
    slope_edges = np.linspace(0.0, 25.0, 11)
    heading_edges = np.linspace(0.0, 360.0, 13)
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4), sharey=True)
    for s, style in zip(SCHEMES, ["o--", "s-"]):
        ok = r.in_band(s)
        print(f"{s:7} in the ±2-pulse band: {100 * ok.mean():5.1f} % of runs")
        ax1.plot(0.5 * (slope_edges[1:] + slope_edges[:-1]), 100 * binned(slope, ok, slope_edges), style, label=s)
        ax2.plot(0.5 * (heading_edges[1:] + heading_edges[:-1]), 100 * binned(heading, ok, heading_edges), style, label=s)
    ax1.set_xlabel("slope, degrees")
    ax1.set_ylabel("runs ending within ±2 pulses, %")
    ax2.set_xlabel("direction of steepest ascent, degrees (0 = travel straight uphill)")
    ax2.set_xticks(np.arange(0, 361, 90))
    for ax in (ax1, ax2):
        ax.set_ylim(-2, 102)
        ax.grid(True, alpha=0.3)
        ax.legend()
    fig.suptitle(f"The paper's 1-m run, {a.runs} random slopes and headings, ±5 % motor spread, ±3 ms delay spread")
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)
    print(a.out)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
