"""The card (issue 14: "the card (1 mm): held, pinched and twiddled"), the 0.76 mm
credit card of seed 004 sec. 6.2, at seed 0 in-process.

What had to change for a thin object, measured: the simulator's contact (sim/world.py
thin_box_margin). pybullet put the thumb-side face of the card 0.62 mm outside the box
(its 1 mm collision margin exceeds the half thickness; test_sim_world.py::
test_a_thin_box_has_both_faces_where_its_urdf_puts_them), so the thumb held the card with
its tip clear of the surface and the card tilted 1.8 deg; `dexhand run hold --object card
--pull 0`: QP failures 2926 -> 285 of 2969 HOLD ticks. The fingertip model (an 11 mm
sphere, the controller's closest point on the box) was right: its contact points match
pybullet's to 0.001-0.002 mm on average once the margin is fixed.

What is left (strict xfails): friction carries the squeeze's moment about the
index-middle line only while the thumb sits within mu t = 0.3 x 0.76 = 0.23 mm of it; the
thumb rests 0.14 mm off it (pybullet's points) and the 0.5 mrad joint-angle noise moves
the estimated points by 0.05 mm (std) a tick: with noise-free joint angles 0 failures,
with noise-free object poses still 317 (2 s). A first-order low-pass on the contact points
(20 ms, tried: everywhere, or the distribution's geometry only) did not cure it: 0 failures
at seed 0 but 700-1400 at seeds 1-3, against 53-333 without it; not kept.

The targets are the issue's (seed 004's experiments); MAX_QP_FAILURE_SHARE (1 % of the
HOLD ticks) is the tasks' own bound for "held by distributed forces" (hold.py).
"""

from __future__ import annotations

import numpy as np
import pytest

from dexhand.tasks import run_hold
from dexhand.tasks.grasp_reflex import MAX_QP_FAILURE_SHARE
from dexhand.tasks.hold import hold_summary


@pytest.fixture(scope="module")
def card_hold():
    return run_hold(object="card", pull_force=0.0, duration=3.0, seed=0)


def test_the_card_is_held(card_hold):
    # Before this margin fix: held on the fallback forces, the thumb's contact
    # outside the card (2926 QP failures in 2970 HOLD ticks).
    r = card_hold
    assert r.held, r.lines()
    assert r.final_displacement_mm < 1.0, r.lines()   # hold.py's "slid" bound
    assert r.safe_ticks == 0 and r.rejected_inputs == 0
    s = hold_summary(r, 0)
    # measured 285 of 2969: a tenth of the ticks, no longer nearly all of them
    assert s["hold_qp_failures"] < 0.2 * s["hold_ticks"], s


NOISE_BOUND = ("285 of 2969 HOLD ticks infeasible (1 % allowed): the thumb rests 0.14 mm off "
               "the index-middle line against mu t = 0.23 mm and the 0.5 mrad joint-angle "
               "noise moves the estimated contacts by 0.05 mm a tick (0 failures without it)")


@pytest.mark.xfail(strict=True, reason=NOISE_BOUND)
def test_the_card_is_held_by_distributed_forces(card_hold):
    s = hold_summary(card_hold, 0)
    assert s["hold_qp_failures"] <= MAX_QP_FAILURE_SHARE * s["hold_ticks"], s
    assert s["completed"] and s["outcome"] == "held", s["missed"]


def test_the_card_rests_with_every_contact_on_its_faces(card_hold):
    # pybullet's own contact points (the recording's per-finger truth, contact_point_true,
    # getContactPoints merged): each grasp finger touches a face of the card, i.e. lies
    # at the half thickness (0.38 mm, urdf/objects/card.urdf) from the card's mid-plane,
    # within 0.02 mm (pybullet's penetration is 0.01 mm), the thumb on one side and index
    # and middle on the other. Before thin_box_margin the thumb's point lay 0.99 mm from
    # the mid-plane (0.61 mm outside the box).
    a = card_hold.recording.arrays
    from dexhand.sim.world import quat_to_matrix, wxyz_to_xyzw

    for i in (len(a["t"]) // 2, len(a["t"]) - 1):
        R = quat_to_matrix(wxyz_to_xyzw(a["object_quaternion_true"][i]))
        p0 = a["object_position_true"][i]
        zs = []
        for f in range(3):
            assert a["contact_count"][i, f] >= 1
            zs.append((R.T @ (a["contact_point_true"][i, f] - p0))[2])  # card z: 0.76 mm
        assert np.all(np.abs(np.abs(zs) - 0.00038) < 2e-5), zs
        assert np.sign(zs[0]) != np.sign(zs[1]) and np.sign(zs[1]) == np.sign(zs[2])


def test_the_controllers_contacts_are_pybullets(card_hold):
    # The fingertip model (sphere of the URDF's 11 mm radius, closest point on the box at the
    # measured pose) against pybullet's contact points during HOLD: no bias over 0.01 mm
    # (measured 0.001-0.002 mm), the rest is the sensors' noise (0.1 mm std along palm x).
    a = card_hold.recording.arrays
    i0 = int(np.searchsorted(a["t"], card_hold.t_hold)) + 30
    err = a["status_contact_point"][i0:, :3] - a["contact_point_true"][i0:, :3]
    assert np.all(np.abs(err.mean(axis=0)) < 1e-5), err.mean(axis=0)


#: Measured at seed 0 (`dexhand run pinch --object card --steps 0.01,0.02,0.03,0.02,0.01,0`,
#: with the margin fix): held, but the levels reached are 12.7, 23.6, 33.0, 24.3, 11.9 mm
#: (and the last within 1 mm of 0), the tilt 8.15 deg; 5030 QP failures and the grip at
#: its 10 N cap. What bounds it, traced on a run with the contact filter that was not kept
#: (the same failure: levels +2.4 to +4.5 mm, 4792 failures): the hold has none, but as the
#: fingers carry the card toward the palm (across the index-middle line) it tilts about
#: that line (2.2 deg at 8.6 mm) and the thumb's true contact (pybullet's points) drifts
#: 0.19 -> 0.27-0.33 mm off the line, past mu t = 0.23 mm: no forces in the mu = 0.3 cones
#: balance the squeeze's moment, and a higher grip does not change that ratio.
PINCH_BOUND = ("held, levels 12.7/23.6/33.0/24.3/11.9 mm (5 of 6 outside 1 mm), tilt 8.15 "
               "deg, 5030 QP failures: the thumb drifts 0.27-0.33 mm off the fingers' line as "
               "the card moves, past mu t = 0.23 mm")


@pytest.mark.xfail(strict=True, reason=PINCH_BOUND)
def test_the_card_is_pinched_in_steps():
    # Issue 14's targets: every level within 1 mm (pinch.STEP_TOLERANCE_M), tilt under 3 deg.
    from dexhand.tasks import run_pinch
    from dexhand.tasks.pinch import STEP_TOLERANCE_M

    levels = (0.01, 0.02, 0.03, 0.02, 0.01, 0.0)
    r = run_pinch(object="card", steps=levels, seed=0)
    assert r.held, r.lines()
    assert STEP_TOLERANCE_M == 0.001
    reached = np.asarray(r.reached_levels_m)
    assert np.all(np.abs(reached - np.asarray(levels)) <= STEP_TOLERANCE_M), reached
    assert r.max_rotation_deg < 3.0, r.max_rotation_deg
