"""The slip task (seed 004 sec. 6.1, fig. 5): hold the block, pull it tangentially to the
thumb's contact, and watch the slip reflex raise the normal force when |f_t|/f_n passes
the threshold (0.35), bringing the ratio back under it.

"As the block is pulled in the z (tangential) direction, the tangential force increases.
Notice that it increases and then, after the x component of the contact force is
increased, returns to within acceptable boundaries." The seed's x is the contact normal
and z a tangent; in the simulated grasp the thumb pushes along palm +x, so the default
pull ("tangential") is along palm -z: tangential to all three contacts, toward the palm
face (the pinch direction; with the palm up, with gravity), not along the thumb's normal
as `dexhand run hold` pulls. Pulled out of the hand (palm +z, "out") gravity takes part
of the pull: 3 N there moves the block 4.2 mm with or without the reflex (seed 0).

Measured at seed 0 (ramp from 0.5 s over 1 s, 2.5 s simulated; `dexhand run slip`),
with the tendon-aware force distribution (ControllerConfig.tendon_rows, issue 14): 3 N
(the default): held, 4.1 mm (seeds 1, 2: 4.1, 4.1; cassette 4.3), peak ratio 0.36, back to
0.32, grip at its 10 N cap, no tendon saturated; without the reflex it slides 27.5 mm
(ratio 0.80). Held up to a 6 N ramp (8.4 mm; 8 N: 18.4 mm). Before (tendon_rows = 0) 3 N
was not held (10.4 mm): the thumb MCP flexor sat at its 50 N limit for 900 ticks, which
bent the thumb's force out of its cone (estimated normal force stuck at 7.5 N, ratio
0.62). A 3.5 N step still moves the block 11.2 mm (the step's transient).

Without the reflex (``reflex=False``: ControllerConfig.slip.raise_rate = 0, so the
reflex still judges the ratio and counts firings but never raises the grip; the grip
stays at its nominal value) the same pull makes the block slide: that is the
comparison the seed's figure implies, an observation here, not a target.

The grasp sequence is hold.py's: GraspTask closes (grasp reflex), then HOLD; the pull is a
dexhand.sim Ramp or Step on the object's centre of mass in the palm frame.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

import dexhand
from dexhand.sim import Ramp, Step

from .registry import PLANT_PARAMS, TaskParam, TaskSpec, common_summary, register_task
from .report import (ControllerCounters, controller_counters, finish_figure, lock_step_config,
                     run_grasp_hold, task_simulation)

#: Palm-frame pull directions by name. The thumb's contact normal is palm +x (it pushes the
#: block toward the index and middle); z is tangential to all three contacts.
DIRECTIONS = {
    "tangential": (0.0, 0.0, -1.0),  # palm -z: toward the palm face (seed 004 fig. 5's z)
    "out": (0.0, 0.0, 1.0),          # palm +z: out of the hand, against gravity (palm up)
    "normal": (-1.0, 0.0, 0.0),      # palm -x: against the thumb (dexhand run hold's pull)
}

#: Object displacement (true, from where HOLD began) past which it counts as not held:
#: the same 10 mm as hold.py.
HELD_DISPLACEMENT_M = 0.010


def pull_direction(direction) -> np.ndarray:
    """A unit palm-frame vector from a name in DIRECTIONS or three numbers."""
    if isinstance(direction, str):
        if direction in DIRECTIONS:
            return np.array(DIRECTIONS[direction])
        raise ValueError(f"slip: direction must be one of {', '.join(DIRECTIONS)} or three "
                         f"numbers (palm frame), got {direction!r}")
    d = np.asarray(direction, dtype=float).reshape(-1)
    if d.shape != (3,) or not np.all(np.isfinite(d)) or np.linalg.norm(d) < 1e-9:
        raise ValueError(f"slip: direction must be a finite non-zero 3-vector, got {direction!r}")
    return d / np.linalg.norm(d)


@dataclasses.dataclass
class SlipResult(ControllerCounters):
    """What a slip run measured (SI units; palm frame)."""

    object: str
    seed: int
    reflex: bool
    force_n: float
    direction: tuple                 # unit pull direction, palm frame
    profile: str                     # "ramp" or "step"
    pull_start_s: float
    ramp_s: float
    duration: float
    held: bool
    completed: bool                  # the grasp reflex ended and the full pull was applied
    slip_distance_m: float           # max |true object displacement| from the HOLD pose
    final_displacement_m: float
    peak_ratio: float                # max estimated |f_t|/f_n, grasp fingers, from the pull on
    final_ratio: float               # max over fingers of the mean ratio over the last 0.2 s
    max_force_ratio: float           # max estimated |f_t|/f_n, grasp fingers, whole HOLD
    threshold: float                 # the slip reflex's threshold (seed 004: 0.35)
    peak_normal_force_n: float       # max estimated normal force, grasp fingers
    tendon_saturated_ticks: int      # ticks on which the tendon allocation clipped at T_max
    closing_time_s: float
    real_time_factor: float
    missed: list = dataclasses.field(default_factory=list)  # targets not reached (words)
    recording: object = dataclasses.field(repr=False, default=None)
    t_hold: float = 0.0
    #: the object left the grasp (not all three grasp fingers in contact over the last
    #: 0.2 s): it fell (onto the task's table, report.TASK_TABLE), not slid
    dropped: bool = False

    @property
    def ok(self) -> bool:
        return not self.missed

    def as_dict(self) -> dict:
        """The JSON summary (README: dexhand run slip --json)."""
        keys = ("object", "seed", "reflex", "force_n", "profile", "pull_start_s", "ramp_s",
                "duration", "held", "dropped", "completed", "slip_distance_m", "final_displacement_m",
                "peak_ratio", "final_ratio", "max_force_ratio", "threshold",
                "peak_normal_force_n", "tendon_saturated_ticks", "closing_time_s",
                "slip_firings", "peak_grip_n", "safe_ticks", "rejected_inputs", "qp_failures",
                "compute_us_p50", "compute_us_p99")
        d = {"task": "slip", **{k: getattr(self, k) for k in keys}}
        d["direction"] = list(self.direction)
        d["tick_compute_us_p99"] = self.compute_us_p99
        d["missed"] = list(self.missed)
        return d

    def lines(self) -> list[str]:
        verdict = "HELD" if self.held else "DROPPED" if self.dropped else "SLID"
        d = ", ".join(f"{x:+.2f}" for x in self.direction)
        return [
            f"slip {self.object}: {verdict}, {self.force_n:.1f} N {self.profile} pull along palm "
            f"({d}), reflex {'on' if self.reflex else 'OFF'} ({self.duration:.1f} s simulated, "
            f"{self.real_time_factor:.2f}x real time){'' if self.completed else ', NOT COMPLETED'}",
            f"  slip distance {1e3 * self.slip_distance_m:.1f} mm (final "
            f"{1e3 * self.final_displacement_m:.1f} mm; held means under "
            f"{1e3 * HELD_DISPLACEMENT_M:.0f} mm)",
            f"  |f_t|/f_n: peak {self.peak_ratio:.2f}, last 0.2 s {self.final_ratio:.2f}, "
            f"threshold {self.threshold:.2f}; peak normal force {self.peak_normal_force_n:.2f} N",
            f"  slip reflex: {self.slip_firings} firing(s), peak grip {self.peak_grip_n:.2f} N"
            + ("" if self.reflex else " (raise switched off: the grip stays nominal)"),
            f"  tendon allocation saturated on {self.tendon_saturated_ticks} tick(s)",
            *self.counter_lines(),
            *(f"  MISSED: {m}" for m in self.missed),
        ]


def check_slip_arguments(force: float, pull_start: float, ramp: float, duration: float,
                         profile: str) -> None:
    """Raise ValueError naming the first bad number (before anything runs)."""
    for name, v in (("force", force), ("pull_start", pull_start), ("ramp", ramp),
                    ("duration", duration)):
        if not np.isfinite(v) or v < 0:
            raise ValueError(f"slip: {name} must be a finite number >= 0, got {v!r}")
    if profile not in ("ramp", "step"):
        raise ValueError(f"slip: profile must be ramp or step, got {profile!r}")
    if profile == "ramp" and ramp <= 0:
        raise ValueError(f"slip: a ramp needs ramp > 0 s, got {ramp!r}")
    end = pull_start + (ramp if profile == "ramp" else 0.0)
    if duration <= end:
        raise ValueError(f"slip: duration ({duration} s) must be longer than the pull's rise, "
                         f"which ends at {end} s")


def run_slip(object: str = "block", force: float = 3.0, direction="tangential",
             profile: str = "ramp", pull_start: float = 0.5, ramp: float = 1.0,
             duration: float = 2.5, reflex: bool = True, seed: int = 0,
             config: dexhand.ControllerConfig | None = None, plot: str | Path | None = None,
             progress: bool = False, mass: float | None = None,
             tension_noise: float | None = None, size: float | None = None) -> SlipResult:
    """Hold ``object``, pull it with ``force`` N along ``direction`` (palm frame; a name in
    DIRECTIONS or a vector), as a ramp from ``pull_start`` over ``ramp`` s then held, or a
    step at ``pull_start``, and summarise the slip reflex's answer.

    Target (``result.missed`` names what was not reached): with the reflex, the object is
    held (slip distance under HELD_DISPLACEMENT_M, the grasp never left) and the run
    completed. Without the reflex there is no target: sliding is the expected observation.
    ``mass``, ``tension_noise``: the plant's object mass (kg) and tension-sensor noise (N)
    instead of the defaults (report.task_simulation); ``size``: the object's dimensions
    scaled by this (None: 1; the controller is not told).
    """
    check_slip_arguments(force, pull_start, ramp, duration, profile)
    u = pull_direction(direction)
    sim = task_simulation(object, seed, mass, tension_noise, size)
    try:
        cfg = config if config is not None else lock_step_config(dexhand.ControllerConfig())
        if not reflex:
            # The switch: the reflex still judges |f_t|/f_n (and counts firings) but never
            # raises the grip (slip_reflex.cpp: grip += raise_rate * dt while firing).
            cfg.slip.raise_rate = 0.0
        f = tuple(force * u)
        pull = ([Ramp(force=f, start=pull_start, duration=ramp, frame="palm")
                 if profile == "ramp" else Step(force=f, start=pull_start, frame="palm")]
                if force > 0 else [])
        rec, task, wall = run_grasp_hold(sim, cfg, object, pull, duration, progress)
    finally:
        sim.close()
    a = rec.arrays
    t = a["t"]
    t_hold = task.t_hold if task.t_hold is not None else t[-1]
    i0 = min(int(np.searchsorted(t, t_hold)), len(t) - 1)
    ip = min(int(np.searchsorted(t, pull_start)), len(t) - 1)
    p = a["object_position_true"]
    disp = np.linalg.norm(p[i0:] - p[i0], axis=1)
    ratio = a["status_slip_ratio"][:, :3]
    fn = np.einsum("tij,tij->ti", a["status_force"], a["status_contact_normal"])[:, :3]
    tail = t >= t[-1] - 0.2
    # Held: never further than 10 mm from the HOLD pose and all three grasp fingers still
    # in contact at the end (a block that left the grasp can stop near it on the palm).
    in_grasp = bool(np.all(a["status_num_contacts"][tail] == 3))
    held = bool(disp.max() < HELD_DISPLACEMENT_M and in_grasp)
    completed = bool(task.t_hold is not None and t[-1] >= pull_start + (ramp if profile == "ramp" else 0.0))
    missed = []
    if reflex:
        if not held:
            missed.append(f"held: the object moved {1e3 * disp.max():.1f} mm from the hold pose "
                          f"(target under {1e3 * HELD_DISPLACEMENT_M:.0f} mm)"
                          + ("" if in_grasp else ", and left the grasp"))
    if not completed:
        missed.append("completed: the grasp reflex did not end or the pull was not applied in full")
    result = SlipResult(
        object=object, seed=seed, reflex=reflex, force_n=float(force),
        direction=tuple(float(x) for x in u), profile=profile, pull_start_s=float(pull_start),
        ramp_s=float(ramp if profile == "ramp" else 0.0), duration=float(duration), held=held,
        completed=completed, slip_distance_m=float(disp.max()), final_displacement_m=float(disp[-1]),
        peak_ratio=float(ratio[ip:].max()), final_ratio=float(ratio[tail].mean(axis=0).max()),
        max_force_ratio=float(ratio[i0:].max()), threshold=float(cfg.slip.threshold),
        peak_normal_force_n=float(fn[i0:].max()),
        tendon_saturated_ticks=int(np.count_nonzero(a["status_allocation_saturated"])),
        closing_time_s=float(t_hold - t[0]), real_time_factor=float(duration / wall),
        **controller_counters(a, i0), missed=missed, recording=rec, t_hold=float(t_hold),
        dropped=not in_grasp)
    if plot is not None:
        plot_slip(result, Path(plot))
    return result


def slip_summary(result: SlipResult, direction: str = "tangential", mass: float | None = None,
                 tension_noise: float | None = None, size: float | None = None) -> dict:
    """The slip run as a JSON-able dict (registry.COMMON_KEYS plus the slip's numbers).

    completed: the run completed (grasp made, the whole pull applied) and the object was
    held; outcome: dropped (a finger lost the object at the end), slid (moved
    HELD_DISPLACEMENT_M or more from the hold pose) or held. max_force_ratio is
    common_summary's (over HOLD), the same as SlipResult's. ``direction``: as asked (a name
    or "X,Y,Z"); the unit vector is direction_x/y/z (flat columns: a CSV takes no lists).
    This is what `dexhand run slip --json` writes and a sweep's row carries."""
    a = result.recording.arrays
    t = a["t"]
    i0 = min(int(np.searchsorted(t, result.t_hold)), len(t) - 1)
    outcome = "dropped" if result.dropped else "held" if result.held else "slid"
    d = common_summary("slip", result.object, result.seed, result, a, i0,
                       result.completed and result.held, outcome)
    ux, uy, uz = result.direction
    d.update(force_n=result.force_n, direction=direction, direction_x=ux, direction_y=uy,
             direction_z=uz, profile=result.profile,
             pull_start_s=result.pull_start_s, ramp_s=result.ramp_s, duration=result.duration,
             reflex=result.reflex, mass=mass, tension_noise=tension_noise, size=size,
             slip_distance_m=result.slip_distance_m,
             final_displacement_m=result.final_displacement_m, peak_ratio=result.peak_ratio,
             final_ratio=result.final_ratio, threshold=result.threshold,
             peak_normal_force_n=result.peak_normal_force_n,
             closing_time_s=result.closing_time_s, run_completed=result.completed,
             missed="; ".join(result.missed))
    return d


def run_slip_summary(object: str = "block", force: float = 3.0, direction: str = "tangential",
                     profile: str = "ramp", pull_start: float = 0.5, ramp: float = 1.0,
                     duration: float = 2.5, reflex: bool = True, seed: int = 0,
                     mass: float | None = None, tension_noise: float | None = None,
                     size: float | None = None) -> dict:
    """run_slip with these parameters (no plot), as slip_summary's dict; ``direction`` a
    name in DIRECTIONS or "X,Y,Z" (palm frame), as `dexhand run slip --direction`."""
    u = [float(x) for x in direction.split(",")] if "," in direction else direction
    return slip_summary(run_slip(object=object, force=force, direction=u, profile=profile,
                                 pull_start=pull_start, ramp=ramp, duration=duration, reflex=reflex,
                                 seed=seed, mass=mass, tension_noise=tension_noise, size=size),
                        direction, mass, tension_noise, size)


register_task(TaskSpec("slip", run_slip_summary, (
    TaskParam("object", "block", str, "--object"),
    TaskParam("force", 3.0, float, "--force", "N pull"),
    TaskParam("direction", "tangential", str, "--direction", "tangential, out, normal or X,Y,Z"),
    TaskParam("profile", "ramp", str, "--profile", "ramp or step"),
    TaskParam("pull_start", 0.5, float, "--pull-start", "s"),
    TaskParam("ramp", 1.0, float, "--ramp", "s rise time"),
    TaskParam("duration", 2.5, float, "--duration", "simulated s"),
    TaskParam("reflex", True, bool, "--no-reflex", "the slip reflex raises the grip"),
    TaskParam("seed", 0, int, "--seed"),
    *PLANT_PARAMS,
), doc="hold, pull tangentially, the slip reflex answers (seed 004 fig. 5)"))


def plot_slip(result: SlipResult, path: Path) -> Path:
    """Seed 004 fig. 5: |f_t|/f_n against time with the threshold; the normal forces and the
    grip; the pull and the object's displacement along it."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    a = result.recording.arrays
    t = a["t"]
    names = ["thumb", "index", "middle"]
    fig, ax = plt.subplots(3, 1, figsize=(8, 8), sharex=True)
    for f in range(3):
        ax[0].plot(t, a["status_slip_ratio"][:, f], label=names[f])
    ax[0].axhline(result.threshold, color="k", ls="--", lw=1, label=f"threshold {result.threshold:.2f}")
    ax[0].set_ylabel("|f_t| / f_n (estimated)")
    ax[0].set_ylim(0, 1.0)
    ax[0].legend(loc="upper right", fontsize=8)
    fn = np.einsum("tij,tij->ti", a["status_force"], a["status_contact_normal"])
    for f in range(3):
        ax[1].plot(t, fn[:, f], label=f"{names[f]} f_n (est.)")
    ax[1].plot(t, a["status_grip"], "C3--", lw=1, label="grip command")
    ax[1].set_ylabel("normal force (N)")
    ax[1].legend(loc="upper left", fontsize=8)
    p = a["object_position_true"]
    i0 = min(int(np.searchsorted(t, result.t_hold)), len(t) - 1)
    u = np.asarray(result.direction)
    ax[2].plot(t, 1e3 * (p - p[i0]) @ u, "C0", label="object displacement along the pull")
    ax[2].set_ylabel("mm")
    ax[2].legend(loc="upper left", fontsize=8)
    pull = ax[2].twinx()
    pull.plot(t, a["disturbance_force"] @ u, "k--", lw=1)
    pull.set_ylabel("pull (N, dashed)")
    ax[2].set_xlabel("time (s)")
    verdict = 'held' if result.held else 'dropped' if result.dropped else 'slid'
    title = (f"slip {result.object}: {verdict}, {result.force_n:.1f} N "
             f"{result.profile}, reflex {'on' if result.reflex else 'off'}, "
             f"{result.slip_firings} firing(s)")
    return finish_figure(fig, ax, result.t_hold, title, path)
