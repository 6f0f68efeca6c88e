"""dexhand.PybulletCapi: the loop's pybullet calls through pybullet's C API give exactly what
its Python API gives (the reference: pybullet's own Python functions on the same client),
and a run through either is the same run."""

from __future__ import annotations

import numpy as np
import pybullet as p
import pytest

import dexhand
from dexhand.sim import Pulse, Simulation
from dexhand.tasks import GraspTask


def _held_block(**kw) -> Simulation:
    sim = Simulation("block", seed=0, **kw)
    cfg = dexhand.ControllerConfig()
    cfg.object = "block"
    cfg.gravity = sim.gravity_palm
    cfg.qp_time_limit_us = 0.0  # runs compared bit for bit: no wall-clock bound on a solve
    sim._task = GraspTask(dexhand.GraspController(sim.hand, cfg))
    return sim


def test_queries_equal_the_python_api_on_a_held_block():
    sim = _held_block()
    w = sim.world
    assert w.capi is not None, "this pybullet build should allow the C API (pybullet 3.2.7)"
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
        assert m[0] == t[3]  # link on the hand
        for a, b in zip(m[1:], (t[6], t[7], t[9], t[10], t[11], t[12], t[13])):
            assert np.array_equal(a, b)
    sim.close()


def test_a_run_through_the_c_api_is_the_python_api_run_bit_for_bit():
    # A grasp with two physics substeps, then a disturbance (applied through the Python
    # API's step: the C API path steps only without external forces) and back.
    recs = []
    for capi in (False, True):
        sim = _held_block(pybullet_capi=capi, substeps=2)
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


def test_a_client_that_is_not_connected_is_refused_by_name():
    with pytest.raises(RuntimeError, match="client 1023 is not connected"):
        dexhand.PybulletCapi(p.__file__, 1023, p.TORQUE_CONTROL)


def test_a_module_without_the_symbol_table_is_refused_by_name(tmp_path):
    with pytest.raises(RuntimeError, match="not loaded"):
        dexhand.PybulletCapi(str(tmp_path / "pybullet.so"), 0, p.TORQUE_CONTROL)
