"""`dexhand run envelop` (issue 17, seed 001): an enveloping grasp of a sphere on the
simulated hand, joint torques picked from Theorem 1's torque set, and the motion that
Theorem 2 predicts checked against pybullet.

The set-up, scaled to the hand (seed 001 sec. 4.2 has a sphere of r = 0.1 m between two
T-fingers l = 0.1 m apart and a P-finger; fig. 8 is not in the OCR):
- palm up (gravity -z, palm frame); a ball of r = 35 mm, 50 g, lying on the palm between
  the index and ring fingers (y = -+27 mm: l = 54 mm, l / r = 1.5 against the paper's 1);
- the T-fingers are the index and the ring: mcp, pip and dip torque-controlled (their own
  weight compensated with HandModel.gravity), abduction held in position;
- the P-finger is the palm: held in position by the wrist, its contact is the sphere's
  point on the palm (inward normal +z, friction mu), and the desired motion runs along it,
  toward the wrist (palm -x): Theorem 2's "positive manipulation along the P-finger";
- the middle finger and the thumb are held out of the way.

The run, lock-step on simulated time (1 ms ticks, no wall-clock anywhere in it):
1. envelop: the sphere fixed where it lies (a pybullet fixed constraint), the T-fingers
   close on it with small torques until they rest against it; their contacts land on
   the middle (inner) and distal links;
2. analysis: pybullet's contact points on every hand link (link_contacts.py), one contact
   per link; each contact's Jacobian from HandModel (link_point_jacobian); 4-faced
   circumscribed friction cones; the desired region F^(d) of Theorem 2 on two projection
   planes through the palm normal (tilted +-5 degrees about it from the desired
   direction); Theorem 1's T_c (torque_set_membership, exact) over a grid of torques
   (the same on both T-fingers, as in the paper), gravity on the sphere added to the
   T-total force as seed 001 sec. 4.1 (after Theorem 2) allows; the torque picked is
   the grid torque in T_c that keeps every contact pressed and pushes the least
   (pick_torque);
3. verify: the sphere still fixed, the T-fingers at the picked torques: pybullet's
   contact forces against the prediction (static balance tau = J^T f, each force in its
   friction cone, the simulated T-total force against the region's hyperplanes);
4. manipulate: the constraint removed, the T-fingers keep their torques; the sphere's
   motion against the desired direction.

``tau=...`` replaces the pick by given torques (mcp, pip, dip, N m), e.g. one outside
T_c, to see the motion fail or go elsewhere.

Two plants (``plant=``, ``--plant``):
- "tendon" (default): the real-time controller runs every tick: a dexhand.GraspController
  in HYBRID with every finger on a joint task (seed 001's P- and T-fingers,
  control/joint_task_law.hpp) computes the joint torques from the measured q and qd and
  sends the 32 tendon tensions (its command shaper: allocation, joint-limit push, rate and
  tendon limits); dexhand.sim.Simulation makes the joint torques from them (actuator lag,
  slew limit, tendon friction, joint damping) and measures the tensions (noise, bias,
  play). From the analysis on, the same step() estimates the forces of the T-finger
  contacts (fixed on their links) from the measured tensions (configure_link_contacts:
  LinkContactForceEstimator, seed 001 eq. 2) into its status and the recording
  (status_link_contact_force), compared with pybullet's per-link contact forces (the
  estimate_* numbers; what bounds them is in EnvelopResult).
- "torque": joint torques straight into pybullet, no sensors (the first version).
"""

from __future__ import annotations

import dataclasses
import math
import os
import tempfile
from pathlib import Path

import numpy as np

import dexhand
from dexhand import envelop as env

from .link_contacts import (LinkContact, hand_contacts, link_names, point_in_link,
                            vector_in_link)
from .registry import TaskParam, TaskSpec, controller_free_summary, register_task

#: The sphere (m, kg) and its friction with the hand (pybullet multiplies the object's
#: lateral friction with the hand links' 1.0, so this is the effective mu).
RADIUS = 0.035
MASS = 0.05
FRICTION = 0.5
#: Where it lies on the palm (palm frame, m): on the palm face (z = 15 mm) just behind
#: the finger roots (x = 0.1 m), between the T-fingers.
START = (0.09, 0.0, 0.015 + RADIUS + 2e-4)
T_FINGERS = ("index", "ring")
T_JOINTS = ("mcp", "pip", "dip")
#: The envelop phase's closing torques (mcp, pip, dip, N m).
CLOSE_TORQUE = (0.03, 0.02, 0.01)
#: ... on the "tendon" plant: the mcp's tendons stick in their sheaths (tendon friction,
#: dexhand.sim.actuators) once the distal link touches, and at 0.03 N m the finger stops
#: with the distal links alone on the sphere (measured: mcp 0.86 rad against 1.07 on the
#: torque plant, no middle-link contact, no grid torque in T_c); 0.05 N m wraps it.
CLOSE_TORQUE_TENDON = (0.05, 0.02, 0.01)
#: Desired motion: along the palm toward the wrist (palm frame, unit).
DESIRED = np.array([-1.0, 0.0, 0.0])
PLANE_TILT = math.radians(5.0)
#: Theorem 1's torque limits (N m, mcp, pip, dip; lower 0: the fingers close): a gentle
#: envelop, well inside the joints' effort limits (1.18, 0.69, 0.29 N m).
TAU_MAX = np.array([0.05, 0.05, 0.03])
GRID_STEP = 0.01
SIDES = 4
#: PD gains of the position-held joints (N m/rad, N m s/rad).
HOLD_KP, HOLD_KD = 2.0, 0.05
#: ... on the "tendon" plant, on the measured q and qd, with their weight compensated:
#: the torque plant's 2.0 / 0.05 put a ~100 Hz mode on the 4.8e-6 kg m^2 dip links, past
#: the actuators' 5 ms lag (~32 Hz), and the held thumb oscillated into T_max (measured:
#: 789 clipped ticks of 900, thumb dip torque 0.7 N m).
HOLD_KP_TENDON, HOLD_KD_TENDON = 0.3, 0.001
#: Viscous damping on the torque-controlled joints (N m s/rad), the tendons' own.
T_DAMPING = 0.002

#: The tendons' pretension (N) in the "tendon" plant: the controller's default
#: (ControllerConfig.pretension).
PRETENSION_N = 2.0
PLANTS = ("tendon", "torque")

#: Phase lengths (s).
ENVELOP_S = 0.5
VERIFY_S = 0.1

#: How far below the margin predicted at its own contacts a simulated margin may fall
#: (N): the verify phase's static residual (<= 2e-3 N m measured) over a ~40 mm lever.
SIM_TOLERANCE_N = 0.05

#: The least contact normal force (N) over the contact force set a picked torque keeps.
MIN_PRESS_N = 0.3

#: Targets.
MAX_DIRECTION_ERROR_DEG = 30.0
MIN_DISTANCE_M = 0.003


def _sphere_urdf(radius: float, mass: float, friction: float) -> str:
    inertia = 0.4 * mass * radius ** 2  # a solid ball
    return f"""<?xml version="1.0"?>
<robot name="envelop_ball"><link name="ball">
  <contact><lateral_friction value="{friction!r}"/><spinning_friction value="0.0001"/>
    <rolling_friction value="0.0001"/></contact>
  <inertial><origin xyz="0 0 0"/><mass value="{mass!r}"/>
    <inertia ixx="{inertia!r}" ixy="0" ixz="0" iyy="{inertia!r}" iyz="0"
             izz="{inertia!r}"/></inertial>
  <visual><geometry><sphere radius="{radius!r}"/></geometry></visual>
  <collision><geometry><sphere radius="{radius!r}"/></geometry></collision>
</link></robot>
"""


@dataclasses.dataclass
class Analysis:
    """Theorem 1 and 2 at the enveloping configuration (palm frame, SI units)."""

    contacts: dict              #: finger -> [LinkContact] on that finger's links
    palm_contact: LinkContact | None
    fingers: list               #: env.FingerContacts per T-finger (flexion columns)
    region: object              #: dexhand.DesiredRegion (force hyperplanes)
    planes: list                #: env.ProjectionPlane
    center: np.ndarray
    gravity_force: np.ndarray   #: m g on the sphere (N)
    grid: list                  #: [(tau (3,), in_set, worst margin with gravity N)]
    in_set: int                 #: grid torques in T_c (with gravity)

    def membership(self, tau):
        """torque_set_membership for ``tau`` (mcp, pip, dip) on both T-fingers, and the
        margins with the sphere's weight added (N, per force hyperplane)."""
        taus = [np.asarray(tau, dtype=float)] * len(self.fingers)
        m = env.torque_set_membership(self.fingers, taus, self.center, self.region,
                                          [np.zeros(3)] * len(self.fingers),
                                          [TAU_MAX] * len(self.fingers), SIDES,
                                          "circumscribed")
        g = np.asarray(self.region.force_normals).T @ self.gravity_force
        margins = np.asarray(m.margins) + g if m.realizable else np.full(len(g), -np.inf)
        return m, margins


def _finger_of(link: str) -> str | None:
    f = link.split("_")[0]
    return f if f in ("thumb", "index", "middle", "ring") else None


def _finger_contacts(world, hand, q, contacts: list[LinkContact], mu: float):
    """A env.FingerContacts (flexion columns mcp, pip, dip: the abduction is held in
    position, so its torque is not prescribed) from a finger's link contacts."""
    cs, rows = [], []
    for lc in contacts:
        cs.append(dexhand.Contact(lc.point, lc.normal, "hard", mu))
        _, _, J = env.link_point_jacobian(hand, q, lc.link,
                                              point_in_link(world, lc.link_index, lc.point))
        rows.append(np.asarray(J)[:, 1:4])
    return env.FingerContacts(cs, np.vstack(rows))


def analyse(world, hand, body: int, names, mu: float, mass: float, center) -> Analysis:
    """Step 2 of the run: contacts, Jacobians, the region, T_c over the grid."""
    q, _ = world.joint_states()
    all_contacts = hand_contacts(world, body, names)
    by_finger = {f: [c for c in all_contacts if _finger_of(c.link) == f] for f in T_FINGERS}
    missing = [f for f, cs in by_finger.items() if not cs]
    if missing:
        raise RuntimeError(f"envelop: the T-finger(s) {missing} do not touch the sphere after "
                           f"the envelop phase (contacts: {[c.link for c in all_contacts]})")
    palm = next((c for c in all_contacts if c.link == "palm"), None)
    fingers = [_finger_contacts(world, hand, q, by_finger[f], mu) for f in T_FINGERS]
    phi = math.atan(mu)
    edge = palm.point if palm is not None else np.asarray(center) - np.array([0, 0, RADIUS])
    planes = []
    for s in (+1, -1):
        up = np.array([DESIRED[0] * math.cos(PLANE_TILT), s * math.sin(PLANE_TILT), 0.0])
        planes.append(env.ProjectionPlane(np.array([0.0, 0.0, -1.0]), up, phi, edge, edge))
    region = env.desired_region(planes)
    g = mass * world.gravity_in_palm()
    a = Analysis(contacts=by_finger, palm_contact=palm, fingers=fingers, region=region,
                 planes=planes, center=np.asarray(center, dtype=float), gravity_force=g,
                 grid=[], in_set=0)
    axes = [np.round(np.arange(0.0, hi + 1e-9, GRID_STEP), 6) for hi in TAU_MAX]
    for t1 in axes[0]:
        for t2 in axes[1]:
            for t3 in axes[2]:
                tau = np.array([t1, t2, t3])
                if not tau.any():
                    continue
                m, margins = a.membership(tau)
                ok = bool(m.in_set and margins.min() >= 0)
                a.grid.append((tau, ok, float(margins.min())))
                a.in_set += ok
    return a


def least_contact_force(a: Analysis, tau) -> float:
    """The least normal force (N) that any T-contact gets over the whole contact force set
    of ``tau`` (its exact vertices; -inf if a ray lets it fall): > 0 means every link
    presses its contact, whatever force in the set the grasp takes."""
    least = math.inf
    for fc in a.fingers:
        s = env.contact_force_set(fc, np.asarray(tau, dtype=float), SIDES, "circumscribed")
        if s.empty:
            return -math.inf
        F, R = np.asarray(s.force_vertices), np.asarray(s.force_rays)
        for j, c in enumerate(fc.contacts):
            n = np.asarray(c.normal)
            if R.size and (n @ R[3 * j:3 * j + 3]).min() < 0:
                return -math.inf
            least = min(least, float((n @ F[3 * j:3 * j + 3]).min()))
    return least


def max_push(a: Analysis, tau) -> float:
    """The largest T-total force along the desired direction over the whole set (N; inf
    when the set is unbounded that way): how fast Theorem 2's motion may go at most."""
    taus = [np.asarray(tau, dtype=float)] * len(a.fingers)
    T = env.total_force_set(a.fingers, taus, a.center, SIDES, "circumscribed")
    R = np.asarray(T.rays)
    if R.size and (DESIRED @ R[0:3]).max() > 0:
        return math.inf
    return float((DESIRED @ np.asarray(T.vertices)[0:3]).max())


def pick_torque(a: Analysis):
    """Among the grid torques in T_c (weight included) whose every contact keeps at least
    MIN_PRESS_N of normal force over the whole contact force set, the one with the least
    maximal push along the desired direction: the slowest motion Theorem 2 still
    guarantees (its quasi-static assumption, sec. 4.1), with every link pressing its
    contact. Measured at seed 0: all 16 grid torques in T_c moved the sphere toward the
    wrist (direction error <= 31 deg), but 8 of them let it escape: the 8 with tau_dip = 0
    (a distal contact force of 0 at a vertex) and the two with tau_pip / tau_mcp <= 0.5,
    which push hardest (1.28-1.58 N at most along the palm against 0.98 N for the pick)."""
    best = None
    for tau, ok, _ in a.grid:
        if ok and least_contact_force(a, tau) >= MIN_PRESS_N:
            push = max_push(a, tau)
            if best is None or push < best[0]:
                best = (push, tau)
    return None if best is None else best[1]


class _Hand:
    """The joint torques of one tick: T-finger flexion joints at their torques (plus
    their own weight, minus the tendon damping), every other joint held by a PD."""

    def __init__(self, hand, world, q_hold):
        self.hand, self.world = hand, world
        self.q_hold = np.asarray(q_hold, dtype=float)
        names = list(hand.joint_names)
        self.t_index = np.array([names.index(f"{f}_{j}") for f in T_FINGERS for j in T_JOINTS])
        self.tau_t = np.zeros(len(self.t_index))

    def set_torque(self, tau) -> None:
        """The same (mcp, pip, dip) torques on each T-finger (N m)."""
        self.tau_t = np.tile(np.asarray(tau, dtype=float), len(T_FINGERS))

    def tick(self) -> None:
        q, qd = self.world.joint_states()
        tau = HOLD_KP * (self.q_hold - q) - HOLD_KD * qd
        g = np.asarray(self.hand.gravity(q))
        i = self.t_index
        tau[i] = self.tau_t + g[i] - T_DAMPING * qd[i]
        self.world.set_joint_torques(tau)
        self.world.step()


def joint_task_config(sim, object_urdf: str, damping: float) -> dexhand.ControllerConfig:
    """The ControllerConfig of a task whose fingers run joint tasks on the tendon plant
    (envelop, two-objects): pretension PRETENSION_N, the hold gains HOLD_KP_TENDON and
    HOLD_KD_TENDON, and ``damping`` (N m s/rad, the torque plant's) less what the plant's
    joints have of their own."""
    cfg = dexhand.ControllerConfig()
    cfg.object = object_urdf
    cfg.pretension = PRETENSION_N
    cfg.gravity = sim.gravity_palm
    cfg.joint_hold_kp = HOLD_KP_TENDON
    cfg.joint_hold_kd = HOLD_KD_TENDON
    cfg.joint_torque_damping = damping - sim.actuator_params.joint_damping
    return cfg


class _ControllerHand:
    """The same joint law through the real-time controller and the simulated plant
    (dexhand.sim.Simulation): a dexhand.GraspController in HYBRID with every finger on a
    joint task (seed 001's P- and T-fingers, joint_task_law.hpp): the T-fingers' flexion
    joints at their torques, their abduction and the other fingers held in position, on
    the measured q and qd. step() allocates the torques to the 32 tendons (pretension
    PRETENSION_N, the command shaper's joint-limit push, rate and tendon limits) and the
    plant's actuators (5 ms lag, slew limit), tendon friction and damping make the joint
    torques. After configure_link_contacts the same step() estimates the link contacts'
    forces from the measured tensions (seed 001 eq. 2), in its status and the recording
    (status_link_contact_force)."""

    def __init__(self, hand, sim, q_hold, object_urdf: str):
        self.hand, self.sim, self.world = hand, sim, sim.world
        self.q_hold = np.asarray(q_hold, dtype=float)
        cfg = joint_task_config(sim, object_urdf, T_DAMPING)
        # The first tendon plant's law had neither of the command shaper's two additions;
        # the task keeps it so. The joint-limit push: the middle finger and the thumb are
        # parked at their mcp's lower limit on purpose, and the push (0.5 N m/rad inside
        # 0.05 rad) would fight their hold. The rate limit: the plant's actuators slew-limit
        # (5000 N/s) and lag (5 ms) themselves. Measured (seeds 0-3): with both at their
        # defaults the enveloped configuration differs a little, the pick from T_c becomes
        # (0.03, 0.02, 0.01) N m, and the sphere moves 1.1-1.2 mm toward the wrist in 0.3 s
        # (0.4-1.2 deg off: below MIN_DISTANCE_M); without them (0.04, 0.02, 0.01), 4.9-5.1 mm.
        cfg.joint_limit_stiffness = 0.0
        cfg.max_tension_rate = 1e6
        self.ctrl = dexhand.GraspController(hand, cfg)
        self.ctrl.set_mode(dexhand.Mode.HYBRID)
        self.clipped = 0  #: ticks whose torques the tendons could not make (T_max)
        self.set_torque(np.zeros(3))

    def set_torque(self, tau) -> None:
        """The same (mcp, pip, dip) torques on each T-finger (N m)."""
        for f in self.hand.fingers:
            o = 4 * self.hand.finger_index(f)
            if f in T_FINGERS:
                self.ctrl.set_finger_joint_task(f, selection=(1.0, 0.0, 0.0, 0.0),
                                                position=self.q_hold[o:o + 4],
                                                torque=(0.0, *np.asarray(tau, dtype=float)))
            else:
                self.ctrl.set_finger_joint_task(f, position=self.q_hold[o:o + 4])

    def tick(self) -> None:
        sim = self.sim
        hs, os_ = sim.observe()
        cmd = self.ctrl.step(hs, os_, sim.time)
        status = self.ctrl.status()
        self.clipped += bool(status.allocation_saturated)
        sim.record_status(status)
        sim.step(cmd)


def _initial_posture(hand) -> np.ndarray:
    """All joints zero but the middle finger and the thumb, swung back out of the way."""
    names = list(hand.joint_names)
    q = np.zeros(hand.num_joints)
    lo, _ = hand.joint_limits()
    for j in ("middle_mcp", "thumb_mcp"):
        q[names.index(j)] = np.asarray(lo)[names.index(j)]
    return q


@dataclasses.dataclass
class EnvelopResult:
    """What an envelop run measured (palm frame, SI units)."""

    seed: int
    tau: list                   #: the T-fingers' (mcp, pip, dip) torques, N m
    picked: bool                #: tau came from T_c (else given)
    in_torque_set: bool         #: tau in Theorem 1's T_c, the sphere's weight included
    predicted_margins_n: list   #: per force hyperplane: min over the T-total set (+ weight), N
    simulated_margins_n: list   #: per hyperplane: c^T (simulated T-total force + weight), N
    verify_margins_n: list      #: predicted min again, at the verify phase's contacts, N
    theorem2_holds: bool        #: Theorem 2 (case 1 or 2) on both planes (without weight)
    #: the same with the sphere's weight along the palm added to the T-total force (seed 001
    #: sec. 4.1's remark after Theorem 2)
    theorem2_holds_with_gravity: bool
    torque_set_grid: tuple      #: (grid torques in T_c, grid size)
    contact_links: list         #: links touching the sphere at the analysis
    contacts_inner_links: int   #: of those, on inner links (proximal, middle)
    static_residual_nm: float   #: max |J^T f_sim - tau| over the T-joints, verify phase
    #: simulated margins >= those predicted at the verify phase's contacts - SIM_TOLERANCE_N
    sim_within_prediction: bool
    max_force_ratio: float      #: max |f_t| / f_n of the simulated T-contacts, verify phase
    peak_contact_n: float       #: largest simulated T-contact normal force, verify phase, N
    forces_in_cones: bool       #: every simulated T-contact force inside its friction cone
    held: bool
    direction_error_deg: float
    distance_m: float           #: the sphere centre's displacement on the palm plane
    progress_m: float           #: its component along the desired direction
    inner_contact_ticks: float  #: share of the manipulate ticks with an inner-link contact
    duration: float
    t: np.ndarray = dataclasses.field(repr=False, default=None)
    position: np.ndarray = dataclasses.field(repr=False, default=None)      # (n, 3)
    #: (n,) per tick: T-finger links touching, inner links touching
    t_contacts: np.ndarray = dataclasses.field(repr=False, default=None)
    inner_contacts: np.ndarray = dataclasses.field(repr=False, default=None)
    grid: list = dataclasses.field(repr=False, default_factory=list)
    real_time_factor: float = float("nan")
    plant: str = "tendon"
    tendon_clipped_ticks: int = 0   #: ticks whose torques hit T_max in the allocator
    #: The link-force estimate from the measured tensions (LinkContactForceEstimator)
    #: against the simulator's per-link truth, N (NaN on the "torque" plant). Verify
    #: phase (the sphere fixed, its second half): the largest over the T-contacts of the
    #: mean |f_est - f_true| and of the mean |n . (f_est - f_true)|; the same from the true
    #: tensions and q (no sensor noise, bias, play: R T_true, which the tendon friction
    #: still takes from) and from the torques pybullet's forces cost at the estimator's
    #: contact points, sum J_i^T f_i (no torque error at all: what is left is the force
    #: set's indeterminacy, seed 001's contact force set, under the least-friction choice).
    estimate_error_n: float = float("nan")
    estimate_normal_error_n: float = float("nan")
    estimate_error_true_tension_n: float = float("nan")
    estimate_error_consistent_torque_n: float = float("nan")
    #: mean true normal force over the T-contacts in the same window, N (the scale)
    estimate_true_normal_n: float = float("nan")
    #: the manipulate phase, the contact points still those of the analysis (they roll)
    estimate_error_manipulate_n: float = float("nan")
    #: the estimate's error in what the torques see (per finger, its part in the row space
    #: of [J_1^T .. J_k^T]; the largest finger's mean), N, and the part of pybullet's
    #: forces outside it, which no estimate from torques can recover (the bound), N
    estimate_seen_error_n: float = float("nan")
    truth_unseen_n: float = float("nan")
    #: The "tendon" plant's GraspController (HYBRID, joint tasks): its safe ticks and
    #: rejected inputs over the run, and its step() compute time from the verify phase on
    #: (us; wall clock, for the report only). 0 / NaN on the "torque" plant.
    controller_safe_ticks: int = 0
    controller_rejected_inputs: int = 0
    compute_us_p50: float = float("nan")
    compute_us_p99: float = float("nan")

    @property
    def missed(self) -> list[str]:
        m = []
        if not self.held:
            m.append("held (each T-finger still touching the sphere, the sphere on the palm)")
        if not self.direction_error_deg <= MAX_DIRECTION_ERROR_DEG:
            m.append(f"direction_error_deg <= {MAX_DIRECTION_ERROR_DEG:g} "
                     f"(got {self.direction_error_deg:.1f})")
        if not self.distance_m >= MIN_DISTANCE_M:
            m.append(f"distance_m >= {MIN_DISTANCE_M:g} (got {self.distance_m:.4f})")
        if self.contacts_inner_links < 1:
            m.append("contacts_inner_links >= 1")
        return m

    @property
    def ok(self) -> bool:
        return not self.missed

    def lines(self) -> list[str]:
        tau = ", ".join(f"{v:.3f}" for v in self.tau)
        return [
            f"envelop: {'HELD' if self.held else 'NOT HELD'}, moved {1e3 * self.distance_m:.1f} mm "
            f"({1e3 * self.progress_m:.1f} mm toward the wrist), direction error "
            f"{self.direction_error_deg:.1f} deg, {self.duration:.2f} s",
            f"  T-finger torques (mcp, pip, dip) = ({tau}) N m, "
            f"{'picked;' if self.picked else 'given;'} "
            f"{'in' if self.in_torque_set else 'NOT in'} Theorem 1's T_c "
            f"({self.torque_set_grid[0]} of {self.torque_set_grid[1]} grid torques in it); "
            f"Theorem 2 {'holds' if self.theorem2_holds else 'does not hold'} "
            f"({'holds' if self.theorem2_holds_with_gravity else 'does not hold'} with the weight)",
            f"  contacts at the analysis: {', '.join(self.contact_links)} "
            f"({self.contacts_inner_links} on inner links; inner-link contact on "
            f"{100 * self.inner_contact_ticks:.0f} % of the ticks)",
            f"  region margins (N), predicted min over the set at the analysis / at the "
            f"verify contacts / simulated: "
            + ", ".join(f"{p:.3f}/{v:.3f}/{s:.3f}" for p, v, s in zip(
                self.predicted_margins_n, self.verify_margins_n, self.simulated_margins_n)),
            f"  static balance |J^T f_sim - tau| <= {self.static_residual_nm:.2e} N m; "
            f"simulated forces {'inside' if self.forces_in_cones else 'OUTSIDE'} the cones; "
            f"simulated T-total force {'within' if self.sim_within_prediction else 'OUTSIDE'} "
            f"the predicted set's bounds",
            *([f"  link forces from the measured tensions ({self.plant} plant): error "
               f"{self.estimate_error_n:.3f} N (normal {self.estimate_normal_error_n:.3f} N) "
               f"against pybullet's {self.estimate_true_normal_n:.3f} N mean normal force; "
               f"from the true tensions {self.estimate_error_true_tension_n:.3f} N, from "
               f"pybullet's own J^T f {self.estimate_error_consistent_torque_n:.3f} N; while it "
               f"rolls {self.estimate_error_manipulate_n:.3f} N; in what the torques see "
               f"{self.estimate_seen_error_n:.3f} N, pybullet's forces outside it "
               f"{self.truth_unseen_n:.3f} N"]
              if self.plant == "tendon" else []),
            *(f"  MISSED: {m}" for m in self.missed),
        ]


def _in_cone(contact_force: np.ndarray, normal: np.ndarray, mu: float) -> bool:
    """Inside the circumscribed 4-faced cone (|f_t| <= mu f_n / cos(pi / 4) covers every
    orientation of its faces; pybullet's friction box is |f_1|, |f_2| <= mu f_n)."""
    fn = float(contact_force @ normal)
    ft = np.linalg.norm(contact_force - fn * normal)
    return fn >= 0 and ft <= mu * fn * math.sqrt(2) + 1e-9


def _controller_numbers(status, rec, since: int) -> dict:
    """EnvelopResult's controller_* numbers: the GraspController's counters and its step()
    compute time (us, p50 and p99 from the tick ``since`` on; wall clock, for the report
    only)."""
    us = np.asarray(rec["status_compute_us"])[since:]
    us = us[np.isfinite(us)]
    return dict(controller_safe_ticks=int(status.safe_ticks),
                controller_rejected_inputs=int(status.rejected_inputs),
                compute_us_p50=float(np.percentile(us, 50)) if us.size else math.nan,
                compute_us_p99=float(np.percentile(us, 99)) if us.size else math.nan)


def _estimate_errors(hand, specs, rows, rec, verify_from: int, manipulate_from: int) -> dict:
    """EnvelopResult's estimate_* numbers from the controller's in-loop estimates in the
    recording (status_link_contact_force, the ticks from ``verify_from`` on) against
    pybullet's per-link forces (contact_link_force_true, links ``rows``) and, for the
    decomposition, the same estimator replayed off-line on the recording's true signals."""
    k = len(specs)
    ticks = np.arange(verify_from, len(rec["t"]))
    E = np.asarray(rec["status_link_contact_force"])[ticks, :k]  # (n, k, 3)
    T = np.asarray(rec["contact_link_force_true"])[ticks][:, rows]
    est = dexhand.LinkContactForceEstimator(hand, specs)
    half = verify_from + (manipulate_from - verify_from) // 2
    win = (ticks >= half) & (ticks < manipulate_from)
    # The contacts' normals in the palm frame at the window's last tick (the sphere fixed).
    q_end = rec["q_true"][ticks[win][-1]]
    est.update(q_end, np.zeros(hand.num_tendons), np.zeros(hand.num_joints))
    normals = np.asarray(est.normals)

    def worst(d):
        return float(np.linalg.norm(d, axis=2).mean(axis=0).max())

    def replay(kind):
        out = []
        for k in ticks[win]:
            q = rec["q_true"][k]
            if kind == "tension":
                est.update(q, rec["tendon_tension_true"][k], hand.gravity(q))
            else:  # the torques pybullet's forces cost at the estimator's points: R 0 - (-tau_c)
                tau_c = np.zeros(hand.num_joints)
                f_true = T[ticks == k][0]
                for i, sp in enumerate(specs):
                    fi, _, J = env.link_point_jacobian(hand, q, sp.link, sp.point_in_link)
                    tau_c[4 * fi:4 * fi + 4] += np.asarray(J).T @ f_true[i]
                est.update(q, np.zeros(hand.num_tendons), -tau_c)
            out.append(np.array(est.raw_forces))
        return np.asarray(out)

    d = E[win] - T[win]
    man = ticks >= manipulate_from
    # What the tendons can see: per finger, the part of the forces in the row space of
    # A = [J_1^T .. J_k^T] (P = A^+ A); the rest, (I - P) f, no torque measurement can
    # tell (seed 001's contact force set is an affine set along it).
    fingers = np.asarray(est.fingers)
    seen_err, unseen_true = [], []
    for f in sorted(set(fingers)):
        idx = np.flatnonzero(fingers == f)
        k_last = ticks[win][-1]
        q = rec["q_true"][k_last]
        A = np.hstack([np.asarray(env.link_point_jacobian(hand, q, specs[i].link,
                                                          specs[i].point_in_link)[2]).T
                       for i in idx])
        P = np.linalg.pinv(A) @ A
        df = d[:, idx].reshape(len(d), -1)
        tf = T[win][:, idx].reshape(len(d), -1)
        seen_err.append(np.linalg.norm(df @ P.T, axis=1).mean())
        unseen_true.append(np.linalg.norm(tf - tf @ P.T, axis=1).mean())
    return dict(
        estimate_error_n=worst(d),
        estimate_normal_error_n=float(np.abs(np.einsum("nkj,kj->nk", d, normals)).mean(axis=0).max()),
        estimate_error_true_tension_n=worst(replay("tension") - T[win]),
        estimate_error_consistent_torque_n=worst(replay("consistent") - T[win]),
        estimate_true_normal_n=float(np.einsum("nkj,kj->nk", T[win], normals).mean()),
        estimate_error_manipulate_n=worst(E[man] - T[man]) if man.any() else float("nan"),
        estimate_seen_error_n=float(max(seen_err)), truth_unseen_n=float(max(unseen_true)))


def run_envelop(tau=None, duration: float = 0.3, seed: int = 0, friction: float = FRICTION,
                mass: float = MASS, plot: str | Path | None = None,
                plant: str = "tendon") -> EnvelopResult:
    """Run the enveloping task (module docstring) and measure it. ``tau``: the T-fingers'
    (mcp, pip, dip) torques instead of the pick from T_c. ``seed`` > 0 shifts the sphere's
    start by up to +-1 mm along x and +-0.5 mm along y (seed 0: the nominal place); it also
    seeds the sensor noise. ``plant``: "tendon" (the torques go to the tendons through
    dexhand.sim.Simulation, the controller's side sees the sensors, and the link contact
    forces are estimated from the measured tensions) or "torque" (joint torques straight
    into pybullet, no sensors: the issue-17 first version)."""
    import time

    import pybullet as p

    from dexhand.sim import World

    for name, v, lo in (("duration", duration, 0.0), ("friction", friction, 0.0),
                        ("mass", mass, 0.0)):
        if not (isinstance(v, (int, float)) and math.isfinite(v) and v > lo):
            raise ValueError(f"run_envelop: {name} must be a finite number > {lo}, got {v!r}")
    if int(seed) != seed or seed < 0:
        raise ValueError(f"run_envelop: seed must be a non-negative integer, got {seed!r}")
    if plant not in PLANTS:
        raise ValueError(f"run_envelop: plant must be one of {PLANTS}, got {plant!r}")
    if tau is not None:
        tau = np.asarray(tau, dtype=float)
        if tau.shape != (3,) or not np.isfinite(tau).all():
            raise ValueError(f"run_envelop: tau must be three finite torques (mcp, pip, dip, "
                             f"N m), got {tau}")
    start = np.array(START)
    if seed > 0:
        rng = np.random.default_rng(seed)
        start += np.array([rng.uniform(-1e-3, 1e-3), rng.uniform(-5e-4, 5e-4), 0.0])
    hand = dexhand.utah_mit_hand()
    q0 = _initial_posture(hand)
    sim = None
    with tempfile.NamedTemporaryFile("w", suffix=".urdf", delete=False) as f:
        f.write(_sphere_urdf(RADIUS, mass, friction))
    try:
        if plant == "tendon":
            from dexhand.sim import Simulation

            sim = Simulation(f.name, seed=int(seed), grasp=False, object_position=start, q0=q0,
                             hand=hand)
            world, body = sim.world, sim.object_id
            ctl = _ControllerHand(hand, sim, q0, f.name)  # reads the sphere's URDF
        else:
            world = World(hand, pybullet_capi=False)
            world.set_joint_positions(q0)
            body = world.add_object(f.name, start)
    finally:
        os.unlink(f.name)
    try:
        wall = time.perf_counter()
        c = world.client
        names = link_names(world)
        pos0, _ = world.body_pose(body)
        fix = p.createConstraint(body, -1, -1, -1, p.JOINT_FIXED, [0, 0, 0], [0, 0, 0],
                                 pos0.tolist(), physicsClientId=c)
        if sim is None:
            ctl = _Hand(hand, world, q0)
        # 1. envelop
        ctl.set_torque(CLOSE_TORQUE_TENDON if sim is not None else CLOSE_TORQUE)
        for _ in range(int(round(ENVELOP_S / world.dt))):
            ctl.tick()
        # 2. analysis
        center = world.to_palm(world.body_pose(body)[0])
        a = analyse(world, hand, body, names, friction, mass, center)
        picked = tau is None
        if picked:
            tau = pick_torque(a)
            if tau is None:
                raise RuntimeError("envelop: no grid torque lies in Theorem 1's T_c at this "
                                   "configuration")
        m, margins = a.membership(tau)
        th2 = env.positive_manipulation(a.fingers, [tau] * len(a.fingers), a.center, a.planes,
                                        SIDES, "circumscribed") if m.realizable else None
        # Seed 001 after Theorem 2: the weight's part along the palm joins the T-total force.
        th2g = env.positive_manipulation(a.fingers, [tau] * len(a.fingers), a.center, a.planes,
                                         SIDES, "circumscribed",
                                         gravity_force=a.gravity_force) if m.realizable else None
        analysed = hand_contacts(world, body, names)
        contact_links = [lc.link for lc in analysed]
        inner = [lk for lk in contact_links if lk.endswith(("_proximal", "_middle"))]
        # The controller's side: the analysed T-finger contacts, fixed on their links, and
        # their forces estimated from the measured tensions in every step() from here on.
        specs = []
        if sim is not None:
            est_contacts = [lc for f in T_FINGERS for lc in a.contacts[f]]
            specs = [dexhand.LinkContactSpec(lc.link, point_in_link(world, lc.link_index, lc.point),
                                             vector_in_link(world, lc.link_index, lc.normal))
                     for lc in est_contacts]
            ctl.ctrl.configure_link_contacts(specs)
            rows = [lc.link_index + 1 for lc in est_contacts]
        # 3. verify: the sphere still fixed, the T-fingers at tau
        ctl.set_torque(tau)
        verify_from = sim.tick if sim is not None else 0
        for _ in range(int(round(VERIFY_S / world.dt))):
            ctl.tick()
        manipulate_from = sim.tick if sim is not None else 0
        q, _ = world.joint_states()
        now = hand_contacts(world, body, names)
        residual, in_cones, f_total, now_fingers = 0.0, True, np.zeros(3), []
        for fi in T_FINGERS:
            cs = [lc for lc in now if _finger_of(lc.link) == fi]
            if not cs:
                residual = math.nan  # the finger left the sphere: no balance to check
                continue
            fc = _finger_contacts(world, hand, q, cs, friction)
            now_fingers.append(fc)
            F = np.concatenate([lc.force for lc in cs])
            residual = max(residual, float(np.abs(np.asarray(fc.jacobian).T @ F - tau).max()))
            in_cones &= all(_in_cone(lc.force, lc.normal, friction) for lc in cs)
            f_total += F.reshape(-1, 3).sum(axis=0)
        sim_margins = np.asarray(a.region.force_normals).T @ (f_total + a.gravity_force)
        t_now = [lc for lc in now if _finger_of(lc.link) in T_FINGERS]
        ratio = max((lc.tangential_ratio for lc in t_now), default=math.nan)
        peak = max((lc.normal_force for lc in t_now), default=0.0)
        # The prediction again at the verify phase's own contacts (the fingers pressed at
        # tau have moved them a little): the like-for-like comparison.
        verify_margins = np.full(len(sim_margins), math.nan)
        if len(now_fingers) == len(T_FINGERS):
            mv = env.torque_set_membership(now_fingers, [tau] * len(now_fingers), a.center,
                                           a.region, [], [], SIDES, "circumscribed")
            if mv.realizable:
                verify_margins = np.asarray(mv.margins) + (
                    np.asarray(a.region.force_normals).T @ a.gravity_force)
        # 4. manipulate
        p.removeConstraint(fix, physicsClientId=c)
        n = int(round(duration / world.dt))
        pos = np.empty((n + 1, 3))
        t_links = np.zeros(n + 1, dtype=int)
        inner_links = np.zeros(n + 1, dtype=int)
        on_palm = np.zeros(n + 1, dtype=bool)

        def sample(k):
            pos[k] = world.to_palm(world.body_pose(body)[0])
            lcs = hand_contacts(world, body, names)
            t_links[k] = sum(1 for lc in lcs if _finger_of(lc.link) in T_FINGERS)
            inner_links[k] = sum(1 for lc in lcs if lc.link.endswith(("_proximal", "_middle")))
            on_palm[k] = any(lc.link == "palm" for lc in lcs)
            return {_finger_of(lc.link) for lc in lcs}

        sample(0)
        for k in range(1, n + 1):
            ctl.tick()
            touching = sample(k)
        wall = time.perf_counter() - wall
        errors = {}
        if sim is not None:
            rec = sim.recording()
            errors = _estimate_errors(hand, specs, rows, rec, verify_from, manipulate_from)
            errors.update(_controller_numbers(ctl.ctrl.status(), rec, verify_from))
    finally:
        (sim if sim is not None else world).close()
    d = pos[-1] - pos[0]
    d_plane = d - (d @ np.array([0.0, 0.0, 1.0])) * np.array([0.0, 0.0, 1.0])
    dist = float(np.linalg.norm(d_plane))
    err = (float(np.degrees(np.arccos(np.clip(d_plane @ DESIRED / dist, -1, 1))))
           if dist > 0 else 180.0)
    held = bool(all(f in touching for f in T_FINGERS) and on_palm[-1])
    result = EnvelopResult(
        seed=int(seed), tau=[float(v) for v in tau], picked=picked,
        in_torque_set=bool(m.in_set and margins.min() >= 0),
        predicted_margins_n=[float(v) for v in margins],
        simulated_margins_n=[float(v) for v in sim_margins],
        verify_margins_n=[float(v) for v in verify_margins],
        theorem2_holds=bool(th2 is not None and th2.holds),
        theorem2_holds_with_gravity=bool(th2g is not None and th2g.holds),
        torque_set_grid=(int(a.in_set), len(a.grid)), contact_links=contact_links,
        contacts_inner_links=len(inner), static_residual_nm=residual,
        forces_in_cones=bool(in_cones), held=held,
        sim_within_prediction=bool(np.all(sim_margins >= verify_margins - SIM_TOLERANCE_N)),
        max_force_ratio=float(ratio), peak_contact_n=float(peak), direction_error_deg=err,
        distance_m=dist,
        progress_m=float(d @ DESIRED), inner_contact_ticks=float(np.mean(inner_links[1:] > 0)),
        duration=float(duration), t=np.arange(n + 1) * 1e-3, position=pos, t_contacts=t_links,
        inner_contacts=inner_links, grid=a.grid,
        real_time_factor=float((ENVELOP_S + VERIFY_S + duration) / wall),
        plant=plant, tendon_clipped_ticks=int(getattr(ctl, "clipped", 0)), **errors)
    if plot is not None:
        plot_envelop(result, Path(plot))
    return result


def plot_envelop(result: EnvelopResult, path: Path) -> Path:
    """The grid of torques (in T_c or not) at the analysed configuration, and the sphere's
    displacement and contacts over the manipulate phase."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    taus = np.array([g[0] for g in result.grid])
    ok = np.array([g[1] for g in result.grid])
    dips = np.unique(taus[:, 2])
    fig = plt.figure(figsize=(3 * len(dips), 7))
    gs = fig.add_gridspec(2, len(dips))
    for i, dip in enumerate(dips):
        x = fig.add_subplot(gs[0, i])
        sel = taus[:, 2] == dip
        x.scatter(taus[sel & ~ok, 0], taus[sel & ~ok, 1], s=12, c="0.7", label="not in T_c")
        x.scatter(taus[sel & ok, 0], taus[sel & ok, 1], s=60, c="C2", edgecolors="k",
                  label="in T_c")
        if abs(result.tau[2] - dip) < 1e-9:
            x.plot(result.tau[0], result.tau[1], "r*", ms=14, label="run's tau")
        x.set_title(f"tau_dip = {dip:.2f} N m", fontsize=9)
        x.set_xlabel("tau_mcp (N m)")
        if i == 0:
            x.set_ylabel("tau_pip (N m)")
            x.legend(fontsize=7, loc="upper left")
        x.grid(alpha=0.3)
    ax1 = fig.add_subplot(gs[1, :])
    ax = [None, ax1]
    d = 1e3 * (result.position - result.position[0])
    ax[1].plot(result.t, d[:, 0], label="dx (desired: -x)")
    ax[1].plot(result.t, d[:, 1], label="dy")
    ax[1].plot(result.t, d[:, 2], label="dz")
    ax[1].set_xlabel("time since release (s)")
    ax[1].set_ylabel("sphere displacement (mm)")
    tw = ax[1].twinx()
    tw.plot(result.t, result.t_contacts, "k:", lw=1, label="T-finger links touching")
    tw.plot(result.t, result.inner_contacts, "C3:", lw=1, label="inner links touching")
    tw.set_ylabel("links touching (dotted)")
    tw.set_ylim(-0.2, 6)
    ax[1].legend(loc="upper left", fontsize=8)
    tw.legend(loc="upper right", fontsize=8)
    ax[1].set_title(f"{'held' if result.held else 'not held'}, direction error "
                    f"{result.direction_error_deg:.0f} deg", fontsize=9)
    ax1.grid(alpha=0.3)
    fig.suptitle(f"envelop: Theorem 1's T_c on the grid ({result.torque_set_grid[0]} of "
                 f"{result.torque_set_grid[1]}, weight included) and the sphere's motion")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path


def envelop_summary(result: EnvelopResult) -> dict:
    """The run as a JSON-able dict: registry.COMMON_KEYS (on the "torque" plant no
    GraspController runs: its counters are 0 and its step() timing NaN; on the "tendon"
    plant they are the HYBRID controller's, with no QP) and the envelop's numbers."""
    d = controller_free_summary("envelop", f"sphere r={RADIUS * 1e3:g} mm", result.seed,
                                result.held, result.ok, result.max_force_ratio,
                                result.peak_contact_n, result.real_time_factor,
                                rejected_inputs=result.controller_rejected_inputs)
    d.update(tendon_saturated_ticks=result.tendon_clipped_ticks,
             safe_ticks=result.controller_safe_ticks,
             tick_compute_us_p50=result.compute_us_p50, tick_compute_us_p99=result.compute_us_p99)
    d.update(direction_error_deg=result.direction_error_deg, distance_m=result.distance_m,
             progress_m=result.progress_m, contacts_inner_links=result.contacts_inner_links,
             contact_links=",".join(result.contact_links),
             inner_contact_ticks=result.inner_contact_ticks,
             tau_mcp=result.tau[0], tau_pip=result.tau[1], tau_dip=result.tau[2],
             tau_picked=result.picked, in_torque_set=result.in_torque_set,
             theorem2_holds=result.theorem2_holds,
             theorem2_holds_with_gravity=result.theorem2_holds_with_gravity,
             torque_set_grid_in=result.torque_set_grid[0],
             torque_set_grid_size=result.torque_set_grid[1],
             predicted_margin_min_n=min(result.predicted_margins_n),
             verify_margin_min_n=min(result.verify_margins_n),
             simulated_margin_min_n=min(result.simulated_margins_n),
             sim_within_prediction=result.sim_within_prediction,
             static_residual_nm=result.static_residual_nm,
             forces_in_cones=result.forces_in_cones, duration=result.duration,
             plant=result.plant, tendon_clipped_ticks=result.tendon_clipped_ticks,
             estimate_error_n=result.estimate_error_n,
             estimate_normal_error_n=result.estimate_normal_error_n,
             estimate_error_true_tension_n=result.estimate_error_true_tension_n,
             estimate_error_consistent_torque_n=result.estimate_error_consistent_torque_n,
             estimate_true_normal_n=result.estimate_true_normal_n,
             estimate_error_manipulate_n=result.estimate_error_manipulate_n,
             estimate_seen_error_n=result.estimate_seen_error_n,
             truth_unseen_n=result.truth_unseen_n,
             missed="; ".join(result.missed))
    return d


def _tau_text(text: str | None):
    if text in (None, ""):
        return None
    try:
        v = [float(x) for x in str(text).split(",")]
    except ValueError:
        raise ValueError(f"--tau {text!r}: expected three numbers mcp,pip,dip (N m)") from None
    if len(v) != 3 or not all(map(math.isfinite, v)):
        raise ValueError(f"--tau {text!r}: expected three finite numbers mcp,pip,dip (N m)")
    return v


def run_envelop_summary(tau: str | None = None, duration: float = 0.3, seed: int = 0,
                        friction: float = FRICTION, mass: float = MASS,
                        plant: str = "tendon") -> dict:
    """run_envelop with these parameters (no plot), as envelop_summary's dict; ``tau`` as
    the flag's text "mcp,pip,dip" (None: picked from T_c)."""
    return envelop_summary(run_envelop(tau=_tau_text(tau), duration=duration, seed=seed,
                                       friction=friction, mass=mass, plant=plant))


register_task(TaskSpec("envelop", run_envelop_summary, (
    TaskParam("tau", None, str, "--tau", "T-finger torques mcp,pip,dip (N m; None: from T_c)"),
    TaskParam("duration", 0.3, float, "--duration", "simulated s of the manipulate phase"),
    TaskParam("seed", 0, int, "--seed", "sphere start offset (0: nominal)"),
    TaskParam("friction", FRICTION, float, "--friction", "sphere-hand mu"),
    TaskParam("mass", MASS, float, "--mass", "sphere mass, kg"),
    TaskParam("plant", "tendon", str, "--plant", "tendon (sensors, tendons) or torque"),
), doc="enveloping grasp of a sphere, torques from Theorem 1's set (seed 001)"))


def add_envelop_arguments(p) -> None:
    """`dexhand run envelop` options."""
    p.add_argument("--tau", default="", metavar="MCP,PIP,DIP",
                   help="the T-fingers' torques, N m (default: picked from Theorem 1's T_c)")
    p.add_argument("--duration", type=float, default=0.3,
                   help="simulated seconds of the manipulate phase (default 0.3)")
    p.add_argument("--seed", type=int, default=0,
                   help="sphere start offset, up to 1 mm (default 0: the nominal place)")
    p.add_argument("--friction", type=float, default=FRICTION,
                   help=f"sphere-hand friction coefficient (default {FRICTION})")
    p.add_argument("--mass", type=float, default=MASS, help=f"sphere mass, kg (default {MASS})")
    p.add_argument("--plant", default="tendon", metavar="|".join(PLANTS),
                   help="tendon: torques through the tendons, sensors and the link-force "
                        "estimator (default); torque: joint torques straight into pybullet")
    p.add_argument("--plot", default="out/envelop.png",
                   help="PNG to write (default out/envelop.png; '' for none)")
    p.add_argument("--json", default="", metavar="FILE", help="write the summary as JSON")


def cli_envelop(args) -> int:
    from . import task_cli

    duration = task_cli.number(args, "--duration", positive=True)
    friction = task_cli.number(args, "--friction", positive=True)
    mass = task_cli.number(args, "--mass", positive=True)
    if args.seed < 0:
        raise task_cli.ArgumentError(f"--seed must be a non-negative integer, got {args.seed}")
    if args.plant not in PLANTS:
        raise task_cli.ArgumentError(f"--plant must be one of {', '.join(PLANTS)}, got {args.plant!r}")
    try:
        tau = _tau_text(args.tau)
    except ValueError as e:
        raise task_cli.ArgumentError(str(e)) from None
    plot = task_cli.output_path(args, "--plot")
    out = task_cli.output_path(args, "--json")
    print(f"dexhand run envelop: sphere r = {RADIUS * 1e3:g} mm, {mass * 1e3:g} g, "
          f"mu {friction:g}, "
          f"T-fingers {' and '.join(T_FINGERS)}, "
          f"{'torques from T_c' if tau is None else f'given torques {tau}'}, "
          f"{duration:g} s", flush=True)
    result = run_envelop(tau=tau, duration=duration, seed=args.seed, friction=friction,
                         mass=mass, plot=plot, plant=args.plant)
    print("\n".join(result.lines()))
    if plot:
        print(f"  plot: {plot}")
    if out:
        import json

        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text(json.dumps(envelop_summary(result), indent=2) + "\n")
        print(f"  summary: {out}")
    return 0 if result.ok else 1
