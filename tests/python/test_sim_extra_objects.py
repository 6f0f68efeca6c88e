"""Several objects in the recording's per-tick truth (issue 17): Simulation(extra_objects=...)
records every object's true pose, the hand's contacts with each per link and every object
pair's contacts, through pybullet's C API and its Python API alike.

The scene: two boxes stacked on the palm (palm up, gravity -z), the fingers out of the way.
Expected values: statics (what pybullet's solver must give at rest): the upper box B is held
up by the lower box A with its weight m_B g, and the palm holds both, (m_A + m_B) g; and
pybullet's own contact points of each pair, read here through its Python API.
"""

from __future__ import annotations

import numpy as np
import pybullet as p
import pytest

import dexhand
from dexhand.sim import Simulation, object_pair_index

G = 9.81
M_A, M_B = 0.04, 0.02
PALM_Z = 0.015  # the palm face (palm frame z, m)


def _box_urdf(path, name, half, mass):
    ix = mass * (half[1] ** 2 + half[2] ** 2) / 3
    iy = mass * (half[0] ** 2 + half[2] ** 2) / 3
    iz = mass * (half[0] ** 2 + half[1] ** 2) / 3
    size = " ".join(repr(2 * h) for h in half)
    path.write_text(f"""<?xml version="1.0"?>
<robot name="{name}"><link name="b">
  <contact><lateral_friction value="0.8"/></contact>
  <inertial><origin xyz="0 0 0"/><mass value="{mass!r}"/>
    <inertia ixx="{ix!r}" ixy="0" ixz="0" iyy="{iy!r}" iyz="0" izz="{iz!r}"/></inertial>
  <visual><geometry><box size="{size}"/></geometry></visual>
  <collision><geometry><box size="{size}"/></geometry></collision>
</link></robot>
""")
    return str(path)


def _stack(tmp_path, capi: bool, ticks: int = 400):
    a = _box_urdf(tmp_path / "a.urdf", "a", (0.02, 0.02, 0.01), M_A)
    b = _box_urdf(tmp_path / "b.urdf", "b", (0.015, 0.015, 0.01), M_B)
    hand = dexhand.utah_mit_hand()
    pos_a = (0.05, -0.0135, PALM_Z + 0.01 + 2e-4)
    pos_b = (0.05, -0.0135, PALM_Z + 0.02 + 0.01 + 4e-4)
    sim = Simulation(a, grasp=False, object_position=pos_a, q0=np.zeros(hand.num_joints),
                     hand=hand, pybullet_capi=capi, extra_objects=[(b, pos_b, (1.0, 0.0, 0.0, 0.0))])
    pre = np.full(hand.num_tendons, 2.0)  # equal pairs: no joint torque
    for _ in range(ticks):
        sim.observe()
        sim.step(pre)
    sim.observe()
    return sim


@pytest.fixture(scope="module")
def stacked(tmp_path_factory):
    sim = _stack(tmp_path_factory.mktemp("stack"), capi=True)
    rec = sim.recording()
    # pybullet's own contact points now (Python API), summed here.
    w, c = sim.world, sim.world.client
    (b,) = sim.extra_object_ids
    pts = p.getContactPoints(sim.object_id, b, physicsClientId=c)
    f_ab = -sum(q[9] * np.array(q[7]) + q[10] * np.array(q[11]) + q[12] * np.array(q[13]) for q in pts)
    pose_b = w.to_palm(w.body_pose(b)[0])
    truth = sim.truth()
    sim.close()
    return rec, f_ab, pose_b, truth


def test_the_upper_box_rests_on_the_lower_with_its_weight(stacked):
    rec, _, _, _ = stacked
    pair = object_pair_index(0, 1, 2)
    f = rec.object_contact_force_true[-100:, pair].mean(axis=0)
    # Statics: A holds B up with m_B g (pybullet at rest, to 2 %).
    np.testing.assert_allclose(f, [0.0, 0.0, M_B * G], atol=0.02 * M_B * G)
    assert rec.object_contact_count[-1, pair] >= 3
    n = rec.object_contact_normal_true[-1, pair]
    np.testing.assert_allclose(n, [0.0, 0.0, 1.0], atol=1e-3)  # into B: up
    # The palm (row 0 of the hand's links) holds both; B touches no hand link.
    palm = rec.contact_link_force_true[-100:, 0].mean(axis=0)
    np.testing.assert_allclose(palm, [0.0, 0.0, (M_A + M_B) * G], atol=0.02 * (M_A + M_B) * G)
    assert rec.extra_contact_link_count.shape[1:] == (1, rec.contact_link_count.shape[1])
    assert np.all(rec.extra_contact_link_count[-100:] == 0)
    assert np.all(rec.extra_contact_link_force_true[-100:] == 0)


def test_the_recorded_pair_and_pose_are_pybullets_own(stacked):
    rec, f_ab, pose_b, truth = stacked
    # The last tick's truth against pybullet's contact points and pose, read independently
    # (world = palm frame here: the wrist is the identity).
    pair = truth["object_contacts"][0]
    np.testing.assert_allclose(pair["force"][0], f_ab, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(truth["extra_objects"][0]["position"], pose_b, atol=1e-12)
    np.testing.assert_allclose(rec.extra_object_position_true[-1, 0], rec.extra_object_position_true[-2, 0],
                               atol=1e-5)  # at rest
    assert rec.extra_object_quaternion_true.shape[1:] == (1, 4)


def test_the_python_api_path_records_the_same_numbers(tmp_path):
    a = _stack(tmp_path, capi=True, ticks=60)
    b = _stack(tmp_path, capi=False, ticks=60)
    ra, rb = a.recording(), b.recording()
    a.close()
    b.close()
    for k in ("extra_object_position_true", "extra_object_quaternion_true", "object_contact_force_true",
              "object_contact_count", "extra_contact_link_force_true", "contact_link_force_true"):
        np.testing.assert_array_equal(ra[k], rb[k], err_msg=k)


def test_bad_extra_objects_are_clear_errors(tmp_path):
    with pytest.raises(ValueError, match=r"extra_objects\[0\]"):
        Simulation("block", extra_objects=[("block", (0.0, 0.0), (1, 0, 0, 0))])
    with pytest.raises(ValueError, match="need a loop object"):
        Simulation(None, extra_objects=[("block", (0.05, 0.0, 0.05), (1, 0, 0, 0))])
    with pytest.raises(ValueError, match="object_pair_index"):
        object_pair_index(1, 1, 2)
