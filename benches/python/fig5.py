"""The Fig. 5 closed loop (SP-H, nominal plant, step reference and step input
disturbance) written three ways that do not use sph, for the Python
benchmark (`bench.py`): with python-control, as a plain numpy loop, and with
sph's controller object stepped from Python.

The loop (motor frame, rad, V, s)::

    plant   y = G·(z^-N·u + z^-N·d)    G = ZOH of A/(s(s+B)) at Ts
    models  ŷ = G0·u,  ŷ_L = z^-N·ŷ    (G0 = G: the nominal case)
    m = y − ŷ_L
    u = Kp·(r − y − (ŷ − ŷ_L)) − H·m,  H(z) = b·(1 − z^-1)/(1 − a·z^-1)

with an integer delay of N samples (L = N·Ts; python-control has no
fractional delay without a Padé approximation), C = Kp (the paper's double
pole at −B/2) and H = k·s/(1+λs) by Tustin, k = Kp·L + B/A, λ = 0.05 s. No
saturation is reached (|u| < 8.7 V), so the loop is linear and
python-control can run it as one LTI system.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Tuple

import numpy as np


@dataclass(frozen=True)
class Fig5:
    """Parameters of the loop. Defaults: Table 1's nominal plant with a
    2-sample (0.05 s) delay, Ts = 25 ms, r = π·1(t), d = 2·1(t − 2) V,
    20 s (as sph-design's `LinearConfig::fig5`)."""

    a: float = 1631.32
    b: float = 19.97
    delay_samples: int = 2
    ts: float = 0.025
    lam: float = 0.05
    reference_rad: float = math.pi
    disturbance_v: float = 2.0
    disturbance_at_s: float = 2.0
    duration_s: float = 20.0
    # True: the plant sees d(t − L) like u(t − L); False: d(t).
    disturbance_delayed: bool = True

    @property
    def delay_s(self) -> float:
        return self.delay_samples * self.ts

    @property
    def samples(self) -> int:
        return int(round(self.duration_s / self.ts)) + 1

    @property
    def kp(self) -> float:
        return self.b * self.b / (4.0 * self.a)

    @property
    def k(self) -> float:
        return self.kp * self.delay_s + self.b / self.a

    def h_coefficients(self) -> Tuple[float, float]:
        """Tustin H: h[k] = a·h[k−1] + b·Δm[k]."""
        lam, ts = self.lam, self.ts
        return (2 * lam - ts) / (2 * lam + ts), 2 * self.k / (2 * lam + ts)

    def inputs(self) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Time, reference and disturbance at the sample instants."""
        t = np.arange(self.samples) * self.ts
        r = np.full_like(t, self.reference_rad)
        d = np.where(t >= self.disturbance_at_s - 1e-9, self.disturbance_v, 0.0)
        return t, r, d

    def zoh(self) -> Tuple[np.ndarray, np.ndarray]:
        """Exact ZOH of A/(s(s+B)) over Ts in closed form: Φ and Γ of the
        state [θ, ω]."""
        a, b, ts = self.a, self.b, self.ts
        e = math.exp(-b * ts)
        phi = np.array([[1.0, (1.0 - e) / b], [0.0, e]])
        gam = np.array([a / b * (ts - (1.0 - e) / b), a / b * (1.0 - e)])
        return phi, gam


def numpy_loop(p: Fig5) -> Tuple[np.ndarray, np.ndarray]:
    """The loop as a plain per-sample Python loop over the exact ZOH model
    (numpy for the 2×2 state update). Returns y and u at the samples."""
    _, r, d = p.inputs()
    phi, gam = p.zoh()
    n, nd = p.samples, p.delay_samples
    ha, hb = p.h_coefficients()
    kp = p.kp
    x = np.zeros(2)  # plant
    xm = np.zeros(2)  # delay-free model
    u_hist = [0.0] * nd  # model inputs u[k−N..k−1]
    v_hist = [0.0] * nd  # plant inputs
    yhat_hist = [0.0] * nd  # ŷ[k−N..k−1]
    h = 0.0
    m_prev = 0.0
    ys = np.empty(n)
    us = np.empty(n)
    for k in range(n):
        y = x[0]
        yhat = xm[0]
        yhat_l = yhat_hist[0]
        m = y - yhat_l
        h = ha * h + hb * (m - m_prev)
        m_prev = m
        u = kp * (r[k] - y - (yhat - yhat_l)) - h
        ys[k] = y
        us[k] = u
        dk = d[k]
        v = u + dk if p.disturbance_delayed else u
        v_hist.append(v)
        v_now = v_hist.pop(0)
        if not p.disturbance_delayed:
            v_now += dk
        x = phi @ x + gam * v_now
        u_hist.append(u)
        u_hist.pop(0)
        yhat_hist.append(yhat)
        yhat_hist.pop(0)
        xm = phi @ xm + gam * u
    return ys, us


def control_system(p: Fig5):  # -> control.LTI
    """The loop as one python-control system (inputs r, d; outputs y, u):
    c2d of the plant and model, the delay as z^-N states, interconnected."""
    import control as ct

    ts, nd = p.ts, p.delay_samples
    g = ct.c2d(ct.tf([p.a], [1.0, p.b, 0.0]), ts, "zoh")
    delay = ct.tf([1.0], [1.0] + [0.0] * nd, ts)  # z^-N
    ha, hb = p.h_coefficients()
    h_z = ct.tf([hb, -hb], [1.0, -ha], ts)
    plant_u = ct.ss(g * delay, inputs="u", outputs="yu", name="plant_u")
    plant_d = ct.ss(g * delay if p.disturbance_delayed else g, inputs="d", outputs="yd", name="plant_d")
    model = ct.ss(g, inputs="u", outputs="yhat", name="model")
    model_delay = ct.ss(delay, inputs="yhat", outputs="yhat_l", name="model_delay")
    h_sys = ct.ss(h_z, inputs="m", outputs="h", name="H")
    y_sum = ct.summing_junction(inputs=["yu", "yd"], output="y", name="y_sum")
    m_sum = ct.summing_junction(inputs=["y", "-yhat_l"], output="m", name="m_sum")
    kp = p.kp
    law = ct.ss(
        [],
        [],
        [],
        [[kp, -kp, -kp, kp, -1.0]],
        inputs=["r", "y", "yhat", "yhat_l", "h"],
        outputs="u",
        name="law",
        dt=ts,
    )
    return ct.interconnect(
        [plant_u, plant_d, model, model_delay, h_sys, y_sum, m_sum, law],
        inputs=["r", "d"],
        outputs=["y", "u"],
        dt=ts,
    )


def control_loop(p: Fig5, sys=None) -> Tuple[np.ndarray, np.ndarray]:
    """The loop through python-control: `control_system` then
    `forced_response`. Pass `sys` to time the response alone."""
    import control as ct

    if sys is None:
        sys = control_system(p)
    t, r, d = p.inputs()
    resp = ct.forced_response(sys, T=t, U=np.vstack([r, d]))
    return np.asarray(resp.outputs[0]), np.asarray(resp.outputs[1])


def sph_step_loop(p: Fig5, sph) -> Tuple[np.ndarray, np.ndarray]:
    """sph's SP-H controller (Rust) stepped once per sample from Python,
    closing the loop on the same exact-ZOH plant as `numpy_loop` (scalar
    arithmetic, no numpy in the loop)."""
    _, r, d = p.inputs()
    ctl = sph.SPH(sph.Plant(p.a, b=p.b, delay_s=p.delay_s))
    (p11, p12), (_, p22) = p.zoh()[0].tolist()
    g1, g2 = p.zoh()[1].tolist()
    n, nd = p.samples, p.delay_samples
    th = om = 0.0
    v_hist = [0.0] * nd
    ys = np.empty(n)
    us = np.empty(n)
    step = ctl.step
    for k in range(n):
        u = step(r[k], th)
        ys[k] = th
        us[k] = u
        dk = d[k]
        v_hist.append(u + dk if p.disturbance_delayed else u)
        v = v_hist.pop(0)
        if not p.disturbance_delayed:
            v += dk
        th, om = th + p12 * om + g1 * v, p22 * om + g2 * v
    return ys, us


class PlainSPH:
    """The SP-H law of `numpy_loop` as a plain-Python object stepped once
    per sample (scalar floats, no numpy): the peer of `sph.SPH.step` and
    `step_many` for a user who writes the controller in Python. Same
    structure as sph's SP-H on the nominal model with an integer delay of
    N samples: ŷ = G0·u, ŷ_L = z^-N·ŷ, m = y − ŷ_L, H by Tustin,
    u = Kp·(r − y − (ŷ − ŷ_L)) − H·m; no saturation."""

    def __init__(self, p: Fig5) -> None:
        (p11, p12), (_, p22) = p.zoh()[0].tolist()
        self.p12, self.p22 = p12, p22
        self.g1, self.g2 = p.zoh()[1].tolist()
        self.ha, self.hb = p.h_coefficients()
        self.kp = p.kp
        self.th = self.om = 0.0  # delay-free model ŷ, its velocity
        self.hist = [0.0] * p.delay_samples  # ŷ[k−N..k−1]
        self.h = 0.0
        self.m_prev = 0.0

    def step(self, r: float, y: float) -> float:
        yhat = self.th
        hist = self.hist
        yhat_l = hist[0]
        m = y - yhat_l
        h = self.ha * self.h + self.hb * (m - self.m_prev)
        self.h, self.m_prev = h, m
        u = self.kp * (r - y - (yhat - yhat_l)) - h
        hist.append(yhat)
        del hist[0]
        om = self.om
        self.th, self.om = yhat + self.p12 * om + self.g1 * u, self.p22 * om + self.g2 * u
        return u


def open_loop_inputs(p: Fig5, n: int) -> Tuple[np.ndarray, np.ndarray]:
    """`n` samples of reference and measurement for the controller alone
    (as from a recorded log): a slow sine from 0 and the same sine 0.1 s
    late, motor-shaft rad. Both start at 0 (every implementation starts at
    rest) and are smooth, so no encoder-jump fault is taken."""
    t = np.arange(n) * p.ts
    return 20.0 * np.sin(0.3 * t), 20.0 * np.sin(0.3 * np.maximum(t - 0.1, 0.0))


def control_controller(p: Fig5):  # -> control.LTI
    """The SP-H controller alone as one python-control system (inputs r, y;
    output u): the model, its delay and H interconnected with the law."""
    import control as ct

    ts, nd = p.ts, p.delay_samples
    g = ct.c2d(ct.tf([p.a], [1.0, p.b, 0.0]), ts, "zoh")
    delay = ct.tf([1.0], [1.0] + [0.0] * nd, ts)
    ha, hb = p.h_coefficients()
    model = ct.ss(g, inputs="u", outputs="yhat", name="model")
    model_delay = ct.ss(delay, inputs="yhat", outputs="yhat_l", name="model_delay")
    h_sys = ct.ss(ct.tf([hb, -hb], [1.0, -ha], ts), inputs="m", outputs="h", name="H")
    m_sum = ct.summing_junction(inputs=["y", "-yhat_l"], output="m", name="m_sum")
    kp = p.kp
    law = ct.ss(
        [],
        [],
        [],
        [[kp, -kp, -kp, kp, -1.0]],
        inputs=["r", "y", "yhat", "yhat_l", "h"],
        outputs="u",
        name="law",
        dt=ts,
    )
    return ct.interconnect(
        [model, model_delay, h_sys, m_sum, law], inputs=["r", "y"], outputs=["u"], dt=ts
    )


def control_controller_run(p: Fig5, sys, r: np.ndarray, y: np.ndarray) -> np.ndarray:
    """`forced_response` of `control_controller(p)` on (r, y): u."""
    import control as ct

    t = np.arange(len(r)) * p.ts
    return np.asarray(ct.forced_response(sys, T=t, U=np.vstack([r, y])).outputs).reshape(-1)
