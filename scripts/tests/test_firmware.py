"""Tests of the readers of scripts/firmware.py (disassembly, exec log) on
synthetic tool output whose answers are known by construction.

    python3 -m unittest discover -s scripts/tests
"""

from __future__ import annotations

import importlib.util
import sys
import tempfile
import unittest
from pathlib import Path

SCRIPT = Path(__file__).resolve().parents[1] / "firmware.py"
_spec = importlib.util.spec_from_file_location("firmware", SCRIPT)
assert _spec is not None and _spec.loader is not None
fw = importlib.util.module_from_spec(_spec)
sys.modules["firmware"] = fw  # dataclasses look their module up
_spec.loader.exec_module(fw)

# objdump -d -C --no-show-raw-insn lines (address, tab, instruction).
DIS = [
    "     100:\tpush\t{r4, r5, r6, r7, lr}",
    "     102:\tvpush\t{d8-d9}",
    "     106:\tsub\tsp, #24",
    "     108:\tstr.w\tr8, [sp, #-4]!",
    "     10c:\tbl\t200 <sph_core::Drive::step>",
    "     110:\tbl\t200 <sph_core::Drive::step>",
    "     114:\tbeq.n\t120 <sph_scenario::controller_step+0x20>",
    "     116:\tb.w\t300 <__aeabi_memcpy>",
    "     11a:\tvdiv.f32\ts0, s1, s2",
]


class Disassembly(unittest.TestCase):
    def test_frame_counts_every_push_and_sp_subtraction_once(self) -> None:
        # 5 registers x 4 B + 2 d-registers x 8 B + 24 B + 4 B.
        self.assertEqual(fw.frame_bytes(DIS), 20 + 16 + 24 + 4)
        self.assertEqual(fw.nregs("{}"), 0)
        self.assertEqual(fw.nregs("{r4-r11, lr}"), 9)

    def test_callees_are_function_entries_only(self) -> None:
        # Calls and tail calls to an entry; the branch inside a function
        # (`+0x20`) is not a callee.
        self.assertEqual(fw.callees(DIS), [0x200, 0x300])

    def test_division_is_found(self) -> None:
        self.assertEqual([line for line in DIS if fw.DIV_SQRT.search(line)], [DIS[-1]])


def exec_line(pc: int) -> str:
    return f"Trace 0: 0x7f0000000000 [00000000/{pc:08x}/00000000/ff200000] fn\n"


class ExecLog(unittest.TestCase):
    def test_calls_are_counted_from_entry_to_the_return_to_a_caller(self) -> None:
        caller = (0x1000, 0x1100)
        root, other = 0x2000, 0x3000
        pcs = [0x1004, root, root + 2, 0x4000, root + 4, 0x1008]  # 4 instructions
        pcs += [other, other + 2, 0x100C]  # 2 of the second root
        pcs += [root, 0x4000, 0x4002, 0x1010]  # 3
        with tempfile.TemporaryDirectory() as d:
            log = Path(d) / "exec.log"
            log.write_text("".join(exec_line(pc) for pc in pcs))
            counts = fw.count_exec_log(log, [root, other, 0x5000], [caller])
        self.assertEqual(counts, [(2, 7, 3, 4), (1, 2, 2, 2), (0, 0, 0, 0)])


if __name__ == "__main__":
    unittest.main()
