"""The rotation helpers of the manipulation tasks, one by one and in batches, against the
quaternion's own axis and angle (theta = 2 atan2(|v|, w), axis = v / |v|)."""

from __future__ import annotations

import numpy as np

from dexhand.tasks.manipulate import AxisRotation, quat_to_matrix, rotation_about, rotation_vector


def test_rotation_vector_of_a_quaternion_batch_is_its_axis_times_angle():
    rng = np.random.default_rng(5)
    q = rng.normal(size=(50, 4))
    q[:, 0] = np.abs(q[:, 0])  # w >= 0: angles in [0, pi)
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    q[0] = [1.0, 0.0, 0.0, 0.0]        # identity: the small-angle branch
    q[1] = [1.0, 1e-12, 0.0, 0.0]      # 2e-12 rad about x
    v = q[:, 1:]
    n = np.linalg.norm(v, axis=1)
    expected = np.zeros((50, 3))
    k = n > 0
    expected[k] = (2 * np.arctan2(n[k], q[k, 0]) / n[k])[:, None] * v[k]
    got = rotation_vector(quat_to_matrix(q))
    assert got.shape == (50, 3)
    np.testing.assert_allclose(got, expected, atol=1e-9)
    for i in (2, 17, 49):  # one at a time: the same numbers
        np.testing.assert_allclose(rotation_vector(quat_to_matrix(q[i])), got[i], atol=1e-15)


def test_axis_rotation_turns_about_its_axis():
    axis = np.array([1.0, 2.0, -0.5])
    turn = AxisRotation(axis)
    for angle in (-2.0, 0.0, 0.3, 3.0):
        R = turn(angle)
        np.testing.assert_allclose(R @ R.T, np.eye(3), atol=1e-14)
        np.testing.assert_allclose(R @ axis, axis, atol=1e-14)  # the axis stays
        np.testing.assert_allclose(rotation_vector(R), angle * axis / np.linalg.norm(axis), atol=1e-12)
        np.testing.assert_array_equal(rotation_about(axis, angle), R)
