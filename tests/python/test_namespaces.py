"""The top-level ``dexhand`` namespace is the controller's user API; the simulator's C++ parts
live under ``dexhand.sim`` (issue 13).

Expected values: the simulator's binding file itself (python/bindings/bind_sim.cpp): every
class and function it registers on the module is a simulator internal, so it must be reachable as
dexhand.sim.<name> (the same object as dexhand._core.<name>, which the stub describes) and
must not be an attribute of ``dexhand`` nor in its ``__all__``. A source scan keeps code that
still writes ``dexhand.<name>`` from coming back (it would fail only when that path runs).
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

import dexhand
import dexhand._core as core

ROOT = Path(__file__).resolve().parents[2]
BIND_SIM = ROOT / "python" / "bindings" / "bind_sim.cpp"


def _sim_bound_names() -> set[str]:
    # py::class_<...>(m, "Name", ...), the trajectory classes' `m, "Name"` on the next line,
    # and the functions m.def("name", ...) (the plant's parameter tables).
    text = BIND_SIM.read_text()
    return set(re.findall(r'\(\s*m,\s*"(\w+)"', text)) | set(re.findall(r'\bm\.def\(\s*"(\w+)"', text))


SIM_NAMES = sorted(_sim_bound_names())


def test_the_binding_file_registers_the_simulator_classes():
    # Guards the parse: the ten classes of the plant, the plugin client and the lock-step loop.
    assert {"PybulletPhysics", "SimulatedHand", "TendonCommandCounters", "WrenchProfile",
            "ObjectTrajectory", "MinJerkThereAndBack", "TurnBackAndForth", "SteppedLevels", "GraspSequence",
            "LockStepLoop", "actuator_parameters", "sensor_parameters"} <= set(SIM_NAMES)


@pytest.mark.parametrize("name", SIM_NAMES)
def test_simulator_internals_are_in_dexhand_sim_not_at_the_top(name):
    sim = pytest.importorskip("dexhand.sim")
    assert getattr(sim, name) is getattr(core, name)
    assert name in sim.__all__
    assert not hasattr(dexhand, name), f"dexhand.{name} is a simulator internal: dexhand.sim.{name}"
    assert name not in dexhand.__all__


def test_top_level_all_names_exist():
    missing = [n for n in dexhand.__all__ if not hasattr(dexhand, n)]
    assert not missing


def test_no_code_reaches_simulator_internals_through_the_top_level():
    pattern = re.compile(r"\bdexhand\.(" + "|".join(SIM_NAMES) + r")\b")
    found = []
    for folder in ("python", "tests", "scripts"):
        for f in (ROOT / folder).rglob("*.py"):
            for i, line in enumerate(f.read_text().splitlines(), 1):
                if pattern.search(line):
                    found.append(f"{f.relative_to(ROOT)}:{i}: {line.strip()}")
    assert not found, "\n".join(found)
