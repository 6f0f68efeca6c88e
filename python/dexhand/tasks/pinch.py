"""The pinch task: translate the grasped object toward the palm and back (seed 004 sec. 4,
6.1: "the hand is commanded to move the object down approximately 1 cm at a time, and to
return the object to its initial position").

The grasp is thumb against index + middle across the block's thin axis (palm x); the
pinch synergy translates the object "perpendicularly to the palm", i.e. along palm -z
(toward the palm face; with the palm up that is also "down", with gravity). The motion
is tangential to all three contacts, so it is carried by friction, as in the seed's
fig. 2. The reference is a minimum-jerk out-and-back profile; pose, twist and
acceleration are its value and exact derivatives.
"""

from __future__ import annotations

import dataclasses
import time
from pathlib import Path

import numpy as np

import dexhand
from dexhand.sim import Simulation

from .registry import TaskParam, TaskSpec, common_summary, register_task
from .report import (ControllerCounters, controller_counters, finish_figure, grip_panel,
                     lock_step_config)
from .manipulate import (ObjectTrajectoryTask, manipulation_config, quat_to_matrix, rotation_vector,
                         there_and_back)

PINCH_DIRECTION = np.array([0.0, 0.0, -1.0])  # palm -z: toward the palm face


@dataclasses.dataclass
class PinchResult(ControllerCounters):
    """What a pinch run measured (SI units unless named; palm frame)."""

    object: str
    depth_mm: float
    period_s: float
    cycles: int
    duration: float
    held: bool
    completed: bool                   # the whole trajectory ran inside the simulated time
    rms_error_mm: float               # |true displacement - reference displacement|, MANIPULATE
    max_error_mm: float
    reached_depth_mm: float           # max true displacement along the pinch direction
    final_offset_mm: float            # |true displacement| at the end (back at the start?)
    off_axis_max_mm: float            # max true displacement across the pinch direction
    max_rotation_deg: float           # max true object rotation from the start of MANIPULATE
    closing_time_s: float
    real_time_factor: float
    t_manipulate: float = 0.0
    recording: object = dataclasses.field(repr=False, default=None)
    reference: np.ndarray = dataclasses.field(repr=False, default=None)  # (n, 3) ref displacement

    def lines(self) -> list[str]:
        verdict = "HELD" if self.held else "DROPPED"
        return [
            f"pinch {self.object}: {verdict}; {self.cycles} x {self.depth_mm:.1f} mm toward the palm "
            f"and back in {self.period_s:.1f} s ({self.duration:.1f} s simulated, "
            f"{self.real_time_factor:.2f}x real time){'' if self.completed else ', NOT COMPLETED'}",
            f"  grasp reflex closed in {1e3 * self.closing_time_s:.0f} ms; MANIPULATE from "
            f"{self.t_manipulate:.2f} s",
            f"  tracking (true displacement vs reference): RMS {self.rms_error_mm:.2f} mm, "
            f"max {self.max_error_mm:.2f} mm",
            f"  reached {self.reached_depth_mm:.2f} mm of {self.depth_mm:.1f} mm; back to "
            f"{self.final_offset_mm:.2f} mm from the start; off-axis max {self.off_axis_max_mm:.2f} mm; "
            f"rotation max {self.max_rotation_deg:.2f} deg",
            f"  slip reflex: {self.slip_firings} firing(s), peak grip {self.peak_grip_n:.2f} N",
            *self.counter_lines(),
        ]


def reference_at(task: ObjectTrajectoryTask, t: np.ndarray) -> np.ndarray:
    """The (n, 4, 4) reference the controller used at each recorded time (identity-free:
    before MANIPULATE, the base pose)."""
    out = np.repeat(task.base[None], len(t), axis=0)
    if task.reference:
        times = np.array([r[0] for r in task.reference])
        poses = np.array([r[1] for r in task.reference])
        idx = np.searchsorted(times, t + 1e-9, side="right") - 1
        ok = idx >= 0
        out[ok] = poses[idx[ok]]
    return out


def run_pinch(object: str = "block", depth: float = 0.01, period: float = 2.0, cycles: int = 1,
              dwell: float = 0.0, direction=PINCH_DIRECTION, settle: float = 0.5, seed: int = 0,
              config: dexhand.ControllerConfig | None = None, plot: str | Path | None = None,
              progress: bool = False) -> PinchResult:
    """Grasp ``object`` (CLOSE -> HOLD for 0.5 s), then MANIPULATE it ``depth`` m along
    ``direction`` (palm frame; default -z, toward the palm) and back in ``period`` s,
    ``cycles`` times, and hold ``settle`` s more."""
    direction = np.asarray(direction, dtype=float)
    direction = direction / np.linalg.norm(direction)
    sim = Simulation(object=object, seed=seed)
    cfg = config or lock_step_config(manipulation_config())
    cfg.object = object
    cfg.gravity = sim.gravity_palm
    ctrl = dexhand.GraspController(sim.hand, cfg)

    def trajectory(s, base):
        u, du, ddu = there_and_back(s, period, cycles, dwell)
        pose = base.copy()
        pose[:3, 3] = base[:3, 3] + depth * u * direction
        twist = np.concatenate([depth * du * direction, np.zeros(3)])
        accel = np.concatenate([depth * ddu * direction, np.zeros(3)])
        return pose, twist, accel

    task = ObjectTrajectoryTask(ctrl, trajectory, dt=sim.dt)
    motion = cycles * (period + dwell)
    duration = 1.0 + task.hold_before_then + motion + settle  # closing takes < 0.5 s
    wall = time.perf_counter()
    rec = sim.run(task, duration=duration, progress=progress)
    wall = time.perf_counter() - wall
    a = rec.arrays
    t = a["t"]
    p = a["object_position_true"]
    hold_from = task.t_hold if task.t_hold is not None else t[-1]
    if task.t_manipulate is None:
        raise RuntimeError(f"pinch {object}: the grasp never reached MANIPULATE "
                           f"(hold from {hold_from:.2f} s of {duration:.2f} s)")
    i0 = int(np.searchsorted(t, task.t_manipulate))
    ref = reference_at(task, t)
    ref_disp = ref[:, :3, 3] - task.base[:3, 3]
    # Displacements from where MANIPULATE began: a constant mocap bias cancels.
    true_disp = p - p[i0]
    err = 1e3 * np.linalg.norm(true_disp[i0:] - ref_disp[i0:], axis=1)
    along = 1e3 * true_disp[i0:] @ direction
    across = 1e3 * np.linalg.norm(true_disp[i0:] - np.outer(along / 1e3, direction), axis=1)
    R0 = quat_to_matrix(a["object_quaternion_true"][i0])
    rot = np.degrees(np.linalg.norm(rotation_vector(quat_to_matrix(a["object_quaternion_true"][i0::10]) @ R0.T),
                                    axis=-1))
    completed = t[-1] - task.t_manipulate >= motion
    # Held: back within 5 mm of where it started, not fallen, still touched by >= 2 fingers.
    held = bool(np.linalg.norm(true_disp[-1]) < 0.005 and p[-1][2] > p[0][2] - 0.02
                and a["status_num_contacts"][-1] >= 2)
    result = PinchResult(
        object=object, depth_mm=1e3 * depth, period_s=period, cycles=cycles, duration=duration,
        held=held, completed=bool(completed),
        rms_error_mm=float(np.sqrt(np.mean(err ** 2))), max_error_mm=float(err.max()),
        reached_depth_mm=float(along.max()), final_offset_mm=float(1e3 * np.linalg.norm(true_disp[-1])),
        off_axis_max_mm=float(across.max()), max_rotation_deg=float(max(rot)),
        closing_time_s=float(hold_from - t[0]), t_manipulate=float(task.t_manipulate),
        real_time_factor=float(duration / wall), recording=rec, reference=ref_disp,
        **controller_counters(a, i0))
    if plot is not None:
        plot_pinch(result, Path(plot), direction)
    sim.close()
    return result


#: A pinch meets its target when it reaches this share of the commanded depth.
PINCH_REACHED_SHARE = 0.8


def pinch_summary(result: PinchResult, seed: int) -> dict:
    """The pinch run as a JSON-able dict (registry.COMMON_KEYS plus the pinch's numbers).

    completed: the trajectory ran to its end, the object is held and back within 5 mm,
    and it reached PINCH_REACHED_SHARE of the depth (a run that missed the depth is not
    completed: outcome "missed"); outcome dropped when not held."""
    a = result.recording.arrays
    i0 = min(int(np.searchsorted(a["t"], result.t_manipulate)), len(a["t"]) - 1)
    reached = result.reached_depth_mm >= PINCH_REACHED_SHARE * result.depth_mm
    completed = result.completed and result.held and reached
    outcome = "dropped" if not result.held else "held" if completed else "missed"
    d = common_summary("pinch", result.object, seed, result, a, i0, completed, outcome)
    d.update(depth_mm=result.depth_mm, period_s=result.period_s, cycles=result.cycles,
             duration=result.duration, trajectory_ran=bool(result.completed),
             rms_error_mm=result.rms_error_mm, max_error_mm=result.max_error_mm,
             reached_depth_mm=result.reached_depth_mm, final_offset_mm=result.final_offset_mm,
             off_axis_max_mm=result.off_axis_max_mm, max_rotation_deg=result.max_rotation_deg,
             closing_time_s=result.closing_time_s)
    return d


def run_pinch_summary(object: str = "block", depth: float = 0.01, period: float = 2.0,
                      cycles: int = 1, seed: int = 0) -> dict:
    """run_pinch with these parameters (no plot), as pinch_summary's dict."""
    return pinch_summary(run_pinch(object=object, depth=depth, period=period, cycles=cycles,
                                   seed=seed), seed)


register_task(TaskSpec("pinch", run_pinch_summary, (
    TaskParam("object", "block", str, "--object"),
    TaskParam("depth", 0.01, float, "--depth", "m toward the palm"),
    TaskParam("period", 2.0, float, "--period", "s"),
    TaskParam("cycles", 1, int, "--cycles"),
    TaskParam("seed", 0, int, "--seed"),
), doc="move the grasped object toward the palm and back"))


def plot_pinch(result: PinchResult, path: Path, direction) -> Path:
    """Reference and true displacement along the pinch direction, the error, and the grip."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    a = result.recording.arrays
    t = a["t"]
    i0 = int(np.searchsorted(t, result.t_manipulate))
    p = a["object_position_true"]
    disp = 1e3 * (p - p[i0])
    ref = 1e3 * result.reference
    fig, ax = plt.subplots(3, 1, figsize=(8, 7.5), sharex=True)
    ax[0].plot(t, ref @ direction, "k--", label="reference")
    ax[0].plot(t, disp @ direction, "C0", label="true")
    ax[0].set_ylabel("along the pinch (mm)")
    ax[0].legend(loc="upper right", fontsize=8)
    err = disp - ref
    err[:i0] = np.nan
    for k, n in enumerate("xyz"):
        ax[1].plot(t, err[:, k], label=f"e{n}")
    ax[1].set_ylabel("true - reference (mm)")
    ax[1].legend(loc="upper right", fontsize=8)
    grip_panel(ax[2], a)
    ax[2].set_xlabel("time (s)")
    title = (f"pinch {result.object}: {result.depth_mm:.0f} mm, RMS error "
             f"{result.rms_error_mm:.2f} mm, {'held' if result.held else 'dropped'}")
    return finish_figure(fig, ax, result.t_manipulate, title, path)
