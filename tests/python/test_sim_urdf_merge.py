"""urdf_merge: fixed-joint leaf links folded into their parents give the same rigid bodies.

Independent references: pybullet's articulated dynamics of the unmerged file (a small
model with a turned fixed joint and turned, off-centre inertials), and KDL on the
original hand URDF (dexhand.HandModel) for the World's merged hand."""

from __future__ import annotations

import numpy as np
import pybullet as p
import pytest

from dexhand.sim import World
from dexhand.sim.urdf_merge import matrix_rpy, merge_fixed_leaf_links, rpy_matrix

# A base, one revolute link, and a leaf on a fixed joint that is turned and offset; both
# moving links have turned, off-centre inertials and their own contact coefficients.
SMALL = """<?xml version="1.0"?>
<robot name="small">
  <link name="base">
    <inertial><mass value="1"/><inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/></inertial>
  </link>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="arm"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="10" velocity="10"/>
  </joint>
  <link name="arm">
    <inertial>
      <origin xyz="0.05 0.01 -0.02" rpy="0.3 -0.2 0.5"/><mass value="0.2"/>
      <inertia ixx="2e-4" ixy="1e-5" ixz="-2e-5" iyy="2.5e-4" iyz="3e-5" izz="1.5e-4"/>
    </inertial>
    <collision><origin xyz="0.05 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.01" length="0.1"/></geometry></collision>
    <contact><lateral_friction value="0.5"/><spinning_friction value="0"/></contact>
  </link>
  <joint name="fix" type="fixed">
    <parent link="arm"/><child link="tip"/>
    <origin xyz="0.1 0.02 0.01" rpy="0.4 0.1 -0.7"/>
  </joint>
  <link name="tip">
    <inertial>
      <origin xyz="0.01 -0.005 0.003" rpy="-0.2 0.6 0.1"/><mass value="0.05"/>
      <inertia ixx="3e-6" ixy="2e-7" ixz="0" iyy="5e-6" iyz="-1e-7" izz="4e-6"/>
    </inertial>
    <collision><origin xyz="0.01 0 0" rpy="0 0 0"/><geometry><sphere radius="0.012"/></geometry></collision>
    <contact><lateral_friction value="1"/><spinning_friction value="0.0003"/></contact>
  </link>
</robot>
"""


def _dynamics(path, q):
    c = p.connect(p.DIRECT)
    try:
        p.setGravity(0, 0, -9.81, physicsClientId=c)
        body = p.loadURDF(str(path), useFixedBase=True, flags=p.URDF_USE_INERTIA_FROM_FILE,
                          physicsClientId=c)
        p.resetJointState(body, 0, q, physicsClientId=c)
        M = np.array(p.calculateMassMatrix(body, [q], physicsClientId=c))
        g = np.array(p.calculateInverseDynamics(body, [q], [0.0], [0.0], physicsClientId=c))
        n = p.getNumJoints(body, physicsClientId=c)
        info = p.getDynamicsInfo(body, n - 1, physicsClientId=c)
        return M, g, n, info[1], info[7]  # lateral and spinning friction of the last link
    finally:
        p.disconnect(c)


def test_the_merged_small_model_has_the_dynamics_of_the_unmerged_one(tmp_path):
    src = tmp_path / "small.urdf"
    src.write_text(SMALL)
    text, merged = merge_fixed_leaf_links(src)
    dst = tmp_path / "merged.urdf"
    dst.write_text(text)
    assert [(m.name, m.parent) for m in merged] == [("tip", "arm")]
    np.testing.assert_allclose(merged[0].transform[:3, 3], [0.1, 0.02, 0.01])
    np.testing.assert_allclose(merged[0].transform[:3, :3], rpy_matrix([0.4, 0.1, -0.7]), atol=1e-15)
    for q in (-1.1, 0.0, 0.7, 2.3):
        M0, g0, n0, _, _ = _dynamics(src, q)
        M1, g1, n1, friction, spinning = _dynamics(dst, q)
        assert (n0, n1) == (2, 1)  # the fixed joint is gone
        # 8e-13 apart: pybullet diagonalises each inertia tensor iteratively
        np.testing.assert_allclose(M1, M0, rtol=1e-11)
        np.testing.assert_allclose(g1, g0, rtol=1e-9)
    # one set of contact coefficients per link: the leaf's (the fingertip's rubber)
    assert friction == pytest.approx(1.0) and spinning == pytest.approx(0.0003)


def test_rpy_round_trips():
    rng = np.random.default_rng(3)
    for rpy in rng.uniform([-3, -1.5, -3], [3, 1.5, 3], (20, 3)):
        np.testing.assert_allclose(matrix_rpy(rpy_matrix(rpy)), rpy, atol=1e-12)


def test_the_worlds_hand_has_the_models_mass_matrix_and_gravity_torques(hand, rng):
    # The World loads the hand with its fingertips merged; KDL (HandModel) reads the
    # original URDF with the tips as links of their own.
    lower, upper = hand.joint_limits()
    with World(hand, gravity=(0.0, 0.0, -9.81)) as w:
        assert p.getNumJoints(w.hand_id, physicsClientId=w.client) == 16
        for _ in range(3):
            q = lower + rng.random(16) * (upper - lower)
            w.set_joint_positions(q)
            qb = [0.0] * 16
            for j, a in zip(w.joint_ids, q):
                qb[j] = float(a)
            M = np.array(p.calculateMassMatrix(w.hand_id, qb, physicsClientId=w.client))
            order = np.asarray(w.joint_ids)
            np.testing.assert_allclose(M[np.ix_(order, order)], hand.mass_matrix(q), atol=1e-12)
            g = np.array(p.calculateInverseDynamics(w.hand_id, qb, [0.0] * 16, [0.0] * 16,
                                                    physicsClientId=w.client))
            hand.set_gravity([0.0, 0.0, -9.81])
            np.testing.assert_allclose(g[order], hand.gravity(q), atol=1e-10)
        for link in w.tip_links:  # the tips' rubber: spinning friction on the merged link
            assert p.getDynamicsInfo(w.hand_id, link, physicsClientId=w.client)[7] == pytest.approx(0.0003)
