"""`dexhand run two-objects` (issue 17, seed 002): two cylinders held together in one hand,
rolling on each other, moved by the controller of eq. 22-23, and the grasp's Conditions
1-3 computed for the simulated configuration and reported beside what the simulation does.

The set-up (palm up, gravity -z), a planar grasp in the palm's xz plane (seed 002 sec. 7-8,
"two cylinders"): cylinders A and B (r = 10 mm, 60 mm long, axes along palm y, 19 g each)
side by side 75 mm above the palm, touching each other; the thumb touches A, the index
and the middle touch B together, at the same (x, z) (B's mid-plane lies between them, so
their two equal forces make no moment out of the plane: with the index above and the
middle below B's centre, measured, B twisted about palm x and z, the index slid along
B's axis at its friction limit within 10 ms and the pair fell). In the planar model the
index and middle are one finger. Two layouts:
- "cradle" (default): table 1 (a): the thumb at (-15, -20) and the pair at (+15, -20)
  (mm direction) from their cylinders' centres, below the line of centres, pushing up
  and in: I_M = 4, I_I = 0, Conditions 1 and 2 hold, 3 fails;
- "collinear": table 1 (b): the fingers on the line of centres: Condition 1 fails, the
  rolling controller refuses the grasp, and a feed-forward squeeze (each cylinder's weight
  on its finger) is tried instead.
Each finger's contact is its fingertip (pybullet's contacts on every link, read through
link_contacts.py); planar coordinates X = palm x, Y = palm z, rotation about X x Y =
-palm y.

The control (lock-step, 1 ms): every 10 ms the grasp is rebuilt from pybullet's contacts
(MultiObjectGrasp, RollingController with J_F the contacts' planar Jacobians for abd, mcp
and pip and M_F from HandModel.mass_matrix); every tick RollingController.torque_into (no
allocation in C++) gives those joints' torques for e = B^T (p - p_d), the objects' weight
in h = -B^T w_g and the internal force k = N^T f_squeeze (a squeeze along the inward
normals; none in the cradle, whose I_I is 0), plus the fingers' own weight; the index and
the middle take half of the pair's torques each; the dips and the ring are held in
position (pybullet's position motors). The trajectory: settle, both cylinders up (palm
+z) by ``lift`` and back (minimum jerk), settle. The RollingController is rebuilt (it
allocates) every 10 ms in Python; only its per-tick torque_into is the loop's form.

Two plants (``plant=``, ``--plant``): "torque" (default; the above, joint torques straight
into pybullet) and "tendon": the same torques as joint tasks of a dexhand.GraspController
(HYBRID, control/joint_task_law.hpp) through the tendons, actuators and sensors of
dexhand.sim.Simulation, cylinder B an extra object of the simulation, so the recording's
per-tick truth has both cylinders, the hand's contacts with each and their A-B contact
(object_contact_*). The grasp model and the rolling law read the cylinders' states and the
contacts from pybullet's truth (the plant's motion capture covers one object); the joint
law runs on the measured q and qd. Not the default: it misses the 2 mm tracking target
(run_two_objects says what bounds it).
"""

from __future__ import annotations

import dataclasses
import math
import os
import tempfile
import time
from pathlib import Path

import numpy as np

import dexhand
from dexhand import envelop as env
from dexhand import multi_object as mo

from .link_contacts import body_contacts, hand_contacts, link_names, point_in_link
from .manipulate import there_and_back
from .registry import TaskParam, TaskSpec, controller_free_summary, register_task

RADIUS = 0.01
LENGTH = 0.06
DENSITY = 1000.0
MASS = DENSITY * math.pi * RADIUS ** 2 * LENGTH
#: Each cylinder's lateral friction; pybullet multiplies the two bodies' values, so
#: hand-cylinder mu = 0.8 (the hand's links have 1.0) and cylinder-cylinder 0.64.
FRICTION = 0.8
#: pybullet's collision margin around a cylinder (m): measured, two cylinders of r = 10 mm
#: 20 mm apart report a contact distance of -2.0 mm, a tip sphere placed 0.2 mm inside
#: one -1.2 mm. The cylinders are placed and touched at RADIUS + CYLINDER_MARGIN.
CYLINDER_MARGIN = 1e-3
#: Centres of A and B (palm frame, m): touching at x = 0.08.
CENTER_A = np.array([0.07 - CYLINDER_MARGIN, -0.0135, 0.075])
CENTER_B = np.array([0.09 + CYLINDER_MARGIN, -0.0135, 0.075])
FINGERS = ("thumb", "index", "middle")
#: The torque-controlled joints of each finger: with the abduction among them, J^T f of a
#: force in the plane puts no force out of it (the thumb's flexion plane is not the palm's
#: xz plane); the dips are held in position.
FLEX = ("abd", "mcp", "pip")
#: Contact angles on the cylinders (deg, from +x toward +z, about each centre).
LAYOUTS = {"cradle": {"thumb": math.degrees(math.atan2(-20, -15)),
                      "index": math.degrees(math.atan2(-20, 15)),
                      "middle": math.degrees(math.atan2(-20, 15))},
           "collinear": {"thumb": 180.0, "index": 0.0, "middle": 0.0}}
#: Squeeze along the inward normals (N), projected on the internal forces.
SQUEEZE = (1.0, 1.0)  # thumb, index + middle
OMEGA = 30.0  # rad/s, the error dynamics' natural frequency (critically damped)
REBUILD_TICKS = 10
DAMPING = 0.002  # N m s/rad on the controlled joints
SETTLE_S = 0.3
#: Targets.
MAX_TRACKING_MM = 2.0


def _cylinder_urdf(friction: float) -> str:
    m, r, length = MASS, RADIUS, LENGTH
    ia, it = 0.5 * m * r * r, m * (3 * r * r + length * length) / 12
    return f"""<?xml version="1.0"?>
<robot name="cylinder"><link name="c">
  <contact><lateral_friction value="{friction!r}"/><spinning_friction value="0.0001"/>
    <rolling_friction value="0.0001"/></contact>
  <inertial><origin xyz="0 0 0"/><mass value="{m!r}"/>
    <inertia ixx="{it!r}" ixy="0" ixz="0" iyy="{it!r}" iyz="0" izz="{ia!r}"/></inertial>
  <visual><geometry><cylinder radius="{r!r}" length="{length!r}"/></geometry></visual>
  <collision><geometry><cylinder radius="{r!r}" length="{length!r}"/></geometry></collision>
</link></robot>
"""


def _planar(v) -> np.ndarray:
    """Palm (x, y, z) -> planar (X, Y, 0) = (x, z, 0)."""
    return np.array([v[0], v[2], 0.0])


def _posture(hand, layout: str, shift=np.zeros(3)) -> np.ndarray:
    """Joint angles putting each finger's tip sphere on its cylinder at the layout's angle,
    the cylinders moved by ``shift`` (m, palm frame)."""
    from dexhand.sim.initial_grasp import finger_ik

    rng = np.random.default_rng(0)
    q = np.zeros(hand.num_joints)
    names = list(hand.joint_names)
    q[names.index("ring_mcp")] = hand.joint_limits()[0][names.index("ring_mcp")]
    r_tip = hand.fingertip_radius("index")
    y = {"thumb": -0.0135, "index": -0.027, "middle": 0.0}
    for f in FINGERS:
        c = (CENTER_A if f == "thumb" else CENTER_B) + shift
        a = math.radians(LAYOUTS[layout][f])
        d = np.array([math.cos(a), 0.0, math.sin(a)])
        target = np.array([c[0], y[f], c[2]]) + (RADIUS + CYLINDER_MARGIN + r_tip - 2e-4) * d
        q, err = finger_ik(hand, f, target, q, rng)
        if err > 1e-3:
            raise RuntimeError(f"two-objects: the {f} cannot reach its contact on the "
                               f"{layout} layout (tip error {1e3 * err:.2f} mm)")
    return q


@dataclasses.dataclass
class GraspModel:
    """The planar grasp of the current contacts, and its controller (None if refused)."""

    grasp: object
    controller: object
    reason: str
    finger_rows: np.ndarray  #: (4,) inward normals of the two planar fingers, stacked (X, Y)


def build_grasp(world, hand, bodies, names, mu_hand: float, mu_objects: float):
    """The planar MultiObjectGrasp of pybullet's contacts now: the thumb on A, the index
    and middle together on B (one planar finger: their contacts merged, at the same (x, z)
    by the layout's symmetry about B's mid-plane), and A-B; with J_F (4 x 6: the thumb's
    and the index's (abd, mcp, pip) columns, x and z rows) and M_F (the thumb's, and the
    index's plus the middle's, which mirrors it). Raises RuntimeError when a contact is
    missing."""
    q, _ = world.joint_states()
    A, B = bodies
    objs = []
    for body in bodies:
        pos, _ = world.body_pose(body)
        objs.append(mo.GraspObject(_planar(world.to_palm(pos)), MASS,
                                   np.eye(3) * 0.5 * MASS * RADIUS ** 2))
    touch = {}
    for f in FINGERS:
        body = A if f == "thumb" else B
        cs = [lc for lc in hand_contacts(world, body, names) if lc.link.startswith(f + "_")]
        if not cs:
            raise RuntimeError(f"two-objects: the {f} does not touch cylinder "
                               f"{'A' if f == 'thumb' else 'B'}")
        touch[f] = max(cs, key=lambda c: c.normal_force)
    contacts, rows, blocks = [], [], []
    for i, group in enumerate((("thumb",), ("index", "middle"))):
        point = np.mean([_planar(touch[f].point) for f in group], axis=0)
        n = np.mean([_planar(touch[f].normal) for f in group], axis=0)
        n /= np.linalg.norm(n)
        contacts.append(mo.FingerObjectContact(i, point, n, mu_hand))
        lc = touch[group[0]]
        _, _, J = env.link_point_jacobian(hand, q, lc.link,
                                          point_in_link(world, lc.link_index, lc.point))
        blocks.append(np.asarray(J)[[0, 2], 0:3])
        rows.append(n[:2])
    ab = body_contacts(world, A, B)  # the simulator's summary: A's base row, normal into B
    if not ab:
        raise RuntimeError("two-objects: the cylinders do not touch each other")
    pt = ab[0].point
    n = _planar(-ab[0].normal)  # from B toward A
    oc = mo.ObjectObjectContact(0, 1, _planar(pt), n / np.linalg.norm(n), mu_objects)
    g = mo.MultiObjectGrasp("planar", objs, contacts, [oc])
    JF = np.zeros((4, 6))
    JF[0:2, 0:3], JF[2:4, 3:6] = blocks
    idx = _flex_index(hand)
    M = np.asarray(hand.mass_matrix(q))
    th, ix, md = idx[0:3], idx[3:6], idx[6:9]
    MF = np.zeros((6, 6))
    MF[0:3, 0:3] = M[np.ix_(th, th)]
    MF[3:6, 3:6] = M[np.ix_(ix, ix)] + M[np.ix_(md, md)]
    try:
        ctl, reason = mo.RollingController(g, JF, MF), ""
    except ValueError as e:
        ctl, reason = None, str(e)
    return GraspModel(g, ctl, reason, np.concatenate(rows)), JF


def _flex_index(hand) -> np.ndarray:
    names = list(hand.joint_names)
    return np.array([names.index(f"{f}_{j}") for f in FINGERS for j in FLEX])


def conditions_of(g) -> dict:
    """Seed 002's numbers of a grasp: I_M, I_I, I_IO and Conditions 1-3."""
    ii, iio = g.internal_force_dimensions()
    c3 = g.condition_3_details()
    return dict(I_M=int(g.motion_dimension()), I_I=int(ii), I_IO=int(iio),
                condition_1=bool(g.condition_1()), condition_2=bool(g.condition_2()),
                condition_3=bool(c3.holds), condition_3_reason=str(c3.reason))


def _planar_state(world, body, R0) -> tuple[np.ndarray, np.ndarray]:
    """(X, Y, theta) and its rate of a cylinder: palm (x, z) and the rotation about -y."""
    from dexhand.sim.world import quat_to_matrix

    pos, orn = world.body_pose(body)
    v, w = world.body_velocity(body)
    Rw = world.wrist_rotation.T
    c = world.to_palm(pos)
    M = (Rw @ quat_to_matrix(orn)) @ R0.T
    theta = -math.atan2(M[0, 2], M[2, 2])
    vp, wp = Rw @ v, Rw @ w
    return np.array([c[0], c[2], theta]), np.array([vp[0], vp[2], -wp[1]])


@dataclasses.dataclass
class TwoObjectsResult:
    """What a two-objects run measured (palm frame, SI units unless named)."""

    layout: str
    seed: int
    conditions: dict            #: I_M, I_I, I_IO, condition_1..3 at the start configuration
    controller: str             #: "rolling (eq. 22-23)" or why it was refused
    held: bool
    tracking_error_mm: float    #: max |object centre - desired| over the run (both, xz)
    final_error_mm: float
    lift_mm: float
    rolling_slip_mm: float      #: relative sliding at the A-B contact, integrated
    relative_roll_deg: float    #: how far A rolled on B (its angle about B's centre)
    rebuilds: int
    rejected_calls: int
    duration: float
    t: np.ndarray = dataclasses.field(repr=False, default=None)
    error_mm: np.ndarray = dataclasses.field(repr=False, default=None)   # (n, 2): A, B
    lift_d_mm: np.ndarray = dataclasses.field(repr=False, default=None)
    lift_mm_t: np.ndarray = dataclasses.field(repr=False, default=None)  # (n, 2)
    real_time_factor: float = float("nan")
    peak_contact_n: float = 0.0
    plant: str = "torque"
    #: The "tendon" plant's GraspController: ticks whose torques hit T_max, safe ticks and
    #: rejected inputs; the share of ticks with an A-B contact in the recording's per-tick
    #: truth (object_contact_count). 0 / NaN on the "torque" plant.
    tendon_clipped_ticks: int = 0
    controller_safe_ticks: int = 0
    controller_rejected_inputs: int = 0
    ab_contact_ticks: float = float("nan")

    @property
    def missed(self) -> list[str]:
        m = []
        if not self.held:
            m.append("held (each finger on its cylinder, the cylinders touching, none fallen)")
        if not self.tracking_error_mm <= MAX_TRACKING_MM:
            m.append(f"tracking_error_mm <= {MAX_TRACKING_MM:g} (got {self.tracking_error_mm:.2f})")
        return m

    @property
    def ok(self) -> bool:
        return not self.missed

    def lines(self) -> list[str]:
        c = self.conditions
        return [
            f"two-objects ({self.layout}): {'HELD' if self.held else 'NOT HELD'}, lift "
            f"{self.lift_mm:.1f} mm and back, tracking error max {self.tracking_error_mm:.2f} mm, "
            f"final {self.final_error_mm:.2f} mm ({self.duration:.2f} s)",
            f"  grasp at the start: I_M = {c['I_M']}, I_I = {c['I_I']}, I_IO = {c['I_IO']}; "
            f"Condition 1 {c['condition_1']}, 2 {c['condition_2']}, 3 {c['condition_3']}",
            f"  controller: {self.controller}; {self.rebuilds} rebuilds, "
            f"{self.rejected_calls} rejected calls",
            f"  A-B contact: sliding {self.rolling_slip_mm:.2f} mm, A rolled "
            f"{self.relative_roll_deg:.1f} deg about B",
            *([f"  tendon plant (GraspController joint tasks): {self.tendon_clipped_ticks} ticks "
               f"at T_max, {self.controller_safe_ticks} safe ticks; A-B in contact on "
               f"{100 * self.ab_contact_ticks:.0f} % of the ticks (recorded truth)"]
              if self.plant == "tendon" else []),
            *(f"  MISSED: {m}" for m in self.missed),
        ]


class _TorqueHand:
    """The "torque" plant: joint torques straight into pybullet, the held joints on its
    implicit position motors (an explicit PD on a distal link, ~1e-6 kg m^2 about the dip,
    at 1 ms is unstable for any useful damping: measured, the dips swung +-90 mrad per
    tick)."""

    def __init__(self, hand, world, q0):
        import pybullet as p

        self.hand, self.world = hand, world
        self.idx = _flex_index(hand)
        others = np.setdiff1d(np.arange(hand.num_joints), self.idx)
        p.setJointMotorControlArray(
            world.hand_id, [world.joint_ids[j] for j in others], p.POSITION_CONTROL,
            targetPositions=[float(q0[j]) for j in others],
            forces=[float(v) for v in np.asarray(hand.effort_limits())[others]],
            physicsClientId=world.client)

    def tick(self, tau9: np.ndarray) -> None:
        """``tau9``: the torques of the controlled joints (FINGERS x FLEX) beyond their weight
        and damping (N m)."""
        q, qd = self.world.joint_states()
        g = np.asarray(self.hand.gravity(q))
        tau = g.copy()  # the held joints: their weight; the motors hold them
        tau[self.idx] = tau9 + g[self.idx] - DAMPING * qd[self.idx]
        self.world.set_joint_torques(tau)
        self.world.step()

    def close(self) -> None:
        self.world.close()


class _TendonHand:
    """The "tendon" plant (dexhand.sim.Simulation, cylinder A the loop object, B an extra
    object whose truth the recording keeps too): the real-time controller runs every tick, a
    dexhand.GraspController in HYBRID with every finger on a joint task (seed 001's P/T
    joints, control/joint_task_law.hpp): the FLEX joints of the thumb, index and middle at
    the rolling controller's torques (plus their weight and C qd, less the damping), the
    dips and the ring held in position (joint_hold_kp, _kd on the measured q: the gains of
    the envelop's tendon plant), through the tendons (allocation, joint-limit push, rate and
    tendon limits), the actuators' lag, the tendon friction and the noisy sensors."""

    def __init__(self, hand, sim, q0, object_urdf: str):
        from .envelop import joint_task_config

        self.hand, self.sim, self.world = hand, sim, sim.world
        self.q0 = np.asarray(q0, dtype=float)
        self.ctrl = dexhand.GraspController(hand, joint_task_config(sim, object_urdf, DAMPING))
        self.ctrl.set_mode(dexhand.Mode.HYBRID)
        self.clipped = 0
        for f in hand.fingers:
            o = 4 * hand.finger_index(f)
            self.ctrl.set_finger_joint_task(f, position=self.q0[o:o + 4])

    def tick(self, tau9: np.ndarray) -> None:
        for i, f in enumerate(FINGERS):
            o = 4 * self.hand.finger_index(f)
            # FLEX = (abd, mcp, pip) torque-controlled, the dip held.
            self.ctrl.set_finger_joint_task(f, selection=(0.0, 0.0, 0.0, 1.0),
                                            position=self.q0[o:o + 4],
                                            torque=(*tau9[3 * i:3 * i + 3], 0.0))
        sim = self.sim
        hs, os_ = sim.observe()
        cmd = self.ctrl.step(hs, os_, sim.time)
        status = self.ctrl.status()
        self.clipped += bool(status.allocation_saturated)
        sim.record_status(status)
        sim.step(cmd)

    def close(self) -> None:
        self.sim.close()


PLANTS = ("torque", "tendon")


def run_two_objects(layout: str = "cradle", lift: float = 0.005, period: float = 1.0,
                    seed: int = 0, friction: float = FRICTION,
                    plot: str | Path | None = None, plant: str = "torque",
                    actuators=None) -> TwoObjectsResult:
    """Run the two-cylinder task (module docstring). ``lift`` (m): how far up and back;
    ``period`` (s) of the out-and-back; ``seed`` > 0 moves the whole set-up (both
    cylinders and the fingers' contacts) by up to +-2 mm in x and z (seed 0: nominal).
    ``plant``: "torque" (joint torques straight into pybullet, the held joints on its
    position motors) or "tendon" (the GraspController's joint tasks through the tendons,
    actuators and sensors of dexhand.sim.Simulation; _TendonHand). ``actuators``: the
    tendon plant's dexhand.sim.ActuatorParams (None: the defaults).

    Measured on the tendon plant (cradle, seed 0): held, tracking error max 4.08 mm (target
    MAX_TRACKING_MM), final 1.40 mm; with the tendon friction off (friction_offset =
    friction_coefficient = 0) 0.99 / 0.18 mm, with the actuators' lag off alone 4.05 / 1.28
    mm, with the command shaper's joint-limit push and rate limit off 4.08 / 2.05 mm: the
    tendons sticking in their sheaths is what bounds it (the cylinders weigh 19 g: the
    torques that move them are of the order of the friction)."""
    from dexhand.sim import Simulation, World
    from dexhand.sim.world import quat_to_matrix

    if layout not in LAYOUTS:
        raise ValueError(f"run_two_objects: layout must be one of {', '.join(LAYOUTS)}, got "
                         f"{layout!r}")
    for name, v in (("lift", lift), ("period", period), ("friction", friction)):
        if not (isinstance(v, (int, float)) and math.isfinite(v) and v >= 0):
            raise ValueError(f"run_two_objects: {name} must be a finite number >= 0, got {v!r}")
    if not (period > 0 and friction > 0):
        raise ValueError("run_two_objects: period and friction must be > 0")
    if int(seed) != seed or seed < 0:
        raise ValueError(f"run_two_objects: seed must be a non-negative integer, got {seed!r}")
    if plant not in PLANTS:
        raise ValueError(f"run_two_objects: plant must be one of {PLANTS}, got {plant!r}")
    shift = np.zeros(3)
    if seed > 0:
        rng = np.random.default_rng(seed)
        shift = np.array([rng.uniform(-2e-3, 2e-3), 0.0, rng.uniform(-2e-3, 2e-3)])
    hand = dexhand.utah_mit_hand()
    q0 = _posture(hand, layout, shift)
    qx = np.array([math.sin(math.pi / 4), 0.0, 0.0, math.cos(math.pi / 4)])  # z -> -y
    R0 = quat_to_matrix(qx)
    qx_wxyz = np.r_[qx[3], qx[:3]]
    wall = time.perf_counter()
    with tempfile.NamedTemporaryFile("w", suffix=".urdf", delete=False) as f:
        f.write(_cylinder_urdf(friction))
    try:
        if plant == "tendon":
            sim = Simulation(f.name, seed=int(seed), grasp=False, object_position=CENTER_A + shift,
                             object_quaternion=qx_wxyz, q0=q0, hand=hand, actuators=actuators,
                             extra_objects=[(f.name, CENTER_B + shift, qx_wxyz)])
            bodies = [sim.object_id, *sim.extra_object_ids]
            try:
                driver = _TendonHand(hand, sim, q0, f.name)
            except Exception:
                sim.close()
                raise
            world = sim.world
        else:
            world = World(hand, pybullet_capi=False)
            world.set_joint_positions(q0)
            bodies = [world.add_object(f.name, c + shift, qx) for c in (CENTER_A, CENTER_B)]
            driver = _TorqueHand(hand, world, q0)
    finally:
        os.unlink(f.name)
    try:
        names = link_names(world)
        mu_hand, mu_obj = friction * 1.0, friction * friction
        # A first step so that pybullet has the contacts (the tips are 0.2 mm inside).
        driver.tick(np.zeros(9))
        model, _ = build_grasp(world, hand, bodies, names, mu_hand, mu_obj)
        conditions = conditions_of(model.grasp)
        controller = ("rolling (eq. 22-23)" if model.controller is not None
                      else f"refused ({model.reason}); a plain squeeze instead")
        p0 = np.concatenate([_planar_state(world, b, R0)[0] for b in bodies])
        up = np.array([0.0, 1.0, 0.0, 0.0, 1.0, 0.0])
        n = int(round((2 * SETTLE_S + period) / world.dt))
        err = np.zeros((n, 2))
        lifts = np.zeros((n, 2))
        lift_d = np.zeros(n)
        tau6 = np.zeros(6)
        rebuilds, rejected, slip, lost, peak = 0, 0, 0.0, False, 0.0
        kp_w, kv_w = OMEGA ** 2, 2 * OMEGA
        ab0 = None
        for k in range(n):
            t = k * world.dt
            u, du, ddu = there_and_back(t - SETTLE_S, period, 1)
            pd, vd, ad = p0 + lift * u * up, lift * du * up, lift * ddu * up
            states = [_planar_state(world, b, R0) for b in bodies]
            pos = np.concatenate([s[0] for s in states])
            vel = np.concatenate([s[1] for s in states])
            if k % REBUILD_TICKS == 0 and not lost:
                try:
                    model, JF = build_grasp(world, hand, bodies, names, mu_hand, mu_obj)
                    rebuilds += 1
                except RuntimeError:
                    lost = True
                if model.controller is not None:
                    ctl = model.controller
                    Bm = np.asarray(ctl.motion_basis)
                    Nm = np.asarray(ctl.internal_basis)
                    im = Bm.shape[1]
                    kp, kv = np.full(im, kp_w), np.full(im, kv_w)
                    wg = np.tile([0.0, -9.81 * MASS, 0.0], 2)
                    h = -Bm.T @ wg
                    fsq = model.finger_rows * np.repeat(SQUEEZE, 2)
                    kint = Nm.T @ fsq
            if model.controller is not None and not lost:
                e, ed = Bm.T @ (pos - pd), Bm.T @ (vel - vd)
                if not ctl.torque_into(e, ed, Bm.T @ ad, kp, kv, kint, h, tau6):
                    rejected += 1
            elif not lost:  # the plain squeeze: J_F^T of the squeeze and the weight shares
                # the squeeze, and each cylinder's weight carried by its finger (upward)
                lift_w = np.array([0.0, 9.81 * MASS, 0.0, 9.81 * MASS])
                tau6 = JF.T @ (model.finger_rows * np.repeat(SQUEEZE, 2) + lift_w)
            else:
                tau6[:] = 0.0
            # The pair's force is shared: the index and the middle (mirror images about
            # B's mid-plane) each take half of the index-column torques.
            driver.tick(np.concatenate([tau6[0:3], 0.5 * tau6[3:6], 0.5 * tau6[3:6]]))
            err[k] = 1e3 * np.array([np.hypot(*(pos[0:2] - pd[0:2])),
                                     np.hypot(*(pos[3:5] - pd[3:5]))])
            lifts[k] = 1e3 * (pos[[1, 4]] - p0[[1, 4]])
            lift_d[k] = 1e3 * lift * u
            # Sliding at the A-B contact: the two material points' relative tangential speed.
            cA, cB = pos[0:2], pos[3:5]
            d = (cB - cA) / max(np.linalg.norm(cB - cA), 1e-9)
            tdir = np.array([-d[1], d[0]])
            vA = vel[0:2] + vel[2] * np.array([-d[1], d[0]]) * RADIUS
            vB = vel[3:5] + vel[5] * np.array([d[1], -d[0]]) * RADIUS
            slip += abs(float((vA - vB) @ tdir)) * world.dt
            roll = math.degrees(math.atan2(d[1], d[0]))
            ab0 = roll if ab0 is None else ab0
        final_contacts = {
            f: any(lc.link.startswith(f + "_")
                   for lc in hand_contacts(world, bodies[0 if f == "thumb" else 1], names))
            for f in FINGERS}
        touching = bool(body_contacts(world, *bodies))
        for b in bodies:
            peak = max([peak] + [lc.normal_force for lc in hand_contacts(world, b, names)])
        wall = time.perf_counter() - wall
        extra = {}
        if plant == "tendon":
            st = driver.ctrl.status()
            rec = driver.sim.recording()
            extra = dict(tendon_clipped_ticks=int(driver.clipped),
                         controller_safe_ticks=int(st.safe_ticks),
                         controller_rejected_inputs=int(st.rejected_inputs),
                         # from the first step on (tick 0 reads the set-up before pybullet
                         # has made any contact)
                         ab_contact_ticks=float(np.mean(rec.object_contact_count[1:, 0] > 0)))
    finally:
        driver.close()
    fallen = bool(np.abs(lifts[-1]).max() > 20.0)
    held = bool(all(final_contacts.values()) and touching and not fallen and not lost)
    settled = int(round(SETTLE_S / 1e-3 / 2))  # the controller's own first 150 ms left out
    result = TwoObjectsResult(
        layout=layout, seed=int(seed), conditions=conditions, controller=controller, held=held,
        tracking_error_mm=float(err[settled:].max()), final_error_mm=float(err[-1].max()),
        lift_mm=1e3 * lift, rolling_slip_mm=1e3 * slip,
        relative_roll_deg=float(roll - ab0), rebuilds=rebuilds, rejected_calls=rejected,
        duration=n * 1e-3, t=np.arange(n) * 1e-3, error_mm=err, lift_d_mm=lift_d,
        lift_mm_t=lifts, real_time_factor=float(n * 1e-3 / wall), peak_contact_n=float(peak),
        plant=plant, **extra)
    if plot is not None:
        plot_two_objects(result, Path(plot))
    return result


def plot_two_objects(result: TwoObjectsResult, path: Path) -> Path:
    """Desired and simulated lift of both cylinders, and their tracking errors."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    ax[0].plot(result.t, result.lift_d_mm, "k--", label="desired")
    ax[0].plot(result.t, result.lift_mm_t[:, 0], label="A (thumb side)")
    ax[0].plot(result.t, result.lift_mm_t[:, 1], label="B (finger side)")
    ax[0].set_ylabel("lift, palm z (mm)")
    ax[0].legend(fontsize=8)
    ax[1].plot(result.t, result.error_mm[:, 0], label="A")
    ax[1].plot(result.t, result.error_mm[:, 1], label="B")
    ax[1].axhline(MAX_TRACKING_MM, color="k", ls=":", lw=1, label="target")
    ax[1].set_ylabel("|centre - desired| (mm)")
    ax[1].set_xlabel("time (s)")
    ax[1].legend(fontsize=8)
    c = result.conditions
    for x in ax:
        x.grid(alpha=0.3)
    fig.suptitle(f"two-objects ({result.layout}): {'held' if result.held else 'not held'}; "
                 f"I_M {c['I_M']}, I_I {c['I_I']}, C1 {c['condition_1']}, C2 {c['condition_2']}, "
                 f"C3 {c['condition_3']}", fontsize=10)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path


def two_objects_summary(result: TwoObjectsResult) -> dict:
    """The run as a JSON-able dict of flat values (a sweep's table row): registry.COMMON_KEYS
    (on the "torque" plant no GraspController: its counters 0, its step() timing NaN; on the
    "tendon" plant its safe ticks, saturated ticks and rejected inputs), condition_1..3, I_M,
    I_I, I_IO and the tracking numbers. `dexhand run two-objects --json` adds
    ``conditions``, the three booleans as a list."""
    c = result.conditions
    d = controller_free_summary("two-objects", f"2 cylinders r={RADIUS * 1e3:g} mm",
                                result.seed, result.held, result.ok, math.nan,
                                result.peak_contact_n, result.real_time_factor,
                                rejected_inputs=result.rejected_calls)
    if result.plant == "tendon":
        d.update(tendon_saturated_ticks=result.tendon_clipped_ticks,
                 safe_ticks=result.controller_safe_ticks,
                 rejected_inputs=result.controller_rejected_inputs + result.rejected_calls)
    d.update(plant=result.plant, ab_contact_ticks=result.ab_contact_ticks)
    d.update(layout=result.layout, condition_1=c["condition_1"],
             condition_2=c["condition_2"], condition_3=c["condition_3"], I_M=c["I_M"],
             I_I=c["I_I"], I_IO=c["I_IO"],
             condition_3_reason=c["condition_3_reason"], controller=result.controller,
             tracking_error_mm=result.tracking_error_mm, final_error_mm=result.final_error_mm,
             lift_mm=result.lift_mm, rolling_slip_mm=result.rolling_slip_mm,
             relative_roll_deg=result.relative_roll_deg, rebuilds=result.rebuilds,
             duration=result.duration, missed="; ".join(result.missed))
    return d


def run_two_objects_summary(layout: str = "cradle", lift: float = 0.005, period: float = 1.0,
                            seed: int = 0, friction: float = FRICTION,
                            plant: str = "torque") -> dict:
    """run_two_objects with these parameters (no plot), as two_objects_summary's dict."""
    return two_objects_summary(run_two_objects(layout=layout, lift=lift, period=period,
                                               seed=seed, friction=friction, plant=plant))


register_task(TaskSpec("two-objects", run_two_objects_summary, (
    TaskParam("layout", "cradle", str, "--layout", "cradle (table 1 (a)) or collinear ((b))"),
    TaskParam("lift", 0.005, float, "--lift", "m, up and back"),
    TaskParam("period", 1.0, float, "--period", "s of the out-and-back"),
    TaskParam("seed", 0, int, "--seed", "start offset of the cylinders (0: nominal)"),
    TaskParam("friction", FRICTION, float, "--friction", "each cylinder's lateral friction"),
    TaskParam("plant", "torque", str, "--plant", "torque (joint torques into pybullet) or tendon"),
), doc="two cylinders rolling on each other in one hand, seed 002's controller"))


def add_two_objects_arguments(p) -> None:
    """`dexhand run two-objects` options."""
    p.add_argument("--layout", choices=tuple(LAYOUTS), default="cradle",
                   help="cradle: table 1 (a), fingers below the line of centres (default); "
                        "collinear: table 1 (b), Condition 1 fails")
    p.add_argument("--lift", type=float, default=0.005,
                   help="m, up (palm +z) and back (default 0.005)")
    p.add_argument("--period", type=float, default=1.0, help="s of the out-and-back (default 1)")
    p.add_argument("--seed", type=int, default=0,
                   help="moves the set-up by up to 2 mm in x and z (default 0: nominal)")
    p.add_argument("--friction", type=float, default=FRICTION,
                   help=f"each cylinder's lateral friction (default {FRICTION}: mu 0.8 with the "
                        f"hand, 0.64 between them)")
    p.add_argument("--plant", default="torque", metavar="|".join(PLANTS),
                   help="torque: joint torques straight into pybullet (default); tendon: the "
                        "GraspController's joint tasks through the tendons, actuators and sensors")
    p.add_argument("--plot", default="out/two-objects.png",
                   help="PNG to write (default out/two-objects.png; '' for none)")
    p.add_argument("--json", default="", metavar="FILE", help="write the summary as JSON")


def cli_two_objects(args) -> int:
    from . import task_cli

    lift = task_cli.number(args, "--lift")
    if lift > 0.02:
        raise task_cli.ArgumentError(f"--lift {lift} m: the fingers reach about 20 mm from "
                                     f"this grasp")
    period = task_cli.number(args, "--period", positive=True)
    friction = task_cli.number(args, "--friction", positive=True)
    if args.seed < 0:
        raise task_cli.ArgumentError(f"--seed must be a non-negative integer, got {args.seed}")
    if args.plant not in PLANTS:
        raise task_cli.ArgumentError(f"--plant must be one of {', '.join(PLANTS)}, got {args.plant!r}")
    plot = task_cli.output_path(args, "--plot")
    out = task_cli.output_path(args, "--json")
    print(f"dexhand run two-objects: {args.layout}, two cylinders r = {RADIUS * 1e3:g} mm, lift "
          f"{lift * 1e3:g} mm and back in {period:g} s", flush=True)
    result = run_two_objects(layout=args.layout, lift=lift, period=period, seed=args.seed,
                             friction=friction, plot=plot, plant=args.plant)
    print("\n".join(result.lines()))
    if plot:
        print(f"  plot: {plot}")
    if out:
        import json

        out.parent.mkdir(parents=True, exist_ok=True)
        d = two_objects_summary(result)
        d["conditions"] = [d["condition_1"], d["condition_2"], d["condition_3"]]
        out.write_text(json.dumps(d, indent=2) + "\n")
        print(f"  summary: {out}")
    return 0 if result.ok else 1
