"""One task script, two hosts (issue 14): what a task sends the controller, and where it runs.

A task (hold, slip, pinch, twiddle, torque-sense) builds its Simulation (the plant: object,
seed, mass, noise, size, the disturbances it adds) and its controller config, and states
what it commands: CLOSE (the grasp reflex) -> HOLD -> optionally MANIPULATE along a
``TaskTrajectory`` (sent as parameters) or HYBRID with per-finger roles (``RolesPlan``:
the task's role object, run beside the controller). The host runs it:

- ``InProcessHost`` (the default): the controller and the simulator stepped together in
  lock-step (Simulation.run_sequence's C++ loop, or the Python loop), as before;
- ``dexhand.bus.lcm_host.LcmHost(url)``: dexhand-daemon and `dexhand sim --lcm` as separate
  processes over LCM, on the wall clock; the task's numbers are computed from the
  simulator's recording and the daemon's GRASP_STATUS (dexhand/bus/lcm_host.py).

Either returns (recording, run): the recording's arrays carry the plant's truth and the
controller's ``status_*`` columns; run has ``t_hold``, ``t_manipulate``, ``base``,
``events`` and ``reference`` (report.SequenceRun). The tasks' analyses read only those,
so the same analysis code scores both runs.

Select the host for the tasks of a block of code with ``using_host(host)``, or with
`dexhand run <task> --lcm URL` (task_cli).

Why the trajectory goes as parameters, not as a stream of set points: the controller
needs a reference every tick (1 kHz) with its twist and acceleration; streamed from a
Python script over UDP it would arrive in bursts after the machine's 10-140 ms stalls, and
the reference would jump by that much. Sent once, the daemon samples the same C++
trajectory the in-process loop samples (sim/object_trajectory.hpp), on the hand states'
clock, from the pose it holds when the task arrives (sim::manipulation_base, as
GraspSequence), so the two hosts follow one reference.
"""

from __future__ import annotations

import contextlib
import dataclasses

import numpy as np


@dataclasses.dataclass(frozen=True)
class TaskTrajectory:
    """MANIPULATE's object trajectory as parameters (task_command_t.TRAJECTORY_*):

    - ``there_and_back``: ``amplitude`` m along ``vector``, out and back in ``period`` s,
      ``dwell`` s at the far end, ``cycles`` times (dexhand.sim.MinJerkThereAndBack);
    - ``turn_back_and_forth``: ``amplitude`` rad about the axis ``vector`` through ``point``
      (palm frame), 0 -> +a -> 0 -> -a -> 0 per ``period`` s (dexhand.sim.TurnBackAndForth);
    - ``steps``: through ``levels`` (m) along ``vector``, each in ``period`` s (minimum
      jerk) then held ``dwell`` s (dexhand.sim.SteppedLevels).
    """

    kind: str
    vector: tuple
    amplitude: float = 0.0
    period: float = 1.0
    cycles: int = 1
    dwell: float = 0.0
    point: tuple = (0.0, 0.0, 0.0)
    levels: tuple = ()

    @staticmethod
    def there_and_back(direction, depth: float, period: float, cycles: int, dwell: float = 0.0):
        return TaskTrajectory("there_and_back", tuple(float(x) for x in direction), float(depth),
                              float(period), int(cycles), float(dwell))

    @staticmethod
    def turn_back_and_forth(axis, amplitude_rad: float, pivot, period: float, cycles: int):
        return TaskTrajectory("turn_back_and_forth", tuple(float(x) for x in axis),
                              float(amplitude_rad), float(period), int(cycles),
                              point=tuple(float(x) for x in pivot))

    @staticmethod
    def steps(direction, levels, step_time: float, dwell: float):
        return TaskTrajectory("steps", tuple(float(x) for x in direction), period=float(step_time),
                              dwell=float(dwell), levels=tuple(float(x) for x in levels))

    def cpp(self):
        """The C++ trajectory the lock-step loop runs and the daemon builds from TASK_COMMAND
        (dexhand.sim.MinJerkThereAndBack, TurnBackAndForth, SteppedLevels)."""
        import dexhand.sim

        if self.kind == "there_and_back":
            return dexhand.sim.MinJerkThereAndBack(np.array(self.vector), self.amplitude, self.period,
                                                   self.cycles, self.dwell)
        if self.kind == "turn_back_and_forth":
            return dexhand.sim.TurnBackAndForth(np.array(self.vector), self.amplitude,
                                                np.array(self.point), self.period, self.cycles)
        if self.kind == "steps":
            return dexhand.sim.SteppedLevels(np.array(self.vector), list(self.levels), self.period,
                                             self.dwell)
        raise ValueError(f"TaskTrajectory: unknown kind {self.kind!r}")

    def sampler(self):
        """``f(s, base) -> (pose 4x4, twist 6, accel 6)``: the C++ trajectory's sample (the
        same bits as the C++ loop and the daemon)."""
        return self.cpp().sample

    def lcm_fields(self) -> dict:
        """The trajectory's fields of task_command_t (dexhand.bus.task_client.make_task)."""
        return {"kind": self.kind, "vector": self.vector, "point": self.point,
                "amplitude": self.amplitude, "period": self.period, "cycles": self.cycles,
                "dwell": self.dwell, "levels": self.levels}


@dataclasses.dataclass(frozen=True)
class RolesPlan:
    """HYBRID with explicit per-finger roles (seed 004 sec. 5): the twiddle's roles
    (twiddle_roles.RolePlan ``plan`` about ``axis``), the angle ``amplitude`` rad times
    ``profile(s)[0]`` (s since the roles began). The role object (``make``: a
    twiddle_roles.TwiddleRoles on any controller that has status(), set_mode and
    set_finger_task) is the same on both hosts: in-process it drives the GraspController
    every tick of the Python loop (``task``: twiddle_roles.RolesTwiddleTask), over LCM it
    runs in the host's process on the simulator's states and its finger tasks go to the
    daemon as HYBRID TASK_COMMANDs (bus/lcm_host.py drive_roles)."""

    plan: object
    axis: tuple
    amplitude: float
    profile: object

    def make(self, controller, hand, dt: float):
        from .twiddle_roles import TwiddleRoles

        return TwiddleRoles(controller, hand, self.plan, self.axis, dt)

    def angle(self, s: float) -> float:
        """The reference angle (rad) at s s since the roles began."""
        return self.amplitude * self.profile(s)[0]

    def task(self, controller, hand, dt: float):
        from .twiddle_roles import RolesTwiddleTask

        return RolesTwiddleTask(controller, hand, self.plan, self.axis, self.amplitude,
                                self.profile, dt=dt)


class InProcessHost:
    """The controller and the simulator in one process, lock-step (report.py, manipulate.py)."""

    name = "in-process"

    def run_hold(self, sim, ctrl, duration: float, progress: bool = False):
        from .grasp_task import GraspTask
        from .report import run_sequence_task, use_lock_step

        if use_lock_step(sim):
            return run_sequence_task(sim, ctrl, duration, progress)
        task = GraspTask(ctrl)
        return sim.run(task, duration=duration, progress=progress), task

    def run_trajectory(self, sim, ctrl, trajectory: TaskTrajectory, duration: float,
                       progress: bool = False):
        from .manipulate import run_trajectory_task

        return run_trajectory_task(sim, ctrl, trajectory.sampler(), trajectory.cpp(), duration,
                                   progress)

    def run_placed(self, sim, ctrl, placer, duration: float, close_timeout: float,
                   progress: bool = False):
        """CLOSE -> HOLD from an open hand, the object held by ``placer`` (sim/placer.py)
        until HOLD begins, the Python loop (grasp_reflex.OpenHandGrasp). Returns
        (recording, task: t_hold, closed_by_threshold, t_release)."""
        from .grasp_reflex import OpenHandGrasp

        task = OpenHandGrasp(ctrl, placer, close_timeout)
        return sim.run(task, duration=duration, progress=progress), task

    def run_roles(self, sim, ctrl, roles: RolesPlan, duration: float, progress: bool = False):
        """CLOSE -> HOLD -> HYBRID with the roles, the Python per-tick loop."""
        task = roles.task(ctrl, sim.hand, sim.dt)
        return sim.run(task, duration=duration, progress=progress), task


_HOST = [None]


def current_host():
    """The host the tasks run on now (InProcessHost unless using_host set another)."""
    return _HOST[0] if _HOST[0] is not None else InProcessHost()


@contextlib.contextmanager
def using_host(host):
    """Run the tasks of the block on ``host`` (e.g. dexhand.bus.lcm_host.LcmHost(url))."""
    old = _HOST[0]
    _HOST[0] = host
    try:
        yield host
    finally:
        _HOST[0] = old
