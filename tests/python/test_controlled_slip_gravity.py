"""The gravity strategy applied on the hand (seed 000 eq. 3.5-3.7, issue 16): the wrist is
set so that gravity does the most work along the desired slide, and the block then slides
that way.

Where the expected values come from: eq. 3.5 in closed form (gravity in the object frame
after the hand angles theta, phi); pybullet's own gravity as the simulator reports it in
the palm frame; the task's targets (twist axis within 20 deg, final distance within 5 mm,
as for the palm-up slide) for what the simulated hand does.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from dexhand import slip
from dexhand.sim import Simulation
from dexhand.tasks import controlled_slip as cs


def _rot(q):
    return cs._quat_matrix(q)


@pytest.mark.parametrize("slide, theta, phi", [
    ((0, 0, -1), 0.0, 0.0),             # the palm-up slide: no turn
    ((0, -1, 0), math.pi / 2, 0.0),     # along palm -y: theta 90 deg (phi free, taken 0)
    ((0, 1, 0), -math.pi / 2, 0.0),
    ((-1, 0, 0), 0.0, math.pi / 2),     # along palm -x: phi 90 deg
])
def test_the_wrist_puts_gravity_along_the_slide(slide, theta, phi):
    th, ph, q = cs.gravity_strategy_wrist(np.array(slide, dtype=float))
    assert th == pytest.approx(theta, abs=1e-12) and ph == pytest.approx(phi, abs=1e-12)
    # Eq. 3.5: gravity in the object (= palm) frame is -g (cos t sin p, sin t, cos t cos p).
    g_obj = -9.81 * np.array([math.cos(th) * math.sin(ph), math.sin(th),
                              math.cos(th) * math.cos(ph)])
    R = _rot(q)  # palm in the world
    np.testing.assert_allclose(R.T @ np.array([0, 0, -9.81]), g_obj, atol=1e-12)
    np.testing.assert_allclose(g_obj, 9.81 * np.array(slide), atol=1e-12)
    np.testing.assert_allclose(R, np.asarray(slip.gravity_hand_rotation(th, ph)), atol=1e-12)


def test_the_simulator_sees_the_turned_gravity():
    # pybullet's world gravity is -z; the hand's base set to the eq. 3.7 pose for the
    # slide along palm -y: the simulator's gravity in the palm frame is along -y.
    _, _, q = cs.gravity_strategy_wrist(np.array([0.0, -1.0, 0.0]))
    with Simulation(object="block", seed=0, wrist_quaternion=tuple(q)) as sim:
        np.testing.assert_allclose(sim.gravity_palm, [0, -9.81, 0], atol=1e-9)


def test_the_block_slides_along_its_length_under_turned_gravity():
    # --desired slide-y: gravity and the pull along palm -y (the block's 130 mm length).
    # Seed 0: predicted and simulated [3, 3], twist axis 3.5 deg off, the motion 3.2 deg
    # from gravity, 8.3 mm for a 10 mm target; onset 1.39 N predicted, 1.63 N seen.
    r = cs.run_controlled_slip(desired="slide-y", seed=0)
    assert r.ok, r.missed
    assert r.gravity_theta_deg == pytest.approx(90.0, abs=1e-9)
    np.testing.assert_allclose(r.gravity_palm, [0, -9.81, 0], atol=1e-9)
    assert r.predicted_state == r.simulated_state == (3, 3)
    # The predicted twist is the slide along palm -y, which gravity drives fully.
    np.testing.assert_allclose(r.predicted_twist, [0, -1, 0, 0, 0, 0], atol=0.05)
    assert r.gravity_work_share > math.cos(math.radians(5.0))
    assert r.twist_axis_error_deg < 20.0 and r.gravity_axis_error_deg < 20.0
    assert abs(r.final_distance_m - 0.01) < 0.005 and r.held and not r.unwanted_slip
    # The onset is later than predicted here (the palm-up slide: within 3 %): measured
    # 17 % above at seed 0; bound it so that a change shows.
    assert r.predicted_onset_n < r.onset_n < 1.25 * r.predicted_onset_n
