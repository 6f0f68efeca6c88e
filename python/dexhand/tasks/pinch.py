"""The pinch task: translate the grasped object toward the palm and back (seed 004 sec. 4,
6.1: "the hand is commanded to move the object down approximately 1 cm at a time, and to
return the object to its initial position").

The grasp is thumb against index + middle across the block's thin axis (palm x); the
pinch synergy translates the object "perpendicularly to the palm", i.e. along palm -z
(toward the palm face; with the palm up that is also "down", with gravity). The motion
is tangential to all three contacts, so it is carried by friction, as in the seed's
fig. 2. The reference is a minimum-jerk out-and-back profile; pose, twist and
acceleration are its value and exact derivatives.

Stepped (``steps``, `dexhand run pinch --steps 0.01,0.02,0.03,0.02,0.01,0`; issue 14):
levels reached at seed 0: block 9.94, 19.92, 29.89, 20.05, 10.04, 0.04 mm, tilt 0.30 deg;
cassette 10.00, 19.99, 29.92, 20.12, 10.09, 0.07 mm, tilt 0.35 deg (targets: within 1 mm,
under 3 deg; the card 10.03, 20.02, 29.98, 20.16, 10.12, 0.14 mm, tilt 1.24 deg with its tilt held
on the thumb's rolling, LINE_ROLL_STIFFNESS, test_tasks_card.py). Two changes got there, each
measured against the other (pinch_config, PINCH_GRASP_CENTER): the fingertip stiffness
on the rolling contacts (before: 0.08 x each level past it, 10.86 / 21.61 mm, tilt 4.6
deg), and the placement 10 mm farther from the palm face (before: 27.65 mm at 30, the
thumb's abduction extensor and MCP flexor held at their 50 N less the 1 N margin).
"""

from __future__ import annotations

import dataclasses
import time
from pathlib import Path

import numpy as np

import dexhand

from .host import TaskTrajectory
from .registry import PLANT_PARAMS, TaskParam, TaskSpec, common_summary, register_task
from .report import (ControllerCounters, controller_counters, finish_figure, grip_panel,
                     lock_step_config, task_simulation)
from .manipulate import (HOLD_BEFORE_MANIPULATE, ObjectTrajectoryTask, manipulation_config,
                         quat_to_matrix, rotation_vector, run_trajectory_task)

PINCH_DIRECTION = np.array([0.0, 0.0, -1.0])  # palm -z: toward the palm face

#: Stepped pinch (issue 14, seed 004 "approximately 1 cm at a time"): each level is reached
#: when the true displacement at the end of its dwell is within this of the level (m), and
#: the object's rotation stays under STEP_TILT_DEG.
STEP_TOLERANCE_M = 0.001
STEP_TILT_DEG = 3.0

#: Where the pinch places the object's centre (palm frame, m): 10 mm farther from the palm
#: face (palm z) than the Simulation's default (0.085, -0.0135, 0.075). The pinch moves the
#: object toward the palm, and from the default the 30 mm level needs more of the thumb's
#: abduction extensor and MCP flexor (tendons 1 and 2) than their 50 N (urdf/README.md)
#: less the distribution's 1 N margin: seed 0, block 27.65 mm with both held at 49.1 N by
#: the tendon rows; cassette 23.65 mm with them and the middle's abduction extensor at 50 N,
#: the rows dropped. Placed 10 mm out, the same 30 mm ends where the thumb has the lever:
#: block 29.89 mm (peak 27.4 / 32.3 N), cassette 29.92 mm (22.3 / 17.8 N); 5 mm out the
#: block reaches 29.89 but the cassette 28.81 (tests/python/test_tasks_pinch.py).
PINCH_GRASP_CENTER = (0.085, -0.0135, 0.085)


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
    levels_m: tuple = ()          # stepped pinch: the commanded levels (m); () for out-and-back
    reached_levels_m: tuple = ()  # the true displacement at the end of each level's dwell (m)

    def steps_ok(self) -> bool:
        """Stepped: every level within STEP_TOLERANCE_M and the tilt under STEP_TILT_DEG."""
        return (all(abs(r - lv) <= STEP_TOLERANCE_M for lv, r in zip(self.levels_m, self.reached_levels_m))
                and self.max_rotation_deg < STEP_TILT_DEG)

    def lines(self) -> list[str]:
        verdict = "HELD" if self.held else "DROPPED"
        steps = []
        if self.levels_m:
            steps = ["  steps (mm, commanded -> reached): " + ", ".join(
                f"{1e3 * lv:.0f} -> {1e3 * r:.2f}" for lv, r in zip(self.levels_m, self.reached_levels_m))
                + f"; tilt max {self.max_rotation_deg:.2f} deg (targets: within "
                  f"{1e3 * STEP_TOLERANCE_M:.0f} mm, under {STEP_TILT_DEG:.0f} deg)"]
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
            *steps,
            f"  slip reflex: {self.slip_firings} firing(s), peak grip {self.peak_grip_n:.2f} N",
            *self.counter_lines(),
        ]


def pinch_config() -> dexhand.ControllerConfig:
    """manipulation_config() with the fingertip stiffness on the rolling contacts
    (grasp_stiffness_rolling = 1, issue 14). The pinch carries the object along the
    fingertips' faces, so the round tips roll; with the stiffness toward the contact points
    captured at HOLD the spring pushes along the motion by grasp_stiffness x the roll and the
    block settles past each level, 0.08 x the level (seed 0, block: 10.86 mm at 10, 21.61 at
    20, tilt 4.6 deg). With it toward the pose error at the contact: see the module doc."""
    cfg = manipulation_config()
    cfg.grasp_stiffness_rolling = 1
    cfg.line_roll_stiffness = LINE_ROLL_STIFFNESS
    return cfg


#: The card's tilt about the index-middle line held on the thumb's rolling
#: (ControllerConfig.line_roll_stiffness, control/line_roll_law.hpp; only a thin plate across
#: one contact against two, so the block and the cassette are untouched). Measured, seed 0,
#: `dexhand run pinch --object card --steps 0.01,0.02,0.03,0.02,0.01,0`: tilt 4.25 deg with
#: none, 3.96 at 300 N/m, 3.46 at 1000, 2.55 at 3000, 1.24 at 10000, 0.83 at 20000; at 10000
#: seeds 1-3 1.29-1.33 deg, levels within 0.17 mm, 0 QP failures, the grip not raised by the
#: slip reflex in MANIPULATE (was up to 4.47 N) and the peak tension 21 N (was 33).
LINE_ROLL_STIFFNESS = 10000.0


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
              progress: bool = False, steps=None, step_time: float = 1.0,
              step_dwell: float = 0.5, mass: float | None = None,
              tension_noise: float | None = None, size: float | None = None,
              grasp_center=None) -> PinchResult:
    """Grasp ``object`` (CLOSE -> HOLD for 0.5 s), then MANIPULATE it ``depth`` m along
    ``direction`` (palm frame; default -z, toward the palm) and back in ``period`` s,
    ``cycles`` times, and hold ``settle`` s more.

    ``steps`` (m, e.g. (0.01, 0.02, 0.03, 0.02, 0.01, 0)): instead, a stepped pinch (seed 004
    "down approximately 1 cm at a time, and return"): each level in ``step_time`` s
    (minimum jerk), held ``step_dwell`` s; ``depth`` is then the deepest level and
    ``period`` the whole motion. The reached level is the true displacement at the end of
    each dwell. ``mass``, ``tension_noise``: the plant's object mass (kg) and tension-sensor
    noise (N) instead of the defaults (report.task_simulation; the controller is not told);
    ``size``: the object's dimensions scaled by this (None: 1; sim/object_scale.py);
    ``grasp_center``: where the object's centre is placed (palm frame, m; None:
    PINCH_GRASP_CENTER)."""
    direction = np.asarray(direction, dtype=float)
    direction = direction / np.linalg.norm(direction)
    sim = task_simulation(object, seed, mass, tension_noise, size,
                          grasp_center=PINCH_GRASP_CENTER if grasp_center is None else grasp_center)
    cfg = config or lock_step_config(pinch_config())
    cfg.object = object
    cfg.gravity = sim.gravity_palm
    ctrl = dexhand.GraspController(sim.hand, cfg)

    levels = tuple(float(x) for x in steps) if steps is not None else ()
    if levels:
        if len(levels) > 100 or not all(np.isfinite(x) and 0.0 <= x <= 0.05 for x in levels):
            sim.close()
            raise ValueError(f"pinch: steps must be 1 to 100 levels in [0, 0.05] m, got {levels}")
        depth, period, cycles, dwell = max(levels), len(levels) * (step_time + step_dwell), 1, 0.0

    # The trajectory as parameters (for a host in other processes, tasks/host.py) and its C++
    # twin (dexhand.sim.MinJerkThereAndBack or SteppedLevels): one implementation for both
    # loops, the C++ loop runs it and the Python task samples it.
    spec = (TaskTrajectory.steps(direction, levels, step_time, step_dwell) if levels else
            TaskTrajectory.there_and_back(direction, depth, period, cycles, dwell))
    cpp = spec.cpp()

    motion = cycles * (period + dwell)
    duration = 1.0 + HOLD_BEFORE_MANIPULATE + motion + settle  # closing takes < 0.5 s
    wall = time.perf_counter()
    rec, task = run_trajectory_task(sim, ctrl, cpp.sample, cpp, duration, progress, spec=spec)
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
    reached_levels = ()
    if levels:
        ends = [task.t_manipulate + (k + 1) * (step_time + step_dwell) for k in range(len(levels))]
        reached_levels = tuple(float(true_disp[min(int(np.searchsorted(t, te)) - 1, len(t) - 1)] @ direction)
                               for te in ends)
    # Held: within 5 mm of where the reference ends (the start, for out-and-back), not
    # fallen, still touched by >= 2 fingers.
    held = bool(np.linalg.norm(true_disp[-1] - ref_disp[-1]) < 0.005 and p[-1][2] > p[0][2] - 0.02
                and a["status_num_contacts"][-1] >= 2)
    result = PinchResult(
        object=object, depth_mm=1e3 * depth, period_s=period, cycles=cycles, duration=duration,
        held=held, completed=bool(completed),
        rms_error_mm=float(np.sqrt(np.mean(err ** 2))), max_error_mm=float(err.max()),
        reached_depth_mm=float(along.max()), final_offset_mm=float(1e3 * np.linalg.norm(true_disp[-1])),
        off_axis_max_mm=float(across.max()), max_rotation_deg=float(max(rot)),
        closing_time_s=float(hold_from - t[0]), t_manipulate=float(task.t_manipulate),
        real_time_factor=float(duration / wall), recording=rec, reference=ref_disp,
        levels_m=levels, reached_levels_m=reached_levels, **controller_counters(a, i0))
    if plot is not None:
        plot_pinch(result, Path(plot), direction)
    sim.close()
    return result


#: A pinch meets its target when it reaches this share of the commanded depth.
PINCH_REACHED_SHARE = 0.8


def pinch_summary(result: PinchResult, seed: int, mass: float | None = None,
                  tension_noise: float | None = None, size: float | None = None) -> dict:
    """The pinch run as a JSON-able dict (registry.COMMON_KEYS plus the pinch's numbers).

    completed: the trajectory ran to its end, the object is held and back within 5 mm,
    and it reached PINCH_REACHED_SHARE of the depth (a run that missed the depth is not
    completed: outcome "missed"); outcome dropped when not held."""
    a = result.recording.arrays
    i0 = min(int(np.searchsorted(a["t"], result.t_manipulate)), len(a["t"]) - 1)
    reached = result.reached_depth_mm >= PINCH_REACHED_SHARE * result.depth_mm
    if result.levels_m:  # stepped: every level within 1 mm, the tilt under 3 deg
        reached = result.steps_ok()
    completed = result.completed and result.held and reached
    outcome = "dropped" if not result.held else "held" if completed else "missed"
    d = common_summary("pinch", result.object, seed, result, a, i0, completed, outcome)
    d.update(depth_mm=result.depth_mm, period_s=result.period_s, cycles=result.cycles,
             duration=result.duration, trajectory_ran=bool(result.completed),
             rms_error_mm=result.rms_error_mm, max_error_mm=result.max_error_mm,
             reached_depth_mm=result.reached_depth_mm, final_offset_mm=result.final_offset_mm,
             off_axis_max_mm=result.off_axis_max_mm, max_rotation_deg=result.max_rotation_deg,
             max_tilt_deg=result.max_rotation_deg, closing_time_s=result.closing_time_s,
             # Stepped: the commanded and the reached levels (m), comma-separated (flat
             # columns: a sweep's CSV takes no lists); "" for an out-and-back pinch.
             steps_m=",".join(f"{x:.6g}" for x in result.levels_m),
             levels_m=",".join(f"{x:.6g}" for x in result.reached_levels_m))
    d.update(mass=mass, tension_noise=tension_noise, size=size)  # the plant's, as given
    from .task_cli import with_missed

    return with_missed(d)


def run_pinch_summary(object: str = "block", depth: float = 0.01, period: float = 2.0,
                      cycles: int = 1, seed: int = 0, mass: float | None = None,
                      tension_noise: float | None = None, size: float | None = None) -> dict:
    """run_pinch with these parameters (no plot), as pinch_summary's dict."""
    return pinch_summary(run_pinch(object=object, depth=depth, period=period, cycles=cycles,
                                   seed=seed, mass=mass, tension_noise=tension_noise, size=size),
                         seed, mass, tension_noise, size)


register_task(TaskSpec("pinch", run_pinch_summary, (
    TaskParam("object", "block", str, "--object"),
    TaskParam("depth", 0.01, float, "--depth", "m toward the palm"),
    TaskParam("period", 2.0, float, "--period", "s"),
    TaskParam("cycles", 1, int, "--cycles"),
    TaskParam("seed", 0, int, "--seed"),
    *PLANT_PARAMS,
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
