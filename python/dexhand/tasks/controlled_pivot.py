"""Rotation about a chosen contact (seed 000 eq. 3.1-3.2, 3.5-3.7, 4.6-4.14; issue 16): the
soda can, pinched across its diameter by the thumb (palm -x) and the index (palm +x), pivots
about one fingertip while it slides at the other.

STATUS (`dexhand run controlled-pivot [--pivot index]`, tests/python/test_controlled_pivot.py;
seeds 0-3, tilt 20 deg): both pivots happen as predicted: the state [2, 3] / [3, 2], the
instantaneous centre of the can's motion relative to the pivot's fingertip 0.02-0.08 mm from
its contact point (median), the can's material point there at 0.06-0.23 % of its rim speed,
the axis 0.8-4.7 deg from the predicted. The thumb pivot is caught again and held (raised at
4.1-4.6 deg, final 5.6-6.0 deg for a 10 deg target: raised early, RAISE_LEAD_S);
the index pivot is NOT (exit 1 at seeds 0-3): when the grip comes back after the thumb (the
stiff FULCRUM) has slid, the thumb loses the can. Why, measured (seed 0): the thumb's
tangential lift (its spring and damping against the drag of the sliding can, 3-5 N toward
palm +z) alone exceeds its tendon limits (the abduction flexor: on the Utah routing a +z tip
force loads it, 50 N at the raise; the press along the pinch line relieves it), and
hybrid_law then drops the press entirely and keeps the lift: the thumb's commanded normal
force falls to 0.1 N while it pushes 3 N along the can, its true normal force goes from 3.4 N
to 0 within 25 ms of the raise, and the squeeze, now across a chord above the can's centre,
pushes the can out. The thumb itself could hold it: at its pose, within its tendons, it can
push 8 N with -1.1 to +6.2 N along palm z (the allocator, gravity included). Keeping the
press where it brings the tendons back (hybrid_push_range, tested but not used) catches the
index pivot at seeds 1-3 (final 5.1-5.6 deg for 10; seed 0 lost, or held at 21 deg if the
fallback scales the whole command), but makes the can's pinch spin slide at the thumb
(test_controlled_pinch seed 0: [3, 2], onset 5.70 N against 5.16 N): the law is left as it
was. Seed 0 with the change: after the raise the thumb's tip swings +-2.5 mm along palm z,
its abduction flexor and extensor at their 50 N limit in turn (a raise ramp of 0.02-0.1 s, a
hold grip of 6-7 N, a raise lead of 0.03 or 0.06 s, pressing along the tracked normal: final
15-32 deg). The contact tracker is not the cause: the tracked thumb normal is within 0.7 deg
of the true one up to the loss. Onsets:
the thumb pivot's 8-9 % under the predicted, the index pivot's -1.5 to +5.5 %. Why the thumb
pivot's is under (the index, the sliding contact there, holds up to |f_t| / f_n = 0.54 in the
can's radial frame against mu 0.5): pybullet's URDF <cylinder> is by default the convex hull
of a 32-gon prism (BulletUrdfImporter.cpp, numSteps 32, unless URDF_USE_IMPLICIT_CYLINDER),
and the pinch line meets it at a vertex: the fingertip sits on an edge whose normal cone is
11.25 deg wide, so the contact can carry up to tan(atan(mu) + 5.6 deg) = 0.63 across the radial
normal. Bullet's own friction is exact for its normal (btMultiBodyConstraintSolver,
resolveConeFrictionConstraintRows: both friction rows clipped together to a circle of mu times
that point's normal impulse). With the implicit cylinder the thumb pivot's onsets are -4.1,
-1.1, -2.1, +1.9 % (seeds 0-3) against -8.9, -7.7, -9.0, -3.5 % on the prism (measured,
both sets on one build, that with the press kept).
In the palm frame the instantaneous centre is 3.8-10.6 mm from the contact: the fingertips
themselves shake at 10-30 mm/s (the fingers' damping on the filtered joint rates,
controlled_pinch's doc), and the can sticks to the tip (0.1 mm/s).

The grasp is controlled_pinch's THUMB_INDEX posture with the can's centre of mass on the
pinch line (no moment about the line, so no spin), the can's axis along palm y. Seen in the
plane of the grasp (palm x, z: the can's cross-section) it is seed 000's sec. 7.2 case of two
point contacts with friction on one line, with the load tangent to both.

Why the wrist is tilted (the gravity strategy, eq. 3.5-3.7): the pivot about the thumb moves
the centre of mass along palm -z, so eq. 3.7 alone says palm up (theta = phi = 0). Then the
two contacts share the tangential load W/2 by moment balance and carry the same normal force
(the squeeze), so both slide at one grip: the state goes from held [2, 2] straight to the
slide [3, 3] and no grip gives a pivot. Tilting the hand by phi (eq. 3.5: gravity
-m g (sin phi, 0, cos phi) in the palm frame) keeps cos(phi) of gravity's most work on the
pivot (eq. 3.6; the part along the pinch line does no work on it to first order) and pushes
the can into one finger with W sin(phi): that finger's normal force is W sin(phi) above the
other's at every grip. The grasp force (eq. 4.6-4.14, two contacts: a squeeze of magnitude
m_g along the line) is then chosen where the lighter contact slides and the heavier one
sticks: state [2, 3] (the thumb sticks) or [3, 2] (the index sticks). phi > 0 (gravity
toward palm -x) loads the thumb: the pivot about the thumb; phi < 0 the pivot about the
index.

What eq. 3.2 leaves (the analysis, dexhand.slip, planar in the grasp plane as sec. 7.2): in
[2, 3] the permissible twists are the rotations about the sticking contact (both signs; the
sliding contact's velocity is tangent, reciprocal to its normal), and the load's preferred
half-space (eq. 3.1) keeps one of them: T is one twist, the rotation about the sticking
contact in the sense gravity drives. Its finite motion (eq. 2.42) is permitted on the can's
circular side: the sliding contact's clearance grows at second order (a slab's flat face
would penetrate it: a block cannot pivot so between rigid fingers). In 3D the same state
([1, 3], the sticking contact a soft finger) leaves also the turn about palm z through the
pivot (the sliding contact moves along the can's axis), which the load does no work on:
eq. 3.2 says "more than one twist" there; the planar analysis is the one the task uses and
the 3D outcome is reported.

By hand (the independent closed form of the test): with the tangential load L (N, along the
contacts' common tangent in the grasp plane), the load N along the pinch line, mu the
simulator's, and m_g = F_1 + F_2 the total normal force, the contacts carry L/2 each
(moment balance about the centre of mass on the line) and F = (m_g +- |N|)/2; the heavier
sticks while L/2 < mu (m_g + |N|)/2 and the lighter slides while L/2 >= mu (m_g - |N|)/2:
the pivot band is L/mu - |N| < m_g <= L/mu + |N|, 2 |N| wide. On the hand the index is the
HYBRID MOVER (its normal force is the commanded grip g) and the thumb the FULCRUM (it carries
g + N by statics, N > 0 toward the thumb), so m_g = 2 g + N: the band in grip is
(L/(2 mu) - N, L/(2 mu)] for the thumb pivot, (L/(2 mu), L/(2 mu) + |N|] for the index.

What is measured (true simulator state over the slip, from the onset to the raise):
- the instantaneous centre of rotation in the grasp plane, c + (w x v)/|w|^2, against the
  pivot finger's current contact point: its median distance (pivot_error_mm, target within
  PIVOT_TOL_M) over the ticks turning faster than MEASURE_RATE_RAD_S;
- each contact's slip: the can's material velocity at the contact point integrated over the
  window (a rolling contact's material point is at rest, so rolling on the fingertip is not
  counted): the pivot's under SLIDE_DRIFT_M, the other's over it;
- the rotation axis against the predicted one (the grasp plane's normal, palm y);
- the grip at the onset (the pivot's rate passes ONSET_RATE_RAD_S for good) against the
  predicted onset, the top of the band.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np

import dexhand

from .controlled_pinch import (PIN_S, THUMB_INDEX, PinchObject, _PinchDriver, onset_lag,
                               pinch_controller, pinch_placement, rotation_about,
                               rotation_vector)
from .controlled_slip import _check, _dir, _matrix_quat, _quat_matrix, code
from .registry import TaskParam, TaskSpec, common_summary, register_task
from .report import ControllerCounters, controller_counters

#: The pivot contact -> (its finger, the sign of the wrist tilt phi, the desired state as
#: the thesis's numbers for (thumb, index): 2 sticks, 3 slides).
PIVOTS = {"thumb": ("thumb", +1.0, (2, 3)), "index": ("index", -1.0, (3, 2))}
#: The default wrist tilt (deg, eq. 3.5's phi): gravity keeps cos(20 deg) = 94 % of its most
#: work on the pivot, and the band is 2 W sin(20 deg) = 2.6 N of m_g wide (the can's 3.7 N).
TILT_DEG = 20.0
#: Fingertip stiffness of the prediction (eq. 5.1), as controlled_pinch's: equal at both
#: contacts, so the tangential load splits in halves (it would by moment balance anyway) and
#: the load along the line in halves about the squeeze (statics gives the difference).
K_T = 1000.0
K_N = 2000.0
K_TWIST = 0.05
#: The pivot's rate (rad/s, about the grasp plane's normal) that marks its onset, for good.
ONSET_RATE_RAD_S = 0.1
#: Ticks turning faster than this (rad/s) enter the instantaneous-centre measure (below it
#: the centre is dominated by the fingers' shake, 10 mm/s).
MEASURE_RATE_RAD_S = 0.5
#: The instantaneous centre may lie this far (m, in the grasp plane) from the pivot finger's
#: contact point: a rotation about the can's own axis would be 33 mm away, a slide at
#: infinity.
PIVOT_TOL_M = 0.005
#: A contact slipped (type 3) if the can's material velocity at it, integrated, passes this.
SLIDE_DRIFT_M = 0.002
#: The rotation axis (over the pivot, onset to raise) may be this far (deg) from the predicted
#: one (measured 0.8-4.7 deg, seeds 0-3, both pivots: the fingers' shake turns the can a
#: little about palm x and z too).
AXIS_TOL_DEG = 10.0
#: The simulated onset may lie this fraction of the predicted onset above it (or below,
#: beyond the closed-form detection lag, onset_lag).
ONSET_TOL_REL = 0.10
#: Palm frame -> the analysis frame (controlled_slip's): X = palm x (the pinch line),
#: Y = palm z, Z = -palm y; SlipGrasp planar: the X-Y plane, the can's cross-section.
PALM_TO_REF = np.array([[1.0, 0, 0], [0, 0, 1.0], [0, -1.0, 0]])
#: The grip is raised this many s of the current pivot rate before the target. At
#: controlled_pinch's 0.03 s the thumb pivot was raised at 5-6 deg and 157-177 deg/s and
#: caught in 8 of 12 runs (seeds 0-3, grips 2.2, 2.6, 3.0 N), lost in the others; at 0.045 s
#: it is raised at 3.6-4.3 deg and 129-147 deg/s and caught in the 5 runs tried (the four lost
#: ones and seed 0's default), final 5.4-6.2 deg for a 10 deg target; at 0.06 s, 2.4-3.2 deg,
#: final 3.8-4.8 deg (measured).
RAISE_LEAD_S = 0.045
#: The can as controlled_pinch's, its centre on the pinch line (offset 0), the hold grip
#: 8.3 N (under the thumb-index tendon bound 9.25 N).
CAN = PinchObject("soda_can", "spin", 0.0, 0.0, 10.0, "thumb-index", 8.3,
                  raise_lead_s=RAISE_LEAD_S)


def wrist_for(pivot: str, tilt_deg: float) -> tuple[float, np.ndarray]:
    """(phi rad, wrist quaternion wxyz): eq. 3.5's hand angles theta = 0, phi = +-tilt for
    the pivot (slip.gravity_hand_rotation: R = Ry(-phi))."""
    from dexhand import slip

    phi = PIVOTS[pivot][1] * math.radians(tilt_deg)
    return phi, _matrix_quat(np.asarray(slip.gravity_hand_rotation(0.0, phi)))


@dataclasses.dataclass
class PivotGrasp:
    """The pinch as measured at one tick, in the analysis frame (PALM_TO_REF, origin at the
    centre of mass), projected onto the grasp plane (the can's cross-section)."""

    points: np.ndarray          # 2 x 3 m: thumb, index contact points
    normals: np.ndarray         # 2 x 3 outward normals, along the pinch line
    normal_forces: np.ndarray   # 2 N (thumb, index)
    grip: float                 # the commanded normal force (the MOVER's) at that tick, N
    mu: float
    twist_coefficient: float    # Bullet's c (m): torsion limit c F (the 3D check)
    radius: float               # the can's radius (m)
    load: np.ndarray            # 6: gravity at the centre of mass (reference frame)

    @property
    def line(self) -> np.ndarray:
        d = self.points[1] - self.points[0]
        return d / np.linalg.norm(d)

    @property
    def line_load(self) -> float:
        """N: the load along the pinch line, toward the thumb positive."""
        return float(-self.load[:3] @ self.line)

    @property
    def tangential_load(self) -> float:
        """L (N): the load across the pinch line in the grasp plane."""
        f = self.load[:3].copy()
        f[2] = 0.0
        return float(np.linalg.norm(f - (f @ self.line) * self.line))

    def magnitude(self, grip: float) -> float:
        """m_g at the commanded grip: both normal forces follow the command one for one
        (the index is commanded, the thumb carries it plus the line load by statics)."""
        return float(self.normal_forces.sum() + 2.0 * (grip - self.grip))

    def grip_of(self, magnitude: float) -> float:
        return self.grip + 0.5 * (magnitude - float(self.normal_forces.sum()))


def measure_pivot(truth: dict, grip: float, mu: float, c: float, mass: float, gravity_palm,
                  radius: float) -> PivotGrasp:
    """The PivotGrasp of one tick's Simulation.truth(): the thumb's and index's true contact
    points and normal forces; the normals along the pinch line (the can's radial normals at
    Bullet's points lie within 0.3 deg of it, controlled_pinch.measure_pinch)."""
    hand = dexhand.utah_mit_hand()
    idx = [hand.finger_index(f) for f in THUMB_INDEX.fingers]
    if not np.all(np.asarray(truth["contact_count"])[idx] > 0):
        raise RuntimeError(f"controlled-pivot: a pinch finger is not touching (contact counts "
                           f"{np.asarray(truth['contact_count'])[:4]})")
    p = np.asarray(truth["object_position"])
    pts = (np.asarray(truth["contact_point"])[idx] - p) @ PALM_TO_REF.T
    pts[:, 2] = 0.0   # onto the grasp plane through the centre of mass
    u = (pts[1] - pts[0]) / np.linalg.norm(pts[1] - pts[0])
    f = PALM_TO_REF @ (mass * np.asarray(gravity_palm, dtype=float))
    return PivotGrasp(pts, np.array([-u, u]),
                      np.asarray(truth["contact_normal_force"])[idx].astype(float).copy(),
                      float(grip), float(mu), float(c), float(radius),
                      np.concatenate([f, np.zeros(3)]))


def pivot_slip_grasp(m: PivotGrasp, planar: bool = True, grip: float | None = None):
    """The dexhand.slip SlipGrasp: the can's side at each contact (a cylinder whose axis is
    the grasp plane's normal, eq. 2.39), the simulator's mu; planar (the grasp plane) or 3D
    with Bullet's torsion limit as a Hertz beta = c / F^(1/3) at ``grip``'s forces."""
    from dexhand import slip

    k = np.array([K_T, K_T, K_N, 0, 0, K_TWIST])
    contacts = []
    for j in range(2):
        zc = slip.contact_frame(m.points[j], m.normals[j]).rotation.T @ np.array([0, 0, 1.0])
        beta = 0.0
        if not planar:
            F = 0.5 * m.magnitude(grip) + (0.5 if j == 0 else -0.5) * m.line_load
            beta = m.twist_coefficient / max(F, 1e-9) ** (1.0 / 3.0)
        contacts.append(slip.make_slip_contact(m.points[j], m.normals[j], k, m.mu, beta,
                                               slip.LocalSurface.cylinder(m.radius, zc[:2])))
    return slip.SlipGrasp(contacts, planar=planar)


def unit_grasp_wrenches(m: PivotGrasp) -> list:
    """Eq. 4.6-4.14: the contact-frame grasp wrenches of a squeeze of m_g = 1."""
    from dexhand import slip

    return [np.asarray(w) for w in slip.grasp_force(m.points, m.normals, 1.0).contact_wrenches]


@dataclasses.dataclass
class PivotPrediction:
    state: tuple                 # (thumb, index) thesis numbers, planar
    outcome: str                 # held, unique, multiple (planar, eq. 3.2 + 2.43)
    twist: np.ndarray | None     # unit twist [v; w] at the centre of mass, palm frame
    centre: np.ndarray | None    # its centre of rotation, palm frame relative to the c.o.m.
    state_3d: tuple              # the same grasp in 3D with Bullet's torsion limit
    outcome_3d: str


def predict_pivot(m: PivotGrasp, grip: float) -> PivotPrediction:
    """The constraint state at ``grip`` (eq. 5.9 + 6.2) and its motion (eq. 3.2, 2.43)."""
    from dexhand import slip

    names = {0: "held", 1: "unique", 2: "multiple"}
    unit = unit_grasp_wrenches(m)
    mg = m.magnitude(grip)
    out = []
    for planar in (True, False):
        g = pivot_slip_grasp(m, planar, grip)
        st = slip.constraint_state(g, [mg * w for w in unit], m.load)
        mo = slip.state_motion(g, [slip.contact_type(c) for c in st], m.load)
        out.append((tuple(int(c) for c in st), names[int(mo.outcome.value)], mo))
    (state, outcome, mo), (s3, o3, _) = out
    twist = centre = None
    if outcome == "unique":
        t = np.asarray(mo.twist, dtype=float)
        t = t / np.linalg.norm(t)
        v, w = t[:3], t[3:]
        c_ref = np.cross(w, v) / (w @ w) if w @ w > 1e-18 else None
        T = PALM_TO_REF.T
        twist = np.concatenate([T @ v, T @ w])
        centre = None if c_ref is None else T @ c_ref
    return PivotPrediction(state, outcome, twist, centre, s3, o3)


def pivot_band(m: PivotGrasp, desired, lo: float, hi: float) -> list[tuple[float, float]]:
    """grasp_force_range (exact: the roots of each contact's type polynomials in m_g) in
    grip units: the grips in [lo, hi] N at which the planar grasp is in ``desired``."""
    from dexhand import slip

    out = slip.grasp_force_range(pivot_slip_grasp(m), unit_grasp_wrenches(m), m.load,
                                 desired, m.magnitude(lo), m.magnitude(hi))
    return [(m.grip_of(a), m.grip_of(b)) for a, b in out]


def closed_form_band(tangential: float, line_load: float, mu: float, pivot: str
                     ) -> tuple[float, float]:
    """The pivot band in the commanded grip (module doc, by hand): the index (the MOVER)
    carries g, the thumb (the FULCRUM) g + N by statics (N toward the thumb)."""
    top = tangential / (2 * mu) + (0.0 if pivot == "thumb" else abs(line_load))
    return top - abs(line_load), top


def closed_form_band_measured(m: PivotGrasp) -> tuple[float, float]:
    """The same by hand on the measured normal forces: L/mu - |N| < m_g <= L/mu + |N|, in
    grip by PivotGrasp.grip_of (the analysis's inputs; the commanded-grip form differs by
    the index's measured force falling short of its command, 0.1-0.2 N)."""
    L, N = m.tangential_load, abs(m.line_load)
    return m.grip_of(L / m.mu - N), m.grip_of(L / m.mu + N)


class _PivotDriver(_PinchDriver):
    """controlled_pinch's driver (pin, release, lower, raise at the target angle) with the
    pivot's analysis at the lowering and its angle about the grasp plane's normal."""

    def __init__(self, sim, ctrl, tips, hold_grip, slip_grip, pivot, target, lower_start,
                 lower_s, mu, c, radius, raise_lead_s=CAN.raise_lead_s):
        roles = THUMB_INDEX
        super().__init__(sim, dataclasses.replace(CAN, raise_lead_s=raise_lead_s), ctrl, tips, hold_grip, slip_grip, "spin", target,
                         lower_start, lower_s, np.zeros(3), mu, c, roles)
        self.pivot, self.radius = pivot, radius
        self.spin_axis = np.array([0.0, 1.0, 0.0])   # palm y, the grasp plane's normal
        self.band: list = []
        self.prediction: PivotPrediction | None = None
        self.chosen = slip_grip is None

    def _measure(self, tr):
        self.p0 = np.asarray(tr["object_position"]).copy()
        self.R0 = _quat_matrix(tr["object_quaternion"])
        try:
            m = measure_pivot(tr, self.grip, self.mu, self.c, self.sim.object_mass,
                              self.sim.gravity_palm, self.radius)
        except RuntimeError as e:
            self.error = str(e)
            self.slip = self.hold
            return
        self.measured = m
        self.band = pivot_band(m, PIVOTS[self.pivot][2], 0.3, self.hold)
        if self.slip is None:
            if not self.band:
                self.error = (f"no grip in [0.3, {self.hold}] N with the state "
                              f"{list(PIVOTS[self.pivot][2])}")
                self.slip = self.hold
                return
            a, b = max(self.band, key=lambda ab: ab[1] - ab[0])
            # 3/4 up the band: the ramp passes the onset (its top) and goes on, so the pivot
            # speeds up from the onset, slowly enough to measure over many ticks.
            self.slip = a + 0.75 * (b - a)
        self.prediction = predict_pivot(m, self.slip)


@dataclasses.dataclass
class PivotResult(ControllerCounters):
    seed: int
    pivot: str
    tilt_deg: float
    desired_state: tuple
    hold_grip_n: float
    slip_grip_n: float
    grip_chosen: bool
    mu: float
    predicted_band_n: list
    closed_form_band_n: tuple          # by hand on the commanded grip
    closed_form_measured_n: tuple      # by hand on the measured forces (the analysis's inputs)
    predicted_onset_n: float
    onset_n: float
    onset_lag_n: float
    tangential_load_n: float
    line_load_n: float
    predicted_state: tuple
    predicted_outcome: str
    predicted_state_3d: tuple
    predicted_outcome_3d: str
    predicted_twist: list | None       # palm frame, at the centre of mass
    predicted_centre_mm: list | None   # from the centre of mass, palm frame
    predicted_pivot_error_mm: float    # predicted centre to the pivot contact (grasp plane)
    simulated_state: tuple
    slip_mm: list                      # thumb, index: material slip at the contact
    pivot_error_mm: float              # median instantaneous centre to the pivot contact
    pivot_error_p90_mm: float
    pivot_speed_ratio: float           # median |v at the pivot| / |w| r
    measured_ticks: int
    pivot_error_palm_mm: float         # the same in the palm frame (the fingertip's shake in)
    pivot_speed_ratio_palm: float
    axis_error_deg: float
    angle_deg: float                   # the pivot at the raise (about palm y)
    target_deg: float
    final_deg: float
    rate_at_raise_deg_s: float         # the pivot's rate when the grip was raised (nan: never)
    gravity_work_share: float          # eq. 3.6 on the predicted twist / eq. 3.7's most
    gravity_palm: list
    held: bool
    real_time_factor: float
    missed: list = dataclasses.field(default_factory=list)
    recording: object = dataclasses.field(repr=False, default=None)
    t_lower: float = 0.0
    t_raise: float | None = None
    grips: object = dataclasses.field(repr=False, default=None)
    centres: object = dataclasses.field(repr=False, default=None)

    @property
    def ok(self) -> bool:
        return not self.missed

    def lines(self) -> list[str]:
        band = ", ".join(f"{a:.2f}-{b:.2f}" for a, b in self.predicted_band_n) or "none"
        cf = self.closed_form_band_n
        tw = ("none" if self.predicted_twist is None else
              "[" + ", ".join(f"{x:+.3f}" for x in self.predicted_twist) + "]")
        return [
            f"controlled-pivot soda_can: pivot about the {self.pivot} {list(self.desired_state)} "
            f"(thumb, index); wrist tilted phi {self.tilt_deg:+.1f} deg (eq. 3.5), gravity "
            f"{_dir(self.gravity_palm)} (palm), {100 * self.gravity_work_share:.1f} % of its most "
            f"work on the pivot",
            f"  load: {self.tangential_load_n:.3f} N across the pinch line, "
            f"{self.line_load_n:+.3f} N along it (toward the thumb); mu {self.mu:.2f}",
            f"  predicted band {band} N (closed form {cf[0]:.2f}-{cf[1]:.2f}); grip "
            f"{'chosen' if self.grip_chosen else 'given'} {self.slip_grip_n:.2f} N (held at "
            f"{self.hold_grip_n:.2f} N)",
            f"  predicted onset {self.predicted_onset_n:.3f} N, simulated {self.onset_n:.3f} N "
            f"(detection lag {self.onset_lag_n:.3f} N)",
            f"  predicted {list(self.predicted_state)} ({self.predicted_outcome}; 3D "
            f"{list(self.predicted_state_3d)} {self.predicted_outcome_3d}), twist {tw}, centre "
            f"{self.predicted_pivot_error_mm:.2f} mm from the {self.pivot}'s contact",
            f"  simulated {list(self.simulated_state)}: slip thumb {self.slip_mm[0]:.1f} mm, "
            f"index {self.slip_mm[1]:.1f} mm; instantaneous centre {self.pivot_error_mm:.2f} mm "
            f"from the {self.pivot}'s contact (median of {self.measured_ticks} ticks, p90 "
            f"{self.pivot_error_p90_mm:.2f}), the can at the contact moving at "
            f"{100 * self.pivot_speed_ratio:.2f} % of its rim speed, relative to the fingertip; "
            f"in the palm frame {self.pivot_error_palm_mm:.2f} mm, "
            f"{100 * self.pivot_speed_ratio_palm:.1f} % (the fingertip's shake); axis "
            f"{self.axis_error_deg:.1f} deg from the predicted",
            f"  pivoted {self.angle_deg:.1f} deg at the raise ({self.rate_at_raise_deg_s:.0f} "
            f"deg/s), final {self.final_deg:.1f} deg "
            f"(target {self.target_deg:.1f}); held at the end: {'yes' if self.held else 'no'}",
            *self.counter_lines(),
            *(f"  MISSED: {x}" for x in self.missed),
        ]


def instantaneous_centres(a: dict, i0: int, i1: int, finger_idx: int, rate: float,
                          finger_velocity=None, finger_rate=None
                          ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per tick in [i0, i1] turning faster than ``rate`` about palm y: the instantaneous
    centre of rotation in the grasp plane (palm x, z), its distance to the finger's true
    contact point (m), and |v at that contact| / (|w| r_rim), r_rim the contact's distance
    from the centre of mass. With ``finger_velocity`` and ``finger_rate`` (fingertip_velocity
    over the same ticks) the motion is the can's relative to the fingertip: v and w less
    the finger's material velocity at the contact and its angular velocity."""
    sl = slice(i0, i1 + 1)
    w = np.array(a["object_angular_velocity_true"][sl], dtype=float)
    c = a["object_position_true"][sl]
    cp = a["contact_point_true"][sl, finger_idx]
    # The can's material velocity at the contact point.
    vp = a["object_linear_velocity_true"][sl] + np.cross(w, cp - c)
    if finger_velocity is not None:
        vp = vp - finger_velocity
        w = w - finger_rate
    keep = (np.abs(w[:, 1]) > rate) & (a["contact_count"][sl, finger_idx] > 0)
    wy, vk = w[keep, 1], vp[keep]
    # Planar about palm y: the centre is cp + (w x v_cp) / |w|^2 = cp + (v_z, 0, -v_x) / wy.
    off = np.stack([vk[:, 2] / wy, np.zeros_like(wy), -vk[:, 0] / wy], axis=1)
    ic = cp[keep] + off
    dist = np.hypot(off[:, 0], off[:, 2])
    rim = np.linalg.norm(cp[keep] - c[keep], axis=1)
    ratio = np.hypot(vk[:, 0], vk[:, 2]) / (np.abs(wy) * rim)
    return ic, dist, ratio


def fingertip_velocity(a: dict, i0: int, i1: int, hand, finger: str, finger_idx: int
                       ) -> tuple[np.ndarray, np.ndarray]:
    """Per tick in [i0, i1]: the finger's material velocity at its true contact point and its
    angular velocity (palm frame; fingertip_jacobian on q_true, qd_true: the base is fixed)."""
    fi = hand.finger_index(finger)
    sl = slice(4 * fi, 4 * fi + 4)
    vs, ws = [], []
    for i in range(i0, i1 + 1):
        q = a["q_true"][i]
        tw = np.asarray(hand.fingertip_jacobian(finger, q)) @ a["qd_true"][i, sl]
        tip = np.asarray(hand.fingertip_pose(finger, q))[:3, 3]
        vs.append(tw[:3] + np.cross(tw[3:], a["contact_point_true"][i, finger_idx] - tip))
        ws.append(tw[3:])
    return np.array(vs).reshape(-1, 3), np.array(ws).reshape(-1, 3)


def material_slip(a: dict, i0: int, i1: int, finger_idx: int, finger_velocity=None) -> float:
    """m: the can's material velocity at the finger's contact point (less the finger's own
    there, ``finger_velocity`` from fingertip_velocity), integrated over ticks i0..i1
    (rolling contributes nothing: the material points at a rolling contact move together)."""
    sl = slice(i0, i1 + 1)
    t = a["t"][sl]
    w = a["object_angular_velocity_true"][sl]
    r = a["contact_point_true"][sl, finger_idx] - a["object_position_true"][sl]
    v = a["object_linear_velocity_true"][sl] + np.cross(w, r)
    if finger_velocity is not None:
        v = v - finger_velocity
    # A tick without a contact point (NaN: the finger off the can) counts nothing.
    s = np.nan_to_num(np.linalg.norm(v, axis=1), nan=0.0)
    return float(np.sum(0.5 * (s[1:] + s[:-1]) * np.diff(t))) if len(t) > 1 else 0.0


def run_controlled_pivot(pivot: str = "thumb", tilt_deg: float = TILT_DEG,
                         hold_grip: float = CAN.default_hold_n, slip_grip: float | None = None,
                         target_deg: float = 10.0, lower_start: float = 0.9,
                         lower_s: float = 1.0, duration: float = 3.0, seed: int = 0,
                         plot: str | Path | None = None, progress: bool = False,
                         raise_lead_s: float = CAN.raise_lead_s) -> PivotResult:
    """Pinch the can, lower the grip into the band where it pivots about ``pivot`` ('thumb'
    or 'index'), raise it at ``target_deg`` (0: never). Targets (``missed``): the simulated
    state is the predicted and the desired one; the instantaneous centre within PIVOT_TOL_M
    of the pivot's contact; the axis within AXIS_TOL_DEG; the onset within ONSET_TOL_REL of
    the predicted (less the detection lag); the final angle within 5 deg of the target and
    held at the end."""
    import time

    from dexhand import slip
    from dexhand.sim import Simulation

    if pivot not in PIVOTS:
        raise ValueError(f"controlled-pivot: pivot must be one of {', '.join(PIVOTS)}, "
                         f"got {pivot!r}")
    _check(tilt_deg=tilt_deg, hold_grip=hold_grip, slip_grip=slip_grip, target_deg=target_deg,
           lower_start=lower_start, lower_s=lower_s, duration=duration)
    if not 0.0 < tilt_deg < 60.0:
        raise ValueError(f"controlled-pivot: tilt_deg must be in (0, 60), got {tilt_deg}")
    if not (0.3 <= hold_grip <= 15.0):
        raise ValueError(f"controlled-pivot: hold_grip must be in [0.3, 15] N, got {hold_grip}")
    if slip_grip is not None and not (0.3 <= slip_grip <= hold_grip):
        raise ValueError(f"controlled-pivot: slip_grip must be in [0.3, hold_grip] N, "
                         f"got {slip_grip}")
    if not (PIN_S < lower_start and lower_start + lower_s < duration and lower_s > 0):
        raise ValueError("controlled-pivot: need PIN_S < lower_start, lower_start + lower_s "
                         "< duration and lower_s > 0")
    finger, _, want = PIVOTS[pivot]
    phi, wrist = wrist_for(pivot, tilt_deg)
    hand = dexhand.utah_mit_hand()
    om = dexhand.ObjectModel.bundled("soda_can")
    radius = float(om.half_extents[0])
    q, pos, quat = pinch_placement(hand, om, 0.0, seed, THUMB_INDEX)
    sim = Simulation(object="soda_can", seed=seed, object_position=pos, object_quaternion=quat,
                     q0=q, wrist_quaternion=tuple(wrist), table="below", hand=hand)
    try:
        mu, c, ctrl, tips = pinch_controller(sim, CAN, THUMB_INDEX, q)
        sim.pin_object()
        drv = _PivotDriver(sim, ctrl, tips, hold_grip, slip_grip, pivot, target_deg,
                           lower_start, lower_s, mu, c, radius, raise_lead_s)
        wall = time.perf_counter()
        rec = sim.run(drv, duration=duration, progress=progress)
        wall = time.perf_counter() - wall
        gravity_palm = np.asarray(sim.gravity_palm, dtype=float)
    finally:
        sim.close()
    if drv.measured is None or drv.error:
        raise RuntimeError(f"controlled-pivot: at the lowering (t = {lower_start:g} s): "
                           f"{drv.error or 'the grasp was not measured'}")
    m, pred = drv.measured, drv.prediction
    a = dict(rec.arrays)
    t = a["t"]
    a["grip"] = np.asarray(drv.grips[:len(t)], dtype=float)
    i_l = int(np.searchsorted(t, lower_start))
    i_r = int(np.searchsorted(t, drv.t_raise)) if drv.t_raise is not None else len(t) - 1
    fidx = [hand.finger_index(f) for f in THUMB_INDEX.fingers]
    k_piv = fidx[THUMB_INDEX.fingers.index(finger)]
    # Onset: the pivot's rate about palm y passes ONSET_RATE_RAD_S for good (until the raise).
    rate = np.abs(a["object_angular_velocity_true"][i_l:i_r + 1, 1])
    slow = np.nonzero(rate <= ONSET_RATE_RAD_S)[0]
    k_on = (0 if not slow.size else int(slow[-1]) + 1) if rate.size and rate[-1] > ONSET_RATE_RAD_S else None
    onset = float(a["grip"][i_l + k_on]) if k_on is not None else math.nan
    i_on = i_l + (k_on or 0)
    predicted_onset = max((b for _, b in drv.band), default=math.nan)
    ramp_rate = (hold_grip - drv.slip) / lower_s
    Rb = _quat_matrix(a["object_quaternion_true"][i_l])
    y = np.array([0.0, 1.0, 0.0])
    # About the pivot contact (parallel axes): I_c + M r^2, r the contact's distance (~R).
    inertia = float(y @ Rb @ np.asarray(om.inertia) @ Rb.T @ y) + sim.object_mass * radius ** 2
    # Past the onset the sliding contact's friction falls short by mu dF per N of grip, at
    # an arm 2 R about the pivot: a torque 2 R mu dF (onset_lag's k = 2 R mu).
    lag = onset_lag(ONSET_RATE_RAD_S, inertia, ramp_rate, 2 * radius * mu)
    # The state over the slip: each contact's material slip from the onset to the raise.
    # Relative to each fingertip (the fingers shake the can at 10-30 mm/s in the palm frame,
    # measured, seed 0; the thumb's contact moves with its tip at 0.1 mm/s relative).
    fv = {f: fingertip_velocity(a, i_on, i_r, hand, f, k)
          for f, k in zip(THUMB_INDEX.fingers, fidx)}
    slips = [material_slip(a, i_on, i_r, k, fv[f][0]) for f, k in zip(THUMB_INDEX.fingers, fidx)]
    # Lost: off the can at the raise, or for over a tenth of the window.
    lost = [a["contact_count"][i_r, k] == 0
            or np.mean(a["contact_count"][i_on:i_r + 1, k] == 0) > 0.1 for k in fidx]
    sim_state = tuple(4 if lo else (3 if s > SLIDE_DRIFT_M else 2) for s, lo in zip(slips, lost))
    ic, dist, ratio = instantaneous_centres(a, i_on, i_r, k_piv, MEASURE_RATE_RAD_S, *fv[finger])
    _, dist_palm, ratio_palm = instantaneous_centres(a, i_on, i_r, k_piv, MEASURE_RATE_RAD_S)
    # The pivot's own rotation, from its onset to the raise (from the lowering on, the held
    # can's shake before the onset, 0.2-0.5 deg about other axes, took the axis 10 deg off
    # a 3-4 deg pivot: index seed 2, measured).
    rv = rotation_vector(_quat_matrix(a["object_quaternion_true"][i_on]),
                         _quat_matrix(a["object_quaternion_true"][i_r]))
    axis_err = math.nan
    if pred is not None and pred.twist is not None and np.linalg.norm(rv) > 1e-3:
        w = pred.twist[3:]
        axis_err = math.degrees(math.acos(max(-1.0, min(1.0, float(w @ rv) / (
            np.linalg.norm(w) * np.linalg.norm(rv))))))
    rate_at_raise = (abs(math.degrees(float(a["object_angular_velocity_true"][i_r, 1])))
                     if drv.t_raise is not None else math.nan)
    angle = abs(math.degrees(rotation_about(_quat_matrix(a["object_quaternion_true"][i_l]),
                                            _quat_matrix(a["object_quaternion_true"][i_r]), y)))
    final = abs(math.degrees(rotation_about(_quat_matrix(a["object_quaternion_true"][i_l]),
                                            _quat_matrix(a["object_quaternion_true"][-1]), y)))
    pred_err = math.nan
    if pred is not None and pred.centre is not None:
        d = (pred.centre - PALM_TO_REF.T @ m.points[THUMB_INDEX.fingers.index(finger)])
        pred_err = float(1e3 * math.hypot(d[0], d[2]))
    share = math.nan
    if pred is not None and pred.twist is not None:
        ga = slip.gravity_strategy_angles(pred.twist)
        share = float(slip.gravity_work(0.0, phi, 1.0, pred.twist, 1.0) / ga.max_work_per_weight)
    tail = t >= t[-1] - 0.2
    i_t = int(np.nonzero(tail)[0][0])
    in_grasp = bool(np.all(a["contact_count"][tail][:, fidx] > 0))
    v_tail = float(np.linalg.norm(a["object_position_true"][-1] - a["object_position_true"][i_t])
                   / max(float(t[-1] - t[i_t]), 1e-9))
    turn_tail = abs(rotation_about(_quat_matrix(a["object_quaternion_true"][i_t]),
                                   _quat_matrix(a["object_quaternion_true"][-1]), y))
    held = in_grasp and v_tail < 0.005 and turn_tail <= ONSET_RATE_RAD_S * float(t[-1] - t[i_t])
    missed = []
    pst = pred.state if pred is not None else ()
    if sim_state != pst:
        missed.append(f"state: simulated {list(sim_state)}, predicted {list(pst)}")
    if sim_state != want:
        missed.append(f"desired pivot: simulated {list(sim_state)}, desired {list(want)}")
    pe = float(np.median(dist)) if dist.size else math.nan
    if not pe <= PIVOT_TOL_M:
        missed.append(f"pivot: instantaneous centre {1e3 * pe:.2f} mm from the {finger}'s "
                      f"contact (target <= {1e3 * PIVOT_TOL_M:.0f} mm; {dist.size} ticks)")
    if not axis_err <= AXIS_TOL_DEG:
        missed.append(f"axis: {axis_err:.1f} deg from the predicted (target <= {AXIS_TOL_DEG:.0f})")
    tol = ONSET_TOL_REL * predicted_onset
    if not (predicted_onset - lag - tol <= onset <= predicted_onset + tol):
        missed.append(f"onset: simulated {onset:.3f} N, predicted {predicted_onset:.3f} N "
                      f"(allowed [{predicted_onset - lag - tol:.3f}, {predicted_onset + tol:.3f}])")
    if target_deg and not abs(final - target_deg) <= 5.0:
        missed.append(f"target: final {final:.1f} deg, target {target_deg:.1f} +- 5")
    if not held:
        missed.append(f"held: the can is moving or left the grasp at the end (in the grasp "
                      f"{in_grasp}, {1e3 * v_tail:.1f} mm/s, turned {math.degrees(turn_tail):.2f} "
                      f"deg over the last 0.2 s)")
    r = PivotResult(
        seed=seed, pivot=pivot, tilt_deg=math.degrees(phi), desired_state=want,
        hold_grip_n=float(hold_grip), slip_grip_n=float(drv.slip), grip_chosen=drv.chosen,
        mu=float(mu), predicted_band_n=[(float(x), float(y_)) for x, y_ in drv.band],
        closed_form_band_n=closed_form_band(m.tangential_load, m.line_load, mu, pivot),
        closed_form_measured_n=closed_form_band_measured(m),
        predicted_onset_n=float(predicted_onset), onset_n=onset, onset_lag_n=float(lag),
        tangential_load_n=m.tangential_load, line_load_n=m.line_load,
        predicted_state=pst, predicted_outcome=pred.outcome if pred else "none",
        predicted_state_3d=pred.state_3d if pred else (),
        predicted_outcome_3d=pred.outcome_3d if pred else "none",
        predicted_twist=None if pred is None or pred.twist is None else [float(x) for x in pred.twist],
        predicted_centre_mm=None if pred is None or pred.centre is None else
        [float(1e3 * x) for x in pred.centre],
        predicted_pivot_error_mm=pred_err, simulated_state=sim_state,
        slip_mm=[float(1e3 * s) for s in slips], pivot_error_mm=float(1e3 * pe),
        pivot_error_p90_mm=float(1e3 * np.percentile(dist, 90)) if dist.size else math.nan,
        pivot_speed_ratio=float(np.median(ratio)) if ratio.size else math.nan,
        measured_ticks=int(dist.size),
        pivot_error_palm_mm=float(1e3 * np.median(dist_palm)) if dist_palm.size else math.nan,
        pivot_speed_ratio_palm=float(np.median(ratio_palm)) if ratio_palm.size else math.nan,
        axis_error_deg=axis_err, angle_deg=angle,
        target_deg=float(target_deg), final_deg=final, rate_at_raise_deg_s=rate_at_raise, gravity_work_share=share,
        gravity_palm=[float(x) for x in gravity_palm], held=bool(held),
        real_time_factor=float(duration / wall), **controller_counters(a, 0), missed=missed,
        recording=rec, t_lower=float(lower_start), t_raise=drv.t_raise, grips=a["grip"],
        centres=ic)
    if plot is not None:
        plot_pivot(r, Path(plot))
    return r


def pivot_summary(r: PivotResult) -> dict:
    """The JSON summary (registry COMMON_KEYS plus the task's numbers; flat values)."""
    a = r.recording.arrays
    outcome = ("dropped" if 4 in r.simulated_state else "held" if r.simulated_state == (2, 2)
               else "slid")
    d = common_summary("controlled-pivot", "soda_can", r.seed, r, a, 0, r.ok, outcome)
    pt = r.predicted_twist if r.predicted_twist is not None else [math.nan] * 6
    d.update(pivot=r.pivot, tilt_deg=r.tilt_deg, desired_state=code(r.desired_state),
             hold_grip_n=r.hold_grip_n, slip_grip_n=r.slip_grip_n, grip_chosen=r.grip_chosen,
             mu=r.mu, predicted_band_n=" ".join(f"{x:.4f}-{y:.4f}" for x, y in r.predicted_band_n),
             closed_form_band_lo_n=r.closed_form_band_n[0], closed_form_band_hi_n=r.closed_form_band_n[1],
             closed_form_measured_lo_n=r.closed_form_measured_n[0],
             closed_form_measured_hi_n=r.closed_form_measured_n[1],
             predicted_onset_N=r.predicted_onset_n, onset_N=r.onset_n, onset_lag_N=r.onset_lag_n,
             tangential_load_n=r.tangential_load_n, line_load_n=r.line_load_n,
             predicted_state=code(r.predicted_state), predicted_outcome=r.predicted_outcome,
             predicted_state_3d=code(r.predicted_state_3d) if r.predicted_state_3d else 0,
             predicted_outcome_3d=r.predicted_outcome_3d,
             **{f"predicted_twist_{k}": float(x) for k, x in zip(("vx", "vy", "vz", "wx", "wy", "wz"), pt)},
             predicted_pivot_error_mm=r.predicted_pivot_error_mm,
             simulated_state=code(r.simulated_state), state_agrees=r.simulated_state == r.predicted_state,
             slip_thumb_mm=r.slip_mm[0], slip_index_mm=r.slip_mm[1],
             pivot_error_mm=r.pivot_error_mm, pivot_error_p90_mm=r.pivot_error_p90_mm,
             pivot_speed_ratio=r.pivot_speed_ratio, pivot_error_palm_mm=r.pivot_error_palm_mm,
             pivot_speed_ratio_palm=r.pivot_speed_ratio_palm, measured_ticks=r.measured_ticks,
             twist_axis_error_deg=r.axis_error_deg, angle_deg=r.angle_deg,
             target_deg=r.target_deg, final_deg=r.final_deg,
             rate_at_raise_deg_s=r.rate_at_raise_deg_s,
             gravity_work_share=r.gravity_work_share,
             **{f"gravity_palm_{k}": float(x) for k, x in zip("xyz", r.gravity_palm)},
             unwanted_slip=r.simulated_state != r.desired_state, missed="; ".join(r.missed))
    return d


def run_controlled_pivot_summary(pivot: str = "thumb", tilt_deg: float = TILT_DEG,
                                 hold_grip: float = CAN.default_hold_n,
                                 slip_grip: float | None = None, target_deg: float = 10.0,
                                 duration: float = 3.0, seed: int = 0) -> dict:
    return pivot_summary(run_controlled_pivot(pivot=pivot, tilt_deg=tilt_deg, hold_grip=hold_grip,
                                              slip_grip=slip_grip, target_deg=target_deg,
                                              duration=duration, seed=seed))


register_task(TaskSpec("controlled-pivot", run_controlled_pivot_summary, (
    TaskParam("pivot", "thumb", str, "--pivot", "thumb or index: the contact the can turns about"),
    TaskParam("tilt_deg", TILT_DEG, float, "--tilt", "deg, eq. 3.5's phi (its sign by the pivot)"),
    TaskParam("hold_grip", CAN.default_hold_n, float, "--hold-grip", "N"),
    TaskParam("slip_grip", None, float, "--slip-grip", "N (None: the analysis chooses)"),
    TaskParam("target_deg", 10.0, float, "--target", "deg (0: no raise)"),
    TaskParam("duration", 3.0, float, "--duration", "simulated s"),
    TaskParam("seed", 0, int, "--seed"),
), doc="pivot the can about a chosen fingertip (seed 000 eq. 3.2)"))


def plot_pivot(r: PivotResult, path: Path) -> Path:
    """The grip and the predicted band; each contact's slip speed; the instantaneous centres
    in the grasp plane around the pivot's contact."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    a = r.recording.arrays
    t = a["t"]
    hand = dexhand.utah_mit_hand()
    i_l = int(np.searchsorted(t, r.t_lower))
    fig, ax = plt.subplots(3, 1, figsize=(8, 9))
    ax[0].plot(t, r.grips, "C3", label="grip (commanded, the index)")
    for lo, hi in r.predicted_band_n:
        ax[0].axhspan(lo, hi, color="C2", alpha=0.2,
                      label=f"predicted {list(r.desired_state)} band (pivot about the {r.pivot})")
    ax[0].set_ylabel("N")
    ax[0].legend(loc="upper right", fontsize=8)
    for f in THUMB_INDEX.fingers:
        k = hand.finger_index(f)
        vf, _ = fingertip_velocity(a, i_l, len(t) - 1, hand, f, k)
        sl = slice(i_l, len(t))
        w = a["object_angular_velocity_true"][sl]
        v = (a["object_linear_velocity_true"][sl]
             + np.cross(w, a["contact_point_true"][sl, k] - a["object_position_true"][sl]) - vf)
        ax[1].plot(t[sl], 1e3 * np.linalg.norm(v, axis=1), label=f"{f}: slip speed")
    ax[1].set_ylabel("mm/s, relative to the fingertip")
    ax[1].set_xlabel("time (s)")
    ax[1].legend(loc="upper left", fontsize=8)
    ax[1].set_xlim(t[i_l], t[-1])
    k = hand.finger_index(PIVOTS[r.pivot][0])
    i_r = int(np.searchsorted(t, r.t_raise)) if r.t_raise is not None else len(t) - 1
    cp = a["contact_point_true"][i_r, k]
    if r.centres is not None and len(r.centres):
        ax[2].plot(1e3 * (r.centres[:, 0] - cp[0]), 1e3 * (r.centres[:, 2] - cp[2]), ".",
                   ms=3, label="instantaneous centre (relative to the fingertip)")
    ax[2].plot([0], [0], "k+", ms=12, label=f"the {r.pivot}'s contact at the raise")
    th = np.linspace(0, 2 * np.pi, 100)
    ax[2].plot(1e3 * PIVOT_TOL_M * np.cos(th), 1e3 * PIVOT_TOL_M * np.sin(th), "k--", lw=1,
               label=f"tolerance {1e3 * PIVOT_TOL_M:.0f} mm")
    ax[2].set_aspect("equal")
    ax[2].set_xlabel("palm x (mm)")
    ax[2].set_ylabel("palm z (mm)")
    ax[2].legend(loc="upper right", fontsize=8)
    fig.suptitle(f"controlled-pivot: predicted {list(r.predicted_state)}, simulated "
                 f"{list(r.simulated_state)}, seed {r.seed}")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


# ------------------------------------------------------------------ CLI
def add_arguments(p) -> None:
    p.add_argument("--pivot", choices=tuple(PIVOTS), default="thumb",
                   help="the contact the can turns about: thumb ([2, 3], the wrist tilted so "
                        "that gravity pushes the can into the thumb) or index ([3, 2])")
    p.add_argument("--tilt", type=float, default=TILT_DEG,
                   help=f"the wrist tilt, deg in (0, 60) (eq. 3.5's phi; default {TILT_DEG:g})")
    p.add_argument("--hold-grip", type=float, default=CAN.default_hold_n,
                   help=f"grip before and after, N (default {CAN.default_hold_n:g})")
    p.add_argument("--slip-grip", type=float, default=None,
                   help="grip to lower to, N (default: 3/4 up the predicted band)")
    p.add_argument("--target", type=float, default=10.0,
                   help="raise the grip again at this pivot angle, deg (default 10; 0: never)")
    p.add_argument("--duration", type=float, default=3.0, help="simulated s (default 3)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--plot", default="out/controlled-pivot.png", help="PNG ('' for none)")
    p.add_argument("--json", default="", metavar="FILE", help="write the summary as JSON")


def cli_run(args) -> int:
    """``dexhand run controlled-pivot ...`` (tasks/task_cli.py parses and reports errors):
    0 when every target is met, 1 (MISSED lines) when not; a bad option raises."""
    from .task_cli import _finish, check_seed, number, task_outputs

    check_seed(args)
    for name in ("--tilt", "--hold-grip", "--duration"):
        number(args, name, positive=True)
    number(args, "--target")
    outputs = task_outputs(args)
    r = run_controlled_pivot(pivot=args.pivot, tilt_deg=args.tilt, hold_grip=args.hold_grip,
                             slip_grip=args.slip_grip, target_deg=args.target,
                             duration=args.duration, seed=args.seed, plot=outputs["plot"])
    return _finish(r, outputs, pivot_summary(r))
