"""The tasks' table (issue 14): a dropped object lands on a static table under the hand
instead of falling forever, clear of the hand its contacts stay out of the hand's contact
summary, and the table changes nothing in a hold that never reaches it. (The slip task's
own DROPPED verdict on a table landing is not tested here: see FLICK for why no pulled
object lands robustly.)

Where the numbers come from: the table top is Simulation.TABLE_BELOW_OBJECT_M (12 cm)
under the object's start, clear of the hand's lowest link (the palm base at world z =
-17 mm, pybullet's AABB); before the table, `dexhand run slip --object card` "slid"
165 m (the card, squeezed out of the grasp at ~1.4 m/s, fell for 2.3 s)."""

from __future__ import annotations

import numpy as np
import pybullet as p
import pytest

import dexhand
from dexhand.sim import Simulation
from dexhand.sim.disturbances import Pulse
from dexhand.tasks.report import lock_step_config, run_grasp_hold, task_simulation


def test_the_table_is_below_the_object_and_clear_of_the_hand():
    with Simulation("block", seed=0, table="below") as sim:
        w = sim.world
        obj_z = w.body_pose(sim.object_id)[0][2]
        assert sim.table_top == pytest.approx(obj_z - Simulation.TABLE_BELOW_OBJECT_M)
        n = p.getNumJoints(w.hand_id, physicsClientId=w.client)
        hand_min = min(p.getAABB(w.hand_id, k, physicsClientId=w.client)[0][2] for k in range(-1, n))
        assert sim.table_top < hand_min - Simulation.TABLE_HAND_CLEARANCE_M + 1e-12
        top = p.getAABB(sim.table_id, -1, physicsClientId=w.client)[1][2]
        assert top == pytest.approx(sim.table_top, abs=1e-3)  # Bullet's AABB margin


def test_the_table_is_switchable_and_a_bad_value_is_named():
    with Simulation("block", seed=0) as sim:
        assert sim.table_id is None and sim.table_top is None
    with pytest.raises(ValueError, match="table must be a world z"):
        Simulation("block", seed=0, table="above")


def test_a_hold_that_never_reaches_the_table_is_the_same_run_bit_for_bit():
    # A static body nothing touches adds no constraint: the hold (1 N pulse) with and
    # without it is the same recording, contact counts included.
    runs = {}
    for table in (None, "below"):
        with Simulation("block", seed=0, table=table) as sim:
            rec, _, _ = run_grasp_hold(sim, lock_step_config(dexhand.ControllerConfig()), "block",
                                       [Pulse(force=(-1.0, 0, 0), start=0.3, duration=0.3,
                                              frame="palm")], 0.8)
        runs[table] = rec.arrays
    a, b = runs[None], runs["below"]
    timing = ("status_compute_us", "status_stage_us", "status_qp_solve_time_us")
    for k in a:
        if k not in timing:
            np.testing.assert_array_equal(a[k], b[k], err_msg=k)
    assert a["contact_count"].sum() > 0


#: A sideways flick out of the grasp, palm frame (palm = world in the tasks' Simulation):
#: 5 N along -y (between the fingertips) and 3 N up for 0.1 s from 0.5 s (HOLD from
#: ~0.03 s). Measured with this fixture's run at seeds 0-3: the block leaves the grasp,
#: flies clear of the hand and lands flat on the table at world y = -0.16 to -0.18 m, at
#: rest (|v| < 2e-5 m/s), pybullet reporting 4 object-table points and none with the hand.
#: Far from the outcome's edges: -4 or -6 N along y, or 0.08 / 0.12 s, land it on the table
#: too (y -0.17 to -0.46 m); the edges are 2 N up (it stays on the fingers) and 4 N up
#: (thrown past the table's 0.5 m half width). Why not a slip-task pull (run_slip: a ramp or
#: step that stays on): a pull that slides the object off the palm (hand-object friction
#: 0.6 for the block, 0.5 for the card) also slides it off the table (table 0.5 x object:
#: 0.3, 0.25), so a pulled object lands only where the hand's geometry catches it, and
#: that outcome flips with the seed and the force (the card at 6 N: seed 2 held; 8 N: on
#: the palm, 60 mm above the table; 60-100 N steps, seeds 0-3: half fall past the table).
FLICK = Pulse(force=(0.0, -5.0, 3.0), start=0.5, duration=0.1, frame="palm")


@pytest.fixture(scope="module", params=[0, 1])
def flicked_block(request):
    """The tasks' Simulation (report.task_simulation: TASK_TABLE) after the flick, with
    pybullet's own contact points read before the simulation is closed."""
    sim = task_simulation("block", request.param)
    try:
        rec, task, _ = run_grasp_hold(sim, lock_step_config(dexhand.ControllerConfig()), "block",
                                      [FLICK], 2.0)
        w = sim.world
        points = {name: len(p.getContactPoints(a, b, physicsClientId=w.client))
                  for name, (a, b) in {"hand_object": (w.hand_id, sim.object_id),
                                       "object_table": (sim.object_id, sim.table_id),
                                       "hand_table": (w.hand_id, sim.table_id)}.items()}
        top = sim.table_top
    finally:
        sim.close()
    return rec.arrays, task, points, top


def test_a_dropped_object_lands_on_the_table_clear_of_the_hand(flicked_block):
    a, task, points, top = flicked_block
    assert task.t_hold is not None and task.t_hold < FLICK.start  # held before the flick
    tail = a["t"] >= a["t"][-1] - 0.2
    # It left the grasp (slip.py's "dropped": not all three grasp fingers in contact over
    # the last 0.2 s; hold.py's: more than 2 cm below its start) ...
    assert not np.all(a["status_num_contacts"][tail] == 3)
    assert a["object_position_true"][-1, 2] < a["object_position_true"][0, 2] - 0.02
    # ... onto the table, flat: its centre the block's half height (urdf/objects/block.urdf,
    # box 0.13 x 0.06 x 0.03 m) above the top, within the contact's penetration; at rest;
    # inside the 1 m x 1 m table (world.add_table, centred on the world origin)
    z_end = a["object_position_true"][-1, 2]
    assert z_end - top == pytest.approx(0.015, abs=1e-3)
    assert np.abs(a["object_linear_velocity_true"][-1]).max() < 1e-3
    assert np.all(np.abs(a["object_position_true"][-1, :2]) < 0.5)
    # pybullet's own contacts at the end: the object on the table, nothing of the hand on
    # it, the hand clear of the table
    assert points["object_table"] > 0
    assert points["hand_object"] == 0 and points["hand_table"] == 0
    # The table's contacts never enter the hand's contact summary: the table carries the
    # object over the whole last 0.2 s, and the recording's hand contact counts (truth,
    # per finger group and per link) and the controller's contact count are all zero
    # there; a summary that counted the object's contacts with every body would read
    # points["object_table"] (4, the box's corners).
    assert a["object_position_true"][tail, 2].max() - top < 0.015 + 1e-3
    assert a["contact_count"][tail].sum() == 0 and a["contact_link_count"][tail].sum() == 0
    assert a["contact_count"][-1].sum() == points["hand_object"]
    assert np.all(a["status_num_contacts"][tail] == 0)


def test_the_card_hold_is_held_and_stays_in_range():
    # Issue 14 item 5(b). Until the object law's stiffness was shaped by the contacts' lever
    # arms this card dropped: the three contacts lie on one line, the rotation about it is
    # resisted only by friction over the 0.76 mm thickness (0.6 mN m at the first
    # infeasible tick) and the law asked K_rs e_r about it (median 10 mN m over the
    # closing). With W = S / lambda_max(S) (object_law.hpp, contact_lever_weight) the
    # torque about that line is ~1e-3 of it and the card stays (0.31 mm at seed 0). It was
    # then held partly on the fallback forces: 285 QP failures in 2969 HOLD ticks since
    # pybullet's thin-box margin (sim/world.py thin_box_margin; 2926 before). Since the
    # distribution plans the thumb on the index-middle line (line_contact_thickness,
    # test_tasks_card.py), 0: a distributed grasp, and the verdict says so.
    # A dropped object on the table: test_a_dropped_object_lands_on_the_table_clear_of_the_hand.
    from dexhand.tasks.grasp_reflex import MAX_QP_FAILURE_SHARE
    from dexhand.tasks.hold import hold_summary, run_hold

    r = run_hold(object="card", pull_force=0.0, plot=None)
    assert r.held and "HELD" in r.lines()[0], r.lines()
    assert r.rejected_inputs == 0
    assert r.max_displacement_mm < 10.0  # the hold task's bound (hold.py)
    # ... and its verdict: completed, held by distributed forces (hold.py: at most
    # grasp_reflex.MAX_QP_FAILURE_SHARE of the HOLD ticks may fail).
    s = hold_summary(r, 0)
    assert s["completed"] and s["outcome"] == "held", s["missed"]
    assert s["hold_qp_failures"] <= MAX_QP_FAILURE_SHARE * s["hold_ticks"]
