"""The hold task: grasp the block with three fingers, hold it, and ride out a pull.

Seed 004 sec. 6.1: "the block was pulled by an external force to the point of
slippage. The fingers successfully maintained the grasp": the slip reflex raises the
grip when |f_t|/f_n passes the threshold (0.35) and lets it decay afterwards.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

import dexhand
from dexhand.sim import Pulse

from .registry import PLANT_PARAMS, TaskParam, TaskSpec, common_summary, register_task
from .report import (ControllerCounters, controller_counters, finish_figure, lock_step_config,
                     run_grasp_hold, task_simulation)


@dataclasses.dataclass
class HoldResult(ControllerCounters):
    """What a hold run measured (SI units; positions in the palm frame)."""

    object: str
    duration: float
    pull_force: float
    held: bool
    max_displacement_mm: float       # object, from where HOLD began, true position
    final_displacement_mm: float
    closing_time_s: float            # until the grasp reflex ended
    max_slip_ratio: float            # estimated, grasp fingers, during HOLD
    real_time_factor: float
    t_hold: float = 0.0              # s, when HOLD began
    friction: float | None = None    # the object's lateral friction if set (None: the URDF's)
    mass: float | None = None        # the object's simulated mass if set, kg (None: the URDF's)
    tension_noise: float | None = None  # tension sensor noise std if set, N (None: 0.03)
    size: float | None = None        # the object's dimensions scaled by this if set (None: 1)
    pull_start: float = 1.0
    pull_duration: float = 1.0
    recording: object = dataclasses.field(repr=False, default=None)
    #: the slip reflex's events (finger, ratio, threshold, action, grip, time, t), in order
    slip_events: list = dataclasses.field(repr=False, default_factory=list)

    def lines(self) -> list[str]:
        verdict = "HELD" if self.held else "DROPPED"
        return [
            f"hold {self.object}: {verdict} through a {self.pull_force:.1f} N pull "
            f"({self.duration:.1f} s simulated, {self.real_time_factor:.2f}x real time)",
            f"  grasp reflex closed in {1e3 * self.closing_time_s:.0f} ms",
            f"  object displacement from the hold pose: max {self.max_displacement_mm:.2f} mm, "
            f"final {self.final_displacement_mm:.2f} mm",
            f"  slip reflex: {self.slip_firings} firing(s), peak grip {self.peak_grip_n:.2f} N, "
            f"max |f_t|/f_n {self.max_slip_ratio:.2f}",
            *self.counter_lines(tick_share=True),
        ]


def run_hold(object: str = "block", duration: float = 3.0, pull_force: float = 1.0,
             pull_start: float = 1.0, pull_duration: float = 1.0, seed: int = 0,
             friction: float | None = None, config: dexhand.ControllerConfig | None = None, plot: str | Path | None = None,
             progress: bool = False, mass: float | None = None,
             tension_noise: float | None = None, size: float | None = None) -> HoldResult:
    """Run the hold task in-process against the simulated hand and summarise it.

    The pull is a force along the palm's -x (away from the fingers), on from
    ``pull_start`` for ``pull_duration`` seconds. ``friction``: the object's lateral
    friction coefficient in pybullet (the hand's links have 1.0 and Bullet multiplies the
    two, so it is the effective fingertip-object mu; None keeps the URDF's value).
    ``mass``, ``tension_noise``: the plant's object mass (kg) and tension-sensor noise (N)
    instead of the defaults (report.task_simulation); ``size``: the object's dimensions
    scaled by this (None: 1; the controller is not told).
    """
    sim = task_simulation(object, seed, mass, tension_noise, size)
    if friction is not None:
        if not (np.isfinite(friction) and friction >= 0):
            sim.close()
            raise ValueError(f"run_hold: friction must be a finite number >= 0, got {friction!r}")
        sim.world.set_object_friction(sim.object_id, float(friction))
    cfg = config or lock_step_config(dexhand.ControllerConfig())
    pull = ([Pulse(force=(-pull_force, 0.0, 0.0), start=pull_start, duration=pull_duration,
                   frame="palm")] if pull_force > 0 else [])
    rec, task, wall = run_grasp_hold(sim, cfg, object, pull, duration, progress)
    a = rec.arrays
    t = a["t"]
    hold_from = task.t_hold if task.t_hold is not None else t[-1]
    i0 = int(np.searchsorted(t, hold_from))
    p = a["object_position_true"]
    disp = 1e3 * np.linalg.norm(p[i0:] - p[i0], axis=1) if i0 < len(t) else np.array([np.inf])
    held = bool(disp[-1] < 10.0 and p[-1][2] > p[0][2] - 0.02)
    slip = a["status_slip_ratio"][i0:, :3] if i0 < len(t) else np.zeros((1, 3))
    result = HoldResult(
        object=object, duration=duration, pull_force=pull_force, held=held,
        max_displacement_mm=float(disp.max()), final_displacement_mm=float(disp[-1]),
        closing_time_s=float(hold_from - t[0]),
        max_slip_ratio=float(slip.max()),
        **controller_counters(a, i0 if i0 < len(t) else 0),
        real_time_factor=float(duration / wall), t_hold=float(hold_from), friction=friction,
        pull_start=pull_start, pull_duration=pull_duration, recording=rec, mass=mass,
        tension_noise=tension_noise, size=size,
        slip_events=list(task.events))
    if plot is not None:
        plot_hold(result, cfg, Path(plot), hold_from)
    sim.close()
    return result


def hold_summary(result: HoldResult, seed: int) -> dict:
    """The hold run as a JSON-able dict (registry.COMMON_KEYS plus the hold's numbers).

    completed: held through the whole pull (a pull that outlasts the run is not ridden
    out; without a pull, held) by distributed forces: QP failures on at most
    grasp_reflex.MAX_QP_FAILURE_SHARE of the HOLD ticks (a card "held" on the fallback
    forces, 2907 failures in 2970 ticks, is not a hold of the controller's; a normal hold
    has none); outcome: dropped (not held), slid (held, but the object moved >= 1 mm from
    the hold pose by the end), missed (held, not by distributed forces) or held."""
    from .grasp_reflex import MAX_QP_FAILURE_SHARE

    a = result.recording.arrays
    i0 = min(int(np.searchsorted(a["t"], result.t_hold)), len(a["t"]) - 1)
    qpf = a["status_qp_failures"]
    hold_qp_failures, hold_ticks = int(qpf[-1] - qpf[i0]), len(qpf) - i0
    distributed = hold_qp_failures <= MAX_QP_FAILURE_SHARE * max(hold_ticks, 1)
    completed = result.held and distributed and (
        result.pull_force <= 0 or result.pull_start + result.pull_duration <= result.duration)
    outcome = ("dropped" if not result.held else
               "slid" if result.final_displacement_mm >= 1.0 else
               "held" if distributed else "missed")
    d = common_summary("hold", result.object, seed, result, a, i0, completed, outcome)
    d.update(duration=result.duration, pull_force=result.pull_force,
             pull_start=result.pull_start, pull_duration=result.pull_duration,
             friction=result.friction, mass=result.mass, tension_noise=result.tension_noise,
             size=result.size,
             max_displacement_mm=result.max_displacement_mm,
             final_displacement_mm=result.final_displacement_mm,
             closing_time_s=result.closing_time_s, max_slip_ratio=result.max_slip_ratio,
             hold_qp_failures=hold_qp_failures, hold_ticks=hold_ticks)
    from .task_cli import with_missed

    return with_missed(d)


def run_hold_summary(object: str = "block", duration: float = 3.0, pull_force: float = 1.0,
                     pull_start: float = 1.0, pull_duration: float = 1.0, seed: int = 0,
                     friction: float | None = None, mass: float | None = None,
                     tension_noise: float | None = None, size: float | None = None) -> dict:
    """run_hold with these parameters (no plot), as hold_summary's dict."""
    return hold_summary(run_hold(object=object, duration=duration, pull_force=pull_force,
                                 pull_start=pull_start, pull_duration=pull_duration, seed=seed,
                                 friction=friction, mass=mass, tension_noise=tension_noise,
                                 size=size), seed)


register_task(TaskSpec("hold", run_hold_summary, (
    TaskParam("object", "block", str, "--object"),
    TaskParam("duration", 3.0, float, "--duration", "simulated s"),
    TaskParam("pull_force", 2.0, float, "--pull", "N along palm -x"),
    TaskParam("pull_start", 1.0, float, "--pull-start", "s"),
    TaskParam("pull_duration", 1.0, float, "--pull-duration", "s"),
    TaskParam("seed", 0, int, "--seed"),
    TaskParam("friction", None, float, "--friction", "object lateral friction (effective mu)"),
    *PLANT_PARAMS,
), doc="grasp, hold, ride out a pull"))


def plot_hold(result: HoldResult, cfg: dexhand.ControllerConfig, path: Path, t_hold: float) -> Path:
    """Slip ratio against its threshold (as seed 004 fig. 5), grip, forces and displacement."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    a = result.recording.arrays
    t = a["t"]
    fig, ax = plt.subplots(4, 1, figsize=(8, 9), sharex=True)
    names = ["thumb", "index", "middle"]
    for f in range(3):
        ax[0].plot(t, a["status_slip_ratio"][:, f], label=names[f])
    ax[0].axhline(cfg.slip.threshold, color="k", ls="--", lw=1, label="threshold")
    ax[0].set_ylabel("|f_t| / f_n (est.)")
    ax[0].set_ylim(0, 1.0)
    ax[0].legend(loc="upper right", fontsize=8)
    ax[1].plot(t, a["status_grip"], color="C3")
    ax[1].set_ylabel("grip (N)")
    fn = np.einsum("tij,tij->ti", a["status_force"], a["status_contact_normal"])
    for f in range(3):
        ax[2].plot(t, fn[:, f], label=f"{names[f]} est.")
    ax[2].plot(t, a["contact_normal_force_true"][:, :3].sum(axis=1) / 3, "k:", lw=1,
               label="true (mean of 3)")
    ax[2].set_ylabel("normal force (N)")
    ax[2].legend(loc="upper right", fontsize=8)
    p = a["object_position_true"]
    i0 = int(np.searchsorted(t, t_hold))
    ax[3].plot(t, 1e3 * (p - p[min(i0, len(t) - 1)]), label=["dx", "dy", "dz"])
    ax[3].set_ylabel("object displacement (mm)")
    ax[3].legend(loc="upper left", fontsize=8)
    pull = ax[3].twinx()
    pull.plot(t, np.linalg.norm(a["disturbance_force"], axis=1), "k--", lw=1)
    pull.set_ylabel("pull (N, dashed)")
    ax[3].set_xlabel("time (s)")
    title = (f"hold {result.object}: {'held' if result.held else 'dropped'}, "
             f"{result.pull_force:.1f} N pull, {result.slip_firings} slip firing(s)")
    return finish_figure(fig, ax, t_hold, title, path)
