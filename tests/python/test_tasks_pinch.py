"""The pinch task end to end in-process (seed 004 sec. 4, 6.1): grasp the block, then
MANIPULATE it 1 cm toward the palm (palm -z) and back along a minimum-jerk reference.

Tolerances are about twice what was measured at seed 0 (block: RMS 0.42 mm, max
0.96 mm, reached 10.8 mm, back to 0.04 mm, off-axis 0.17 mm, rotation 1.9 deg), so a
real regression fails them and sensor noise does not."""

from __future__ import annotations

import numpy as np
import pytest

import dexhand
import dexhand.sim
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


def test_the_card_is_pinched_by_distributed_forces(hand):
    """The 0.76 mm card under 11 mm fingertips. Until issue 14's line_contact_thickness its
    force distribution was infeasible from ~30 ms on (hundreds of QP failures), the slip
    reflex held the grip at its 10 N limit, and whether the card survived was numerical
    chaos (held in 0 of 10 runs, seeds 0-5, 2026-12-13). With the thumb planned on the
    index-middle line it is a pinch like the others: measured at seeds 0-2 held, 0 QP
    failures, RMS 0.16-0.17 mm, tilt 0.8 deg, peak grip 2.2-2.3 N; the bound is the
    cassette's (test_cassette_is_pinched_too), and every command stays finite and within
    the tendon limits."""
    r = run_pinch(object="card", depth=0.01, period=2.0)
    assert r.held and r.completed, r.lines()
    assert r.qp_failures == 0 and r.safe_ticks == 0
    assert r.rms_error_mm < 1.5
    T = r.recording.tension_command
    t_min, t_max = (np.asarray(a) for a in hand.tension_limits())
    assert np.isfinite(T).all()
    assert (T >= t_min - 1e-9).all() and (T <= t_max + 1e-9).all()
    assert r.recording.command_rejected[-1] == 0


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


def _stepped_numpy(s, levels, step_time, dwell):
    """The stepped pinch's profile as python/dexhand/tasks/pinch.py had it (pinch.stepped,
    in Python, before dexhand.sim.SteppedLevels replaced it): the reference below."""
    from dexhand.tasks.manipulate import min_jerk

    leg = step_time + dwell
    prev = 0.0
    for k, level in enumerate(levels):
        r = s - k * leg
        if r < 0.0:
            break
        if r < step_time:
            u, du, ddu = min_jerk(r / step_time)
            d = level - prev
            return prev + d * u, d * du / step_time, d * ddu / step_time ** 2
        prev = level
    return prev, 0.0, 0.0


STEPPED_CASES = [
    ((0.01, 0.02, 0.03, 0.02, 0.01, 0.0), 1.0, 0.5),   # `dexhand run pinch --steps` defaults
    ((0.01, 0.02, 0.0), 0.3, 0.1),                      # short moves
    ((0.004,), 0.7, 0.0),                               # one level, no dwell
    ((0.02, -0.005, 0.013), 1.3, 0.25),                 # down and past the start
]


@pytest.mark.parametrize("levels,move,dwell", STEPPED_CASES)
def test_stepped_levels_is_the_old_numpy_profile_bit_for_bit(levels, move, dwell):
    # dexhand.sim.SteppedLevels (C++, what both loops and the daemon now run) against the
    # numpy profile it replaced, at 1 kHz ticks and off-tick times, before, during and after
    # the motion: the same operations in the same order. The displacement and acceleration
    # are equal; the velocity is equal but on 2 of the 21579 samples of these four cases
    # (1 ulp, measured; most likely min_jerk's pow(1 - tau, 2), which GCC folds into a
    # product while Python's ** calls libm's pow), hence rel 1e-15 there.
    tr = dexhand.sim.SteppedLevels(np.array([0.0, 0.0, -1.0]), list(levels), move, dwell)
    end = len(levels) * (move + dwell)
    times = np.concatenate([np.arange(-0.01, end + 0.5, 0.001), np.linspace(0.0, end, 997)])
    for s in times:
        x, dx, ddx = tr.profile(float(s))
        rx, rdx, rddx = _stepped_numpy(float(s), levels, move, dwell)
        assert (x, ddx) == (rx, rddx), s
        assert dx == pytest.approx(rdx, rel=1e-15, abs=1e-300), s


def test_stepped_profile_goes_through_the_levels_with_exact_derivatives():
    # Closed form: at the end of each move the level, during its dwell the level at rest;
    # velocity and acceleration the derivatives of the value (central differences).
    levels, move, dwell = (0.01, 0.02, 0.0), 1.0, 0.5
    tr = dexhand.sim.SteppedLevels(np.array([0.0, 0.0, -1.0]), list(levels), move, dwell)
    for k, lv in enumerate(levels):
        assert tr.profile(k * 1.5 + 1.0)[0] == pytest.approx(lv)  # end of move
        assert tr.profile(k * 1.5 + 1.4) == (pytest.approx(lv), 0.0, 0.0)
    h = 1e-6
    for s in (0.3, 1.9, 3.7):
        x0, v, a = tr.profile(s)
        xp, vp, _ = tr.profile(s + h)
        xm, vm, _ = tr.profile(s - h)
        assert v == pytest.approx((xp - xm) / (2 * h), abs=1e-7)
        assert a == pytest.approx((vp - vm) / (2 * h), abs=1e-5)
    # sample: the pose moves the base along the (normalised) direction, twist and
    # acceleration along it, no rotation.
    base = np.eye(4)
    base[:3, 3] = (0.01, -0.02, 0.05)
    pose, twist, accel = tr.sample(0.3, base)
    x, v, a = tr.profile(0.3)
    np.testing.assert_array_equal(pose[:3, :3], np.eye(3))
    np.testing.assert_allclose(pose[:3, 3], base[:3, 3] + [0.0, 0.0, -x], atol=1e-15)
    np.testing.assert_allclose(twist, [0, 0, -v, 0, 0, 0], atol=1e-15)
    np.testing.assert_allclose(accel, [0, 0, -a, 0, 0, 0], atol=1e-15)


def test_stepped_levels_refuses_bad_parameters_by_name():
    u = np.array([0.0, 0.0, -1.0])
    for args in ((u, [], 1.0, 0.5), (u, [0.01] * 101, 1.0, 0.5), (u, [0.01], 0.0, 0.5),
                 (u, [0.01], 1.0, -0.1), (u, [float("nan")], 1.0, 0.5), (np.zeros(3), [0.01], 1.0, 0.5)):
        with pytest.raises(ValueError, match="SteppedLevels"):
            dexhand.sim.SteppedLevels(*args)


def test_stepped_pinch_reports_each_level_and_names_what_it_missed(capsys, tmp_path):
    """Issue 14's stepped pinch (seed 004: "down approximately 1 cm at a time, and return"):
    0-1-2-3-2-1-0 cm, each level within 1 mm and the tilt under 3 deg, through the CLI.
    Measured at seed 0 (block): 9.94, 19.92, 29.89, 20.05, 10.04, 0.04 mm, tilt 0.30 deg.
    What is asserted here is that the report is the truth (exit code, MISSED lines, JSON);
    the levels themselves below."""
    out = tmp_path / "pinch.json"
    rc = main(["run", "pinch", "--steps", "0.01,0.02,0.03,0.02,0.01,0", "--plot", "",
               "--json", str(out)])
    import json

    d = json.loads(out.read_text())
    stdout = capsys.readouterr().out
    steps = [float(x) for x in d["steps_m"].split(",")]  # flat, comma-separated (CSV rows)
    levels = [float(x) for x in d["levels_m"].split(",")]
    assert steps == [0.01, 0.02, 0.03, 0.02, 0.01, 0.0]
    assert len(levels) == 6
    assert abs(levels[0] - 0.01) < 0.001  # the first centimetre is reached
    missed_levels = [lv for lv, r in zip(steps, levels) if abs(r - lv) > 0.001]
    assert (rc == 1) == bool(missed_levels or d["max_tilt_deg"] >= 3.0 or not d["held"])
    for lv in missed_levels:
        assert f"MISSED: level {1e3 * lv:.0f} mm" in stdout
    assert d["completed"] == (rc == 0)


# Issue 14's goal (seed 004 sec. 6.1): each level within STEP_TOLERANCE_M (1 mm) at the
# end of its dwell and the tilt under STEP_TILT_DEG (3 deg), on block and cassette (the
# card: test_tasks_card.py::test_the_card_is_pinched_in_steps). Measured at seed 0, levels in mm:
# block 9.94, 19.92, 29.89, 20.05, 10.04, 0.04, tilt 0.30 deg; cassette 10.00, 19.99, 29.92,
# 20.12, 10.09, 0.07, tilt 0.35 deg; no tendon at its limit (thumb tendons 1 and 2 peak
# 27.4 / 32.3 N block, 22.3 / 17.8 N cassette, of 50 N).
FULL_STEPS = (0.01, 0.02, 0.03, 0.02, 0.01, 0.0)


@pytest.mark.parametrize("obj", ["block", "cassette"])
def test_stepped_pinch_reaches_every_level_within_1mm_without_tilting(obj, hand):
    from dexhand.tasks.pinch import STEP_TILT_DEG, STEP_TOLERANCE_M

    r = run_pinch(object=obj, steps=FULL_STEPS)
    assert r.held and r.completed
    for lv, reached in zip(r.levels_m, r.reached_levels_m):
        assert abs(reached - lv) <= STEP_TOLERANCE_M, (lv, reached)
    assert r.max_rotation_deg < STEP_TILT_DEG
    a = r.recording.arrays
    i0 = int(np.searchsorted(a["t"], r.t_manipulate))
    t_max = np.asarray(hand.tension_limits()[1])
    assert (a["tension_command"][i0:] < t_max - 1.0).all()  # no tendon at its limit


def test_why_the_stepped_pinch_needs_the_rolling_stiffness_and_the_placement():
    """The two causes, each measured against its fix at seed 0 (block):
    - the fingertip stiffness toward the contact points captured at HOLD
      (grasp_stiffness_rolling = 0): the tips roll as the block moves along their faces,
      the captured points drift from the contacts and the spring pushes along the motion:
      the demo's 10-20-10-0 mm pinch settles at 11.01, 21.88 mm, tilt 3.22 deg (pinch_config
      then 9.94, 19.92, 10.01, 0.05 mm, tilt 0.30);
    - the Simulation's default placement, 10 mm nearer the palm face: the 30 mm level stops
      at 27.65 mm with the thumb's abduction extensor and MCP flexor (tendons 1, 2) held at
      50 N less the 1 N margin by the distribution's tendon rows."""
    import dexhand
    from dexhand.tasks.pinch import pinch_config
    from dexhand.tasks.report import lock_step_config

    cfg = lock_step_config(pinch_config())
    cfg.grasp_stiffness_rolling = 0
    r = run_pinch(object="block", steps=(0.01, 0.02), config=cfg)
    assert r.reached_levels_m[1] > 0.02 + 0.001  # past the 20 mm level by more than 1 mm
    r = run_pinch(object="block", steps=(0.03,), grasp_center=(0.085, -0.0135, 0.075))
    assert r.reached_levels_m[0] < 0.03 - 0.001
    a = r.recording.arrays
    t_max = np.asarray(dexhand.utah_mit_hand().tension_limits()[1])
    end = a["t"] >= r.t_manipulate + 1.0  # the dwell at 30 mm
    peak = a["tension_command"][end].max(axis=0)
    assert set(np.flatnonzero(peak >= t_max - 1.0 - 0.1)) == {1, 2}


def test_cli_refuses_bad_steps(capsys):
    for bad in ("0.01,abc", "0.01,-0.01", "0.01,0.2", "nan"):
        assert main(["run", "pinch", "--steps", bad, "--plot", ""]) == 2
        assert "--steps" in capsys.readouterr().err
