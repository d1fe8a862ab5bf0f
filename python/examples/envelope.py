"""The operating envelope of SP-H against sp-pid
(docs/envelope.md), drawn by :func:`sph.plot.envelope` from a live sweep:
slope 0–20° at any heading of its ascent, payload 0–3.28 kg, ±10 %
motor-to-motor spread, ±5 ms delay spread, trajectories of 0.3–2 m at any
travel heading; the fraction of runs ending inside the band (every wheel's
measured error within ±2 pulses, the true error within 3) against the slope
and against the heading, for sp-pid and sp-h.

    pip install 'sph[plot]'            # and 'sph[dask]' for --workers
    python python/examples/envelope.py [--runs 4000] [--seed 0] [--workers 0] [--out docs/figures/envelope.png]

Every run is drawn from (seed, run index) alone: the same command gives the
same picture on this machine's threads or on a Dask cluster (--workers N).
"""

from __future__ import annotations

import argparse
import logging
import time
from typing import Any, List, Optional

import sph
import sph.plot


def main(argv: Optional[List[str]] = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=4000, help="random runs (default 4000)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--workers", type=int, default=0, help="Dask worker processes (default 0: this process's threads)")
    ap.add_argument("--out", default="docs/figures/envelope.png", help="PNG to write")
    a = ap.parse_args(argv)

    t0 = time.perf_counter()
    if a.workers > 0:
        from distributed import Client, LocalCluster

        with LocalCluster(n_workers=a.workers, threads_per_worker=1, processes=True,
                          dashboard_address=None, silence_logs=logging.CRITICAL) as cluster, Client(cluster) as client:
            r = sph.plot.envelope_sweep(a.runs, a.seed, executor=client)
    else:
        r = sph.plot.envelope_sweep(a.runs, a.seed)
    wall = time.perf_counter() - t0
    print(f"{a.runs} runs x {len(r.schemes)} schemes: {wall:.1f} s, {len(r.failures)} failed")
    for s in r.schemes:
        ok: Any = sph.plot.envelope_in_band(r, s)
        chassis: Any = sph.plot.envelope_in_band(r, s, chassis=True)
        print(
            f"{s:7} in band: {100 * ok.mean():6.2f} % of runs ({int((~ok).sum())} outside); "
            f"chassis criterion {100 * chassis.mean():6.2f} %"
        )
    fig = sph.plot.envelope(r)
    fig.savefig(a.out, dpi=110)
    print(a.out)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
