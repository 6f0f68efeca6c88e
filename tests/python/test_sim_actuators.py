"""Tendon actuators: pneumatic lag and saturation; bad commands (NaN, negative, too
large, wrong size) clamped or rejected and counted, never applied."""

from __future__ import annotations

import numpy as np
import pytest

import dexhand
from dexhand.sim import ActuatorParams, GripController, Simulation
from plant_reference import ElastoPlasticFriction, TendonActuators


def test_first_order_lag_reaches_63_percent_after_one_time_constant(hand):
    a = TendonActuators(hand, ActuatorParams(time_constant=0.01, max_rate=np.inf))
    a.command(np.full(32, 11.0))
    for _ in range(10):                      # 10 ms = one time constant
        T = a.update(1e-3)
    # 1 + 10 (1 - e^-1): exact for the discrete exponential step.
    np.testing.assert_allclose(T, 1.0 + 10.0 * (1 - np.exp(-1.0)), rtol=1e-12)


def test_slew_limit_and_saturation(hand):
    a = TendonActuators(hand, ActuatorParams(time_constant=0.0, max_rate=2000.0))
    a.command(np.full(32, 50.0))
    np.testing.assert_allclose(a.update(1e-3), 1.0 + 2.0)    # 2000 N/s x 1 ms
    for _ in range(100):
        a.update(1e-3)
    np.testing.assert_allclose(a.tension, 50.0)                 # T_max (tendons.yaml)


def test_nan_negative_and_too_large_commands_are_clamped_counted_never_applied(hand):
    a = TendonActuators(hand, ActuatorParams(time_constant=0.0, max_rate=np.inf))
    good = np.full(32, 5.0)
    a.command(good)
    a.update(1e-3)
    bad = good.copy()
    bad[0], bad[1], bad[2], bad[3] = np.nan, -3.0, 80.0, np.inf
    applied = a.command(bad)
    assert applied[0] == 5.0            # NaN: the previous command kept
    assert applied[1] == 0.0            # negative: clamped to 0
    assert applied[2] == 50.0           # above T_max: clamped
    assert applied[3] == 5.0            # inf is not finite: previous kept
    assert np.all(np.isfinite(a.update(1e-3)))
    c = a.counters
    assert (c.nonfinite, c.negative, c.above_max, c.rejected_commands) == (2, 1, 1, 1)
    assert list(np.flatnonzero(c.per_tendon)) == [0, 1, 2, 3]


def test_wrong_size_command_is_a_clear_error(hand):
    a = TendonActuators(hand)
    with pytest.raises(ValueError, match=r"shape \(32,\), got \(16,\)"):
        a.command(np.ones(16))


def test_bad_commands_in_the_loop_never_reach_the_hand():
    # A controller that sends NaN on every tendon every other tick: the true tensions
    # stay finite, the grip still holds the block, and every bad entry is counted.
    sim = Simulation("block", seed=0)
    inner = GripController(sim.hand, sim.placement, grip=4.0, object_mass=sim.object_mass,
                           gravity_palm=sim.gravity_palm)

    class Flaky:
        def step(self, hs, os_, t):
            cmd = inner.step(hs, os_, t)
            if hs.seq % 2:
                cmd.tension = np.full(32, np.nan)
            return cmd

    rec = sim.run(Flaky(), 0.5)
    sim.close()
    assert np.all(np.isfinite(rec.tendon_tension_true))
    assert rec.command_rejected[-1] == 32 * 250
    assert np.isnan(rec.tension_command[1]).all() and np.isfinite(rec.tension_applied).all()
    assert rec.object_position_true[0, 2] - rec.object_position_true[-1, 2] < 0.005
    assert rec.meta["rejected"]["nonfinite"] == 32 * 250


def test_a_controller_without_step_is_a_clear_error():
    with Simulation(None) as sim:
        with pytest.raises(TypeError, match="step\\(hand_state, object_state, t\\)"):
            sim.run(object(), 0.01)


def test_bad_actuator_settings_are_clear_errors(hand):
    with pytest.raises(ValueError, match="ActuatorParams.time_constant"):
        TendonActuators(hand, ActuatorParams(time_constant=-1.0))


def test_commands_can_be_hand_commands_arrays_or_none():
    with Simulation(None) as sim:
        cmd = dexhand.HandCommand()
        cmd.tension = np.full(32, 3.0)
        cmd.state_seq = 0
        sim.step(cmd)
        sim.step(np.full(32, 4.0))
        sim.step(None)
        rec = sim.recording()
    np.testing.assert_allclose(rec.tension_applied[:, 0], [3.0, 4.0, 4.0])
    assert rec.mode[0] == 0 and rec.mode[1] == -1
    assert sim.stale_commands == 0


def test_elasto_plastic_friction_sticks_below_its_bound_and_slides_at_it():
    # One joint, I = 1e-5 kg m^2, integrated here with the explicit step Bullet uses
    # (semi-implicit Euler). Load 0.5 F: it sticks, deflected by load / k, at rest.
    # Load 2 F: it slides against the Coulomb bound plus the viscous part -c qd, so it
    # reaches the terminal velocity (load - F) / c (20 rad/s here, time constant I / c = 20 ms).
    I, dt, F = 1e-5, 1e-3, 0.01
    for load, sticks in ((0.5 * F, True), (2.0 * F, False)):
        fr = ElastoPlasticFriction(np.array([1.0 / I]), dt)
        q = qd = 0.0
        for _ in range(2000):
            tau = load + fr.torque(np.array([qd]), np.array([F]))[0]
            qd += tau / I * dt
            q += qd * dt
        if sticks:
            assert q == pytest.approx(load / fr.k[0], rel=1e-3) and abs(qd) < 1e-9
        else:
            assert qd == pytest.approx((load - F) / fr.c[0], rel=1e-6)
            assert q > 100 * F / fr.k[0]                         # far beyond presliding


def test_bad_friction_model_is_a_clear_error(hand):
    with pytest.raises(ValueError, match="friction_model must be 'explicit' or 'implicit'"):
        TendonActuators(hand, ActuatorParams(friction_model="magic"))
