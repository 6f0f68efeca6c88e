"""The Python package's declared dependencies (pyproject.toml) against what it imports.

Expected values: the package's own source (every import of a third-party module, read
with ast) and pyproject.toml. `pip install .` brings only `dependencies`; the optional
ones (pybullet, lcm, matplotlib, ray, pyarrow) come with the extras, so `import dexhand`
must work without them, and each must be in an extra.
"""

from __future__ import annotations

import ast
import subprocess
import sys
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
PACKAGE = ROOT / "python" / "dexhand"

# Import name -> distribution on PyPI, for every third-party module the package imports.
DISTRIBUTION = {"numpy": "numpy", "pybullet": "pybullet", "lcm": "lcm", "matplotlib": "matplotlib",
                "ray": "ray", "pyarrow": "pyarrow"}


def _third_party_imports() -> dict[str, set[str]]:
    found: dict[str, set[str]] = {}
    for f in PACKAGE.rglob("*.py"):
        for n in ast.walk(ast.parse(f.read_text())):
            if isinstance(n, ast.Import):
                names = [a.name.split(".")[0] for a in n.names]
            elif isinstance(n, ast.ImportFrom) and n.level == 0 and n.module:
                names = [n.module.split(".")[0]]
            else:
                continue
            for m in names:
                if m not in sys.stdlib_module_names and m not in ("dexhand", "dexhand_lcm"):
                    found.setdefault(m, set()).add(str(f.relative_to(PACKAGE)))
    return found


def _requirement_name(req: str) -> str:
    for i, ch in enumerate(req):
        if not (ch.isalnum() or ch in "-_."):
            return req[:i].lower()
    return req.lower()


def test_every_import_is_declared_and_the_optional_ones_are_extras():
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    required = {_requirement_name(r) for r in project["dependencies"]}
    extras = {name: {_requirement_name(r) for r in reqs}
              for name, reqs in project["optional-dependencies"].items()}
    imports = _third_party_imports()
    assert "pybullet" in imports and "numpy" in imports  # the scan sees the package
    unknown = sorted(set(imports) - set(DISTRIBUTION))
    assert not unknown, f"imported but not in DISTRIBUTION (and maybe not in pyproject.toml): {unknown} " \
                        f"in {[sorted(imports[m]) for m in unknown]}"
    for module, files in imports.items():
        dist = DISTRIBUTION[module]
        declared = dist in required or any(dist in e for e in extras.values())
        assert declared, f"{module} (imported by {sorted(files)}) is in neither dependencies nor an extra"
    # The extras the README names, and [test] holding what the simulator, bus and plot tests need.
    assert extras["sim"] >= {"pybullet"} and extras["bus"] >= {"lcm"} and extras["plot"] >= {"matplotlib"}
    assert extras["test"] >= extras["sim"] | extras["bus"] | extras["plot"]
    assert extras["sweep"] >= {"ray", "pyarrow"}


def test_import_dexhand_needs_no_extra():
    # Block every optional module (an import of it raises ImportError), then import the
    # package and its analysis modules the way a user without extras would.
    optional = sorted(m for m, d in DISTRIBUTION.items() if d != "numpy")
    code = (
        "import sys\n"
        f"for m in {optional!r}:\n"
        "    sys.modules[m] = None\n"
        "import dexhand, dexhand.envelop, dexhand.multi_object, dexhand.slip, dexhand.cli\n"
        "h = dexhand.utah_mit_hand()\n"
        "print(h.num_joints)\n"
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd="/", timeout=120)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == "16"


def test_dexhand_sim_without_pybullet_says_how_to_install_it():
    # With pybullet blocked (as on an install without the [sim] extra), the error names
    # the extra to install, not only the missing module.
    code = ("import sys\nsys.modules['pybullet'] = None\n"
            "try:\n    import dexhand.sim\nexcept ModuleNotFoundError as e:\n"
            "    print(e.name, '|', e)\n")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd="/", timeout=120)
    assert r.returncode == 0, r.stderr
    name, msg = r.stdout.strip().split(" | ")
    assert name == "pybullet" and "pip install 'dexhand[sim]'" in msg
