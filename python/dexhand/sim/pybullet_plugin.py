"""The simulator's fast path to pybullet: its plugin interface, checked before use.

pybullet's supported way to reach its physics server from compiled code is a plugin
(``pybullet.loadPlugin``): pybullet dlopens the library and calls its init with a
``b3PluginContext`` whose ``m_physClient`` is a physics client on the same command
processor as the Python module's. The simulator's plugin
(``cpp/src/sim/pybullet_plugin/``, installed as ``dexhand/dexhand_pybullet_plugin.so``)
keeps that client, and ``dexhand.sim.PybulletPhysics`` sends the loop's per-tick commands
through it with pybullet's C API (the exported functions of ``PhysicsClientC_API.h``).
The state and contact queries, built by the same C API, go to the command processor the
plugin context hands a plugin too (``m_rpcCommandProcessorInterface``, the server's own)
with a status and buffer of the simulator's, read in place: through the client every
such status is copied whole (30 kB) first (``PybulletPhysics.direct_queries``).

Version gate: the plugin's init returns the ``SHARED_MEMORY_MAGIC_NUMBER`` of the headers
it was built against (the pinned pybullet's sdist, scripts/bootstrap), and pybullet
refuses a plugin whose number is not its own; ``open_physics`` checks the number against
``pybullet.getAPIVersion()`` before pybullet loads it, and refuses by name.

Before the first use in a process, ``self_check`` builds a small scene in a client of its
own (a fixed base with a revolute link, a box resting on the link), steps it and
compares what the fast path reads -- joint state, base pose and twist, and every field of
every contact point -- with pybullet's Python API, bit for bit.

When any of this fails, the simulator falls back to pybullet's Python API (the same
numbers, ~30 us a tick slower) with a ``FastPathWarning`` that says why and what to
install; nothing else depends on the fast path being there.
"""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pybullet as p

import dexhand
from dexhand._core import PybulletPhysics

#: pybullet's loadPlugin postfix of the plugin's entry points (initPlugin_dexhand, ...).
POSTFIX = "_dexhand"


class FastPathWarning(RuntimeWarning):
    """The simulator runs on pybullet's Python API: its fast path is unavailable (why)."""


class FastPathUnavailable(RuntimeError):
    """The fast path cannot be opened; the message says why and what to install."""


def default_plugin_path() -> Path:
    """The plugin installed beside dexhand._core."""
    return Path(dexhand._core.__file__).resolve().parent / "dexhand_pybullet_plugin.so"


def _pinned() -> str:
    return (f"pybullet=={PybulletPhysics.header_pybullet_version()} (API version "
            f"{PybulletPhysics.header_api_version()})")


def _installed() -> str:
    try:
        from importlib.metadata import version
        v = version("pybullet")
    except Exception:  # noqa: BLE001 - only for the message
        v = "?"
    return f"pybullet {v} (API version {p.getAPIVersion()})"


def open_physics(client: int, plugin_path: str | Path | None = None) -> PybulletPhysics:
    """Load the simulator's plugin into pybullet client ``client`` and return the backend on
    the physics client pybullet handed it. Raises FastPathUnavailable naming the reason."""
    path = Path(plugin_path) if plugin_path is not None else default_plugin_path()
    if not path.is_file():
        raise FastPathUnavailable(
            f"the simulator's pybullet plugin {path} is not there: reinstall dexhand "
            f"(scripts/build, or pip install .), which builds it")
    try:
        built = PybulletPhysics.plugin_api_version(str(path))
    except RuntimeError as e:
        raise FastPathUnavailable(str(e)) from None
    if built != p.getAPIVersion():
        raise FastPathUnavailable(
            f"the simulator's pybullet plugin {path} has API version {built} (magic number), "
            f"the installed {_installed()} another: pybullet would refuse it. Install "
            f"{_pinned()} (scripts/requirements.txt), or rebuild dexhand against the installed "
            f"pybullet (its version pinned in scripts/requirements.txt, then scripts/bootstrap "
            f"and scripts/build)")
    uid = p.loadPlugin(str(path), POSTFIX, physicsClientId=client)
    if uid < 0:
        raise FastPathUnavailable(
            f"pybullet refused the simulator's plugin {path} (loadPlugin returned {uid}; "
            f"{_installed()}, dexhand built for {_pinned()}; pybullet's own warning above says why)")
    token = PybulletPhysics.next_token()
    slot = p.executePluginCommand(uid, "", [token], physicsClientId=client)
    if slot < 0:
        raise FastPathUnavailable(f"the simulator's pybullet plugin {path} has no free slot "
                                  f"for client {client}")
    try:
        return PybulletPhysics(p.__file__, str(path), slot, token)
    except RuntimeError as e:
        raise FastPathUnavailable(str(e)) from None


_checked: dict[str, str | None] = {}  # plugin path -> None (passed) or why it failed


def _differences(mine, theirs, what: str) -> list[str]:
    out = []
    if len(mine) != len(theirs):
        return [f"{what}: {len(mine)} values through the plugin, {len(theirs)} through the Python API"]
    for i, (a, b) in enumerate(zip(mine, theirs)):
        if not np.array_equal(np.asarray(a, dtype=float), np.asarray(b, dtype=float)):
            out.append(f"{what}[{i}]: {a} through the plugin, {b} through the Python API")
    return out


def self_check(plugin_path: str | Path | None = None) -> None:
    """Compare the fast path with pybullet's Python API on a small scene of its own (joint
    state, base state, contact points: every field, bit for bit), once per process and
    plugin. Raises FastPathUnavailable listing the differences."""
    key = str(plugin_path or default_plugin_path())
    if key in _checked:
        if _checked[key] is not None:
            raise FastPathUnavailable(_checked[key])
        return
    c = p.connect(p.DIRECT)
    try:
        try:
            phys = open_physics(c, plugin_path)
            problems = _compare_scene(c, phys)
        except FastPathUnavailable as e:
            problems = [str(e)]
    finally:
        p.disconnect(physicsClientId=c)
    if problems:
        _checked[key] = ("pybullet's plugin client reads other numbers than its Python API on the "
                         "check scene: " + "; ".join(problems[:6]))
        raise FastPathUnavailable(_checked[key])
    _checked[key] = None


def _compare_scene(c: int, phys) -> list[str]:
    p.setGravity(0, 0, -9.81, physicsClientId=c)
    p.setPhysicsEngineParameter(fixedTimeStep=1e-3, physicsClientId=c)
    base = p.createCollisionShape(p.GEOM_BOX, halfExtents=[0.2, 0.2, 0.02], physicsClientId=c)
    paddle = p.createCollisionShape(p.GEOM_BOX, halfExtents=[0.1, 0.05, 0.01], physicsClientId=c)
    # A fixed base with a revolute link (a paddle) that the box lands on: the contacts are
    # on link 0 of A, so link indices and both bodies' ids are compared too.
    arm = p.createMultiBody(0.0, base, -1, [0, 0, 0], [0, 0, 0, 1], linkMasses=[0.2],
                            linkCollisionShapeIndices=[paddle], linkVisualShapeIndices=[-1],
                            linkPositions=[[0, 0, 0.1]], linkOrientations=[[0, 0, 0, 1]],
                            linkInertialFramePositions=[[0, 0, 0]],
                            linkInertialFrameOrientations=[[0, 0, 0, 1]], linkParentIndices=[0],
                            linkJointTypes=[p.JOINT_REVOLUTE], linkJointAxis=[[1, 0, 0]],
                            physicsClientId=c)
    p.setJointMotorControl2(arm, 0, p.VELOCITY_CONTROL, force=0.05, physicsClientId=c)
    cube = p.createCollisionShape(p.GEOM_BOX, halfExtents=[0.02, 0.02, 0.02], physicsClientId=c)
    box = p.createMultiBody(0.05, cube, -1, [0.03, 0.01, 0.135], [0.05, 0.02, 0, 1], physicsClientId=c)
    for _ in range(60):
        p.stepSimulation(physicsClientId=c)
    problems: list[str] = []
    info = p.getJointInfo(arm, 0, physicsClientId=c)
    problems += _differences(phys.joint_state(arm, info[3], info[4]),
                             p.getJointState(arm, 0, physicsClientId=c)[:2], "joint state")
    mine = phys.base_state(box)
    theirs = (*p.getBasePositionAndOrientation(box, physicsClientId=c),
              *p.getBaseVelocity(box, physicsClientId=c))
    problems += _differences(mine, theirs, "base state")
    for a, b in ((arm, box), (-1, -1)):
        mine = phys.contact_points(a, b)
        theirs = (p.getContactPoints(arm, box, physicsClientId=c) if a >= 0
                  else p.getContactPoints(physicsClientId=c))
        if not theirs:
            problems.append(f"no contact points in the check scene (bodies {a}, {b}) to compare")
        elif len(mine) != len(theirs):
            problems.append(f"contacts ({a}, {b}): {len(mine)} through the plugin, "
                            f"{len(theirs)} through the Python API")
        else:
            for k, (m, t) in enumerate(zip(mine, theirs)):
                problems += _differences(m, t, f"contact ({a}, {b}) #{k}")
    if not np.any(np.asarray(p.getJointState(arm, 0, physicsClientId=c)[1])):
        problems.append("the check scene's joint did not move (nothing compared)")
    return problems


def open_checked(client: int, plugin_path: str | Path | None = None):
    """The fast path on ``client`` after the self-check, or None with a FastPathWarning
    saying why (the caller then uses pybullet's Python API)."""
    try:
        self_check(plugin_path)
        return open_physics(client, plugin_path)
    except FastPathUnavailable as e:
        warnings.warn(f"dexhand.sim: pybullet's Python API for the loop's calls (slower): {e}",
                      FastPathWarning, stacklevel=3)
        return None
