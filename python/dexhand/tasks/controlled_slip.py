"""The controlled-slip task (seed 000, Brock 1987): choose the grip so that the object
slips the way we want, and check in simulation that the predicted constraint state is
what happens.

The grasp: the block between the thumb (one face) and the index and middle (the other
face), the palm up, the load along palm -z (gravity, 1.38 N, plus a pull ramped on):
tangent to all three contacts. Seen in the grasp plane (palm x, z) it is seed 000's
sec. 7.2 example: two point contacts with friction on opposite faces (the index and
middle merged into one planar contact at their force-weighted mean point, with their
summed normal force). Reference frame of the analysis: origin at the object's centre of
mass, X = palm x, Y = palm z, Z = -palm y (SlipGrasp planar: the X-Y plane).

The analysis (dexhand.slip, all from the grasp as measured in the simulator just before
the grip is lowered: contact points, face normals, normal forces; mu the simulator's):
- contact types from the contact wrenches (eq. 5.9 + 6.2): 2 stick, 3 slide, 4 lost;
- the motion each state leaves under the load (eq. 3.2, 2.43): [2, 2] held; [3, 3] two
  sliding faces leave more than one twist (the slide along the load and rotations about
  points of the contact line); the rotations are blocked at second order by the flat
  faces (eq. 2.42 on the cone's generators, narrow_by_finite_motion below), which leaves
  the one twist: translation along the load;
- grasp_force_range: the grip band in which the grasp is in the desired state.

The task: close and hold at ``hold_grip``, ramp the pull on (still held, [2, 2]), then
lower the grip (the slip reflex's raise off: it judges but never raises) to the grip the
analysis picks inside the desired band (``desired='slide'``: [3, 3], the block slides
along the load; ``desired='hold'``: [2, 2], it stays), and, for the slide, raise the
grip back to ``hold_grip`` when the block has slid ``target_distance`` in the hand.

Load sharing (what eq. 5.9 gives and what the simulator does): the two planar contacts
lie on one line through (1 mm from) the centre of mass, so moment balance alone splits the
tangential load in halves between the thumb and the pair of fingers, whatever the springs;
the simulator agrees (grip 2 N, 2.88 N load: thumb 1.45, index + middle 1.43 N tangential;
|f_t|/f_n 0.48, 0.49, 0.48). A contact slides when load / 2 >= mu F_i, so the held
boundary is set by the smaller normal force of the two; the measured thumb and finger
normal forces differ by about 1 % (the faces tilt 1.5 deg in the hand), which leaves a
narrow [2, 3] band between [3, 3] and [2, 2] in the map.

What is measured against it: each contact's drift in the object frame (true contact
point, from the lowering on): over SLIDE_DRIFT_M it slid (3), else it stuck (2); a contact
with no touching point at the end is lost (4). The obtained twist is the object's true
motion in the palm frame over the slip, compared with the predicted twist's axis.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np

import dexhand
from dexhand.sim import Ramp

from .registry import TaskParam, TaskSpec, common_summary, register_task
from .report import ControllerCounters, controller_counters, finish_figure, lock_step_config

#: Contact drift in the object frame (m) beyond which the simulated contact slid. A held
#: block's contacts drift 0.1-0.6 mm under the full load here (the fingertips roll).
SLIDE_DRIFT_M = 0.002
#: Object speed (m/s, true, palm frame) that marks the onset of the slide while the grip is
#: lowered. Seed 0: 10 mm/s is passed at grip 1.364 N (predicted 1.370 N); 3 mm/s at 1.411 N,
#: in the creep just above the boundary (a held run at 1.41 N moves 1-2 mm at up to 20 mm/s).
ONSET_SPEED_M_S = 0.01
#: Desired states by name, as the thesis's contact type numbers (thumb, fingers).
DESIRED = {"slide": (3, 3), "slide-y": (3, 3), "hold": (2, 2)}
#: Palm frame -> the analysis's frame for the block (X = palm x, Y = palm z, Z = -palm y).
PALM_TO_REF = np.array([[1.0, 0, 0], [0, 0, 1.0], [0, -1.0, 0]])


@dataclasses.dataclass(frozen=True)
class SlideObject:
    """A slide the task is modelled for: the grasp plane of the planar analysis (it holds
    the contact line, palm x, and the slide) and the desired slide (palm frame)."""

    name: str
    #: palm frame -> the analysis frame: X = palm x (the contact line), Y = minus the
    #: desired slide, Z = X x Y (out of the grasp plane).
    palm_to_ref: np.ndarray
    #: unit direction of the desired slide of the object in the hand (palm frame).
    slide_palm: np.ndarray
    #: the contacts are on a cylinder's side (normals radial), else on a box's faces.
    cylinder: bool


#: The block's slides between its faces (sec. 7.2), by the desired name: 'slide' (and
#: 'hold') along palm -z, across its 60 mm width, with the palm up (eq. 3.7 for -z: theta
#: = phi = 0); 'slide-y' along palm -y, its 130 mm length, which eq. 3.7 serves by turning
#: the hand 90 deg about palm x (theta = 90 deg: palm y down), the grasp plane palm x-y.
#: In both planes the index and middle merge into one contact at their force-weighted mean
#: point (palm y -13.5 mm, the thumb's): the two contacts lie on one line through the
#: centre of mass, normal to the load.
SLIDE_OBJECTS = {
    "slide": SlideObject("slide", PALM_TO_REF, np.array([0.0, 0.0, -1.0]), False),
    "slide-y": SlideObject("slide-y", np.eye(3), np.array([0.0, -1.0, 0.0]), False),
}
SLIDE_OBJECTS["hold"] = SLIDE_OBJECTS["slide"]


def gravity_strategy_wrist(slide_palm) -> tuple[float, float, np.ndarray]:
    """Seed 000 eq. 3.5-3.7 for the desired slide (a translation along ``slide_palm``, at
    the centroid, object frame = palm frame as the hand holds it): the hand angles theta,
    phi (rad) at which gravity does the most work along it, and the wrist quaternion
    (w, x, y, z, palm in the world) that realises them (R = Rx(theta) Ry(-phi),
    slip.gravity_hand_rotation): gravity in the palm frame is then along the slide."""
    from dexhand import slip

    tw = np.concatenate([np.asarray(slide_palm, dtype=float), np.zeros(3)])
    ga = slip.gravity_strategy_angles(tw)
    # theta = +-90 deg leaves phi free (cos theta = 0 in eq. 3.5; atan2(-0.0, -0.0) gives
    # -180 deg): take phi = 0, the smaller turn.
    phi = 0.0 if abs(math.cos(ga.theta)) < 1e-12 else ga.phi
    return ga.theta, phi, _matrix_quat(np.asarray(slip.gravity_hand_rotation(ga.theta, phi)))


def _matrix_quat(R) -> np.ndarray:
    """Rotation matrix -> unit quaternion (w, x, y, z), w >= 0 (Shepperd's method)."""
    R = np.asarray(R, dtype=float)
    t = np.trace(R)
    if t > 0:
        s = 2.0 * math.sqrt(1.0 + t)
        q = [0.25 * s, (R[2, 1] - R[1, 2]) / s, (R[0, 2] - R[2, 0]) / s, (R[1, 0] - R[0, 1]) / s]
    else:
        i = int(np.argmax(np.diag(R)))
        j, k = (i + 1) % 3, (i + 2) % 3
        s = 2.0 * math.sqrt(max(1.0 + R[i, i] - R[j, j] - R[k, k], 1e-300))
        q = [0.0] * 4
        q[0] = (R[k, j] - R[j, k]) / s
        q[1 + i] = 0.25 * s
        q[1 + j] = (R[j, i] + R[i, j]) / s
        q[1 + k] = (R[k, i] + R[i, k]) / s
    q = np.array(q)
    return q * (1.0 if q[0] >= 0 else -1.0) / np.linalg.norm(q)
#: Fingertip stiffness of the prediction (eq. 5.1; contact frame x, y tangent, z normal):
#: tangential, normal (N/m), and about the normal (N m/rad). The states do not depend on
#: them here (moment balance sets the shares, module doc); they only make K invertible.
K_T = 1000.0
K_N = 2000.0
K_TWIST = 0.05
#: The controller's friction cones in this task (ControllerConfig.mu; see _controller_config).
CONTROLLER_MU = 2.0
#: How early the grip is raised before the target distance, in seconds of the current
#: sliding speed (_LowerThenRaise).
RAISE_LEAD_S = 0.02
#: Clearance tolerance of the finite-motion check (m; dexhand.slip.narrow_by_finite_motion):
#: above rounding (a translation along a face: +-1.6e-16 m), far below the second-order
#: penetration of a rotation (7.5e-9 m at a 1 mrad step, 15 mm arm).
FINITE_TOL_M = 1e-12


def _quat_matrix(q) -> np.ndarray:
    w, x, y, z = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


@dataclasses.dataclass
class MeasuredGrasp:
    """The planar grasp as the simulator has it at one tick (reference frame above)."""

    points: np.ndarray        # 2 x 3, m: thumb, fingers (force-weighted mean of index, middle)
    normals: np.ndarray       # 2 x 3, outward unit face normals
    normal_forces: np.ndarray  # 2, N (thumb; index + middle)
    grip: float               # the controller's grip at that tick, N
    mu: float
    weight: np.ndarray        # 3, N: gravity on the object, palm frame
    palm_to_ref: np.ndarray = dataclasses.field(default_factory=lambda: PALM_TO_REF.copy())

    def scaled(self, grip: float) -> np.ndarray:
        """The normal forces at another grip: measured proportional (grip 2 N: thumb 3.02,
        index + middle 2.98 N; 4 N: 6.0, 5.9)."""
        return self.normal_forces * (grip / self.grip)


def measure_grasp(a: dict, i: int, mu: float, mass: float, gravity_palm,
                  obj: SlideObject | None = None) -> MeasuredGrasp:
    """The planar grasp at tick ``i`` of a recording's arrays ``a`` (true values), in the
    analysis frame of ``obj`` (default: the block)."""
    obj = obj or SLIDE_OBJECTS["slide"]
    p = a["object_position_true"][i]
    R = _quat_matrix(a["object_quaternion_true"][i])
    cp = a["contact_point_true"][i, :3]
    fn = a["contact_normal_force_true"][i, :3]
    if not np.all(a["contact_count"][i, :3] > 0):
        raise RuntimeError(f"controlled-slip: a grasp finger is not touching at t = "
                           f"{a['t'][i]:.3f} s (contact counts {a['contact_count'][i, :3]})")
    fingers = (fn[1] * cp[1] + fn[2] * cp[2]) / (fn[1] + fn[2])
    pts = np.array([cp[0] - p, fingers - p])
    if obj.cylinder:
        # The side's outward normal at each contact: radial from the axis (object z).
        axis = R[:, 2]
        rad = [pts[j] - (pts[j] @ axis) * axis for j in range(2)]
        normals = np.array([r / np.linalg.norm(r) for r in rad])
    else:
        # The face normal: the object axis closest to palm x, outward on each contact's side.
        k = int(np.argmax(np.abs(R[0, :])))
        ax = R[:, k]
        normals = np.array([ax * np.sign(ax @ pts[j]) for j in range(2)])
    T = obj.palm_to_ref
    return MeasuredGrasp(points=pts @ T.T, normals=normals @ T.T,
                         normal_forces=np.array([fn[0], fn[1] + fn[2]]),
                         grip=float(a["status_grip"][i]), mu=mu,
                         weight=mass * np.asarray(gravity_palm, dtype=float), palm_to_ref=T.copy())


def measure_grasp_truth(truth: dict, grip: float, mu: float, mass: float,
                        gravity_palm, obj: SlideObject | None = None) -> MeasuredGrasp:
    """measure_grasp on one tick's Simulation.truth() (palm frame)."""
    a = {"object_position_true": truth["object_position"][None],
         "object_quaternion_true": truth["object_quaternion"][None],
         "contact_point_true": truth["contact_point"][None],
         "contact_normal_force_true": truth["contact_normal_force"][None],
         "contact_count": truth["contact_count"][None], "status_grip": np.array([grip]),
         "t": np.array([math.nan])}
    return measure_grasp(a, 0, mu, mass, gravity_palm, obj)


def slip_grasp(m: MeasuredGrasp) -> "dexhand.slip.SlipGrasp":
    """The dexhand.slip SlipGrasp of ``m`` (planar, flat faces, the simulator's mu)."""
    from dexhand import slip

    k = np.array([K_T, K_T, K_N, 0, 0, K_TWIST])
    contacts = [slip.make_slip_contact(m.points[j], m.normals[j], k, m.mu, 0.0,
                                       slip.LocalSurface.plane()) for j in range(2)]
    return slip.SlipGrasp(contacts, planar=True)


def load_wrench(m: MeasuredGrasp, pull_palm) -> np.ndarray:
    """Gravity plus the pull (palm frame, at the centre of mass) in the reference frame."""
    f = m.palm_to_ref @ (m.weight + np.asarray(pull_palm, dtype=float))
    return np.concatenate([f, np.zeros(3)])


def grasp_wrenches(normal_forces) -> list:
    """Contact-frame grasp wrenches: the finger pushes along the contact's -z."""
    return [np.array([0, 0, -float(F), 0, 0, 0]) for F in normal_forces]


@dataclasses.dataclass
class Prediction:
    state: tuple            # thesis numbers (thumb, fingers)
    outcome: str            # held, unique, multiple
    twist: np.ndarray | None  # unit twist [v; w] in the reference frame (unique or narrowed)
    narrowed: bool          # the twist came from narrow_by_finite_motion


def predict(m: MeasuredGrasp, grip: float, pull_palm) -> Prediction:
    """The constraint state and its motion at ``grip`` under gravity + ``pull_palm``."""
    from dexhand import slip

    F = m.scaled(grip)
    g = slip_grasp(m)
    w = load_wrench(m, pull_palm)
    state = slip.constraint_state(g, grasp_wrenches(F), w)
    types = [slip.contact_type(c) for c in state]
    mo = slip.state_motion(g, types, w)
    out = {0: "held", 1: "unique", 2: "multiple"}[int(mo.outcome.value)]
    twist, narrowed = None, False
    if out == "unique":
        twist = np.asarray(mo.twist) / np.linalg.norm(mo.twist)
    elif out == "multiple":
        twist = slip.narrow_by_finite_motion(g, types, slip.slip_motion(
            slip.grasp_permissible_twists(g, types), w), FINITE_TOL_M)
        narrowed = twist is not None
    return Prediction(tuple(int(c) for c in state), out, twist, narrowed)


def grip_band(m: MeasuredGrasp, pull_palm, desired, lo: float, hi: float) -> list:
    """grasp_force_range in grip units: the grips in [lo, hi] (N) at which the grasp is
    in ``desired``. The magnitude m_g is the total normal force, linear in the grip."""
    from dexhand import slip

    total = float(m.normal_forces.sum())
    unit = m.normal_forces / total
    g = slip_grasp(m)
    per_grip = total / m.grip
    out = slip.grasp_force_range(g, grasp_wrenches(unit), load_wrench(m, pull_palm), desired,
                                 lo * per_grip, hi * per_grip)
    return [(a / per_grip, b / per_grip) for a, b in out]


def simulated_state(a: dict, i0: int, i1: int) -> tuple[tuple, np.ndarray]:
    """(thumb, fingers) contact types from the object-frame drift of the true contact
    points between ticks i0 and i1, and each grasp finger's drift (m)."""
    def obj(i, k):
        return _quat_matrix(a["object_quaternion_true"][i]).T @ (
            a["contact_point_true"][i, k] - a["object_position_true"][i])

    drift = np.zeros(3)
    lost = np.zeros(3, dtype=bool)
    for k in range(3):
        lost[k] = a["contact_count"][i1, k] == 0
        if not lost[k]:
            drift[k] = np.linalg.norm(obj(i1, k) - obj(i0, k))
    return state_from_drift(drift, lost), drift


def state_from_drift(drift, lost) -> tuple:
    """(thumb, fingers) types from the three grasp fingers' object-frame drift (m) and
    whether each lost contact: 4 lost (the fingers: both), 3 slid, 2 stuck."""
    thumb = 4 if lost[0] else (3 if drift[0] > SLIDE_DRIFT_M else 2)
    fingers = (4 if lost[1] and lost[2] else
               3 if max(d for d, l in zip(drift[1:], lost[1:]) if not l) > SLIDE_DRIFT_M else 2)
    return thumb, fingers


@dataclasses.dataclass
class ControlledSlipResult(ControllerCounters):
    object: str
    seed: int
    desired: str
    desired_state: tuple
    pull_n: float
    hold_grip_n: float
    slip_grip_n: float
    grip_chosen: bool                 # slip_grip_n chosen by the analysis (not given)
    predicted_band_n: list            # grips at which the desired state is predicted
    predicted_onset_n: float          # grip at which the held state ends (nan: none)
    onset_n: float                    # grip when the object first moved at ONSET_SPEED_M_S
    predicted_state: tuple
    predicted_outcome: str
    predicted_twist: list | None
    simulated_state: tuple
    drift_mm: list                    # thumb, index, middle
    obtained_twist: list              # object motion [v (m); angle-axis (rad)], palm frame
    twist_axis_error_deg: float       # between predicted and obtained translation (nan: n/a)
    #: The gravity strategy (eq. 3.5-3.7) as applied: the hand angles theta, phi (deg) the
    #: wrist was set to for the desired slide (the block: 0, 0, palm up; the pen: 90, 0,
    #: palm y down), the share of the most work gravity could do on the predicted twist that
    #: it does in that hand (1: gravity along it; nan: no twist), and the angle (deg)
    #: between the obtained motion and gravity in the palm frame (nan: no motion).
    gravity_theta_deg: float
    gravity_phi_deg: float
    gravity_work_share: float
    gravity_axis_error_deg: float
    gravity_palm: list                # m/s^2, palm frame, as the wrist was set
    slide_palm: list                  # the desired slide direction, palm frame
    target_distance_m: float
    slid_distance_m: float            # the object's motion in the hand, from lowering on
    final_distance_m: float
    unwanted_slip: bool               # a slip other than the desired one happened
    held: bool
    real_time_factor: float
    missed: list = dataclasses.field(default_factory=list)
    recording: object = dataclasses.field(repr=False, default=None)
    t_hold: float = 0.0
    t_lower: float = 0.0
    t_raise: float | None = None

    @property
    def ok(self) -> bool:
        return not self.missed

    def lines(self) -> list[str]:
        band = ", ".join(f"{a:.2f}-{b:.2f}" for a, b in self.predicted_band_n) or "none"
        tw = ("none" if self.predicted_twist is None else
              "[" + ", ".join(f"{x:+.2f}" for x in self.predicted_twist) + "]")
        return [
            f"controlled-slip {self.object}: desired {self.desired} {list(self.desired_state)}, "
            f"pull {self.pull_n:.2f} N along palm {_dir(self.slide_palm)}, gravity "
            f"({_dir(self.gravity_palm)}) too: the wrist set by eq. 3.7, theta "
            f"{self.gravity_theta_deg:.1f} deg, phi {self.gravity_phi_deg:.1f} deg",
            f"  predicted grip band {band} N; grip {'chosen' if self.grip_chosen else 'given'} "
            f"{self.slip_grip_n:.2f} N (held at {self.hold_grip_n:.2f} N)",
            f"  predicted onset {self.predicted_onset_n:.2f} N, simulated onset {self.onset_n:.2f} N",
            f"  predicted state {list(self.predicted_state)} ({self.predicted_outcome}), twist {tw}"
            f"; simulated state {list(self.simulated_state)}, drift "
            + ", ".join(f"{d:.1f}" for d in self.drift_mm) + " mm",
            f"  twist axis error {self.twist_axis_error_deg:.1f} deg; slid "
            f"{1e3 * self.slid_distance_m:.1f} mm, final {1e3 * self.final_distance_m:.1f} mm"
            + (f" (target {1e3 * self.target_distance_m:.1f} mm)" if self.target_distance_m else "")
            + f"; unwanted slip: {'yes' if self.unwanted_slip else 'no'}",
            f"  gravity strategy: {100 * self.gravity_work_share:.2f} % of the most work gravity "
            f"can do on the predicted twist; obtained motion {self.gravity_axis_error_deg:.1f} deg "
            f"from gravity",
            *self.counter_lines(),
            *(f"  MISSED: {m}" for m in self.missed),
        ]


def _dir(v) -> str:
    """A palm-frame direction as text: '-z', or the vector when not along an axis."""
    v = np.asarray(v, dtype=float)
    k = int(np.argmax(np.abs(v)))
    if abs(v[k]) > 0.999 * np.linalg.norm(v):
        return ("-" if v[k] < 0 else "+") + "xyz"[k]
    return "[" + ", ".join(f"{x:+.2f}" for x in v / np.linalg.norm(v)) + "]"


def _check(**kw) -> None:
    for k, v in kw.items():
        if v is not None and not (np.isfinite(v) and v >= 0):
            raise ValueError(f"controlled-slip: {k} must be a finite number >= 0, got {v!r}")


class _LowerThenRaise:
    """After HOLD: ramp the grip from hold to slip grip over ``lower_s``; once the object
    has moved ``target`` (m) in the palm frame from where lowering began, raise it back."""

    def __init__(self, sim, hold_grip, slip_grip, lower_s, target):
        self.sim, self.hold, self.slip, self.lower_s, self.target = sim, hold_grip, slip_grip, lower_s, target
        self.t0 = None
        self.p0 = None
        self.t_raise = None

    def __call__(self, task, t):
        c = task.controller
        p = np.asarray(self.sim.truth()["object_position"])
        if self.t0 is None:
            self.t0, self.p0 = t, p
        v = np.asarray(self.sim.truth()["object_linear_velocity"])
        # Raised RAISE_LEAD_S early: the grip takes ~20 ms to stop a block sliding at
        # 140 mm/s (measured, seed 0: 3 mm past the target without the lead).
        if (self.t_raise is None and self.target
                and np.linalg.norm(p - self.p0) + RAISE_LEAD_S * np.linalg.norm(v) >= self.target):
            self.t_raise = t
        if self.t_raise is not None:
            c.set_grip(self.hold)
        else:
            s = min(1.0, (t - self.t0) / self.lower_s)
            c.set_grip(self.hold + s * (self.slip - self.hold))


#: CONSTRAINT_STATE is published every this many ticks (100 Hz of simulated time, the rate
#: of GRASP_STATUS; each message costs one analysis, about 1 ms).
PUBLISH_TICKS = 10
CHANNEL = "CONSTRAINT_STATE"


class StatePublisher:
    """Publishes constraint_state_t on CONSTRAINT_STATE from the task's tick: the analysis
    on the grasp as it is at that tick (measured contacts and normal forces, the grip now)
    and the state observed since the reference tick (``reset`` moves it)."""

    def __init__(self, lc, mu: float, mass: float, gravity_palm, pull_palm, desired, band,
                 obj: SlideObject | None = None):
        self.obj = obj or SLIDE_OBJECTS["slide"]
        self.lc, self.mu, self.mass, self.g = lc, mu, mass, np.asarray(gravity_palm, dtype=float)
        self.pull = np.asarray(pull_palm, dtype=float)
        self.desired, self.band = desired, band
        self.ref = None
        self.count = 0
        self.tick = 0

    def reset(self, truth) -> None:
        self.ref = self._object_points(truth)

    @staticmethod
    def _object_points(tr) -> np.ndarray:
        R = _quat_matrix(tr["object_quaternion"])
        return (np.asarray(tr["contact_point"])[:3] - tr["object_position"]) @ R

    def __call__(self, truth, grip: float, t: float) -> None:
        if self.ref is None:
            self.reset(truth)
        self.tick += 1
        if (self.tick - 1) % PUBLISH_TICKS:
            return
        from dexhand_lcm import constraint_state_t

        msg = constraint_state_t()
        msg.utime = int(round(t * 1e6))
        msg.grip = float(grip)
        msg.num_contacts = 2
        lost = np.asarray(truth["contact_count"])[:3] == 0
        drift = np.where(lost, 0.0,
                         np.linalg.norm(self._object_points(truth) - self.ref, axis=1))
        observed = state_from_drift(drift, lost)
        msg.observed = list(observed)
        msg.observed_code = code(observed)
        try:
            m = measure_grasp_truth(truth, grip, self.mu, self.mass, self.g, self.obj)
            pr = predict(m, grip, self.pull)
            msg.predicted = list(pr.state)
            msg.predicted_code = code(pr.state)
            msg.outcome = {"held": 0, "unique": 1, "multiple": 2}[pr.outcome]
            msg.narrowed = bool(pr.narrowed)
            if pr.twist is not None:
                msg.twist = [float(x) for x in to_palm(m, pr.twist)]
        except RuntimeError:  # a finger off the object: nothing to analyse
            msg.predicted = [4, 4]
            msg.predicted_code = 44
            msg.outcome = constraint_state_t.OUTCOME_MULTIPLE_TWISTS
        msg.desired_code = code(self.desired)
        lo, hi = max(self.band, key=lambda ab: ab[1] - ab[0]) if self.band else (math.nan, math.nan)
        msg.band_lo, msg.band_hi = float(lo), float(hi)
        self.lc.publish(CHANNEL, msg.encode())
        self.count += 1


def to_palm(m: MeasuredGrasp, twist) -> np.ndarray:
    """A twist [v; w] of the analysis frame in the palm frame."""
    T = m.palm_to_ref.T
    return np.concatenate([T @ np.asarray(twist)[:3], T @ np.asarray(twist)[3:]])


def _task_sim(object: str, seed: int, desired: str = "slide"):
    """The task's simulation, the wrist turned by the gravity strategy for the desired
    slide (gravity_strategy_wrist; 'slide' and 'hold': palm up, the identity)."""
    from dexhand.sim import Simulation

    _, _, q = gravity_strategy_wrist(SLIDE_OBJECTS[desired].slide_palm)
    return Simulation(object=object, seed=seed, wrist_quaternion=tuple(q))


def _controller_config(hold_grip: float):
    cfg = lock_step_config(dexhand.ControllerConfig())
    cfg.grip = hold_grip
    # The slip reflex off: it would raise the grip (raise_rate) and, while a finger
    # fires, hold it from decaying toward the nominal grip we set (slip_reflex.cpp);
    # a threshold over any ratio and a fast decay make the grip follow set_grip.
    cfg.slip.raise_rate = 0.0
    cfg.slip.threshold = 4.99
    cfg.slip.decay_rate = 1000.0
    # The force distribution raises the normal forces until the load it knows (gravity,
    # the object law's correction) fits its friction cones (mu 0.3 by default): at grip
    # 0.65 N it kept 5.4 N total normal force and the block held. Cones of mu 2 never
    # bind here, so the grip sets the grasp force, as the analysis assumes.
    cfg.mu = CONTROLLER_MU
    return cfg


def _start(sim, object, hold_grip, pull_palm, pull_start, ramp):
    from .grasp_task import GraspTask

    cfg = _controller_config(hold_grip)
    cfg.object = object
    cfg.gravity = sim.gravity_palm
    task = GraspTask(dexhand.GraspController(sim.hand, cfg), hold_before_then=0.0)
    sim.add_disturbance(Ramp(force=tuple(pull_palm), start=pull_start, duration=ramp,
                             frame="palm"))
    return task


def measure_under_load(object: str = "block", pull: float = 1.0, hold_grip: float = 4.0,
                       seed: int = 0, pull_start: float = 0.1, ramp: float = 0.3,
                       lower_start: float = 0.6, desired: str = "slide") -> MeasuredGrasp:
    """The grasp of the task's first ``lower_start`` s (closed, held at ``hold_grip``, the
    pull ramped on), measured at its last tick; mu is the simulator's (the object's lateral
    friction times the hand links' 1.0). ``desired`` picks the wrist and the pull's
    direction (SLIDE_OBJECTS)."""
    import pybullet as pb

    sim = _task_sim(object, seed, desired)
    try:
        mu = float(pb.getDynamicsInfo(sim.object_id, -1, physicsClientId=sim.world.client)[1])
        obj = SLIDE_OBJECTS[desired]
        rec = sim.run(_start(sim, object, hold_grip, pull * obj.slide_palm, pull_start,
                             ramp), duration=lower_start)
        return measure_grasp(rec.arrays, len(rec.arrays["t"]) - 1, mu, sim.object_mass,
                             sim.gravity_palm, obj)
    finally:
        sim.close()


def run_controlled_slip(object: str = "block", desired: str = "slide", pull: float = 1.0,
                        hold_grip: float = 4.0, slip_grip: float | None = None,
                        target_distance: float = 0.01, pull_start: float = 0.1,
                        ramp: float = 0.3, lower_start: float = 0.6, lower_s: float = 0.5,
                        duration: float = 2.0, seed: int = 0, plot: str | Path | None = None,
                        progress: bool = False, lcm_url: str | None = None,
                        lcm=None) -> ControlledSlipResult:
    """Hold ``object``, pull it along palm -z with ``pull`` N (ramped from ``pull_start``
    over ``ramp`` s), then from ``lower_start`` lower the grip over ``lower_s`` s to
    ``slip_grip`` (None: chosen by the analysis inside the ``desired`` band) and, for a
    slide, raise it back to ``hold_grip`` after ``target_distance`` m (0: never).

    Targets (``missed``): the simulated state is the predicted one; for 'slide' the
    predicted twist's axis within 20 deg of the obtained motion and the final distance
    within 5 mm of the target, held again at the end; no unwanted slip.

    ``lcm_url`` (ttl=0, or memq://) or an ``lcm`` instance: publish constraint_state_t on
    CONSTRAINT_STATE every PUBLISH_TICKS ticks from HOLD on (StatePublisher)."""
    import time

    if object != "block":
        raise ValueError(f"controlled-slip: only the block is modelled (two flat faces, seed "
                         f"000 sec. 7.2); got object {object!r} (the can and the pen: dexhand run "
                         f"controlled-pinch)")
    if desired not in DESIRED:
        raise ValueError(f"controlled-slip: desired must be one of {', '.join(DESIRED)}, "
                         f"got {desired!r}")
    _check(pull=pull, hold_grip=hold_grip, slip_grip=slip_grip, target_distance=target_distance,
           pull_start=pull_start, ramp=ramp, lower_start=lower_start, lower_s=lower_s,
           duration=duration)
    if not (0.3 <= hold_grip <= 10.0):
        raise ValueError(f"controlled-slip: hold_grip must be in [0.3, 10] N, got {hold_grip}")
    if slip_grip is not None and not (0.3 <= slip_grip <= 10.0):
        raise ValueError(f"controlled-slip: slip_grip must be in [0.3, 10] N (the "
                         f"controller's f_min is 0.3 N), got {slip_grip}")
    if not (pull_start + ramp < lower_start and lower_start + lower_s < duration and ramp > 0
            and lower_s > 0):
        raise ValueError("controlled-slip: need pull_start + ramp < lower_start and "
                         "lower_start + lower_s < duration, ramp and lower_s > 0")
    obj = SLIDE_OBJECTS[desired]
    pull_palm = pull * obj.slide_palm
    want = DESIRED[desired]
    if lcm is None and lcm_url is not None:
        import lcm as lcm_module

        from dexhand.bus.udpm import check_url

        lcm = lcm_module.LCM(check_url(lcm_url))  # a URL without ttl=0: before anything runs

    # 1. The grasp as it is under the load, before lowering: a short run of the same seed.
    m = measure_under_load(object, pull, hold_grip, seed, pull_start, ramp, lower_start, desired)
    g_theta, g_phi, _ = gravity_strategy_wrist(obj.slide_palm)
    lo = 0.3
    band = grip_band(m, pull_palm, want, lo, hold_grip)
    held_band = grip_band(m, pull_palm, DESIRED["hold"], lo, hold_grip)
    # Lowering from hold_grip, the held state ends at the bottom of its interval.
    predicted_onset = next((a for a, b in held_band if b >= hold_grip - 1e-9), math.nan)
    chosen = slip_grip is None
    if chosen:
        if not band:
            raise RuntimeError(f"controlled-slip: the analysis finds no grip in [{lo}, "
                               f"{hold_grip}] N with the state {list(want)} under this load")
        a, b = max(band, key=lambda ab: ab[1] - ab[0])
        # A slide at 3/4 of its band, a slow one (seed 0's default: 1.06 N, 0.3 N under the
        # predicted boundary 1.37 N, which the simulated one exceeds by 2.7 %); a hold in
        # the middle of its band and 30 % above its bottom at least.
        slip_grip = a + (b - a) * (0.5 if desired == "hold" else 0.75)
        if desired == "hold":
            slip_grip = min(max(slip_grip, predicted_onset * 1.3), hold_grip)
    pred = predict(m, slip_grip, pull_palm)

    # 2. The run.
    sim = _task_sim(object, seed, desired)
    try:
        ctl = _LowerThenRaise(sim, hold_grip, slip_grip, lower_s,
                              target_distance if desired != "hold" else 0.0)
        task = _start(sim, object, hold_grip, pull_palm, pull_start, ramp)
        publisher = (StatePublisher(lcm, m.mu, sim.object_mass, sim.gravity_palm, pull_palm,
                                    want, band, obj) if lcm is not None else None)
        gravity_palm = np.asarray(sim.gravity_palm, dtype=float)

        def then(task_, t):
            if t >= lower_start:
                if publisher is not None and ctl.t0 is None:
                    publisher.reset(sim.truth())
                ctl(task_, t)
            if publisher is not None:
                publisher(sim.truth(), task_.status().grip, t)
        task.then = then
        wall = time.perf_counter()
        rec = sim.run(task, duration=duration, progress=progress)
        wall = time.perf_counter() - wall
    finally:
        sim.close()
    a = rec.arrays
    t = a["t"]
    i_l = int(np.searchsorted(t, lower_start))
    i_r = int(np.searchsorted(t, ctl.t_raise)) if ctl.t_raise is not None else len(t) - 1
    # The state judged while the slip grip acts: from lowering to the raise (or the end).
    sim_state, drift = simulated_state(a, i_l, i_r)
    # Onset: the grip when the object's speed first passes ONSET_SPEED_M_S after lowering
    # began (a contact-drift threshold reads the fingertips' rolling first, module doc).
    speed = np.linalg.norm(a["object_linear_velocity_true"][i_l:i_r + 1], axis=1)
    fast = np.nonzero(speed > ONSET_SPEED_M_S)[0]
    onset = float(a["status_grip"][i_l + fast[0]]) if fast.size else math.nan
    p = a["object_position_true"]
    dp = p[i_r] - p[i_l]
    Rrel = _quat_matrix(a["object_quaternion_true"][i_r]) @ _quat_matrix(a["object_quaternion_true"][i_l]).T
    ang = math.acos(max(-1.0, min(1.0, (np.trace(Rrel) - 1) / 2)))
    axis = np.array([Rrel[2, 1] - Rrel[1, 2], Rrel[0, 2] - Rrel[2, 0], Rrel[1, 0] - Rrel[0, 1]])
    rot = axis / np.linalg.norm(axis) * ang if np.linalg.norm(axis) > 1e-12 else np.zeros(3)
    err = math.nan
    if pred.twist is not None and np.linalg.norm(dp) > 1e-4:
        v = to_palm(m, pred.twist)[:3]  # back to the palm frame
        if np.linalg.norm(v) > 1e-9:
            c = float(v @ dp / (np.linalg.norm(v) * np.linalg.norm(dp)))
            err = math.degrees(math.acos(max(-1.0, min(1.0, c))))
    # The gravity strategy as applied: the wrist was set by eq. 3.7 for the desired slide;
    # the share of the most work gravity could do on the predicted twist that it does in
    # that hand (1: gravity along the twist), and the angle between the obtained motion
    # and gravity in the palm frame.
    g_share = gravity_err = math.nan
    if pred.twist is not None:
        from dexhand import slip

        tw = to_palm(m, pred.twist)
        ga = slip.gravity_strategy_angles(tw)
        if ga.max_work_per_weight > 0:
            g_share = float(slip.gravity_work(g_theta, g_phi, 1.0, tw, 1.0) / ga.max_work_per_weight)
    if np.linalg.norm(dp) > 1e-4:
        c = float(gravity_palm @ dp / (np.linalg.norm(gravity_palm) * np.linalg.norm(dp)))
        gravity_err = math.degrees(math.acos(max(-1.0, min(1.0, c))))
    slid = float(np.linalg.norm(p[i_l:] - p[i_l], axis=1).max())
    final = float(np.linalg.norm(p[-1] - p[i_l]))
    tail = t >= t[-1] - 0.2
    in_grasp = bool(np.all(a["contact_count"][tail, :3] > 0))
    v_tail = np.linalg.norm(a["object_linear_velocity_true"][tail], axis=1).max()
    held_end = in_grasp and v_tail < 0.005
    unwanted = sim_state != want
    missed = state_targets_missed(sim_state, pred.state, want, desired, err)
    if desired != "hold":
        if target_distance and not abs(final - target_distance) <= 0.005:
            missed.append(f"distance: final {1e3 * final:.1f} mm, target "
                          f"{1e3 * target_distance:.1f} +- 5 mm")
        if target_distance and not held_end:
            missed.append("held again: the object is still moving or left the grasp at the end")
    elif not held_end:
        missed.append("held: the object is moving or left the grasp at the end")
    i0 = min(int(np.searchsorted(t, task.t_hold or 0.0)), len(t) - 1)
    result = ControlledSlipResult(
        object=object, seed=seed, desired=desired, desired_state=want, pull_n=float(pull),
        hold_grip_n=float(hold_grip), slip_grip_n=float(slip_grip), grip_chosen=chosen,
        predicted_band_n=[(float(x), float(y)) for x, y in band],
        predicted_onset_n=float(predicted_onset), onset_n=onset, predicted_state=pred.state,
        predicted_outcome=pred.outcome + (" (narrowed by finite motion)" if pred.narrowed else ""),
        predicted_twist=None if pred.twist is None else [float(x) for x in to_palm(m, pred.twist)],
        simulated_state=sim_state, drift_mm=[float(1e3 * d) for d in drift],
        obtained_twist=[float(x) for x in np.concatenate([dp, rot])], twist_axis_error_deg=err,
        gravity_theta_deg=math.degrees(g_theta), gravity_phi_deg=math.degrees(g_phi),
        gravity_work_share=g_share, gravity_axis_error_deg=gravity_err,
        gravity_palm=[float(x) for x in gravity_palm], slide_palm=[float(x) for x in obj.slide_palm],
        target_distance_m=float(target_distance if desired != "hold" else 0.0),
        slid_distance_m=slid, final_distance_m=final, unwanted_slip=bool(unwanted),
        held=bool(held_end), real_time_factor=float(duration / wall),
        **controller_counters(a, i0), missed=missed, recording=rec,
        t_hold=float(task.t_hold or 0.0), t_lower=float(lower_start), t_raise=ctl.t_raise)
    if plot is not None:
        plot_controlled_slip(result, Path(plot))
    return result


#: Components of a twist in the summary: translation (m, or m/s for a unit twist), then
#: rotation (rad, angle-axis), palm frame.
TWIST_KEYS = ("vx", "vy", "vz", "wx", "wy", "wz")

#: The obtained twist's axis may lie this far from the predicted one (deg) for the slip to
#: count as the predicted one.
TWIST_AXIS_TOLERANCE_DEG = 20.0


def state_targets_missed(sim_state, predicted, want, desired: str, twist_error_deg: float) -> list[str]:
    """The constraint-state targets a controlled-slip run missed, one line each: the
    simulated state against the predicted and the desired ones, and (for a slip) the
    obtained twist's axis within TWIST_AXIS_TOLERANCE_DEG of the predicted."""
    missed = []
    if sim_state != predicted:
        missed.append(f"state: simulated {list(sim_state)}, predicted {list(predicted)}")
    if sim_state != want:
        missed.append(f"desired slip: simulated {list(sim_state)}, desired {list(want)}")
    if desired != "hold" and not (twist_error_deg <= TWIST_AXIS_TOLERANCE_DEG):
        missed.append(f"twist axis: {twist_error_deg:.1f} deg from the predicted (target <= "
                      f"{TWIST_AXIS_TOLERANCE_DEG:.0f})")
    return missed


def code(state) -> int:
    """A state's code, the contact type numbers as digits ([3, 3] -> 33)."""
    return int("".join(str(int(c)) for c in state))


def controlled_slip_summary(r: ControlledSlipResult) -> dict:
    """The JSON summary (registry COMMON_KEYS plus the task's numbers)."""
    a = r.recording.arrays
    i0 = min(int(np.searchsorted(a["t"], r.t_hold)), len(a["t"]) - 1)
    outcome = ("held" if r.simulated_state == (2, 2) else "dropped" if 4 in r.simulated_state
               else "slid")
    d = common_summary("controlled-slip", r.object, r.seed, r, a, i0, r.ok, outcome)
    # Flat values only (a sweep row is a CSV row): states as codes ([3, 3] -> 33), the
    # band as text, vectors by component (palm frame; nan where there is none).
    pt = r.predicted_twist if r.predicted_twist is not None else [math.nan] * 6
    d.update(desired=r.desired, desired_state=code(r.desired_state), pull_n=r.pull_n,
             hold_grip_n=r.hold_grip_n, slip_grip_n=r.slip_grip_n, grip_chosen=r.grip_chosen,
             predicted_band_n=" ".join(f"{a:.4f}-{b:.4f}" for a, b in r.predicted_band_n),
             predicted_onset_N=r.predicted_onset_n, onset_N=r.onset_n,
             predicted_state=code(r.predicted_state), predicted_outcome=r.predicted_outcome,
             simulated_state=code(r.simulated_state),
             state_agrees=r.simulated_state == r.predicted_state,
             **{f"predicted_twist_{k}": float(x) for k, x in zip(TWIST_KEYS, pt)},
             **{f"obtained_twist_{k}": float(x) for k, x in zip(TWIST_KEYS, r.obtained_twist)},
             **{f"drift_{n}_mm": float(x) for n, x in zip(("thumb", "index", "middle"),
                                                          r.drift_mm)},
             twist_axis_error_deg=r.twist_axis_error_deg,
             gravity_theta_deg=r.gravity_theta_deg, gravity_phi_deg=r.gravity_phi_deg,
             gravity_work_share=r.gravity_work_share,
             gravity_axis_error_deg=r.gravity_axis_error_deg,
             **{f"gravity_palm_{k}": float(x) for k, x in zip("xyz", r.gravity_palm)},
             target_distance_m=r.target_distance_m, slid_distance_m=r.slid_distance_m,
             final_distance_m=r.final_distance_m, unwanted_slip=r.unwanted_slip,
             missed="; ".join(r.missed))
    return d


def run_controlled_slip_summary(object: str = "block", desired: str = "slide", pull: float = 1.0,
                                hold_grip: float = 4.0, slip_grip: float | None = None,
                                target_distance: float = 0.01, duration: float = 2.0,
                                seed: int = 0) -> dict:
    return controlled_slip_summary(run_controlled_slip(
        object=object, desired=desired, pull=pull, hold_grip=hold_grip, slip_grip=slip_grip,
        target_distance=target_distance, duration=duration, seed=seed))


register_task(TaskSpec("controlled-slip", run_controlled_slip_summary, (
    TaskParam("object", "block", str, "--object"),
    TaskParam("desired", "slide", str, "--desired", "slide (palm -z, palm up), slide-y (palm -y, the wrist turned by eq. 3.7) or hold"),
    TaskParam("pull", 1.0, float, "--pull", "N along palm -z, with gravity"),
    TaskParam("hold_grip", 4.0, float, "--hold-grip", "N"),
    TaskParam("slip_grip", None, float, "--slip-grip", "N (None: the analysis chooses)"),
    TaskParam("target_distance", 0.01, float, "--target-distance", "m (0: no raise)"),
    TaskParam("duration", 2.0, float, "--duration", "simulated s"),
    TaskParam("seed", 0, int, "--seed"),
), doc="lower the grip into the band the constraint state map predicts (seed 000)"))


def plot_controlled_slip(r: ControlledSlipResult, path: Path) -> Path:
    """The grip and the predicted band; the contacts' drift; the object's motion."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    a = r.recording.arrays
    t = a["t"]
    fig, ax = plt.subplots(3, 1, figsize=(8, 8), sharex=True)
    ax[0].plot(t, a["status_grip"], "C3", label="grip")
    for lo, hi in r.predicted_band_n:
        ax[0].axhspan(lo, hi, color="C2", alpha=0.2, label=f"predicted {list(r.desired_state)} band")
    ax[0].set_ylabel("N")
    ax[0].legend(loc="upper right", fontsize=8)
    i_l = int(np.searchsorted(t, r.t_lower))
    idx = np.arange(i_l, len(t), 10)
    d = np.array([simulated_state(a, i_l, i)[1] for i in idx])
    for k, n in enumerate(("thumb", "index", "middle")):
        ax[1].plot(t[idx], 1e3 * d[:, k], label=n)
    ax[1].axhline(1e3 * SLIDE_DRIFT_M, color="k", ls="--", lw=1, label="slid above")
    ax[1].set_ylabel("contact drift, object frame (mm)")
    ax[1].legend(loc="upper left", fontsize=8)
    p = a["object_position_true"]
    ax[2].plot(t, 1e3 * ((p - p[i_l]) @ np.asarray(r.slide_palm)),
               label=f"object along the desired slide ({_dir(r.slide_palm)}) from lowering")
    ax[2].set_ylabel("mm")
    ax[2].set_xlabel("time (s)")
    ax[2].legend(loc="lower left", fontsize=8)
    title = (f"controlled-slip {r.object}: desired {r.desired}, predicted "
             f"{list(r.predicted_state)}, simulated {list(r.simulated_state)}")
    return finish_figure(fig, ax, r.t_lower, title, path)


# ------------------------------------------------------------------ CLI
def add_arguments(p) -> None:
    p.add_argument("--object", default="block",
                   help="block (slides along palm -z between two faces), pen (slides along its "
                        "axis, the wrist turned by eq. 3.7 so that gravity is along it)")
    p.add_argument("--desired", choices=tuple(DESIRED), default="slide",
                   help="slide: [3, 3], the block slides along palm -z (palm up); slide-y: "
                        "[3, 3] along palm -y, its length, the wrist turned 90 deg by the "
                        "gravity strategy (eq. 3.7) so that gravity lies along it; hold: [2, 2]")
    p.add_argument("--pull", type=float, default=1.0,
                   help="pull along the desired slide (palm -z; slide-y: -y), N (default 1)")
    p.add_argument("--hold-grip", type=float, default=4.0, help="grip before and after, N")
    p.add_argument("--slip-grip", type=float, default=None,
                   help="grip to lower to, N (default: chosen by the analysis)")
    p.add_argument("--target-distance", type=float, default=0.01,
                   help="slide this far, m, then raise the grip (default 0.01; 0: never)")
    p.add_argument("--duration", type=float, default=2.0, help="simulated s (default 2)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--plot", default="out/controlled-slip.png", help="PNG ('' for none)")
    p.add_argument("--json", default="", metavar="FILE", help="write the summary as JSON")
    p.add_argument("--lcm", default=None, metavar="URL",
                   help="publish the predicted and observed constraint state on "
                        "CONSTRAINT_STATE (constraint_state_t) at 100 Hz of simulated time; "
                        "the URL must carry ttl=0")


def cli_run(args) -> int:
    """``dexhand run controlled-slip ...`` (tasks/task_cli.py parses and reports errors):
    0 when every target is met, 1 (MISSED lines) when not; a bad option raises."""
    from .task_cli import _finish, check_seed, task_outputs

    check_seed(args)
    outputs = task_outputs(args)
    r = run_controlled_slip(object=args.object, desired=args.desired, pull=args.pull,
                            hold_grip=args.hold_grip, slip_grip=args.slip_grip,
                            target_distance=args.target_distance,
                            duration=args.duration, seed=args.seed,
                            plot=outputs["plot"], lcm_url=args.lcm)
    return _finish(r, outputs, controlled_slip_summary(r))
