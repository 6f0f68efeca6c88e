"""The hold task end to end in-process: the C++ GraspController closes on the block in the
pybullet hand (grasp reflex), holds it, and the slip reflex rides out a pull (seed 004
sec. 6.1). The thresholds come from the seed's experiment: the block "pulled by an
external force to the point of slippage" stays in the grasp."""

from __future__ import annotations

import numpy as np
import pytest

import dexhand
from dexhand.cli import main
from dexhand.tasks import run_hold


@pytest.fixture(scope="module")
def pulled():
    # 2 N along palm -x is 1.45 times the block's weight (0.14 kg).
    return run_hold(object="block", duration=2.5, pull_force=2.0, pull_start=1.0, pull_duration=1.0)


def test_block_is_held_through_a_pull(pulled):
    assert pulled.held
    assert pulled.max_displacement_mm < 5.0
    assert pulled.final_displacement_mm < 2.0


def test_slip_reflex_fires_and_the_grip_returns(pulled):
    assert pulled.slip_firings >= 1
    assert pulled.peak_grip_n > dexhand.ControllerConfig().grip
    grip = pulled.recording.arrays["status_grip"]
    assert grip[-1] < pulled.peak_grip_n  # decays after the pull
    # The task collected the reflex's events: one raise per firing, some during the pull
    # (1.0-2.0 s; at seed 0 also two as the grasp settles into HOLD at 32 ms).
    raises = [e for e in pulled.slip_events if e["action"] == "raise_grip"]
    assert len(raises) == pulled.slip_firings
    assert all(e["finger"] in (0, 1, 2) for e in raises)
    assert any(1.0 <= e["t"] <= 2.0 for e in raises)


def test_no_fault_and_the_grasp_reflex_ends(pulled):
    assert pulled.safe_ticks == 0 and pulled.rejected_inputs == 0
    assert pulled.closing_time_s < 0.5
    a = pulled.recording.arrays
    assert np.all(a["status_num_contacts"][-500:] == 3)


def test_estimated_forces_follow_the_true_contact_forces(pulled):
    # Seed 004 sec. 6: F = J^-T tau from the tendon tensions; compare the sum of the
    # estimated normal forces with the simulator's ground truth over the hold.
    a = pulled.recording.arrays
    est = np.einsum("tij,tij->ti", a["status_force"], a["status_contact_normal"])[:, :3].sum(axis=1)
    true = a["contact_normal_force_true"][:, :3].sum(axis=1)
    hold = slice(500, None)
    assert np.median(np.abs(est[hold] - true[hold]) / true[hold]) < 0.35


def test_a_pull_beyond_the_grip_limit_drops_the_block():
    # 12 N needs more friction than the 10 N grip limit of the slip reflex gives (mu 0.6).
    r = run_hold(object="block", duration=2.0, pull_force=12.0, pull_start=0.8, pull_duration=1.0)
    assert not r.held


def test_cli_run_reports_an_unknown_object(capsys):
    assert main(["run", "hold", "--object", "no_such_object", "--plot", ""]) == 2
    assert "unknown object" in capsys.readouterr().err
