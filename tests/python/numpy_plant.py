"""An independent plant for closed-loop tests, written in numpy/scipy only.

The continuous model is θ'' = −B·θ' + A·(u(t − L) + d(t)) (motor frame, rad,
V, s). The controller's output is held (ZOH) from its sample instant and
reaches the plant exactly L seconds later, so with a fractional delay the
plant input switches mid-sample. Between switching instants everything is
integrated exactly with the matrix exponential of the augmented system

    z = [θ, ω, u, d, r],   ż = M·z,   M = [[0, 1, 0, 0, 0],
                                           [0, −B, A, A, 0],
                                           [0, 0, 0, 0, 0],
                                           [0, 0, 0, 0, 1],
                                           [0, 0, 0, 0, 0]]

where u is the held (delayed) voltage, d the input disturbance and r its
slope (r = 0 for a step disturbance, r = amplitude for a ramp).

Nothing here uses sph: it is the truth the bindings are checked against.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable, Dict, List, Optional, Tuple

import numpy as np
from scipy.linalg import expm


@dataclass
class NumpyPlant:
    a: float
    b: float
    delay_s: float
    ts: float
    z: np.ndarray = field(default_factory=lambda: np.zeros(5))
    t: float = 0.0
    # Pending input switches: (time, voltage), in time order.
    pending: List[Tuple[float, float]] = field(default_factory=list)
    # Disturbance events: (time, kind, amplitude), kind "step" or "ramp".
    events: List[Tuple[float, str, float]] = field(default_factory=list)
    _cache: Dict[float, np.ndarray] = field(default_factory=dict)

    def __post_init__(self) -> None:
        m = np.zeros((5, 5))
        m[0, 1] = 1.0
        m[1, 1] = -self.b
        m[1, 2] = self.a
        m[1, 3] = self.a
        m[3, 4] = 1.0
        self._m = m

    @property
    def theta(self) -> float:
        return float(self.z[0])

    def disturbance(self, t_s: float, kind: str, amplitude: float) -> None:
        """Schedules an input disturbance: a step of `amplitude` V or a ramp
        of `amplitude` V/s starting at `t_s`."""
        self.events.append((t_s, kind, amplitude))
        self.events.sort()

    def apply(self, u_v: float) -> None:
        """The controller's output at the current sample instant (ZOH)."""
        self.pending.append((self.t + self.delay_s, u_v))

    def _flow(self, tau: float) -> None:
        if tau <= 0.0:
            return
        key = round(tau, 15)
        e = self._cache.get(key)
        if e is None:
            e = expm(self._m * tau)
            self._cache[key] = e
        self.z = e @ self.z

    def advance(self) -> float:
        """Integrates exactly to the next sample instant; returns θ there."""
        t_end = self.t + self.ts
        while True:
            candidates = []
            if self.pending and self.pending[0][0] <= t_end + 1e-12:
                candidates.append((self.pending[0][0], 0))
            if self.events and self.events[0][0] <= t_end + 1e-12:
                candidates.append((self.events[0][0], 1))
            if not candidates:
                break
            t_ev, which = min(candidates)
            t_ev = max(t_ev, self.t)
            self._flow(t_ev - self.t)
            self.t = t_ev
            if which == 0:
                self.z[2] = self.pending.pop(0)[1]
            else:
                _, kind, amp = self.events.pop(0)
                if kind == "step":
                    self.z[3] += amp
                elif kind == "ramp":
                    self.z[4] += amp
                else:
                    raise ValueError(kind)
        self._flow(t_end - self.t)
        self.t = t_end
        return self.theta


def closed_loop(
    controller,
    plant: NumpyPlant,
    t_end_s: float,
    reference: Callable[[float], float] = lambda t: math.pi,
    disturbance: Optional[Tuple[float, str, float]] = None,
) -> Dict[str, np.ndarray]:
    """Runs `controller.step` against `plant` sample by sample.

    Returns time, reference, output θ (sampled) and voltage arrays. The
    measured θ[k] is taken at t = k·Ts before computing u[k].
    """
    if disturbance is not None:
        plant.disturbance(*disturbance)
    n = int(round(t_end_s / plant.ts))
    t = np.arange(n) * plant.ts
    r = np.empty(n)
    y = np.empty(n)
    u = np.empty(n)
    d_hat = np.empty(n)
    theta = plant.theta
    for k in range(n):
        r[k] = reference(t[k])
        y[k] = theta
        u[k] = controller.step(r[k], y[k])
        d_hat[k] = controller.disturbance_estimate_v
        plant.apply(u[k])
        theta = plant.advance()
    return {"t": t, "r": r, "y": y, "u": u, "d_hat": d_hat}
