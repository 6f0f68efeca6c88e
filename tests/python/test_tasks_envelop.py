"""`dexhand run envelop` (issue 17, seed 001): the sphere enveloped by the index and ring
fingers, their torques from Theorem 1's set, on the simulated hand.

Where the expected values come from: pybullet's own contact forces (its constraint
solver, independent of dexhand's model) against J^T f = tau with dexhand's link Jacobians
(the static balance), against the friction cones and against the T-total set's bounds
that the exact LPs predict; the motion's direction against Theorem 2's desired one (the
palm's -x); torques outside T_c (exact membership) moving the sphere elsewhere or not at all.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from dexhand.cli import main
from dexhand.tasks import envelop as E
from dexhand.tasks.registry import TIMING_KEYS, get_task, without_timing


@pytest.fixture(scope="module")
def picked():
    # The torque plant (joint torques straight into pybullet): the numbers below were
    # measured on it; the tendon plant has its own tests at the end.
    return E.run_envelop(plant="torque")


def test_the_picked_torque_is_in_the_set_and_moves_the_sphere_toward_the_wrist(picked):
    r = picked
    assert r.picked and r.in_torque_set and r.theorem2_holds
    # The gentlest in T_c with every contact pressed: measured, the envelop phase's own
    # closing torque (0.03, 0.02, 0.01) N m, at seed 0 and at 8 random starts.
    assert r.tau == pytest.approx(list(E.CLOSE_TORQUE))
    assert min(r.predicted_margins_n) > 0  # weight included
    assert r.held
    assert r.direction_error_deg <= E.MAX_DIRECTION_ERROR_DEG
    assert r.distance_m >= E.MIN_DISTANCE_M and r.progress_m > 0.9 * r.distance_m
    assert r.ok and not r.missed


def test_the_contacts_are_on_inner_links_throughout(picked):
    assert {"index_middle", "ring_middle"} <= set(picked.contact_links)
    assert picked.contacts_inner_links == 2
    assert picked.inner_contact_ticks == 1.0  # every tick of the manipulate phase


def test_pybullets_forces_balance_the_torques_through_the_link_jacobians(picked):
    # tau = J^T f: pybullet's contact forces (per link, merged) and dexhand's Jacobians of
    # the contact points on the middle and distal links, the fingers at rest on the fixed
    # sphere. Measured 1.8e-4 N m at the picked (0.03, 0.02, 0.01) N m.
    assert picked.static_residual_nm < 1e-3
    assert picked.forces_in_cones
    # The simulated T-total force is inside the predicted set's bounds on every
    # hyperplane (to the residual's 0.05 N): the exact LP's minimum is a lower bound.
    assert picked.sim_within_prediction
    assert np.all(np.array(picked.simulated_margins_n)
                  >= np.array(picked.verify_margins_n) - E.SIM_TOLERANCE_N)


def test_a_harder_torque_in_the_set_also_moves_and_holds_it():
    # (0.05, 0.03, 0.02) N m: in T_c, its contacts pressed; the fingers press harder, so
    # the contacts shift between analysis and verify: the prediction at the verify
    # phase's own contacts bounds pybullet's T-total force.
    r = E.run_envelop(tau=[0.05, 0.03, 0.02], plant="torque")
    assert r.in_torque_set and r.held and r.ok
    assert r.progress_m >= E.MIN_DISTANCE_M
    assert r.static_residual_nm < 5e-3  # measured 1.9e-3 N m
    assert r.sim_within_prediction


def test_in_the_set_it_moves_as_theorem_2_says_but_a_torque_without_dip_lets_it_go():
    # (0.05, 0.02, 0): in T_c, so the sphere moves toward the wrist (measured 78 mm), but
    # the distal contacts are not pressed (0 N at a vertex of the contact force set) and
    # the fingers lose it: T_c says where the motion goes, not that the grasp holds.
    r = E.run_envelop(tau=[0.05, 0.02, 0.0], plant="torque")
    assert r.in_torque_set
    assert r.progress_m > E.MIN_DISTANCE_M
    assert not r.held and not r.ok


def test_a_torque_outside_the_set_moves_the_sphere_the_other_way():
    # (0.01, 0.03, 0.01): pip-heavy, outside T_c (the t_2 side of the region fails);
    # measured: the sphere goes 14 mm toward the fingers (+x), 180 degrees off.
    r = E.run_envelop(tau=[0.01, 0.03, 0.01], plant="torque")
    assert not r.in_torque_set and not r.theorem2_holds
    assert r.progress_m < -E.MIN_DISTANCE_M
    assert r.direction_error_deg > 90
    assert not r.ok and any(m.startswith("direction_error_deg") for m in r.missed)


def test_a_distal_only_torque_outside_the_set_fails():
    # (0, 0, 0.03): only the distal joints; not realizable as a T-total force in the
    # region; measured: the fingers leave the sphere, which does not move.
    r = E.run_envelop(tau=[0.0, 0.0, 0.03], duration=0.2, plant="torque")
    assert not r.in_torque_set
    assert not r.held or r.distance_m < E.MIN_DISTANCE_M
    assert not r.ok


def test_same_seed_same_summary_and_the_registry_reproduces_it():
    spec = get_task("envelop")
    a = spec.summary(**dict(spec.defaults(), seed=3, duration=0.1))
    b = spec.summary(**dict(spec.defaults(), seed=3, duration=0.1))
    assert without_timing(a) == without_timing(b)
    assert set(TIMING_KEYS) <= set(a)
    assert a["task"] == "envelop" and a["seed"] == 3
    assert all(isinstance(v, (bool, int, float, str)) for v in a.values())  # flat: a CSV row
    c = spec.summary(**dict(spec.defaults(), seed=0, duration=0.1))
    assert without_timing(c)["progress_m"] != without_timing(a)["progress_m"]  # seed moves the start
    assert "--seed 3" in spec.command(dict(spec.defaults(), seed=3))


def test_cli_json_plot_and_exit_codes(capsys, tmp_path):
    out, plot = tmp_path / "e.json", tmp_path / "e.png"
    assert main(["run", "envelop", "--plant", "torque", "--duration", "0.2", "--plot", str(plot),
                 "--json", str(out)]) == 0
    d = json.loads(out.read_text())
    assert d["held"] and d["completed"] and d["in_torque_set"] and d["contacts_inner_links"] == 2
    assert plot.stat().st_size > 10_000
    assert main(["run", "envelop", "--plant", "torque", "--tau", "0.01,0.03,0.01", "--plot", "",
                 "--json", str(out)]) == 1
    assert "MISSED: direction_error_deg" in capsys.readouterr().out
    assert json.loads(out.read_text())["missed"].startswith("direction_error_deg")


@pytest.mark.parametrize("argv, option", [
    (["--tau", "1,2"], "--tau"),
    (["--tau", "a,b,c"], "--tau"),
    (["--duration", "0"], "--duration"),
    (["--mass", "-1"], "--mass"),
    (["--friction", "nan"], "--friction"),
    (["--seed", "-2"], "--seed"),
    (["--plant", "rope"], "--plant"),
])
def test_cli_rejects_bad_options_before_running(argv, option, capsys, tmp_path):
    plot = tmp_path / "p.png"
    assert main(["run", "envelop", "--plot", str(plot), *argv]) == 2
    err = capsys.readouterr().err
    assert option in err and "dexhand run envelop: error" in err
    assert not plot.exists()


def test_bad_arguments_name_what_is_wrong():
    with pytest.raises(ValueError, match="tau"):
        E.run_envelop(tau=[0.1, 0.2])
    with pytest.raises(ValueError, match="duration"):
        E.run_envelop(duration=-1.0)
    with pytest.raises(ValueError, match="plant"):
        E.run_envelop(plant="rope")


# The tendon plant: the real-time controller (GraspController in HYBRID, seed 001's P/T
# joint tasks) sends the tendon tensions, through the simulated actuators, tendon friction
# and the 32 noisy tension sensors (dexhand.sim.Simulation); the same step() estimates the
# link contact forces from the measured tensions every tick (configure_link_contacts:
# LinkContactForceEstimator), and the recording's status_link_contact_force is compared
# with pybullet's own per-link contact forces (the recording's contact_link_force_true).

@pytest.fixture(scope="module")
def tendon():
    return E.run_envelop()


def test_through_the_tendons_the_sphere_still_moves_toward_the_wrist(tendon):
    r = tendon
    assert r.plant == "tendon" and r.tendon_clipped_ticks == 0
    # The real-time controller ran every tick (HYBRID joint tasks): no input rejected, no
    # safe command, its step() timed.
    assert r.controller_safe_ticks == 0 and r.controller_rejected_inputs == 0
    assert np.isfinite(r.compute_us_p50) and r.compute_us_p99 >= r.compute_us_p50
    assert r.picked and r.in_torque_set and r.theorem2_holds and r.theorem2_holds_with_gravity
    assert {"index_middle", "ring_middle"} <= set(r.contact_links) and r.contacts_inner_links == 2
    # Measured at seed 0: held, 5.1 mm toward the wrist, 0.2 degrees off (picked
    # (0.04, 0.02, 0.01) N m).
    assert r.held and r.ok
    assert r.direction_error_deg <= E.MAX_DIRECTION_ERROR_DEG
    assert r.distance_m >= E.MIN_DISTANCE_M
    assert r.forces_in_cones


def test_link_forces_from_the_tensions_against_pybullets(tendon):
    r = tendon
    # Expected: pybullet's contact forces per link (its constraint solver). Measured at seed 0
    # (sphere fixed, second half of the verify phase): 0.57 N mean error per contact against
    # 0.70 N of mean normal force. What bounds it: a finger with two link contacts has 6
    # force components for 4 joint torques, and 0.46 N of pybullet's forces lie where no
    # torque sees them (seed 001's contact force set is a plane there); the rest, 0.39 N, is
    # the torque error (tendon friction, sensor bias and play, the contact points fixed at
    # the analysis) through the smallest singular value of [J_1^T J_2^T], ~10 mm.
    assert r.estimate_true_normal_n > 0.5
    assert r.truth_unseen_n > 0.3                      # the indeterminacy is real
    assert r.estimate_seen_error_n < 0.5
    assert r.estimate_error_n < 1.0
    assert r.estimate_normal_error_n <= r.estimate_error_n
    for v in (r.estimate_error_true_tension_n, r.estimate_error_manipulate_n):
        assert np.isfinite(v) and v < 1.5
    # Fed the torques pybullet's own forces cost at the estimator's points (sum J_i^T f_i, no
    # torque error), the estimate still misses them: the difference lies wholly where the
    # torques cannot see (seed 001's contact force set is not a point).
    assert 0.1 < r.estimate_error_consistent_torque_n < 1.5
