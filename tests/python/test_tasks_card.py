"""The card (issue 14: "the card (1 mm): held, pinched and twiddled"), the 0.76 mm
credit card of seed 004 sec. 6.2, at seed 0 in-process.

What had to change for a thin object, each measured:
- the simulator (sim/world.py thin_box_margin): pybullet put the thumb-side face of the
  card 0.62 mm outside the box (its 1 mm collision margin exceeds the half thickness;
  test_sim_world.py::test_a_thin_box_has_both_faces_where_its_urdf_puts_them), so the
  thumb held the card with its tip clear of the surface and the card tilted 1.8 deg;
  hold QP failures 2926 -> 285 of 2970 HOLD ticks;
- the contact handling (ControllerConfig.contact_filter_time, set by
  tasks/report.py set_task_object for objects under 2 mm): friction carries the squeeze's
  moment about the index-middle line only within mu t = 0.3 x 0.76 = 0.23 mm, and the
  0.5 mrad joint-angle noise moved the estimated contacts by 0.05 mm a tick (285 failures
  with it, 0 without it).

The targets are the issue's (seed 004's experiments); MAX_QP_FAILURE_SHARE (1 % of the
HOLD ticks) is the tasks' own bound for "held by distributed forces" (hold.py).
"""

from __future__ import annotations

import numpy as np
import pytest

import dexhand
from dexhand.tasks import run_hold
from dexhand.tasks.grasp_reflex import MAX_QP_FAILURE_SHARE
from dexhand.tasks.hold import hold_summary
from dexhand.tasks.report import THIN_CONTACT_FILTER_S, set_task_object


def test_only_a_thin_object_gets_the_contact_filter():
    for name, expected in (("card", THIN_CONTACT_FILTER_S), ("block", 0.0), ("cassette", 0.0),
                           ("sphere", 0.0), ("pen", 0.0)):
        cfg = dexhand.ControllerConfig()
        set_task_object(cfg, name, np.array([0.0, 0.0, -9.81]))
        assert cfg.object == name and cfg.contact_filter_time == expected, name
    cfg = dexhand.ControllerConfig()
    cfg.contact_filter_time = 0.005  # a caller's own choice is kept
    set_task_object(cfg, "card", np.array([0.0, 0.0, -9.81]))
    assert cfg.contact_filter_time == 0.005


def test_a_bad_contact_filter_time_is_refused_by_name():
    # the parameter table's range, [0, 1] s (controller_parameters.cpp), checked on set
    cfg = dexhand.ControllerConfig()
    for bad in (-0.01, 2.0, float("nan")):
        with pytest.raises(ValueError, match="contact_filter_time"):
            cfg.contact_filter_time = bad


@pytest.fixture(scope="module")
def card_hold():
    return run_hold(object="card", pull_force=0.0, duration=3.0, seed=0)


def test_the_card_is_held_by_distributed_forces(card_hold):
    # `dexhand run hold --object card --pull 0`: before this fixes held on the
    # fallback forces (2926 QP failures in 2970 HOLD ticks).
    r = card_hold
    s = hold_summary(r, 0)
    assert r.held, r.lines()
    assert r.final_displacement_mm < 1.0, r.lines()   # hold.py's "slid" bound
    assert s["hold_qp_failures"] <= MAX_QP_FAILURE_SHARE * s["hold_ticks"], r.lines()
    assert s["completed"] and s["outcome"] == "held", s["missed"]
    assert r.safe_ticks == 0 and r.rejected_inputs == 0


def test_the_card_rests_with_every_contact_on_its_faces(card_hold):
    # pybullet's own contact points (the recording's per-finger truth, contact_point_true,
    # getContactPoints merged): each grasp finger touches a face of the card, i.e. lies
    # within the half thickness (0.38 mm, urdf/objects/card.urdf) plus pybullet's contact
    # tolerance of the card's mid-plane, on its own side. Before thin_box_margin the
    # thumb's point lay 0.99 mm from it (0.61 mm outside the box).
    a = card_hold.recording.arrays
    i = len(a["t"]) - 1
    from dexhand.sim.world import quat_to_matrix, wxyz_to_xyzw

    R = quat_to_matrix(wxyz_to_xyzw(a["object_quaternion_true"][i]))
    p0 = a["object_position_true"][i]
    thin = 2  # the card's z: 0.76 mm
    for f, side in ((0, -1.0), (1, 1.0), (2, 1.0)):
        assert a["contact_count"][i, f] >= 1
        z = (R.T @ (a["contact_point_true"][i, f] - p0))[thin]
        # the palm's +x (the thumb's push) is the card's +z or -z: the two sides differ
        assert abs(abs(z) - 0.00038) < 2e-5, (f, z)
    zs = [(R.T @ (a["contact_point_true"][i, f] - p0))[thin] for f in range(3)]
    assert np.sign(zs[0]) != np.sign(zs[1]) and np.sign(zs[1]) == np.sign(zs[2])


def test_the_contact_filter_is_a_first_order_low_pass_on_the_object(card_hold):
    # A second implementation of ControllerConfig.contact_filter_time from the recording:
    # the raw contact point (the closest point of the card's box to each measured tip
    # sphere centre, at the measured object pose), taken into the object frame, low-passed
    # with a = dt / (tau + dt) from the first tick after the tracker says "in contact",
    # back to the palm frame: the controller's reported points, to rounding.
    a = card_hold.recording.arrays
    hand = dexhand.utah_mit_hand()
    card = dexhand.ObjectModel.bundled("card")
    half = np.asarray(card.half_extents)
    from dexhand.sim.world import quat_to_matrix, wxyz_to_xyzw

    alpha = 1e-3 / (THIN_CONTACT_FILTER_S + 1e-3)
    n = len(a["t"])
    worst, filtered_ticks = 0.0, 0
    for f, name in enumerate(("thumb", "index", "middle")):
        kept = None
        for k in range(n):
            R = quat_to_matrix(wxyz_to_xyzw(a["object_quaternion"][k]))
            x = a["object_position"][k]
            centre = hand.fingertip_pose(name, a["q"][k])[:3, 3]
            raw = np.clip(R.T @ (centre - x), -half, half)
            if k > 0 and a["status_in_contact"][k - 1, f]:
                kept = raw if kept is None else kept + alpha * (raw - kept)
                filtered_ticks += 1
            else:
                kept = None
            expect = R @ (raw if kept is None else kept) + x
            worst = max(worst, float(np.abs(a["status_contact_point"][k, f] - expect).max()))
    assert filtered_ticks > 0.9 * 3 * n
    assert worst < 1e-9


#: Measured at seed 0 with this issue's fixes (`dexhand run pinch --object card --steps
#: 0.01,0.02,0.03,0.02,0.01,0`): held, but the levels reached are 12.4, 23.9, 33.0, 24.5,
#: 11.0, 2.1 mm and the tilt 21.3 deg; the distribution fails on 4792 of ~10500 MANIPULATE
#: ticks, the allocator saturates a tendon on 2059 ticks and the slip reflex holds the grip
#: at its 10 N cap (56 firings). What bounds it, traced from the recording: the hold has no
#: failure, but as the fingers carry the card toward the palm (across the index-middle
#: line) the card tilts about that line (2.2 deg at 8.6 mm, 7.6 deg at 33 mm) and the
#: thumb's true contact (pybullet's points) drifts 0.19 -> 0.27-0.33 mm off the line,
#: past mu t = 0.23 mm: from then on no forces in the mu = 0.3 cones balance the squeeze's
#: moment, and a higher grip does not change that ratio. In the last levels the card also
#: turns about the thumb's normal (to 21 deg). Not fixed here: it needs the tilt about the
#: line controlled (the thumb kept on the line while the card moves).
PINCH_BOUND = ("held, levels 12.4/23.9/33.0/24.5/11.0/2.1 mm (5 of 6 outside 1 mm), tilt "
               "21.3 deg; 4792 QP failures, 2059 tendon-saturated ticks, grip at its 10 N cap")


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
