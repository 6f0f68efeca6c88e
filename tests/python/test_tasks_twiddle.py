"""The twiddle task end to end in-process (seed 004 sec. 5, 6.2): rotate the grasped
block about the thumb's contact normal (palm x, through the thumb contact) +10 deg, back,
-10 deg and back, in 4 s, with MANIPULATE's rotational reference.

Measured at seed 0 (twiddle.ROLES_GRASP_CENTER): legs +10.11 / -10.11 deg, angle RMS
0.12 deg (max 0.31), off-axis 0.20 deg, centre RMS 0.11 mm, final -0.03 deg; the contact
estimate with the tips' rolling within 0.34 deg (seed 1: 0.49). At the other tasks'
placement (before issue 14's change): RMS 0.33, off-axis 2.3, the contact line 2.82 deg
off and the rolling estimate 4.05 (the tips slid there), so `dexhand run twiddle` exited
1. Tolerances leave about a factor of two."""

from __future__ import annotations

import numpy as np
import pytest

from dexhand.tasks import run_twiddle
from dexhand.tasks.twiddle import TWIDDLE_ESTIMATE_DEG, back_and_forth, twiddle_summary


@pytest.fixture(scope="module")
def twiddled():
    return run_twiddle(object="block", angle=10.0, period=4.0, cycles=1)


def test_block_rotates_both_ways_and_is_held(twiddled):
    assert twiddled.held and twiddled.completed
    assert 0.9 <= twiddled.ratio <= 1.2
    assert twiddled.achieved_pos_deg > 9.0 and twiddled.achieved_neg_deg < -9.0
    assert abs(twiddled.final_angle_deg) < 1.0


def test_twiddle_tracks_the_angle_and_stays_on_axis(twiddled):
    assert twiddled.rms_angle_error_deg < 1.0
    assert twiddled.max_angle_error_deg < 2.5
    assert twiddled.off_axis_rotation_max_deg < 5.0
    assert twiddled.rms_position_error_mm < 1.0  # the centre stays near the axis


def test_angle_from_the_contact_line_matches_the_true_rotation(twiddled):
    # Seed 004 6.2: the angle "found by noting the change in the angle formed by lines
    # between contact points"; here estimated contacts of index and middle.
    assert twiddled.contact_angle_pos_deg > 0.7 * twiddled.achieved_pos_deg
    assert twiddled.contact_angle_neg_deg < 0.7 * twiddled.achieved_neg_deg


def test_the_contact_estimate_meets_the_goal_and_the_run_its_targets(twiddled):
    # issue 14's estimate bound (twiddle.TWIDDLE_ESTIMATE_DEG, 2 deg) at every tick; the
    # run is `dexhand run twiddle`'s default, which then exits 0 (no MISSED target)
    assert twiddled.estimate_error_deg < TWIDDLE_ESTIMATE_DEG
    d = twiddle_summary(twiddled, 0)
    assert d["completed"] and d["missed"] == "", d["missed"]


def test_twiddle_runs_without_faults(twiddled):
    assert twiddled.safe_ticks == 0 and twiddled.rejected_inputs == 0
    a = twiddled.recording.arrays
    i0 = int(np.searchsorted(a["t"], twiddled.t_manipulate))
    assert np.all(a["status_num_contacts"][i0:] == 3)


def test_back_and_forth_profile():
    period, ds = 4.0, 1e-5
    assert back_and_forth(1.0, period, 1)[0] == pytest.approx(1.0)
    assert back_and_forth(3.0, period, 1)[0] == pytest.approx(-1.0)
    assert back_and_forth(2.0, period, 1)[0] == pytest.approx(0.0, abs=1e-12)
    assert back_and_forth(4.5, period, 1) == (0.0, 0.0, 0.0)
    for s in np.linspace(0.1, 3.9, 20):
        u0, du0, _ = back_and_forth(s, period, 1)
        up, _, _ = back_and_forth(s + ds, period, 1)
        um, _, _ = back_and_forth(s - ds, period, 1)
        assert abs((up - um) / (2 * ds) - du0) < 1e-4
