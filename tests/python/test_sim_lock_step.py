"""The C++ lock-step loop (dexhand.sim.LockStepLoop via Simulation.run_sequence): physics, plant,
controller, the task's reference and disturbances with no Python per tick. The reference is
the Python loop (Simulation.run with dexhand.tasks.GraspTask / ObjectTrajectoryTask, the path
the tasks take): the same seed and inputs must give the same recording bit for bit, however
the C++ run is cut into calls; the C++ trajectories equal the tasks' numpy ones."""

from __future__ import annotations

import numpy as np
import pytest

import dexhand
from dexhand.sim import Piecewise, Pulse, Ramp, Simulation, Step
from dexhand.sim import pybullet_plugin as pp
from dexhand.tasks import GraspTask
from dexhand.tasks.manipulate import ObjectTrajectoryTask, there_and_back
from dexhand.tasks.twiddle import back_and_forth

TIMINGS = {"status_stage_us", "status_compute_us", "status_qp_solve_time_us"}


def _controller(sim) -> dexhand.GraspController:
    cfg = dexhand.ControllerConfig()
    cfg.object = "block"
    cfg.gravity = sim.gravity_palm
    cfg.qp_time_limit_us = 0.0  # runs compared bit for bit: no wall-clock bound on a solve
    return dexhand.GraspController(sim.hand, cfg)


def _assert_same(a, b):
    assert a.keys() == b.keys()
    for k in a:
        if k not in TIMINGS:
            np.testing.assert_array_equal(a[k], b[k], err_msg=k)


def _sim(**kw):
    sim = Simulation("block", seed=3, **kw)
    if sim.lock_step_available() is not None:
        sim.close()
        pytest.skip(f"the C++ loop is unavailable here: {sim.lock_step_available()}")
    return sim


def _disturb(sim):
    sim.add_disturbance(Pulse(force=(0.0, 0.3, -0.5), start=0.25, duration=0.1))
    sim.add_disturbance(Piecewise(torque=(0.0, 0.0, 0.004), times=(0.3, 0.4, 0.5), values=(0.0, 1.0, -0.5)))


def test_hold_in_cpp_is_the_python_loop_bit_for_bit_with_disturbances_and_substeps():
    recs, holds = [], []
    for cpp in (False, True):
        sim = _sim(substeps=2)
        _disturb(sim)
        ctrl = _controller(sim)
        if cpp:
            rec = sim.run_sequence(ctrl, 0.6)
            holds.append(sim.sequence.t_hold)
        else:
            task = GraspTask(ctrl)
            rec = sim.run(task, 0.6)
            holds.append(task.t_hold)
        recs.append(rec.arrays)
        sim.close()
    _assert_same(*recs)
    assert holds[0] == holds[1] is not None
    # the comparison covers a grasp the disturbance moved
    assert np.ptp(recs[0]["object_position_true"][:, 1]) > 1e-4


def test_any_cut_into_calls_gives_the_same_run():
    runs = []
    for per_call in (None, 1, 7):
        sim = _sim()
        _disturb(sim)
        ctrl = _controller(sim)
        runs.append(sim.run_sequence(ctrl, 0.4, ticks_per_call=per_call).arrays)
        sim.close()
    _assert_same(runs[0], runs[1])
    _assert_same(runs[0], runs[2])


def test_a_timed_run_is_the_untimed_run_and_its_parts_add_up():
    # The benchmark's timing (scripts/bench_sim.py) reads the thread's CPU clock between the
    # parts of a tick; nothing in the loop reads it back, so the run is the untimed one bit
    # for bit. The parts (each less one measured clock read) sum to the ticks' total: the
    # split is a partition, by construction of LoopTiming.
    runs, timing = [], None
    for timed in (False, True):
        sim = _sim()
        _disturb(sim)
        runs.append(sim.run_sequence(_controller(sim), 0.3, timed=timed).arrays)
        if timed:
            timing = dict(sim.lock_step.timing)
        sim.close()
    _assert_same(*runs)
    assert timing["ticks"] == 300 and timing["clock_read_s"] > 0.0
    parts = ("queries_s", "sensors_s", "controller_s", "status_s", "reference_s", "actuate_s", "physics_s")
    assert sum(timing[k] for k in parts) == pytest.approx(timing["total_s"], rel=1e-9, abs=1e-12)
    assert timing["sense_s"] == pytest.approx(timing["queries_s"] + timing["sensors_s"], rel=1e-9, abs=1e-12)


def test_a_run_goes_on_across_calls_and_noise_blocks():
    sim = _sim()
    ctrl = _controller(sim)
    sim.NOISE_BLOCK = 150  # refills inside the run
    whole = sim.run_sequence(ctrl, 0.5).arrays
    sim.close()
    sim = _sim()
    sim.NOISE_BLOCK = 150
    ctrl = _controller(sim)
    sim.run_sequence(ctrl, 0.2)
    parts = sim.run_sequence(ctrl, 0.3, sequence=sim.sequence).arrays
    sim.close()
    _assert_same(whole, parts)


def test_the_cpp_trajectories_are_the_tasks_numpy_ones():
    pinch = dexhand.sim.MinJerkThereAndBack((0.0, 0.0, -1.0), 0.01, 2.0, 2, 0.3)
    twiddle = dexhand.sim.TurnBackAndForth((1.0, 0.0, 0.0), np.radians(10.0), (0.08, 0.0, 0.07), 4.0, 2)
    for s in np.linspace(-0.1, 10.0, 2003):
        assert pinch.profile(s) == there_and_back(s, 2.0, 2, 0.3)
        np.testing.assert_allclose(twiddle.profile(s), back_and_forth(s, 4.0, 2), rtol=0, atol=1e-15)
    # the pose from a base, against the pinch task's own composition
    base = np.eye(4)
    base[:3, 3] = (0.085, -0.0135, 0.075)
    pose, twist, accel = pinch.sample(0.7, base)
    u, du, ddu = there_and_back(0.7, 2.0, 2, 0.3)
    np.testing.assert_array_equal(pose[:3, 3], base[:3, 3] + 0.01 * u * np.array([0.0, 0.0, -1.0]))
    np.testing.assert_array_equal(twist[:3], 0.01 * du * np.array([0.0, 0.0, -1.0]))


def test_pinch_in_cpp_follows_the_python_task():
    dt, depth, period = 1e-3, 0.005, 0.4

    def trajectory(s, base):
        u, du, ddu = there_and_back(s, period, 1)
        pose = base.copy()
        d = np.array([0.0, 0.0, -1.0])
        pose[:3, 3] = base[:3, 3] + depth * u * d
        return pose, np.concatenate([depth * du * d, np.zeros(3)]), np.concatenate([depth * ddu * d, np.zeros(3)])

    recs, seqs = [], []
    for cpp in (False, True):
        sim = _sim()
        ctrl = _controller(sim)
        if cpp:
            traj = dexhand.sim.MinJerkThereAndBack((0.0, 0.0, -1.0), depth, period, 1)
            rec = sim.run_sequence(ctrl, 1.3, trajectory=traj, hold_before_then=0.3)
            seqs.append((sim.sequence.t_hold, sim.sequence.t_manipulate, sim.sequence.base))
        else:
            task = ObjectTrajectoryTask(ctrl, trajectory, hold_before_then=0.3, dt=dt)
            rec = sim.run(task, 1.3)
            seqs.append((task.t_hold, task.t_manipulate, task.base))
        recs.append(rec.arrays)
        sim.close()
    (h0, m0, b0), (h1, m1, b1) = seqs
    assert h0 == h1 and m0 == m1 is not None
    # Both start from dexhand.sim.manipulation_base; the numpy trajectory here is the C++
    # one's operations in their order (test above), so the runs are the same bits.
    np.testing.assert_array_equal(b0, b1)
    a, b = recs
    assert np.ptp(a["object_position_true"][:, 2]) > 2e-3  # it moved
    _assert_same(a, b)


def test_without_the_fast_path_the_sequence_runs_in_python_with_a_warning():
    sim = _sim()
    _disturb(sim)
    ctrl = _controller(sim)
    ref = sim.run_sequence(ctrl, 0.3).arrays
    sim.close()
    sim = Simulation("block", seed=3, pybullet_capi=False)
    _disturb(sim)
    ctrl = _controller(sim)
    with pytest.warns(pp.FastPathWarning, match="the C\\+\\+ loop cannot run"):
        rec = sim.run_sequence(ctrl, 0.3).arrays
    sim.close()
    _assert_same(ref, rec)


def test_bad_wrench_profiles_are_refused_by_name():
    with pytest.raises(ValueError, match=r"unknown wrench profile kind 'sine' \(allowed: 'step', 'ramp', 'pulse', 'piecewise'"):
        dexhand.sim.WrenchProfile("sine", np.zeros(3), np.zeros(3))
    with pytest.raises(ValueError, match="a ramp or a pulse needs duration > 0"):
        dexhand.sim.WrenchProfile("ramp", np.ones(3), np.zeros(3), 0.0, 0.0)
    with pytest.raises(ValueError, match="piecewise times must increase"):
        dexhand.sim.WrenchProfile("piecewise", np.ones(3), np.zeros(3), times=[0.0, 0.0], values=[1.0, 2.0])
    for d in (Step(force=(1, 0, 0), start=0.2), Ramp(force=(0, 1, 0), start=0.1, duration=0.3),
              Pulse(torque=(0, 0, 1), start=0.1, duration=0.05),
              Piecewise(force=(1, 0, 0), times=(0.1, 0.2, 0.4), values=(0.0, 1.0, -2.0))):
        w = d.wrench_profile()
        for t in np.linspace(0.0, 0.6, 121):
            assert w.scale(t) == d.scale(t)
