"""`dexhand run two-objects` (issue 17, seed 002): two cylinders rolling on each other in
one hand, moved by the controller of eq. 22-23 (RollingController.torque_into every tick).

Where the expected values come from: seed 002's table 1 for the conditions of layouts
(a) and (b) (our own table1_grasp builds the same grasps from the text); pybullet's
dynamics for what the cylinders do (their poses, the relative sliding at their contact);
the desired trajectory (minimum jerk, closed form) for the tracking error.
"""

from __future__ import annotations

import json

import pytest

import dexhand.multi_object as mo
from dexhand.cli import main
from dexhand.tasks import two_objects as T
from dexhand.tasks.registry import get_task, without_timing


@pytest.fixture(scope="module")
def cradle():
    return T.run_two_objects()


def test_the_cradle_has_table_1a_conditions(cradle):
    c = cradle.conditions
    # Seed 002 table 1 (a): I_M = 4, I_I = 0, Conditions 1 and 2 hold, 3 fails.
    assert (c["I_M"], c["I_I"], c["I_IO"]) == (4, 0, 0)
    assert c["condition_1"] and c["condition_2"] and not c["condition_3"]
    a = mo.table1_grasp("a")
    assert (a.motion_dimension(), a.internal_force_dimensions()[0]) == (c["I_M"], c["I_I"])
    assert a.condition_3() == c["condition_3"]


def test_the_rolling_controller_lifts_the_pair_and_brings_it_back(cradle):
    r = cradle
    assert r.controller.startswith("rolling") and r.rejected_calls == 0
    assert r.rebuilds == 160  # every 10 ms of the 1.6 s
    assert r.held and r.ok
    assert r.tracking_error_mm <= T.MAX_TRACKING_MM  # measured 0.85 mm
    assert r.final_error_mm < 0.5                    # measured 0.05 mm
    assert r.lift_mm_t.max() > 0.8 * r.lift_mm       # both went up most of the 5 mm


def test_the_cylinders_roll_on_each_other(cradle):
    # The material points at the A-B contact move together (rolling, eq. 1): the
    # integrated relative tangential speed stays far below the 10 mm the pair travels
    # (measured 0.16 mm).
    assert cradle.rolling_slip_mm < 1.0


def test_the_collinear_layout_fails_condition_1_and_is_not_held(capsys, tmp_path):
    out = tmp_path / "t.json"
    rc = main(["run", "two-objects", "--layout", "collinear", "--plot", "", "--json", str(out)])
    d = json.loads(out.read_text())
    # Table 1 (b): Conditions 1 and 3 fail; the rolling controller refuses the grasp and the
    # feed-forward squeeze lets the pair fall (measured: 49 mm, onto the palm).
    assert d["conditions"] == [False, True, False] and d["I_I"] == 1
    assert d["controller"].startswith("refused")
    assert rc == 1 and not d["held"]
    assert "MISSED: held" in capsys.readouterr().out


def test_same_seed_same_summary_and_the_registry_reproduces_it():
    spec = get_task("two-objects")
    p = dict(spec.defaults(), seed=2, period=0.2)
    a, b = spec.summary(**p), spec.summary(**p)
    assert without_timing(a) == without_timing(b)
    assert a["held"] and (a["condition_1"], a["condition_2"], a["condition_3"]) == (True, True, False)
    assert all(isinstance(v, (bool, int, float, str)) for v in a.values())  # flat: a CSV row
    assert "--seed 2" in spec.command(p) and "--layout cradle" in spec.command(p)


def test_cli_writes_json_and_plot(tmp_path):
    out, plot = tmp_path / "t.json", tmp_path / "t.png"
    assert main(["run", "two-objects", "--period", "0.4", "--plot", str(plot),
                 "--json", str(out)]) == 0
    d = json.loads(out.read_text())
    assert d["held"] and d["completed"] and d["tracking_error_mm"] <= T.MAX_TRACKING_MM
    assert plot.stat().st_size > 10_000


@pytest.mark.parametrize("argv, option", [
    (["--lift", "-0.001"], "--lift"),
    (["--lift", "0.05"], "--lift"),
    (["--period", "0"], "--period"),
    (["--friction", "inf"], "--friction"),
    (["--seed", "-1"], "--seed"),
    (["--plant", "rope"], "--plant"),
])
def test_cli_rejects_bad_options_before_running(argv, option, capsys, tmp_path):
    plot = tmp_path / "p.png"
    assert main(["run", "two-objects", "--plot", str(plot), *argv]) == 2
    err = capsys.readouterr().err
    assert option in err and "dexhand run two-objects: error" in err
    assert not plot.exists()


def test_bad_arguments_name_what_is_wrong():
    with pytest.raises(ValueError, match="layout"):
        T.run_two_objects(layout="sideways")
    with pytest.raises(ValueError, match="period"):
        T.run_two_objects(period=0.0)
    with pytest.raises(ValueError, match="plant"):
        T.run_two_objects(plant="rope")


# The tendon plant (issue 17): the rolling controller's torques as the GraspController's joint
# tasks, through the tendons, actuators and sensors; cylinder B an extra object of the
# simulation, so the recording's truth holds both and their contact.

@pytest.fixture(scope="module")
def tendon():
    return T.run_two_objects(plant="tendon")


def test_on_the_tendon_plant_the_pair_is_held_with_the_same_conditions(tendon, cradle):
    r = tendon
    assert r.plant == "tendon" and r.held
    assert r.conditions == cradle.conditions  # table 1 (a), as on the torque plant
    assert r.controller.startswith("rolling") and r.rejected_calls == 0
    assert r.controller_safe_ticks == 0 and r.controller_rejected_inputs == 0
    assert r.tendon_clipped_ticks == 0
    # The recording's per-tick truth of the A-B contact (object_contact_count): touching
    # on every tick, as pybullet's contact query at the end says.
    assert r.ab_contact_ticks == 1.0
    # Measured at seeds 0-3: 4.02-4.13 mm at most, 1.65-2.06 mm at the end. Where the pair
    # comes to rest is where the tendons' Coulomb friction sticks, and that is chaotic: a
    # change of 1e-14 relative in M and g (our own model terms, issue 15) moved seed 0's
    # final error from 1.31 to 2.06 mm with the maximum unchanged (4.08 mm). So the bound on
    # the end is the same as on the way (the 2 mm goal is the strict xfail below).
    assert r.tracking_error_mm < 6.0 and r.final_error_mm < 6.0


def test_the_tendon_friction_is_what_bounds_the_tracking():
    from dexhand.sim import ActuatorParams

    # The same run without the tendons' Coulomb friction meets the 2 mm target (measured:
    # 0.99 mm); with it, 4.08 mm (the test above).
    r = T.run_two_objects(plant="tendon",
                          actuators=ActuatorParams(friction_offset=0.0, friction_coefficient=0.0))
    assert r.held and r.tracking_error_mm <= T.MAX_TRACKING_MM


@pytest.mark.xfail(strict=True, reason="issue 17: on the tendon plant the tendon friction keeps "
                   "the tracking error above 2 mm (4.08 mm measured at seed 0)")
def test_goal_the_tendon_plant_tracks_within_2_mm(tendon):
    assert tendon.ok
