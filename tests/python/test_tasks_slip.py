"""The slip task end to end in-process (seed 004 sec. 6.1, fig. 5): the block held, pulled
tangentially to the thumb's contact (palm -z) with a 3 N ramp (issue 14's pull), with and
without the slip reflex. The targets are the seed's: with the reflex the ratio |f_t|/f_n rises past the
0.35 threshold, the normal force is raised, the ratio "returns to within acceptable
boundaries" and the block stays in the grasp; without it (the comparison the seed's
figure implies) the same pull makes it slide.

Measured at seed 0 (python/dexhand/tasks/slip.py): reflex on: 4.1 mm, peak ratio 0.36,
last 0.2 s 0.32, grip 2 -> 10 N, no tendon saturated; reflex off: 27.5 mm, ratio 0.80, grip
2.0 N. Without the tendon-aware distribution (tendon_rows = 0) the 3 N pull is not held:
10.4 mm, the thumb MCP flexor at 50 N for 900 ticks."""

from __future__ import annotations

import json

import numpy as np
import pytest

import dexhand
from dexhand.cli import main
from dexhand.tasks.slip import HELD_DISPLACEMENT_M, run_slip


@pytest.fixture(scope="module")
def with_reflex():
    return run_slip(object="block", force=3.0, seed=0)


@pytest.fixture(scope="module")
def without_reflex():
    return run_slip(object="block", force=3.0, seed=0, reflex=False)


def test_the_tendon_aware_distribution_holds_what_saturation_drops(with_reflex):
    # Issue 14: the same 3 N pull with the tendon rows off saturates the thumb MCP flexor
    # (tendon 2) at its 50 N limit (urdf/README.md) and the block moves past 10 mm; with
    # them the distribution plans forces the tendons can pull: no tick saturated, held.
    from dexhand.tasks.report import lock_step_config

    cfg = lock_step_config(dexhand.ControllerConfig())
    cfg.tendon_rows = 0
    off = run_slip(object="block", force=3.0, seed=0, config=cfg)
    assert not off.held and off.slip_distance_m > HELD_DISPLACEMENT_M  # measured 10.4 mm
    T_off = off.recording.arrays["tension_command"]
    assert off.tendon_saturated_ticks > 100 and np.count_nonzero(T_off[:, 2] >= 50.0 - 1e-9) > 100
    on = with_reflex
    assert on.held and on.tendon_saturated_ticks == 0
    T_on = on.recording.arrays["tension_command"]
    # The rows keep T_max - tendon_margin (49 N) with last tick's internal-force correction;
    # this tick's step of it may use a little of the 1 N margin (measured max 49.02 N).
    assert T_on.max() < 50.0 - 0.5 * dexhand.ControllerConfig().tendon_margin


def test_with_the_reflex_the_block_is_held(with_reflex):
    r = with_reflex
    assert r.held and r.completed and r.ok, r.missed
    # hold.py's 10 mm bound on the displacement from the hold pose (measured 4.1 mm).
    assert r.slip_distance_m < HELD_DISPLACEMENT_M
    assert np.all(r.recording.arrays["status_num_contacts"][-200:] == 3)
    assert r.safe_ticks == 0 and r.rejected_inputs == 0


def test_the_ratio_crosses_the_threshold_and_returns_under_it(with_reflex):
    # Seed 004 fig. 5: the ratio rises past 0.35, the normal force is raised, the ratio
    # comes back under the threshold.
    r = with_reflex
    assert r.threshold == pytest.approx(0.35)
    assert r.peak_ratio > r.threshold
    assert r.final_ratio < r.threshold
    a = r.recording.arrays
    t = a["t"]
    pulled = t >= r.pull_start_s
    grip = a["status_grip"]
    assert grip[pulled].max() > 2.5 * dexhand.ControllerConfig().grip  # raised (2 -> 10 N)
    fn = np.einsum("tij,tij->ti", a["status_force"], a["status_contact_normal"])[:, :3]
    before = (t > r.t_hold + 0.1) & (t < r.pull_start_s)
    # The estimated normal forces follow the raised grip: the thumb's (which carries the
    # other two) more than doubles.
    assert fn[pulled, 0].max() > 2.0 * fn[before, 0].mean()
    # The reflex fired during the pull (not only as the grasp settled into HOLD).
    raises = a["status_slip_firings"]
    assert raises[-1] > raises[np.searchsorted(t, r.pull_start_s)]


def test_without_the_reflex_the_block_slides(without_reflex, with_reflex):
    r = without_reflex
    assert not r.reflex and not r.held
    assert r.ok  # sliding without the reflex is an observation, not a missed target
    assert r.slip_distance_m > HELD_DISPLACEMENT_M  # measured 27.5 mm
    assert r.slip_distance_m > 4 * with_reflex.slip_distance_m
    assert r.final_ratio > r.threshold
    # The switch (ControllerConfig.slip.raise_rate = 0): the reflex still judged the ratio
    # and fired, but the grip never left its nominal value.
    a = r.recording.arrays
    assert r.slip_firings >= 1
    assert np.all(a["status_grip"] == pytest.approx(dexhand.ControllerConfig().grip))


def test_the_plot_and_the_summary(with_reflex, tmp_path):
    from dexhand.tasks.slip import plot_slip

    path = plot_slip(with_reflex, tmp_path / "slip.png")
    assert path.stat().st_size > 10_000
    d = with_reflex.as_dict()
    for key in ("task", "object", "seed", "held", "completed", "max_force_ratio", "qp_failures",
                "reflex", "peak_ratio", "slip_distance_m", "tendon_saturated_ticks"):
        assert key in d
    assert d["task"] == "slip" and d["reflex"] is True
    json.dumps(d)


@pytest.mark.parametrize("argv, option", [
    (["--force", "nan"], "--force"),
    (["--force", "-1"], "--force"),
    (["--duration", "-2"], "--duration"),
    (["--ramp", "0"], "--ramp"),
    (["--pull-start", "inf"], "--pull-start"),
    (["--duration", "1.0"], "--duration"),  # shorter than the pull's rise (0.5 + 1 s)
    (["--direction=0,0,0"], "--direction"),
    (["--direction", "sideways"], "--direction"),
    (["--seed", "-1"], "--seed"),
])
def test_cli_rejects_bad_numbers_before_running(argv, option, capsys, tmp_path):
    plot = tmp_path / "p.png"
    assert main(["run", "slip", "--plot", str(plot), *argv]) == 2
    err = capsys.readouterr().err
    assert option in err and "dexhand run slip: error" in err
    assert not plot.exists()  # nothing ran


def test_cli_rejects_a_json_path_that_is_a_directory(capsys, tmp_path):
    assert main(["run", "slip", "--plot", "", "--json", str(tmp_path)]) == 2
    assert "--json" in capsys.readouterr().err


def test_cli_a_missed_target_exits_1_and_says_which(capsys, tmp_path):
    # A 3.5 N step is beyond what the grasp holds with the reflex (11.2 mm at seed 0 with
    # the tendon-aware distribution: the step's transient; a 3.5 N ramp is held at 4.8 mm).
    out = tmp_path / "slip.json"
    rc = main(["run", "slip", "--force", "3.5", "--profile", "step", "--pull-start", "0.3",
               "--duration", "1.2", "--plot", "", "--json", str(out)])
    stdout = capsys.readouterr().out
    d = json.loads(out.read_text())
    assert rc == 1 and not d["held"] and d["reflex"]
    assert "MISSED: held" in stdout
    assert d["missed"].startswith("held")  # the targets missed, joined by "; "
    assert d["slip_distance_m"] > HELD_DISPLACEMENT_M
