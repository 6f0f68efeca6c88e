"""Controlled slip in a two-finger pinch (seed 000 ch. 3, 6 and 8; issue 16): the soda can
spinning between two fingers, the pen sliding along its axis.

STATUS: the can's spin and the pen's slide run on the hand and meet their targets (seeds
0-3; `dexhand run controlled-pinch [--object pen]`, tests/python/test_controlled_pinch.py).
The pen left the pinch about 0.1 s after release at the can's gains (2000 N/m, 15 N s/m):
the damping acting on the joint rates' estimate, whose 100 Hz filter lags (not its noise:
ideal sensors but that filter lose it too), on a 10 g object. At 500 N/m and 5 N s/m
(PEN_STIFFNESS, PEN_DAMPING) it is held, slides at the predicted grip and is caught again.
What bounded the can before, measured:
- HOLD (the force distribution) with thumb + middle: the QP is infeasible on every tick, two
  hard-finger contacts on one line cannot balance a moment about it. Not used.
- HYBRID thumb + middle: the middle can push at most 5.1 N in that posture within its
  tendons (hybrid_force_scale), under the can's spin onset. THUMB_INDEX reaches 9.25 N.
- Two MOVERs leave the pair's common motion along the pinch line free (6 mm drift in
  0.6 s): the palm -x finger is now the FULCRUM. hybrid_damping 3 N s/m let the can
  oscillate along the line until dropped: 15 N s/m (HYBRID_DAMPING).
- The can turned 3 deg onto the palm at the old centre: it is now 60 mm above the palm with
  its centre of mass toward -y, so that the spin lowers the shorter end over the hand.
Bullet's twisting friction creeps below its limit (the can turns at 0.02-0.07 rad/s at 1.5
times the onset grip, at 50 or 300 solver iterations; the fingers' damping on the sensed
joint rates shakes the can at up to 10 mm/s about a point steady to 0.1 mm): the onset is
where the spin rate passes ONSET_RATE_RAD_S for good, and its lag behind the predicted onset
is in closed form (onset_lag).
The can's map over the grip (scripts/controlled_pinch_map.py) traced against pybullet:
Bullet's friction is this analysis's model (btMultiBodyConstraintSolver::solveSingleIteration
clamps the two lateral rows together to the cone mu N and the spinning row separately to
c N: separate limits, no limit-surface coupling), and with ideal sensors every run outside
+-10 % of a boundary is in the predicted state (--sensors ideal). With the default sensors
the sensor noise shakes the thumb (its contact force varies by 13 % tangentially, 5 %
along the normal at the hold, std) and the can slides up to 7-20 % above the [2, 2] band's
bottom by seed (4.0 N at seeds 0-3, 4.5 N at seed 0 in the map): not modelled. Bullet's URDF cylinder is a
32-gon hull (no URDF_USE_IMPLICIT_CYLINDER), and the tips rest on two of its edges. Its
normals there tilt 1.4 and 3.8 deg (the tips sit below the edges), so the normals lift the can by
about 0.09 N per newton of grip, and the thumb carries 58 % of the friction (seed 0).
The two effects nearly cancel at the slide boundary (the ideal-sensor map agrees).

The grasp (PinchPosture): two fingertips (the can: thumb and index; the pen: thumb and
middle) press the object's side from palm -x and +x at one palm y (the pinch line, along
palm x), the cylinder's axis along palm y. The other fingers are FREE (straight, clear of
the object). The controller runs HYBRID (seed 004 eq. 1): the palm -x finger is a FULCRUM
(stiff, its target grip / K inside the object), the other a MOVER, force along the contact
normal (the grip, commanded directly) and stiffness along the tangents; the tangential
targets are lifted by the sag under half the weight. (The grasp controller's HOLD is not used: its force distribution has hard-finger
contacts, for which two contacts on one line cannot balance a moment about the line, so
its QP is infeasible for the can's offset weight and it falls back to 1.4 N; and in HOLD
the three-finger pen squeezes out of the grasp within 0.1 s at any grip, measured.)

What slips (the analysis, all from the grasp as measured in the simulator at the end of
the hold, in the palm axes with the origin at the centre of mass):
- The can, ``desired='spin'``: its centre of mass is OFFSET_M off the pinch line along its
  axis, so gravity has a moment m g d about the pinch line. Two contacts on one line can
  resist a moment about that line only by torsion at the contacts (the soft finger,
  seed 000 fig. 2.2, type 1): the can spins about the pinch line (the axis through the two
  fingers, a diameter of the can; not the can's own cylinder axis: that axis holds the
  centre of mass, so gravity does no work on a spin about it, eq. 3.6) when the two
  contacts' twisting limits are overcome, state [2, 2] (point contacts with friction), and
  slides when the tangential load passes mu F, [3, 3]. The band of [2, 2] is the grip the
  task lowers to; it raises the grip again at the target angle.
- The pen, ``desired='slide'``: pulled (and, the wrist turned by eq. 3.7, pulled by
  gravity) along its axis: [3, 3] is the slide along the load, once half the load along
  the axis passes mu F at the larger contact force (both contacts slide; below the smaller
  one's, [3, 1] in a strip 0.04 N wide). Two frictionless points leave eq. 3.2 more than one
  twist (the slide, and turns about the pinch line and the pen's axis that the load does no
  work on); the predicted twist is the preferred translation (preferred_translation).

The simulator's twisting limit (what the prediction uses, as the issue allows): Bullet's
spinning friction is a torque limit c F_n per contact, c = s_a mu_b + s_b mu_a (m;
btManifoldResult::calculateCombinedSpinningFriction: each body's spinning friction times
the other's lateral friction). The hand's fingertip rubber has s = 0.3 mm (urdf_merge.py),
mu 1.0; the can s = 0.1 mm, mu 0.5: c = 0.25 mm (measured here with a sphere on a box:
the limit is between 2.4e-3 and 2.5e-3 N m at 9.81 N, c F = 2.45e-3). Seed 000's Hertz
limit (eq. 6.17-6.19) is beta F^(4/3); the analysis (contact_type_from_wrench) takes beta,
so each contact is given beta_i = c / F_i^(1/3), the beta at which Hertz and Bullet agree
at that contact's force; the grip band is found by a scan over the grip with the contacts
rebuilt at each grip (grasp_force_range holds beta fixed). The summary also gives what the
Salisbury fingertip's Hertz law (eq. 6.19) would allow at the predicted onset.

The wrist: the gravity strategy (eq. 3.5-3.7) for the desired twist sets the hand's base
pose before the grasp is made (Simulation(wrist_quaternion=...)): for the can's spin the
centroid moves along palm -z, so the palm stays up (theta = phi = 0); for the pen's slide
along palm -y the hand is turned 90 deg about palm x (theta = 90 deg) so that gravity
lies along the pen's axis. run_wrist_turn (``dexhand run wrist-turn``) turns it during the
grasp instead: the can held at a grip that holds it with the hand turned 60 deg about the
pinch line, then the hand's base turned back toward eq. 3.7's palm up (a driven wrist,
Simulation(driven_wrist=True): Bullet moves the free base, the fingers and the can feel the
turn), the controller's gravity following it (GraspController.set_gravity) and the analysis
run on the grasp measured every 10 ms, with the turn's d'Alembert load.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np

import dexhand

from .controlled_slip import (_dir, _matrix_quat, _quat_matrix, code,
                              state_targets_missed)
from .registry import common_summary
from .report import ControllerCounters, controller_counters, finish_figure

@dataclasses.dataclass(frozen=True)
class PinchPosture:
    """Where the pinch is made: two fingertips press the cylinder's side from palm -x
    (fingers[0]) and +x (fingers[1]) at palm y ``pinch_y``, the cylinder's centre at palm
    (x, z) ``center_xz`` (m); ``start``: each pinch finger's IK start (rad, its 4 joints;
    a finger has one redundant joint, and the start picks the branch with the larger
    normal-force bound, normal_force_bound)."""

    name: str
    fingers: tuple
    pinch_y: float
    center_xz: tuple
    start: tuple

    @property
    def free(self) -> tuple:
        return tuple(f for f in ("thumb", "index", "middle", "ring") if f not in self.fingers)


#: The pinch posture of the task. Chosen by the tendon bound (normal_force_bound over
#: centres x 0.085-0.115, z 0.045-0.065, pinch y -0.025-0.025 m in 5 mm steps, six IK
#: branches per finger, the can's weight shared): thumb and index reach 10.9 N here
#: (thumb 10.90 N, index 10.98 N; tests/python/test_controlled_pinch.py), above the can's
#: spin onset 7.46 N; thumb and middle reach at most 9.25 N anywhere on that grid and
#: 5.1 N in THUMB_MIDDLE; thumb and ring 5.7 N. z 0.050: the can's bottom 17 mm above the
#: palm, clear of the straight free fingers (tip radius 11 mm).
THUMB_INDEX = PinchPosture("thumb-index", ("thumb", "index"), -0.005, (0.120, 0.060),
                           ((-0.266, 0.666, 0.265, 1.236), (0.331, 0.179, 0.976, 0.454)))
#: The earlier posture (initial_grasp.py's grasp centre, thumb and middle): the middle
#: presses at most ~5.1 N here (tests/python/test_hybrid_tendon_limit.py), below the
#: can's spin onset.
THUMB_MIDDLE = PinchPosture("thumb-middle", ("thumb", "middle"), 0.0, (0.085, 0.075),
                            (None, None))
POSTURES = {p.name: p for p in (THUMB_INDEX, THUMB_MIDDLE)}
#: Backwards names (the thumb-middle posture's fingers; test_hybrid_tendon_limit.py).
PINCH_FINGERS = THUMB_MIDDLE.fingers
FREE_FINGERS = THUMB_MIDDLE.free
#: Damping of the fingers (N s/m, HYBRID hybrid_damping; the MOVER's normal axis gets a
#: tenth). The default 3 N s/m let the can oscillate along the pinch line between the
#: FULCRUM's spring and the MOVER after release, growing until the can was dropped at
#: 0.7 s; at 15 N s/m it settles within 0.05 s (measured, seed 0).
HYBRID_DAMPING = 15.0
#: Tangential stiffness of the MOVER fingers (N/m; HYBRID hybrid_stiffness). The
#: default 300 N/m lets each fingertip sag 6 mm under half the can's weight (1.87 N); at
#: 2000 N/m it is 0.9 mm.
HYBRID_STIFFNESS = 2000.0
#: The pen's gains (N/m, N s/m). At the can's 2000 N/m and 15 N s/m the 10 g pen leaves the
#: pinch 0.1 s after release along the pinch line (seed 0), and so at 15 N s/m with 5 or 40
#: N s/m, or without the force feedback (hybrid_force_gain 0). The driver is the phase lag
#: of the joint-rate estimate, not its noise: with every sensor ideal (raw backward
#: difference) it holds; with every noise, bias and hysteresis zero but the 100 Hz rate
#: filter kept it is lost at 0.47 s; it holds there at 1000 or 500 N/m. With the default
#: sensors, 500 N/m: lost at 15 or 25 N s/m, held at 5, 8 and 10 N s/m (seeds 0-3, 1.5 s),
#: the pen shaking at 4, 9 and 15 mm/s on average: the damping on the filtered joint rates
#: drives the shake. Sag under half the pen's weight at 500 N/m: 0.1 mm.
PEN_STIFFNESS = 500.0
PEN_DAMPING = 5.0
#: The pen's raise lead (s; RAISE_LEAD_S for the can): raised at 0.2 m/s, the pen slid on
#: 0.8 mm (4 ms of that speed) before the grip came back (measured, seed 0); at the can's
#: 0.03 s it was raised 6 mm short of a 10 mm target.
PEN_RAISE_LEAD_S = 0.004
#: The object is pinned (held in place by the simulator) for this long while the
#: fingers' forces build up (the actuators lag; a released can falls 26 mm onto the
#: palm in the first 0.3 s otherwise, measured).
PIN_S = 0.3
#: Fingertip stiffness of the prediction (eq. 5.1; contact frame x, y tangent, z normal):
#: tangential, normal (N/m) and about the normal (N m/rad). Two contacts on one line share
#: the moment about it in proportion to K_TWIST (equal here: halves) and the tangential
#: load by moment balance (halves, whatever the springs).
K_T = 1000.0
K_N = 2000.0
K_TWIST = 0.05
#: The analysis's grip scan step (N) before each state change is bisected to BISECT_N.
SCAN_N = 0.05
BISECT_N = 1e-4
#: Contact drift in the object frame (m) beyond which a contact slid (controlled_slip.py).
SLIDE_DRIFT_M = 0.002
#: Rotation of the object about the pinch line (deg) beyond which its contacts twisted.
SPIN_DEG = 2.0
#: Onset of the slip while the grip is lowered: the object's angular speed about the
#: pinch line (rad/s; the can) or its speed (m/s; the pen) first above these.
#: The rate is above Bullet's twisting creep: at a grip 1.5 times the onset the can turns
#: at 0.02-0.07 rad/s, at any solver iteration count (50 or 300; measured, seed 0).
ONSET_RATE_RAD_S = 0.1
ONSET_SPEED_M_S = 0.01
#: The simulated onset may lie this fraction of the predicted onset either side of it
#: (beyond the detection lag, onset_lag): the prediction's inputs are measured at one tick,
#: the offset of the centre of mass from the pinch line (0.75 mm) to +-0.05 mm (7 %), and
#: the contact forces follow the grip to +-3 % over the ramp (measured, seed 0).
ONSET_TOL_REL = 0.10
#: The grip is raised this many seconds of the current rate before the target (the can;
#: PinchObject.raise_lead_s).
RAISE_LEAD_S = 0.03


@dataclasses.dataclass(frozen=True)
class PinchObject:
    name: str
    desired: str                # 'spin' or 'slide'
    offset_m: float             # centre of mass off the pinch line along palm +y (m)
    default_pull_n: float       # pull along the desired slide (N; 0: gravity alone)
    default_target: float       # deg (spin) or m (slide)
    posture: str = "thumb-index"  # the default PinchPosture
    default_hold_n: float = 8.3   # the grip before and after the slip (N)
    stiffness_n_m: float = 2000.0   # HYBRID hybrid_stiffness (N/m): HYBRID_STIFFNESS for the can
    damping_n_s_m: float = 15.0     # HYBRID hybrid_damping (N s/m): HYBRID_DAMPING for the can
    raise_lead_s: float = 0.03      # the grip is raised this many s of the current rate early

    def desired_twist(self) -> np.ndarray:
        """The desired unit twist [v; w] at the centroid, palm frame (as placed, before the
        wrist is turned). The spin: about the pinch line (palm x) in the sense gravity (palm
        -z with the palm up) drives, v = w x (c - p) = w x (d y) along -z; the slide:
        along palm -y."""
        if self.desired == "spin":
            w = np.array([-math.copysign(1.0, self.offset_m), 0.0, 0.0])
            return np.concatenate([np.cross(w, [0.0, self.offset_m, 0.0]), w])
        return np.array([0.0, -1.0, 0.0, 0.0, 0.0, 0.0])


#: The can: 0.38 kg, r 33 mm; its centre 0.9 mm off the pinch line toward palm -y (so that
#: the spin lowers its -y end, the shorter one over the hand: 10 deg turn 7 mm clear of
#: the palm). The offset sets the spin's onset m g d / (2 c) = 6.7 N against the slide's
#: W / (2 mu) = 3.7 N (the [2, 2] band between; measured d 0.75 mm at the hold: 5.6 N);
#: held at 8.3 N, under the fingers' tendon bound 9.25 N (THUMB_INDEX). The pen: 10 g,
#: r 4.5 mm, in the thumb-middle posture (the thumb cannot reach a pen between it and the
#: index at THUMB_INDEX's centre), held at 3 N.
PINCH_OBJECTS = {
    "soda_can": PinchObject("soda_can", "spin", -0.0009, 0.0, 10.0, "thumb-index", 8.3),
    "pen": PinchObject("pen", "slide", 0.0, 1.0, 0.01, "thumb-middle", 3.0,
                       PEN_STIFFNESS, PEN_DAMPING, PEN_RAISE_LEAD_S),
}
#: Desired states, seed 000's contact type numbers (the two pinch fingers).
STATES = {"spin": (2, 2), "slide": (3, 3), "hold": (1, 1)}


def pinch_placement(hand: dexhand.HandModel, obj: dexhand.ObjectModel, offset: float,
                    seed: int = 0, posture: PinchPosture = THUMB_MIDDLE):
    """(q, object position, object quaternion wxyz): the cylinder's axis along palm -y,
    its centre at posture.center_xz and palm y = posture.pinch_y + offset, the two pinch
    tip spheres touching its side at palm y = posture.pinch_y (initial_grasp.finger_ik
    from posture.start)."""
    from dexhand.sim.initial_grasp import finger_ik

    if obj.shape != dexhand.ObjectModel.Shape.CYLINDER:
        raise ValueError(f"controlled-slip pinch: {obj.name} is not a cylinder")
    r = float(obj.half_extents[0])
    x, z = posture.center_xz
    rng = np.random.default_rng(seed)
    q = np.zeros(hand.num_joints)
    for f, side, start in zip(posture.fingers, (-1.0, 1.0), posture.start):
        rt = hand.fingertip_radius(f)
        q, err = finger_ik(hand, f, np.array([x + side * (r + rt), posture.pinch_y, z]), q, rng,
                           start=start)
        if err > 1e-4:
            raise RuntimeError(f"controlled-slip pinch: the {f} cannot reach {obj.name}'s side "
                               f"(tip error {1e3 * err:.2f} mm)")
    quat = np.array([math.cos(math.pi / 4), math.sin(math.pi / 4), 0.0, 0.0])  # z -> palm -y
    return q, np.array([x, posture.pinch_y + offset, z]), quat


def normal_force_bound(hand: dexhand.HandModel, finger: str, q, normal, tangential=(0, 0, 0),
                       gravity=None, pretension: float = 2.0) -> float:
    """The largest push (N) that ``finger`` at ``q`` can make along ``normal`` (palm frame,
    unit: the direction the tip pushes) within its tendon limits while it also carries
    ``tangential`` (N, palm) and its own weight: HYBRID's bound exactly
    (hybrid_force_scale, control/hybrid_law.hpp, with the tangents and gravity kept
    whole; the null-space posture torque, zero at the posture held, is left out).
    ``gravity``: palm frame (m/s^2; the hand model's if None). 0 if the tangential load
    and gravity alone exceed the limits."""
    fi = hand.finger_index(finger)
    sl = slice(4 * fi, 4 * fi + 4)
    J = np.asarray(hand.fingertip_jacobian(finger, q))[:3]   # 3 x 4, this finger's joints
    g0 = np.asarray(hand.get_gravity()).copy()
    try:
        if gravity is not None:
            hand.set_gravity(np.asarray(gravity, dtype=float))
        g = np.asarray(hand.gravity(np.asarray(q, dtype=float)))[sl]
    finally:
        hand.set_gravity(g0)
    al = dexhand.TendonAllocator(hand, pretension)
    base = g + J.T @ np.asarray(tangential, dtype=float)
    if dexhand.hybrid_force_scale(al, fi, g, base - g) < 1.0:
        return 0.0
    ref = 1000.0   # N: far above any finger's reach, so the scale is the bound / ref
    return ref * dexhand.hybrid_force_scale(al, fi, base, J.T @ (ref * np.asarray(normal, dtype=float)))


def simulator_friction(sim, fingers=THUMB_MIDDLE.fingers) -> tuple[float, float]:
    """(mu, c): Bullet's combined lateral friction (the product) and twisting coefficient
    c = s_o mu_f + s_f mu_o (m) between the object and the pinch fingertips, read from
    pybullet (getDynamicsInfo). Raises if the two fingertips differ."""
    import pybullet as pb

    w = sim.world
    cl = w.client
    info = pb.getDynamicsInfo(sim.object_id, -1, physicsClientId=cl)
    mu_o, s_o = float(info[1]), float(info[7])
    vals = set()
    for f in fingers:
        g = sim.hand.finger_index(f)
        links = [ln for ln, grp in enumerate(w.contact_group_of_link) if grp == g]
        # The fingertip: the group's link with the most spinning friction (its rubber).
        tip = max(links, key=lambda ln: pb.getDynamicsInfo(w.hand_id, ln, physicsClientId=cl)[7])
        di = pb.getDynamicsInfo(w.hand_id, tip, physicsClientId=cl)
        vals.add((float(di[1]), float(di[7])))
    if len(vals) != 1:
        raise RuntimeError(f"controlled-slip pinch: the pinch fingertips differ in friction {vals}")
    mu_f, s_f = vals.pop()
    return mu_o * mu_f, s_o * mu_f + s_f * mu_o


@dataclasses.dataclass
class PinchGrasp:
    """The pinch in its analysis frame A: palm axes with the origin at the centre of mass
    (the defaults), or, as measured (measure_pinch), the pinch frame: x along the line from
    the first contact to the second, the origin midway, so that the contact frames are
    axis-aligned and the cone rows exact (twist_cone.hpp)."""

    points: np.ndarray         # 2 x 3 m: the two pinch fingers' contact points (A)
    normals: np.ndarray        # 2 x 3 outward unit normals (A)
    normal_forces: np.ndarray  # 2 N
    grip: float                # the commanded normal force at that tick, N
    mu: float
    twist_coefficient: float   # c (m): twisting limit c F per contact
    load: np.ndarray           # 6: gravity + pull at the centre of mass, a wrench at A's origin
    frame: np.ndarray = dataclasses.field(default_factory=lambda: np.eye(3))  # A's axes in palm
    com: np.ndarray = dataclasses.field(default_factory=lambda: np.zeros(3))  # centre of mass (A)
    normal_angle_deg: float = 0.0  # the measured normals' largest angle from the pinch line

    def forces(self, grip: float) -> np.ndarray:
        """The normal forces at another grip: proportional to the command."""
        return self.normal_forces * (grip / self.grip)

    @property
    def line(self) -> np.ndarray:
        """The pinch line's unit direction, first contact to second, in palm axes."""
        d = self.points[1] - self.points[0]
        return self.frame @ (d / np.linalg.norm(d))

    def twist_palm(self, twist) -> np.ndarray:
        """A twist [v; w] at A's origin in A's axes -> at the centre of mass, palm axes."""
        v, w = np.asarray(twist[:3], dtype=float), np.asarray(twist[3:], dtype=float)
        return np.concatenate([self.frame @ (v + np.cross(w, self.com)), self.frame @ w])

    def offset(self) -> np.ndarray:
        """The centre of mass from the pinch line (palm axes, m): its perpendicular part."""
        mid = 0.5 * (self.points[0] + self.points[1])
        d = self.points[1] - self.points[0]
        u = d / np.linalg.norm(d)
        r = self.com - mid
        return self.frame @ (r - (r @ u) * u)

    def load_moment(self) -> float:
        """The load's moment about the pinch line (N m, about the first-to-second direction)."""
        mid = 0.5 * (self.points[0] + self.points[1])
        d = self.points[1] - self.points[0]
        return float(np.cross(self.com - mid, self.load[:3]) @ (d / np.linalg.norm(d)))


def measure_pinch(truth: dict, grip: float, mu: float, c: float, mass: float, gravity_palm,
                  pull_palm, fingers=THUMB_MIDDLE.fingers) -> PinchGrasp:
    """The PinchGrasp of one tick's Simulation.truth() (``fingers``: the pinch's two), in
    the pinch frame (PinchGrasp). The contact normals are taken along the pinch line: the
    cylinder's radial normals at Bullet's contact points are within normal_angle_deg of it
    (0.3 deg, measured), inside seed 000's tolerance band (sec. 2.5.1), and two contacts
    on one line are the degenerate case where the spin about the line is reciprocal to
    every contact wrench: the 0.3 deg, rounded, decided which sense of the spin was
    permitted (the predicted outcome flipped between 'held' and a spin against gravity)."""
    p = np.asarray(truth["object_position"])
    R = _quat_matrix(truth["object_quaternion"])
    idx = [dexhand.utah_mit_hand().finger_index(f) for f in fingers]
    if not np.all(np.asarray(truth["contact_count"])[idx] > 0):
        raise RuntimeError(f"controlled-slip pinch: a pinch finger is not touching "
                           f"(contact counts {np.asarray(truth['contact_count'])[:4]})")
    pts = np.asarray(truth["contact_point"])[idx] - p
    axis = R[:, 2]
    rad = [x - (x @ axis) * axis for x in pts]
    radial = np.array([r / np.linalg.norm(r) for r in rad])
    u = (pts[1] - pts[0]) / np.linalg.norm(pts[1] - pts[0])
    ang = max(math.degrees(math.acos(min(1.0, abs(float(n @ u))))) for n in radial)
    # The pinch frame: x = u, z = the palm z made perpendicular to u (or palm y).
    ref = np.array([0.0, 0.0, 1.0]) if abs(u[2]) < 0.9 else np.array([0.0, 1.0, 0.0])
    z = ref - (ref @ u) * u
    z /= np.linalg.norm(z)
    A = np.column_stack([u, np.cross(z, u), z])
    mid = 0.5 * (pts[0] + pts[1])
    half = 0.5 * float(np.linalg.norm(pts[1] - pts[0]))
    com = A.T @ (-mid)
    f = A.T @ (mass * np.asarray(gravity_palm, dtype=float) + np.asarray(pull_palm, dtype=float))
    return PinchGrasp(np.array([[-half, 0.0, 0.0], [half, 0.0, 0.0]]),
                      np.array([[-1.0, 0.0, 0.0], [1.0, 0.0, 0.0]]),
                      np.asarray(truth["contact_normal_force"])[idx].copy(), float(grip), mu, c,
                      np.concatenate([f, np.cross(com, f)]), A, com, ang)


def slip_grasp_at(m: PinchGrasp, grip: float):
    """The dexhand.slip SlipGrasp (3D) at ``grip``: each contact's Hertz beta set to
    c / F_i^(1/3), so that beta F_i^(4/3) is Bullet's c F_i; and its grasp wrenches."""
    from dexhand import slip

    F = m.forces(grip)
    k = np.array([K_T, K_T, K_N, 0, 0, K_TWIST])
    contacts = [slip.make_slip_contact(m.points[j], m.normals[j], k, m.mu,
                                       m.twist_coefficient / max(F[j], 1e-9) ** (1.0 / 3.0),
                                       slip.LocalSurface.plane()) for j in range(2)]
    return slip.SlipGrasp(contacts, planar=False), [np.array([0, 0, -Fj, 0, 0, 0]) for Fj in F]


@dataclasses.dataclass
class PinchPrediction:
    state: tuple
    outcome: str             # held, unique, multiple
    twist: np.ndarray | None  # unit twist [v; w], palm axes at the centre of mass


def predict_pinch(m: PinchGrasp, grip: float) -> PinchPrediction:
    """The constraint state (eq. 5.9 + 6.17) at ``grip`` and its motion (eq. 3.2)."""
    from dexhand import slip

    g, gw = slip_grasp_at(m, grip)
    state = slip.constraint_state(g, gw, m.load)
    types = [slip.contact_type(c) for c in state]
    mo = slip.state_motion(g, types, m.load)
    out = {0: "held", 1: "unique", 2: "multiple"}[int(mo.outcome.value)]
    twist = None
    if out == "unique":
        twist = np.asarray(mo.twist)
    elif out == "multiple":
        perm = slip.grasp_permissible_twists(g, types)
        twist = slip.narrow_by_finite_motion(g, types, slip.slip_motion(perm, m.load), 1e-12)
        if twist is None:
            twist = preferred_translation(perm, m.load)
    if twist is not None:
        twist = m.twist_palm(twist)
        twist = twist / np.linalg.norm(twist)
    return PinchPrediction(tuple(int(c) for c in state), out, twist)


def preferred_translation(cone, load) -> np.ndarray | None:
    """Of the translations [v; 0] in the permissible cone ``cone`` (TwistCone, rows A t >= 0),
    the unit v the load's force does the most work on (seed 000 eq. 3.1: the preferred twists
    are we . t > 0; among the translations, the most preferred): f projected onto the null
    space of the rows it would violate (an active set over at most three rows), checked
    exactly with cone.contains. None if no translation is preferred. For the pen's [3, 3] (two
    frictionless points, normals along +-x) it is the load without its part along the pinch
    line: where a slide between two fingertips goes when more than one twist is left (eq.
    3.2 'multiple', narrow_by_finite_motion leaving more than one generator)."""
    import itertools

    f = np.asarray(load[:3], dtype=float)
    A = np.asarray(cone.rows, dtype=float)[:, :3] if cone.num_rows else np.zeros((0, 3))
    best, best_w = None, 0.0
    for k in range(0, min(3, len(A)) + 1):
        for S in itertools.combinations(range(len(A)), k):
            v = f.copy()
            if S:
                B = A[list(S)]
                v = v - B.T @ np.linalg.lstsq(B @ B.T, B @ v, rcond=None)[0]
            n = np.linalg.norm(v)
            if n < 1e-12:
                continue
            v = np.where(np.abs(v / n) < 1e-12, 0.0, v / n)
            v /= np.linalg.norm(v)
            w = float(f @ v)
            if w > best_w + 1e-15 and cone.contains(np.concatenate([v, np.zeros(3)])):
                best, best_w = np.concatenate([v, np.zeros(3)]), w
    return best


def state_intervals(m: PinchGrasp, lo: float, hi: float) -> list[tuple[float, float, tuple]]:
    """The predicted state over grips [lo, hi]: (from, to, state) intervals, each change
    bisected to BISECT_N."""
    def st(g):
        return predict_pinch(m, g).state

    grid = np.arange(lo, hi + 0.5 * SCAN_N, SCAN_N)
    grid[-1] = hi
    out = []
    a, sa = grid[0], st(grid[0])
    prev, sp = a, sa
    for g in grid[1:]:
        sg = st(g)
        if sg != sp:
            x0, x1 = prev, g
            while x1 - x0 > BISECT_N:
                xm = 0.5 * (x0 + x1)
                if st(xm) == sp:
                    x0 = xm
                else:
                    x1 = xm
            out.append((a, x0, sp))
            a = x1
        prev, sp = g, sg
    out.append((a, hi, sp))
    return out


def band_of(intervals, state) -> list[tuple[float, float]]:
    return [(a, b) for a, b, s in intervals if s == state]


def hertz_salisbury_limit(force: float) -> float:
    """Seed 000 eq. 6.19's twisting limit of the Salisbury fingertip (E 40,000 psi, Poisson
    0.45, R 0.5 in, mu 1) at ``force`` (N), in N m: 1.15e-2 F^(4/3) in-lb."""
    from dexhand import slip

    psi = 6894.757
    return float(slip.hertz_max_twisting_moment(force, 1.0, 0.0127, 40000 * psi, 0.45))


class _PinchDriver:
    """The HYBRID pinch, the grip schedule and the analysis at the end of the hold.

    0 .. PIN_S: pinned, the grip builds to hold_grip; then released (the pull ramps on
    from pull_start); at lower_start the grasp is measured and the grip to lower to is
    chosen from the predicted band (unless given); the grip ramps down over lower_s; once
    the target angle (spin) or distance (slide) is reached, less RAISE_LEAD_S of the
    current rate, it goes back to hold_grip."""

    def __init__(self, sim, obj: PinchObject, ctrl, tips, hold_grip, slip_grip, desired,
                 target, lower_start, lower_s, pull_palm, mu, c, posture: PinchPosture):
        self.sim, self.obj, self.controller, self.tips = sim, obj, ctrl, tips
        self.posture = posture
        d = tips[posture.fingers[1]] - tips[posture.fingers[0]]
        self.line = d / np.linalg.norm(d)   # the pinch line, palm -x finger to +x finger
        self.hold, self.slip, self.desired, self.target = hold_grip, slip_grip, desired, target
        self.lower_start, self.lower_s, self.pull = lower_start, lower_s, pull_palm
        self.mu, self.c = mu, c
        self.grip = hold_grip
        self.released = False
        self.measured: PinchGrasp | None = None
        self.intervals = None
        self.t_raise = None
        self.p0 = self.R0 = None
        self.spin_axis = np.array([1.0, 0.0, 0.0])
        self.error: str | None = None
        self.grips: list[float] = []   # the commanded normal force of every tick (N)

    def status(self):
        return self.controller.status()

    def progress(self, tr) -> tuple[float, float]:
        """(how far toward the target, its rate): deg and deg/s about the pinch line, or
        m and m/s along the slide."""
        if self.desired == "spin":
            ang = rotation_about(self.R0, _quat_matrix(tr["object_quaternion"]), self.spin_axis)
            rate = abs(float(np.asarray(tr["object_angular_velocity"]) @ self.spin_axis))
            return abs(math.degrees(ang)), math.degrees(rate)
        d = np.linalg.norm(np.asarray(tr["object_position"]) - self.p0)
        return float(d), float(np.linalg.norm(tr["object_linear_velocity"]))

    def step(self, hs, ob, t):
        role = dexhand.FingerRole
        sim = self.sim
        if not self.released and t >= PIN_S:
            sim.release_object(preload=False)
            self.released = True
        if t >= self.lower_start:
            tr = sim.truth()
            if self.measured is None:
                self._measure(tr)
            s = min(1.0, (t - self.lower_start) / self.lower_s)
            if self.t_raise is None and self.target:
                done, rate = self.progress(tr)
                if done + self.obj.raise_lead_s * rate >= self.target:
                    self.t_raise = t
            self.grip = (self.hold if self.t_raise is not None or self.slip is None
                         else self.hold + s * (self.slip - self.hold))
        self.grips.append(self.grip)
        # The palm -x finger is the FULCRUM, its target grip / K inside the object along the
        # pinch line, so that it rests at the placed tip under the MOVER's grip; the other
        # presses with the grip. (Two MOVERs leave the pair's common motion along the
        # line free: it drifted 6 mm along palm x in 0.6 s, measured.)
        fa, fb = self.posture.fingers
        press = self.grip / self.controller.config.hybrid_stiffness
        self.controller.set_finger_task(fa, role.FULCRUM, position=self.tips[fa] + press * self.line)
        self.controller.set_finger_task(fb, role.MOVER, position=self.tips[fb],
                                        force=(self.grip, 0.0, 0.0))
        return self.controller.step(hs, ob, t)

    def _measure(self, tr):
        self.p0 = np.asarray(tr["object_position"]).copy()
        self.R0 = _quat_matrix(tr["object_quaternion"])
        try:
            m = measure_pinch(tr, self.grip, self.mu, self.c, self.sim.object_mass,
                              self.sim.gravity_palm, self.pull, self.posture.fingers)
        except RuntimeError as e:
            self.error = str(e)
            self.slip = self.hold
            return
        self.measured = m
        self.spin_axis = m.line
        self.intervals = state_intervals(m, 0.3, self.hold)
        if self.slip is None:
            band = band_of(self.intervals, STATES[self.desired])
            if not band:
                self.error = (f"no grip in [0.3, {self.hold}] N with the state "
                              f"{list(STATES[self.desired])}: {self.intervals}")
                self.slip = self.hold
                return
            a, b = max(band, key=lambda ab: ab[1] - ab[0])
            # The band's middle: the ramp down passes the onset (the band's top) and goes
            # on, so the slip's speed grows from the onset (onset_from_rate).
            self.slip = 0.5 * (a + b)
            self.chosen = True


def onset_lag(threshold: float, inertia: float, ramp_rate: float, k: float) -> float:
    """How far (N) the grip has fallen past the onset when the slip's rate first reaches
    ``threshold`` (rad/s or m/s), the grip falling at ``ramp_rate`` (N/s): past the onset the
    two contacts' limit k F each (k = c for the twist, mu for the slide) falls short of the
    load by 2 k dF, so the rate is (k ramp_rate / inertia) (t - t0)^2 and the grip has fallen
    dF = sqrt(threshold inertia ramp_rate / k). ``inertia``: about the pinch line (kg m^2)
    or the mass (kg). The creep is left out: it only shortens the lag."""
    if ramp_rate <= 0 or k <= 0:
        return 0.0
    return math.sqrt(threshold * inertia * ramp_rate / k)


def rotation_about(R0, R1, axis) -> float:
    """The rotation (rad) of R1 relative to R0 (palm frame) about ``axis``: the component
    of its rotation vector."""
    Rr = R1 @ R0.T
    ang = math.acos(max(-1.0, min(1.0, (np.trace(Rr) - 1) / 2)))
    v = np.array([Rr[2, 1] - Rr[1, 2], Rr[0, 2] - Rr[2, 0], Rr[1, 0] - Rr[0, 1]])
    n = np.linalg.norm(v)
    return 0.0 if n < 1e-12 else float(ang * (v / n) @ np.asarray(axis))


def rotation_vector(R0, R1) -> np.ndarray:
    Rr = R1 @ R0.T
    ang = math.acos(max(-1.0, min(1.0, (np.trace(Rr) - 1) / 2)))
    v = np.array([Rr[2, 1] - Rr[1, 2], Rr[0, 2] - Rr[2, 0], Rr[1, 0] - Rr[0, 1]])
    n = np.linalg.norm(v)
    return np.zeros(3) if n < 1e-12 else ang * v / n


@dataclasses.dataclass
class PinchResult(ControllerCounters):
    object: str
    seed: int
    posture: str                      # PinchPosture.name
    fingers: tuple                    # the two pinch fingers (palm -x side, +x side)
    desired: str
    desired_state: tuple
    pull_n: float
    hold_grip_n: float
    slip_grip_n: float
    grip_chosen: bool
    mu: float
    twist_coefficient_m: float        # Bullet's c: the twisting limit is c F per contact
    predicted_intervals: list         # (from, to, state code) over [0.3, hold] N
    predicted_band_n: list
    predicted_onset_n: float
    onset_n: float
    onset_lag_n: float                # the detection's lag behind the onset (onset_lag)
    onset_forces_n: list              # the two normal forces at the predicted onset (N)
    line_load_n: float                # the load along the pinch line, first to second contact (N)
    ramp_rate_n_s: float              # the grip's rate while it is lowered (N/s)
    predicted_state: tuple
    predicted_outcome: str
    predicted_twist: list | None      # palm frame, at the centroid
    desired_twist: list
    simulated_state: tuple
    drift_mm: list                    # the two pinch fingers (object frame)
    spin_deg: float                   # rotation about the pinch line over the slip window
    obtained_twist: list              # [translation (m); rotation vector (rad)] over the window
    twist_axis_error_deg: float       # predicted vs obtained: the rotation axis (spin) or
                                      # the translation (slide)
    gravity_theta_deg: float
    gravity_phi_deg: float
    gravity_work_share: float         # of the most work gravity could do on the predicted twist
    gravity_palm: list
    offset_mm: float                  # centre of mass off the pinch line (measured, along palm y)
    normal_angle_deg: float           # the measured contact normals' angle from the pinch line
    sim_twist_limit_nm: float         # 2 c F at the predicted onset (both contacts)
    hertz_twist_limit_nm: float       # eq. 6.19 Salisbury fingertip, 2 M(F) at the same F
    gravity_moment_nm: float          # |load moment about the pinch line| at lowering
    target: float                     # deg (spin) or m (slide); 0: never raised
    final: float                      # deg or m at the end
    slid_distance_m: float
    unwanted_slip: bool
    held: bool
    real_time_factor: float
    missed: list = dataclasses.field(default_factory=list)
    recording: object = dataclasses.field(repr=False, default=None)
    t_lower: float = 0.0
    t_raise: float | None = None
    grips: object = dataclasses.field(repr=False, default=None)

    @property
    def ok(self) -> bool:
        return not self.missed

    @property
    def unit(self) -> str:
        return "deg" if self.desired == "spin" else "m"

    def lines(self) -> list[str]:
        band = ", ".join(f"{a:.2f}-{b:.2f}" for a, b in self.predicted_band_n) or "none"
        tw = ("none" if self.predicted_twist is None else
              "[" + ", ".join(f"{x:+.3f}" for x in self.predicted_twist) + "]")
        fin = (f"final angle {self.final:.1f} deg (target {self.target:.1f})"
               if self.desired == "spin" else
               f"final distance {1e3 * self.final:.1f} mm (target {1e3 * self.target:.1f})")
        return [
            f"controlled-pinch {self.object} ({self.posture}): desired {self.desired} "
            f"{list(self.desired_state)}, pull {self.pull_n:.2f} N; wrist by eq. 3.7: theta "
            f"{self.gravity_theta_deg:.1f} deg, phi {self.gravity_phi_deg:.1f} deg, gravity "
            f"{_dir(self.gravity_palm)} (palm)",
            f"  simulator: mu {self.mu:.2f}, twisting limit c F with c = "
            f"{1e3 * self.twist_coefficient_m:.3f} mm; centre of mass {self.offset_mm:.2f} mm "
            f"off the pinch line, load moment about it {1e3 * self.gravity_moment_nm:.2f} mN m",
            "  predicted: " + ", ".join(f"{a:.2f}-{b:.2f} N {list(str(s))}"
                                        for a, b, s in self.predicted_intervals),
            f"  predicted band {band} N; grip {'chosen' if self.grip_chosen else 'given'} "
            f"{self.slip_grip_n:.2f} N (held at {self.hold_grip_n:.2f} N)",
            f"  predicted onset {self.predicted_onset_n:.2f} N, simulated onset {self.onset_n:.2f} N"
            f" (detection lag {self.onset_lag_n:.2f} N at {self.ramp_rate_n_s:.2f} N/s)"
            f" (torsion there: Bullet 2cF {1e3 * self.sim_twist_limit_nm:.2f} mN m, "
            f"Salisbury Hertz eq. 6.19 {1e3 * self.hertz_twist_limit_nm:.2f} mN m)",
            f"  predicted state {list(self.predicted_state)} ({self.predicted_outcome}), twist {tw};"
            f" simulated {list(self.simulated_state)}, drift "
            + ", ".join(f"{d:.1f}" for d in self.drift_mm) + f" mm, spin {self.spin_deg:.1f} deg",
            f"  twist axis error {self.twist_axis_error_deg:.1f} deg; {fin}; gravity does "
            f"{100 * self.gravity_work_share:.1f} % of its most work on the predicted twist; "
            f"unwanted slip: {'yes' if self.unwanted_slip else 'no'}",
            *self.counter_lines(),
            *(f"  MISSED: {m}" for m in self.missed),
        ]


def simulated_pinch_state(a: dict, i0: int, i1: int, axis,
                          idx=(0, 2)) -> tuple[tuple, np.ndarray, float]:
    """The two pinch fingers' (indices ``idx``) types over ticks i0..i1: 4 lost, 3 slid (object-frame drift over
    SLIDE_DRIFT_M), 2 twisted (the object turned over SPIN_DEG about the pinch line;
    both contacts, a rigid object on one line), else 1; the drifts (m) and the spin (deg)."""
    def obj(i, k):
        return _quat_matrix(a["object_quaternion_true"][i]).T @ (
            a["contact_point_true"][i, k] - a["object_position_true"][i])

    spin = math.degrees(rotation_about(_quat_matrix(a["object_quaternion_true"][i0]),
                                       _quat_matrix(a["object_quaternion_true"][i1]), axis))
    out, drift = [], []
    for k in idx:
        if a["contact_count"][i1, k] == 0:
            out.append(4)
            drift.append(math.nan)
            continue
        d = float(np.linalg.norm(obj(i1, k) - obj(i0, k)))
        drift.append(d)
        out.append(3 if d > SLIDE_DRIFT_M else 2 if abs(spin) > SPIN_DEG else 1)
    return tuple(out), np.array(drift), spin


def pinch_controller(sim, po: PinchObject, pp: PinchPosture, q):
    """(mu, c, the HYBRID GraspController with the free fingers FREE, the pinch fingers'
    tangential targets): the task's set-up for ``po`` in posture ``pp`` placed at ``q``."""
    mu, c = simulator_friction(sim, pp.fingers)
    cfg = dexhand.ControllerConfig()
    cfg.object = po.name
    cfg.gravity = sim.gravity_palm
    cfg.hybrid_stiffness = po.stiffness_n_m
    cfg.hybrid_damping = po.damping_n_s_m
    ctrl = dexhand.GraspController(sim.hand, cfg)
    ctrl.set_mode(dexhand.Mode.HYBRID)
    for f in pp.free:
        ctrl.set_finger_task(f, dexhand.FingerRole.FREE)
    # The tangential targets lifted by the sag under half the weight, (m g / 2) / K against
    # gravity: the pinned object is then already carried when released (a target at the
    # placed tip let it drop 5 mm onto the free fingers, measured).
    lift = -0.5 * sim.object_mass * np.asarray(sim.gravity_palm, dtype=float) / po.stiffness_n_m
    tips = {f: sim.hand.fingertip_pose(f, q)[:3, 3] + lift for f in pp.fingers}
    return mu, c, ctrl, tips


class PinchLost(RuntimeError):
    """The object left the pinch before the grip was lowered: no slip to compare."""


def run_controlled_pinch(object: str = "soda_can", desired: str | None = None,
                         pull: float | None = None, hold_grip: float | None = None,
                         slip_grip: float | None = None, target: float | None = None,
                         pull_start: float = 0.4, ramp: float = 0.3, lower_start: float = 0.9,
                         lower_s: float = 1.0, duration: float = 3.0, seed: int = 0,
                         plot: str | Path | None = None, progress: bool = False,
                         posture: str | None = None, sensors=None) -> PinchResult:
    """The pinch task (module doc). ``sensors``: dexhand.sim.SensorParams (None: the
    defaults; SensorParams.ideal() for the map's check of the static analysis). ``desired``: 'spin' (the can), 'slide' (the pen) or
    'hold'; ``target``: deg (spin) or m (slide), 0: never raise; ``pull`` N along the
    desired slide (palm frame as placed). Targets (``missed``): the simulated state is the
    predicted one and the desired one; the twist axis within 20 deg; the final angle
    within 5 deg / distance within 5 mm of the target, held again at the end."""
    import time

    from dexhand.sim import Ramp, Simulation

    from .controlled_slip import _check

    if object in PINCH_OBJECTS and posture is None:
        posture = PINCH_OBJECTS[object].posture
    if posture not in POSTURES:
        raise ValueError(f"controlled-slip pinch: posture must be one of "
                         f"{', '.join(POSTURES)}, got {posture!r}")
    pp = POSTURES[posture]
    if object not in PINCH_OBJECTS:
        raise ValueError(f"controlled-slip pinch: object must be one of "
                         f"{', '.join(PINCH_OBJECTS)}, got {object!r}")
    po = PINCH_OBJECTS[object]
    desired = desired or po.desired
    if desired not in (po.desired, "hold"):
        raise ValueError(f"controlled-slip: the {object} is modelled for desired "
                         f"{po.desired!r} or 'hold', got {desired!r}")
    pull = po.default_pull_n if pull is None else pull
    hold_grip = po.default_hold_n if hold_grip is None else hold_grip
    target = po.default_target if target is None else target
    _check(pull=pull, hold_grip=hold_grip, slip_grip=slip_grip, target=target,
           pull_start=pull_start, ramp=ramp, lower_start=lower_start, lower_s=lower_s,
           duration=duration)
    if not (0.3 <= hold_grip <= 15.0):
        raise ValueError(f"controlled-slip: hold_grip must be in [0.3, 15] N, got {hold_grip}")
    if slip_grip is not None and not (0.3 <= slip_grip <= hold_grip):
        raise ValueError(f"controlled-slip: slip_grip must be in [0.3, hold_grip] N, got {slip_grip}")
    if not (PIN_S <= pull_start and pull_start + ramp < lower_start
            and lower_start + lower_s < duration and ramp > 0 and lower_s > 0):
        raise ValueError("controlled-slip: need PIN_S <= pull_start, pull_start + ramp < "
                         "lower_start and lower_start + lower_s < duration, ramp, lower_s > 0")
    want = STATES[desired]
    td = po.desired_twist()
    from dexhand import slip

    ga = slip.gravity_strategy_angles(td)
    wrist = _matrix_quat(np.asarray(slip.gravity_hand_rotation(ga.theta, ga.phi)))
    hand = dexhand.utah_mit_hand()
    om = dexhand.ObjectModel.bundled(object)
    q, pos, quat = pinch_placement(hand, om, po.offset_m, seed, pp)
    sim = Simulation(object=object, seed=seed, object_position=pos, object_quaternion=quat,
                     q0=q, wrist_quaternion=tuple(wrist), table="below", hand=hand,
                     sensors=sensors)
    try:
        mu, c, ctrl, tips = pinch_controller(sim, po, pp, q)
        pull_palm = pull * td[:3] / max(np.linalg.norm(td[:3]), 1e-12) if pull else np.zeros(3)
        if pull:
            sim.add_disturbance(Ramp(force=tuple(pull_palm), start=pull_start, duration=ramp,
                                     frame="palm"))
        sim.pin_object()
        drv = _PinchDriver(sim, po, ctrl, tips, hold_grip, slip_grip, desired,
                           target if desired != "hold" else 0.0, lower_start, lower_s,
                           pull_palm, mu, c, pp)
        drv.chosen = False
        wall = time.perf_counter()
        rec = sim.run(drv, duration=duration, progress=progress)
        wall = time.perf_counter() - wall
        gravity_palm = np.asarray(sim.gravity_palm, dtype=float)
        sim_mass = float(sim.object_mass)
    finally:
        sim.close()
    if drv.measured is None:
        raise PinchLost(f"controlled-pinch {object}: at the lowering (t = {lower_start:g} s): "
                        f"{drv.error or 'the grasp was not measured'}")
    m = drv.measured
    if drv.error:
        raise RuntimeError(f"controlled-pinch {object}: {drv.error}")
    a = dict(rec.arrays)
    t = a["t"]
    # The grip this task commands (HYBRID forces); status_grip is the controller's nominal.
    a["grip"] = np.asarray(drv.grips[:len(t)], dtype=float)
    i_l = int(np.searchsorted(t, lower_start))
    i_r = int(np.searchsorted(t, drv.t_raise)) if drv.t_raise is not None else len(t) - 1
    axis = drv.spin_axis
    fidx = tuple(hand.finger_index(f) for f in pp.fingers)
    sim_state, drift, spin = simulated_pinch_state(a, i_l, i_r, axis, fidx)
    ints = drv.intervals
    held_state = STATES["hold"]
    band = band_of(ints, want)
    top = [x for x in ints if x[1] >= hold_grip - 1e-9]
    predicted_onset = top[0][0] if top and top[0][2] == held_state else math.nan
    if desired != "hold":
        # The onset of the desired slip: the top of its band (for the spin, where the larger
        # contact force's torsion limit c F_max falls to half the load's moment; a strip of
        # one contact twisting, [2, 1], lies between it and the hold, 0.04 N wide at seed 1).
        predicted_onset = max(b for _, b in band) if band else math.nan
    pred = predict_pinch(m, drv.slip)
    # Onset: the grip when the object's rate passes the onset rate for good (it stays above
    # until the raise): past the onset the slip only speeds up, while Bullet's creep comes
    # in bursts that crossed 0.1 rad/s once at 8.1 N (seed 1; measured).
    if desired == "spin" or (desired == "hold" and po.desired == "spin"):
        rate, th = np.abs(a["object_angular_velocity_true"][i_l:i_r + 1] @ axis), ONSET_RATE_RAD_S
    else:
        rate = np.linalg.norm(a["object_linear_velocity_true"][i_l:i_r + 1], axis=1)
        th = ONSET_SPEED_M_S
    slow = np.nonzero(rate <= th)[0]
    k_on = (0 if not slow.size else int(slow[-1]) + 1) if rate.size and rate[-1] > th else None
    onset = float(a["grip"][i_l + k_on]) if k_on is not None else math.nan
    ramp_rate = (hold_grip - drv.slip) / lower_s
    if desired == "spin" or (desired == "hold" and po.desired == "spin"):
        Rb = _quat_matrix(a["object_quaternion_true"][i_l])
        inertia = float(axis @ Rb @ np.asarray(om.inertia) @ Rb.T @ axis)
        lag = onset_lag(ONSET_RATE_RAD_S, inertia, ramp_rate, c)
    else:
        lag = onset_lag(ONSET_SPEED_M_S, sim_mass, ramp_rate, mu)
    P = a["object_position_true"]
    dp = P[i_r] - P[i_l]
    rv = rotation_vector(_quat_matrix(a["object_quaternion_true"][i_l]),
                         _quat_matrix(a["object_quaternion_true"][i_r]))
    err = math.nan
    if pred.twist is not None:
        if desired == "spin":
            w = pred.twist[3:]
            if np.linalg.norm(w) > 1e-9 and np.linalg.norm(rv) > 1e-3:
                cc = float(w @ rv / (np.linalg.norm(w) * np.linalg.norm(rv)))
                err = math.degrees(math.acos(max(-1.0, min(1.0, cc))))
        else:
            v = pred.twist[:3]
            if np.linalg.norm(v) > 1e-9 and np.linalg.norm(dp) > 1e-4:
                cc = float(v @ dp / (np.linalg.norm(v) * np.linalg.norm(dp)))
                err = math.degrees(math.acos(max(-1.0, min(1.0, cc))))
    share = math.nan
    if pred.twist is not None and np.linalg.norm(pred.twist[:3]) > 1e-9:
        gp = slip.gravity_strategy_angles(pred.twist)
        share = float(slip.gravity_work(ga.theta, ga.phi, 1.0, pred.twist, 1.0)
                      / gp.max_work_per_weight)
    final_ang = abs(math.degrees(rotation_about(_quat_matrix(a["object_quaternion_true"][i_l]),
                                                _quat_matrix(a["object_quaternion_true"][-1]), axis)))
    final_dist = float(np.linalg.norm(P[-1] - P[i_l]))
    final = final_ang if desired == "spin" else final_dist
    tail = t >= t[-1] - 0.2
    in_grasp = bool(np.all(a["contact_count"][tail][:, list(fidx)] > 0))
    i_t = int(np.nonzero(tail)[0][0])
    # The mean speed over the tail: the can jitters at up to 10 mm/s about a point
    # steady to 0.1 mm (the fingers' damping on the sensed joint rates; measured, seed 0).
    v_tail = float(np.linalg.norm(a["object_position_true"][-1] - a["object_position_true"][i_t])
                   / max(float(t[-1] - t[i_t]), 1e-9))
    turn_tail = abs(rotation_about(_quat_matrix(a["object_quaternion_true"][i_t]),
                                   _quat_matrix(a["object_quaternion_true"][-1]), axis))
    # Held: in the grasp, under 5 mm/s on average, and turning over the last 0.2 s no more than the
    # onset rate would (Bullet's twisting creep comes in bursts up to 0.095 rad/s, 0.04
    # rad/s on average at 1.5 times the onset grip: measured, seed 0).
    held_end = (in_grasp and v_tail < 0.005
                and turn_tail <= ONSET_RATE_RAD_S * float(t[-1] - t[i_t]))
    unwanted = sim_state != want
    missed = state_targets_missed(sim_state, pred.state, want, desired, err)
    if desired != "hold":
        tol = 5.0 if desired == "spin" else 0.005
        if target and not abs(final - target) <= tol:
            missed.append(f"target: final {final:.4g}, target {target:.4g} +- {tol:g}")
    if not held_end:
        missed.append(f"held: the object is moving or left the grasp at the end (in the "
                      f"grasp {in_grasp}, mean speed {1e3 * v_tail:.1f} mm/s, turned "
                      f"{math.degrees(turn_tail):.2f} deg over the last 0.2 s)")
    if desired != "hold":
        tol = ONSET_TOL_REL * predicted_onset
        if not (predicted_onset - lag - tol <= onset <= predicted_onset + tol):
            missed.append(f"onset: simulated {onset:.3f} N, predicted {predicted_onset:.3f} N "
                          f"(allowed [{predicted_onset - lag - tol:.3f}, "
                          f"{predicted_onset + tol:.3f}] N: detection lag {lag:.3f} N, "
                          f"+- {100 * ONSET_TOL_REL:.0f} %)")
    onset_force = predicted_onset if np.isfinite(predicted_onset) else drv.slip
    Fon = m.forces(onset_force)
    # The load's moment about the pinch line through the contacts (N m).
    moment = m.load_moment()
    r = PinchResult(
        object=object, seed=seed, posture=pp.name, fingers=pp.fingers, desired=desired, desired_state=want, pull_n=float(pull),
        hold_grip_n=float(hold_grip), slip_grip_n=float(drv.slip), grip_chosen=bool(drv.chosen),
        mu=mu, twist_coefficient_m=c,
        predicted_intervals=[(float(x), float(y), code(s)) for x, y, s in ints],
        predicted_band_n=[(float(x), float(y)) for x, y in band],
        predicted_onset_n=float(predicted_onset), onset_n=onset, onset_lag_n=float(lag),
        onset_forces_n=[float(x) for x in Fon], line_load_n=float(m.load[:3] @ (m.frame.T @ m.line)),
        ramp_rate_n_s=float(ramp_rate), predicted_state=pred.state,
        predicted_outcome=pred.outcome,
        predicted_twist=None if pred.twist is None else [float(x) for x in pred.twist],
        desired_twist=[float(x) for x in td], simulated_state=sim_state,
        drift_mm=[float(1e3 * d) for d in drift], spin_deg=float(spin),
        obtained_twist=[float(x) for x in np.concatenate([dp, rv])], twist_axis_error_deg=err,
        gravity_theta_deg=math.degrees(ga.theta), gravity_phi_deg=math.degrees(ga.phi),
        gravity_work_share=share, gravity_palm=[float(x) for x in gravity_palm],
        offset_mm=float(1e3 * m.offset()[1]), normal_angle_deg=m.normal_angle_deg,
        sim_twist_limit_nm=float(c * Fon.sum()),
        hertz_twist_limit_nm=float(sum(hertz_salisbury_limit(F) for F in Fon)),
        gravity_moment_nm=abs(moment), target=float(target if desired != "hold" else 0.0),
        final=float(final), slid_distance_m=float(np.linalg.norm(P[i_l:] - P[i_l], axis=1).max()),
        unwanted_slip=bool(unwanted), held=bool(held_end), real_time_factor=float(duration / wall),
        **controller_counters(a, 0), missed=missed, recording=rec, t_lower=float(lower_start),
        t_raise=drv.t_raise, grips=a["grip"])
    if plot is not None:
        plot_pinch(r, Path(plot))
    return r


# --- The wrist turned during the grasp (seed 000 eq. 3.5-3.7) -------------------------

#: How often (s) the wrist-turn run measures the grasp and predicts its state.
WRIST_PREDICT_EVERY_S = 0.01


@dataclasses.dataclass
class WristTurnResult:
    """The can held at a fixed grip while the hand turns about the pinch line from
    ``start_deg`` toward eq. 3.7's orientation for the spin (palm up, theta = 0): the weight's
    moment about the line grows as cos(theta) and the can starts to spin where the analysis,
    on the grasp measured at that tick and that tick's gravity, first predicts [2, 2]."""

    seed: int
    how: str                       # 'pose' (the driven wrist) or 'gravity' (set_gravity_in_palm)
    grip_n: float
    start_deg: float
    turn_s: float
    predicted_onset_deg: float     # the first angle with [2, 2] predicted (nan: never)
    closed_form_onset_deg: float   # arccos(2 c F_max / M(0)), from the grasp at the turn's start
    onset_deg: float               # where the spin rate passes ONSET_RATE_RAD_S for good
    onset_lag_deg: float           # the detection's lag (closed form, wrist_onset_lag_deg)
    spin_sense_agrees: bool        # the spin's sense about the line is the predicted twist's
    max_contacts: int              # the most contact points of one pinch finger (1: tips only)
    predictions: list              # (t, theta deg, state code) every WRIST_PREDICT_EVERY_S
    # The spin rate about the line before the onset (rad/s, the largest |rate|, relative to
    # the palm): how much the turn itself shakes the can.
    pre_onset_max_rate: float = math.nan
    # The wrist's angle reached less the commanded one, largest |.| over the turn (deg; 0
    # for 'gravity').
    max_wrist_lag_deg: float = 0.0
    ramp_s: float = 0.0            # the turn rate's ramp from rest (s)
    inertia: float = math.nan      # the can's inertia about the pinch line (kg m^2)
    moment0: float = math.nan      # the weight's moment about the line at palm up (N m)
    recording: object = dataclasses.field(repr=False, default=None)

    def onset_ratio_bounds(self) -> tuple[float, float, float]:
        """(the moment's ratio at the simulated to the predicted onset, cos(onset) /
        cos(predicted), and its bounds): ONSET_TOL_REL below, and above the detection lag
        (wrist_onset_lag_deg) plus ONSET_TOL_REL."""
        cp = math.cos(math.radians(self.predicted_onset_deg))
        ratio = math.cos(math.radians(self.onset_deg)) / cp
        hi = math.cos(math.radians(max(self.predicted_onset_deg - self.onset_lag_deg, 0.0))) / cp
        return ratio, 1 - ONSET_TOL_REL, hi + ONSET_TOL_REL

    @property
    def missed(self) -> list[str]:
        out = []
        if not math.isfinite(self.predicted_onset_deg):
            out.append("the analysis never predicted the spin [2, 2]")
        elif not math.isfinite(self.onset_deg):
            out.append("the can did not spin")
        else:
            ratio, lo, hi = self.onset_ratio_bounds()
            if not lo <= ratio <= hi:
                out.append(f"onset {self.onset_deg:.1f} deg: moment ratio {ratio:.3f} outside "
                           f"[{lo:.3f}, {hi:.3f}] of the predicted {self.predicted_onset_deg:.1f} deg")
            if not self.spin_sense_agrees:
                out.append("the can spun against the predicted sense")
        return out

    @property
    def ok(self) -> bool:
        return not self.missed

    def lines(self) -> list[str]:
        return [f"wrist-turn soda_can seed {self.seed} ({self.how}): grip {self.grip_n:.2f} N, the "
                f"hand turned from {self.start_deg:.0f} deg toward palm up at "
                f"{self.start_deg / self.turn_s:.1f} deg/s (ramp {self.ramp_s:.2f} s)",
                f"  spin [2, 2] predicted at {self.predicted_onset_deg:.1f} deg (closed form "
                f"{self.closed_form_onset_deg:.1f}), simulated onset {self.onset_deg:.1f} deg "
                f"(detection lag {self.onset_lag_deg:.1f} deg), sense "
                f"{'as predicted' if self.spin_sense_agrees else 'AGAINST the prediction'}",
                f"  before the onset: spin rate up to {self.pre_onset_max_rate:.3f} rad/s; wrist "
                f"lag {self.max_wrist_lag_deg:.3f} deg; contacts per pinch finger "
                f"{self.max_contacts}"] + [f"  MISSED: {m}" for m in self.missed]


def wrist_onset_lag_deg(threshold: float, inertia: float, moment0: float, onset_rad: float,
                        turn_rate: float) -> float:
    """How far (deg) the hand has turned past the onset when the spin rate reaches
    ``threshold``: past it the weight's moment M0 cos(theta) exceeds the twisting limits by
    M0 sin(theta_on) turn_rate t, so the rate is that times t^2 / (2 I) (as onset_lag, with
    the moment growing instead of the limit falling). Creep is left out: it only shortens it."""
    k = moment0 * math.sin(onset_rad) * turn_rate
    if k <= 0:
        return 0.0
    return math.degrees(turn_rate * math.sqrt(2.0 * inertia * threshold / k))


def wrist_turn_angle(tau: float, th0: float, rate: float, ramp_s: float) -> tuple:
    """The turn's profile at ``tau`` s after its start: (theta, d theta/dt, d2 theta/dt2),
    rad: from th0 down to 0, the rate ramped at constant acceleration over ramp_s to
    ``rate`` (rad/s, > 0), then held; at rest before and after."""
    if tau <= 0.0:
        return th0, 0.0, 0.0
    a = rate / ramp_s if ramp_s > 0 else math.inf
    if tau < ramp_s:
        done, w, acc = 0.5 * a * tau * tau, a * tau, a
    else:
        done, w, acc = 0.5 * rate * ramp_s + rate * (tau - ramp_s), rate, 0.0
    if done >= th0:
        return 0.0, 0.0, 0.0
    return th0 - done, -w, -acc


def wrist_rate_bound(inertia: float, moment0: float, onset_rad: float, start_rad: float) -> float:
    """The fastest turn rate (rad/s) the hand can reach from rest at start_rad before the
    gravity onset at onset_rad with the can still held: the turn's acceleration is a load
    I alpha about the pinch line on top of the weight's M0 cos(theta), and the twisting
    limits hold M0 cos(theta_on); spending all of the margin, I w^2 / 2 =
    int_{theta_on}^{start} M0 (cos theta_on - cos theta) d theta (closed form)."""
    e = moment0 * ((start_rad - onset_rad) * math.cos(onset_rad)
                   - (math.sin(start_rad) - math.sin(onset_rad)))
    return math.sqrt(max(0.0, 2.0 * e / inertia))


def add_inertial_load(m: PinchGrasp, force_palm, torque_palm) -> None:
    """Add a load (a force at the centre of mass and a torque, palm axes: the d'Alembert
    terms of a turning hand) to the measured grasp's load, in its analysis frame."""
    f = m.frame.T @ np.asarray(force_palm, dtype=float)
    tq = m.frame.T @ np.asarray(torque_palm, dtype=float)
    m.load = m.load + np.concatenate([f, tq + np.cross(m.com, f)])


def run_wrist_turn(grip: float = 4.8, start_deg: float = 60.0, turn_s: float = 2.25,
                   seed: int = 0, how: str = "pose", target_deg: float = 10.0,
                   ramp_s: float = 0.5) -> WristTurnResult:
    """The soda can in the thumb-index pinch, the hand turned by ``start_deg`` about palm x
    (the pinch line) before the grasp is made; held at 8.3 N, lowered to ``grip`` over
    0.3 s, then the hand turned back toward palm up (wrist_turn_angle: the rate ramped up
    over ``ramp_s`` to start_deg / turn_s, then held); the grip goes back to 8.3 N once
    the can has spun ``target_deg``, and the run ends 0.2 s later.

    ``how='pose'`` (the issue's way) moves the hand's base: Simulation(driven_wrist=True),
    the target pose set every tick about the line through the can's centre, and Bullet
    moves the free base there through its fixed constraint, so the fingers and the can feel
    the turn's accelerations (the can's spin is measured relative to the palm). The
    analysis then adds the turn's d'Alembert load on the can at rest in the palm (the
    profile's omega and alpha about palm x: -I alpha - omega x I omega, and
    -m (alpha x r + omega x (omega x r)) from the turn's axis); the ramp is what keeps it
    small: a can two contacts hold about their line only by torsion follows the hand's
    turn only as far as the twisting limits' margin over the weight allows
    (wrist_rate_bound, seed 0's numbers: 0.23 rad/s from 40 deg, 0.87 rad/s from 60 deg;
    the constant 0.47 rad/s of a 40 deg turn in 1.5 s, from rest, spun the can at once,
    measured; the default ramp from 60 deg asks 0.93 rad/s^2, I alpha = 5.3e-4 N m, under
    the margin M0 (cos 32 - cos 60) = 9.6e-4 N m there). ``how='gravity'`` turns gravity in
    the palm frame instead (Simulation.set_gravity_in_palm): no inertial load. Either way
    the controller's gravity follows the wrist every tick (GraspController.set_gravity),
    and the analysis uses the tick's gravity in the palm frame (sim.gravity_palm).
    (Before the driven wrist, 'pose' teleported the fixed base each tick: the fingertips
    dragged the can at the turn rate, it shook at up to 0.28 rad/s and spun the wrong way.)"""
    from dexhand.sim import Simulation

    from .controlled_slip import _check

    _check(grip=grip, turn_s=turn_s)
    if not turn_s > 0:
        raise ValueError(f"run_wrist_turn: turn_s must be > 0, got {turn_s}")
    if not (ramp_s >= 0 and math.isfinite(ramp_s)):
        raise ValueError(f"run_wrist_turn: ramp_s must be a finite number >= 0, got {ramp_s}")
    if how not in ("gravity", "pose"):
        raise ValueError(f"run_wrist_turn: how must be 'gravity' or 'pose', got {how!r}")
    if not (0.0 < start_deg <= 90.0):
        raise ValueError(f"run_wrist_turn: start_deg must be in (0, 90], got {start_deg}")
    po, pp = PINCH_OBJECTS["soda_can"], THUMB_INDEX
    hold = po.default_hold_n
    if not (0.3 <= grip <= hold):
        raise ValueError(f"run_wrist_turn: grip must be in [0.3, {hold}] N, got {grip}")
    th0 = math.radians(start_deg)
    w_turn = th0 / turn_s

    def rot(a):
        c_, s_ = math.cos(a), math.sin(a)
        return np.array([[1.0, 0, 0], [0, c_, -s_], [0, s_, c_]])

    def wrist_deg(g_palm):
        # gravity_palm = R(theta)^T (0, 0, -g) = -g (0, sin, cos): the angle the hand has.
        return math.degrees(math.atan2(-g_palm[1], -g_palm[2]))

    hand = dexhand.utah_mit_hand()
    om = dexhand.ObjectModel.bundled("soda_can")
    I_body = np.asarray(om.inertia, dtype=float)
    q, pos, quat = pinch_placement(hand, om, po.offset_m, seed, pp)
    R0 = rot(th0)
    sim = Simulation(object="soda_can", seed=seed, object_position=pos, object_quaternion=quat,
                     q0=q, wrist_quaternion=tuple(_matrix_quat(R0)), table="below", hand=hand,
                     driven_wrist=how == "pose")
    lower_start, lower_s, turn_start = 0.9, 0.3, 1.2
    t_end = turn_start + ramp_s / 2 + turn_s + 0.2
    preds, thetas, lags = [], [], []
    try:
        mu, c, ctrl, tips = pinch_controller(sim, po, pp, q)
        sim.pin_object()
        drv = _PinchDriver(sim, po, ctrl, tips, hold, None, "hold", 0.0, 1e9, 1.0, np.zeros(3),
                           mu, c, pp)
        every = int(round(WRIST_PREDICT_EVERY_S / sim.dt))
        state = {"m0": None, "R_turn": None, "t_raise": None}

        def inertial_load(tr, tau):
            # The d'Alembert load on the can at rest in the turning palm (palm axes).
            _, w, acc = wrist_turn_angle(tau, th0, w_turn, ramp_s)
            W, A_ = np.array([w, 0.0, 0.0]), np.array([acc, 0.0, 0.0])
            Rb = _quat_matrix(tr["object_quaternion"])
            I_palm = Rb @ I_body @ Rb.T
            r = np.asarray(tr["object_position"]) - pos
            force = -sim.object_mass * (np.cross(A_, r) + np.cross(W, np.cross(W, r)))
            return force, -(I_palm @ A_) - np.cross(W, I_palm @ W)

        class _Turn:
            def step(self, hs, ob, t):
                if t >= lower_start:
                    drv.grip = hold + min(1.0, (t - lower_start) / lower_s) * (grip - hold)
                if state["t_raise"] is not None:
                    drv.grip = hold
                if t >= turn_start:
                    tr = sim.truth()
                    if state["R_turn"] is None:
                        state["R_turn"] = _quat_matrix(tr["object_quaternion"])
                    # Caught again at target_deg of spin (less RAISE_LEAD_S of its rate), as the
                    # task does: a can spinning on swings its ends into the hand.
                    ang = abs(math.degrees(rotation_about(
                        state["R_turn"], _quat_matrix(tr["object_quaternion"]), drv.line)))
                    w = abs(float(np.asarray(tr["object_angular_velocity"]) @ drv.line))
                    if (state["t_raise"] is None
                            and ang + RAISE_LEAD_S * math.degrees(w) >= target_deg):
                        state["t_raise"] = t
                    # This tick's wrist (the pose reached, for 'pose'), then the next target.
                    th_now = wrist_deg(sim.gravity_palm)
                    thetas.append(th_now)
                    lags.append(th_now - math.degrees(wrist_turn_angle(
                        t - sim.dt - turn_start, th0, w_turn, ramp_s)[0]))
                    if sim.tick % every == 0:
                        try:
                            m = measure_pinch(tr, drv.grip, mu, c, sim.object_mass,
                                              sim.gravity_palm, np.zeros(3), pp.fingers)
                        except RuntimeError:
                            preds.append((t, th_now, 44, None))
                        else:
                            state["m0"] = state["m0"] or m
                            if how == "pose":
                                add_inertial_load(m, *inertial_load(tr, t - turn_start))
                            pr = predict_pinch(m, drv.grip)
                            preds.append((t, th_now, code(pr.state), pr.twist))
                    R = rot(wrist_turn_angle(t - turn_start, th0, w_turn, ramp_s)[0])
                    if how == "gravity":
                        sim.set_gravity_in_palm(R.T @ np.array([0.0, 0.0, -9.81]))
                    else:
                        sim.set_wrist_pose((R0 - R) @ pos, tuple(_matrix_quat(R)))
                    ctrl.set_gravity(sim.gravity_palm)
                return drv.step(hs, ob, t)

        # In pieces, to end 0.2 s after the grip is raised again (the turn's rest is not read).
        turn = _Turn()
        while sim.time < t_end - 1e-9:
            rec = sim.run(turn, duration=min(0.25, t_end - sim.time))
            if state["t_raise"] is not None and sim.time >= state["t_raise"] + 0.2:
                break
    finally:
        sim.close()
    a = rec.arrays
    t = a["t"]
    m0 = state["m0"]
    if m0 is None:
        raise PinchLost("run_wrist_turn: the can left the pinch before the turn")
    line = m0.line
    spin22 = [x for x in preds if x[2] == 22]
    pred_deg = spin22[0][1] if spin22 else math.nan
    # The weight's moment about the line at palm up, from the grasp at the turn's start (its
    # gravity turned back to theta = 0), and the limit 2 c F at the larger force.
    M0 = abs(float(np.cross(m0.com - 0.5 * (m0.points[0] + m0.points[1]),
                            m0.frame.T @ (sim.object_mass * np.array([0.0, 0.0, -9.81])))
                   @ np.array([1.0, 0.0, 0.0])))
    lim = 2.0 * c * float(np.max(m0.forces(grip)))
    cf_deg = math.degrees(math.acos(lim / M0)) if lim < M0 else math.nan
    i0 = int(np.searchsorted(t, turn_start))
    i1 = int(np.searchsorted(t, state["t_raise"])) if state["t_raise"] is not None else len(t) - 1
    rate = np.asarray(a["object_angular_velocity_true"])[i0:i1 + 1] @ line
    sense = float(np.sign(spin22[0][3][3:] @ line)) if spin22 and spin22[0][3] is not None else 1.0
    fast = np.abs(rate) > ONSET_RATE_RAD_S
    slow = np.nonzero(~fast)[0]
    k_on = (int(slow[-1]) + 1 if slow.size else 0) if fast[-1] else None
    onset_deg = thetas[k_on] if k_on is not None and k_on < rate.size else math.nan
    agrees = bool(k_on is not None and k_on < rate.size and np.sign(rate[k_on]) == sense)
    pre = np.abs(rate[:k_on]) if k_on else np.abs(rate)
    Rb = _quat_matrix(a["object_quaternion_true"][i0])
    inertia = float(line @ Rb @ I_body @ Rb.T @ line)
    lag = (wrist_onset_lag_deg(ONSET_RATE_RAD_S, inertia, M0, math.radians(pred_deg), w_turn)
           if math.isfinite(pred_deg) else math.nan)
    fidx = [hand.finger_index(f) for f in pp.fingers]
    return WristTurnResult(seed=seed, how=how, grip_n=float(grip), start_deg=float(start_deg),
                           turn_s=float(turn_s), predicted_onset_deg=float(pred_deg),
                           closed_form_onset_deg=float(cf_deg), onset_deg=float(onset_deg),
                           onset_lag_deg=float(lag), spin_sense_agrees=agrees,
                           max_contacts=int(np.max(
                               np.asarray(a["contact_count"])[i0:i1 + 1, fidx])),
                           predictions=[(float(x[0]), float(x[1]), int(x[2])) for x in preds],
                           pre_onset_max_rate=float(pre.max()) if pre.size else math.nan,
                           max_wrist_lag_deg=float(np.max(np.abs(lags[1:]))) if how == "pose"
                           and len(lags) > 1 else 0.0,
                           ramp_s=float(ramp_s), inertia=inertia, moment0=M0,
                           recording=rec)



def wrist_turn_summary(r: WristTurnResult) -> dict:
    """The JSON summary of run_wrist_turn (flat values; not a sweep task: no COMMON_KEYS)."""
    d = {f.name: getattr(r, f.name) for f in dataclasses.fields(r)
         if f.name not in ("predictions", "recording")}
    d.update(task="wrist-turn", object="soda_can", ok=r.ok, missed="; ".join(r.missed))
    return d


def add_wrist_turn_arguments(p) -> None:
    p.add_argument("--how", choices=("pose", "gravity"), default="pose",
                   help="pose: the hand's base turned (a driven wrist, the default); gravity: "
                        "gravity turned in the palm frame")
    p.add_argument("--grip", type=float, default=4.8, help="N, in [0.3, 8.3] (default 4.8)")
    p.add_argument("--start-deg", type=float, default=60.0,
                   help="the hand's start angle about the pinch line, deg (default 60)")
    p.add_argument("--turn-s", type=float, default=2.25,
                   help="start angle / turn rate, s (default 2.25: 26.7 deg/s)")
    p.add_argument("--ramp-s", type=float, default=0.5, help="the rate's ramp from rest, s")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--json", default="", metavar="FILE", help="write the summary as JSON")


def cli_wrist_turn(args) -> int:
    """``dexhand run wrist-turn ...``: 0 when the onset agrees with the prediction, 1 when not."""
    from .task_cli import _finish, check_seed, number, task_outputs

    check_seed(args)
    for name in ("--grip", "--start-deg", "--turn-s"):
        number(args, name, positive=True)
    number(args, "--ramp-s")
    outputs = task_outputs(args)
    try:
        r = run_wrist_turn(grip=args.grip, start_deg=args.start_deg, turn_s=args.turn_s,
                           seed=args.seed, how=args.how, ramp_s=args.ramp_s)
    except PinchLost as e:
        print("wrist-turn soda_can: no spin to compare")
        print(f"  MISSED: grasp: {e}")
        return 1
    return _finish(r, outputs, wrist_turn_summary(r))


def pinch_summary(r: PinchResult) -> dict:
    """The JSON summary (registry COMMON_KEYS plus the task's numbers, flat values)."""
    from .controlled_slip import TWIST_KEYS

    a = r.recording.arrays
    outcome = ("held" if r.simulated_state == STATES["hold"] else "dropped"
               if 4 in r.simulated_state else "slid")
    d = common_summary("controlled-pinch", r.object, r.seed, r, a, 0, r.ok, outcome)
    pt = r.predicted_twist if r.predicted_twist is not None else [math.nan] * 6
    d.update(desired=r.desired, desired_state=code(r.desired_state), pull_n=r.pull_n,
             hold_grip_n=r.hold_grip_n, slip_grip_n=r.slip_grip_n, grip_chosen=r.grip_chosen,
             mu=r.mu, twist_coefficient_m=r.twist_coefficient_m,
             predicted_band_n=" ".join(f"{x:.4f}-{y:.4f}" for x, y in r.predicted_band_n),
             predicted_states=" ".join(f"{x:.4f}-{y:.4f}:{s}" for x, y, s in r.predicted_intervals),
             predicted_onset_N=r.predicted_onset_n, onset_N=r.onset_n,
             onset_lag_N=r.onset_lag_n, ramp_rate_N_s=r.ramp_rate_n_s,
             predicted_state=code(r.predicted_state), predicted_outcome=r.predicted_outcome,
             simulated_state=code(r.simulated_state),
             state_agrees=r.simulated_state == r.predicted_state,
             **{f"predicted_twist_{k}": float(x) for k, x in zip(TWIST_KEYS, pt)},
             **{f"desired_twist_{k}": float(x) for k, x in zip(TWIST_KEYS, r.desired_twist)},
             **{f"obtained_twist_{k}": float(x) for k, x in zip(TWIST_KEYS, r.obtained_twist)},
             posture=r.posture, drift_a_mm=r.drift_mm[0], drift_b_mm=r.drift_mm[1], spin_deg=r.spin_deg,
             twist_axis_error_deg=r.twist_axis_error_deg,
             gravity_theta_deg=r.gravity_theta_deg, gravity_phi_deg=r.gravity_phi_deg,
             gravity_work_share=r.gravity_work_share,
             **{f"gravity_palm_{k}": float(x) for k, x in zip("xyz", r.gravity_palm)},
             offset_mm=r.offset_mm, gravity_moment_Nm=r.gravity_moment_nm,
             sim_twist_limit_Nm=r.sim_twist_limit_nm, hertz_twist_limit_Nm=r.hertz_twist_limit_nm,
             **({"target_angle_deg": r.target, "final_angle_deg": r.final}
                if r.desired == "spin" or PINCH_OBJECTS[r.object].desired == "spin" else
                {"target_distance_m": r.target, "final_distance_m": r.final}),
             slid_distance_m=r.slid_distance_m, unwanted_slip=r.unwanted_slip,
             missed="; ".join(r.missed))
    return d


def plot_pinch(r: PinchResult, path: Path) -> Path:
    """The grip and the predicted states; the spin angle or the slide; the contacts' drift."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    a = r.recording.arrays
    t = a["t"]
    fig, ax = plt.subplots(3, 1, figsize=(8, 8), sharex=True)
    ax[0].plot(t, r.grips, "C3", label="grip (commanded normal force)")
    fid = [dexhand.utah_mit_hand().finger_index(f) for f in r.fingers]
    fn = a["contact_normal_force_true"][:, fid]
    for k, f in enumerate(r.fingers):
        ax[0].plot(t, fn[:, k], f"C{k}", lw=0.8, label=f"{f} normal force")
    for lo, hi in r.predicted_band_n:
        ax[0].axhspan(lo, hi, color="C2", alpha=0.2, label=f"predicted {list(r.desired_state)} band")
    ax[0].set_ylabel("N")
    ax[0].legend(loc="upper right", fontsize=7)
    i_l = int(np.searchsorted(t, r.t_lower))
    Q = a["object_quaternion_true"]
    R0 = _quat_matrix(Q[i_l])
    ax_spin = np.array([1.0, 0, 0])
    idx = np.arange(i_l, len(t), 5)
    ang = [math.degrees(rotation_about(R0, _quat_matrix(Q[i]), ax_spin)) for i in idx]
    P = a["object_position_true"]
    ax[1].plot(t[idx], np.abs(ang), label="rotation about the pinch line (deg)")
    ax[1].plot(t[idx], 1e3 * np.linalg.norm(P[idx] - P[i_l], axis=1), label="displacement (mm)")
    if r.target:
        ax[1].axhline(r.target if r.desired == "spin" else 1e3 * r.target, color="k", ls="--",
                      lw=1, label="target")
    ax[1].legend(loc="upper left", fontsize=7)
    d = np.array([simulated_pinch_state(a, i_l, i, ax_spin, tuple(fid))[1] for i in idx])
    for k, n in enumerate(r.fingers):
        ax[2].plot(t[idx], 1e3 * d[:, k], label=n)
    ax[2].axhline(1e3 * SLIDE_DRIFT_M, color="k", ls="--", lw=1, label="slid above")
    ax[2].set_ylabel("contact drift, object frame (mm)")
    ax[2].set_xlabel("time (s)")
    ax[2].legend(loc="upper left", fontsize=7)
    title = (f"controlled-slip {r.object}: desired {r.desired}, predicted "
             f"{list(r.predicted_state)}, simulated {list(r.simulated_state)}")
    return finish_figure(fig, ax, r.t_lower, title, path)


def add_arguments(p) -> None:
    p.add_argument("--object", choices=tuple(PINCH_OBJECTS), default="soda_can",
                   help="soda_can: spins about the pinch line between thumb and index under "
                        "gravity, [2, 2]; pen: slides along its axis between thumb and middle, "
                        "[3, 3], the wrist turned by eq. 3.7")
    p.add_argument("--desired", choices=("spin", "slide", "hold"), default=None,
                   help="the object's own slip (default) or hold")
    p.add_argument("--posture", choices=tuple(POSTURES), default=None,
                   help="where the pinch is made (default: the object's; thumb-middle cannot "
                        "reach the can's spin onset within its tendons)")
    p.add_argument("--pull", type=float, default=None,
                   help="pull along the desired slide, N (default: the object's; can 0, pen 1)")
    p.add_argument("--hold-grip", type=float, default=None,
                   help="grip before and after, N, in [0.3, 15] (default: can 8.3, pen 3)")
    p.add_argument("--slip-grip", type=float, default=None,
                   help="grip to lower to, N (default: the middle of the predicted band)")
    p.add_argument("--target", type=float, default=None,
                   help="raise the grip again at this angle (deg, can; default 10) or distance "
                        "(m, pen; default 0.01); 0: never")
    p.add_argument("--lower-s", type=float, default=1.0, help="the grip's ramp down, s (default 1)")
    p.add_argument("--duration", type=float, default=3.0, help="simulated s (default 3)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--plot", default="out/controlled-pinch.png", help="PNG ('' for none)")
    p.add_argument("--json", default="", metavar="FILE", help="write the summary as JSON")


def cli_run(args) -> int:
    """``dexhand run controlled-pinch ...`` (tasks/task_cli.py parses and reports errors):
    0 when every target is met, 1 (MISSED lines) when not; a bad option raises."""
    from .task_cli import _finish, check_seed, number, task_outputs

    check_seed(args)
    for name in ("--lower-s", "--duration"):
        number(args, name, positive=True)
    outputs = task_outputs(args)
    try:
        r = run_controlled_pinch(object=args.object, desired=args.desired, pull=args.pull,
                                 hold_grip=args.hold_grip, slip_grip=args.slip_grip,
                                 target=args.target, lower_s=args.lower_s,
                                 duration=args.duration, seed=args.seed,
                                 plot=outputs["plot"], posture=args.posture)
    except PinchLost as e:
        print(f"controlled-pinch {args.object}: no slip to compare")
        print(f"  MISSED: grasp: {e}")
        return 1
    return _finish(r, outputs, pinch_summary(r))
