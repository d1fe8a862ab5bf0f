"""sph: SP-H (modified Smith predictor) control of DC-motor actuators with delay.

Python bindings of the Rust crates of the sph project (Mehallel et al.,
*Actuators* 2024, 13, 46). The controllers, tuning rules and discretisation
run in Rust (``sph._sph``); this package re-exports them.

Units and frame: every angle is a **motor-shaft** angle in radians (the frame
of the paper's Table 1; travel ``x = R·θ/n`` with R = 38 mm, n = 75; one
count of the paper's 4-count encoder is π/2 rad, ``Plant(...,
counts_per_turn=...)`` carries yours), voltages are volts at the
servo-amplifier input, times are seconds. docs/your-motor.md walks a motor
of your own from datasheet to export.

Quick start::

    import sph
    plant = sph.Plant.paper()              # A0 = 1631.32, B0 = 19.97, L0 = 0.0539 s
    ctl = sph.SPH(plant)                   # the paper's tuning (None = rules)
    volts = ctl.step(3.14159, 0.0)         # reference, measurement (rad) -> V
    ctl.prediction_rad, ctl.h_v, ctl.disturbance_estimate_v

Every refused argument raises :class:`sph.ParameterError` (a ``ValueError``);
a wrong type raises ``TypeError``.
"""

import functools as _functools
import inspect as _inspect
import math as _math
import os as _os
from typing import Any as _Any
from typing import Callable as _Callable
from typing import TypeVar as _TypeVar
from typing import cast as _cast
from typing import Dict as _Dict
from typing import Mapping as _Mapping
from typing import Optional as _Optional
from typing import Sequence as _Sequence
from typing import Tuple as _Tuple
from typing import Union as _Union

from sph import _sph, _sweep
from sph._results import LinearResult, Log, LoggedRun, Margin, SimResult, SweepResult
from sph._sph import (
    DELAY_CAPACITY,
    DSMCIS,
    SP,
    SPF,
    SPH,
    SPIMPACT,
    SPPID,
    Controller,
    DiscreteModel,
    FrictionCompensator,
    MotorPhysics,
    ParameterError,
    Plant,
    Scenario,
    __version__,
    discretise,
    disturbance_scale,
    delta,
    envelope_draws,
    envelope_in_band,
    envelope_spec,
    h_coefficients,
    h_gain,
    identify,
    inertia_mismatch,
    tuned_designs,
    pd_from_poles,
    phi,
    pid_pole_placement,
)

_F = _TypeVar("_F", bound=_Callable[..., _Any])


def _keywords_listed(fn: _F) -> _F:
    """``fn``, refusing an unknown keyword with the message the Rust
    callables give: the keyword, and every keyword ``fn`` accepts."""
    accepted = list(_inspect.signature(fn).parameters)

    @_functools.wraps(fn)
    def wrapper(*args: _Any, **kwargs: _Any) -> _Any:
        unknown = [k for k in kwargs if k not in accepted]
        if unknown:
            what = "an unexpected keyword argument" if len(unknown) == 1 else "unexpected keyword arguments"
            raise TypeError(
                f"{fn.__name__}() got {what} {', '.join(repr(k) for k in unknown)}; "
                f"it accepts {', '.join(repr(k) for k in accepted)}"
            )
        return fn(*args, **kwargs)

    return _cast(_F, wrapper)


_ScenarioLike = _Union[str, "_os.PathLike[str]", _Dict[str, _Any], Scenario]


@_keywords_listed
def simulate(
    scenario: _ScenarioLike = "paper",
    scheme: _Optional[str] = None,
    out: _Optional[_Union[str, "_os.PathLike[str]"]] = None,
    log_format: str = "json",
    controller: str = "host",
) -> SimResult:
    """Runs the four-motor robot of sph-sim in Rust (the GIL released).

    ``scenario`` is a built-in name (``Scenario.BUILTIN_NAMES``), a TOML
    path, a dict of the same keys, or a :class:`Scenario`; ``scheme`` one of
    "sp", "sp-h", "sp-pid", ... (default: the scenario's); with ``out`` the
    run is also written to that MCAP log, its messages in ``log_format``:
    ``"json"`` (JSON-Schema, the Foxglove layout) or ``"ros2"`` (ros2msg
    schemas, CDR: ROS 2 tools; crates/sph-sim/README.md, "ROS 2 logs").
    ``controller`` drives the robot: "host" (the simulator's f64
    controllers), "host-f32" (the board's f32 twin) or "qemu" (the
    processor-in-the-loop image under ``qemu-system-arm``;
    docs/firmware.md); "host-f32" and "qemu" run sp-h.
    """
    return SimResult._from_raw(_sph.simulate(scenario, scheme, out, log_format, controller))


@_keywords_listed
def read_log(path: _Union[str, "_os.PathLike[str]"]) -> Log:
    """Reads an MCAP log written by sph-sim (or :func:`simulate`), in
    either encoding (``json`` or ``ros2``): every run's scenario, metrics
    and signals, and every channel, as numpy arrays."""
    return Log._from_raw(_sph.read_log(path))


@_keywords_listed
def sweep(
    scenario: _ScenarioLike,
    n: int,
    seed: int = 0,
    schemes: _Optional[_Sequence[str]] = None,
    slope_deg: _Optional[_Tuple[float, float]] = None,
    payload_kg: _Optional[_Tuple[float, float]] = None,
    motor_spread: float = 0.0,
    delay_spread_s: float = 0.0,
    threads: _Optional[int] = None,
    vary: _Optional[_Mapping[str, _Tuple[float, float]]] = None,
    executor: _Any = None,
    chunk_runs: _Optional[int] = None,
    sampling: str = "uniform",
) -> SweepResult:
    """A Monte Carlo sweep of ``scenario`` over ``n`` random draws, run by
    sph-sim's sweep engine in Rust with the GIL released.

    Each draw takes the slope uniformly in ``slope_deg`` = (lo, hi) degrees
    and the payload in ``payload_kg`` = (lo, hi) kg (None: the scenario's),
    scales each motor's K_m, J_m, ν, stiction and Coulomb friction by a
    factor uniform in [1 − motor_spread, 1 + motor_spread], offsets its
    delay by up to ±``delay_spread_s`` s, and draws every key of ``vary``
    (dotted scenario keys, e.g. ``{"terrain.ascent_heading_deg": (0, 360),
    "spread.delay_offset_s[2]": (-0.003, 0.003)}``) in its (lo, hi) range;
    ``sampling="latin-hypercube"`` stratifies every drawn quantity over the
    runs. Bad keys or ranges raise :class:`ParameterError` naming the key
    before any run. Draw i depends only on (seed, i): the result is bit for
    bit the same for any ``threads``, ``chunk_runs`` or ``executor``.

    Every scheme in ``schemes`` (default: the scenario's) runs on every draw;
    a run that fails gives NaN metrics and an entry in ``failures``.

    ``executor``: None (this process, ``threads`` threads, default every
    core), a ``concurrent.futures.Executor`` (e.g. ``ProcessPoolExecutor``)
    or a ``dask.distributed.Client`` (the ``sph[dask]`` extra). The runs are
    cut into chunks of ``chunk_runs`` (default: four chunks per worker);
    each task ships only (spec, first run, count) and returns columns,
    assembled in run order (with an executor, each task runs on ``threads``
    threads, default 1).
    """
    spec = _sph.sweep_spec(
        scenario,
        n,
        seed,
        None if schemes is None else list(schemes),
        slope_deg,
        payload_kg,
        motor_spread,
        delay_spread_s,
        None if vary is None else dict(vary),
        sampling,
    )
    raw = _sweep.run(spec, threads, executor, chunk_runs)
    return SweepResult._from_raw(
        {
            "n": spec.runs,
            "seed": spec.seed,
            "scenario": spec.scenario,
            "schemes": spec.schemes,
            "parameters": raw["parameters"],
            "metrics": raw["metrics"],
            "failures": raw["failures"],
            "drawn": raw["drawn"],
        }
    )


@_keywords_listed
def simulate_linear(
    controller: Controller,
    plant: _Optional[Plant] = None,
    t_end_s: float = 20.0,
    reference_rad: float = _math.pi,
    disturbance: str = "step",
    amplitude: float = 2.0,
    t_disturbance_s: float = 2.0,
    width_s: _Optional[float] = None,
    substeps: int = 25,
) -> LinearResult:
    """The nominal closed loop of the paper's Fig. 5/6, run in Rust.

    ``controller`` (a copy, reset; it is not modified) against the linear
    plant ``A/(s(s+B))·e^(−L·s)·(u + d)`` (``plant``, default: the
    controller's model), integrated exactly in continuous time: the held
    voltage reaches the plant ``L`` later, switching mid-sample.

    Args:
        t_end_s: length of the run, s.
        reference_rad: reference step from t = 0, motor-shaft rad.
        disturbance: "step" (``amplitude`` V), "ramp" (``amplitude`` V/s),
            "pulse" (``amplitude`` V for ``width_s`` s) or "none".
        t_disturbance_s: onset of the disturbance, s.
        substeps: points per sample of the fine grid the metrics use.

    The controller's own output limit applies: build it with a large
    ``output_limit_v`` for the paper's unsaturated comparison.
    """
    raw = _sph.simulate_linear(
        controller,
        plant,
        t_end_s,
        reference_rad,
        disturbance,
        amplitude,
        t_disturbance_s,
        width_s,
        substeps,
    )
    return LinearResult._from_raw(raw, controller.copy(), plant)


@_keywords_listed
def margin(
    controller: Controller,
    true_plant: Plant,
    *,
    omega_min_rad_s: float = 0.01,
    omega_max_rad_s: float = 1000.0,
    points: int = 4001,
) -> Margin:
    """The robustness of ``controller``'s design against ``true_plant``.

    ``min_margin`` = min Φ(ω)/|Δ(jω)| (eq. 23–25) over ``points``
    log-spaced frequencies from ``omega_min_rad_s`` to ``omega_max_rad_s``
    (rad/s), with ``omega_at_min_rad_s``; beside it the sampled loop's
    ``spectral_radius`` and ``stable``. Φ is the continuous-time loop's and
    is evaluated past the Nyquist frequency π/Ts (``nyquist_rad_s``): trust
    ``stable`` for the sampled loop. Computed in Rust (sph-design's
    robustness module).
    """
    return Margin._from_raw(
        _sph.margin(
            controller,
            true_plant,
            omega_min_rad_s=omega_min_rad_s,
            omega_max_rad_s=omega_max_rad_s,
            points=points,
        )
    )


__all__ = [
    "DELAY_CAPACITY",
    "DSMCIS",
    "LinearResult",
    "Margin",
    "SP",
    "SPF",
    "SPH",
    "SPIMPACT",
    "SPPID",
    "Controller",
    "DiscreteModel",
    "FrictionCompensator",
    "MotorPhysics",
    "Log",
    "LoggedRun",
    "ParameterError",
    "Plant",
    "Scenario",
    "SimResult",
    "SweepResult",
    "__version__",
    "discretise",
    "disturbance_scale",
    "delta",
    "envelope_draws",
    "envelope_in_band",
    "envelope_spec",
    "h_coefficients",
    "h_gain",
    "identify",
    "inertia_mismatch",
    "margin",
    "tuned_designs",
    "pd_from_poles",
    "phi",
    "pid_pole_placement",
    "read_log",
    "simulate",
    "simulate_linear",
    "sweep",
]
