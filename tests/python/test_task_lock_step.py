"""The tasks in the C++ lock-step loop (report.TASK_LOOP = "auto", Simulation.run_sequence)
against the same tasks in the Python per-tick loop (TASK_LOOP = "python", the path every
task took before). The reference is the Python loop: hold, slip and torque-sense (one
GraspSequence, disturbances as WrenchProfiles), pinch, stepped pinch and twiddle (the Python
task samples the C++ trajectory from dexhand.sim.manipulation_base's pose) must give the same recording
bit for bit and the same summary."""

from __future__ import annotations

import numpy as np
import pytest

from dexhand.sim import Simulation
from dexhand.tasks import report
from dexhand.tasks.hold import hold_summary, run_hold
from dexhand.tasks.pinch import pinch_summary, run_pinch
from dexhand.tasks.slip import run_slip
from dexhand.tasks.torque_sense import run_torque_sense
from dexhand.tasks.twiddle import run_twiddle, twiddle_summary

# Wall-clock measures: the only things allowed to differ between the loops.
TIMINGS = {"status_stage_us", "status_compute_us", "status_qp_solve_time_us"}
TIMED_KEYS = {"real_time_factor", "compute_us_p50", "compute_us_p99", "tick_compute_us_p50",
              "tick_compute_us_p99"}


@pytest.fixture(autouse=True)
def _loop_restored():
    yield
    report.TASK_LOOP = "auto"


def _need_cpp_loop():
    sim = Simulation("block", seed=0)
    why = sim.lock_step_available()
    sim.close()
    if why is not None:
        pytest.skip(f"the C++ loop is unavailable here: {why}")


def _both(run, loop="auto"):
    """run() in the Python loop, then in the C++ loop (TASK_LOOP = loop; checked to be taken)."""
    _need_cpp_loop()
    report.TASK_LOOP = "python"
    ref = run()
    report.TASK_LOOP = loop
    calls = []
    orig = Simulation.run_sequence

    def counted(self, *a, **kw):
        calls.append(1)
        return orig(self, *a, **kw)

    Simulation.run_sequence = counted
    try:
        cpp = run()
    finally:
        Simulation.run_sequence = orig
    assert calls, "the task did not take the C++ loop"
    return ref, cpp


def _same_recording(a, b):
    assert a.keys() == b.keys()
    for k in a:
        if k not in TIMINGS:
            np.testing.assert_array_equal(a[k], b[k], err_msg=k)


def _untimed_lines(result):
    # Drop the wall-clock parts of the printed lines (real-time factor, compute times).
    import re

    return [re.sub(r"[0-9.]+x real time", "x real time", line) for line in result.lines()
            if "controller step()" not in line]


def _same_fields(ref, cpp):
    import dataclasses

    for f in dataclasses.fields(ref):
        if f.name in TIMED_KEYS or f.name == "recording":
            continue
        a, b = getattr(ref, f.name), getattr(cpp, f.name)
        if isinstance(a, np.ndarray):
            np.testing.assert_array_equal(a, b, err_msg=f.name)
        else:
            assert a == b, f.name


def test_hold_in_the_cpp_loop_is_the_python_loop_bit_for_bit(capsys):
    # progress=True cuts the C++ run into tenths: still the same run.
    ref, cpp = _both(lambda: run_hold(duration=1.6, pull_force=2.0, pull_start=0.7,
                                      pull_duration=0.5, progress=True))
    assert "C++ loop" in capsys.readouterr().err
    _same_recording(ref.recording.arrays, cpp.recording.arrays)
    _same_fields(ref, cpp)
    assert ref.slip_events and ref.slip_events == cpp.slip_events  # the pull fired the reflex
    s_ref, s_cpp = hold_summary(ref, 0), hold_summary(cpp, 0)
    assert {k: v for k, v in s_ref.items() if k not in TIMED_KEYS} == \
        {k: v for k, v in s_cpp.items() if k not in TIMED_KEYS}


def test_slip_and_torque_sense_in_the_cpp_loop_are_the_python_loop_bit_for_bit():
    for run in (lambda: run_slip(duration=1.5, ramp=0.6),
                lambda: run_torque_sense(trials=2)):
        ref, cpp = _both(run)
        _same_recording(ref.recording.arrays, cpp.recording.arrays)
        _same_fields(ref, cpp)
        assert _untimed_lines(ref) == _untimed_lines(cpp)


@pytest.mark.parametrize("task", ["pinch", "twiddle"])
def test_pinch_and_twiddle_in_the_cpp_loop_are_the_python_loop_bit_for_bit(task):
    # The default loop ("auto") takes them: both loops start from manipulation_base's pose
    # and sample the one C++ trajectory. Before that (a numpy base and trajectory in the
    # Python task) a default run differed by 4.6 um (pinch) and 9.8 um (twiddle), and an
    # 8 mm pinch in 1.2 s printed 1 QP failure against 0: that run is the pinch case here.
    if task == "pinch":
        run = lambda: run_pinch(depth=0.008, period=1.2, settle=0.3)  # noqa: E731
        summary = pinch_summary
    else:
        run = lambda: run_twiddle(angle=8.0, period=2.0, settle=0.3)  # noqa: E731
        summary = twiddle_summary
    ref, cpp = _both(run)
    a, b = ref.recording.arrays, cpp.recording.arrays
    assert np.ptp(a["object_position_true"], axis=0).max() > 1e-3  # it moved
    assert ref.t_manipulate is not None and ref.t_manipulate < a["t"][-1] - 1.0  # MANIPULATE ran
    _same_recording(a, b)
    _same_fields(ref, cpp)
    assert _untimed_lines(ref) == _untimed_lines(cpp)
    s_ref, s_cpp = summary(ref, 0), summary(cpp, 0)
    assert {k: v for k, v in s_ref.items() if k not in TIMED_KEYS} == \
        {k: v for k, v in s_cpp.items() if k not in TIMED_KEYS}


def test_pinch_and_twiddle_take_the_cpp_loop_by_default():
    _need_cpp_loop()
    calls = []
    orig = Simulation.run_sequence

    def counted(self, *a, **kw):
        calls.append(kw.get("trajectory"))
        return orig(self, *a, **kw)

    Simulation.run_sequence = counted
    try:
        run_pinch(depth=0.004, period=0.6, settle=0.1)
        run_twiddle(angle=4.0, period=0.8, settle=0.1)
        run_pinch(steps=(0.003, 0.0), step_time=0.3, step_dwell=0.1, settle=0.1)
    finally:
        Simulation.run_sequence = orig
    assert [type(c).__name__ for c in calls] == ["MinJerkThereAndBack", "TurnBackAndForth", "SteppedLevels"]


def test_the_stepped_pinch_in_the_cpp_loop_is_the_python_loop_bit_for_bit():
    # dexhand.sim.SteppedLevels: the C++ loop runs it, the Python task samples it. Before it
    # was bound (a numpy profile, the Python loop only) the stepped pinch ran at 0.37x real
    # time on `dexhand run pinch --steps 0.01,0.02,0.03,0.02,0.01,0` (load 7.5 on 2 cores).
    steps = (0.004, 0.008, 0.0)
    ref, cpp = _both(lambda: run_pinch(steps=steps, step_time=0.3, step_dwell=0.1, settle=0.2))
    a, b = ref.recording.arrays, cpp.recording.arrays
    assert ref.levels_m == steps and len(ref.reached_levels_m) == 3
    assert max(ref.reached_levels_m) > 0.004  # it moved through the levels
    _same_recording(a, b)
    _same_fields(ref, cpp)
    assert _untimed_lines(ref) == _untimed_lines(cpp)
    s_ref, s_cpp = pinch_summary(ref, 0), pinch_summary(cpp, 0)
    assert s_ref["levels_m"] and s_ref["steps_m"] == "0.004,0.008,0"
    assert {k: v for k, v in s_ref.items() if k not in TIMED_KEYS} == \
        {k: v for k, v in s_cpp.items() if k not in TIMED_KEYS}


def test_a_bad_task_loop_is_refused_by_name():
    report.TASK_LOOP = "cuda"
    with pytest.raises(ValueError, match="TASK_LOOP must be 'auto', 'cpp' or 'python'"):
        run_hold(duration=0.1)
