"""Bode and Nyquist plots of SP-H's loop with python-control.

The loop gain for negative feedback, ``L(z) = −K_y(z)·P(z)``: ``K_y`` the
column of SP-H's linear part (``SPH.to_control()``) from the measured angle
to the command, ``P`` the exact sampled plant with its delay
(``Plant.to_control(ts=...)``). The gain and phase margins are printed and
marked on the Bode plot.

    pip install 'sph[control,plot]'
    python python/examples/bode.py [--out docs/figures/bode.png]
"""

from __future__ import annotations

import argparse
from typing import List, Optional

import control  # type: ignore[import-untyped, unused-ignore]
import matplotlib.pyplot as plt
import numpy as np

import sph


def main(argv: Optional[List[str]] = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="docs/figures/bode.png", help="figure path")
    args = ap.parse_args(argv)

    plant = sph.Plant.paper()
    ctl = sph.SPH(plant)
    k = ctl.to_control()
    # K_y's pole-zero cancellations removed (the realisation is joint over
    # both inputs).
    k_y = control.minreal(control.tf(k[0, 1]), tol=1e-8, verbose=False)
    loop = -k_y * control.tf(plant.to_control(ts=ctl.ts))
    gm, pm, _, wpc, wgc, _ = control.stability_margins(loop)
    print(
        f"sp-h loop: gain margin {20 * np.log10(gm):.2f} dB at {wpc:.2f} rad/s, "
        f"phase margin {pm:.2f} deg at {wgc:.2f} rad/s"
    )

    omega = np.logspace(-1, np.log10(np.pi / ctl.ts), 600)
    fig = plt.figure(figsize=(11, 5.5))
    bode_axes = np.array([[fig.add_subplot(2, 2, 1)], [fig.add_subplot(2, 2, 3)]])
    control.bode_plot(loop, omega, display_margins=True, ax=bode_axes)
    ax_n = fig.add_subplot(1, 2, 2)
    control.nyquist_plot(loop, omega, ax=ax_n)
    ax_n.set_xlim(-3, 1)
    ax_n.set_ylim(-2, 2)
    ax_n.set_title("Nyquist, L(z) = -K_y(z)·P(z)")
    fig.suptitle(f"SP-H loop at ts = {ctl.ts} s (exact sampled plant, L = {plant.delay_s} s)")
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
