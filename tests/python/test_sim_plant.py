"""The C++ plant (dexhand.sim.SimulatedHand, what Simulation runs every tick) against the numpy
models of tests/python/plant_reference.py, their readable reference: driven by
the same true states and the same seeded generators, tick by tick, they must agree.

The scene exercises every path: a tilted wrist (the palm-frame transforms), joint biases,
noisy and quantised joints, tension noise, bias and hysteresis, mocap position, orientation
and velocity noise, a disturbance, bad command entries (NaN, negative, above T_max), ticks
without a command, and the explicit tendon friction with its M(q) gain updates.
Tolerances: the two sides sum in different orders (BLAS vs Eigen), so 1e-12 absolute on
angles and tensions; the joint torques (16 x 32 products, then a bristle state carried
over the run) to 1e-9 relative.
"""

from __future__ import annotations

import numpy as np
import pytest

import dexhand
from dexhand.sim import ActuatorParams, Pulse, SensorParams, Simulation
from plant_reference import (ElastoPlasticFriction, JointSensors, MotionCapture, TendonActuators,
                             TensionSensors)
from dexhand.sim.world import quat_to_matrix, wxyz_to_xyzw

TICKS = 400


def _palm_quat_wxyz(wrist_xyzw, body_xyzw):
    """conj(wrist) * body as a unit (w, x, y, z): written out independently of the plant."""
    w = np.r_[wrist_xyzw[3], -np.asarray(wrist_xyzw[:3])]
    b = np.r_[body_xyzw[3], body_xyzw[:3]]
    q = np.array([w[0] * b[0] - w[1:] @ b[1:], *(w[0] * b[1:] + b[0] * w[1:] + np.cross(w[1:], b[1:]))])
    return q / np.linalg.norm(q)


def _commands(rng):
    T = 2.0 + 3.0 * rng.random((TICKS, 32))
    T[50, 3] = np.nan
    T[51, 7] = -2.0
    T[52, 9] = 1e6
    return [None if k % 37 == 5 else T[k] for k in range(TICKS)]


@pytest.mark.parametrize("seed", [3])
def test_plant_matches_the_numpy_models_tick_by_tick(seed):
    sensors = SensorParams(joint_bias_std=0.002, object_velocity_noise_std=0.01)
    actuators = ActuatorParams(time_constant=0.004)
    wrist_q = np.array([np.cos(0.2), np.sin(0.2), 0.0, 0.0])  # 23 deg about palm x
    sim = Simulation("block", seed=seed, sensors=sensors, actuators=actuators,
                     wrist_quaternion=wrist_q)
    sim.add_disturbance(Pulse(force=(0.0, 0.5, -1.0), torque=(0.0, 0.0, 0.01), start=0.1, duration=0.1))
    hand = sim.hand
    taus = []
    world = sim.world
    inner = world.set_joint_torques
    world.set_joint_torques = lambda tau: (taus.append(np.array(tau)), inner(tau))
    cmds = _commands(np.random.default_rng(1))
    with sim:
        for cmd in cmds:
            sim.observe()
            sim.step(cmd)
        rec = sim.recording()

    # The reference: the numpy models on the recorded truth, the same generators.
    ss = np.random.SeedSequence(seed)
    r_joint, r_tension, r_mocap = (np.random.default_rng(s) for s in ss.spawn(3))
    js = JointSensors(sensors, r_joint, 1e-3)
    ts = TensionSensors(sensors, r_tension)
    mc = MotionCapture(sensors, r_mocap)
    act = TendonActuators(hand, actuators)
    lower, upper = (np.asarray(a) for a in hand.joint_limits())
    R = np.asarray(hand.tendon_matrix())
    friction = None
    Rw = quat_to_matrix(wxyz_to_xyzw(wrist_q))
    for k, cmd in enumerate(cmds):
        q_true, qd_true = rec.q_true[k], rec.qd_true[k]
        np.testing.assert_array_equal(rec.tendon_tension_true[k], act.tension)
        q, qd = js.read(q_true)
        np.testing.assert_allclose(rec.q[k], q, rtol=0, atol=1e-12, err_msg=f"q, tick {k}")
        np.testing.assert_allclose(rec.qd[k], qd, rtol=0, atol=1e-9, err_msg=f"qd, tick {k}")
        T = ts.read(act.tension)
        np.testing.assert_allclose(rec.tendon_tension[k], T, rtol=0, atol=1e-12, err_msg=f"T, tick {k}")
        pos, quat, _, _ = mc.read(rec.object_position_true[k], rec.object_quaternion_true[k],
                                  rec.object_linear_velocity_true[k], rec.object_angular_velocity_true[k])
        np.testing.assert_allclose(rec.object_position[k], pos, rtol=0, atol=1e-12)
        np.testing.assert_allclose(rec.object_quaternion[k], quat, rtol=0, atol=1e-12)
        if cmd is not None:
            act.command(cmd)
            if k == 0:
                act.tension = act.commanded.copy()  # preload
        np.testing.assert_array_equal(rec.tension_applied[k], act.commanded)
        act.update(1e-3)
        tau, bound = act.torque_and_friction()
        tau = tau - actuators.joint_damping * qd_true
        if k % 20 == 0:
            inv_inertia = np.diag(np.linalg.inv(hand.mass_matrix(q_true)))
            if friction is None:
                friction = ElastoPlasticFriction(inv_inertia, 1e-3)
            else:
                friction.set_inertia(inv_inertia)
        free = (q_true > lower + 1e-4) & (q_true < upper - 1e-4)
        tau = tau + friction.torque(qd_true, bound * free)
        np.testing.assert_allclose(taus[k], tau, rtol=1e-9, atol=1e-12, err_msg=f"tau, tick {k}")
        # The row records the torque pybullet was given for this tick's step (issue 17),
        # bit for bit; joint_torque_true is R T of the tensions read at t, which differs by
        # the actuators' advance, the damping and the friction.
        np.testing.assert_array_equal(rec.joint_torque_applied[k], taus[k], err_msg=f"tick {k}")
        np.testing.assert_allclose(rec.joint_torque_true[k], R @ rec.tendon_tension_true[k],
                                   rtol=0, atol=1e-12)
        if k + 1 < len(cmds):
            np.testing.assert_allclose(rec.joint_friction[k + 1], bound, rtol=1e-12)
    # The friction and damping are what set the two apart (measured: up to the bound).
    gap = np.abs(rec.joint_torque_applied - rec.joint_torque_true).max()
    assert gap > 1e-3, gap
    # The truth itself, transformed to the palm frame, against pybullet's world-frame state
    # of the last tick (read independently here).
    assert act.counters.nonfinite == 1 and act.counters.negative == 1 and act.counters.above_max == 1
    assert rec.command_rejected[-1] == 3
    assert rec.meta["rejected"] == {"nonfinite": 1, "negative": 1, "above_max": 1}
    f = rec.disturbance_force
    np.testing.assert_allclose(f[150], Rw.T @ np.array([0.0, 0.5, -1.0]), atol=1e-15)
    assert np.all(f[:100] == 0) and np.all(f[200:] == 0)


def test_palm_frame_truth_matches_pybullets_world_state():
    wrist_q = np.array([np.cos(0.3), 0.0, np.sin(0.3), 0.0])
    with Simulation("block", seed=0, wrist_quaternion=wrist_q, wrist_position=(0.1, -0.2, 0.3)) as sim:
        import pybullet as p
        for _ in range(20):
            sim.step(np.full(32, 3.0))
        tr = sim.truth()
        w = sim.world
        pos, orn = p.getBasePositionAndOrientation(sim.object_id, physicsClientId=w.client)
        v, om = p.getBaseVelocity(sim.object_id, physicsClientId=w.client)
        q = [s[0] for s in p.getJointStates(w.hand_id, w.joint_ids, physicsClientId=w.client)]
    Rw = quat_to_matrix(wxyz_to_xyzw(wrist_q))
    np.testing.assert_allclose(tr["q"], q, atol=0)
    np.testing.assert_allclose(tr["object_position"], Rw.T @ (np.array(pos) - [0.1, -0.2, 0.3]), atol=1e-15)
    np.testing.assert_allclose(tr["object_linear_velocity"], Rw.T @ np.array(v), atol=1e-15)
    np.testing.assert_allclose(tr["object_angular_velocity"], Rw.T @ np.array(om), atol=1e-15)
    q_palm = _palm_quat_wxyz(wxyz_to_xyzw(wrist_q), orn)
    assert min(np.abs(tr["object_quaternion"] - q_palm).max(),
               np.abs(tr["object_quaternion"] + q_palm).max()) < 1e-12


def test_noise_exhaustion_and_bad_noise_blocks_are_clear_errors():
    with Simulation(None, seed=0) as sim:
        plant = sim.plant
        with pytest.raises(ValueError, match="joint needs 5 x 16 draws"):
            plant.set_noise(np.zeros((5, 3)), np.zeros((5, 32)), np.zeros((5, 0)))
        plant.set_noise(np.zeros((1, 16)), np.zeros((1, 32)), np.zeros((1, 6)))
        sim.step(None)  # uses the one row
        with pytest.raises(RuntimeError, match="no noise draws left"):
            plant.sense(1, 1e-3, np.zeros(16), np.zeros(16), np.zeros(3), np.array([0, 0, 0, 1.0]),
                        np.zeros(3), np.zeros(3), np.empty((0, 24)))


def test_controller_status_is_recorded_with_the_fields_python_sees():
    with Simulation("block", seed=0) as sim:
        cfg = dexhand.ControllerConfig()
        cfg.object = "block"
        cfg.gravity = sim.gravity_palm
        ctrl = dexhand.GraspController(sim.hand, cfg)
        ctrl.set_mode(dexhand.Mode.CLOSE)
        for _ in range(5):
            hs, os_ = sim.observe()
            cmd = ctrl.step(hs, os_, sim.time)
            if sim.tick != 2:  # tick 2 has no status: its row is NaN
                sim.record_status(ctrl.status())
            sim.step(cmd)
        last = ctrl.status()
        rec = sim.recording()
    names = [k for k in dir(last) if not k.startswith("_")]
    assert {f"status_{k}" for k in names} <= set(rec.fields)
    assert rec.status_force.shape == (5, 4, 3) and rec.status_stage_us.shape == (5, 5)
    assert np.isnan(rec.status_grip[2]) and not np.isnan(rec.status_grip[3])
    assert rec.status_mode[4] == int(last.mode.value)
    np.testing.assert_array_equal(rec.status_force[4], last.force)
    np.testing.assert_array_equal(rec.status_in_contact[4], np.asarray(last.in_contact, dtype=float))
    assert rec.status_compute_us[4] == pytest.approx(last.compute_us)


def test_plant_parameters_are_checked_by_name(hand):
    good = dict(time_constant=0.005, max_rate=5000.0, friction_offset=0.02,
                friction_coefficient=0.03, joint_damping=3e-4)
    sensors = dict(vars(SensorParams()))
    kw = dict(dt=1e-3, has_object=True, record_contacts=True, explicit_friction=True,
              joint_bias=np.zeros(16), tension_bias=np.zeros(32))
    dexhand.sim.SimulatedHand(hand, actuators=good, sensors=sensors, **kw)
    with pytest.raises(KeyError, match="unknown parameter actuators.time_konstant"):
        dexhand.sim.SimulatedHand(hand, actuators=dict(good, time_konstant=1.0), sensors=sensors, **kw)
    with pytest.raises(KeyError, match="sensors: missing 'joint_quantum'"):
        dexhand.sim.SimulatedHand(hand, actuators=good, sensors={k: v for k, v in sensors.items()
                                                             if k != "joint_quantum"}, **kw)
    with pytest.raises(ValueError, match=r"ActuatorParams.joint_damping must be in \[0, inf\]"):
        dexhand.sim.SimulatedHand(hand, actuators=dict(good, joint_damping=-1.0), sensors=sensors, **kw)
    with pytest.raises(ValueError, match="SensorParams.tension_noise_std"):
        dexhand.sim.SimulatedHand(hand, actuators=good, sensors=dict(sensors, tension_noise_std=np.inf), **kw)


def test_python_status_rows_line_up_with_the_ticks():
    # The Python path of record_status (any status that is not a ControllerStatus).
    with Simulation(None) as sim:
        sim.record_status({"a": 1.0})
        sim.step(None)                                       # tick 0
        sim.step(None)                                       # tick 1: no status -> NaN
        sim.record_status({"a": 3.0})
        sim.record_status({"a": 4.0, "b": np.array([1.0, 2.0])})  # tick 2, replaces the first
        sim.step(None)
        sim.record_status({"a": 5.0})                        # tick 3: not stepped yet
        rec = sim.recording()
    assert len(rec) == 3
    np.testing.assert_array_equal(rec.status_a, [1.0, np.nan, 4.0])
    assert rec.status_b.shape == (3, 2)
    assert np.isnan(rec.status_b[:2]).all() and rec.status_b[2].tolist() == [1.0, 2.0]


def test_observed_states_are_the_callers_to_keep():
    with Simulation("block", seed=0) as sim:
        hs0, os0 = sim.observe()
        q0, p0 = hs0.q.copy(), os0.position.copy()
        for _ in range(20):
            sim.step(np.full(32, 3.0))
        hs1, os1 = sim.observe()
        assert hs0.seq == 0 and hs1.seq == 20
        np.testing.assert_array_equal(hs0.q, q0)           # not overwritten by later ticks
        np.testing.assert_array_equal(os0.position, p0)
        assert not np.array_equal(hs1.q, q0)
