"""HYBRID in closed loop on the simulated hand (seed 004 eq. 1): the index finger as a
MOVER (force along the contact normal, stiffness along the tangents) presses a fixed block
(a static box where the grasp placement puts the block); the other fingers are FREE.
Checked against Bullet's own contact forces (getContactPoints), never the controller's
estimate: the normal force follows the commanded 1 N, then 2.5 N, and the fingertip holds
its tangential position.

Measured at seed 0 (2026-12-13): 1.15 N and 2.87 N, tangential drift 0.3 mm. The force runs
~15 % above the command because the index is flagged near-singular in this posture and the
estimator's damped inverse reads its force ~30 % low (0.82 N / 1.98 N), so the force loop
pushes harder; the tolerances allow 25 %."""

from __future__ import annotations

import numpy as np
import pybullet as p
import pytest

import dexhand
from dexhand.sim import Simulation
from dexhand.sim.initial_grasp import three_finger_grasp
from dexhand.sim.world import wxyz_to_xyzw


@pytest.fixture(scope="module")
def pressed():
    hand = dexhand.utah_mit_hand()
    block = dexhand.ObjectModel.bundled("block")
    pl = three_finger_grasp(hand, block, center=(0.085, -0.0135, 0.075), seed=0)
    role = dexhand.FingerRole
    forces, tips, faults = [], [], []
    with Simulation(None, q0=pl.q, seed=0) as sim:
        w = sim.world
        box = w.add_box(np.asarray(block.half_extents), pl.object_position,
                        wxyz_to_xyzw(pl.object_quaternion), lateral_friction=0.6)
        cfg = dexhand.ControllerConfig()
        cfg.object = "block"
        cfg.gravity = sim.gravity_palm
        ctrl = dexhand.GraspController(sim.hand, cfg)
        obj = dexhand.ObjectState()   # the fixed block, measured exactly
        obj.valid = True
        obj.position = pl.object_position
        obj.quaternion = pl.object_quaternion
        ctrl.set_mode(dexhand.Mode.HYBRID)
        for f in ("thumb", "middle", "ring"):
            ctrl.set_finger_task(f, role.FREE)
        tip0 = hand.fingertip_pose("index", pl.q)[:3, 3]
        index = hand.fingers.index("index")
        n = 1500
        for k in range(n):
            hs, _ = sim.observe()
            obj.time = sim.time
            ctrl.set_finger_task("index", role.MOVER, position=tip0,
                                 force=(1.0 if k < n // 2 else 2.5, 0.0, 0.0))
            cmd = ctrl.step(hs, obj, sim.time)
            faults.append(ctrl.status().faults)
            sim.step(cmd)
            fn = sum(cp[9] for cp in p.getContactPoints(w.hand_id, box, physicsClientId=w.client)
                     if cp[3] >= 0 and w.contact_group_of_link[cp[3]] == index)
            forces.append(fn)
            tips.append(hand.fingertip_pose("index", sim.truth()["q"])[:3, 3])
    return np.array(forces), np.array(tips), tip0, pl.normals[1], np.array(faults)


def test_normal_force_follows_the_command(pressed):
    fn, _, _, _, faults = pressed
    low, high = fn[450:750].mean(), fn[-300:].mean()   # the last 0.3 s of each level
    assert low == pytest.approx(1.0, rel=0.25)
    assert high == pytest.approx(2.5, rel=0.25)
    assert high / low == pytest.approx(2.5, rel=0.1)
    assert fn[-300:].std() < 0.05                      # settled, not chattering
    assert not faults.any()


def test_tangential_axes_hold_the_fingertip(pressed):
    _, tips, tip0, normal, _ = pressed
    d = tips - tip0
    tangential = d - np.outer(d @ normal, normal)
    assert np.linalg.norm(tangential, axis=1).max() < 1e-3
