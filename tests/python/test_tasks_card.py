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

Then the force distribution (issue 14, this stop): friction carries the squeeze's moment
about the index-middle line only while the thumb sits within mu t = 0.21 mm of it (the
8-sided cones, mu = 0.3 cos 22.5 deg, t = 0.76 mm). Planned at the measured contacts, the
QP added friction to carry F d and so cancelled the round tips' own restoring twist: the
card drifted 0.3 deg about the line, the thumb to 0.15-0.19 mm off it, and the 0.5 mrad
joint-angle noise (0.05 mm std of d a tick) put the estimate past mu t on 303 of 2969 HOLD
ticks. The distribution now plans the thumb on the line (ControllerConfig.
line_contact_thickness, force_distribution_bank.hpp): the card stays within 0.03 mm of it
and no tick is infeasible at seeds 0-3.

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
    assert s["hold_qp_failures"] < 0.2 * s["hold_ticks"], s


def test_the_card_is_held_by_distributed_forces(card_hold):
    # measured 0 of 2969 at seed 0 (and 0 at seeds 1-3); 303 with the thumb planned where it
    # is measured (line_contact_thickness = 0)
    s = hold_summary(card_hold, 0)
    assert s["hold_qp_failures"] <= MAX_QP_FAILURE_SHARE * s["hold_ticks"], s
    assert s["completed"] and s["outcome"] == "held", s["missed"]


def thumb_offset_from_the_line(a, i):
    """The thumb's contact (pybullet's point) off the index-middle line in the card's plane
    at tick i (m, signed): d of force_distribution_bank.hpp's line_contact_thickness."""
    from dexhand.sim.world import quat_to_matrix, wxyz_to_xyzw

    R = quat_to_matrix(wxyz_to_xyzw(a["object_quaternion_true"][i]))
    q = (R.T @ (a["contact_point_true"][i, :3] - a["object_position_true"][i]).T).T
    e = q[2, :2] - q[1, :2]
    e /= np.linalg.norm(e)
    return float(np.array([-e[1], e[0]]) @ (q[0, :2] - q[1, :2]))


def test_the_thumb_stays_on_the_fingers_line(card_hold):
    # Round tips on a thin plate push along its normal through their centres, so the
    # squeeze's twist F d turns the card until the thumb is on the line (d -> 0): with the
    # thumb planned on the line nothing cancels that twist. Bound: half of mu t = 0.21 mm,
    # the most friction can carry in the controller's cones. Measured over HOLD (pybullet's
    # points): at most 0.042 mm at seed 0 (0.036-0.060 at seeds 1-3), against 0.15-0.19 mm
    # once the QP carried F d by friction.
    a = card_hold.recording.arrays
    i0 = int(np.searchsorted(a["t"], card_hold.t_hold)) + 30
    d = np.array([thumb_offset_from_the_line(a, i) for i in range(i0, len(a["t"]), 10)])
    assert np.max(np.abs(d)) < MAX_D_MM * 1e-3, 1e3 * np.max(np.abs(d))


MAX_D_MM = 0.5 * 0.3 * np.cos(np.pi / 8) * 0.76  # half of mu t, mm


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


#: Measured at seed 0 (`dexhand run pinch --object card --steps 0.01,0.02,0.03,0.02,0.01,0`).
#: Before line_contact_thickness: levels 12.7, 23.6, 33.0, 24.3, 11.9, 0.5 mm, tilt 8.15 deg,
#: 5030 QP failures, the grip at its 10 N cap (the thumb drifted 0.27-0.33 mm off the line,
#: past mu t). With it: held, 0 QP failures, every level within 1 mm (10.03, 20.04, 29.99,
#: 20.15, 10.11, 0.13 mm), but the tilt 4.25 deg (3 allowed). Why, traced (pybullet's points):
#: the card turns about the index-middle line (palm y) as it is carried, -0.8 deg at 10 mm,
#: -1.75 at 20, -4.2 at 30, with the thumb on the line (|d| <= 0.23 mm): the tilt is where the
#: tips' rolling puts their centres, the thumb's 1.84 mm along palm z from the fingers' line at
#: 30 mm ((2R + t) sin 4.6 deg), and the contact forces carry a twist about that line only at
#: the lever t. Tried and not kept: springs on the tip centres (4.54 deg), posture_kp 0.5 /
#: 1.0 (3.05 / 3.03 deg; 2.0 drops the card). What holds it (issue 14, this stop): the
#: thumb's redundant joint. Its null space (N = I - J^+ Jc) rolls the tip about the contact
#: and moves its centre along the card without changing a contact force, so the pinch pulls
#: the thumb's centre, in that null space, to where the reference's tilt puts it:
#: f = -K e_l (l x r) (control/line_roll_law.hpp; K = pinch.LINE_ROLL_STIFFNESS, 10000 N/m).
#: Measured: levels 10.03, 20.02, 29.98, 20.16, 10.12, 0.14 mm, tilt 1.24 deg, 0 QP failures
#: (seeds 1-3: 1.33, 1.33, 1.29 deg, levels within 0.17 mm); K = 3000: 2.55 deg, 1000: 3.46.


def stepped_card_pinch(**config):
    from dexhand.tasks import run_pinch
    from dexhand.tasks.pinch import pinch_config
    from dexhand.tasks.report import lock_step_config

    cfg = lock_step_config(pinch_config())
    for k, v in config.items():
        setattr(cfg, k, v)
    return run_pinch(object="card", steps=STEP_LEVELS, seed=0, config=cfg)


STEP_LEVELS = (0.01, 0.02, 0.03, 0.02, 0.01, 0.0)


def test_the_card_is_pinched_in_steps():
    # Issue 14's targets (seed 004 sec. 6.1's pinch, "about 1 cm at a time"): every level
    # within 1 mm (pinch.STEP_TOLERANCE_M), tilt under 3 deg. Measured 1.24 deg, levels
    # within 0.16 mm, 0 QP failures.
    from dexhand.tasks import run_pinch
    from dexhand.tasks.pinch import STEP_TOLERANCE_M

    r = run_pinch(object="card", steps=STEP_LEVELS, seed=0)
    assert r.held, r.lines()
    assert STEP_TOLERANCE_M == 0.001
    reached = np.asarray(r.reached_levels_m)
    assert np.all(np.abs(reached - np.asarray(STEP_LEVELS)) <= STEP_TOLERANCE_M), reached
    assert r.max_rotation_deg < 3.0, r.max_rotation_deg
    assert r.qp_failures == 0, r.lines()


def test_without_the_thumbs_roll_the_card_tilts_past_the_target():
    # The same run with line_roll_stiffness = 0: the tips' rolling alone sets the tilt
    # (measured 4.25 deg, the levels as before), so the pull on the thumb's centre is what
    # meets the 3 deg target above.
    r = stepped_card_pinch(line_roll_stiffness=0.0)
    assert r.held, r.lines()
    assert r.max_rotation_deg > 3.5, r.max_rotation_deg
