"""The driven wrist (issue 16): Simulation(driven_wrist=True) frees the hand's base and holds
it to the world by a pybullet fixed constraint that set_wrist_pose moves, so the wrist's
motion is integrated by Bullet (velocities and accelerations included); the objects' twists
are then measured relative to the moving palm. And GraspController.set_gravity, bound."""

from __future__ import annotations

import math

import numpy as np
import pytest

import dexhand
from dexhand.sim import Simulation
from dexhand.tasks.controlled_slip import _matrix_quat


def _rot_x(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1.0, 0, 0], [0, c, -s], [0, s, c]])


def _turn(sim, rate, t0, ticks, log):
    """Turn the wrist about palm x at ``rate`` (rad/s) from t0; log (t, angle reached, the
    angle commanded the tick before, the palm's angular velocity x)."""
    w = sim.world
    last = 0.0
    for _ in range(ticks):
        t = sim.time
        got = math.atan2(w.wrist_rotation[2, 1], w.wrist_rotation[1, 1])
        log.append((t, got, last))
        last = rate * max(0.0, t - t0)
        sim.set_wrist_pose((0, 0, 0), tuple(_matrix_quat(_rot_x(last))))
        sim.step(np.full(32, 5.0))


def test_the_driven_wrist_follows_its_target_with_the_turns_velocity():
    # A free object far from the hand (it falls, untouched); the wrist turned about palm x
    # at 0.4 rad/s from t = 0.1 s. The constraint pulls the base to each tick's target within
    # Bullet's step: the angle reached trails the one commanded by a constant (the
    # constraint's error reduction, 0.1 deg measured), and the base's angular velocity is
    # the turn's (it moves, not teleports: a fixed base set every tick has zero velocity).
    rate = 0.4
    with Simulation("block", object_position=(0.4, 0.4, 0.4), driven_wrist=True) as sim:
        assert sim.lock_step_available() == "the driven wrist's pose is read through pybullet's Python API"
        log = []
        _turn(sim, rate, 0.1, 600, log)
        e = np.array(log)
        late = e[:, 0] > 0.3
        assert np.max(np.abs(e[late, 1] - e[late, 2])) < math.radians(0.2)
        lin, ang = sim.world.sync_wrist()
        np.testing.assert_allclose(ang, [rate, 0, 0], atol=1e-4)
        assert np.linalg.norm(lin) < 1e-4  # the palm's origin is on the turn's axis
        # Before the turn the hand hangs on the constraint: it sags by gravity, micrometres.
        assert np.linalg.norm(sim.world.wrist_position) < 1e-5
        # The free object's twist is relative to the turning palm: its world angular
        # velocity is 0, so in the palm it turns at -rate; gravity_palm is the pose reached's.
        rec = sim.recording()
        np.testing.assert_allclose(rec.object_angular_velocity_true[-1], [-rate, 0, 0], atol=1e-3)
        np.testing.assert_allclose(sim.gravity_palm, sim.world.wrist_rotation.T @ [0, 0, -9.81],
                                   atol=1e-12)


def test_the_driven_wrist_is_deterministic():
    # Same seed, same commands: bit-identical recordings (a lock-step run's rule); the block
    # placed in its three-finger grasp, so that contacts and the sensors' noise are in it.
    runs = []
    for _ in range(2):
        with Simulation("block", driven_wrist=True, seed=3) as sim:
            _turn(sim, 0.5, 0.02, 150, [])
            runs.append(sim.recording().arrays)
    assert (runs[0]["contact_count"][:, :3] > 0).all(axis=1).sum() > 10
    for k in ("q", "object_position_true", "object_angular_velocity_true", "q_true",
              "qd_true", "tendon_tension"):
        assert np.array_equal(runs[0][k], runs[1][k]), k


def test_the_controllers_gravity_setter_is_bound():
    hand = dexhand.utah_mit_hand()
    ctrl = dexhand.GraspController(hand, dexhand.ControllerConfig())
    g = np.array([0.0, -9.81 * math.sin(0.5), -9.81 * math.cos(0.5)])
    assert ctrl.set_gravity(g) is True
    np.testing.assert_array_equal(ctrl.config.gravity, g)
    for bad in ([0.0, math.nan, -9.81], [0.0, 0.0, -100.0]):
        assert ctrl.set_gravity(bad) is False
    np.testing.assert_array_equal(ctrl.config.gravity, g)
    with pytest.raises(TypeError):
        ctrl.set_gravity([1.0, 2.0])
