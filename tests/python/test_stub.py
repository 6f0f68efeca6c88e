"""mypy's stubtest: python/dexhand/_core.pyi against the built module dexhand._core.

The expected value is the runtime itself: stubtest imports the compiled module and
compares every public name, its kind (class, function, property, read-only or not) and
each function's parameter names, kinds and defaults with the stub. A binding added without
its stub, or a stub that drifts from its binding, fails here. What a stub cannot say is in
tests/python/stubtest_allowlist.txt, one reason per line. stubtest does not see a pybind11
function's parameter types or default values; the last test compares those with pybind11's
own rendering of each binding (the first lines of its docstring).
"""

from __future__ import annotations

import ast
import os
import re
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

import dexhand._core as core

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


# --- types and defaults ---------------------------------------------------------------
# stubtest reads a pybind11 function's parameter names and kinds from its docstring but not
# its types or default values (it sees "..."). The docstring's first line is pybind11's own
# rendering of the binding (`name(arg: type = default) -> ret`, one line per overload), so
# every stub parameter whose binding type is a scalar, a string, an array or a bound class,
# and every literal default the stub states, is compared with it here.

def _stub_functions(tree: ast.Module):
    """(attribute path in dexhand._core, FunctionDef) for every function of the stub."""
    def walk(body, prefix):
        for n in body:
            if isinstance(n, ast.FunctionDef):
                is_property = any(isinstance(d, ast.Attribute) or (isinstance(d, ast.Name) and d.id == "property")
                                  for d in n.decorator_list)
                if not is_property:
                    yield prefix + [n.name], n
            elif isinstance(n, ast.ClassDef) and not n.name.startswith("_"):
                yield from walk(n.body, prefix + [n.name])
    yield from walk(tree.body, [])


def _runtime_signatures(obj: object, name: str) -> list[ast.arguments]:
    """The parameters of each pybind11 signature line of obj's docstring (one per overload)."""
    sigs = []
    for line in (getattr(obj, "__doc__", None) or "").splitlines():
        m = re.match(r"^(?:\d+\. )?" + re.escape(name) + r"\((.*)\) -> (.*)$", line.strip())
        if m:
            params = re.sub(r"<[^<>]*>", "...", m.group(1))  # a default shown as <object at 0x..>
            try:
                sigs.append(ast.parse(f"def f({params}): ...").body[0].args)
            except SyntaxError:
                pass
    return sigs


def _kind(binding_type: str) -> str | None:
    """The stub's spelling of a binding's parameter type, or None where not compared."""
    optional = binding_type.endswith("| None")
    base = binding_type.removesuffix("| None").strip()
    # An enum that also takes its names (python/bindings/named_enum.hpp): `E | str`.
    named = re.fullmatch(r"(dexhand\._core(?:\.\w+)+) \| str", base)
    if named:
        return named.group(1).split(".")[-1] + " | str" + (" | None" if optional else "")
    if base == "typing.SupportsFloat | typing.SupportsIndex":
        kind = "float"
    elif base == "typing.SupportsInt | typing.SupportsIndex":
        kind = "int"
    elif base in ("str", "bool"):
        kind = base
    elif base.startswith("typing.Annotated[numpy.typing.ArrayLike"):
        kind = "_Vec"
    elif re.fullmatch(r"dexhand\._core(\.\w+)+", base):
        kind = base.split(".")[-1]  # a bound class (the stub may write slip.X for it)
    else:
        return None
    return kind + (" | None" if optional else "")


def _literal_default(node: ast.expr | None) -> tuple[bool, object]:
    if node is None or (isinstance(node, ast.Constant) and node.value is Ellipsis):
        return False, None
    try:
        return True, ast.literal_eval(node)
    except ValueError:
        return False, None


def _mismatches(fn: ast.FunctionDef, binding: ast.arguments) -> list[str]:
    stub_params = fn.args.posonlyargs + fn.args.args
    stub_defaults = dict(zip([a.arg for a in stub_params][::-1], fn.args.defaults[::-1]))
    stub_defaults.update({a.arg: d for a, d in zip(fn.args.kwonlyargs, fn.args.kw_defaults)})
    bound = {a.arg: a for a in binding.args}
    bound_defaults = dict(zip([a.arg for a in binding.args][::-1], binding.defaults[::-1]))
    out = []
    for a in stub_params + fn.args.kwonlyargs:
        if a.arg == "self" or a.arg not in bound:
            continue  # names and kinds are stubtest's part
        b = bound[a.arg]
        if a.annotation is not None and b.annotation is not None:
            kind, written = _kind(ast.unparse(b.annotation)), ast.unparse(a.annotation)
            if kind is not None and written.split(".")[-1] != kind:
                out.append(f"{a.arg}: stub {written}, binding {kind}")
        stated, value = _literal_default(stub_defaults.get(a.arg))
        if stated:
            known, bound_value = _literal_default(bound_defaults.get(a.arg))
            if not known or value != bound_value or type(value) is not type(bound_value):
                shown = ast.unparse(bound_defaults[a.arg]) if a.arg in bound_defaults else "none"
                out.append(f"{a.arg}: stub default {value!r}, binding {shown}")
    return out


def _compare_with_docstrings() -> tuple[int, list[str]]:
    checked, problems = 0, []
    for path, fn in _stub_functions(ast.parse(STUB.read_text())):
        obj: object = core
        for p in path:
            obj = getattr(obj, p)  # stubtest has already failed if this does not exist
        sigs = _runtime_signatures(obj, path[-1])
        if not sigs:
            continue
        checked += 1
        found = [_mismatches(fn, s) for s in sigs]
        if all(found):  # no overload agrees
            problems.append(".".join(path) + ": " + "; ".join(found[0]))
    return checked, problems


def test_stub_types_and_defaults_match_the_bindings_docstrings():
    checked, problems = _compare_with_docstrings()
    assert checked > 200  # every function of the stub with a pybind11 signature (210 today)
    assert not problems, "\n".join(problems)
