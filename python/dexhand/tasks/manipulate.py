"""MANIPULATE on top of the grasp: a reference trajectory for the grasped object.

``ObjectTrajectoryTask`` is a GraspTask whose ``then`` switches the controller to
MANIPULATE and, every tick, sends the desired object pose, twist [v; w] and acceleration
from a trajectory ``f(s, base) -> (pose 4x4, twist6, accel6)`` (s: seconds since
MANIPULATE began; base: the 4x4 pose the controller was holding when it began). The
reference sent at tick t is the trajectory at t + dt: the controller uses it at its next
step (GraspTask calls ``then`` after ``step``).

Shared by the pinch (seed 004 sec. 4) and twiddle (sec. 5) tasks.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

import dexhand
from dexhand.sim.world import quat_to_matrix as quat_xyzw_to_matrix

from .grasp_task import GraspTask

Trajectory = Callable[[float, np.ndarray], tuple[np.ndarray, np.ndarray, np.ndarray]]


def manipulation_config() -> dexhand.ControllerConfig:
    """The controller config the pinch and twiddle tasks use by default.

    The object law's gains are accelerations (the wrench is M_obj a), so their effect
    scales with the object's mass and inertia. For the block (0.14 kg, principal inertias
    0.5 to 2.4e-4 kg m^2) the defaults (kp 100 1/s^2, |a| <= 20 m/s^2 and rad/s^2) give at
    most ~5 mN m of corrective torque: during a 1 cm pinch the block tips about palm y
    (the seed's "if they lose synchronicity, the block becomes unstable, rotating") and
    drops. Measured: default -> dropped; these gains -> held, RMS 0.4 mm (see
    tests/python/test_tasks_pinch.py).

    qp_time_limit_us stays at the real-time default (200 us of wall clock) here: on a
    loaded machine a run can differ from the next one where that limit cuts a solve
    short (small amplitudes are unaffected; a +-20 deg twiddle is). run_pinch and
    run_twiddle set it to 0 for their lock-step runs (report.lock_step_config) unless
    given a config.
    """
    cfg = dexhand.ControllerConfig()
    # These gains were tuned without the object-level rotational stiffness; with both the
    # card pinch drops and the twiddle overshoots, so it is off here.
    cfg.object_rotation_stiffness = cfg.object_rotation_damping = 0.0
    cfg.kp_position, cfg.kv_position = 10000.0, 200.0
    cfg.kp_rotation, cfg.kv_rotation = 10000.0, 200.0
    cfg.max_object_acceleration = 1000.0
    return cfg


def min_jerk(tau: float) -> tuple[float, float, float]:
    """Minimum-jerk 0 -> 1 on tau in [0, 1]: s, ds/dtau, d2s/dtau2 (zero rate and
    acceleration at both ends)."""
    if tau <= 0.0:
        return 0.0, 0.0, 0.0
    if tau >= 1.0:
        return 1.0, 0.0, 0.0
    s = tau ** 3 * (10 - 15 * tau + 6 * tau * tau)
    ds = 30 * tau * tau * (1 - tau) ** 2
    dds = 60 * tau * (1 - tau) * (1 - 2 * tau)
    return s, ds, dds


def there_and_back(s: float, period: float, cycles: int, dwell: float = 0.0
                   ) -> tuple[float, float, float]:
    """Profile u(s) in [0, 1] with its first and second time derivatives: out in
    period/2 (minimum jerk), ``dwell`` s at 1, back in period/2, ``cycles`` times; 0 after."""
    half = 0.5 * period
    cycle = period + dwell
    if s < 0.0 or s >= cycles * cycle:
        return 0.0, 0.0, 0.0
    r = s % cycle
    if r < half:
        u, du, ddu = min_jerk(r / half)
        return u, du / half, ddu / half ** 2
    if r < half + dwell:
        return 1.0, 0.0, 0.0
    u, du, ddu = min_jerk((r - half - dwell) / half)
    return 1.0 - u, -du / half, -ddu / half ** 2


class AxisRotation:
    """Rodrigues about a fixed unit axis: R(angle) = 1 + sin(angle) K + (1 - cos(angle)) K^2,
    K = [axis]x computed once (a per-tick trajectory calls it every millisecond)."""

    def __init__(self, axis):
        a = np.asarray(axis, dtype=float)
        a = a / np.linalg.norm(a)
        self.K = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
        self.K2 = self.K @ self.K
        self._eye = np.eye(3)

    def __call__(self, angle: float) -> np.ndarray:
        return self._eye + math.sin(angle) * self.K + (1.0 - math.cos(angle)) * self.K2


def rotation_about(axis: np.ndarray, angle: float) -> np.ndarray:
    """The 3x3 rotation by ``angle`` about the unit ``axis``."""
    return AxisRotation(axis)(angle)


def quat_to_matrix(q_wxyz) -> np.ndarray:
    """Rotation matrices (..., 3, 3) of quaternions (..., 4) in dexhand's w, x, y, z order."""
    q = np.asarray(q_wxyz, dtype=float)
    return quat_xyzw_to_matrix(np.concatenate([q[..., 1:], q[..., :1]], axis=-1))


def rotation_vector(R: np.ndarray) -> np.ndarray:
    """Log map (..., 3) of rotation matrices (..., 3, 3): axis * angle, angle in [0, pi)."""
    R = np.asarray(R, dtype=float)
    c = np.clip(0.5 * (np.trace(R, axis1=-2, axis2=-1) - 1.0), -1.0, 1.0)
    th = np.arccos(c)
    v = np.stack([R[..., 2, 1] - R[..., 1, 2], R[..., 0, 2] - R[..., 2, 0], R[..., 1, 0] - R[..., 0, 1]], axis=-1)
    small = th < 1e-9
    scale = np.where(small, 0.5, th / (2 * np.sin(np.where(small, 1.0, th))))
    return scale[..., None] * v


#: s held in HOLD before MANIPULATE begins (ObjectTrajectoryTask's and GraspSequence's default).
HOLD_BEFORE_MANIPULATE = 0.5


class ObjectTrajectoryTask(GraspTask):
    """CLOSE -> HOLD -> MANIPULATE along ``trajectory`` (see the module docstring)."""

    def __init__(self, controller: dexhand.GraspController, trajectory: Trajectory,
                 hold_before_then: float = HOLD_BEFORE_MANIPULATE, dt: float = 1e-3, **kw):
        super().__init__(controller, then=self._then, hold_before_then=hold_before_then, **kw)
        self.trajectory = trajectory
        self.dt = dt
        self.t_manipulate: float | None = None
        self.base: np.ndarray | None = None     # 4x4 pose the trajectory starts from
        self._last_object: dexhand.ObjectState | None = None
        self.reference: list[tuple[float, np.ndarray]] = []  # (time used, 4x4 pose)

    def step(self, hand_state, object_state, t: float):
        self._last_object = object_state
        return super().step(hand_state, object_state, t)

    def _then(self, task: GraspTask, t: float) -> None:
        if self.t_manipulate is None:
            # Start from the pose HOLD was regulating to (status errors are desired -
            # measured), so the reference does not jump when MANIPULATE begins.
            # Composed in C++ (dexhand.sim.manipulation_base), the one GraspSequence uses:
            # the C++ loop starts from the same bits.
            self.base = dexhand.sim.manipulation_base(self.controller.status(), self._last_object)
            self.t_manipulate = t
            self.controller.set_mode(dexhand.Mode.MANIPULATE)
        s = t + self.dt - self.t_manipulate
        pose, twist, accel = self.trajectory(s, self.base)
        self.controller.set_object_reference(pose, twist, accel)
        self.reference.append((t + self.dt, pose))


def run_trajectory_task(sim, ctrl: dexhand.GraspController, trajectory: Trajectory,
                        cpp_trajectory: dexhand.sim.ObjectTrajectory | None, duration: float,
                        progress: bool = False, spec=None):
    """Drive ``ctrl`` CLOSE -> HOLD -> MANIPULATE along ``trajectory`` for ``duration`` s:
    in the C++ lock-step loop with ``cpp_trajectory`` (dexhand.sim.MinJerkThereAndBack,
    TurnBackAndForth, SteppedLevels) where report.use_lock_step(sim), else (or when
    ``cpp_trajectory`` is None: no C++ twin) through an ObjectTrajectoryTask in the
    Python loop. The two runs are the same bits when ``trajectory`` is
    ``cpp_trajectory.sample`` (pinch, stepped pinch, twiddle): both start from manipulation_base's pose
    and sample one trajectory (tests/python/test_task_lock_step.py). Returns (recording, task); task is the
    ObjectTrajectoryTask or a report.SequenceRun with its ``reference`` list rebuilt from
    ``trajectory`` on the C++ loop's base and t_manipulate (the (t + dt, pose) the Python
    task records each tick from t_manipulate on)."""
    from .host import InProcessHost, current_host
    from .report import run_sequence_task, use_lock_step

    # ``spec`` (tasks/host.py TaskTrajectory, the trajectory as parameters): a host in
    # other processes (`--lcm URL`) runs it there; in-process it is what follows.
    host = current_host()
    if spec is not None and not isinstance(host, InProcessHost):
        return host.run_trajectory(sim, ctrl, spec, duration, progress)
    if cpp_trajectory is None or not use_lock_step(sim):
        task = ObjectTrajectoryTask(ctrl, trajectory, dt=sim.dt)
        return sim.run(task, duration=duration, progress=progress), task
    rec, run = run_sequence_task(sim, ctrl, duration, progress, trajectory=cpp_trajectory,
                                 hold_before_then=HOLD_BEFORE_MANIPULATE)
    run.reference = []
    if run.t_manipulate is not None:
        t = rec.arrays["t"]
        run.reference = [(tk + sim.dt, trajectory(tk + sim.dt - run.t_manipulate, run.base)[0])
                         for tk in t[t >= run.t_manipulate]]
    return rec, run
