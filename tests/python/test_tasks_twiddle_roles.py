"""The twiddle with explicit roles (seed 004 sec. 5, tasks/twiddle_roles.py): the thumb a
stiff FULCRUM, the index the MOVER, the middle the compliant FOLLOWER, set every tick on
the controller's HYBRID law through GraspController.set_finger_task.

The goal is issue 14's, from seed 004 sec. 6.2 ("objects ranging in thickness from 1 mm (a
credit card) to over 2.5 cm (a wood block) were successfully and repeatedly rotated 60
degrees back and forth"): +-30 deg for 3 cycles on block, cassette and card, held, off-axis
rotation under 3 deg, angle error RMS under 1 deg, the contact estimate within 2 deg of
the true angle (twiddle.TWIDDLE_*). It is met on block and cassette (seed 0, period 8 s);
the card is a strict xfail with the measured reason. The object-level mode does worse
there (measured before issue 14's friction lead, at the other tasks' placement: block and
cassette dropped, SAFE after the QP fails, the thumb MCP flexor and abduction extensor at
50 N), so it has no goal test here. The other tests check the roles themselves, at +-10
deg."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest

import dexhand
from dexhand.tasks import run_twiddle
from dexhand.tasks.twiddle import (ROLES_GRIP, TWIDDLE_ESTIMATE_DEG, TWIDDLE_OFF_AXIS_DEG,
                                   TWIDDLE_RMS_DEG, twiddle_summary)
from dexhand.tasks.twiddle_roles import (RolePlan, contact_line_angle, rolling_contact_angle,
                                         rolling_gain)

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
    # 0.41 mm at seed 0, 0.68 at the other tasks' placement; 1 mm allowed), while the index
    # and middle contacts move along palm z in opposite directions, by about 13.5 mm
    # sin(10 deg) = 2.3 mm each (closed form, the contacts 13.5 mm either side of the axis;
    # half of that required: the tips roll, so their contacts move 1 / 1.31 of the
    # material's way (twiddle_roles.rolling_gain): measured -1.53 and +1.42 mm; -1.52 /
    # +3.17 at the other tasks' placement).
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
    # medians 3.57, 3.46 and 7.07 N for the block's 3.5 N grip (twiddle.ROLES_GRIP).
    a = roles10.recording.arrays
    i0 = int(np.searchsorted(a["t"], roles10.t_manipulate))
    fn = a["contact_normal_force_true"][i0 + 500:, :3]
    grip = ROLES_GRIP["block"]
    assert np.median(fn[:, 1]) == pytest.approx(grip, rel=0.3)
    assert np.median(fn[:, 2]) == pytest.approx(grip, rel=0.3)
    assert np.median(fn[:, 0]) == pytest.approx(fn[:, 1:].sum(axis=1).mean(), rel=0.15)


def test_the_roles_track_ten_degrees(roles10):
    # measured at seed 0 (twiddle.ROLES_GRASP_CENTER, the rolling contact estimate, the
    # held lead of twiddle.ROLES_LEAD): legs +10.25, -0.55, -10.06, +0.66 deg, RMS 0.61 deg
    # (0.65 with the tanh lead), off-axis 0.38 deg, contact estimate within 0.32 deg: the
    # goal's tolerances (issue 14) hold at this amplitude, so
    # the summary's targets are all met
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


def test_rolling_contact_angle_reads_a_turn_of_the_fingertips_material():
    # Closed form: move only the middle's MCP by dq; the middle tip's material at its
    # contact moves by J_p dq (v_p = v_c + w x (p - c)), and the line from the index's
    # contact to the middle's (27 mm along palm y) turns about palm x by
    # (l x J_p dq) . x / |l|^2. Nothing moves before ``start``, and the index (still) adds
    # nothing. The same motion split in 50 steps gives the same sum to first order.
    from dexhand.sim.initial_grasp import three_finger_grasp

    hand = dexhand.utah_mit_hand()
    pl = three_finger_grasp(hand, dexhand.ObjectModel.bundled("block"))
    cp = np.asarray(pl.contact_points)
    n, dq = 51, 1e-3
    q = np.tile(pl.q, (n, 1))
    q[:, 9] += np.r_[0.0, np.linspace(dq / 50, dq, 50)]
    pts = np.tile(cp, (n, 1, 1))
    got = rolling_contact_angle(hand, q, pts, 1, 2, np.array([1.0, 0.0, 0.0]), start=0)
    J = np.asarray(hand.fingertip_jacobian("middle", pl.q))
    off = cp[2] - np.asarray(hand.fingertip_pose("middle", pl.q))[:3, 3]
    d = (J[:3] - np.cross(off, J[3:].T).T)[:, 1] * dq
    line = cp[2] - cp[1]
    line[0] = 0.0
    expect = np.cross(line, d)[0] / (line @ line)
    assert abs(expect) > 1e-4                       # a real turn (MCP moves the tip in z)
    assert got[0] == 0.0
    assert got[-1] == pytest.approx(expect, rel=1e-3)
    late = rolling_contact_angle(hand, q, pts, 1, 2, np.array([1.0, 0.0, 0.0]), start=n - 1)
    assert np.all(late == 0.0)


def test_rolling_gain_against_the_tip_frames_motion():
    # Independent of the Jacobians: the material point fixed in the tip's frame, carried by
    # fingertip_pose from q to q + eps dq (dq = J_c^+ way, the least-norm joint motion
    # that moves the tip centre along ``way``), moves along ``way`` by rolling_gain x eps
    # (first order). A point at the tip centre moves with it: 1 exactly. The block's index
    # and middle in the roles' grasp: about 1.31 (their tips turn as they flex).
    from dexhand.sim.initial_grasp import three_finger_grasp
    from dexhand.tasks.twiddle import ROLES_GRASP_CENTER

    hand = dexhand.utah_mit_hand()
    pl = three_finger_grasp(hand, dexhand.ObjectModel.bundled("block"), center=ROLES_GRASP_CENTER)
    cp = np.asarray(pl.contact_points)
    way = np.array([0.0, 0.0, 1.0])
    eps = 1e-6
    for k in (1, 2):
        name = hand.fingers[k]
        T0 = np.asarray(hand.fingertip_pose(name, pl.q))
        assert rolling_gain(hand, name, pl.q, T0[:3, 3], way) == pytest.approx(1.0, abs=1e-12)
        J = np.asarray(hand.fingertip_jacobian(name, pl.q))[:3]
        dq = np.zeros(16)
        dq[4 * k:4 * k + 4] = np.linalg.pinv(J) @ way
        T1 = np.asarray(hand.fingertip_pose(name, pl.q + eps * dq))
        local = np.linalg.solve(T0, np.r_[cp[k], 1.0])
        moved = (T1 @ local)[:3] - cp[k]
        got = rolling_gain(hand, name, pl.q, cp[k], way)
        assert got == pytest.approx(moved @ way / eps, rel=1e-4)
        assert 1.2 < got < 1.4


@pytest.mark.parametrize("bad", [dict(mover="thumb"), dict(follower="pinky"), dict(grip=0.0),
                                 dict(stiffness=float("nan")), dict(follower_selection=1.5),
                                 dict(integral_gain=-1.0), dict(friction_lead=-1e-3),
                                 dict(reference_gain=float("inf")), dict(lead_rate=0.0),
                                 dict(lead_flip_time=0.0), dict(lead_flip_time=float("nan"))])
def test_a_bad_role_plan_is_refused(bad):
    with pytest.raises(ValueError, match="RolePlan"):
        RolePlan(**bad).check()


def _leads(plan, angles, dt=1e-3):
    """The mover's (index) friction lead (m, along the way its contact moves with a
    positive turn at the reference angle) at each reference angle of ``angles`` (rad, one a tick): TwiddleRoles'
    target with ``plan`` less the target of the same plan with no lead, on a stub
    controller, the block's roles grasp (sim/initial_grasp.py) and the object standing
    still (the integral's steps are then the same in both)."""
    import types

    from dexhand.sim.initial_grasp import three_finger_grasp
    from dexhand.tasks.twiddle import ROLES_GRASP_CENTER
    from dexhand.tasks.twiddle_roles import TwiddleRoles

    hand = dexhand.utah_mit_hand()
    pl = three_finger_grasp(hand, dexhand.ObjectModel.bundled("block"), center=ROLES_GRASP_CENTER)
    cp = np.zeros((4, 3))
    cp[:3] = np.asarray(pl.contact_points)
    normals = np.array([[1.0, 0, 0], [-1.0, 0, 0], [-1.0, 0, 0], [1.0, 0, 0]])

    class Stub:
        config = dexhand.ControllerConfig()

        def __init__(self):
            self.tasks = {}

        def status(self):
            return types.SimpleNamespace(contact_point=cp, contact_normal=normals)

        def set_mode(self, mode):
            pass

        def set_finger_task(self, finger, role, selection=None, position=(0, 0, 0), force=(0, 0, 0)):
            self.tasks[finger] = np.asarray(position, float)

    hs = types.SimpleNamespace(q=np.asarray(pl.q))
    os_ = types.SimpleNamespace(quaternion=(1.0, 0.0, 0.0, 0.0), position=(0.075, -0.0135, 0.078))
    axis = np.array([1.0, 0.0, 0.0])
    runs = []
    for p in (plan, dataclasses.replace(plan, friction_lead=0.0)):
        c = Stub()
        roles = TwiddleRoles(c, hand, p, axis, dt)
        roles.start(hs, os_)
        xs = []
        for a in angles:
            roles.update(a, os_, hs)
            xs.append(c.tasks["index"].copy())
        runs.append(np.array(xs))
    # The lead is along the contact's way at the reference angle, R(a) way0 (a turn about
    # palm x); its palm-y part is dropped in both runs (lateral_free): read it off palm z.
    way = np.cross(axis, cp[1] - cp[0])
    way /= np.linalg.norm(way)
    a = np.asarray(angles)
    return (runs[0] - runs[1])[:, 2] / (way[1] * np.sin(a) + way[2] * np.cos(a))


def test_the_held_lead_keeps_its_way_through_a_stop_and_turns_over_its_time():
    # Issue 14 (the block's turnaround stick): RolePlan's tanh lead fades to 0 wherever the
    # reference stops (a stop between two legs the same way, and each turnaround), which
    # left the block behind at 0 and short of +-30 deg; lead_flip_time keeps the way the
    # reference last moved through a stop and turns it, at a reversal, linearly over that
    # time. Expected values from the rule (closed form): +0.5 mm while moving on and
    # through the stop, -0.5 mm a flip time after the reversal began, halfway at half of it.
    dt, flip = 1e-3, 0.4
    up = list(np.linspace(0.0, 0.1, 500))               # 500 ticks moving the + way
    stop = [0.1] * 300                                   # standing still
    back = list(0.1 - 2e-4 * np.arange(1, 701))         # then back (0.2 rad/s)
    angles = up + stop + back
    held = _leads(RolePlan(lead_flip_time=flip), angles, dt)
    faded = _leads(RolePlan(), angles, dt)
    assert held[499] == pytest.approx(0.0005, rel=1e-9)
    assert np.allclose(held[500:800], 0.0005, rtol=1e-9)          # through the stop
    assert np.allclose(faded[501:800], 0.0, atol=1e-12)           # the old lead: gone
    k = 800                                              # the first tick moving back
    n = int(round(flip / dt))
    assert held[k + n // 2 - 1] == pytest.approx(0.0, abs=1e-9)
    assert np.allclose(held[k + n - 1:], -0.0005, rtol=1e-9)
    assert np.all(np.diff(held[k - 1:k + n]) < 0)                 # linear, one way


def test_the_thin_plate_rule_balances_the_normal_forces_on_their_arms():
    # Issue 14, the card: round tips on a thin plate push along its normal through their
    # centres and the plate gives friction no lever, so about the plate's in-plane axis
    # across the finger line the mover's and follower's normal forces must balance on
    # their arms from the fulcrum's line of action: F_m s_m + F_f s_f = 0, F_m + F_f =
    # 2 grip (closed form; s from the tip centres by forward kinematics here). The card
    # (0.76 mm, under ControllerConfig.line_contact_thickness) gets the rule; the block
    # (25 mm) keeps equal grips.
    import types

    from dexhand.sim.initial_grasp import three_finger_grasp
    from dexhand.tasks.twiddle import ROLES_GRASP_CENTER
    from dexhand.tasks.twiddle_roles import TwiddleRoles

    hand = dexhand.utah_mit_hand()
    for name, thin in (("card", True), ("block", False)):
        pl = three_finger_grasp(hand, dexhand.ObjectModel.bundled(name), center=ROLES_GRASP_CENTER)
        cp = np.zeros((4, 3))
        cp[:3] = np.asarray(pl.contact_points)
        normals = np.array([[1.0, 0, 0], [-1.0, 0, 0], [-1.0, 0, 0], [1.0, 0, 0]])
        forces = {}

        class Stub:
            config = dexhand.ControllerConfig()

            def status(self):
                return types.SimpleNamespace(contact_point=cp, contact_normal=normals)

            def set_mode(self, mode):
                pass

            def set_finger_task(self, finger, role, selection=None, position=(0, 0, 0),
                                force=(0, 0, 0)):
                forces[finger] = force[0]

        q = np.asarray(pl.q).copy()
        q[4] += 0.02                      # the index abducted: unequal arms
        hs = types.SimpleNamespace(q=q)
        os_ = types.SimpleNamespace(quaternion=(1.0, 0.0, 0.0, 0.0), position=tuple(ROLES_GRASP_CENTER))
        plan = RolePlan(grip=3.0)
        roles = TwiddleRoles(Stub(), hand, plan, np.array([1.0, 0.0, 0.0]))
        roles.start(hs, os_)
        roles.update(0.0, os_, hs)
        assert roles.thin_plate == thin
        if not thin:
            assert forces["index"] == forces["middle"] == plan.grip
            continue
        tips = {f: np.asarray(hand.fingertip_pose(f, q))[:3, 3] for f in ("thumb", "index", "middle")}
        line = tips["middle"] - tips["index"]
        line[0] = 0.0                                        # the plate's normal is palm x
        line /= np.linalg.norm(line)
        s_m, s_f = ((tips[f] - tips["thumb"]) @ line for f in ("index", "middle"))
        assert s_m < 0.0 < s_f and abs(s_m + s_f) > 1e-4     # unequal arms
        assert forces["index"] + forces["middle"] == pytest.approx(2.0 * plan.grip, rel=1e-12)
        assert forces["index"] * s_m + forces["middle"] * s_f == pytest.approx(0.0, abs=1e-12)
        assert abs(forces["index"] - forces["middle"]) > 1e-3


# --- The goal (issue 14, seed 004 sec. 6.2), seed 0, 8 s a cycle. Measured (RMS, off-axis,
# estimate error, deg) at seeds 0-3: block 0.73-0.74, 1.27-1.79, 0.43-0.61; cassette
# 0.44-0.45, 1.58-2.05, 0.48-0.68; card 0.74-0.75, 4.03-4.39, 0.64-0.76; legs +29.2 /
# -29.2 deg or more every cycle, no tendon at its bound. The lead held through the stops
# (twiddle.ROLES_LEAD) widened the RMS margin: with the tanh lead the block was at 0.92
# (8 % inside the goal; the block stuck 0.3-0.6 s at each turnaround) and the cassette at
# 0.59; GOAL_RMS_MARGIN_DEG keeps the gain. The card's off-axis rotation is not reached:
# it is held to every other target, then an xfail with the measured reason.
#: deg: the RMS each object is to stay under (the goal is 1 deg), from the 0.73-0.74,
#: 0.44-0.45 and 0.74-0.75 measured at seeds 0-3 (0.92 and 0.59 with the fading lead)
GOAL_RMS_MARGIN_DEG = {"block": 0.8, "cassette": 0.5, "card": 0.8}
#: Objects that meet every target but the off-axis rotation (strict by hand: the test fails
#: if the object meets it, so that the entry goes).
GOAL_OFF_AXIS_XFAIL = {
    "card": ("the card tilts about the index-middle line, about 1.2 deg a cycle, one way "
             "(seed 0: -0.45 deg after the first leg, -3.94 after 3 cycles; 4.03-4.39 deg "
             "at seeds 0-3), while the thumb's true contact drifts 0.16 mm off that line. By "
             "the thin-plate rule the tilt is where the thumb's tip centre stands across the "
             "fingers' (d / D, D = 22.8 mm), but moving the fulcrum across the card to take "
             "it back (an integral of the measured tilt, 1 and 5 /s) slid the contacts "
             "(estimate 4.8-8.1 deg off) and put the thumb's tendons at 50 N"),
}


@pytest.mark.parametrize("object", ["block", "cassette", "card"])
def test_sixty_degrees_three_cycles_with_the_roles_meets_the_goal(object):
    r = run_twiddle(object=object, angle=GOAL_DEG, period=GOAL_PERIOD, cycles=GOAL_CYCLES,
                    roles=True)
    assert r.held and r.completed
    legs = np.asarray(r.angles_deg)
    targets = np.asarray(r.leg_targets_deg)
    assert np.all(np.abs(legs - targets) < 0.2 * GOAL_DEG)   # TWIDDLE_REACHED_SHARE
    assert r.rms_angle_error_deg < TWIDDLE_RMS_DEG
    assert r.rms_angle_error_deg < GOAL_RMS_MARGIN_DEG.get(object, TWIDDLE_RMS_DEG), r.lines()
    assert r.estimate_error_deg < TWIDDLE_ESTIMATE_DEG
    d = twiddle_summary(r, 0)
    # within the hand's limits: no tick with a tendon command at its bound (grip 4 N put
    # the thumb's MCP flexor at 49.6 N, 28 ticks saturated, on the block)
    assert d["tendon_saturated_ticks"] == 0
    if object in GOAL_OFF_AXIS_XFAIL:
        assert r.off_axis_rotation_max_deg >= TWIDDLE_OFF_AXIS_DEG, \
            f"{object} now meets the off-axis goal: drop it from GOAL_OFF_AXIS_XFAIL"
        pytest.xfail(f"off-axis {r.off_axis_rotation_max_deg:.2f} deg: {GOAL_OFF_AXIS_XFAIL[object]}")
    assert r.off_axis_rotation_max_deg < TWIDDLE_OFF_AXIS_DEG
    assert d["completed"] and d["missed"] == "", d["missed"]


@pytest.mark.parametrize("object", ["block", "cassette"])
def test_why_sixty_degrees_slides_the_block_along_palm_y(object):
    # What bounds the block's +-30 deg (traced with pybullet's contact forces,
    # scripts/twiddle_trace.py; twiddle_roles module doc). The turn about palm x moves the
    # face's material under the index and middle along palm y: each converges by
    # R (1 - cos 30 deg) = 1.8 mm for R = 13.5 mm (closed form). Along palm y a finger
    # moves its contact point only through its abduction (axis palm z; the flexion joints
    # move it along y not at all), by the distance from that axis: the point Jacobian
    # v_p = v_c + w x (p - c) from the model's tip Jacobian and tip radius. For the block
    # the placed contact lies on the axis (0.0 mm/rad planned, 1.35 / 1.51 mm/rad in the
    # sim after closing): no abduction within the 20 deg limit follows 1.8 mm, so the
    # contacts slide along y and the sliding friction points mostly along y (measured
    # +-1.5-1.8 N of mu F_n = 2.0 N). The cassette's thinner face puts its contacts 8.5 mm
    # off the axis: 0.21 rad follows 1.8 mm, inside the limit, and it turns further
    # (26-27 deg against the block's 18-23). A placement that changes this changes this test.
    from dexhand.sim.initial_grasp import three_finger_grasp

    hand = dexhand.utah_mit_hand()
    pl = three_finger_grasp(hand, dexhand.ObjectModel.bundled(object))
    cp = np.asarray(pl.contact_points)
    R = 0.5 * abs(cp[2, 1] - cp[1, 1])
    converge = R * (1.0 - np.cos(np.radians(GOAL_DEG)))
    assert R == pytest.approx(0.0135, abs=1e-3)
    for k in (1, 2):
        name = hand.fingers[k]
        J = np.asarray(hand.fingertip_jacobian(name, pl.q))
        off = cp[k] - np.asarray(hand.fingertip_pose(name, pl.q))[:3, 3]
        assert np.linalg.norm(off) == pytest.approx(hand.fingertip_radius(name), rel=0.05)
        Jp = J[:3] - np.cross(off, J[3:].T).T
        lever = abs(Jp[1, 0])                                   # m/rad, the abduction
        assert np.abs(Jp[1, 1:]).max() < 1e-4                   # flexion: no y
        abd_hi = np.asarray(hand.joint_limits())[1, 4 * k]
        if object == "block":
            assert lever < 1e-3                                 # 0.0 mm/rad
            assert converge > lever * abd_hi + 1e-3             # can not follow by 1 mm
        else:
            assert lever == pytest.approx(8.5e-3, abs=1e-3)
            assert converge / lever < abd_hi                    # 0.21 of 0.35 rad
