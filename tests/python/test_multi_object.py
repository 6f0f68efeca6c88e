"""dexhand.multi_object (seed 002) from Python: the table 1 outcomes (expected values:
table 1 of the seed), a grasp built from Python objects, and bad input."""

from __future__ import annotations

import numpy as np
import pytest

from dexhand import multi_object as mo

TABLE1 = {  # I_M, (I_I, I_IO), Condition 1, 2, 3
    "a": (4, (0, 0), True, True, False),
    "b": (4, (1, 0), False, True, False),
    "c": (4, (4, 0), True, True, True),
    "d": (3, (6, 1), True, False, False),
}


@pytest.mark.parametrize("which", sorted(TABLE1))
def test_table1(which):
    g = mo.table1_grasp(which)
    im, ii, c1, c2, c3 = TABLE1[which]
    assert g.motion_dimension() == im
    assert g.internal_force_dimensions() == ii
    assert g.condition_1() == c1
    assert g.condition_2() == c2
    assert g.condition_3() == c3
    d = g.condition_3_details()
    assert d.evaluated == (which != "d")
    if which == "d":
        assert "Condition 2" in d.reason
        with pytest.raises(ValueError, match="not unique"):
            g.object_contact_forces(np.zeros(8))


def test_grasp_from_python_objects_two_discs():
    # Two discs touching at the origin, pinched along their line of centres: the pair
    # can slide up and down (table 1 (b) in another size), Condition 1 fails.
    objs = [mo.GraspObject(np.array([-0.02, 0, 0]), 0.1, np.eye(3) * 2e-5),
            mo.GraspObject(np.array([0.02, 0, 0]), 0.1, np.eye(3) * 2e-5)]
    fingers = [mo.FingerObjectContact(0, np.array([-0.04, 0, 0]), np.array([1.0, 0, 0])),
               mo.FingerObjectContact(1, np.array([0.04, 0, 0]), np.array([-1.0, 0, 0]))]
    touch = [mo.ObjectObjectContact(0, 1, np.zeros(3), np.array([-1.0, 0, 0]))]
    g = mo.MultiObjectGrasp("planar", objs, fingers, touch)
    assert g.D_B().shape == (6, 6)
    assert np.linalg.matrix_rank(g.D_B()) == 5  # numpy's own SVD rank agrees
    assert g.motion_dimension() == 4
    assert not g.condition_1() and g.condition_2()
    f_co = g.object_contact_forces(np.array([1.0, 0, -1.0, 0]))
    A = g.dependency_matrix()
    assert np.allclose(A @ np.concatenate([[1.0, 0, -1.0, 0], f_co]), 0, atol=1e-12)


def test_bad_input_is_named():
    o = mo.GraspObject(np.zeros(3))
    f = mo.FingerObjectContact(0, np.array([0.01, 0, 0]), np.array([-1.0, 0, 0]))
    with pytest.raises(ValueError, match="no object"):
        mo.MultiObjectGrasp("planar", [], [f])
    with pytest.raises(ValueError, match="no contact"):
        mo.MultiObjectGrasp("planar", [o], [])
    with pytest.raises(ValueError, match="touches object 2"):
        mo.MultiObjectGrasp("planar", [o], [mo.FingerObjectContact(2, np.zeros(3),
                                                                    np.array([1.0, 0, 0]))])
    with pytest.raises(ValueError, match="object_i < object_l"):
        mo.MultiObjectGrasp("planar", [o, o], [f],
                            [mo.ObjectObjectContact(1, 0, np.zeros(3), np.array([1.0, 0, 0]))])
    with pytest.raises(ValueError, match="grasp space"):
        mo.MultiObjectGrasp("curved", [o], [f])
    with pytest.raises(ValueError, match="table 1"):
        mo.table1_grasp("e")
    # Spatial Condition 3 without spin friction is decided (n_n = 0 in the cones), not
    # refused: one finger cannot accelerate a sphere every way (closed form).
    assert not mo.MultiObjectGrasp("spatial", [o], [f]).condition_3()


def test_rolling_controller_statics():
    # Eq. 22-23 at rest with zero error: the finger forces are the commanded internal
    # force only, and they balance the objects (D_B^T f_C = 0 with eq. 11's f_CO).
    g = mo.table1_grasp("c")
    ctl = mo.RollingController(g, np.eye(8), 0.05 * np.eye(8))
    assert ctl.motion_dimension == 4 and ctl.internal_dimension == 4
    z = np.zeros(4)
    k = np.array([1.0, 0.0, -0.5, 2.0])
    f_cb = ctl.contact_forces(z, z, z, z, z, k, z)
    assert np.allclose(ctl.finger_motion_map.T @ f_cb, 0, atol=1e-12)
    f_co = g.object_contact_forces(f_cb)
    wrench = g.D_B().T @ np.concatenate([f_cb, f_co])
    assert np.allclose(wrench, 0, atol=1e-12)
    with pytest.raises(ValueError, match="Condition 1"):
        mo.RollingController(mo.table1_grasp("b"), np.eye(4), np.zeros((4, 4)))


def test_rolling_controller_torque_into_matches_torque_and_rejects_bad_input():
    # The loop's form (no allocation in C++; counted in tests/cpp): the same numbers as
    # torque(), written into the caller's array; a NaN gives False, zeros and a count.
    g = mo.table1_grasp("c")
    ctl = mo.RollingController(g, np.eye(8), 0.05 * np.eye(8))
    im, ni = ctl.motion_dimension, ctl.internal_dimension
    e, z = np.linspace(-1e-3, 2e-3, im), np.zeros(im)
    kp, kv, k = np.full(im, 100.0), np.full(im, 20.0), np.linspace(1.0, 2.0, ni)
    tau = np.zeros(8)
    assert ctl.torque_into(e, z, z, kp, kv, k, z, tau)
    np.testing.assert_allclose(tau, ctl.torque(e, z, z, kp, kv, k, z), rtol=1e-12, atol=1e-15)
    bad = e.copy()
    bad[0] = np.nan
    assert not ctl.torque_into(bad, z, z, kp, kv, k, z, tau)
    assert not tau.any() and ctl.rejected_calls == 1
    with pytest.raises(TypeError):  # not written in place: refused, not silently copied
        ctl.torque_into(e, z, z, kp, kv, k, z, np.zeros(8, dtype=np.float32))
