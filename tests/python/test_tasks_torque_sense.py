"""The torque-sensing task end to end in-process (seed 004 sec. 6.2): "While the block is
held, an external torque is applied to the block. The change in finger forces is used to
determine whether the torque is clockwise or counterclockwise, and the relative
magnitude of the torque, increasing or decreasing."

The bar is the task's target, read from the seed ("the force measurements have been used
qualitatively to assess increasing and decreasing contact forces reliably"): 90 % of the
trials right on both answers, from the controller's estimated forces only. Measured
(10 trials, 5-20 mN m): seeds 0-2 all 100 % / 100 %; at 2-5 mN m 80 % / 90 %, at
1-2 mN m 60 % / 50 % (chance): about 5 mN m is where the sensing stops, as the issue
found from the API."""

from __future__ import annotations

import json

import numpy as np
import pytest

from dexhand.cli import main
from dexhand.sim import Piecewise
from dexhand.tasks.torque_sense import (AXIS, TARGET_SIGN_ACCURACY, TARGET_TREND_ACCURACY, TRIAL,
                                        draw_trials, moment_about_axis, run_torque_sense)


@pytest.fixture(scope="module")
def sensed():
    return run_torque_sense(object="block", trials=8, torque_min=0.005, torque_max=0.02, seed=0)


def test_the_schedule_has_both_signs_and_both_profiles(sensed):
    signs = {tr.sign for tr in sensed.trials}
    trends = {tr.increasing for tr in sensed.trials}
    assert signs == {-1, 1} and trends == {False, True}
    assert all(0.005 <= tr.peak_nm <= 0.02 for tr in sensed.trials)


def test_direction_and_trend_are_told_from_the_finger_forces(sensed):
    r = sensed
    assert r.held and r.completed and r.ok, r.missed
    assert r.sign_accuracy >= TARGET_SIGN_ACCURACY
    assert r.trend_accuracy >= TARGET_TREND_ACCURACY
    assert r.safe_ticks == 0 and r.rejected_inputs == 0


def test_the_estimate_follows_the_applied_torque(sensed):
    # The estimate is -(change of the estimated fingers' moment): it has the applied
    # torque's sign in every window and a fraction of its size (the thumb's spin friction
    # about its normal, which the fingertip forces do not show, carries the rest; measured
    # median 0.51 at seed 0).
    a = sensed.recording.arrays
    t = a["t"]
    applied = a["disturbance_torque"] @ AXIS
    for tr in sensed.trials:
        w0, w1 = tr.window
        late = (t >= w0 + 0.6 * (w1 - w0)) & (t < w1) if tr.increasing else (t >= w0) & (t < w0 + 0.1)
        assert np.sign(sensed.torque_estimate[late].mean()) == np.sign(applied[late].mean())
    assert 0.2 < sensed.magnitude_ratio_median < 1.2


def test_moment_about_the_axis_in_closed_form():
    # Thumb at the origin; index at y = -13.5 mm pushing -z 1 N, middle at y = +13.5 mm
    # pushing +z 1 N: M_x = sum (y F_z - z F_y) = 0.0135 + 0.0135 = 0.027 N m.
    n = 2
    p = np.zeros((n, 5, 3))
    p[:, 1, 1], p[:, 2, 1] = -0.0135, 0.0135
    F = np.zeros((n, 5, 3))
    F[:, 0, 0] = 2.0  # the thumb's normal force: along the axis, no moment
    F[:, 1, 2], F[:, 2, 2] = -1.0, 1.0
    M = moment_about_axis({"status_contact_point": p, "status_force": F})
    assert M == pytest.approx([0.027, 0.027])


def test_trials_are_drawn_from_the_seed():
    a = draw_trials(6, 0.005, 0.02, 0.5, seed=3)
    b = draw_trials(6, 0.005, 0.02, 0.5, seed=3)
    c = draw_trials(6, 0.005, 0.02, 0.5, seed=4)
    assert [vars(x) for x in a] == [vars(x) for x in b]
    assert [vars(x) for x in a] != [vars(x) for x in c]
    assert a[1].start - a[0].start == pytest.approx(TRIAL)


def test_piecewise_disturbance():
    d = Piecewise(torque=(0.01, 0.0, 0.0), times=(1.0, 2.0, 3.0), values=(0.0, 1.0, 0.0), frame="palm")
    assert [d.scale(x) for x in (0.0, 1.5, 2.0, 2.75, 9.0)] == pytest.approx([0, 0.5, 1, 0.25, 0])
    f, tq = d.wrench(1.5)
    assert np.allclose(f, 0) and np.allclose(tq, [0.005, 0, 0])
    with pytest.raises(ValueError, match="times must increase"):
        Piecewise(times=(1.0, 1.0), values=(0.0, 1.0))
    with pytest.raises(ValueError, match="as many finite times as values"):
        Piecewise(times=(1.0, 2.0), values=(0.0, float("nan")))


@pytest.mark.parametrize("argv, option", [
    (["--trials", "0"], "--trials"),
    (["--torque-min", "nan"], "--torque-min"),
    (["--torque-max", "-3"], "--torque-max"),
    (["--torque-min", "30", "--torque-max", "20"], "--torque-min"),
    (["--torque-max", "5000"], "--torque-max"),
    (["--settle", "0"], "--settle"),
])
def test_cli_rejects_bad_numbers_before_running(argv, option, capsys, tmp_path):
    plot = tmp_path / "p.png"
    assert main(["run", "torque-sense", "--plot", str(plot), *argv]) == 2
    err = capsys.readouterr().err
    assert option in err and "dexhand run torque-sense: error" in err
    assert not plot.exists()


def test_cli_writes_the_json_summary(capsys, tmp_path):
    out = tmp_path / "ts.json"
    plot = tmp_path / "ts.png"
    rc = main(["run", "torque-sense", "--trials", "2", "--plot", str(plot), "--json", str(out)])
    d = json.loads(out.read_text())
    assert rc == (0 if not d["missed"] else 1)
    for key in ("task", "object", "seed", "held", "completed", "max_force_ratio", "qp_failures",
                "tendon_saturated_ticks", "sign_accuracy", "trend_accuracy"):
        assert key in d
    assert d["task"] == "torque-sense" and d["num_trials"] == len(d["trials"]) == 2
    assert plot.stat().st_size > 10_000
    assert "direction (cw/ccw) right in" in capsys.readouterr().out
