"""Tests of scripts/import-cycles on synthetic crates and packages whose
circles are known by construction.

    python3 -m unittest discover -s scripts/tests
"""

from __future__ import annotations

import contextlib
import importlib.util
import io
import sys
import tempfile
import textwrap
import unittest
from importlib.machinery import SourceFileLoader
from pathlib import Path

SCRIPT = Path(__file__).resolve().parents[1] / "import-cycles"
_loader = SourceFileLoader("import_cycles", str(SCRIPT))
_spec = importlib.util.spec_from_loader("import_cycles", _loader)
assert _spec is not None
ic = importlib.util.module_from_spec(_spec)
sys.modules["import_cycles"] = ic  # dataclasses look their module up
_loader.exec_module(ic)


def write_tree(root: Path, files: dict[str, str]) -> Path:
    for rel, text in files.items():
        p = root / rel
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(textwrap.dedent(text), encoding="utf-8")
    return root


# A crate of three modules and a folder module. `c.rs` names `a.rs` only
# in code (a fully qualified path): with it, a -> b -> c -> a is a circle.
CRATE = {
    "src/lib.rs": """
        //! Root: `use crate::c::back;` in a doc comment is not an import.
        mod a;
        mod b;
        mod c;
        mod dir;
        pub use a::A;
        pub use dir::leaf::Leaf;
    """,
    "src/a.rs": """
        use crate::b::B;
        pub struct A(pub B);
        pub fn g() {}
    """,
    "src/b.rs": """
        use super::{c::C, dir};
        pub struct B(pub C, pub dir::leaf::Leaf);
    """,
    "src/c.rs": """
        pub struct C;
        pub fn f() { crate::a::g() }
    """,
    "src/dir/mod.rs": """
        pub(crate) mod leaf;
    """,
    "src/dir/leaf.rs": """
        /// Through the root's re-export: the edge goes to a.rs, not lib.rs.
        pub struct Leaf;
        const S: &str = "crate::c::C is only text";
        #[cfg(test)]
        mod tests {
            use crate::A;
        }
    """,
}


def crate_without_circle() -> dict[str, str]:
    files = dict(CRATE)
    files["src/c.rs"] = """
        pub struct C;
        // crate::a::g() would close a circle; a comment does not.
        pub fn f() {}
    """
    return files


class Tarjan(unittest.TestCase):
    def test_components_of_a_known_graph(self) -> None:
        g = {"a": {"b"}, "b": {"c"}, "c": {"a", "d"}, "d": {"e"}, "e": {"d"}, "f": {"a"}}
        comps = sorted(ic.strongly_connected(g))
        self.assertEqual(comps, [["a", "b", "c"], ["d", "e"], ["f"]])
        cyc = ic.one_cycle(g, ["a", "b", "c"])
        self.assertEqual(cyc, ["a", "b", "c", "a"])

    def test_a_dag_has_no_circle(self) -> None:
        g = {"a": {"b", "c"}, "b": {"c"}, "c": set()}
        self.assertEqual(ic.cycles(g), [])


class Rust(unittest.TestCase):
    def test_the_circle_is_found_with_its_files(self) -> None:
        with tempfile.TemporaryDirectory() as d:
            root = write_tree(Path(d), CRATE)
            g = ic.rust_graph(root)
            self.assertEqual(g["c.rs"], {"a.rs"})
            self.assertEqual(g["b.rs"], {"c.rs", "dir/mod.rs", "dir/leaf.rs"})
            self.assertEqual(ic.cycles(g), [["a.rs", "b.rs", "c.rs", "a.rs"]])
            out = io.StringIO()
            with contextlib.redirect_stdout(out):
                rc = ic.main([str(root)])
            self.assertEqual(rc, 1)
            self.assertIn("a.rs -> b.rs -> c.rs -> a.rs", out.getvalue())

    def test_a_tree_without_circle_is_clean(self) -> None:
        with tempfile.TemporaryDirectory() as d:
            root = write_tree(Path(d), crate_without_circle())
            g = ic.rust_graph(root)
            # Comments, strings and the test module name nothing.
            self.assertEqual(g["c.rs"], set())
            self.assertEqual(g["dir/leaf.rs"], set())
            self.assertEqual(ic.cycles(g), [])
            out = io.StringIO()
            with contextlib.redirect_stdout(out):
                rc = ic.main([str(root)])
            self.assertEqual(rc, 0)
            self.assertIn("no circles", out.getvalue())

    def test_test_modules_are_read_on_request(self) -> None:
        with tempfile.TemporaryDirectory() as d:
            root = write_tree(Path(d), crate_without_circle())
            # leaf.rs's tests use `crate::A` (a.rs, re-exported by the root):
            # a -> b -> leaf -> a once test modules count.
            g = ic.rust_graph(root, with_tests=True)
            self.assertEqual(g["dir/leaf.rs"], {"a.rs"})
            self.assertEqual(ic.cycles(g), [["a.rs", "b.rs", "dir/leaf.rs", "a.rs"]])


class Python(unittest.TestCase):
    def test_the_circle_is_found(self) -> None:
        with tempfile.TemporaryDirectory() as d:
            pkg = write_tree(
                Path(d) / "pkg",
                {
                    "__init__.py": "from pkg.a import f\n",
                    "a.py": "from . import b\n\ndef f():\n    return b.g()\n",
                    "b.py": "def g():\n    from .sub.c import h\n    return h()\n",
                    "sub/__init__.py": "",
                    "sub/c.py": "import os\nfrom ..a import f\n\ndef h():\n    return os.sep\n",
                },
            )
            g = ic.python_graph(pkg)
            self.assertEqual(g["sub/c.py"], {"a.py"})
            self.assertEqual(ic.cycles(g), [["a.py", "b.py", "sub/c.py", "a.py"]])

    def test_a_package_without_circle_is_clean(self) -> None:
        with tempfile.TemporaryDirectory() as d:
            pkg = write_tree(
                Path(d) / "pkg",
                {
                    "__init__.py": "from pkg import _ext, a\n",
                    "_ext.pyi": "def g() -> int: ...\n",
                    "a.py": "from pkg._ext import g\n",
                },
            )
            g = ic.python_graph(pkg)
            self.assertEqual(g["__init__.py"], {"_ext.pyi", "a.py"})
            self.assertEqual(ic.cycles(g), [])


if __name__ == "__main__":
    unittest.main()
