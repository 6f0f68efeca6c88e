"""Sensor models: noise statistics match their settings, quantisation steps, biases,
the tension sensors' hysteresis in a load/unload cycle, the mocap stand-in's noise.

Tolerances: the sample standard deviation of n Gaussian draws has a relative standard
error of 1/sqrt(2 n); with n >= 20000 that is <= 0.5 %, so +-3 % is over 6 sigma.
"""

from __future__ import annotations

import numpy as np
import pytest

from dexhand.sim import SensorParams, Simulation
from plant_reference import JointSensors, MotionCapture, TensionSensors

N = 20000


def test_joint_noise_std_and_quantisation_match_the_settings():
    prm = SensorParams(joint_noise_std=0.002, joint_quantum=0.0005)
    js = JointSensors(prm, np.random.default_rng(1), 1e-3)
    q_true = np.linspace(-0.1, 1.2, 16)
    q = np.array([js.read(q_true)[0] for _ in range(N)])
    # Every reading is a multiple of the quantum (Hall sensor ADC step).
    np.testing.assert_allclose(q / 0.0005, np.round(q / 0.0005), atol=1e-9)
    err = q - q_true
    # Sheppard's correction: quantising adds quantum^2 / 12 to the variance.
    expected = np.sqrt(0.002 ** 2 + 0.0005 ** 2 / 12)
    assert err.std(axis=0) == pytest.approx(np.full(16, expected), rel=0.03)
    assert np.abs(err.mean(axis=0)).max() < 5 * expected / np.sqrt(N) + 0.0005 / 2


def test_joint_bias_is_fixed_per_joint_and_has_its_spread():
    prm = SensorParams(joint_noise_std=0.0, joint_quantum=0.0, joint_bias_std=0.01)
    biases = np.array([JointSensors(prm, np.random.default_rng(s), 1e-3).read(np.zeros(16))[0]
                       for s in range(1500)])
    assert biases.std() == pytest.approx(0.01, rel=0.03)  # 24000 draws
    js = JointSensors(prm, np.random.default_rng(7), 1e-3)
    assert np.array_equal(js.read(np.zeros(16))[0], js.read(np.zeros(16))[0])


def test_velocity_is_estimated_from_the_measured_angles():
    # A joint moving at 2 rad/s: the low-passed backward difference converges to 2 rad/s
    # (time constant 1 / (2 pi 30 Hz) = 5.3 ms, so after 100 ms it is there to 1e-6).
    prm = SensorParams.ideal()
    prm.velocity_cutoff_hz = 30.0
    js = JointSensors(prm, np.random.default_rng(0), 1e-3)
    for k in range(100):
        _, qd = js.read(np.full(16, 2.0 * k * 1e-3))
    np.testing.assert_allclose(qd, 2.0, rtol=1e-6)


def test_tension_noise_and_bias_match_the_settings():
    prm = SensorParams(tension_noise_std=0.05, tension_bias_std=0.0, tension_hysteresis=0.0)
    ts = TensionSensors(prm, np.random.default_rng(2))
    T = np.full(32, 5.0)
    m = np.array([ts.read(T) for _ in range(N)])
    assert (m - T).std(axis=0) == pytest.approx(np.full(32, 0.05), rel=0.03)
    prm_b = SensorParams(tension_noise_std=0.0, tension_bias_std=0.2, tension_hysteresis=0.0)
    bias = np.array([TensionSensors(prm_b, np.random.default_rng(s)).read(T) - T
                     for s in range(800)])
    assert bias.std() == pytest.approx(0.2, rel=0.03)    # 25600 draws


def test_tension_hysteresis_shows_in_a_load_unload_cycle():
    # Play operator of half width h = 0.3 N: loading 1 -> 10 N reads h low, unloading reads
    # h high; at the same true 5 N the two branches differ by 2 h.
    h = 0.3
    prm = SensorParams(tension_noise_std=0.0, tension_bias_std=0.0, tension_hysteresis=h)
    ts = TensionSensors(prm, np.random.default_rng(3))
    up = np.linspace(1.0, 10.0, 901)
    load = np.array([ts.read(np.full(32, x))[0] for x in up])
    unload = np.array([ts.read(np.full(32, x))[0] for x in up[::-1]])[::-1]
    i = np.argmin(np.abs(up - 5.0))
    assert unload[i] - load[i] == pytest.approx(2 * h, abs=1e-9)
    assert load[i] == pytest.approx(5.0 - h, abs=1e-9)
    # Monotonic at a given position (seed 004 §6: the sensors "have proven to be monotonic").
    assert np.all(np.diff(load) >= 0)


def test_tension_hysteresis_in_the_simulated_hand():
    # End to end: one tendon's command ramped 1 -> 8 -> 1 N; the measured tension (default
    # hysteresis 0.2 N, noise 0.03 N) lags the true one on both branches.
    sim = Simulation(None, seed=0)
    k = 10
    cmds = np.r_[np.linspace(1, 8, 700), np.linspace(8, 1, 700)]
    for x in cmds:
        T = np.ones(32)
        T[k] = x
        sim.step(T)
    rec = sim.recording()
    sim.close()
    err = rec.tendon_tension[:, k] - rec.tendon_tension_true[:, k] - sim.tension_bias[k]
    rising, falling = err[100:650].mean(), err[800:1350].mean()
    assert rising == pytest.approx(-0.2, abs=0.02)
    assert falling == pytest.approx(+0.2, abs=0.02)


def test_mocap_noise_matches_its_settings():
    prm = SensorParams(object_position_noise_std=0.001, object_orientation_noise_std=0.01)
    mc = MotionCapture(prm, np.random.default_rng(4))
    q0 = np.array([0.5, 0.5, 0.5, 0.5])
    pos, ang = [], []
    for _ in range(N):
        p, q, _, _ = mc.read([0.1, 0.0, 0.07], q0, np.zeros(3), np.zeros(3))
        pos.append(p)
        ang.append(2 * np.arccos(min(1.0, abs(q @ q0))))
        assert abs(np.linalg.norm(q) - 1) < 1e-12
    assert (np.array(pos) - [0.1, 0, 0.07]).std(axis=0) == pytest.approx([0.001] * 3, rel=0.03)
    # The angle of a 3D Gaussian rotation vector is Maxwell distributed: RMS = sqrt(3) sigma.
    assert np.sqrt(np.mean(np.square(ang))) == pytest.approx(np.sqrt(3) * 0.01, rel=0.03)


def test_simulated_joint_noise_statistics_in_the_loop():
    # What the controller sees in the simulator: measured minus true joint angles.
    prm = SensorParams(joint_noise_std=0.001, joint_quantum=0.0)
    sim = Simulation(None, seed=5, sensors=prm)
    for _ in range(2000):
        sim.step(np.ones(32))
    rec = sim.recording()
    sim.close()
    err = rec.q - rec.q_true
    assert err.std() == pytest.approx(0.001, rel=0.03)   # 32000 draws


def test_bad_sensor_settings_are_clear_errors():
    with pytest.raises(ValueError, match="SensorParams.joint_noise_std"):
        Simulation(None, sensors=SensorParams(joint_noise_std=-1.0))
