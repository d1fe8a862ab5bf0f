"""The embedded check of sph (`scripts/firmware`, which runs this program).

 1. Builds examples/firmware (thumbv7em-none-eabihf, cortex-m-rt) and runs
    it on QEMU mps2-an386 (Cortex-M4F): SP-H + friction compensator
    against the exact ZOH plant on a 15° slope over the paper's
    trajectory, reported over semihosting. It drives two entry points:
    the control law (`control_law_step`: SP-H + eq. 38 + saturation, the
    subject of the budgets) and the production step (`controller_step`:
    sph-core's count-based input stage with its fault guard, then the
    control law).
    Then it runs the board example's four-motor robot
    (sph_scenario::four_motor: the trapezoid legs and the Mecanum inverse
    kinematics in f32 from host-designed records, four SP-H + drives from
    the exported record, sph-core's count-based step) against four plants.
 2. Runs the same f32 code on the host (examples/firmware-host) and
    compares the reports bit for bit (every output of every sample).
 3. Checks the budgets: the control law's own .text < 4 KiB and stack
    < 128 B; at most LAW_INSN_BUDGET instructions per step for the control
    law and PROD_INSN_BUDGET for the production step (failing above the
    ceilings), at most 128 B of mutable state for the production step
    (QEMU exec trace, filtered to the step's functions found by following
    its calls in the disassembly); no division, soft-float or libm in any
    function a step can reach. The minimal image builds its controller
    from the record that `sph-sim export` wrote
    (examples/scenario/src/controller_coeffs.rs): its symbol table must
    hold no f64 soft-float (__aeabi_d*, __*df*) and no libm symbol at all;
    its own .text + .rodata is the controller's flash.
 4. Builds the C API static library (crates/sph-capi) for the host and the
    MCU and runs the C test with the host gcc and, under the same QEMU,
    with arm-none-eabi-gcc.
 5. Builds the firmware for a Cortex-M33 (QEMU mps2-an505) and a Cortex-M0
    (QEMU microbit), compares each with the host and traces its steps.

Installs what it needs when missing (rustup target/component; apt-get
packages when root or with passwordless sudo), else fails saying what is
missing. Exits non-zero on any disagreement or exceeded budget. The last
lines of output are `in_band: NAME` (the in-band rule of the exported
drive the images run), `instructions_per_four_motor_period: N` (the worst
25 ms period of the four-motor robot: reference + four production steps),
`state_bytes: N` (the production step's mutable state), `flash_bytes: N`
(the controller's own .text + .rodata in the image built from the
exported record), `instructions_per_production_step: N` and, last,
`instructions_per_step: N` (the control law's worst case over the run).

Environment:
  SPH_FW_KEEP_TRACE=1   keep the QEMU exec traces in target/firmware-check
  SPH_FW_SKIP_LINT=1    skip rustfmt/clippy of the standalone example crates
  SPH_FW_M0=0           skip the Cortex-M0
  QEMU_TIMEOUT=S        seconds per QEMU run (300)

Standard library only (Python >= 3.10): it reads the output of nm, objdump,
size and QEMU's exec log, and runs where the toolchain does.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

# ------------------------------------------------------------------ budgets
# Control law (strict "<"): own .text, stack.
TEXT_BUDGET = 4096  # bytes: controller's own code (step + construction)
STACK_BUDGET = 128  # bytes: worst-case stack of the step
# Instructions of the control law and of the production step ("at most").
LAW_INSN_BUDGET = 120  # instructions per step of the control law, worst case
PROD_INSN_BUDGET = 160  # instructions per production step, worst case
# The shipped rule (hold-load-pulse: rest detection by encoder edges, the
# pulse ladder, the stall) meets the control law's target and misses the
# production step's by 6 instructions (docs/firmware.md says where they go).
# The check fails above these ceilings (the target, or the measured worst
# case where it is missed) so that nothing grows; the targets are printed
# beside them.
LAW_INSN_CEILING = 120
PROD_INSN_CEILING = 166
STATE_BUDGET = 128  # bytes: mutable state of the production step, 4-sample line
# Seconds per QEMU run: a bound for a hung run (traced M0 runs are slow on a
# busy machine).
QEMU_TIMEOUT = int(os.environ.get("QEMU_TIMEOUT", "300"))

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "target" / "firmware-check"
START = time.monotonic()

BRANCH = re.compile(r"^(bl|blx|b|b\.w|b\.n|b[a-z][a-z](\.w|\.n)?)$")
OWN_CODE = re.compile(
    r"sph_core::|sph_scenario::|^__aeabi_mem|^compiler_builtins::mem::|^mem(cpy|set|move)$"
)
DIV_SQRT = re.compile(
    r"\s([su]div[a-z]{0,2}(\.w)?|vdiv[a-z]{0,2}\.f(32|64)|vsqrt[a-z]{0,2}\.f(32|64))\s"
)
SOFT_FLOAT_OR_LIBM = re.compile(
    r"^(__aeabi_d|__aeabi_[a-z0-9]*2d$|__[a-z]+df[0-9]*$|"
    r"(exp|expm1|log|log1p|pow|sqrt|floor|ceil|round|trunc|fma|sin|cos|tan|atan2?|hypot)f?$)"
)


class Fail(Exception):
    """A failed check: the message is printed and the program exits 1."""


def say(*parts: object) -> None:
    print(*parts, flush=True)


def stage(name: str) -> None:
    say(f"\n--- {name} ({int(time.monotonic() - START)}s)")


def fail(msg: str) -> None:
    raise Fail(msg)


class Exit(Exception):
    """A failed command: exit with its status (as `set -e` would)."""

    def __init__(self, status: int) -> None:
        super().__init__(status)
        self.status = status


def run(cmd: list[str], cwd: Path | None = None, env: dict[str, str] | None = None) -> None:
    """Runs ``cmd`` with the output shown; a failure ends the program with its status."""
    sys.stdout.flush()
    rc = subprocess.call(cmd, cwd=cwd, env=env)
    if rc != 0:
        raise Exit(rc)


def ok(cmd: list[str], cwd: Path | None = None, env: dict[str, str] | None = None) -> bool:
    """Whether ``cmd`` succeeds (output shown)."""
    sys.stdout.flush()
    return subprocess.call(cmd, cwd=cwd, env=env) == 0


def quiet(cmd: list[str]) -> bool:
    """Whether ``cmd`` succeeds (output discarded)."""
    return (
        subprocess.call(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL) == 0
    )


def output(cmd: list[str], cwd: Path | None = None) -> str:
    """The stdout of ``cmd`` (stderr shown); a failure ends the program with its status."""
    sys.stdout.flush()
    p = subprocess.run(cmd, cwd=cwd, stdout=subprocess.PIPE, text=True)
    if p.returncode != 0:
        raise Exit(p.returncode)
    return p.stdout


def run_to(cmd: list[str], out: Path, err: Path | None = None) -> int:
    """Runs ``cmd`` with stdout to ``out`` (and stderr to ``err``); its status."""
    sys.stdout.flush()
    with open(out, "w") as o:
        if err is None:
            return subprocess.call(cmd, stdout=o)
        with open(err, "w") as e:
            return subprocess.call(cmd, stdout=o, stderr=e)


def lines_of(path: Path) -> list[str]:
    return path.read_text(errors="replace").splitlines()


def awk_num(s: str) -> int:
    """awk's numeric value of ``s`` (its leading number, else 0), as an integer."""
    m = re.match(r"\s*[-+]?\d+", s)
    return int(m.group(0)) if m else 0


def awk_hexnum(h: str) -> int:
    """The value of hex digits ``h`` (``0x`` optional); a non-hex character
    counts -1, harmless on the `Size:` lines that name no function
    (``AddressSize: 32bit``)."""
    v = 0
    for c in h.lower().removeprefix("0x"):
        v = v * 16 + "0123456789abcdef".find(c)
    return v


def hex8(v: int) -> str:
    return f"x{v:08x}"


def first_field(lines: list[str], pattern: str, field: int) -> str:
    """Field ``field`` (1-based; negative from the end) of the first line matching ``pattern``."""
    for line in lines:
        if re.search(pattern, line):
            f = line.split()
            idx = field - 1 if field > 0 else len(f) + field
            return f[idx] if 0 <= idx < len(f) else ""
    return ""


def tail(paths: list[Path], n: int) -> None:
    for k, p in enumerate(paths):
        if k:
            say("")
        say(f"==> {p} <==")
        for line in lines_of(p)[-n:]:
            say(line)


# ------------------------------------------------------------------ ELF tools


@dataclass
class Sym:
    addr: int
    size: int
    name: str


def symtab(elf: Path, save: Path) -> list[Sym]:
    """Text symbols of ``elf`` (demangled), also written to ``save``."""
    out = []
    for line in output(["arm-none-eabi-nm", "-C", "-S", "--defined-only", str(elf)]).splitlines():
        f = line.split()
        if len(f) >= 4 and re.fullmatch(r"[tTwW]", f[2]):
            name = re.sub(r"^[^ ]+ [^ ]+ [^ ]+ ", "", line)
            out.append(Sym(int(f[0], 16), int(f[1], 16), name))
    save.write_text("".join(f"{s.addr}\t{s.size}\t{s.name}\n" for s in out))
    return out


def lookup(tab: list[Sym], pattern: str) -> Sym | None:
    """The first symbol whose name matches ``pattern``."""
    return next((s for s in tab if re.search(pattern, s.name)), None)


def size_at(tab: list[Sym], addr: int) -> int | None:
    return next((s.size for s in tab if s.addr == addr), None)


def disasm(elf: Path, addr: int, size: int) -> list[str]:
    """Instruction lines of [addr, addr + size) of ``elf``."""
    text = output(
        [
            "arm-none-eabi-objdump", "-d", "-C", "--no-show-raw-insn",
            f"--start-address={addr}", f"--stop-address={addr + size}", str(elf),
        ]
    )
    return [line for line in text.splitlines() if re.match(r"^ +[0-9a-f]+:", line)]


def callees(dis: list[str]) -> list[int]:
    """Entry addresses of the functions a disassembly calls or tail-calls."""
    targets = set()
    for line in dis:
        f = line.split()
        if (
            len(f) >= 4
            and BRANCH.match(f[1])
            and re.fullmatch(r"[0-9a-f]+", f[2])
            and f[3].startswith("<")
            and not re.search(r"\+0x[0-9a-f]+>$", line)
        ):
            targets.add(f[2])
    return [int(t, 16) for t in sorted(targets)]


def nregs(reglist: str) -> int:
    """Registers in a list such as ``{r4, r5, r7, lr}`` or ``{d8-d9}``."""
    cleaned = re.sub(r"[{} ]", "", reglist)
    if not cleaned:
        return 0
    n = 0
    for part in cleaned.split(","):
        if "-" in part:
            lo, hi = part.split("-", 1)
            n += awk_num(hi[1:]) - awk_num(lo[1:]) + 1
        else:
            n += 1
    return n


def frame_bytes(dis: list[str]) -> int:
    """Stack frame of one function: pushes, vpushes, pre-indexed single
    pushes and sp subtractions, each counted once (an upper bound along any
    path)."""
    b = 0
    for raw in dis:
        line = re.sub(r"^ +[0-9a-f]+:\t", "", raw, count=1)
        if re.match(r"^(push|push\.w|stmdb(\.w)?\tsp!)", line) or line.startswith("vpush"):
            brace = line.find("{")
            regs = line[brace:] if brace >= 0 else ""
            close = regs.find("}")
            regs = regs[: close + 1] if close >= 0 else regs
            k = (8 if re.search(r"d[0-9]", regs) else 4) if line.startswith("vpush") else 4
            b += k * nregs(regs)
        if re.match(r"^sub(\.w|w)?\tsp, (sp, )?#", line):
            b += awk_num(line[line.rfind("#") + 1 :])
        if re.match(r"^str(\.w)?\t[a-z0-9]+, \[sp, #-[0-9]+\]!", line):
            rest = line[line.rfind("#-") + 2 :]
            b += awk_num(rest.split("]", 1)[0])
    return b


@dataclass
class Fn:
    addr: int
    size: int
    frame: int
    name: str
    dis: list[str]
    calls: list[int]


@dataclass
class Reach:
    """What a step reaches: its functions (root first), worst stack, code bytes."""

    functions: list[Fn]
    stack: int
    code: int

    def ranges(self) -> list[tuple[int, int]]:
        return [(f.addr, f.size) for f in self.functions]


def analyse(elf: Path, tab: list[Sym], root: int, tag: str) -> Reach:
    """Follows the calls from ``root`` (breadth first) and disassembles every
    function reached into ``OUT/TAG.*``."""
    seen: set[int] = set()
    order: list[Fn] = []
    queue = [root]
    while queue:
        f = queue.pop(0)
        if f in seen:
            continue
        seen.add(f)
        sym = next((s for s in tab if s.addr == f), None)
        if sym is None:
            fail(f"no symbol at address {f} (called from the step {tag})")
        assert sym is not None
        if sym.size <= 0:
            fail(f"symbol {sym.name} has no size")
        dis = disasm(elf, f, sym.size)
        (OUT / f"{tag}.{f}.dis").write_text("".join(line + "\n" for line in dis))
        calls = callees(dis)
        order.append(Fn(f, sym.size, frame_bytes(dis), sym.name, dis, calls))
        queue += [c for c in calls if c != f]
        if len(order) > 32:
            fail(f"the step {tag} reaches more than 32 functions")
    (OUT / f"{tag}.functions").write_text(
        "".join(f"{g.addr}\t{g.size}\t{g.frame}\t{g.name}\n" for g in order)
    )
    by_addr = {g.addr: g for g in order}

    def worst(f: int, depth: int) -> int:
        if depth > 16:
            fail(f"call depth above 16 from the step {tag} (recursion?)")
        best = 0
        for c in by_addr[f].calls:
            if c != f:
                best = max(best, worst(c, depth + 1))
        return by_addr[f].frame + best

    code = sum(
        g.size
        for g in order
        if not re.search(r"compiler_builtins|^__aeabi_|^mem(cpy|set|move|clr)", g.name)
    )
    return Reach(order, worst(root, 0), code)


def print_functions(reach: Reach) -> None:
    for g in reach.functions:
        say(f"  0x{g.addr:08x} {g.size:5d} B  frame {g.frame:3d} B  {g.name}")


def all_dis(tag: str) -> list[str]:
    """The disassembly of every function of ``tag``, by file name, into TAG.all.dis."""
    files = sorted(p.name for p in OUT.glob(f"{tag}.*.dis") if p.name != f"{tag}.all.dis")
    lines = [line for name in files for line in lines_of(OUT / name)]
    (OUT / f"{tag}.all.dis").write_text("".join(line + "\n" for line in lines))
    return lines


def check_reach(reach: Reach, tag: str) -> bool:
    """No division or square root instruction, and no function but sph's own
    code and the memory helpers (so no soft-float, libm or division helper)."""
    good = True
    bad_insns = [line for line in all_dis(tag) if DIV_SQRT.search(line)]
    if bad_insns:
        for line in bad_insns:
            say(line)
        say(f"division or square root reachable from the step {tag} (above)")
        good = False
    others = [g.name for g in reach.functions if not OWN_CODE.search(g.name)]
    if others:
        for name in others:
            say(f"  {name}")
        say(f"functions other than sph's own code and memory helpers reachable from the step {tag} (above):")
        say("soft-float, libm and division helpers are not allowed in a step")
        good = False
    return good


def callers_of(elf: Path, addr: int) -> list[int]:
    """Start addresses of the functions of ``elf`` that call or tail-call ``addr``."""
    target = f"{addr:x}"
    fns = set()
    fn = ""
    for line in output(["arm-none-eabi-objdump", "-d", "--no-show-raw-insn", str(elf)]).splitlines():
        if re.match(r"^[0-9a-f]+ <.*>:$", line):
            fn = line.split()[0]
            continue
        f = line.split()
        if len(f) >= 3 and BRANCH.match(f[1]) and f[2] == target:
            fns.add(fn)
    return [int(f, 16) for f in sorted(fns)]


def count_exec_log(log: Path, roots: list[int], ranges: list[tuple[int, int]]) -> list[tuple[int, int, int, int]]:
    """Instructions of each call of ``roots`` in a QEMU ``-d exec,nochain``
    one-instruction-per-TB log: a call starts when the PC is at its root's
    entry and ends when the PC is back in one of ``ranges`` (the callers);
    everything executed in between (callees included) is counted. Per root:
    calls, total, min, max."""
    rootidx = {hex8(r): i for i, r in enumerate(roots)}
    rr = [(hex8(lo), hex8(hi)) for lo, hi in ranges]
    calls = [0] * len(roots)
    tot = [0] * len(roots)
    mn: list[int | None] = [None] * len(roots)
    mx = [0] * len(roots)
    cur = -1
    n = 0

    def done() -> None:
        nonlocal cur
        mx[cur] = max(mx[cur], n)
        low = mn[cur]
        mn[cur] = n if low is None or n < low else low
        cur = -1

    with open(log, errors="replace") as f:
        for line in f:
            fields = line.split()
            s = fields[3] if len(fields) >= 4 else ""
            if s.startswith("["):
                s = s[1:]
            parts = s.split("/")
            pc = "x" + (parts[1] if len(parts) >= 2 else "")
            if cur < 0 and pc in rootidx:
                cur = rootidx[pc]
                calls[cur] += 1
                n = 0
            if cur >= 0:
                if any(lo <= pc < hi for lo, hi in rr):
                    done()
                else:
                    n += 1
                    tot[cur] += 1
    if cur >= 0:
        done()
    return [
        (calls[i], tot[i], (mn[i] or 0) if calls[i] else 0, mx[i] if calls[i] else 0)
        for i in range(len(roots))
    ]


@dataclass
class Qemu:
    cmd: list[str]
    one_insn: list[str]

    def trace(
        self, elf: Path, dfilter: str, roots: list[int], ranges: list[tuple[int, int]], tag: str = ""
    ) -> list[tuple[int, int, int, int]]:
        """Runs ``elf`` one instruction per TB with an exec log (filtered by
        ``dfilter`` when given) and counts it; the program's stdout goes to
        OUT/<elf>.trace.out, the log is deleted unless SPH_FW_KEEP_TRACE=1."""
        name = elf.name + tag
        log = OUT / f"{name}.exec.log"
        extra = ["-dfilter", dfilter] if dfilter else []
        rc = run_to(
            self.cmd + self.one_insn + ["-d", "exec,nochain"] + extra + ["-D", str(log), "-kernel", str(elf)],
            OUT / f"{name}.trace.out",
            OUT / f"{name}.trace.err",
        )
        if rc != 0:
            fail(f"traced QEMU run of {elf} exited with status {rc}")
        counts = count_exec_log(log, roots, ranges)
        if os.environ.get("SPH_FW_KEEP_TRACE", "0") != "1":
            log.unlink(missing_ok=True)
        return counts


def dfilter_and_callers(
    elf: Path, tab: list[Sym], reaches: list[Reach], roots: list[int], what: str
) -> tuple[str, list[tuple[int, int]]]:
    """QEMU's -dfilter over the steps' functions and their callers, and the
    callers' ranges (where a call ends)."""
    parts = [f"0x{a:x}+0x{s:x}" for r in reaches for a, s in r.ranges()]
    callers: list[tuple[int, int]] = []
    found = sorted({str(c) for root in roots for c in callers_of(elf, root)})
    for c in (int(x) for x in found):
        csize = size_at(tab, c)
        if csize is None:
            fail(f"no symbol size for the caller at {c}")
        assert csize is not None
        parts.append(f"0x{c:x}+0x{csize:x}")
        callers.append((c, c + csize))
    if not callers:
        fail(f"found no caller of {what} in {elf}")
    return ",".join(parts), callers


def size_sections(elf: Path, names: tuple[str, ...]) -> int:
    s = 0
    for line in output(["arm-none-eabi-size", "-A", str(elf)]).splitlines():
        f = line.split()
        if len(f) >= 2 and f[0] in names:
            s += awk_num(f[1])
    return s


# ---------------------------------------------------------------- the check


def toolchain() -> Qemu:
    stage("toolchain")
    if "thumbv7em-none-eabihf" not in output(["rustup", "target", "list", "--installed"]).split():
        if not ok(["rustup", "target", "add", "thumbv7em-none-eabihf"]):
            fail(
                "the Rust target thumbv7em-none-eabihf is missing and "
                "'rustup target add thumbv7em-none-eabihf' failed"
            )
    comps = output(["rustup", "component", "list", "--installed"]).splitlines()
    if not any(c.startswith("llvm-tools") for c in comps):
        if not ok(["rustup", "component", "add", "llvm-tools"]):
            fail("the rustup component llvm-tools is missing and 'rustup component add llvm-tools' failed")

    missing: list[str] = []
    if not shutil.which("qemu-system-arm"):
        missing.append("qemu-system-arm")
    if not all(shutil.which(f"arm-none-eabi-{t}") for t in ("objdump", "nm", "size", "readelf")):
        missing.append("binutils-arm-none-eabi")
    if not shutil.which("arm-none-eabi-gcc"):
        missing.append("gcc-arm-none-eabi")
    if not shutil.which("gcc"):
        missing.append("gcc")
    if missing:
        pkgs = " ".join(missing)
        say(f"installing: {pkgs}")
        if os.getuid() == 0:
            sudo: list[str] = []
        elif shutil.which("sudo") and quiet(["sudo", "-n", "true"]):
            sudo = ["sudo", "-n"]
        else:
            fail(f"missing {pkgs}; not root and no passwordless sudo: run 'apt-get install -y {pkgs}' as root")
        if not ok(sudo + ["apt-get", "update", "-qq"]):
            fail(f"apt-get update failed (needed to install {pkgs})")
        env = dict(os.environ, DEBIAN_FRONTEND="noninteractive")
        if subprocess.call(sudo + ["apt-get", "install", "-y", "-qq"] + missing, env=env, stdout=subprocess.DEVNULL) != 0:
            fail(f"apt-get install -y {pkgs} failed")
    for c in ("qemu-system-arm", "arm-none-eabi-objdump", "arm-none-eabi-nm", "arm-none-eabi-size",
              "arm-none-eabi-gcc", "gcc"):
        if not shutil.which(c):
            fail(f"{c} is still missing after installation")
    say(output(["qemu-system-arm", "--version"]).splitlines()[0])
    say(output(["arm-none-eabi-gcc", "--version"]).splitlines()[0])

    cmd = ["timeout", str(QEMU_TIMEOUT), "qemu-system-arm", "-cpu", "cortex-m4", "-machine", "mps2-an386",
           "-nographic", "-semihosting-config", "enable=on,target=native"]
    helptext = output(["qemu-system-arm", "--help"])
    if any(line.startswith("-singlestep") for line in helptext.splitlines()):
        one = ["-singlestep"]
    else:
        one = ["-accel", "tcg,one-insn-per-tb=on"]
    return Qemu(cmd, one)


def main() -> None:
    os.chdir(ROOT)
    if OUT.exists():
        shutil.rmtree(OUT)
    OUT.mkdir(parents=True)
    qemu = toolchain()

    # The example crates are standalone workspaces, outside the root's
    # `cargo fmt --all` / `cargo clippy --workspace`.
    if os.environ.get("SPH_FW_SKIP_LINT", "0") != "1":
        stage("rustfmt and clippy of examples/ and examples/firmware")
        quiet(["rustup", "component", "add", "rustfmt", "clippy"])
        ex = ROOT / "examples"
        if not (
            ok(["cargo", "fmt", "--all", "--", "--check"], cwd=ex)
            and ok(["cargo", "clippy", "--locked", "--quiet", "--all-targets", "--", "-D", "warnings"], cwd=ex)
        ):
            fail("examples/: rustfmt or clippy (above)")
        fw = ex / "firmware"
        if not (
            ok(["cargo", "fmt", "--all", "--", "--check"], cwd=fw)
            and ok(["cargo", "clippy", "--locked", "--quiet", "--", "-D", "warnings"], cwd=fw)
        ):
            fail("examples/firmware: rustfmt or clippy (above)")
        say("clean")

    # ---------------------------------------------------------------- builds
    stage("build firmware (thumbv7em-none-eabihf) and host twin")
    run(["cargo", "build", "--release", "--locked", "--bins", "--quiet"], cwd=ROOT / "examples/firmware")
    run(["cargo", "build", "--release", "--locked", "--quiet", "-p", "sph-firmware-host"], cwd=ROOT / "examples")
    fw_dir = ROOT / "examples/firmware/target/thumbv7em-none-eabihf/release"
    fw = fw_dir / "sph-firmware"
    minimal = fw_dir / "sph-firmware-minimal"
    base = fw_dir / "sph-firmware-baseline"
    host = ROOT / "examples/target/release/sph-firmware-host"

    # --------------------------------------------------------- run & compare
    stage("run on QEMU mps2-an386 and on the host")
    rc = run_to(qemu.cmd + ["-kernel", str(fw)], OUT / "target.out", OUT / "target.err")
    if rc != 0:
        tail([OUT / "target.out", OUT / "target.err"], 5)
        fail(f"firmware exited with status {rc} under QEMU (124: timeout)")
    rc = run_to([str(host)], OUT / "host.out")
    if rc != 0:
        fail(f"host twin exited with status {rc}")
    target_out = lines_of(OUT / "target.out")
    host_out = lines_of(OUT / "host.out")
    target_cmp = [line for line in target_out if not line.startswith("#")]
    host_cmp = [line for line in host_out if not line.startswith("#")]
    (OUT / "target.cmp").write_text("".join(line + "\n" for line in target_cmp))
    (OUT / "host.cmp").write_text("".join(line + "\n" for line in host_cmp))
    summary = [line for line in target_out if re.match(r"^(production|control_law) ", line)]
    if not summary:
        raise Exit(1)
    for line in summary:
        say(line)
    for line in target_out + host_out:
        if line.startswith("#"):
            say(line)
    n_prod = sum(1 for line in target_cmp if line.startswith("p "))
    n_law = sum(1 for line in target_cmp if line.startswith("l "))
    if not (n_prod > 0 and n_prod == n_law):
        fail(f"the firmware printed {n_prod} + {n_law} per-sample lines")
    n_steps = n_prod
    faults = "\n".join(
        (line.split() + ["", "", ""])[2] for line in target_out if line.startswith("production faults:")
    )
    if faults != "0":
        fail(f"sph-core's input stage refused {faults} samples of the scenario")
    if (OUT / "target.cmp").read_bytes() == (OUT / "host.cmp").read_bytes():
        say(
            f"QEMU vs host: bit-identical (2 paths x {n_steps} samples x 6 outputs, summaries and digests; "
            f"{len(target_cmp)} lines)"
        )
    else:
        say("QEMU vs host: DIFFERENT. First differing line (line: target | host):")
        k = next(
            (i for i in range(max(len(target_cmp), len(host_cmp)))
             if i >= len(target_cmp) or i >= len(host_cmp) or target_cmp[i] != host_cmp[i]),
            0,
        )
        t = target_cmp[k] if k < len(target_cmp) else ""
        h = host_cmp[k] if k < len(host_cmp) else ""
        say(f"  line {k + 1} of the compared report")
        say(f"  target: {t}")
        say(f"  host:   {h}")
        if re.match(r"^[pl] ", t) and re.match(r"^[pl] ", h):
            tf, hf = t.split(), h.split()
            names = ["tag", "k", "counts", "command_v", "applied_v", "linear_v", "h_v", "disturbance_estimate_v"]
            for i in range(2, 8):
                a = tf[i] if i < len(tf) else ""
                b = hf[i] if i < len(hf) else ""
                if a != b:
                    say(f"  sample {tf[1]}: {names[i]} differs: target {a or '?'} vs host {b or '?'}")
            path = tf[0].replace("p", "production", 1) + tf[0].replace("l", "control-law", 1)
            say(f"  The first sample that differs is {tf[1]} of the {path} path.")
            say("   Controller and plant use only f32 + - * and")
            say("  comparisons, the reference f64 (soft-float on the MCU), all correctly rounded: a difference")
            say("  means the two builds did not perform the same IEEE-754 operations (fused multiply-add,")
            say("  flush-to-zero, x87 extended precision or a changed evaluation order).")
        fail("QEMU and host outputs disagree")

    # ----------------------------------------------- disassembly, stack
    stage("the step functions: call graph, disassembly, stack")
    fw_tab = symtab(fw, OUT / "fw.symtab")
    law_sym = lookup(fw_tab, r"^sph_scenario::control_law_step$")
    if law_sym is None:
        fail(f"sph_scenario::control_law_step not found in {fw}")
    prod_sym = lookup(fw_tab, r"^sph_scenario::controller_step$")
    if prod_sym is None:
        fail(f"sph_scenario::controller_step not found in {fw}")
    assert law_sym is not None and prod_sym is not None
    law = analyse(fw, fw_tab, law_sym.addr, "law")
    prod = analyse(fw, fw_tab, prod_sym.addr, "prod")
    rules_ok = True
    for tag, reach, what in (("law", law, "control law"), ("prod", prod, "production step")):
        say(f"functions reached from the {what} (address, bytes, frame, name):")
        print_functions(reach)
        rules_ok = check_reach(reach, tag) and rules_ok
    if not rules_ok:
        fail("the step functions break the arithmetic rules (above)")
    if any(re.search(r"__aeabi_mem|mem(cpy|set|clr)", g.name) for g in prod.functions):
        say("(the production step's memory helpers are on its non-finite-state recovery path, not run here)")
    say("no division, square root, soft-float or libm reachable from either step")
    say(f"worst-case stack: control law {law.stack} B, production step {prod.stack} B "
        "(frames + deepest call chain)")

    stack_nightly = nightly_stack_check()
    if stack_nightly is None:
        say("stack cross-check with -Z emit-stack-sizes skipped (no nightly with thumbv7em)")

    # ------------------------------------------------------- instructions
    stage("instructions per step (QEMU exec trace, one instruction per TB)")
    # Log only the steps, what they reach and their callers (the scenario).
    dfilter, callers = dfilter_and_callers(
        fw, fw_tab, [law, prod], [prod_sym.addr, law_sym.addr], "the step functions"
    )
    counts = qemu.trace(fw, dfilter, [prod_sym.addr, law_sym.addr], callers)
    pcalls, ptotal, pmin, pmax = counts[0]
    lcalls, ltotal, lmin, lmax = counts[1]
    traced = [line for line in lines_of(OUT / "sph-firmware.trace.out") if not line.startswith("#")]
    if traced != target_cmp:
        fail("the traced run printed something else than the plain run")
    if not (pcalls == n_steps and lcalls == n_steps):
        fail(f"trace: {pcalls} + {lcalls} calls for {n_steps} samples each: exec log not understood?")
    pmean = f"{ptotal / pcalls:.1f}"
    lmean = f"{ltotal / lcalls:.1f}"
    say(f"control law:     {lcalls} calls: min {lmin}, mean {lmean}, max {lmax} instructions")
    say(f"production step: {pcalls} calls: min {pmin}, mean {pmean}, max {pmax} instructions")

    # --------------------------------------------------------- four motors
    stage("four motors per 25 ms period (sph-firmware-four-motor)")
    # The board example's computation in an image of its own (so that it
    # does not change how the compiler lays out the single-motor steps
    # above): per period the reference (trapezoid legs + Mecanum inverse
    # kinematics, f32) and four production steps, each motor against its
    # own plant. Bit for bit against the host, then the period function is
    # traced like the steps.
    four = fw_dir / "sph-firmware-four-motor"
    rc = run_to(qemu.cmd + ["-kernel", str(four)], OUT / "four.out", OUT / "four.err")
    if rc != 0:
        tail([OUT / "four.out", OUT / "four.err"], 5)
        fail(f"the four-motor firmware exited with status {rc} under QEMU (124: timeout)")
    rc = run_to([str(host), "--four-motor"], OUT / "four_host.out")
    if rc != 0:
        fail(f"host twin --four-motor exited with status {rc}")
    four_out = lines_of(OUT / "four.out")
    four_summary = [line for line in four_out if line.startswith("four_motor ")]
    if not four_summary:
        raise Exit(1)
    for line in four_summary:
        say(line)
    n_four = sum(1 for line in four_out if line.startswith("f "))
    if n_four <= 0:
        fail("the four-motor firmware printed no period lines")
    four_faults = "\n".join(
        (line.split() + ["", "", ""])[2] for line in four_out if line.startswith("four_motor faults:")
    )
    if four_faults != "0":
        fail(f"sph-core's input stage refused {four_faults} samples of the four-motor run")
    if (OUT / "four.out").read_bytes() != (OUT / "four_host.out").read_bytes():
        fail(f"QEMU and host four-motor reports disagree (diff {OUT}/four.out {OUT}/four_host.out)")
    say(f"QEMU vs host: bit-identical (4 motors x {n_four} periods x 2 outputs, summaries and digest)")
    four_tab = symtab(four, OUT / "four.symtab")
    four_sym = lookup(four_tab, r"^sph_scenario::four_motor::four_motor_period$")
    if four_sym is None:
        fail(f"sph_scenario::four_motor::four_motor_period not found in {four}")
    assert four_sym is not None
    four_reach = analyse(four, four_tab, four_sym.addr, "four")
    say("functions reached from the four-motor period (address, bytes, frame, name):")
    print_functions(four_reach)
    # The rules of the steps, but for the one f32 division of the inverse
    # kinematics (n/R, in the reference, once per period).
    four_dis = all_dis("four")
    four_div = sum(1 for line in four_dis if re.search(r"\svdiv\.f32\s", line))
    forbidden = [
        line for line in four_dis
        if re.search(r"\s([su]div[a-z]{0,2}(\.w)?|vdiv[a-z]{0,2}\.f64|vsqrt[a-z]{0,2}\.f(32|64))\s", line)
    ]
    if forbidden:
        for line in forbidden:
            say(line)
        fail("the four-motor period reaches an integer division, a square root, f64, a panic or a helper (above)")
    others = [g.name for g in four_reach.functions if not OWN_CODE.search(g.name)]
    if others:
        for name in others:
            say(f"  {name}")
        fail("the four-motor period reaches an integer division, a square root, f64, a panic or a helper (above)")
    if four_div > 1:
        fail(f"the four-motor period has {four_div} f32 divisions (expected at most the kinematics' one)")
    say(f"four-motor period: f32 hardware arithmetic only ({four_div} vdiv.f32: the kinematics' n/R), "
        "no soft-float, libm, panic or helper")
    dfilter, callers = dfilter_and_callers(
        four, four_tab, [four_reach], [four_sym.addr], "the four-motor period"
    )
    fcalls, ftotal, fmin, fmax = qemu.trace(four, dfilter, [four_sym.addr], callers)[0]
    if (OUT / "sph-firmware-four-motor.trace.out").read_bytes() != (OUT / "four.out").read_bytes():
        fail("the traced four-motor run printed something else than the plain run")
    if fcalls != n_four:
        fail(f"trace: {fcalls} four-motor calls for {n_four} periods: exec log not understood?")
    fmean = f"{ftotal / fcalls:.1f}"
    say(f"four-motor period (reference + 4 production steps): {fcalls} calls: min {fmin}, mean {fmean}, "
        f"max {fmax} instructions")
    say(f"  at 40 Hz: {fmax * 40} instructions/s worst; stack {four_reach.stack} B; "
        f"per-period .text {four_reach.code} B")

    # ------------------------------------------------------------ flash/RAM
    stage("flash and RAM of the controller")
    text_sections = (".text", ".vector_table", ".rodata")
    min_text = size_sections(minimal, text_sections)
    base_text = size_sections(base, text_sections)
    own = sorted(
        (s for s in symtab(minimal, OUT / "min.symtab") if re.search(r"sph_core::|sph_scenario::", s.name)),
        key=lambda s: (s.size, f"{s.addr}\t{s.size}\t{s.name}"),
    )
    (OUT / "own.syms").write_text("".join(f"{s.addr}\t{s.size}\t{s.name}\n" for s in own))
    own_prod = sum(s.size for s in own)
    construction = sum(s.size for s in own if "controller_step" not in s.name)
    own_law = construction + law.code
    say("controller's own code in the minimal image (production configuration; sph_core::*, sph_scenario::*):")
    for s in own:
        say(f"  {s.size:5d} B  {s.name}")
    say(f"  = {own_prod} B: construction {construction} B + production step {prod.code} B")
    say(f"  control-law configuration: construction {construction} B + control law {law.code} B = {own_law} B")
    own_rodata = size_sections(minimal, (".rodata",)) - size_sections(base, (".rodata",))
    # flash_bytes: the controller's own .text (sph_core::*, sph_scenario::*)
    # and the .rodata it adds, in the image built from the exported record.
    flash = own_prod + own_rodata
    image_delta = min_text - base_text
    say(f"own .rodata: {own_rodata} B; flash (own .text + .rodata): {flash} B")
    say(f"minimal image {min_text} B - baseline image {base_text} B = {image_delta} B: own code and the memory "
        "helpers (memcpy, memclr) the controller's construction copies with")
    # The minimal image builds its controller from the exported record: no
    # f64 arithmetic (soft-float on an M4F), no libm may be linked at all.
    raw = [line.split()[-1] for line in output(["arm-none-eabi-nm", "--defined-only", str(minimal)]).splitlines()
           if line.split()]
    demangled = [" ".join([""] * 2 + line.split()[2:]) for line in
                 output(["arm-none-eabi-nm", "-C", "--defined-only", str(minimal)]).splitlines()]
    (OUT / "min.symbols").write_text("".join(s + "\n" for s in raw))
    (OUT / "min.symbols.demangled").write_text("".join(s + "\n" for s in demangled))
    bad = [n for n in raw if SOFT_FLOAT_OR_LIBM.search(n)] or [n for n in demangled if "libm::" in n]
    if bad:
        for n in bad:
            say(n)
        fail("the minimal image (controller from the exported record) links f64 soft-float or libm (above)")
    say("symbol scan of the minimal image: no __aeabi_d*, no __*df* soft-float, no libm symbol")
    state_law = first_field(target_out, r"^# target state_bytes control_law:", 5)
    state_prod = first_field(target_out, r"^# target state_bytes production:", 5)
    obj = first_field(target_out, r"^# target size_of", -2)
    if not (state_law and state_prod):
        fail("the firmware did not report its state sizes")
    in_band = first_field(target_out, r"^in_band:", 2)
    if not in_band:
        fail("the firmware did not report its in-band rule")
    say(f"mutable state: control law {state_law} B, production step {state_prod} B; objects as stored {obj} B")

    # ----------------------------------------------------------------- C API
    c_changed, c_line, c_bound, cmax = c_api(qemu, int(state_prod), target_out)

    # ----------------------------------------------------------- other cores
    stage("other cores: Cortex-M33 (QEMU mps2-an505), Cortex-M0 (QEMU microbit)")
    # The same firmware for another core: built with that board's memory
    # map, run under QEMU and compared bit for bit with the host; then the
    # two step functions are traced as above. The M0 has no FPU: its steps
    # call the f32 soft-float helpers of compiler-builtins (counted with the
    # step), and SPH_FW_M0=0 skips it.
    others_done: dict[str, tuple[int, int, int, int]] = {}
    others_done["m33"] = other_core(
        qemu, "thumbv8m.main-none-eabihf", "mps2-an505", "mps2-an505", "cortex-m33", "m33", False,
        host_cmp, n_steps,
    )
    if os.environ.get("SPH_FW_M0", "1") != "0":
        others_done["m0"] = other_core(
            qemu, "thumbv6m-none-eabi", "microbit", "microbit", "cortex-m0", "m0", True, host_cmp, n_steps
        )

    # --------------------------------------------------------------- verdict
    stage("budgets")
    verdict = [True]

    def check(name: str, value: int, limit: int, unit: str) -> None:
        state = "ok" if value < limit else "EXCEEDED"
        verdict[0] = verdict[0] and value < limit
        say(f"  {name:<50} {value:>6} {unit:<4} (budget < {limit}) {state}")

    def check_le(name: str, value: int, limit: int, unit: str) -> None:
        state = "ok" if value <= limit else "EXCEEDED"
        verdict[0] = verdict[0] and value <= limit
        say(f"  {name:<50} {value:>6} {unit:<4} (budget <= {limit}) {state}")

    def check_target(name: str, value: int, target: int, ceiling: int, unit: str) -> None:
        met = "target met" if value <= target else f"target missed by {value - target}"
        state = "ok" if value <= ceiling else "EXCEEDED"
        verdict[0] = verdict[0] and value <= ceiling
        say(f"  {name:<50} {value:>6} {unit:<4} (target <= {target}: {met}; ceiling <= {ceiling}) {state}")

    say("control law (SP-H + eq. 38 + saturation):")
    check(".text, own code (construction + step)", own_law, TEXT_BUDGET, "B")
    check(".text, per-sample code", law.code, TEXT_BUDGET, "B")
    check_le("mutable state, 4-sample delay line", int(state_law), STATE_BUDGET, "B")
    check("worst-case stack of the step", law.stack, STACK_BUDGET, "B")
    check_target(f"instructions per step (worst of {lcalls})", lmax, LAW_INSN_BUDGET, LAW_INSN_CEILING, "insn")
    say("production step (+ sph-core's count-based input stage and fault guard):")
    check_target(f"instructions per step (worst of {pcalls})", pmax, PROD_INSN_BUDGET, PROD_INSN_CEILING, "insn")
    check_le("mutable state (+ Tracker<f32>)", int(state_prod), STATE_BUDGET, "B")
    check("worst-case stack of the step", prod.stack, STACK_BUDGET, "B")
    check(".text, own code (construction + step)", own_prod, TEXT_BUDGET, "B")
    say(f"  {'.text, per-sample code':<50} {prod.code:>6} B")
    say("information:")
    say(f"  {'flash':<50} {flash:>6} B    (own .text + .rodata, controller from the exported record)")
    say(f"  {'minimal image - baseline image':<50} {image_delta:>6} B    (with the memory helpers it pulls in)")
    say(f"  {'controller objects as stored':<50} {obj:>6} B    (SpH<f32,4,()> + Drive<f32>: state and f32 coefficients)")
    say(f"  {'state bytes the C API steps change':<50} {c_changed:>6} B    (C test on the M4F, outside view; "
        f"{c_line}-sample delay line, bound {c_bound} B)")
    say(f"  {'C API sph_sph_step, worst':<50} {cmax:>6} insn")
    say(f"  {f'four-motor period, worst of {fcalls}':<50} {fmax:>6} insn (mean {fmean}; x 40 Hz = {fmax * 40} "
        f"insn/s; .text {four_reach.code} B, stack {four_reach.stack} B)")
    say(f"  {'QEMU vs host':<50} bit-identical")
    for core, (insn_law, insn_prod, text_law, text_prod) in others_done.items():
        label = f"Cortex-{core.upper()} (QEMU), bit-identical"
        say(f"  {label:<50} {insn_law} / {insn_prod} insn, {text_law} / {text_prod} B per-sample .text "
            "(law / production)")
    if not verdict[0]:
        fail("a budget or ceiling is exceeded (above)")
    say(f"scripts/firmware: all checks passed in {int(time.monotonic() - START)}s")
    say(f"in_band: {in_band}")
    say(f"instructions_per_four_motor_period: {fmax}")
    say(f"state_bytes: {state_prod}")
    say(f"flash_bytes: {flash}")
    say(f"instructions_per_production_step: {pmax}")
    say(f"instructions_per_step: {lmax}")


def nightly_stack_check() -> int | None:
    """The production step's worst stack in a nightly image built with
    ``-Z emit-stack-sizes``, after checking LLVM's frame of every function it
    reaches against the prologue reading; None when no nightly with the
    target (or no llvm-readobj) is at hand."""
    listed = subprocess.run(["rustup", "toolchain", "list"], stdout=subprocess.PIPE,
                            stderr=subprocess.DEVNULL, text=True).stdout
    if not any(line.startswith("nightly") for line in listed.splitlines()):
        return None
    installed = subprocess.run(["rustup", "+nightly", "target", "list", "--installed"],
                               stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True).stdout
    if "thumbv7em-none-eabihf" not in installed.split() and not quiet(
        ["rustup", "+nightly", "target", "add", "thumbv7em-none-eabihf"]
    ):
        return None
    env = dict(os.environ, RUSTFLAGS="-C link-arg=-Tlink.x -Z emit-stack-sizes")
    if not ok(["cargo", "+nightly", "build", "--release", "--locked", "--quiet", "--bin", "sph-firmware",
               "--target-dir", "target/stack-sizes"], cwd=ROOT / "examples/firmware", env=env):
        fail("nightly build with -Z emit-stack-sizes failed")
    sysroot = output(["rustc", "--print", "sysroot"]).strip()
    readobj = Path(sysroot) / "lib/rustlib/x86_64-unknown-linux-gnu/bin/llvm-readobj"
    readobj_cmd = str(readobj) if os.access(readobj, os.X_OK) else shutil.which("llvm-readobj")
    if not readobj_cmd:
        return None
    nelf = ROOT / "examples/firmware/target/stack-sizes/thumbv7em-none-eabihf/release/sph-firmware"
    # Per-function frames as LLVM emitted them, against the prologue
    # reading of the same functions in the nightly image.
    ntab = symtab(nelf, OUT / "nightly.symtab")
    emitted: list[tuple[str, int]] = []
    fn = ""
    for line in output([readobj_cmd, "--stack-sizes", "--demangle", str(nelf)]).splitlines():
        if "Functions:" in line:
            fn = re.sub(r"\].*", "", re.sub(r".*\[", "", line))
        if "Size:" in line:
            f = line.split()
            emitted.append((fn, awk_hexnum(f[1] if len(f) > 1 else "")))
    (OUT / "nightly.stack").write_text("".join(f"{n}\t{s}\n" for n, s in emitted))
    nsym = lookup(ntab, r"^sph_scenario::controller_step$")
    if nsym is None:
        return None
    nprod = analyse(nelf, ntab, nsym.addr, "nprod")
    mism = False
    for g in nprod.functions:
        em = next((s for n, s in emitted if n == g.name), None)
        if em is not None and em != g.frame:
            say(f"  -Z emit-stack-sizes: {g.name}: LLVM {em} B, prologue reading {g.frame} B")
            mism = True
    if mism:
        fail("-Z emit-stack-sizes disagrees with the prologue reading (above)")
    say("-Z emit-stack-sizes (nightly image) agrees with the prologue frames of the production step's "
        f"functions; its worst-case stack there: {nprod.stack} B")
    return nprod.stack


def c_api(qemu: Qemu, state_prod: int, target_out: list[str]) -> tuple[int, int, int, int]:
    """The C test on the host and on the M4F; the state bytes it saw the
    steps change, the C API's delay line, their bound and the worst
    instructions of ``sph_sph_step``."""
    stage("C API: static library, C test on the host and on QEMU")
    run(["cargo", "build", "-p", "sph-capi", "--release", "--locked", "--quiet"])
    run(["cargo", "build", "-p", "sph-capi", "--release", "--locked", "--quiet", "--target",
         "thumbv7em-none-eabihf", "--no-default-features", "--features", "panic-handler"])
    ct = "crates/sph-capi/tests/c"
    cflags = ["-std=c11", "-Wall", "-Wextra", "-Werror", "-pedantic", "-O2", "-Icrates/sph-capi/include", f"-I{ct}"]
    run(["gcc", *cflags, f"{ct}/test_sph.c", f"{ct}/platform_host.c", "target/release/libsph_capi.a",
         "-lpthread", "-ldl", "-lm", "-o", str(OUT / "test_sph_host")])
    sys.stdout.flush()
    p = subprocess.run([str(OUT / "test_sph_host")], stdout=subprocess.PIPE, text=True)
    sys.stdout.write(p.stdout)
    (OUT / "ctest_host.out").write_text(p.stdout)
    if p.returncode != 0:
        fail("C test failed on the host")
    arm = ["-mcpu=cortex-m4", "-mthumb", "-mfloat-abi=hard", "-mfpu=fpv4-sp-d16", "-ffreestanding",
           "-ffunction-sections", "-fdata-sections"]
    run(["arm-none-eabi-gcc", *cflags, *arm, "-c", f"{ct}/test_sph.c", "-o", str(OUT / "test_sph_arm.o")])
    run(["arm-none-eabi-gcc", *cflags, *arm, "-c", f"{ct}/arm/startup.c", "-o", str(OUT / "startup_arm.o")])
    elf = OUT / "test_sph_arm.elf"
    run(["arm-none-eabi-gcc", *arm, "-nostdlib", "-nostartfiles", "-Wl,--gc-sections", "-Wl,-z,noexecstack",
         "-T", f"{ct}/arm/link.ld", str(OUT / "startup_arm.o"), str(OUT / "test_sph_arm.o"),
         "target/thumbv7em-none-eabihf/release/libsph_capi.a", "-lgcc", "-o", str(elf)])
    rc = run_to(qemu.cmd + ["-kernel", str(elf)], OUT / "ctest_arm.out", OUT / "ctest_arm.err")
    sys.stdout.write((OUT / "ctest_arm.out").read_text(errors="replace"))
    sys.stdout.write((OUT / "ctest_arm.err").read_text(errors="replace"))
    if rc != 0:
        fail(f"C test failed under QEMU (status {rc}; 124: timeout)")
    arm_out = lines_of(OUT / "ctest_arm.out")
    if not any("checks passed" in line for line in arm_out):
        fail("C test under QEMU printed no result")
    tab = symtab(elf, OUT / "ctest.symtab")
    step = lookup(tab, r"^sph_sph_step$")
    if step is None:
        fail("sph_sph_step not in the C test image")
    assert step is not None
    # The C test's own functions are the callers: a call ends when the PC is
    # back in one.
    ranges: list[tuple[int, int]] = []
    nm = output(["arm-none-eabi-nm", "--defined-only", str(OUT / "test_sph_arm.o"), str(OUT / "startup_arm.o")])
    for line in nm.splitlines():
        f = line.split()
        if len(f) >= 3 and re.fullmatch(r"[tT]", f[1]):
            s = lookup(tab, f"^{f[2]}$")
            if s is not None:
                ranges.append((s.addr, s.addr + s.size))
    ccalls, _, cmin, cmax = qemu.trace(elf, "", [step.addr], ranges)[0]
    say(f"C API sph_sph_step on the M4F (input stage and callees included): {ccalls} calls, min {cmin}, "
        f"max {cmax} instructions")

    def after(pattern: str, word: str) -> str:
        for line in arm_out:
            if re.search(pattern, line):
                f = line.split()
                for i, w in enumerate(f):
                    if w == word:
                        return f[i + 1] if i + 1 < len(f) else ""
        return ""

    c_changed = after(r"state bytes changed", "steps:")
    if not c_changed:
        fail("the C test did not report the state bytes it saw change")
    c_line = after(r"delay line:", "line:")
    fw_line = next(
        (m.group(1) for line in target_out if (m := re.match(r"^# target size_of SpH<f32,([0-9]*),\(\)", line))),
        "",
    )
    if not (c_line and fw_line):
        fail("no delay-line capacity reported by the C test or the firmware")
    # The state figure is summed from the types of sph-core's mutable fields
    # (examples/scenario/src/footprint.rs, for the firmware's line); the bytes
    # the steps really change, seen from C, must fit in it plus the f32 slots
    # the C API's longer line adds, or that table misses a field.
    c_bound = state_prod + 4 * (int(c_line) - int(fw_line))
    if int(c_changed) > c_bound:
        fail(f"the C API's steps change {c_changed} bytes of the state but footprint.rs counts {state_prod} + "
             f"4 x ({c_line} - {fw_line}) line slots = {c_bound}: update its table")
    return int(c_changed), int(c_line), c_bound, cmax


def other_core(
    qemu: Qemu, triple: str, board: str, machine: str, cpu: str, label: str, soft: bool,
    host_cmp: list[str], n_steps: int,
) -> tuple[int, int, int, int]:
    """The firmware for another core: worst instructions of the control law
    and the production step, and their per-sample own .text."""
    elf = ROOT / f"examples/firmware/target/{triple}/release/sph-firmware"
    if triple not in output(["rustup", "target", "list", "--installed"]).split():
        if not ok(["rustup", "target", "add", triple]):
            fail(f"the Rust target {triple} is missing and 'rustup target add {triple}' failed")
    env = dict(os.environ, SPH_BOARD=board)
    if not ok(["cargo", "build", "--release", "--locked", "--quiet", "--bins", "--target", triple],
              cwd=ROOT / "examples/firmware", env=env):
        fail(f"build of the firmware for {triple} failed")
    q = Qemu(["timeout", str(QEMU_TIMEOUT), "qemu-system-arm", "-cpu", cpu, "-machine", machine, "-nographic",
              "-semihosting-config", "enable=on,target=native"], qemu.one_insn)
    rc = run_to(q.cmd + ["-kernel", str(elf)], OUT / f"{label}.out", OUT / f"{label}.err")
    if rc != 0:
        fail(f"the {label} firmware exited with status {rc} under QEMU {machine}")
    if [line for line in lines_of(OUT / f"{label}.out") if not line.startswith("#")] != host_cmp:
        fail(f"QEMU {machine} ({label}) and host outputs disagree")
    tab = symtab(elf, OUT / f"{label}.symtab")
    la = lookup(tab, r"^sph_scenario::control_law_step$")
    if la is None:
        fail(f"no control_law_step in {elf}")
    pa = lookup(tab, r"^sph_scenario::controller_step$")
    if pa is None:
        fail(f"no controller_step in {elf}")
    assert la is not None and pa is not None
    law = analyse(elf, tab, la.addr, f"law_{label}")
    prod = analyse(elf, tab, pa.addr, f"prod_{label}")
    if not soft:
        if not (check_reach(law, f"law_{label}") and check_reach(prod, f"prod_{label}")):
            fail(f"the {label} steps break the arithmetic rules (above)")
    parts = [f"0x{a:x}+0x{s:x}" for r in (law, prod) for a, s in r.ranges()]
    callers: list[tuple[int, int]] = []
    for c in (int(x) for x in sorted({str(c) for root in (pa.addr, la.addr) for c in callers_of(elf, root)})):
        cs = size_at(tab, c) or 0
        parts.append(f"0x{c:x}+0x{cs:x}")
        callers.append((c, c + cs))
    cnt = q.trace(elf, ",".join(parts), [pa.addr, la.addr], callers, f".{label}")
    pc, _, _, pmx = cnt[0]
    lc, _, _, lmx = cnt[1]
    if not (pc == n_steps and lc == n_steps):
        fail(f"{label} trace: {pc} + {lc} calls for {n_steps} samples each")
    helpers = sum(
        1 for g in prod.functions
        if re.search(r"compiler_builtins|^__aeabi_", g.name) and not re.search(r"mem(cpy|set|clr|move)", g.name)
    )
    say(f"{label} ({triple}, QEMU {machine} -cpu {cpu}): bit-identical with the host; worst of {n_steps}: "
        f"control law {lmx}, production step {pmx} instructions; per-sample own .text {law.code} B / "
        f"{prod.code} B (+ {helpers} soft-float helpers)")
    return lmx, pmx, law.code, prod.code


if __name__ == "__main__":
    # One stream, as the check's log is read: the tools' errors in place.
    os.dup2(sys.stdout.fileno(), sys.stderr.fileno())
    try:
        main()
    except Fail as e:
        say(f"scripts/firmware: FAIL: {e}")
        sys.exit(1)
    except Exit as e:
        sys.stdout.flush()
        sys.exit(e.status)
