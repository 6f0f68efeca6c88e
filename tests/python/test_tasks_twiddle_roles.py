"""The twiddle with explicit roles (seed 004 sec. 5, tasks/twiddle_roles.py): the thumb a
stiff FULCRUM, the index the MOVER, the middle the compliant FOLLOWER, set every tick on
the controller's HYBRID law through GraspController.set_finger_task.

The goal is issue 14's, from seed 004 sec. 6.2 ("objects ranging in thickness from 1 mm (a
credit card) to over 2.5 cm (a wood block) were successfully and repeatedly rotated 60
degrees back and forth"): +-30 deg for 3 cycles on block, cassette and card, held, off-axis
rotation under 3 deg, angle error RMS under 1 deg, the contact-line estimate within 2 deg
of the true angle (twiddle.TWIDDLE_*). It is not reached on any object: those tests are
strict xfails with the measured reason (seed 0, period 8 s). The object-level mode does
worse there (measured, same runs without roles: block and cassette dropped, SAFE after the
QP fails, the thumb MCP flexor and abduction extensor at 50 N), so it has no goal test
here. The other tests check the roles themselves, at +-10 deg."""

from __future__ import annotations

import json

import numpy as np
import pytest

import dexhand
from dexhand.tasks import run_twiddle
from dexhand.tasks.twiddle import (TWIDDLE_ESTIMATE_DEG, TWIDDLE_OFF_AXIS_DEG, TWIDDLE_RMS_DEG,
                                   twiddle_summary)
from dexhand.tasks.twiddle_roles import RolePlan, contact_line_angle

GOAL_DEG, GOAL_CYCLES, GOAL_PERIOD = 30.0, 3, 8.0


@pytest.fixture(scope="module")
def roles10():
    return run_twiddle(object="block", angle=10.0, period=4.0, cycles=1, roles=True)


def test_the_roles_run_on_the_hybrid_law(roles10):
    a = roles10.recording.arrays
    i0 = int(np.searchsorted(a["t"], roles10.t_manipulate))
    assert roles10.roles and roles10.held and roles10.completed
    assert np.all(a["status_mode"][i0 + 1:] == int(dexhand.Mode.HYBRID))
    assert roles10.safe_ticks == 0 and roles10.rejected_inputs == 0
    assert np.all(a["status_num_contacts"][i0 + 1:] == 3)


def test_the_fulcrum_stays_and_the_mover_and_follower_move_opposite(roles10):
    # Seed 004 sec. 5: "f_2 is stationary throughout the task" (the thumb, measured within
    # 0.68 mm at seed 0; 1 mm allowed), while the index and middle contacts move along palm
    # z in opposite directions, by about 13.5 mm sin(10 deg) = 2.3 mm each (closed form,
    # the contacts 13.5 mm either side of the axis; half of that required, they slide too:
    # measured -1.52 and +3.17 mm).
    a = roles10.recording.arrays
    t = a["t"]
    i0 = int(np.searchsorted(t, roles10.t_manipulate))
    hand = dexhand.utah_mit_hand()
    q = a["q_true"]
    thumb = np.array([hand.fingertip_pose("thumb", qk)[:3, 3] for qk in q[i0::50]])
    assert np.linalg.norm(thumb - thumb[0], axis=1).max() < 1e-3
    k = int(np.searchsorted(t, roles10.t_manipulate + 1.0))  # the +10 deg turnaround
    cz = a["contact_point_true"][:, :3, 2]
    d_index, d_middle = cz[k, 1] - cz[i0, 1], cz[k, 2] - cz[i0, 2]
    assert d_index < -1.15e-3 and d_middle > 1.15e-3


def test_the_mover_and_follower_push_with_the_grip(roles10):
    # force control along their normals (HYBRID, S_n = 0): the true normal forces (Bullet's)
    # near the plan's grip; the fulcrum takes both (plan.fulcrum_press = 2 grips). Measured
    # medians 3.36, 3.36 and 6.81 N for a 3 N grip.
    a = roles10.recording.arrays
    i0 = int(np.searchsorted(a["t"], roles10.t_manipulate))
    fn = a["contact_normal_force_true"][i0 + 500:, :3]
    grip = RolePlan().grip
    assert np.median(fn[:, 1]) == pytest.approx(grip, rel=0.3)
    assert np.median(fn[:, 2]) == pytest.approx(grip, rel=0.3)
    assert np.median(fn[:, 0]) == pytest.approx(fn[:, 1:].sum(axis=1).mean(), rel=0.15)


def test_the_roles_track_ten_degrees(roles10):
    # measured at seed 0: legs +9.27, -0.51, -9.43, +0.64 deg, RMS 0.92 deg, off-axis
    # 1.03 deg, contact estimate within 1.74 deg: the goal's tolerances (issue 14) hold at
    # this amplitude, so the summary's targets are all met
    assert roles10.achieved_pos_deg > 8.0 and roles10.achieved_neg_deg < -8.0
    assert roles10.rms_angle_error_deg < TWIDDLE_RMS_DEG
    assert roles10.off_axis_rotation_max_deg < TWIDDLE_OFF_AXIS_DEG
    assert roles10.estimate_error_deg < TWIDDLE_ESTIMATE_DEG
    d = twiddle_summary(roles10, 0)
    assert d["completed"] and d["missed"] == ""


def test_the_summary_has_the_twiddle_keys(roles10):
    d = twiddle_summary(roles10, 0)
    json.dumps(d)
    legs = [float(x) for x in d["angles_deg"].split(",")]
    assert len(legs) == 4 and legs[0] > 8.0 and legs[2] < -8.0
    assert [float(x) for x in d["leg_targets_deg"].split(",")] == [10.0, 0.0, -10.0, 0.0]
    for k in ("estimate_error_deg", "off_axis_deg", "rms_angle_error_deg", "task", "object",
              "seed", "held", "completed", "max_force_ratio", "tick_compute_us_p99",
              "qp_failures", "tendon_saturated_ticks", "missed"):
        assert k in d, k
    assert d["roles"] is True and d["off_axis_deg"] == roles10.off_axis_rotation_max_deg


def test_run_twiddle_roles_from_the_cli(tmp_path, capsys):
    # the same run as the fixture's, through `dexhand run twiddle --roles`: targets met, exit 0
    from dexhand.cli import main

    out = tmp_path / "twiddle.json"
    assert main(["run", "twiddle", "--roles", "--plot", "", "--json", str(out)]) == 0
    d = json.loads(out.read_text())
    assert d["roles"] is True and d["completed"] and d["missed"] == ""
    assert "explicit (HYBRID" in capsys.readouterr().out


def test_contact_line_angle_closed_form():
    # a line turned by known angles about palm x reads those turns (from the first row;
    # unwrapped through +-180 deg)
    th = np.radians([0.0, 10.0, -25.0, 100.0, 170.0, 190.0])
    a = np.zeros((len(th), 2, 3))
    a[:, 1, 1], a[:, 1, 2] = 0.027 * np.cos(th), 0.027 * np.sin(th)
    got = contact_line_angle(a, 0, 1, np.array([1.0, 0.0, 0.0]))
    assert np.allclose(got - got[0], th - th[0], atol=1e-12)


@pytest.mark.parametrize("bad", [dict(mover="thumb"), dict(follower="pinky"), dict(grip=0.0),
                                 dict(stiffness=float("nan")), dict(follower_selection=1.5),
                                 dict(integral_gain=-1.0)])
def test_a_bad_role_plan_is_refused(bad):
    with pytest.raises(ValueError, match="RolePlan"):
        RolePlan(**bad).check()


# --- The goal (issue 14, seed 004 sec. 6.2), measured at seed 0, 8 s a cycle: not reached.
GOAL_XFAIL = {
    "block": ("held, no tendon at its limit, but legs reach 18.6-23.4 of 30 deg (RMS 7.0, "
              "off-axis 4.5, estimate 37 deg off): index and middle at the block's friction "
              "limit (|f_t|/f_n 0.67, mu 0.6) slide along the face; traced "
              "(scripts/twiddle_trace.py): +-1.5-1.8 N of it along palm y, the tips held "
              "there by their abduction's tendon friction (9.6 mm/rad lever), torsion only "
              "3.7 mN m; a larger grip is bounded by the thumb MCP flexor (38.6 N of 50 at 3 N)"),
    "cassette": ("held, no tendon at its limit, legs 26.0-27.2 of 30 deg, off-axis 1.33 deg "
                 "(met), but RMS 2.90 deg and the contact estimate 11.7 deg off (the contacts "
                 "slide on the face)"),
    "card": ("dropped in HOLD before the roles begin: at 0.19 s the distribution has no "
             "feasible forces (kFaultNoFeasibleForces, SAFE); the card's hold (contacts on one "
             "line, closing.md issue 14) is not this task's to fix"),
}


@pytest.mark.parametrize("object", ["block", "cassette", "card"])
def test_sixty_degrees_three_cycles_with_the_roles_meets_the_goal(object, request):
    request.applymarker(pytest.mark.xfail(strict=True, reason=GOAL_XFAIL[object]))
    r = run_twiddle(object=object, angle=GOAL_DEG, period=GOAL_PERIOD, cycles=GOAL_CYCLES,
                    roles=True)
    assert r.held and r.completed
    legs = np.asarray(r.angles_deg)
    targets = np.asarray(r.leg_targets_deg)
    assert np.all(np.abs(legs - targets) < 0.2 * GOAL_DEG)   # TWIDDLE_REACHED_SHARE
    assert r.off_axis_rotation_max_deg < TWIDDLE_OFF_AXIS_DEG
    assert r.rms_angle_error_deg < TWIDDLE_RMS_DEG
    assert r.estimate_error_deg < TWIDDLE_ESTIMATE_DEG
