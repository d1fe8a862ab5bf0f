"""The guide runs as written: every ```python block of docs/your-motor.md,
in order, in one namespace (in a scratch directory). The guide's steps are
walked a second time for another motor, its first block's values replaced.
The other docs' blocks are run by test_doc_blocks.py."""

from __future__ import annotations

import re
from pathlib import Path
from typing import Dict, List

import pytest

DOCS = Path(__file__).resolve().parents[2] / "docs"


def blocks(name: str) -> List[str]:
    """The ```python blocks of docs/<name>, in order."""
    text = (DOCS / name).read_text(encoding="utf-8")
    return re.findall(r"^```python\n(.*?)^```", text, flags=re.S | re.M)


def run_blocks(code: List[str], where: Path, monkeypatch: pytest.MonkeyPatch) -> Dict[str, object]:
    pytest.importorskip("matplotlib")
    monkeypatch.chdir(where)
    ns: Dict[str, object] = {"__name__": "__guide__"}
    for i, src in enumerate(code):
        try:
            exec(compile(src, f"<block {i}>", "exec"), ns)
        except Exception as e:  # pragma: no cover - the message is the point
            raise AssertionError(f"block {i} failed: {e!r}\n{src}") from e
    return ns


def test_your_motor_runs_as_written(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    code = blocks("your-motor.md")
    assert len(code) >= 8
    ns = run_blocks(code, tmp_path, monkeypatch)
    plant = ns["plant"]
    assert (plant.a, plant.b, plant.delay_s, plant.counts_per_turn) == (500.0, 8.0, 0.12, 1024)
    assert ns["chosen_pole"] < -4.0


def test_your_motor_for_a_second_motor(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    # A faster, smaller motor: 2,000 rad/(V·s²), 20 1/s, 40 ms of delay at
    # 10 ms, ±24 V, 4,096 counts.
    code = blocks("your-motor.md")
    first = code[0]
    for old, new in (
        (r"TS = 0\.025", "TS = 0.010"),
        (r"LIMIT_V = 12\.0", "LIMIT_V = 24.0"),
        (r"COUNTS = 1024", "COUNTS = 4096"),
        (r"sph\.Plant\(500\.0, b=8\.0, delay_s=0\.12,", "sph.Plant(2000.0, b=20.0, delay_s=0.04,"),
    ):
        first, n = re.subn(old, new, first)
        assert n == 1, old
    ns = run_blocks([first, *code[1:]], tmp_path, monkeypatch)
    plant = ns["plant"]
    assert (plant.a, plant.b, plant.delay_s, plant.counts_per_turn) == (2000.0, 20.0, 0.04, 4096)
    assert ns["m"].stable and ns["nominal"].stable
