"""python-control and scipy objects from sph's realisations.

The matrices come from Rust (``Controller.state_space()``,
``Plant.state_space(ts, pade_order)``, computed by ``sph_design::realise``);
this module only wraps them. python-control and scipy are optional: install
the extra ``sph[control]``.
"""

from __future__ import annotations

from typing import Any, Optional

CONTROLLER_INPUTS = ["reference_rad", "measured_rad"]
CONTROLLER_OUTPUTS = ["command_v"]
PLANT_INPUTS = ["command_v"]
PLANT_OUTPUTS = ["measured_rad"]


def _control() -> Any:
    try:
        import control  # type: ignore[import-untyped, unused-ignore]
    except ImportError as e:
        raise ImportError(
            "to_control() needs python-control: pip install 'sph[control]'"
        ) from e
    return control


def _signal() -> Any:
    try:
        from scipy import signal  # type: ignore[import-untyped, unused-ignore]
    except ImportError as e:
        raise ImportError("to_scipy() needs scipy: pip install 'sph[control]'") from e
    return signal


def controller_to_control(ctl: Any) -> Any:
    """``ctl``'s linear part as a discrete ``control.StateSpace``: inputs
    ``reference_rad``, ``measured_rad``; output ``command_v``; dt = ts."""
    control = _control()
    a, b, c, d, ts = ctl.state_space()
    return control.ss(
        a,
        b,
        c,
        d,
        ts,
        inputs=CONTROLLER_INPUTS,
        outputs=CONTROLLER_OUTPUTS,
        name=ctl.name,
    )


def controller_to_scipy(ctl: Any) -> Any:
    """``ctl``'s linear part as ``scipy.signal.dlti`` (dt = ts), inputs
    ``(reference_rad, measured_rad)``, output ``command_v``."""
    signal = _signal()
    a, b, c, d, ts = ctl.state_space()
    return signal.dlti(a, b, c, d, dt=ts)


def plant_to_control(plant: Any, ts: Optional[float], pade_order: int) -> Any:
    """``plant`` as a ``control.StateSpace``, input ``command_v``, output
    ``measured_rad``: discrete (dt = ts) and exact with ``ts``, else
    continuous with a Padé delay."""
    control = _control()
    a, b, c, d, dt = plant.state_space(ts, pade_order)
    return control.ss(
        a,
        b,
        c,
        d,
        0 if dt is None else dt,
        inputs=PLANT_INPUTS,
        outputs=PLANT_OUTPUTS,
        name="plant",
    )


def plant_to_scipy(plant: Any, ts: Optional[float], pade_order: int) -> Any:
    """``plant`` as ``scipy.signal.dlti`` (with ``ts``) or ``lti``."""
    signal = _signal()
    a, b, c, d, dt = plant.state_space(ts, pade_order)
    if dt is None:
        return signal.lti(a, b, c, d)
    return signal.dlti(a, b, c, d, dt=dt)
