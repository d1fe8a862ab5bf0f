#!/usr/bin/env python3
"""Python benchmark of sph (issues 7 and 13): the Fig. 5 loop in sph against
python-control and against a plain numpy loop; one controller sample from
Python (``SPH.step`` per call, ``SPH.step_many`` over 100k samples) against
the same SP-H law in plain Python and python-control's ``forced_response``
of the controller alone; the ``paper`` robot run (``sph.simulate``) with
and without its MCAP log; and a 1,000-run Monte Carlo sweep through
``sph.sweep``.

    python benches/python/bench.py            # the full benchmark, a table
    python benches/python/bench.py --smoke    # every path once, seconds

Every implementation's output (y and u at every sample) is checked against
the numpy loop BEFORE any time is taken: max |Δy| ≤ 1e-9 rad and
max |Δu| ≤ 1e-9 V (the signals are O(1–20) rad and O(0.1–2) V; what is left
is floating-point rounding, ~1e-12). A mismatch aborts the run.

Times are the best of several rounds (``time.perf_counter``): each round
times every implementation of a table once, one after the other (a burst
of calls for the fast ones, ~20 ms), so all of them see the same machine —
this 2-vCPU guest's speed drifts by up to 2× over seconds, and timing one
implementation after the other for seconds each would put that drift into
the ratios. python-control is timed twice: building
the system (``c2d`` + ``interconnect``) plus ``forced_response``, which is
what one run costs a user, and ``forced_response`` alone on a prebuilt
system.

The controller rows feed every implementation the same open-loop inputs
(``fig5.open_loop_inputs``: a reference and a measurement as from a
recorded log, 100k samples) and check their outputs equal (max |Δu| ≤ 1e-9
V) before timing: ``SPH.step`` called once per sample from a Python loop,
next to the same loop calling a plain-Python SP-H (``fig5.PlainSPH``) and
an empty Python function of the same two arguments (the floor of any
per-sample call from Python); ``SPH.step_many`` on the whole arrays, next
to python-control's ``forced_response`` of the controller alone (prebuilt,
``fig5.control_controller``).

The sweep runs ``sph.sweep`` on the ``paper`` scenario (the whole robot
run, 4 motors) with 2 threads (both cores of the benchmark machine) and,
for the scaling, a quarter of the runs on 1 thread.

Needs numpy and python-control (``pip install control``); the sph rows
need the ``sph`` package (``pip install .`` at the repository root) and are
skipped with a note when it is missing.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from typing import Callable, List, Optional, Tuple

os.environ.setdefault("MPLBACKEND", "Agg")  # `import control` pulls in matplotlib
# Every loop here is single-threaded: OpenBLAS's idle worker threads would
# only spin on the second core against whatever is being timed.
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import fig5  # noqa: E402

TOL_Y_RAD = 1e-9
TOL_U_V = 1e-9


def interleaved_best(fns: List[Callable[[], object]], rounds: int, burst_s: float = 0.02) -> List[float]:
    """Best seconds per call of each of `fns`, over `rounds` rounds that
    each time every function once in turn (a burst of about `burst_s` of
    calls for the fast ones)."""
    numbers = []
    for fn in fns:
        t0 = time.perf_counter()
        fn()
        numbers.append(max(1, int(burst_s / max(time.perf_counter() - t0, 1e-9))))
    best = [float("inf")] * len(fns)
    for _ in range(rounds):
        for i, (fn, k) in enumerate(zip(fns, numbers)):
            t0 = time.perf_counter()
            for _ in range(k):
                fn()
            best[i] = min(best[i], (time.perf_counter() - t0) / k)
    return best


def check(name: str, ref: Tuple[np.ndarray, np.ndarray], got: Tuple[np.ndarray, np.ndarray]) -> str:
    """Exits unless `got` equals `ref` within the tolerances."""
    y0, u0 = ref
    y, u = got
    if y.shape != y0.shape or u.shape != u0.shape:
        sys.exit(f"{name}: {y.shape} samples, expected {y0.shape}")
    # A NaN marks a sample the implementation does not produce (the last
    # one of sph.simulate_linear); every other sample must match.
    keep = ~(np.isnan(y) & np.isnan(u))
    if keep.sum() < len(y) - 1:
        sys.exit(f"{name}: {len(y) - keep.sum()} samples missing")
    dy = float(np.max(np.abs(y[keep] - y0[keep])))
    du = float(np.max(np.abs(u[keep] - u0[keep])))
    if not (dy <= TOL_Y_RAD and du <= TOL_U_V):
        sys.exit(f"{name}: outputs differ from the numpy loop: max|Δy| {dy:.3e} rad, max|Δu| {du:.3e} V")
    return f"{dy:.1e} / {du:.1e}"


def import_sph():
    try:
        import sph  # type: ignore

        return sph
    except ImportError:
        return None


def sph_simulate_linear(
    sph, p: fig5.Fig5, substeps: int
) -> Optional[Callable[[], Tuple[np.ndarray, np.ndarray]]]:
    """The Fig. 5 loop in one call of `sph.simulate_linear` (the exact
    continuous-time plant in Rust; `substeps` points per sample on the grid
    its metrics use), or None if this sph has no such function. SP-H is
    built on the nominal model with the loop's delay and no output limit
    (the paper's unsaturated comparison)."""
    fn = getattr(sph, "simulate_linear", None)
    if fn is None:
        return None
    ctl = sph.SPH(sph.Plant(p.a, b=p.b, delay_s=p.delay_s), ts=p.ts, output_limit_v=1e9)
    n = p.samples - 1  # simulate_linear returns k = 0 .. round(T/Ts) − 1

    def run() -> Tuple[np.ndarray, np.ndarray]:
        r = fn(
            ctl,
            t_end_s=p.duration_s,
            reference_rad=p.reference_rad,
            disturbance="step",
            amplitude=p.disturbance_v,
            t_disturbance_s=p.disturbance_at_s,
            substeps=substeps,
        )
        y, u = np.asarray(r.output_rad), np.asarray(r.command_v)
        if y.shape != (n,):
            sys.exit(f"sph.simulate_linear returned {y.shape} samples, expected ({n},)")
        # The last sample (k = n) is not simulated: a NaN marks it, and the
        # check compares the n common samples.
        return np.append(y, np.nan), np.append(u, np.nan)

    return run


def fig5_rows(p: fig5.Fig5, sph, rounds: int) -> List[Tuple[str, float, str]]:
    """(implementation, seconds per run, max|Δy| / max|Δu| vs numpy)."""
    ref = fig5.numpy_loop(p)
    cases: List[Tuple[str, Callable[[], Tuple[np.ndarray, np.ndarray]]]] = []
    if sph is not None:
        sim25 = sph_simulate_linear(sph, p, 25)
        sim1 = sph_simulate_linear(sph, p, 1)
        if sim25 is not None and sim1 is not None:
            cases.append(("sph.simulate_linear (Rust, exact plant; default 25-point metrics grid)", sim25))
            cases.append(("sph.simulate_linear, substeps=1 (sample instants only)", sim1))
        else:
            print("note: this sph has no simulate_linear: that row is skipped")
        cases.append(("sph.SPH.step per sample from Python", lambda: fig5.sph_step_loop(p, sph)))
    else:
        print("note: the sph package is not installed: the sph rows are skipped")
    cases.append(("numpy loop (exact ZOH, per sample)", lambda: fig5.numpy_loop(p)))
    cases.append(("python-control: c2d + interconnect + forced_response", lambda: fig5.control_loop(p)))
    prebuilt = fig5.control_system(p)
    cases.append(("python-control: forced_response only (prebuilt)", lambda: fig5.control_loop(p, prebuilt)))

    # Equality first: nothing is timed until every output matches.
    diffs = [check(name, ref, fn()) for name, fn in cases]
    times = interleaved_best([fn for _, fn in cases], rounds)
    return [(name, t, diff) for (name, _), t, diff in zip(cases, times, diffs)]


def fmt_s(s: float) -> str:
    if s >= 1.0:
        return f"{s:.3f} s"
    if s >= 1e-3:
        return f"{s * 1e3:.3f} ms"
    return f"{s * 1e6:.1f} µs"


def print_fig5(rows: List[Tuple[str, float, str]], p: fig5.Fig5) -> None:
    print(
        f"\nFig. 5 loop: SP-H, nominal plant, L = {p.delay_s:g} s ({p.delay_samples} samples), "
        f"Ts = {p.ts:g} s, {p.samples} samples ({p.duration_s:g} s), r = π, d = {p.disturbance_v:g} V at {p.disturbance_at_s:g} s"
    )
    print(f"outputs checked equal to the numpy loop first: max|Δy| ≤ {TOL_Y_RAD:g} rad, max|Δu| ≤ {TOL_U_V:g} V\n")
    fastest = min(t for _, t, _ in rows)
    names = {n: t for n, t, _ in rows}
    pc = names.get("python-control: c2d + interconnect + forced_response")
    fr = names.get("python-control: forced_response only (prebuilt)")
    print(
        "| implementation | time per run | samples/s | × slower than fastest "
        "| python-control (build + run) ÷ this | forced_response (prebuilt) ÷ this | max|Δy| / max|Δu| |"
    )
    print("|---|---|---|---|---|---|---|")
    for name, t, diff in rows:
        ratio_pc = f"{pc / t:.1f}×" if pc else "-"
        ratio_fr = f"{fr / t:.1f}×" if fr else "-"
        print(f"| {name} | {fmt_s(t)} | {p.samples / t:,.0f} | {t / fastest:.1f}× | {ratio_pc} | {ratio_fr} | {diff} |")


def controller_rows(p: fig5.Fig5, sph, n: int, rounds: int) -> List[Tuple[str, float, str]]:
    """(implementation, seconds per sample, max|Δu| vs sph's step_many) of
    one controller sample on `n` open-loop samples."""
    r, y = fig5.open_loop_inputs(p, n)
    rl, yl = r.tolist(), y.tolist()

    def new_sph():
        return sph.SPH(sph.Plant(p.a, b=p.b, delay_s=p.delay_s), ts=p.ts, output_limit_v=1e9)

    def sph_step() -> np.ndarray:
        step = new_sph().step
        return np.array([step(a, b) for a, b in zip(rl, yl)])

    def plain_step() -> np.ndarray:
        step = fig5.PlainSPH(p).step
        return np.array([step(a, b) for a, b in zip(rl, yl)])

    def empty(a: float, b: float) -> float:
        return a

    def empty_calls() -> None:
        f = empty
        [f(a, b) for a, b in zip(rl, yl)]

    def sph_many() -> np.ndarray:
        return new_sph().step_many(r, y)

    sys_c = fig5.control_controller(p)

    def control_many() -> np.ndarray:
        return fig5.control_controller_run(p, sys_c, r, y)

    ref = sph_many()
    cases = [
        ("sph.SPH.step, one call per sample from a Python loop", sph_step, True),
        ("plain-Python SP-H (fig5.PlainSPH.step), one call per sample", plain_step, True),
        ("empty Python function f(r, y), one call per sample (the floor)", empty_calls, False),
        (f"sph.SPH.step_many, {n:,} samples in one call", sph_many, True),
        (f"python-control forced_response of the controller (prebuilt), {n:,} samples", control_many, True),
    ]
    diffs = []
    for name, fn, checked in cases:
        if not checked:
            diffs.append("-")
            continue
        du = float(np.max(np.abs(np.asarray(fn()) - ref)))
        if not du <= TOL_U_V:
            sys.exit(f"{name}: outputs differ from sph.SPH.step_many: max|Δu| {du:.3e} V")
        diffs.append(f"{du:.1e}")
    times = interleaved_best([fn for _, fn, _ in cases], rounds)
    return [(name, t / n, diff) for (name, _, _), t, diff in zip(cases, times, diffs)]


def print_controller(rows: List[Tuple[str, float, str]], n: int) -> None:
    print(
        f"\nOne SP-H sample from Python ({n:,} open-loop samples: reference and measurement "
        "as from a recorded log; integer 2-sample model delay, no saturation)"
    )
    print(f"outputs checked equal to sph.SPH.step_many first: max|Δu| ≤ {TOL_U_V:g} V\n")
    names = {name: t for name, t, _ in rows}
    floor = next(t for name, t, _ in rows if name.startswith("empty"))
    print("| implementation | per sample | samples/s | ÷ empty-call floor | max|Δu| vs step_many |")
    print("|---|---|---|---|---|")
    for name, t, diff in rows:
        print(f"| {name} | {t * 1e9:,.1f} ns | {1 / t:,.0f} | {t / floor:.2f}× | {diff} |")
    del names


def robot_rows(sph, rounds: int) -> List[Tuple[str, float]]:
    """(label, seconds per run) of ``sph.simulate("paper", scheme="sp-h")``
    without a log and with ``out=`` an MCAP file (in the system's temporary
    directory), timed in interleaved rounds; both give the same metrics,
    and the log is read back (``sph.read_log``) before anything is timed."""
    import tempfile

    with tempfile.TemporaryDirectory(prefix="sph-bench-") as d:
        path = os.path.join(d, "run.mcap")
        plain = sph.simulate("paper", scheme="sp-h")
        logged = sph.simulate("paper", scheme="sp-h", out=path)
        if plain.metrics["rmse_mm"] != logged.metrics["rmse_mm"]:
            sys.exit("robot run: the logged run's metrics differ from the plain run's")
        log = sph.read_log(path)
        if list(log.runs) != ["sp-h"] or log.runs["sp-h"].metrics["rmse_mm"] != logged.metrics["rmse_mm"]:
            sys.exit(f"robot run: the log holds {list(log.runs)}, not the sp-h run with its metrics")
        cases = [
            ('`sph.simulate("paper", scheme="sp-h")`, no log', lambda: sph.simulate("paper", scheme="sp-h")),
            ('same with `out="run.mcap"`', lambda: sph.simulate("paper", scheme="sp-h", out=path)),
        ]
        times = interleaved_best([fn for _, fn in cases], rounds, burst_s=0.1)
    return [(label, t) for (label, _), t in zip(cases, times)]


def print_robot(rows: List[Tuple[str, float]], simulated_s: float) -> None:
    print(f"\nThe `paper` robot run (SP-H, 4 motors, {simulated_s:g} s simulated), best of interleaved rounds\n")
    print("| run | wall per run | simulated s per wall s |")
    print("|---|---|---|")
    for label, t in rows:
        print(f"| {label} | {fmt_s(t)} | {simulated_s / t:,.0f}× |")


def sweep_rows(sph, runs: int, smoke: bool) -> List[Tuple[str, float, int, int]]:
    """(label, seconds, runs, failed runs) of `sph.sweep` on the `paper`
    scenario (the whole 1 m trajectory, 4 motors, SP-H): slope uniform in
    0–15°, payload 0–3 kg, ±10 % motor spread, ±5 ms delay spread; on both
    cores, and a quarter of the runs on one core for the scaling. One
    repetition each: a sweep is long enough to time on its own."""
    kw = dict(
        seed=7,
        schemes=["sp-h"],
        slope_deg=(0.0, 15.0),
        payload_kg=(0.0, 3.0),
        motor_spread=0.1,
        delay_spread_s=0.005,
    )
    rows = []
    for threads in (2, 1):
        n = runs if threads == 2 or smoke else max(1, runs // 4)
        best = float("inf")
        failed = 0
        for _ in range(1):
            t0 = time.perf_counter()
            res = sph.sweep("paper", n, threads=threads, **kw)
            best = min(best, time.perf_counter() - t0)
            failed = len(res.failures)
            rmse = res.metrics["sp-h"]["rmse_mm"]
            if np.asarray(rmse).shape != (n,):
                sys.exit(f"sweep: {np.asarray(rmse).shape} metrics for {n} runs")
        rows.append((f"sph.sweep, {threads} thread{'s' if threads > 1 else ''}", best, n, failed))
    return rows


def print_sweep(rows: List[Tuple[str, float, int, int]], simulated_s: float) -> None:
    print(
        "\nMonte Carlo sweep of the `paper` run (SP-H, 4 motors, "
        f"{simulated_s:g} s simulated per run; slope 0–15°, payload 0–3 kg, ±10 % motors, ±5 ms delay)\n"
    )
    print("| sweep | runs | wall | runs/s | time for 1,000 runs | simulated s per wall s | failed runs |")
    print("|---|---|---|---|---|---|---|")
    for label, t, n, failed in rows:
        print(
            f"| {label} | {n} | {fmt_s(t)} | {n / t:,.1f} | {fmt_s(1000 * t / n)} | {n * simulated_s / t:,.0f} | {failed} |"
        )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--smoke", action="store_true", help="every path once, quickly (for scripts/bench-smoke)")
    ap.add_argument("--runs", type=int, default=1000, help="Monte Carlo runs of the sweep (default 1000)")
    ap.add_argument("--rounds", type=int, default=15, help="timing rounds per table (default 15)")
    ap.add_argument("--samples", type=int, default=100_000, help="samples of the controller rows (default 100,000)")
    ap.add_argument("--no-sweep", action="store_true", help="skip the Monte Carlo sweep")
    args = ap.parse_args()
    sph = import_sph()
    rounds = 1 if args.smoke else args.rounds
    p = fig5.Fig5()
    print_fig5(fig5_rows(p, sph, rounds), p)
    if sph is not None:
        n = 2_000 if args.smoke else args.samples
        print_controller(controller_rows(p, sph, n, rounds), n)
    if sph is not None and hasattr(sph, "simulate"):
        print_robot(robot_rows(sph, rounds), float(sph.Scenario("paper").duration_s))
    if args.no_sweep:
        print("\nnote: --no-sweep: the Monte Carlo rows are skipped")
    elif sph is not None and hasattr(sph, "sweep"):
        runs = 4 if args.smoke else args.runs
        simulated_s = float(sph.Scenario("paper").duration_s)
        print_sweep(sweep_rows(sph, runs, args.smoke), simulated_s)
    else:
        print("\nnote: this sph has no sweep: the Monte Carlo rows are skipped")
    if args.smoke:
        print("\nsmoke run: every path ran once and matched; the times above are not benchmarks")


if __name__ == "__main__":
    main()
