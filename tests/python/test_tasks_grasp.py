"""`dexhand run grasp`: the grasp reflex from an open hand (seed 004 sec. 6.1, issue 14;
tasks/grasp_reflex.py, sim/initial_grasp.open_hand_grasp).

The goals are seed 004's: from fingers spread around the object, the thumb closes until
its normal force passes the threshold (the controller's close_threshold, 1 N), then HOLD;
on the block, the cassette and the card; the resulting grasp force-closed (the exact
check of grasp/, its certificate re-checked here in floats against the round cones) and
held (within 10 mm of where the placer let go, the hold task's bound), with the force
distribution failing on at most 1 % of the HOLD ticks (MAX_QP_FAILURE_SHARE: a hold on
the fallback forces is not a hold)."""

from __future__ import annotations

import json

import numpy as np
import pytest

import dexhand
from dexhand.cli import main
from dexhand.sim.initial_grasp import open_hand_grasp, three_finger_grasp
from dexhand.sim.world import resolve_object_urdf
from dexhand.tasks import COMMON_KEYS, TIMING_KEYS, get_task
from dexhand.tasks.grasp_reflex import MAX_QP_FAILURE_SHARE, final_grasp, grasp_summary, run_grasp


def _object(name):
    return dexhand.ObjectModel.from_urdf(str(resolve_object_urdf(name)))


@pytest.mark.parametrize("name", ["block", "cassette", "card"])
def test_the_open_hand_backs_each_tip_off_along_its_contact_normal(name):
    hand = dexhand.utah_mit_hand()
    obj = _object(name)
    closed = three_finger_grasp(hand, obj)
    opened = open_hand_grasp(hand, obj, thumb_opening=0.02, finger_opening=0.002)
    np.testing.assert_array_equal(opened.object_position, closed.object_position)
    for k, f in enumerate(opened.fingers):
        tip = hand.fingertip_pose(f, opened.q)[:3, 3]
        # closed form: the closed tip target moved back along the inward normal
        back = 0.02 if f == "thumb" else 0.002
        np.testing.assert_allclose(tip, closed.tip_targets[k] - back * closed.normals[k], atol=1e-4)
    # the thumb's open tip is on the line through the object's centre along its normal, so
    # the reflex's set-point (toward the centre) closes on the fingers' contact line (palm z)
    thumb = hand.fingertip_pose("thumb", opened.q)[:3, 3]
    assert abs(thumb[2] - opened.object_position[2]) < 1e-4
    assert abs(thumb[1] - opened.object_position[1]) < 1e-4


def test_an_opening_out_of_reach_is_said():
    hand = dexhand.utah_mit_hand()
    with pytest.raises(RuntimeError, match="cannot open that far"):
        open_hand_grasp(hand, _object("block"), thumb_opening=0.06)
    with pytest.raises(ValueError, match="thumb_opening"):
        open_hand_grasp(hand, _object("block"), thumb_opening=float("nan"))


def _check_certificate(result):
    """The exact check's yes, re-checked in floats: an internal force (G lambda = 0) strictly
    inside every round cone of the final grasp (mu = the controller's 0.3)."""
    a = result.recording.arrays
    g, n = final_grasp(a, len(a["t"]) - 1, dexhand.ControllerConfig().mu)
    assert n == 3
    fc = g.force_closure()
    lam = np.asarray(fc.internal_force)
    np.testing.assert_allclose(g.grasp_matrix() @ lam, 0.0, atol=1e-9)
    for i, c in enumerate(g.contacts):
        f = lam[3 * i:3 * i + 3]  # hard finger: (f_n, f_t, f_o) in the contact frame
        assert f[0] > 0 and np.hypot(f[1], f[2]) < c.mu * f[0]


#: The card (seed 0): before sim/world.py's thin_box_margin the thumb's contact lay 0.6 mm
#: outside the card (pybullet's 1 mm margin on a 0.76 mm box), 1894 of 1912 HOLD ticks
#: infeasible; after it, the thumb 0.14 mm off the index-middle line and 364 of 1912 still
#: infeasible (friction carries the squeeze's twist about that line only within mu t =
#: 0.21 mm, and 0.5 mrad of joint-angle noise moves the estimate by 0.05 mm a tick). Since
#: the distribution plans the thumb on that line (ControllerConfig.line_contact_thickness,
#: test_tasks_card.py) the round tips' own twist keeps it there: a distributed grasp.
@pytest.mark.parametrize("name", ["block", "cassette", "card"])
def test_grasp_from_an_open_hand_is_force_closed_and_held(name):
    r = run_grasp(object=name, seed=0)
    d = grasp_summary(r, 0)
    assert set(COMMON_KEYS) | set(TIMING_KEYS) | {"closing_time_s", "force_closure"} <= set(d)
    assert r.closed, r.lines()                 # the threshold was passed, not the timeout
    assert 0.0 < r.closing_time_s < 1.0
    assert r.contacts_at_end == 3
    assert r.held, r.lines()
    assert r.force_closure, r.lines()
    _check_certificate(r)
    assert r.hold_qp_failures <= MAX_QP_FAILURE_SHARE * r.hold_ticks, r.lines()
    assert d["completed"] and d["outcome"] == "held" and d["missed"] == ""


def test_the_card_is_held_by_a_distributed_grasp():
    # `dexhand run hold --object card --pull 0`: dropped on main (the object law's 0.3 N m/rad
    # asked 10.4 mN m about the contact line, 2.0 available); with the stiffness shaped by
    # the contacts' levers (object_law.hpp, contact_lever_weight) it is held (0.31 mm); the
    # goal, met since line_contact_thickness, is that it is held without living on the
    # fallback forces.
    from dexhand.tasks import run_hold

    r = run_hold(object="card", pull_force=0.0, duration=1.5)
    assert r.held, r.lines()
    hold_ticks = int(round((1.5 - r.t_hold) / 1e-3))
    assert r.qp_failures <= MAX_QP_FAILURE_SHARE * hold_ticks, r.lines()


def test_the_grasp_task_is_in_the_sweep_registry_and_deterministic():
    spec = get_task("grasp")
    params = dict(spec.defaults(), duration=0.6, seed=2)
    a, b = spec.summary(**params), spec.summary(**params)
    assert {k: v for k, v in a.items() if k not in TIMING_KEYS} == \
           {k: v for k, v in b.items() if k not in TIMING_KEYS}
    assert a["task"] == "grasp" and a["seed"] == 2
    assert all(v is None or isinstance(v, (bool, int, float, str)) for v in a.values())
    assert "dexhand run grasp" in spec.command(params)


def test_run_grasp_help_lists_only_its_options(capsys):
    with pytest.raises(SystemExit) as e:
        main(["run", "grasp", "--help"])
    assert e.value.code == 0
    out = capsys.readouterr().out
    assert "--thumb-opening" in out and "--threshold" in out and "--pull" not in out


@pytest.mark.parametrize("argv, option", [
    (["--thumb-opening", "-0.01"], "--thumb-opening"),
    (["--thumb-opening", "0.5"], "--thumb-opening"),      # 50 cm: the unit is m
    (["--finger-opening", "nan"], "--finger-opening"),
    (["--threshold", "0"], "--threshold"),
    (["--threshold", "100"], "--threshold"),
    (["--duration", "inf"], "--duration"),
    (["--close-timeout", "5"], "--close-timeout"),          # longer than the 2 s run
    (["--seed", "-1"], "--seed"),
])
def test_bad_numbers_are_refused_before_the_run(argv, option, capsys, tmp_path):
    plot = tmp_path / "never.png"
    assert main(["run", "grasp", *argv, "--plot", str(plot)]) == 2
    assert option in capsys.readouterr().err
    assert not plot.exists()


def test_a_threshold_the_thumb_cannot_reach_exits_1_and_says_so(capsys, tmp_path):
    # A closing fingertip pushes at most close_max_force (3 N): a 5 N threshold times out,
    # HOLD begins anyway, and the verdict names the missed target.
    out = tmp_path / "grasp.json"
    rc = main(["run", "grasp", "--threshold", "5", "--close-timeout", "0.3", "--duration", "0.5",
               "--plot", "", "--json", str(out)])
    text = capsys.readouterr().out
    assert rc == 1
    assert "MISSED: closed" in text
    d = json.loads(out.read_text())
    assert d["closed"] is False and d["completed"] is False and "closed" in d["missed"]
