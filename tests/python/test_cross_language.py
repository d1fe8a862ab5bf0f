"""The Python leg of the cross-language check: the committed vectors
(tests/data/cross_language.txt, written and checked by the Rust test
tests/cross_language.rs against sph-core, the C API and the firmware's host
twin) replayed through `sph.SPH` give sph-core's f64 outputs bit for bit."""

from __future__ import annotations

import math
import struct
from pathlib import Path
from typing import List, Tuple

import sph

VECTORS = Path(__file__).resolve().parents[1] / "data" / "cross_language.txt"


def f64(hex_bits: str) -> float:
    return float(struct.unpack(">d", bytes.fromhex(hex_bits))[0])


def bits(x: float) -> str:
    return struct.pack(">d", x).hex()


def rows() -> List[Tuple[int, float, int, List[str]]]:
    out = []
    for line in VECTORS.read_text().splitlines():
        if line.startswith("#"):
            continue
        f = line.split()
        assert len(f) == 15, line
        out.append((int(f[1]), f64(f[3]), int(f[4]), f[10:15]))
    return out


def test_sph_gives_sph_cores_f64_bits_on_the_committed_sequence() -> None:
    r = rows()
    assert len(r) == 541
    ctl = sph.SPH(sph.Plant.paper(), friction=sph.FrictionCompensator.paper("hold-load-pulse"))
    acting = 0
    for k, (reference_counts, frac, measured_counts, want) in enumerate(r):
        applied = ctl.step_counts(reference_counts, frac, measured_counts, rad_per_count=math.pi / 2)
        got = [bits(x) for x in (ctl.command_v, applied, ctl.linear_v, ctl.h_v, ctl.disturbance_estimate_v)]
        assert got == want, f"sample {k}: (command, applied, linear, h, d_hat) {got} vs sph-core {want}"
        acting += applied != ctl.linear_v
    # The sequence exercises the friction rule, not only the linear law.
    assert acting > 10
