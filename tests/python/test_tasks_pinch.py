"""The pinch task end to end in-process (seed 004 sec. 4, 6.1): grasp the block, then
MANIPULATE it 1 cm toward the palm (palm -z) and back along a minimum-jerk reference.

Tolerances are about twice what was measured at seed 0 (block: RMS 0.42 mm, max
0.96 mm, reached 10.8 mm, back to 0.04 mm, off-axis 0.17 mm, rotation 1.9 deg), so a
real regression fails them and sensor noise does not."""

from __future__ import annotations

import numpy as np
import pytest

import dexhand
from dexhand.cli import main
from dexhand.tasks import run_pinch
from dexhand.tasks.manipulate import there_and_back


@pytest.fixture(scope="module")
def pinched():
    return run_pinch(object="block", depth=0.01, period=2.0, cycles=1)


def test_block_follows_the_pinch_and_is_held(pinched):
    assert pinched.held and pinched.completed
    assert pinched.rms_error_mm < 1.0
    assert pinched.max_error_mm < 2.0
    assert 9.0 < pinched.reached_depth_mm < 12.0
    assert pinched.final_offset_mm < 0.5


def test_pinch_neither_tips_nor_drifts_sideways(pinched):
    # Seed 004 sec. 4: fingers out of sync make the block rotate "first one way then the other".
    assert pinched.max_rotation_deg < 4.0
    assert pinched.off_axis_max_mm < 1.0


def test_pinch_runs_without_faults(pinched):
    assert pinched.safe_ticks == 0 and pinched.rejected_inputs == 0
    a = pinched.recording.arrays
    i0 = int(np.searchsorted(a["t"], pinched.t_manipulate))
    assert np.all(a["status_num_contacts"][i0:] == 3)
    assert np.all(a["status_mode"][i0 + 2:] == int(dexhand.Mode.MANIPULATE))
    assert pinched.compute_us_p50 < 500.0


def test_reference_is_consistent_with_its_derivatives():
    period, ds = 2.0, 1e-5
    for s in np.linspace(0.05, 1.95, 17):
        u0, du0, ddu0 = there_and_back(s, period, 1)
        up, dup, _ = there_and_back(s + ds, period, 1)
        um, dum, _ = there_and_back(s - ds, period, 1)
        assert abs((up - um) / (2 * ds) - du0) < 1e-4
        assert abs((dup - dum) / (2 * ds) - ddu0) < 1e-3
    assert there_and_back(0.0, period, 1) == (0.0, 0.0, 0.0)
    assert there_and_back(1.0, period, 1)[0] == pytest.approx(1.0)
    assert there_and_back(2.5, period, 1) == (0.0, 0.0, 0.0)


def test_cassette_is_pinched_too():
    # Measured: cassette RMS 0.74 mm, max 1.61 mm.
    r = run_pinch(object="cassette", depth=0.01, period=2.0)
    assert r.held and r.completed
    assert r.rms_error_mm < 1.5
    assert r.safe_ticks == 0


def test_card_pinch_is_not_reliable_but_fails_safe(hand):
    """The 0.76 mm card under 11 mm fingertips is marginal. Its force distribution is
    infeasible from ~30 ms on (hundreds of QP failures), the slip reflex holds the grip at
    its 10 N limit, and whether the card survives the pinch is numerical chaos: two runs
    whose plants differ by 1e-18 N m (numpy vs Eigen summation order) agree to 1e-11 for
    2 s and then part. Measured over seeds 0-3 and 0-5: held in 5 of 8 runs with the numpy
    plant models, in 0 of 10 with the C++ ones (2026-12-13). So the card is not a pass/fail
    case here; what must hold either way: every command stays finite and within the tendon
    limits, and a lost grasp is reported (QP failures, SAFE ticks), not hidden."""
    r = run_pinch(object="card", depth=0.01, period=2.0)
    T = r.recording.tension_command
    t_min, t_max = (np.asarray(a) for a in hand.tension_limits())
    assert np.isfinite(T).all()
    assert (T >= t_min - 1e-9).all() and (T <= t_max + 1e-9).all()
    assert r.recording.command_rejected[-1] == 0
    assert r.qp_failures > 0  # the card's distribution is infeasible at times, and says so
    if not r.held:
        assert r.safe_ticks > 0


def test_default_config_also_holds_the_block_with_coarser_tracking():
    """With the controller's defaults (object rotational stiffness, mass-scaled gains)
    the block is held through the pinch; manipulation_config()'s stiffer gains track
    about three times better (measured: RMS 1.4 mm against 0.4 mm)."""
    r = run_pinch(object="block", depth=0.01, period=2.0, config=dexhand.ControllerConfig())
    assert r.held
    assert r.rms_error_mm < 3.0
    assert r.max_rotation_deg < 10.0


def test_cli_runs_the_pinch(capsys):
    assert main(["run", "pinch", "--depth", "0.005", "--period", "1.0", "--plot", ""]) == 0
    out = capsys.readouterr().out
    assert "pinch block: HELD" in out and "RMS" in out
