"""Result types of the simulations: frozen dataclasses of numpy arrays and
metrics, picklable (for multiprocessing, Dask, Ray)."""

from __future__ import annotations

import importlib
import os
from dataclasses import asdict, dataclass, field, fields
from typing import Any, Dict, List, Optional, Tuple, Union

import numpy as np
import numpy.typing as npt

F64 = npt.NDArray[np.float64]


def _short(value: Any) -> str:
    """One field of a result as a short repr: arrays by shape, dicts and
    lists by size, scalars and strings as themselves."""
    if isinstance(value, np.ndarray):
        return f"<array {value.shape} {value.dtype}>"
    if isinstance(value, dict):
        return f"<dict of {len(value)}>"
    if isinstance(value, (list, tuple)) and len(value) > 4:
        return f"<{type(value).__name__} of {len(value)}>"
    r = repr(value)
    return r if len(r) <= 60 else r[:57] + "..."


class _ShortRepr:
    """``Type(field=short, ...)``: a result's repr without its arrays."""

    def __repr__(self) -> str:
        parts = ", ".join(f"{f.name}={_short(getattr(self, f.name))}" for f in fields(self))  # type: ignore[arg-type]
        return f"{type(self).__name__}({parts})"


@dataclass(frozen=True, repr=False)
class SimResult(_ShortRepr):
    """One robot run of sph-sim.

    ``signals`` maps flat names to arrays, one value per controller sample:
    ``time_s``, ``motor.<fl|fr|bl|br>.<field>`` (motor-shaft rad, V, counts,
    rad/s; e.g. ``motor.fl.applied_v``) and ``chassis.<field>`` (m, rad,
    m/s). ``metrics`` is the object ``sph-sim run --json`` prints (mm,
    degrees, s). ``scenario`` is the scenario exactly as run.
    """

    scheme: str
    scenario: Any
    metrics: Dict[str, Any]
    signals: Dict[str, F64]
    stick_slip_events: int
    mode_fallbacks: int

    def __getitem__(self, name: str) -> F64:
        """A signal by its flat name."""
        return self.signals[name]

    @property
    def time_s(self) -> F64:
        """Sample times, s."""
        return self.signals["time_s"]

    @classmethod
    def _from_raw(cls, raw: Dict[str, Any]) -> "SimResult":
        return cls(**{f.name: raw[f.name] for f in fields(cls)})


@dataclass(frozen=True, repr=False)
class LoggedRun(_ShortRepr):
    """One run of an sph MCAP log: the scenario and metrics stored with it,
    its series rebuilt (same flat names as :class:`SimResult`), and every
    channel as ``{topic: {"schema", "log_time_s", field: array}}``."""

    scheme: str
    scenario: Any
    metrics: Dict[str, Any]
    signals: Dict[str, F64]
    channels: Dict[str, Dict[str, Any]]


@dataclass(frozen=True, repr=False)
class Log(_ShortRepr):
    """An sph MCAP log read back: its runs by scheme, and the channels
    outside any run (``/tf``)."""

    runs: Dict[str, LoggedRun]
    channels: Dict[str, Dict[str, Any]]

    @classmethod
    def _from_raw(cls, raw: Dict[str, Any]) -> "Log":
        runs = {k: LoggedRun(**v) for k, v in raw["runs"].items()}
        return cls(runs=runs, channels=raw["channels"])


@dataclass(frozen=True, repr=False)
class SweepResult(_ShortRepr):
    """A Monte Carlo sweep: ``parameters`` of each run (``slope_deg``,
    ``payload_kg``: shape (n,); per-motor ``*_scale`` and ``delay_offset_s``:
    shape (n, 4), wheels FL, FR, BL, BR; every ``vary`` key under its dotted
    name, shape (n,)) and, per scheme, every numeric metric as an array of
    shape (n,) (NaN where a run failed, see ``failures``: (run, scheme,
    reason)). ``drawn`` names the parameters the sweep drew."""

    n: int
    seed: int
    scenario: Any
    schemes: List[str]
    parameters: Dict[str, npt.NDArray[np.float64]]
    metrics: Dict[str, Dict[str, F64]]
    failures: List[Tuple[int, str, str]]
    drawn: List[str] = field(default_factory=list)

    @classmethod
    def _from_raw(cls, raw: Dict[str, Any]) -> "SweepResult":
        return cls(**{f.name: raw[f.name] for f in fields(cls)})

    def in_band(self, scheme: str, pulses: float = 2.0) -> npt.NDArray[np.bool_]:
        """Per run: did ``scheme`` end within ±``pulses`` encoder pulses of
        the target (``sse_mm``, the true error, against the scenario's pulse
        of travel)? A failed run is not in the band. The envelope's
        criterion (every wheel within its band) is :func:`sph.envelope_in_band`."""
        sse = self.metrics[scheme]["sse_mm"]
        with np.errstate(invalid="ignore"):
            return np.asarray(sse <= pulses * float(self.scenario.pulse_mm), dtype=bool)

    def to_pandas(self) -> Any:
        """One row per (run, scheme): ``run``, ``scheme``, every drawn
        parameter (per-motor ones as ``name[0]`` … ``name[3]``), every
        metric, and ``failure`` (the reason, or None). Needs pandas (the
        ``sph[pandas]`` extra)."""
        pd = _optional("pandas", "to_pandas")
        runs = np.arange(self.n)
        reasons = {(r, s): why for r, s, why in self.failures}
        frames = []
        for s in self.schemes:
            cols: Dict[str, Any] = {"run": runs, "scheme": np.full(self.n, s, dtype=object)}
            for name in self.drawn:
                v = np.asarray(self.parameters[name])
                if v.ndim == 1:
                    cols[name] = v
                else:
                    for i in range(v.shape[1]):
                        cols[f"{name}[{i}]"] = v[:, i]
            for m, v in self.metrics[s].items():
                cols[m] = v
            cols["failure"] = [reasons.get((int(r), s)) for r in runs]
            frames.append(pd.DataFrame(cols))
        if not frames:
            return pd.DataFrame()
        df = pd.concat(frames, ignore_index=True)
        order = {s: i for i, s in enumerate(self.schemes)}
        df["_order"] = df["scheme"].map(order)
        return df.sort_values(["run", "_order"], kind="stable").drop(columns="_order").reset_index(drop=True)

    def to_parquet(self, path: Union[str, "os.PathLike[str]"]) -> None:
        """Writes :meth:`to_pandas` to a Parquet file. Needs pandas and
        pyarrow (the ``sph[pandas]`` extra)."""
        _optional("pyarrow", "to_parquet")
        self.to_pandas().to_parquet(path, index=False)


def _optional(module: str, what: str) -> Any:
    """``module``, or an ImportError naming the extra that installs it."""
    try:
        return importlib.import_module(module)
    except ImportError as e:
        raise ImportError(
            f"SweepResult.{what} needs {module}: pip install 'sph[pandas]'"
        ) from e


@dataclass(frozen=True, repr=False)
class LinearResult(_ShortRepr):
    """One run of the nominal linear loop (Fig. 5/6), sampled at k·Ts.

    Arrays (one value per sample): ``t_s`` (s), ``reference_rad`` and
    ``output_rad`` (motor-shaft rad), ``command_v``, ``disturbance_v`` and
    ``disturbance_estimate_v`` (V). Metrics, after the disturbance onset:
    ``sse_rad`` (error r − θ at the end, rad), ``peak_error_rad``,
    ``iae_rad_s`` (∫|e| dt, rad·s), ``settling_s`` (time after the onset
    from which |e| stays within ``settling_band_rad``; None if it does not
    end within it, or if there is no band), ``drift_rad_s`` (slope of e
    over the last second).

    ``settling_band_rad``: one encoder count of the true plant's encoder
    (``Plant(..., counts_per_turn=...)``; the controller's model's if the
    true plant has none), rad; None when neither has an encoder.
    ``spectral_radius`` (a property, computed when first read): the largest
    pole magnitude |z| of the sampled closed loop (the controller at Ts on
    the true plant), and ``stable`` = ``spectral_radius < 1``; an unstable
    loop's metrics describe a diverging run.
    """

    scheme: str
    t_s: F64
    reference_rad: F64
    output_rad: F64
    command_v: F64
    disturbance_v: F64
    disturbance_estimate_v: F64
    sse_rad: float
    peak_error_rad: float
    iae_rad_s: float
    settling_s: Optional[float]
    drift_rad_s: float
    settling_band_rad: Optional[float] = None

    def _stability(self) -> Tuple[float, bool]:
        # Computed when first read (a pulse response and its realisation
        # cost about as much as the run): kept with the result.
        cached = self.__dict__.get("_stability_value")
        if cached is None:
            from sph import _sph

            controller = self.__dict__.get("_controller")
            if controller is None:
                raise ValueError("stable needs the run's controller: a LinearResult from sph.simulate_linear")
            cached = _sph.sampled_stability(controller, self.__dict__.get("_plant"))
            self.__dict__["_stability_value"] = cached
        return cached

    @property
    def spectral_radius(self) -> float:
        """Largest closed-loop pole |z| of the sampled loop (the controller
        at Ts on the run's true plant; ``sph.sampled_stability``)."""
        return self._stability()[0]

    @property
    def stable(self) -> bool:
        """``spectral_radius < 1``: False flags a diverging run."""
        return self._stability()[1]

    @property
    def error_rad(self) -> F64:
        """Tracking error r − θ at every sample, rad."""
        return self.reference_rad - self.output_rad

    @property
    def metrics(self) -> Dict[str, Any]:
        """The metrics as a dict (the keys of ``sph-sim --json``)."""
        return {
            "scheme": self.scheme,
            "sse_rad": self.sse_rad,
            "peak_error_rad": self.peak_error_rad,
            "iae_rad_s": self.iae_rad_s,
            "settling_s": self.settling_s,
            "drift_rad_s": self.drift_rad_s,
            "settling_band_rad": self.settling_band_rad,
            "spectral_radius": self.spectral_radius,
            "stable": self.stable,
        }

    def to_dict(self) -> Dict[str, Any]:
        """Every field as a dict, with ``spectral_radius`` and ``stable``."""
        d = asdict(self)
        d["spectral_radius"], d["stable"] = self._stability()
        return d

    @classmethod
    def _from_raw(cls, raw: Dict[str, Any], controller: Any = None, plant: Any = None) -> "LinearResult":
        # The frozen __init__ sets every field through object.__setattr__,
        # several µs per result; `simulate_linear` of a short loop takes
        # ~80 µs in all, so the instance dictionary is filled directly.
        # `controller` and `plant` (the run's) give `stable` when read.
        obj = object.__new__(cls)
        obj.__dict__.update({name: raw[name] for name in _LINEAR_FIELDS})
        obj.__dict__["_controller"] = controller
        obj.__dict__["_plant"] = plant
        return obj


_LINEAR_FIELDS = tuple(f.name for f in fields(LinearResult))


@dataclass(frozen=True, repr=False)
class Margin(_ShortRepr):
    """The robustness of a controller's design against a true plant
    (:func:`sph.margin`).

    ``min_margin`` = min over the grid of Φ(ω)/|Δ(jω)| (eq. 23 holds on the
    grid when > 1) at ``omega_at_min_rad_s``; the curves ``omega_rad_s``,
    ``phi`` and ``delta_abs``. Φ is the continuous-time loop's and the grid
    runs past the Nyquist frequency ``nyquist_rad_s`` = π/Ts, where it says
    nothing about the sampled loop: ``spectral_radius`` (largest closed-loop
    pole |z| of the controller at Ts on the true plant) and ``stable``
    (< 1) are the sampled loop's verdict.
    """

    scheme: str
    min_margin: float
    omega_at_min_rad_s: float
    spectral_radius: float
    stable: bool
    nyquist_rad_s: float
    omega_rad_s: F64
    phi: F64
    delta_abs: F64

    @classmethod
    def _from_raw(cls, raw: Dict[str, Any]) -> "Margin":
        return cls(**{f.name: raw[f.name] for f in fields(cls)})
