"""The simulator's fast path (dexhand.sim.pybullet_plugin, dexhand.sim.PybulletPhysics): pybullet
hands our plugin a physics client (loadPlugin), and the loop's calls through it give exactly
what pybullet's Python API gives (the reference: pybullet's own Python functions on the same
server); a run through either is the same run; the version gate refuses a plugin of another
API version by name; without the fast path the simulator warns and runs on the Python API."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pybullet as p
import pytest

import dexhand
from dexhand.sim import Pulse, Simulation
from dexhand.sim import pybullet_plugin as pp
from dexhand.tasks import GraspTask

WRONG = Path(dexhand._core.__file__).resolve().parent / "_test_plugins" / "dexhand_pybullet_plugin_wrong_version.so"
WRONG_MAGIC = 201706001  # cpp/CMakeLists.txt builds the test plugin with this number


def _held_block(**kw) -> Simulation:
    sim = Simulation("block", seed=0, **kw)
    cfg = dexhand.ControllerConfig()
    cfg.object = "block"
    cfg.gravity = sim.gravity_palm
    cfg.qp_time_limit_us = 0.0  # runs compared bit for bit: no wall-clock bound on a solve
    sim._task = GraspTask(dexhand.GraspController(sim.hand, cfg))
    return sim


def _fast_path_or_skip(sim):
    if sim.world.capi is None:
        pytest.skip("the fast path is unavailable on this pybullet (the fallback is tested below)")


def test_queries_equal_the_python_api_on_a_held_block():
    sim = _held_block()
    _fast_path_or_skip(sim)
    w = sim.world
    sim.run(sim._task, 0.3)
    c, o = w.client, sim.object_id
    q, qd = w.capi.joint_states()
    st = p.getJointStates(w.hand_id, w.joint_ids, physicsClientId=c)
    assert np.array_equal(q, [s[0] for s in st]) and np.array_equal(qd, [s[1] for s in st])
    pos, orn, v, om = w.capi.base_state(o)
    assert np.array_equal(pos, p.getBasePositionAndOrientation(o, physicsClientId=c)[0])
    assert np.array_equal(orn, p.getBasePositionAndOrientation(o, physicsClientId=c)[1])
    assert np.array_equal(np.r_[v, om], np.concatenate(p.getBaseVelocity(o, physicsClientId=c)))
    mine = w.capi.contact_points()
    theirs = p.getContactPoints(w.hand_id, o, physicsClientId=c)
    assert len(mine) == len(theirs) == 3  # thumb, index and middle tips
    for m, t in zip(mine, theirs):
        assert len(m) == len(t) == 14  # every field of pybullet's tuple, in its order
        for a, b in zip(m, t):
            assert np.array_equal(a, b)
    sim.close()


def test_direct_queries_read_what_the_client_reads_and_are_the_default():
    # The loop's queries go straight to the server's command processor (the one pybullet's
    # plugin API hands the plugin), read in place; the reference is the same command through
    # pybullet's client (PhysicsDirect, which copies the status whole first), on the same
    # server at the same instant: every number equal. Contacts of the loop's pair and of
    # every pair (more points than the pair's).
    sim = _held_block()
    _fast_path_or_skip(sim)
    w = sim.world
    assert w.capi.direct_queries  # the default where pybullet hands the plugin a processor
    sim.run(sim._task, 0.3)
    o = sim.object_id
    reads = []
    for direct in (True, False):
        w.capi.direct_queries = direct
        reads.append((*w.capi.joint_states(), *w.capi.base_state(o),
                      w.capi.contact_points(), w.capi.contact_points(-1, -1)))
    w.capi.direct_queries = True
    (*states_d, pair_d, all_d), (*states_c, pair_c, all_c) = reads
    for a, b in zip(states_d, states_c):
        assert np.array_equal(a, b)
    assert len(pair_d) == len(pair_c) == 3 and len(all_d) == len(all_c) >= 3
    for mine, theirs in ((pair_d, pair_c), (all_d, all_c)):
        for m, t in zip(mine, theirs):
            assert all(np.array_equal(x, y) for x, y in zip(m, t))
    sim.close()


def test_a_run_through_the_plugin_is_the_python_api_run_bit_for_bit():
    # A grasp with two physics substeps, then a disturbance (applied through the Python
    # API's step: the fast path steps only without external forces) and back.
    recs = []
    for capi in (False, True):
        sim = _held_block(pybullet_capi=capi, substeps=2)
        if capi:
            _fast_path_or_skip(sim)
        assert (sim.world.capi is not None) == capi
        sim.add_disturbance(Pulse(force=(0.0, 0.0, -0.5), start=0.2, duration=0.1))
        recs.append(sim.run(sim._task, 0.4).arrays)
        sim.close()
    a, b = recs
    timings = {"status_stage_us", "status_compute_us", "status_qp_solve_time_us"}
    for k in a:
        if k in timings:
            continue
        np.testing.assert_array_equal(a[k], b[k], err_msg=k)
    # the disturbance moved the block, so the comparison covers a changing grasp
    assert np.ptp(a["object_position_true"][:, 2]) > 1e-4


def _check_scene(wrap=lambda phys: phys):
    c = p.connect(p.DIRECT)
    try:
        try:
            phys = pp.open_physics(c)
        except pp.FastPathUnavailable as e:
            pytest.skip(f"the fast path is unavailable here: {e}")
        problems = pp._compare_scene(c, wrap(phys))
        return problems, len(p.getContactPoints(physicsClientId=c))
    finally:
        p.disconnect(physicsClientId=c)


def test_the_start_up_check_compares_contacts_and_finds_a_difference():
    problems, contacts = _check_scene()
    assert problems == [] and contacts >= 1  # equal, and there were contacts to compare

    class OneFieldOff:  # the fast path with one contact field changed by one ulp
        def __init__(self, phys):
            self.phys = phys

        def __getattr__(self, name):
            return getattr(self.phys, name)

        def contact_points(self, a, b):
            pts = [list(t) for t in self.phys.contact_points(a, b)]
            pts[0][9] = np.nextafter(pts[0][9], np.inf)  # normal force
            return pts

    problems, _ = _check_scene(OneFieldOff)
    assert problems and all("contact" in s for s in problems), problems


def test_a_plugin_of_another_api_version_is_refused_by_name():
    assert WRONG.is_file(), "the test build installs the wrong-version plugin (DEXHAND_BUILD_TESTS)"
    assert dexhand.sim.PybulletPhysics.plugin_api_version(str(WRONG)) == WRONG_MAGIC
    c = p.connect(p.DIRECT)
    try:
        # dexhand's own gate, before pybullet loads it: both numbers named
        with pytest.raises(pp.FastPathUnavailable,
                           match=rf"API version {WRONG_MAGIC} .*API version {p.getAPIVersion()}"):
            pp.open_physics(c, WRONG)
        # pybullet's gate: its loadPlugin refuses the plugin whose init returns another number
        assert p.loadPlugin(str(WRONG), pp.POSTFIX, physicsClientId=c) == -1
        # while the right one is taken (where it is installed)
        if pp.default_plugin_path().is_file():
            assert p.loadPlugin(str(pp.default_plugin_path()), pp.POSTFIX, physicsClientId=c) >= 0
    finally:
        p.disconnect(physicsClientId=c)


def test_without_the_fast_path_the_simulator_warns_and_runs_on_the_python_api(monkeypatch, tmp_path):
    for path, why in ((tmp_path / "missing.so", "is not there"), (WRONG, f"API version {WRONG_MAGIC}")):
        monkeypatch.setattr(pp, "default_plugin_path", lambda path=path: path)
        with pytest.warns(pp.FastPathWarning, match=why):
            sim = _held_block()
        assert sim.world.capi is None
        rec = sim.run(sim._task, 0.02)
        assert len(rec) == 20 and rec.contact_count[-1, :3].sum() == 3
        sim.close()


def test_a_disconnected_client_is_refused_by_name():
    sim = _held_block()
    _fast_path_or_skip(sim)
    capi = sim.world.capi
    assert capi.connected
    p.disconnect(physicsClientId=sim.world.client)  # pybullet unloads the plugin (exitPlugin)
    assert not capi.connected
    with pytest.raises(RuntimeError, match="holds no physics client"):
        capi.joint_states()
    sim.world.client = -1
    sim.close()


def test_a_library_that_is_not_the_plugin_is_refused_by_name():
    with pytest.raises(RuntimeError, match="not the simulator's plugin"):
        dexhand.sim.PybulletPhysics.plugin_api_version(p.__file__)
    with pytest.raises(RuntimeError, match="cannot be loaded"):
        dexhand.sim.PybulletPhysics.plugin_api_version("/nonexistent/plugin.so")
