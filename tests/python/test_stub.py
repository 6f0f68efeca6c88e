"""mypy's stubtest: python/dexhand/_core.pyi against the built module dexhand._core.

The expected value is the runtime itself: stubtest imports the compiled module and
compares every public name, its kind (class, function, property, read-only or not) and
each function's parameter names, kinds and defaults with the stub. A binding added without
its stub, or a stub that drifts from its binding, fails here. What a stub cannot say is in
tests/python/stubtest_allowlist.txt, one reason per line.
"""

from __future__ import annotations

import ast
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

pytest.importorskip("mypy.stubtest")

ROOT = Path(__file__).resolve().parents[2]
STUB = ROOT / "python" / "dexhand" / "_core.pyi"
ALLOWLIST = Path(__file__).with_name("stubtest_allowlist.txt")


def _stubtest(args: list[str], mypy_path: list[Path], cwd: Path, prelude: str = "") -> subprocess.CompletedProcess:
    # The source tree's stub comes first on MYPYPATH (what CI checks is the repository's
    # file, not the copy pip installed); the runtime is the installed module (cwd is a temp
    # dir, so nothing of the source tree shadows it).
    env = dict(os.environ, MYPYPATH=os.pathsep.join(str(p) for p in mypy_path))
    code = prelude + "import sys\nfrom mypy.stubtest import main\nsys.argv[0] = 'stubtest'\nsys.exit(main())\n"
    return subprocess.run([sys.executable, "-c", code, *args, "--mypy-config-file", str(cwd / "none.ini")],
                          cwd=cwd, env=env, capture_output=True, text=True, timeout=600)


def _config(tmp_path: Path) -> None:
    (tmp_path / "none.ini").write_text("[mypy]\ncache_dir = " + str(tmp_path / "cache") + "\n")


def test_stub_matches_the_built_module(tmp_path):
    # Equivalent to `python -m mypy.stubtest dexhand._core --allowlist ...`.
    # (The slip entries belong to the second run; stubtest counts an unused entry as an error.)
    _config(tmp_path)
    allow = tmp_path / "allow.txt"
    allow.write_text("\n".join(line for line in ALLOWLIST.read_text().splitlines()
                               if not line.startswith("dexhand._core.slip.")) + "\n")
    r = _stubtest(["dexhand._core", "--allowlist", str(allow)], [ROOT / "python"], tmp_path)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "Success: no issues found" in r.stdout


def test_stub_of_the_slip_submodule_matches_it(tmp_path):
    # pybind11 submodules are attributes, not entries of sys.modules, and the stub writes
    # dexhand._core.slip as a class namespace; so the class body is written out as a module
    # stub and checked against the runtime submodule registered under that module's name.
    _config(tmp_path)
    src = STUB.read_text()
    tree = ast.parse(src)
    cls = next(n for n in tree.body if isinstance(n, ast.ClassDef) and n.name == "slip")
    body = textwrap.dedent("\n".join(src.splitlines()[cls.body[0].lineno - 1:cls.end_lineno]))
    body = body.replace("slip.", "")  # slip.ContactType -> ContactType (now module level)
    # The namespace's functions are @staticmethod; at module level they are plain functions.
    body = "\n".join(line for line in body.splitlines() if line != "@staticmethod")
    used = {n.id for n in ast.walk(ast.parse(body)) if isinstance(n, ast.Name)}
    core_names = [n.name for n in tree.body if isinstance(n, ast.ClassDef) and n.name != "slip"]
    core_names += [t.id for n in tree.body if isinstance(n, ast.Assign) for t in n.targets
                   if isinstance(t, ast.Name)]
    imports = sorted(name for name in core_names if name in used)
    stubs = tmp_path / "stubs"
    stubs.mkdir()
    # Plain `from m import x` in a stub is not a re-export, so stubtest does not look for
    # these names in the submodule.
    (stubs / "dexhand_core_slip.pyi").write_text(
        "from typing import Any, ClassVar\n\nimport numpy as np\nimport numpy.typing as npt\n"
        f"from dexhand._core import {', '.join(imports)}\n\n" + body + "\n")
    allow = tmp_path / "allow.txt"
    allow.write_text("\n".join(line.replace("dexhand._core.slip.", "dexhand_core_slip.")
                               for line in ALLOWLIST.read_text().splitlines()
                               if line.startswith("dexhand._core.slip.")) + "\n")
    prelude = "import sys, dexhand._core\nsys.modules['dexhand_core_slip'] = dexhand._core.slip\n"
    r = _stubtest(["dexhand_core_slip", "--allowlist", str(allow)], [stubs, ROOT / "python"], tmp_path, prelude)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "Success: no issues found" in r.stdout
