"""The paper's figures from live runs (matplotlib: ``pip install sph[plot]``).

Every function runs what it plots (in Rust) unless given results, and
returns a :class:`matplotlib.figure.Figure` without touching pyplot's global
state, so it works headless (no display needed) and in notebooks.

- :func:`fig5` / :func:`fig6`: the nominal linear comparison of Section 6
  (π rad reference, a 2 V step / 1 V/s ramp input disturbance at 2 s) of
  SP, SP-IMPACT, SP-F, DSMC-IS and SP-H, the plant integrated exactly.
- :func:`fig7`: the robustness functions Φ(ω) (eq. 25) of SP + P, SP + PID
  and SP-H against |Δ(jω)| (eq. 24) for a rotational inertia 4·J0.
- :func:`fig9`: the slope experiment of Section 7, sp-pid
  (SP-PID, zero in the band) against SP-H on the 15° ramp with 7.08 kg.
- :func:`envelope`: the operating envelope (docs/envelope.md), the fraction
  of runs ending inside the band against the slope and against its heading,
  SP-PID against SP-H, from a live sweep (:func:`envelope_sweep`).

Units: angles in motor-shaft rad, positions in m (detail in mm), voltages
in V, time in s, frequencies in rad/s.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Callable, Dict, List, Optional, Sequence

import numpy as np
import numpy.typing as npt

import sph

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.figure import Figure

#: Colours of the schemes, as in the paper where it has them.
COLOURS: Dict[str, str] = {
    "sp": "tab:gray",
    "sp-h": "tab:red",
    "sp-pid": "tab:blue",
    "sp-f": "tab:green",
    "sp-impact": "tab:purple",
    "dsmc-is": "tab:orange",
}

#: Labels of the schemes in the figures.
LABELS: Dict[str, str] = {
    "sp": "SP",
    "sp-h": "SP-H",
    "sp-pid": "Previous control scheme (SP-PID)",
    "sp-f": "SP-F",
    "sp-impact": "SP-IMPACT",
    "dsmc-is": "DSMC-IS",
}


def _figure(**kw: Any) -> "Figure":
    try:
        from matplotlib.figure import Figure
    except ImportError as e:  # pragma: no cover - exercised without matplotlib
        raise ImportError(
            "sph.plot needs matplotlib: pip install 'sph[plot]' (or matplotlib)"
        ) from e
    return Figure(**kw)


#: The schemes of Fig. 5 and 6, in the paper's legend order.
LINEAR_SCHEMES = ("sp", "sp-impact", "sp-f", "dsmc-is", "sp-h")

#: The schemes of Fig. 7.
ROBUST_SCHEMES = ("sp", "sp-pid", "sp-h")

_CLASSES = {
    "sp": "SP",
    "sp-h": "SPH",
    "sp-pid": "SPPID",
    "sp-f": "SPF",
    "sp-impact": "SPIMPACT",
    "dsmc-is": "DSMCIS",
}


def controller(
    name: str,
    plant: Optional[sph.Plant] = None,
    ts: float = 0.025,
    linear: bool = False,
    params: Optional[Dict[str, float]] = None,
) -> sph.Controller:
    """The scheme ``name`` ("sp", "sp-h", ...) with the paper's tuning for
    ``plant`` (default: Table 1); ``linear``: no saturation in reach (the
    Section 6 comparison neglects it); ``params``: more constructor
    keywords, e.g. a free parameter from ``sph.tuned_designs``."""
    cls: Any = getattr(sph, _CLASSES[name])
    p = sph.Plant.paper() if plant is None else plant
    kw: Dict[str, float] = dict(params or {})
    if linear:
        kw["command_limit_v" if name == "sp-pid" else "output_limit_v"] = 1e9
    c: sph.Controller = cls(p, ts, **kw)
    return c


def tuned_params(
    tuning: str = "matched", inertia_factor: float = 4.0, schemes: Sequence[str] = ()
) -> Dict[str, Dict[str, float]]:
    """Per scheme, the constructor keyword and value of its free parameter
    under ``tuning`` ("matched" or "lambda", ``sph.tuned_designs``); SP-H,
    SP and SP-PID keep their defaults (SP-H is what the others are matched to)."""
    out: Dict[str, Dict[str, float]] = {s: {} for s in schemes}
    for d in sph.tuned_designs(tuning, inertia_factor, schemes=list(schemes) or None):
        if d["scheme"] != "sp-h" and d["free_parameter"] is not None:
            out[d["scheme"]] = {d["free_parameter"]: d["free_value"]}
    return out


def linear_runs(
    disturbance: str = "step",
    amplitude: Optional[float] = None,
    schemes: Sequence[str] = LINEAR_SCHEMES,
    t_end_s: float = 20.0,
    tuning: str = "matched",
    inertia_factor: float = 4.0,
) -> List[sph.LinearResult]:
    """The runs of Fig. 5 ("step", 2 V) or Fig. 6 ("ramp", 1 V/s), the
    comparison schemes tuned as ``sph-sim paper fig5 --tuning`` does
    (``tuning``, ``inertia_factor``; docs/comparison.md)."""
    if amplitude is None:
        amplitude = 2.0 if disturbance == "step" else 1.0
    params = tuned_params(tuning, inertia_factor, schemes)
    return [
        sph.simulate_linear(
            controller(s, linear=True, params=params[s]),
            t_end_s=t_end_s,
            disturbance=disturbance,
            amplitude=amplitude,
        )
        for s in schemes
    ]


def _linear_figure(
    results: Sequence[sph.LinearResult], title: str, t_max_s: Optional[float] = None
) -> "Figure":
    fig = _figure(figsize=(9.0, 7.0), layout="constrained")
    ax_y, ax_u = fig.subplots(2, 1, sharex=True)
    r0 = results[0]
    ax_y.plot(r0.t_s, r0.reference_rad, "k--", lw=1.0, label="Reference")
    for r in results:
        c = COLOURS.get(r.scheme)
        label = f"{LABELS.get(r.scheme, r.scheme)}: final error {r.sse_rad:+.3g} rad"
        ax_y.plot(r.t_s, r.output_rad, color=c, lw=1.2, label=label)
        ax_u.plot(r.t_s, r.command_v, color=c, lw=1.0, label=LABELS.get(r.scheme, r.scheme))
    ax_u.plot(r0.t_s, -r0.disturbance_v, color="0.5", lw=0.8, ls=":", label="−d (the ideal rejection)")
    ax_y.set(ylabel="motor angle θ (rad)", title="Output")
    ax_u.set(xlabel="time (s)", ylabel="control action u (V)", title="Control action")
    ax_y.legend(fontsize=8, loc="best")
    ax_u.legend(fontsize=8, loc="best")
    for a in (ax_y, ax_u):
        a.grid(True, alpha=0.3)
    if t_max_s is not None:
        ax_u.set_xlim(0.0, t_max_s)
    fig.suptitle(title, fontsize=10)
    return fig


def _angle(x: float) -> str:
    """An angle in rad, as a multiple of π when it is one."""
    k = x / np.pi
    if k != 0 and abs(k - round(k)) < 1e-9:
        n = int(round(k))
        return {1: "π", -1: "−π"}.get(n, f"{n}π") + " rad"
    return f"{x:.4g} rad"


def describe_linear(r: sph.LinearResult) -> str:
    """What a linear run was, read from its data: the reference step and the
    input disturbance (shape, size, onset), e.g. "π rad reference, 2 V step
    input disturbance at t = 2 s"."""
    ref = f"{_angle(float(r.reference_rad[0]))} reference" if len(r.reference_rad) else "no reference"
    d = np.asarray(r.disturbance_v, dtype=float)
    on = np.flatnonzero(d != 0.0)
    if on.size == 0:
        return f"{ref}, no disturbance"
    i0, t0 = int(on[0]), float(r.t_s[on[0]])
    tail = d[i0:]
    if on[-1] < len(d) - 1:
        width = float(r.t_s[on[-1] + 1] - r.t_s[i0])
        return f"{ref}, {tail[0]:.3g} V pulse input disturbance of {width:.3g} s at t = {t0:.3g} s"
    if np.allclose(tail, tail[0]):
        return f"{ref}, {tail[0]:.3g} V step input disturbance at t = {t0:.3g} s"
    slope, intercept = (float(c) for c in np.polyfit(r.t_s[i0:], tail, 1))
    return f"{ref}, {slope:.3g} V/s ramp input disturbance from t = {-intercept / slope:.3g} s"


def _tuning_note(tuning: str) -> str:
    if tuning == "matched":
        return "comparison schemes matched to SP-H's robustness at J = 4·J0"
    return "every filter time constant 50 ms"


def fig5(results: Optional[Sequence[sph.LinearResult]] = None, tuning: str = "matched") -> "Figure":
    """Fig. 5: set-point tracking (π rad) and rejection of a 2 V step input
    disturbance at 2 s, nominal plant, exact continuous-time loop; the
    comparison schemes under ``tuning`` ("matched" or "lambda", the tuning
    ``results`` were made with if given). Given ``results``, the title
    describes them (:func:`describe_linear`), not the paper's figure."""
    if results is None:
        results = linear_runs("step", tuning=tuning)
        title = f"Fig. 5 — {describe_linear(results[0])}\n(nominal plant; {_tuning_note(tuning)})"
    else:
        title = describe_linear(results[0])
    return _linear_figure(results, title, t_max_s=8.0)


def fig6(results: Optional[Sequence[sph.LinearResult]] = None, tuning: str = "matched") -> "Figure":
    """Fig. 6: as Fig. 5 with a unit-slope (1 V/s) ramp disturbance from 2 s.
    Given ``results``, the title describes them (:func:`describe_linear`)."""
    if results is None:
        results = linear_runs("ramp", tuning=tuning)
        title = f"Fig. 6 — {describe_linear(results[0])}\n(nominal plant; {_tuning_note(tuning)})"
    else:
        title = describe_linear(results[0])
    return _linear_figure(results, title)


def fig7(
    omega: Optional[npt.ArrayLike] = None,
    schemes: Sequence[str] = ROBUST_SCHEMES,
    inertia_factor: float = 4.0,
) -> "Figure":
    """Fig. 7: Φ(ω) of each scheme (eq. 25; the loop is robustly stable
    where Φ > |Δ|) and |Δ(jω)| (eq. 24) of a plant with ``inertia_factor``·J0
    against Table 1's model, over ``omega`` (rad/s)."""
    w = np.logspace(-2, 3, 500) if omega is None else np.asarray(omega, dtype=float)
    model = sph.Plant.paper()
    true = sph.inertia_mismatch(model, inertia_factor)
    fig = _figure(figsize=(8.0, 5.5), layout="constrained")
    ax = fig.add_subplot()
    d = np.abs(sph.delta(true, model, w))
    for s in schemes:
        phi = sph.phi(controller(s), w)
        margin = float(np.min(phi / d))
        ax.loglog(w, phi, color=COLOURS.get(s), lw=1.4, label=f"Φ {LABELS.get(s, s)} (min Φ/|Δ| = {margin:.2f})")
    ax.loglog(w, d, "k--", lw=1.2, label=f"|Δ(jω)|, J = {inertia_factor:g}·J0")
    ax.set(xlabel="ω (rad/s)", ylabel="magnitude", title="Fig. 7 — robustness functions Φ against the inertia mismatch Δ")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    return fig


def fig9(
    results: Optional[Sequence[sph.SimResult]] = None,
    scenario: Any = "paper",
    schemes: Sequence[str] = ("sp-pid", "sp-h"),
) -> "Figure":
    """Fig. 9: position along the ramp and control voltage, sp-pid
    against SP-H, with a detail of the end of the move.

    ``results`` are :func:`sph.simulate` runs (default: ``schemes`` on
    ``scenario``, the paper's experiment). The position is the chassis'
    travel along the direction of the move; the voltage is the front-left
    motor's applied voltage.
    """
    if results is None:
        results = [sph.simulate(scenario, s) for s in schemes]
    fig = _figure(figsize=(9.0, 7.5), layout="constrained")
    gs = fig.add_gridspec(2, 2, width_ratios=[2.2, 1.0])
    ax_pos = fig.add_subplot(gs[0, 0])
    ax_zoom = fig.add_subplot(gs[0, 1])
    ax_v = fig.add_subplot(gs[1, :])
    first = results[0]
    t = first.time_s
    heading = np.deg2rad(first.scenario.to_dict()["trajectory"]["heading_deg"])
    ux, uy = np.cos(heading), np.sin(heading)

    def travel(r: sph.SimResult, ref: bool = False) -> npt.NDArray[np.float64]:
        x = r["chassis.ref_x_m" if ref else "chassis.x_m"]
        y = r["chassis.ref_y_m" if ref else "chassis.y_m"]
        return np.asarray(x * ux + y * uy)

    ref = travel(first, ref=True)
    ax_pos.plot(t, ref, "k--", lw=1.0, label="Reference")
    ax_zoom.plot(t, ref * 1e3, "k--", lw=1.0)
    for r in results:
        c = COLOURS.get(r.scheme, None)
        label = f"{LABELS.get(r.scheme, r.scheme)}: SSE {r.metrics['sse_mm']:.2f} mm, RMSE {r.metrics['rmse_mm']:.2f} mm"
        p = travel(r)
        ax_pos.plot(r.time_s, p, color=c, lw=1.3, label=label)
        ax_zoom.plot(r.time_s, p * 1e3, color=c, lw=1.3)
        ax_v.plot(r.time_s, r["motor.fl.applied_v"], color=c, lw=0.9, label=LABELS.get(r.scheme, r.scheme))
    end = float(ref[-1])
    motion_end = float(t[np.argmax(np.isclose(ref, end))]) if np.any(np.isclose(ref, end)) else float(t[-1])
    ax_zoom.set_xlim(max(motion_end - 1.0, float(t[0])), float(t[-1]))
    ax_zoom.set_ylim(end * 1e3 - 15.0, end * 1e3 + 15.0)
    ax_zoom.axhspan(end * 1e3 - 1.6, end * 1e3 + 1.6, color="0.9", zorder=0, label="±2 pulses")
    ax_pos.set(xlabel="time (s)", ylabel="position (m)", title="Robot position")
    ax_zoom.set(xlabel="time (s)", ylabel="position (mm)", title="Detail: end of the move")
    ax_v.set(xlabel="time (s)", ylabel="voltage (V)", title="Control signal (front-left motor)")
    ax_pos.legend(fontsize=8, loc="upper left")
    ax_zoom.legend(fontsize=8, loc="lower right")
    ax_v.legend(fontsize=8, loc="upper right")
    for a in (ax_pos, ax_zoom, ax_v):
        a.grid(True, alpha=0.3)
    import textwrap

    title = f"Fig. 9 — scenario {first.scenario.name!r}: {first.scenario.description}"
    fig.suptitle(textwrap.fill(title, 110), fontsize=9)
    return fig


#: The envelope's draws as ``sph-sim envelope`` makes them
#: (:func:`sph.envelope_draws`, from Rust): slope, payload, motor and delay
#: spread, and the trajectory's length and heading, at each of the CLI's
#: ``headings_deg``.
ENVELOPE_DRAWS: Dict[str, Any] = sph.envelope_draws()

#: The envelope as one sweep (:func:`sph.envelope_spec`, from Rust): the
#: draws of :data:`ENVELOPE_DRAWS` with the slope's heading drawn too, and
#: the bands of the per-run criterion (``band``: encoder pulses).
ENVELOPE_SPEC: Dict[str, Any] = sph.envelope_spec()

#: The keys drawn besides slope and payload: the heading of the slope's
#: ascent (continuous here, where the CLI runs fixed headings) and the
#: envelope's trajectory keys.
ENVELOPE_VARY: Dict[str, Any] = ENVELOPE_SPEC["vary"]


def envelope_sweep(
    n: int = 2000, seed: int = 0, schemes: Sequence[str] = ("sp-pid", "sp-h"), **kw: Any
) -> "sph.SweepResult":
    """The envelope as one sweep of ``n`` draws (:data:`ENVELOPE_SPEC`):
    slope 0–20°, payload 0–3.28 kg, ±10 % motor spread, ±5 ms delay
    spread, the slope's heading 0–360°, trajectories of 0.3–2 m at any
    heading. ``kw`` goes to :func:`sph.sweep` (``threads``, ``executor``, ...)."""
    d = ENVELOPE_SPEC
    return sph.sweep(
        "paper",
        n,
        seed=seed,
        schemes=list(schemes),
        slope_deg=d["slope_deg"],
        payload_kg=d["payload_kg"],
        motor_spread=d["motor_spread"],
        delay_spread_s=d["delay_spread_s"],
        vary=ENVELOPE_VARY,
        **kw,
    )


def envelope_in_band(r: "sph.SweepResult", scheme: str, chassis: bool = False) -> npt.NDArray[np.bool_]:
    """Per run: inside the band as ``sph-sim envelope`` counts it
    (:func:`sph.envelope_in_band`, the Rust criterion; its bands are
    ``ENVELOPE_SPEC["band"]``): every wheel's final measured error within ±2
    encoder pulses and the true error within 3; ``chassis=True``: the
    chassis criterion (odometry error ±2 pulses, true error 3). A failed run
    is not."""
    return np.asarray(sph.envelope_in_band(r.metrics[scheme], float(r.scenario.pulse_mm), chassis), dtype=bool)


def _binned(x: npt.NDArray[np.float64], ok: npt.NDArray[np.bool_], edges: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
    idx = np.clip(np.digitize(x, edges) - 1, 0, len(edges) - 2)
    return np.array([ok[idx == b].mean() if np.any(idx == b) else np.nan for b in range(len(edges) - 1)])


def _envelope_title(r: "sph.SweepResult") -> str:
    """What the envelope figure shows, from the spec it was drawn with."""
    d, band = ENVELOPE_SPEC, ENVELOPE_SPEC["band"]
    dist = d["vary"]["trajectory.distance_m"]
    return (
        f"Operating envelope: {r.n} runs (seed {r.seed}), slope {d['slope_deg'][0]:g}–{d['slope_deg'][1]:g}°, "
        f"payload {d['payload_kg'][0]:g}–{d['payload_kg'][1]:g} kg, ±{100 * d['motor_spread']:g} % motors, "
        f"±{1000 * d['delay_spread_s']:g} ms delays, {dist[0]:g}–{dist[1]:g} m at any heading; "
        f"in band: every wheel's measured error ±{band['wheel_pulses']:g} pulses, true error ±{band['true_pulses']:g}"
    )


def envelope(result: Optional["sph.SweepResult"] = None, n: int = 2000, seed: int = 0) -> "Figure":
    """The operating envelope: in-band fraction (%) against the slope (ten
    bins over the drawn range, 2° for 0–20°) and against the heading of the
    slope (one sector around each of the CLI's headings, 45° sectors centred
    on 0°, 45°, … 315°; 0° = the robot's 0° points uphill), one line per
    scheme. Without ``result`` it runs :func:`envelope_sweep` (``n`` draws)."""
    r = result if result is not None else envelope_sweep(n, seed)
    headings = np.asarray(ENVELOPE_DRAWS["headings_deg"], dtype=float)
    half = 180.0 / len(headings)
    slope = np.asarray(r.parameters["slope_deg"], dtype=float)
    heading = np.mod(np.asarray(r.parameters["terrain.ascent_heading_deg"], dtype=float) + half, 360.0) - half
    slope_lo, slope_hi = ENVELOPE_SPEC["slope_deg"]
    slope_edges = np.linspace(float(slope_lo), float(slope_hi), 11)
    heading_edges = np.append(headings - half, headings[-1] + half)
    fig = _figure(figsize=(10, 4), layout="constrained")
    ax1, ax2 = fig.subplots(1, 2, sharey=True)
    for s in r.schemes:
        ok = envelope_in_band(r, s)
        label = f"{LABELS.get(s, s)}: {100 * ok.mean():.2f} % in band"
        c = COLOURS.get(s)
        ax1.plot(0.5 * (slope_edges[1:] + slope_edges[:-1]), 100 * _binned(slope, ok, slope_edges), "o-", color=c, label=label)
        ax2.plot(0.5 * (heading_edges[1:] + heading_edges[:-1]), 100 * _binned(heading, ok, heading_edges), "s-", color=c, label=label)
    ax1.set(xlabel="slope (°)", ylabel="runs ending in band (%)", title="Against the slope")
    ax2.set(xlabel="heading of the slope's ascent (°; 0 = the robot's 0° uphill)", title="Against the heading")
    ax2.set_xticks(headings)
    for a in (ax1, ax2):
        a.set_ylim(-2, 102)
        a.grid(True, alpha=0.3)
        a.legend(fontsize=8, loc="lower left")
    import textwrap

    fig.suptitle(textwrap.fill(_envelope_title(r), 110), fontsize=9)
    return fig


#: The figures this module draws, by name, for :mod:`sph.figures`.
FIGURES: Dict[str, Callable[[], "Figure"]] = {
    "fig5": fig5,
    "fig6": fig6,
    "fig7": fig7,
    "fig9": fig9,
}
