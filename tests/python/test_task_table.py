"""The tasks' table (issue 14): a dropped object lands on a static table under the hand
instead of falling forever, the verdict says dropped, and the table changes nothing in a
hold that never reaches it.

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
from dexhand.tasks.report import lock_step_config, run_grasp_hold
from dexhand.tasks.slip import run_slip, slip_summary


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


@pytest.fixture(scope="module")
def card_slip():
    return run_slip(object="card", seed=0)


@pytest.mark.xfail(strict=True, reason=(
    "issue 14, the per-finger rate limit (command_shaper): under the 3 N pull at seed 0 the "
    "card now slides 36.5 mm and is caught between the fingers (2 contacts, at rest, "
    "87 mm above the table), called dropped, but never reaches the table; seeds 1-3 and "
    "6 / 10 N pulls without the reflex do not land it either (seed 3 is held). The table "
    "test needs a card that falls: not rebuilt yet"))
def test_a_dropped_card_lands_on_the_table_and_is_called_dropped(card_slip):
    r = card_slip
    a = r.recording.arrays
    assert r.dropped and not r.held
    assert "DROPPED" in r.lines()[0]
    assert slip_summary(r)["outcome"] == "dropped"
    # On the table: the card's centre is not below the top (the pull keeps pressing it
    # down there), it is at rest, and the slide ended within the 1 m table (before: 165 m).
    top = a["object_position_true"][0, 2] - Simulation.TABLE_BELOW_OBJECT_M  # palm = world here
    z_end = a["object_position_true"][-1, 2]
    assert top - 1e-3 < z_end < top + 0.0429  # at most the card's half length above it
    assert np.abs(a["object_linear_velocity_true"][-1]).max() < 1e-2
    assert r.slip_distance_m < 1.0
    # The table's contacts never enter the hand's contact summary: none at the end.
    assert a["status_num_contacts"][-1] == 0 and a["contact_count"][-1].sum() == 0


def test_the_card_hold_is_held_and_stays_in_range():
    # Issue 14 item 5(b). Until the object law's stiffness was shaped by the contacts' lever
    # arms this card dropped: the three contacts lie on one line, the rotation about it is
    # resisted only by friction over the 0.76 mm thickness (0.6 mN m at the first
    # infeasible tick) and the law asked K_rs e_r about it (median 10 mN m over the
    # closing). With W = S / lambda_max(S) (object_law.hpp, contact_lever_weight) the
    # torque about that line is ~1e-3 of it and the card stays (0.31 mm at seed 0). It is
    # still held on the fallback forces, not a distributed grasp: the goal is kept in
    # test_tasks_grasp.py::test_the_card_is_held_by_a_distributed_grasp (strict xfail).
    # A dropped card's verdict on the table: test_a_dropped_card_lands_on_the_table_... .
    from dexhand.tasks.hold import run_hold

    from dexhand.tasks.hold import hold_summary

    r = run_hold(object="card", pull_force=0.0, plot=None)
    assert r.held and "HELD" in r.lines()[0], r.lines()
    assert r.rejected_inputs == 0
    assert r.max_displacement_mm < 10.0  # the hold task's bound (hold.py)
    # ... and its verdict says so: not completed, the forces target missed (hold.py:
    # at most grasp_reflex.MAX_QP_FAILURE_SHARE of the HOLD ticks may fail).
    s = hold_summary(r, 0)
    assert not s["completed"] and s["outcome"] == "missed"
    assert s["hold_qp_failures"] > 0.5 * s["hold_ticks"]
    assert "held on the fallback forces" in s["missed"]
