"""Every fenced block of README.md and docs/*.md runs as written.

- ```python blocks: in order, in one namespace per file, in a child process
  of this interpreter (the project venv), bounded in time;
- ```sh blocks: each block as one bash script (``set -euo pipefail``), with
  ``sph-sim`` on PATH as the workspace's built binary (``cargo run --release
  -p sph-sim --``, the docs' long form of it, is read as the same program);
  a line that is a stage of the test command itself (``scripts/test``,
  ``scripts/python-tests``, ``pip install .``) is checked to be that stage
  instead of being run, since this test is part of it;
- ```toml and ```json blocks are data: they must parse; ```text is output or
  prose and is not read;
- ```c and ```rust blocks are compiled elsewhere: sph-capi's
  ``tests/c_programs.rs`` builds and runs the C blocks against the library,
  and the README's Rust block is a doctest of sph-capi.

Both kinds of run happen in a scratch directory whose entries link to the
repository's top level, so a block reads the repository's files by their
relative paths and what it writes lands in the scratch directory.

docs/your-motor.md and docs/your-motor-firmware.md are run by their own
tests (``test_guides.py`` and sph-sim's ``tests/firmware_guide.rs``) and
are left out here except for the language check.
"""

from __future__ import annotations

import json
import os
import re
import shlex
import subprocess
import sys
import tomllib
from pathlib import Path
from typing import List, NamedTuple

import pytest

ROOT = Path(__file__).resolve().parents[2]
GUIDES = {"docs/your-motor.md", "docs/your-motor-firmware.md"}
LANGUAGES = {"python", "sh", "toml", "json", "text", "c", "rust"}
TIMEOUT_S = 240


class Block(NamedTuple):
    """One fenced block: its language, the line of its opening fence, its text."""

    lang: str
    line: int
    text: str


def doc_files(include_guides: bool = False) -> List[str]:
    """README.md and docs/*.md (and the crates' READMEs for the language check)."""
    files = ["README.md", *sorted(f"docs/{p.name}" for p in (ROOT / "docs").glob("*.md"))]
    if include_guides:
        files += sorted(str(p.relative_to(ROOT)) for p in (ROOT / "crates").glob("*/README.md"))
        return files
    return [f for f in files if f not in GUIDES]


def blocks(rel: str) -> List[Block]:
    """The fenced blocks of a Markdown file, in order."""
    out: List[Block] = []
    opened: tuple[str, int] | None = None
    body: List[str] = []
    for n, line in enumerate((ROOT / rel).read_text(encoding="utf-8").splitlines(), 1):
        fence = re.match(r"^\s*```(.*)$", line)
        if opened is None:
            if fence:
                opened = (fence.group(1).strip(), n)
                body = []
        elif fence and not fence.group(1).strip():
            out.append(Block(opened[0], opened[1], "\n".join(body) + "\n"))
            opened = None
        else:
            body.append(line)
    assert opened is None, f"{rel}:{opened[1] if opened else 0}: unclosed fence"
    return out


def of(lang: str, include_guides: bool = False) -> List[str]:
    """The files that have at least one block in `lang`."""
    return [f for f in doc_files(include_guides) if any(b.lang == lang for b in blocks(f))]


@pytest.fixture(scope="module")
def sph_sim() -> Path:
    """The workspace's sph-sim binary ($SPH_SIM_BIN, or built by cargo)."""
    given = os.environ.get("SPH_SIM_BIN")
    if given:
        return Path(given)
    target = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    subprocess.run(
        ["cargo", "build", "--quiet", "--locked", "-p", "sph-sim", "--bin", "sph-sim"],
        cwd=ROOT,
        check=True,
        timeout=900,
    )
    return target / "debug" / "sph-sim"


def scratch(tmp_path: Path) -> Path:
    """A directory that sees the repository's top-level entries by name."""
    work = tmp_path / "work"
    work.mkdir()
    for entry in ROOT.iterdir():
        if entry.name not in {".git", "target"}:
            (work / entry.name).symlink_to(entry)
    return work


def test_every_block_names_a_known_language() -> None:
    for rel in doc_files(include_guides=True):
        for b in blocks(rel):
            assert b.lang in LANGUAGES, (
                f"{rel}:{b.line}: a fenced block must name its language "
                f"(one of {sorted(LANGUAGES)}; output is `text`), not {b.lang!r}"
            )


def test_the_data_blocks_parse() -> None:
    parsed = 0
    for rel in doc_files(include_guides=True):
        for b in blocks(rel):
            try:
                if b.lang == "toml":
                    tomllib.loads(b.text)
                elif b.lang == "json":
                    json.loads(b.text)
                else:
                    continue
            except ValueError as e:
                raise AssertionError(f"{rel}:{b.line}: {b.lang} block does not parse: {e}") from e
            parsed += 1
    assert parsed >= 1


# The driver a file's python blocks run in: one namespace, in order; a
# failure names the file and line of its block.
DRIVER = """
import json, sys, traceback
ns = {"__name__": "__doc__"}
for rel, line, src in json.load(open(sys.argv[1], encoding="utf-8")):
    try:
        exec(compile(src, f"{rel}:{line}", "exec"), ns)
    except BaseException:
        traceback.print_exc()
        sys.exit(f"the python block at {rel}:{line} failed")
"""


@pytest.mark.parametrize("rel", of("python"))
def test_python_blocks_run_as_written(rel: str, tmp_path: Path) -> None:
    pytest.importorskip("matplotlib")
    code = [(rel, b.line, b.text) for b in blocks(rel) if b.lang == "python"]
    spec = tmp_path / "blocks.json"
    spec.write_text(json.dumps(code), encoding="utf-8")
    driver = tmp_path / "driver.py"
    driver.write_text(DRIVER, encoding="utf-8")
    env = dict(os.environ, MPLBACKEND="Agg")
    env.pop("PYTHONPATH", None)
    run = subprocess.run(
        [sys.executable, str(driver), str(spec)],
        cwd=scratch(tmp_path),
        env=env,
        capture_output=True,
        text=True,
        timeout=TIMEOUT_S,
    )
    assert run.returncode == 0, run.stderr[-4000:]


LONG_FORM = re.compile(r"cargo run --release -p sph-sim( --)?(?=\s|$)")


def stage_of_the_test_command(line: str) -> str | None:
    """The stage a command line is, if it is one of the test command's own."""
    try:
        words = shlex.split(line, comments=True)
    except ValueError:
        return None
    if words == ["scripts/test"]:
        return "scripts/test"
    if words == ["scripts/python-tests"]:
        return "scripts/python-tests"
    if words[:3] == ["pip", "install", "."]:
        return "pip install ."
    if words == ["scripts/dist"]:
        return "scripts/dist"
    if words[:2] == ["pip", "install"] and words[2:3] and words[2].startswith("target/dist/"):
        return "pip install the wheel"
    return None


def check_stage(stage: str) -> None:
    """A documented stage is what the test command runs."""
    test = ROOT / "scripts" / "test"
    assert os.access(test, os.X_OK), "scripts/test is not an executable"
    if stage == "scripts/python-tests":
        assert "scripts/python-tests" in test.read_text(encoding="utf-8")
        assert os.access(ROOT / "scripts" / "python-tests", os.X_OK)
    python_tests = (ROOT / "scripts" / "python-tests").read_text(encoding="utf-8")
    dist = (ROOT / "scripts" / "dist").read_text(encoding="utf-8")
    if stage == "pip install .":
        # What `pip install .` runs (pyproject's maturin backend on this
        # tree), the test command runs as scripts/dist, installing its wheel.
        assert 'build-backend = "maturin"' in (ROOT / "pyproject.toml").read_text(encoding="utf-8")
        assert "scripts/dist" in python_tests, "scripts/python-tests builds no wheel of ."
        assert "maturin build" in dist and 'cd "$(dirname "$0")/.."' in dist
    if stage == "scripts/dist":
        assert "scripts/dist" in python_tests and os.access(ROOT / "scripts" / "dist", os.X_OK)
    if stage == "pip install the wheel":
        assert re.search(r'pip install (--\S+ )*"\$wheel', python_tests), "scripts/python-tests installs no wheel"


@pytest.mark.parametrize("rel", of("sh"))
def test_sh_blocks_run_as_written(rel: str, tmp_path: Path, sph_sim: Path) -> None:
    work = scratch(tmp_path)
    bin_dir = tmp_path / "bin"
    bin_dir.mkdir()
    (bin_dir / "sph-sim").symlink_to(sph_sim)
    env = dict(os.environ, PATH=f"{bin_dir}{os.pathsep}{os.environ['PATH']}", MPLBACKEND="Agg")
    venv_bin = Path(sys.executable).parent
    env["PATH"] = f"{bin_dir}{os.pathsep}{venv_bin}{os.pathsep}{os.environ['PATH']}"
    for b in (b for b in blocks(rel) if b.lang == "sh"):
        script = []
        for line in b.text.splitlines():
            stage = stage_of_the_test_command(line) if line.strip() else None
            if stage:
                check_stage(stage)
                script.append(":")
            else:
                script.append(LONG_FORM.sub("sph-sim", line))
        run = subprocess.run(
            ["bash", "-c", "set -euo pipefail\n" + "\n".join(script)],
            cwd=work,
            env=env,
            capture_output=True,
            text=True,
            timeout=TIMEOUT_S,
        )
        assert run.returncode == 0, f"{rel}:{b.line}: the sh block failed:\n{run.stderr[-4000:]}"


def test_the_readmes_main_job_output_is_what_it_prints(tmp_path: Path, sph_sim: Path) -> None:
    # The ```text block after the set-up commands shows the main job's
    # table: every line of it is a line `sph-sim` (no arguments) prints.
    readme = blocks("README.md")
    first_sh = next(i for i, b in enumerate(readme) if b.lang == "sh")
    assert "cargo run --release -p sph-sim " in readme[first_sh].text
    shown = next(b for b in readme[first_sh + 1 :] if b.lang == "text")
    run = subprocess.run(
        [str(sph_sim)], cwd=tmp_path, capture_output=True, text=True, timeout=TIMEOUT_S
    )
    assert run.returncode == 0, run.stderr
    printed = set(run.stdout.splitlines())
    lines = shown.text.splitlines()
    assert len(lines) >= 5
    for line in lines:
        assert line in printed, f"README.md:{shown.line}: sph-sim does not print {line!r}"
