"""The twiddle task: rotate the grasped block back and forth (seed 004 sec. 5, 6.2: "the
thumb was stationary while the first and second opposing fingers alternatively applied a
manipulating force, pushing the block first one way then the other").

The sim's grasp has the thumb on the block's -x face at y = -13.5 mm and the index and
middle on the +x face at y = -27 and 0 mm: the thumb's contact normal (palm x) through
the thumb contact is the natural twiddle axis. Rotating about it keeps the thumb contact
where it is (the fulcrum: it only spins about its normal) while the index and middle
contacts move in opposite directions along palm z (mover and follower). The task runs
this as MANIPULATE with a rotational reference (pose, twist and acceleration of a
minimum-jerk angle profile about that axis): the computed-torque law on the object
distributes the wrench over the three contacts, so the roles are implicit.

With ``roles=True`` (`dexhand run twiddle --roles`) the roles are explicit instead, as
seed 004 sec. 5 partitions the task: the thumb a stiff FULCRUM, the index the MOVER, the
middle the FOLLOWER, on the controller's HYBRID law (tasks/twiddle_roles.py). That run
is the Python per-tick loop only: the role planner has no C++ twin for the lock-step loop
yet (the object-level mode keeps its C++ run, bit for bit the Python one).

The angle is measured two ways: from the simulator's true orientation, and as seed
004 sec. 5 reads it off the contacts, "the change in the angle formed by lines between
contact points": the line from the index's (mover's) to the middle's (follower's)
estimated contact point in the plane normal to the axis, with the fingertips' rolling
(twiddle_roles.rolling_contact_angle; why not the fulcrum's line: see run_twiddle). Both
modes place the object at ROLES_GRASP_CENTER.

The issue-14 goal (seed 004 sec. 6.2, "repeatedly rotated 60 degrees back and forth"):
+-30 deg for 3 cycles, held, off-axis rotation under 3 deg, angle error RMS under 1 deg,
the contact estimate within 2 deg of the true angle (TWIDDLE_* below; the summary's
``missed`` names each one a run misses).
"""

from __future__ import annotations

import dataclasses
import time
from pathlib import Path

import numpy as np

import dexhand

from .manipulate import (HOLD_BEFORE_MANIPULATE, manipulation_config, min_jerk, quat_to_matrix,
                         rotation_vector, run_trajectory_task)
from .pinch import reference_at
from .host import TaskTrajectory
from .registry import PLANT_PARAMS, TaskParam, TaskSpec, common_summary, register_task
from .report import (ControllerCounters, controller_counters, finish_figure, grip_panel,
                     lock_step_config, task_simulation)
from .twiddle_roles import RolePlan, rolling_contact_angle

FINGERS = ("thumb", "index", "middle")

#: Where the twiddle places the object's centre (palm frame, m), with or without the roles
#: (the name is from when only the roles used it): 10 mm nearer the palm than the other
#: tasks' (Simulation's grasp_center x = 0.085), 3 mm farther from it along z. At x 0.085
#: the block's +x face puts the index and middle contact points on their abduction axes
#: (palm z), so they cannot move along palm y, where the turn moves the face under them by
#: 1.8 mm at 30 deg: they slide there and the sliding friction goes along y
#: (test_tasks_twiddle_roles.py: test_why_sixty_degrees_slides_the_block_along_palm_y).
#: At 0.075 they are 10 mm off the axes. Measured, block +-30 deg, one 8 s cycle, seed 0:
#: legs +18.4 / -22.4 -> +30.2 / -28.5 deg, RMS 7.27 -> 1.35 deg, off-axis 2.59 -> 1.51
#: (0.070: +30.2 / -28.5, RMS 1.25). z 0.075 -> 0.078: at -28.5 deg the block's corner
#: met the palm (pybullet's palm contact from -28.4 deg on, 0.1-0.4 N, the block held
#: there while the reference went on to -30 and back to -27; the legs now reach -29.2).
#: The object-level mode (MANIPULATE) was placed at the other tasks' centre: there its
#: tips slid on the face, so neither contact estimate held (the line 2.82 deg off, the
#: rolling one 4.05; +-10 deg, seed 0); here the rolling one is 0.34 deg off.
ROLES_GRASP_CENTER = (0.075, -0.0135, 0.078)

#: The roles' grip (RolePlan.grip, N) per object, set as seed 004 sec. 6.2 sets its
#: fulcrum's ("monitored until it is within an empirically acceptable range"); others
#: RolePlan's 3 N. Measured, +-30 deg for 3 cycles, seed 0: the block at 3 N slips at the
#: first turnaround (the estimate 2.31 deg off), at 4 N its thumb MCP flexor reaches
#: 49.6 N (28 ticks at a tendon bound, RMS 1.01 deg); the cassette at 3.5 N has 31 ticks
#: with the thumb abduction extensor at 50 N (21 at seed 1), none at 3 N.
ROLES_GRIP = {"block": 3.5}

#: The friction lead's timing per object (RolePlan.lead_flip_time); others (the card)
#: RolePlan's lead tanh(w / 0.05 rad/s), which fades wherever the reference stops. What
#: that did (block, +-30 deg, seed 0): the block stopped 0.6 deg short of each +-30 (at
#: 1.8 s of the 2 s leg the lead was down to 0.42 of its 0.5 mm, at 1.9 s to 0.17), and at
#: each pass through 0 (a stop between two legs the same way) the lead dipped to 0 and the
#: block was left 0.7-0.8 deg behind, then jumped 2 deg. At a reversal the tips still lagged
#: their targets the old way by 0.7 (index) and 1.45 mm (middle), the friction band the turn
#: has to cross, and the block stuck 0.6 s (the joints still, 29.4 -> 27.8 deg while the
#: reference went 30 -> 25), then snapped (-59 deg/s). Held through the stops and turned
#: over 0.4 s at a reversal: RMS over 3 cycles, seeds 0-3, block 0.92 -> 0.73-0.74 deg,
#: cassette 0.59 -> 0.44-0.45 (test_tasks_twiddle_roles.py). Tried, block, one cycle, seed
#: 0 (RMS; the tanh lead 0.87): 0.5 mm turned in 0.1 / 0.4 / 0.6 s 0.81 / 0.71 / 0.74;
#: 0.75 mm in 0.1 / 0.2 / 0.3 / 0.4 / 0.6 / 0.8 s 0.84 / 0.79 / 0.75 / 0.69 / 0.77 / 0.87
#: (0.66 over 3 cycles) but +-10 deg 0.65 -> 0.96 (the lead is 3 deg of a 10 deg leg), with
#: 0.5 mm 0.61; 1 mm in 0.05 / 0.3 / 0.6 s 1.13 / 0.84 / 0.89; the tanh lead at 0.75 / 1 mm
#: 0.98 / 1.18 (the dips at 0 grow with it).
ROLES_LEAD = {"block": {"lead_flip_time": 0.4}, "cassette": {"lead_flip_time": 0.4}}

#: The roles' HYBRID stiffness (N/m) and damping (N s/m) per object (RolePlan.stiffness,
#: damping); others RolePlan's 1000 / 8.9. Why the card's (issue 14): its 4.85 g adds almost
#: nothing to the three fingertips it couples, so their common mode along the tangents sits
#: at 65 Hz under 1000 N/m (measured: the object's z and the tangential commands, seed 0),
#: past the actuators' 5 ms pneumatic lag (32 Hz, sim/actuators.py) and the 1 ms tick. There
#: the tangential commands' oscillation grew from HYBRID's start (std 0.28 -> 0.83 -> 3.5 N
#: over 0.18 s; block and cassette 0.16-0.26 N), the thumb abduction extensor reached its
#: 50 N (the flexors cross the abduction), hybrid_force_scale took the thumb's push to 0.05
#: N, the contacts slid at mu (ratio 0.51) and the card fell 0.2 s into the first leg. The
#: thumb stayed within 0.05 mm of the finger line until then: not the line-contact twist.
#: Measured, card +-30 deg, one cycle, seed 0 (K / D): 1000 with D 2 / 4 / 8.9 / 15 dropped;
#: 700 / 8.9 and 500 / 8.9 dropped (the damping also drives it); 700 / 6.3 held (3 cycles:
#: seeds 0, 2, 3 held, seed 1 dropped in the first leg); 500 / 4 held at seeds 0-3 (3
#: cycles); 300 / 4.9 held, RMS 1.15 deg.
ROLES_GAINS = {"card": {"stiffness": 500.0, "damping": 4.0}}


def roles_plan(object: str) -> RolePlan:
    """The roles' plan for ``object``: RolePlan with its grip (ROLES_GRIP), friction lead
    (ROLES_LEAD) and HYBRID gains (ROLES_GAINS)."""
    return RolePlan(grip=ROLES_GRIP.get(object, RolePlan.grip), **ROLES_LEAD.get(object, {}),
                    **ROLES_GAINS.get(object, {}))


def back_and_forth(s: float, period: float, cycles: int) -> tuple[float, float, float]:
    """Angle profile in units of the amplitude: 0 -> +1 -> 0 -> -1 -> 0 per ``period``,
    each leg minimum jerk over ``period / 4``; value, first and second time derivatives."""
    leg = 0.25 * period
    n = int(s // leg) if s >= 0 else -1
    if n < 0 or n >= 4 * cycles:
        return 0.0, 0.0, 0.0
    u, du, ddu = min_jerk((s - n * leg) / leg)
    k = n % 4
    sign = 1.0 if k < 2 else -1.0
    if k in (1, 3):  # returning to zero
        u, du, ddu = 1.0 - u, -du, -ddu
    return sign * u, sign * du / leg, sign * ddu / leg ** 2


@dataclasses.dataclass
class TwiddleResult(ControllerCounters):
    """What a twiddle run measured (angles in degrees, lengths in mm)."""

    object: str
    amplitude_deg: float
    period_s: float                   # one cycle: +amplitude and back, -amplitude and back
    cycles: int
    duration: float
    held: bool
    completed: bool
    achieved_pos_deg: float           # max true rotation about the axis
    achieved_neg_deg: float           # min (most negative)
    ratio: float                      # min(|pos|, |neg|) / amplitude
    rms_angle_error_deg: float        # true angle about the axis - reference, MANIPULATE
    max_angle_error_deg: float
    off_axis_rotation_max_deg: float  # true rotation about the other two axes
    rms_position_error_mm: float      # object centre vs its reference
    final_angle_deg: float
    contact_angle_pos_deg: float      # from the index-middle contacts, rolling (estimated)
    contact_angle_neg_deg: float
    closing_time_s: float
    real_time_factor: float
    t_manipulate: float = 0.0
    roles: bool = False                 # explicit HYBRID roles (twiddle_roles) or object level
    angles_deg: list = dataclasses.field(default_factory=list)  # true angle at each leg's end
    leg_targets_deg: list = dataclasses.field(default_factory=list)
    estimate_error_deg: float = float("nan")  # max |mover-follower contact estimate - true|
    axis: np.ndarray = dataclasses.field(repr=False, default=None)
    recording: object = dataclasses.field(repr=False, default=None)
    angle: np.ndarray = dataclasses.field(repr=False, default=None)        # true (deg)
    angle_ref: np.ndarray = dataclasses.field(repr=False, default=None)    # reference (deg)
    angle_contacts: np.ndarray = dataclasses.field(repr=False, default=None)

    def lines(self) -> list[str]:
        verdict = "HELD" if self.held else "DROPPED"
        return [
            f"twiddle {self.object}: {verdict}; {self.cycles} x +-{self.amplitude_deg:.0f} deg about "
            f"the thumb's contact normal in {self.period_s:.1f} s per cycle ({self.duration:.1f} s "
            f"simulated, {self.real_time_factor:.2f}x real time)"
            f"{'' if self.completed else ', NOT COMPLETED'}",
            f"  grasp reflex closed in {1e3 * self.closing_time_s:.0f} ms; MANIPULATE from "
            f"{self.t_manipulate:.2f} s",
            f"  achieved (true): {self.achieved_pos_deg:+.1f} / {self.achieved_neg_deg:+.1f} deg of "
            f"+-{self.amplitude_deg:.1f} ({100 * self.ratio:.0f}%); final {self.final_angle_deg:+.2f} deg",
            f"  roles: {'explicit (HYBRID: thumb fulcrum, index mover, middle follower)' if self.roles else 'implicit (MANIPULATE, object-level computed torque)'}",
            f"  per leg (true, at each leg's end): "
            + ", ".join(f"{x:+.1f}" for x in self.angles_deg) + " deg",
            f"  from the index-middle contacts with rolling (estimated): "
            f"{self.contact_angle_pos_deg:+.1f} / {self.contact_angle_neg_deg:+.1f} deg, "
            f"max error {self.estimate_error_deg:.2f} deg",
            f"  tracking: angle RMS {self.rms_angle_error_deg:.2f} deg, max "
            f"{self.max_angle_error_deg:.2f} deg; off-axis rotation max "
            f"{self.off_axis_rotation_max_deg:.2f} deg; centre RMS {self.rms_position_error_mm:.2f} mm",
            f"  slip reflex: {self.slip_firings} firing(s), peak grip {self.peak_grip_n:.2f} N",
            *self.counter_lines(),
        ]


def run_twiddle(object: str = "block", angle: float = 10.0, period: float = 4.0, cycles: int = 1,
                axis=None, settle: float = 0.5, seed: int = 0,
                config: dexhand.ControllerConfig | None = None, plot: str | Path | None = None,
                progress: bool = False, mass: float | None = None,
                tension_noise: float | None = None, size: float | None = None,
                roles: bool = False, plan: RolePlan | None = None) -> TwiddleResult:
    """Grasp ``object``, then rotate it by +``angle`` degrees and back, then -``angle`` and
    back (``period`` s per cycle, ``cycles`` times) about ``axis`` (palm frame; default
    palm x, the thumb's contact normal) through the thumb's contact point, and hold
    ``settle`` s more. ``mass``, ``tension_noise``: the plant's object mass (kg) and
    tension-sensor noise (N) instead of the defaults (report.task_simulation; the controller
    is not told); ``size``: the object's dimensions scaled by this (None: 1).
    ``roles``: the explicit HYBRID roles of ``plan`` (twiddle_roles; the Python loop)
    instead of the object-level MANIPULATE."""
    if axis is None:
        axis = (1.0, 0.0, 0.0)
    axis = np.asarray(axis, dtype=float)
    axis = axis / np.linalg.norm(axis)
    amp = np.radians(angle)
    sim = task_simulation(object, seed, mass, tension_noise, size,
                          grasp_center=ROLES_GRASP_CENTER)
    pivot = np.asarray(sim.placement.contact_points[0], dtype=float)  # thumb contact
    plan = plan or roles_plan(object)
    if config is not None:
        cfg = config
    elif roles:
        # HOLD before the roles on the controller's default gains (the object-level
        # manipulation gains are for MANIPULATE); the roles' stiffness and damping
        cfg = lock_step_config(dexhand.ControllerConfig())
        cfg.hybrid_stiffness, cfg.hybrid_damping = plan.stiffness, plan.damping
    else:
        cfg = lock_step_config(manipulation_config())
    cfg.object = object
    cfg.gravity = sim.gravity_palm
    ctrl = dexhand.GraspController(sim.hand, cfg)

    motion = cycles * period
    duration = 1.0 + HOLD_BEFORE_MANIPULATE + motion + settle
    # One implementation of the turn for both loops: the Python task samples the C++
    # trajectory the C++ loop runs, so the two runs are the same bits (a numpy Rodrigues
    # and R @ base rounded differently and grew to 9.8 um over a default run).
    wall = time.perf_counter()
    if roles:
        rec, task = run_roles_task(sim, ctrl, plan, axis, amp, period, cycles,
                                   duration, progress)
    else:
        cpp = dexhand.sim.TurnBackAndForth(axis, amp, pivot, period, cycles)
        # The same turn as parameters, for a host in other processes (tasks/host.py).
        spec = TaskTrajectory.turn_back_and_forth(axis, amp, pivot, period, cycles)
        rec, task = run_trajectory_task(sim, ctrl, cpp.sample, cpp, duration, progress, spec=spec)
    wall = time.perf_counter() - wall
    a = rec.arrays
    t = a["t"]
    hold_from = task.t_hold if task.t_hold is not None else t[-1]
    if task.t_manipulate is None:
        raise RuntimeError(f"twiddle {object}: the grasp never reached MANIPULATE")
    i0 = int(np.searchsorted(t, task.t_manipulate))
    R0 = quat_to_matrix(a["object_quaternion_true"][i0])
    rv = rotation_vector(quat_to_matrix(a["object_quaternion_true"]) @ R0.T)
    ang = np.degrees(rv @ axis)
    off = np.degrees(np.linalg.norm(rv - np.outer(rv @ axis, axis), axis=1))
    p = a["object_position_true"]
    if roles:
        ang_ref = np.degrees(task.angle_at(t))
        pos_err = np.full(len(t) - i0, np.nan)  # the roles set no object position reference
    else:
        ref = reference_at(task, t)
        ref_rv = rotation_vector(ref[:, :3, :3] @ task.base[:3, :3].T)
        ang_ref = np.degrees(ref_rv @ axis)
        pos_err = 1e3 * np.linalg.norm((p - p[i0]) - (ref[:, :3, 3] - task.base[:3, 3]), axis=1)[i0:]
    # Seed 004 sec. 5: the angle "found by noting the change in the angle formed by lines
    # between contact points", here the mover's (index) and the follower's (middle)
    # estimated contacts, in the plane normal to the axis, with the fingertips' rolling
    # (twiddle_roles.rolling_contact_angle: the object's material at the contacts moved by
    # the tips' material, from the measured joint angles). Not the fulcrum-mover line: the
    # index and middle slide along the face together (4.2 mm over a +-10 deg roles cycle),
    # which that line reads as a turn (17.8 deg max error against 2.6 for this one, block
    # seed 0, grip 2 N). The line alone reads the rolling as less turn (it moves with the
    # tip centres): 3.99 deg off at +-10 deg with the roles, 3.72 without, against 0.40 and
    # 0.34 for this one (block, seed 0, ROLES_GRASP_CENTER).
    cp = a["status_contact_point"]
    ang_c = np.degrees(rolling_contact_angle(sim.hand, a["q"], cp, 1, 2, axis, i0))
    e = ang[i0:] - ang_ref[i0:]
    # the true angle at the end of each leg (0 -> +amp -> 0 -> -amp -> 0 per cycle)
    legs = 4 * cycles
    ends = [task.t_manipulate + (k + 1) * 0.25 * period for k in range(legs)]
    idx = [min(int(np.searchsorted(t, te)), len(t) - 1) for te in ends]
    angles = [float(ang[j]) for j in idx]
    targets = [float(angle) * v for _ in range(cycles) for v in (1.0, 0.0, -1.0, 0.0)]
    completed = t[-1] - task.t_manipulate >= motion
    pos, neg = float(ang[i0:].max()), float(ang[i0:].min())
    held = bool(np.linalg.norm(p[-1] - p[i0]) < 0.005 and a["status_num_contacts"][-1] >= 2)
    result = TwiddleResult(
        object=object, amplitude_deg=float(angle), period_s=period, cycles=cycles,
        duration=duration, held=held, completed=bool(completed),
        achieved_pos_deg=pos, achieved_neg_deg=neg, ratio=min(pos, -neg) / angle,
        rms_angle_error_deg=float(np.sqrt(np.mean(e ** 2))), max_angle_error_deg=float(np.abs(e).max()),
        off_axis_rotation_max_deg=float(off[i0:].max()),
        rms_position_error_mm=float(np.sqrt(np.mean(pos_err ** 2))),
        roles=bool(roles), angles_deg=angles, leg_targets_deg=targets,
        estimate_error_deg=float(np.abs(ang_c[i0:] - ang[i0:]).max()),
        final_angle_deg=float(ang[-1]),
        contact_angle_pos_deg=float(ang_c[i0:].max()), contact_angle_neg_deg=float(ang_c[i0:].min()),
        closing_time_s=float(hold_from - t[0]), t_manipulate=float(task.t_manipulate),
        real_time_factor=float(duration / wall), axis=axis, recording=rec, angle=ang,
        angle_ref=ang_ref, angle_contacts=ang_c, **controller_counters(a, i0))
    if plot is not None:
        plot_twiddle(result, Path(plot))
    sim.close()
    return result


def run_roles_task(sim, ctrl, plan: RolePlan, axis, amp: float, period: float, cycles: int,
                   duration: float, progress: bool = False):
    """The roles twiddle on the current host (tasks/host.py RolesPlan): in-process
    twiddle_roles.RolesTwiddleTask in the Python per-tick loop; over LCM the same role
    object beside dexhand-daemon. Returns (recording, task or run)."""
    from .host import RolesPlan, current_host

    roles = RolesPlan(plan, tuple(float(x) for x in axis), float(amp),
                      lambda s: back_and_forth(s, period, cycles))
    return current_host().run_roles(sim, ctrl, roles, duration, progress)


#: A twiddle meets its target when both signed extremes reach this share of the amplitude.
TWIDDLE_REACHED_SHARE = 0.8
#: Issue 14's goal for the twiddle (seed 004 sec. 6.2, 60 deg back and forth): the true
#: rotation about the other two axes under this (deg) ...
TWIDDLE_OFF_AXIS_DEG = 3.0
#: ... the RMS of the true angle about the axis less the reference under this (deg) ...
TWIDDLE_RMS_DEG = 1.0
#: ... and the contact-based estimate within this of the true angle, at every tick (deg).
TWIDDLE_ESTIMATE_DEG = 2.0


def twiddle_summary(result: TwiddleResult, seed: int, mass: float | None = None,
                    tension_noise: float | None = None, size: float | None = None) -> dict:
    """The twiddle run as a JSON-able dict (registry.COMMON_KEYS plus the twiddle's numbers).

    completed: the trajectory ran to its end, the object is held, both extremes reached
    TWIDDLE_REACHED_SHARE of the amplitude (ratio), and the goal's off-axis, RMS and
    estimate tolerances (TWIDDLE_OFF_AXIS_DEG, TWIDDLE_RMS_DEG, TWIDDLE_ESTIMATE_DEG) are
    met (else outcome "missed", e.g. a jam); outcome dropped when not held.
    angles_deg: the true angle at the end of each leg (0 -> +a -> 0 -> -a -> 0 per cycle),
    comma-joined, leg_targets_deg the reference there; estimate_error_deg: the largest |contact-line
    estimate - true angle| over MANIPULATE; off_axis_deg: off_axis_rotation_max_deg."""
    a = result.recording.arrays
    i0 = min(int(np.searchsorted(a["t"], result.t_manipulate)), len(a["t"]) - 1)
    completed = (result.completed and result.held and result.ratio >= TWIDDLE_REACHED_SHARE
                 and result.off_axis_rotation_max_deg < TWIDDLE_OFF_AXIS_DEG
                 and result.rms_angle_error_deg < TWIDDLE_RMS_DEG
                 and result.estimate_error_deg < TWIDDLE_ESTIMATE_DEG)
    outcome = "dropped" if not result.held else "held" if completed else "missed"
    d = common_summary("twiddle", result.object, seed, result, a, i0, completed, outcome)
    d.update(amplitude_deg=result.amplitude_deg, period_s=result.period_s,
             cycles=result.cycles, duration=result.duration,
             trajectory_ran=bool(result.completed), ratio=float(result.ratio),
             achieved_pos_deg=result.achieved_pos_deg, achieved_neg_deg=result.achieved_neg_deg,
             rms_angle_error_deg=result.rms_angle_error_deg,
             max_angle_error_deg=result.max_angle_error_deg,
             off_axis_rotation_max_deg=result.off_axis_rotation_max_deg,
             rms_position_error_mm=result.rms_position_error_mm,
             final_angle_deg=result.final_angle_deg, closing_time_s=result.closing_time_s,
             # flat values for a sweep row: comma-joined, as pinch's levels_m
             roles=bool(result.roles), angles_deg=",".join(f"{x:.3f}" for x in result.angles_deg),
             leg_targets_deg=",".join(f"{x:.1f}" for x in result.leg_targets_deg),
             estimate_error_deg=float(result.estimate_error_deg),
             off_axis_deg=float(result.off_axis_rotation_max_deg))
    d.update(mass=mass, tension_noise=tension_noise, size=size)  # the plant's, as given
    from .task_cli import with_missed

    return with_missed(d)


def run_twiddle_summary(object: str = "block", angle: float = 10.0, period: float = 4.0,
                        cycles: int = 1, seed: int = 0, mass: float | None = None,
                        tension_noise: float | None = None, size: float | None = None,
                        roles: bool = False) -> dict:
    """run_twiddle with these parameters (no plot), as twiddle_summary's dict."""
    return twiddle_summary(run_twiddle(object=object, angle=angle, period=period, cycles=cycles,
                                       seed=seed, mass=mass, tension_noise=tension_noise,
                                       size=size, roles=roles),
                           seed, mass, tension_noise, size)


register_task(TaskSpec("twiddle", run_twiddle_summary, (
    TaskParam("object", "block", str, "--object"),
    TaskParam("angle", 10.0, float, "--angle", "deg amplitude"),
    TaskParam("period", 4.0, float, "--period", "s per cycle"),
    TaskParam("cycles", 1, int, "--cycles"),
    TaskParam("seed", 0, int, "--seed"),
    *PLANT_PARAMS,
), doc="rotate the grasped object back and forth"))


def plot_twiddle(result: TwiddleResult, path: Path) -> Path:
    """Angle (reference, true, from the contacts), tangential contact forces, grip."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    a = result.recording.arrays
    t = a["t"]
    fig, ax = plt.subplots(3, 1, figsize=(8, 7.5), sharex=True)
    ax[0].plot(t, result.angle_ref, "k--", label="reference")
    ax[0].plot(t, result.angle, "C0", label="true")
    ax[0].plot(t, result.angle_contacts, "C1", lw=0.8, label="index-middle contacts, rolling (est.)")
    ax[0].set_ylabel("rotation about the axis (deg)")
    ax[0].legend(loc="upper right", fontsize=8)
    f = a["status_force"]
    for k, n in enumerate(FINGERS):
        ax[1].plot(t, f[:, k, 2], label=f"{n} f_z (est.)")
    ax[1].set_ylabel("contact force along palm z (N)")
    ax[1].legend(loc="upper right", fontsize=8)
    grip_panel(ax[2], a)
    ax[2].set_xlabel("time (s)")
    title = (f"twiddle {result.object}: +-{result.amplitude_deg:.0f} deg, reached "
             f"{result.achieved_pos_deg:+.1f} / {result.achieved_neg_deg:+.1f} deg, "
             f"{'held' if result.held else 'dropped'}")
    return finish_figure(fig, ax, result.t_manipulate, title, path)
