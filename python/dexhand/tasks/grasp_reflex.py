"""The grasp task from an open hand: `dexhand run grasp` (seed 004 sec. 6.1, issue 14).

"Initially, the three fingers are spread wide enough to accommodate objects less than
about 5 cm in width. Then, while the thumb is moved to grasp the object, the grasping
forces are measured. When the thumb force in the normal (x) direction exceeds a
threshold, the grasping stops. Thereafter, the hand attempts to maintain the initial
grasping force."

The run: the hand open (sim/initial_grasp.open_hand_grasp: the thumb's tip OPEN_THUMB_M
from the object, index and middle OPEN_FINGER_M, each backed off along its contact's
normal), the object placed between the fingers and held there by the placer (sim/placer.py
Placer: a constraint with a force bound of PLACER_WEIGHTS weights, as an experimenter's
hand would, so that it does not fall while the tips travel), the controller in CLOSE (its
grasp reflex, control/grasp_reflex.hpp) until the thumb's normal force passes the
threshold; then HOLD, and the placer lets go at that tick. The object is then the grasp's
alone. With `--lcm URL` the same run goes to dexhand-daemon and `dexhand sim --lcm`, whose
placer lets go at the first command in HOLD (sim/placer.py).

The verdict (GraspResult.ok, `completed` in the summary):
- closed: the threshold was passed before the close timeout;
- held: at the end, within HELD_DISPLACEMENT_M of where the placer let it go, and the
  three grasp fingers in contact;
- force-closed: the final grasp (the controller's contact points and normals, hard
  fingers with the controller's mu) decided by the exact closure check of grasp/
  (Grasp.force_closure: exact LPs over rationals with certificates), not a heuristic;
- distributed: QP failures on at most MAX_QP_FAILURE_SHARE of the HOLD ticks (a hold on
  the fallback forces is not a hold).
"""

from __future__ import annotations

import argparse
import dataclasses
import time
from pathlib import Path

import numpy as np

import dexhand
# The placer (what holds the object until HOLD) is the simulator's, so that `dexhand sim
# --lcm` can hold and release it too; re-exported here.
from dexhand.sim.placer import PLACER_WEIGHTS, Placer

from .grasp_task import GraspTask, Phase
from .registry import PLANT_PARAMS, TaskParam, TaskSpec, common_summary, register_task
from .report import (ControllerCounters, controller_counters, finish_figure, grip_panel,
                     lock_step_config, task_simulation)

#: m: the object is held if it ends within this of where the placer let it go (the hold
#: task's 10 mm, hold.py).
HELD_DISPLACEMENT_M = 0.010
#: Share of the HOLD ticks on which the force distribution may fail (keeping the last
#: feasible forces) for the grasp to count as distributed: 1 %; a hold that lives on the
#: fallback forces (the card before issue 14's fix: 2955 failures in ~3000 ticks) is not.
MAX_QP_FAILURE_SHARE = 0.01
GRASP_FINGERS = ("thumb", "index", "middle")


def open_hand_plant(sim, seed: int, thumb_opening: float, finger_opening: float,
                    placer_weights: float = PLACER_WEIGHTS) -> Placer:
    """Open ``sim``'s hand around its object (initial_grasp.open_hand_grasp: the thumb's
    tip ``thumb_opening`` m and index and middle ``finger_opening`` m from the object, each
    backed off along its contact normal) and place the object there (a Placer, returned).
    The same plant in-process and in `dexhand sim --lcm` (sim_runner --open-hand)."""
    from dexhand.sim.initial_grasp import open_hand_grasp

    placement = open_hand_grasp(sim.hand, sim.object_model, center=sim.placement.object_position,
                                seed=seed, thumb_opening=thumb_opening,
                                finger_opening=finger_opening)
    sim.world.set_joint_positions(placement.q)
    placer = Placer(sim, placer_weights)
    # What a host in another process needs to build the same plant (bus/lcm_host.py).
    plant = dict(getattr(sim, "task_plant", None) or {})
    plant.update(open_hand=(float(thumb_opening), float(finger_opening)),
                 placer=float(placer_weights))
    sim.task_plant = plant
    return placer


class OpenHandGrasp(GraspTask):
    """GraspTask (CLOSE -> HOLD) that also lets the placer go on the tick HOLD begins
    (closing done or timed out)."""

    def __init__(self, controller: dexhand.GraspController, placer: Placer, close_timeout: float):
        super().__init__(controller, close_timeout=close_timeout)
        self.placer = placer
        self.t_release: float | None = None
        self.closed_by_threshold = False

    def step(self, hand_state, object_state, t: float):
        cmd = super().step(hand_state, object_state, t)
        if self.t_release is None and self.phase is not Phase.CLOSING:
            self.closed_by_threshold = bool(self.status().closing_done)
            self.placer.release()
            self.t_release = t
        return cmd


@dataclasses.dataclass
class GraspResult(ControllerCounters):
    """What a grasp-from-open run measured (SI units unless named; palm frame)."""

    object: str
    duration: float
    thumb_opening_m: float
    finger_opening_m: float
    threshold_n: float
    closed: bool                  # the thumb's normal force passed the threshold in time
    closing_time_s: float         # CLOSE until HOLD (the placer let go then)
    held: bool
    final_displacement_mm: float  # from the release pose, true
    max_displacement_mm: float
    contacts_at_end: int          # grasp fingers in contact (the controller's tracker)
    force_closure: bool           # exact closure check of the final grasp
    closure_decided: bool
    closure_margin: float         # ForceClosureResult.margin (N per N of total normal force)
    closure_rank: int
    thumb_line_offset_mm: float   # thumb's contact from the index-middle line, palm z, at the end
    max_tilt_deg: float           # object rotation from the release pose, max over HOLD
    hold_qp_failures: int         # QP failures during HOLD
    hold_ticks: int
    real_time_factor: float
    t_hold: float = 0.0
    recording: object = dataclasses.field(repr=False, default=None)

    @property
    def distributed(self) -> bool:
        return self.hold_qp_failures <= MAX_QP_FAILURE_SHARE * max(self.hold_ticks, 1)

    @property
    def ok(self) -> bool:
        return self.closed and self.held and self.force_closure and self.distributed

    def missed(self) -> list[str]:
        out = []
        if not self.closed:
            out.append(f"closed: the thumb's normal force did not pass {self.threshold_n:.2f} N "
                       f"within the close timeout")
        if not self.held:
            out.append(f"held: the object ended {self.final_displacement_mm:.1f} mm from where it "
                       f"was let go with {self.contacts_at_end} finger(s) on it (target: within "
                       f"{1e3 * HELD_DISPLACEMENT_M:.0f} mm, 3 fingers)")
        if not self.force_closure:
            out.append(f"force_closure: the final grasp is not force-closed (exact check, rank "
                       f"{self.closure_rank}{'' if self.closure_decided else ', undecided'})")
        if not self.distributed:
            out.append(f"qp: {self.hold_qp_failures} force-distribution failures in {self.hold_ticks} "
                       f"HOLD ticks (at most {100 * MAX_QP_FAILURE_SHARE:.0f} %)")
        return out

    def lines(self) -> list[str]:
        verdict = "HELD" if self.held else "DROPPED"
        return [
            f"grasp {self.object} from an open hand: {verdict}, "
            f"{'force-closed' if self.force_closure else 'NOT force-closed'} "
            f"({self.duration:.1f} s simulated, {self.real_time_factor:.2f}x real time)",
            f"  open: thumb {1e3 * self.thumb_opening_m:.1f} mm, index and middle "
            f"{1e3 * self.finger_opening_m:.1f} mm from the object",
            f"  grasp reflex: {'closed' if self.closed else 'TIMED OUT'} in "
            f"{1e3 * self.closing_time_s:.0f} ms (thumb normal force > {self.threshold_n:.2f} N); "
            f"the object let go then",
            f"  at the end: {self.contacts_at_end} fingers in contact, thumb "
            f"{self.thumb_line_offset_mm:.2f} mm off the fingers' line; displacement from the "
            f"release pose max {self.max_displacement_mm:.2f} mm, final "
            f"{self.final_displacement_mm:.2f} mm, tilt max {self.max_tilt_deg:.2f} deg",
            f"  force closure (exact): {self.force_closure} (rank {self.closure_rank}, margin "
            f"{self.closure_margin:.4f})",
            f"  HOLD: {self.hold_qp_failures} QP failures in {self.hold_ticks} ticks; slip reflex "
            f"{self.slip_firings} firing(s), peak grip {self.peak_grip_n:.2f} N",
            *self.counter_lines(tick_share=True),
        ]


def final_grasp(a: dict, k: int, mu: float) -> tuple[dexhand.Grasp | None, int]:
    """The grasp at recorded tick ``k``: hard-finger contacts (friction ``mu``) at the
    controller's contact points and inward normals of the grasp fingers it has in contact
    (status_in_contact), about the measured object pose. (None, n) with fewer than 2."""
    contacts = []
    for f in range(len(GRASP_FINGERS)):
        if a["status_in_contact"][k, f] > 0.5:
            contacts.append(dexhand.Contact(a["status_contact_point"][k, f],
                                            a["status_contact_normal"][k, f],
                                            model="hard", mu=float(mu)))
    if len(contacts) < 2:
        return None, len(contacts)
    from .manipulate import quat_to_matrix

    pose = np.eye(4)
    pose[:3, :3] = quat_to_matrix(a["object_quaternion"][k])
    pose[:3, 3] = a["object_position"][k]
    return dexhand.Grasp(contacts, object_pose=pose), len(contacts)


def run_grasp(object: str = "block", thumb_opening: float | None = None,
              finger_opening: float | None = None, threshold: float | None = None,
              duration: float = 2.0, close_timeout: float | None = None, seed: int = 0,
              config: dexhand.ControllerConfig | None = None, plot: str | Path | None = None,
              progress: bool = False, mass: float | None = None,
              tension_noise: float | None = None, size: float | None = None) -> GraspResult:
    """Open the hand around ``object``, close with the grasp reflex, hold (module docstring).

    thumb_opening, finger_opening: m from the object (None: initial_grasp.OPEN_THUMB_M,
    OPEN_FINGER_M); threshold: the thumb's normal force that ends closing, N (None: the
    config's close_threshold); duration: simulated s in all; close_timeout: s of CLOSE
    after which HOLD begins anyway (then ``closed`` is False; None: 1 s, or half the
    duration if that is shorter). ``mass``, ``tension_noise``,
    ``size``: the plant's (report.task_simulation; the controller is not told).
    In-process it runs in the Python loop (OpenHandGrasp lets the placer go); over LCM
    (`--lcm`, tasks/host.py) `dexhand sim --lcm` holds the object with the same placer and
    lets it go at the daemon's CLOSE -> HOLD (sim/placer.py)."""
    from dexhand.sim.initial_grasp import OPEN_FINGER_M, OPEN_THUMB_M

    thumb_opening = OPEN_THUMB_M if thumb_opening is None else float(thumb_opening)
    finger_opening = OPEN_FINGER_M if finger_opening is None else float(finger_opening)
    if close_timeout is None:
        close_timeout = min(1.0, 0.5 * duration)
    if not (np.isfinite(duration) and duration > 0 and np.isfinite(close_timeout)
            and 0 < close_timeout < duration):
        raise ValueError(f"run_grasp: need 0 < close_timeout < duration, got {close_timeout!r}, "
                         f"{duration!r}")
    sim = task_simulation(object, seed, mass, tension_noise, size)
    try:
        placer = open_hand_plant(sim, seed, thumb_opening, finger_opening)
        cfg = config or lock_step_config(dexhand.ControllerConfig())
        if threshold is not None:
            if not (np.isfinite(threshold) and threshold > 0):
                raise ValueError(f"run_grasp: threshold must be a number of N > 0, got {threshold!r}")
            cfg.close_threshold = float(threshold)
        cfg.object = object
        cfg.gravity = sim.gravity_palm
        ctrl = dexhand.GraspController(sim.hand, cfg)
        from .host import current_host

        wall = time.perf_counter()
        rec, task = current_host().run_placed(sim, ctrl, placer, duration, close_timeout,
                                              progress)
        wall = time.perf_counter() - wall
    except Exception:
        sim.close()
        raise
    a = rec.arrays
    t = a["t"]
    t_hold = task.t_hold if task.t_hold is not None else t[-1]
    i0 = min(int(np.searchsorted(t, t_hold)), len(t) - 1)
    # The placer lets go on the tick HOLD begins, before that tick's physics: the pose
    # recorded at i0 + 1 is the first after it.
    i1 = min(i0 + 1, len(t) - 1)
    p = a["object_position_true"]
    disp = 1e3 * np.linalg.norm(p[i1:] - p[i1], axis=1)
    from .manipulate import quat_to_matrix, rotation_vector

    R0 = quat_to_matrix(a["object_quaternion_true"][i1])
    tilt = np.degrees(np.linalg.norm(rotation_vector(
        quat_to_matrix(a["object_quaternion_true"][i1::10]) @ R0.T), axis=-1))
    k = len(t) - 1
    grasp, n_contacts = final_grasp(a, k, cfg.mu)
    if grasp is not None:
        fc = grasp.force_closure()
        force_closed, decided, margin, rank = (bool(fc.force_closure and fc.decided),
                                               bool(fc.decided), float(fc.margin), int(fc.rank))
    else:
        force_closed, decided, margin, rank = False, True, 0.0, 0
    pts = a["status_contact_point"][k]
    line = 1e3 * float(pts[0, 2] - 0.5 * (pts[1, 2] + pts[2, 2]))
    held = bool(disp[-1] < 1e3 * HELD_DISPLACEMENT_M and n_contacts == 3)
    qpf = a["status_qp_failures"]
    counters = controller_counters(a, i0)
    result = GraspResult(
        object=object, duration=duration, thumb_opening_m=thumb_opening,
        finger_opening_m=finger_opening, threshold_n=float(cfg.close_threshold),
        closed=task.closed_by_threshold, closing_time_s=float(t_hold - t[0]), held=held,
        final_displacement_mm=float(disp[-1]), max_displacement_mm=float(disp.max()),
        contacts_at_end=n_contacts, force_closure=force_closed, closure_decided=decided,
        closure_margin=margin, closure_rank=rank, thumb_line_offset_mm=line,
        max_tilt_deg=float(tilt.max()), hold_qp_failures=int(qpf[-1] - qpf[i0]),
        hold_ticks=int(len(t) - i0), real_time_factor=float(duration / wall), t_hold=float(t_hold),
        recording=rec, **counters)
    if plot is not None:
        plot_grasp(result, Path(plot), cfg)
    sim.close()
    return result


def grasp_summary(result: GraspResult, seed: int, mass: float | None = None,
                  tension_noise: float | None = None, size: float | None = None) -> dict:
    """The run as a JSON-able dict: registry.COMMON_KEYS plus closing_time_s, force_closure
    and the grasp's numbers. completed: GraspResult.ok (closed, held, force-closed,
    distributed); outcome dropped (not held), missed (held, a target missed) or held."""
    a = result.recording.arrays
    i0 = min(int(np.searchsorted(a["t"], result.t_hold)), len(a["t"]) - 1)
    outcome = "dropped" if not result.held else "held" if result.ok else "missed"
    d = common_summary("grasp", result.object, seed, result, a, i0, result.ok, outcome)
    d.update(duration=result.duration, thumb_opening_m=result.thumb_opening_m,
             finger_opening_m=result.finger_opening_m, threshold_n=result.threshold_n,
             closed=result.closed, closing_time_s=result.closing_time_s,
             force_closure=result.force_closure, closure_decided=result.closure_decided,
             closure_margin=result.closure_margin, closure_rank=result.closure_rank,
             contacts_at_end=result.contacts_at_end,
             thumb_line_offset_mm=result.thumb_line_offset_mm,
             final_displacement_mm=result.final_displacement_mm,
             max_displacement_mm=result.max_displacement_mm, max_tilt_deg=result.max_tilt_deg,
             hold_qp_failures=result.hold_qp_failures, hold_ticks=result.hold_ticks,
             mass=mass, tension_noise=tension_noise, size=size,
             missed="; ".join(result.missed()))
    return d


def run_grasp_summary(object: str = "block", thumb_opening: float | None = None,
                      finger_opening: float | None = None, threshold: float | None = None,
                      duration: float = 2.0, seed: int = 0, mass: float | None = None,
                      tension_noise: float | None = None, size: float | None = None) -> dict:
    """run_grasp with these parameters (no plot), as grasp_summary's dict."""
    return grasp_summary(run_grasp(object=object, thumb_opening=thumb_opening,
                                   finger_opening=finger_opening, threshold=threshold,
                                   duration=duration, seed=seed, mass=mass,
                                   tension_noise=tension_noise, size=size),
                         seed, mass, tension_noise, size)


register_task(TaskSpec("grasp", run_grasp_summary, (
    TaskParam("object", "block", str, "--object"),
    TaskParam("thumb_opening", None, float, "--thumb-opening", "m, thumb tip from the object"),
    TaskParam("finger_opening", None, float, "--finger-opening",
              "m, index and middle tips from the object"),
    TaskParam("threshold", None, float, "--threshold", "N, thumb normal force that ends closing"),
    TaskParam("duration", 2.0, float, "--duration", "simulated s"),
    TaskParam("seed", 0, int, "--seed"),
    *PLANT_PARAMS,
), doc="grasp reflex from an open hand, then hold"))


def plot_grasp(result: GraspResult, path: Path, cfg: dexhand.ControllerConfig) -> Path:
    """Thumb and finger normal forces against the threshold, grip, displacement."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    a = result.recording.arrays
    t = a["t"]
    fig, ax = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
    fn = np.einsum("tij,tij->ti", a["status_force"], a["status_contact_normal"])
    for f, name in enumerate(GRASP_FINGERS):
        ax[0].plot(t, fn[:, f], label=f"{name} est.")
    ax[0].axhline(cfg.close_threshold, color="k", ls="--", lw=1, label="threshold")
    ax[0].set_ylabel("normal force (N)")
    ax[0].legend(loc="upper right", fontsize=8)
    grip_panel(ax[1], a)
    p = a["object_position_true"]
    i1 = min(int(np.searchsorted(t, result.t_hold)) + 1, len(t) - 1)
    ax[2].plot(t, 1e3 * (p - p[i1]), label=["dx", "dy", "dz"])
    ax[2].set_ylabel("object displacement (mm)")
    ax[2].legend(loc="upper left", fontsize=8)
    ax[2].set_xlabel("time (s)")
    title = (f"grasp {result.object} from open: {'held' if result.held else 'dropped'}, "
             f"{'force-closed' if result.force_closure else 'not force-closed'}")
    return finish_figure(fig, ax, result.t_hold, title, path)


# ------------------------------------------------------------------ dexhand run grasp
def add_grasp_arguments(p: argparse.ArgumentParser) -> None:
    from dexhand.sim.initial_grasp import OPEN_FINGER_M, OPEN_THUMB_M

    from .task_cli import _common

    _common(p, "grasp")
    p.add_argument("--thumb-opening", type=float, default=OPEN_THUMB_M,
                   help=f"thumb tip's distance from the object at the start, m (default "
                        f"{OPEN_THUMB_M}, at most 0.05)")
    p.add_argument("--finger-opening", type=float, default=OPEN_FINGER_M,
                   help=f"index and middle tips' distance from the object, m (default "
                        f"{OPEN_FINGER_M}, at most 0.05)")
    p.add_argument("--threshold", type=float, default=None,
                   help="thumb normal force that ends closing, N (default: the controller's "
                        "close_threshold, 1 N; at most 10)")
    p.add_argument("--duration", type=float, default=2.0, help="simulated seconds (default 2)")
    p.add_argument("--close-timeout", type=float, default=1.0,
                   help="s of closing after which HOLD begins anyway (default 1)")


def cli_grasp(args: argparse.Namespace) -> int:
    from .task_cli import ArgumentError, _check_common, _finish, number

    thumb = number(args, "--thumb-opening")
    finger = number(args, "--finger-opening")
    for name, v in (("--thumb-opening", thumb), ("--finger-opening", finger)):
        if v > 0.05:
            raise ArgumentError(f"{name} {v} m: at most 0.05 m (seed 004: objects under about "
                                f"5 cm; the unit is m)")
    threshold = None
    if args.threshold is not None:
        threshold = number(args, "--threshold", positive=True)
        if threshold > 10.0:
            raise ArgumentError(f"--threshold {threshold} N: at most 10 N (a closing fingertip "
                                f"pushes at most close_max_force, 3 N, before the grip)")
    duration = number(args, "--duration", positive=True)
    if duration > 3600:
        raise ArgumentError(f"--duration {duration} s: at most 3600 s simulated")
    timeout = number(args, "--close-timeout", positive=True)
    if timeout >= duration:
        raise ArgumentError(f"--close-timeout {timeout} s must be shorter than --duration "
                            f"{duration} s")
    out = _check_common(args)
    print(f"dexhand run grasp: {args.object} from an open hand (thumb {1e3 * thumb:.0f} mm, "
          f"fingers {1e3 * finger:.0f} mm away), {duration:.1f} s simulated", flush=True)
    result = run_grasp(object=args.object, thumb_opening=thumb, finger_opening=finger,
                       threshold=threshold, duration=duration, close_timeout=timeout,
                       seed=args.seed, plot=out["plot"], progress=duration >= 10,
                       mass=args.mass, tension_noise=args.tension_noise, size=args.size)
    summary = grasp_summary(result, args.seed, args.mass, args.tension_noise, args.size)
    rc = _finish(result, out, summary)
    for m in result.missed():
        print(f"  MISSED: {m}")
    return rc
