"""The pybullet world: the Utah-MIT hand on a fixed (movable) wrist, objects, a table or wall.

Frames. pybullet works in the world frame; dexhand's controller works in the palm frame
(urdf/README.md: +x toward the fingers, +z out of the palm face). The wrist pose is the
pose of the palm frame in the world. The default wrist pose is the identity, so by
default the palm faces up (world +z) and gravity is (0, 0, -9.81) in both frames.

Quaternions: pybullet's are (x, y, z, w); dexhand's (ObjectState, recordings) are
(w, x, y, z). The helpers ``xyzw_to_wxyz`` / ``wxyz_to_xyzw`` convert; everything in
this module that takes or returns an orientation uses pybullet's (x, y, z, w) and says so.

Joint actuation (issue 5): the default velocity motors of every revolute joint are
disabled (force 0); joint torques are applied with TORQUE_CONTROL every physics step.
Tendon friction is either part of those torques (the explicit elasto-plastic model of
actuators.py, the default) or, with ActuatorParams(friction_model="implicit"), a
velocity motor per joint with target velocity 0 whose maximum force is the friction
torque (set_joint_friction: Bullet solves it as a constraint, so it sticks exactly, at
about twice the cost of a step).
"""

from __future__ import annotations

import math
import os
import tempfile
import warnings
from pathlib import Path

import numpy as np
import pybullet as p

import dexhand
from dexhand.sim.urdf_merge import merge_fixed_leaf_links

#: Bundled objects (urdf/objects/<name>.urdf).
BUNDLED_OBJECTS = ("block", "cassette", "card", "soda_can", "sphere", "pen")

#: Contact groups of the hand: the four fingers, then the palm.
CONTACT_GROUPS = ("thumb", "index", "middle", "ring", "palm")

# Collision filter groups (bits). The hand's links never collide with each other (pybullet
# does not self-collide a multibody by default), but its broadphase still paired every
# overlapping link pair and rejected them one by one in the filter plugin, every step;
# with groups and masks the pairs are never made (8 us of a 150 us step, same results).
_HAND, _OBJECT, _ENVIRONMENT = 1, 2, 4


def xyzw_to_wxyz(q) -> np.ndarray:
    q = np.asarray(q, dtype=float)
    return np.array([q[3], q[0], q[1], q[2]])


def wxyz_to_xyzw(q) -> np.ndarray:
    q = np.asarray(q, dtype=float)
    return np.array([q[1], q[2], q[3], q[0]])


def quat_to_matrix(q_xyzw) -> np.ndarray:
    """Rotation matrices (..., 3, 3) of pybullet (x, y, z, w) quaternions (..., 4), of any norm."""
    x, y, z, w = np.moveaxis(np.asarray(q_xyzw, dtype=float), -1, 0)
    n = x * x + y * y + z * z + w * w
    s = 2.0 / n
    return np.stack([
        np.stack([1 - s * (y * y + z * z), s * (x * y - z * w), s * (x * z + y * w)], axis=-1),
        np.stack([s * (x * y + z * w), 1 - s * (x * x + z * z), s * (y * z - x * w)], axis=-1),
        np.stack([s * (x * z - y * w), s * (y * z + x * w), 1 - s * (x * x + y * y)], axis=-1),
    ], axis=-2)


def resolve_object_urdf(obj: str | os.PathLike) -> Path:
    """A bundled object's name ('block', ...) or a path to a .urdf file -> its path.

    Raises ValueError naming the object and the bundled choices when it is neither.
    """
    text = str(obj)
    if text in BUNDLED_OBJECTS:
        return dexhand.data_path("objects", f"{text}.urdf")
    path = Path(text)
    if path.suffix == ".urdf":
        if not path.is_file():
            raise FileNotFoundError(f"object URDF {path} does not exist")
        return path
    raise ValueError(f"unknown object {text!r}: expected one of {', '.join(BUNDLED_OBJECTS)} "
                     f"or a path to a .urdf file")


#: Bullet's own rule for a box's margin (btConvexInternalShape::setSafeMargin): at most this
#: share of the smallest half extent.
SAFE_MARGIN_SHARE = 0.1


def thin_box_margin(client: int, body: int) -> float | None:
    """Give a box thinner than twice its collision margin Bullet's safe margin
    (SAFE_MARGIN_SHARE x its smallest half extent); returns the new margin (m), or None
    when the body's base is not such a box (nothing changed).

    Why (issue 14, the card): pybullet's URDF importer sets every shape's margin to 1 mm;
    btBoxShape keeps its outer size by shrinking its core box by the margin, so a box
    with a half extent under 1 mm gets a negative core. For the card (0.76 mm thick, half
    0.38 mm) Bullet's sphere-box contact then finds one face at its place and the other
    0.62 mm outside it with a normal skewed by up to 0.024 rad (measured with
    getClosestPoints; test_sim_world checks it): the thumb, on that face, held the card
    with its tip 0.6 mm clear of the surface, and the card tilted 1.8 deg between the
    fingers. A box 2 mm thick or more (every other bundled object) keeps Bullet's 1 mm.
    """
    shapes = p.getCollisionShapeData(body, -1, physicsClientId=client)
    if len(shapes) != 1 or shapes[0][2] != p.GEOM_BOX:
        return None
    half = 0.5 * min(float(v) for v in shapes[0][3])
    margin = float(p.getDynamicsInfo(body, -1, physicsClientId=client)[11])
    if half >= margin:
        return None
    new = SAFE_MARGIN_SHARE * half
    p.changeDynamics(body, -1, collisionMargin=new, physicsClientId=client)
    return new


def load_urdf(client: int, path: Path, what: str, *, source: Path | None = None, **kwargs) -> int:
    """pybullet.loadURDF with an error that names the file (pybullet's says only
    'Cannot load URDF file.'); `source`: the file `path` was derived from, for the error."""
    try:
        return p.loadURDF(str(path), physicsClientId=client, **kwargs)
    except p.error as e:
        raise RuntimeError(f"pybullet could not load the {what} URDF {source or path}: {e} "
                           f"(check that the file is well-formed URDF with an <inertial> "
                           f"on every link)") from None


class World:
    """A pybullet physics client with the hand loaded on a fixed base.

    Parameters
    ----------
    hand : dexhand.HandModel whose URDF is loaded (its joint order is used throughout).
    dt : physics time step (s); one call of ``step()`` advances dt.
    substeps : physics steps per ``step()`` (each dt / substeps long); torques and
        external forces are re-applied on every one.
    gui : open the pybullet GUI; falls back to DIRECT (with a message) without a display.
    gravity : world gravity (m/s^2).
    wrist_position, wrist_orientation : pose of the palm frame in the world (m;
        quaternion x, y, z, w).
    solver_iterations : Bullet's constraint-solver iterations (pybullet's default 50).
    pybullet_capi : make the per-tick queries and torque commands of the loop through
        pybullet's C API on the client pybullet hands the simulator's plugin
        (dexhand.sim.PybulletPhysics, pybullet_plugin.py: the same commands to the same server,
        without the Python API's tuples; ~30 us a tick less). It is checked against the
        Python API (contacts included) and left off, with a FastPathWarning saying why, if
        this pybullet does not allow it; off in GUI mode. False: the Python API only.
    """

    def __init__(self, hand: dexhand.HandModel, *, dt: float = 1e-3, substeps: int = 1,
                 gui: bool = False, gravity=(0.0, 0.0, -9.81), wrist_position=(0.0, 0.0, 0.0),
                 wrist_orientation=(0.0, 0.0, 0.0, 1.0), solver_iterations: int = 50,
                 pybullet_capi: bool = True, driven_wrist: bool = False):
        if not (dt > 0 and np.isfinite(dt)):
            raise ValueError(f"World: dt must be a positive number of seconds, got {dt!r}")
        if int(substeps) != substeps or substeps < 1:
            raise ValueError(f"World: substeps must be an integer >= 1, got {substeps!r}")
        self.hand = hand
        self.dt = float(dt)
        self.substeps = int(substeps)
        self.gui = False
        #: The hand's base is free and held by a fixed constraint to the world that
        #: set_wrist_pose moves (see set_wrist_pose); False: a fixed base (teleported).
        self.driven_wrist = bool(driven_wrist)
        self._wrist_constraint = None
        mode = p.DIRECT
        if gui:
            if os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"):
                mode, self.gui = p.GUI, True
            else:
                print("dexhand.sim: no display ($DISPLAY unset): running pybullet DIRECT")
        self.client = p.connect(mode)
        if self.client < 0:
            raise RuntimeError("pybullet: could not connect a physics client")
        try:
            self._setup(hand, gravity, wrist_position, wrist_orientation, solver_iterations)
            #: dexhand.sim.PybulletPhysics on this client's server, or None (the Python API).
            self.capi = self._open_capi() if pybullet_capi else None
        except Exception:
            self.close()
            raise

    def _setup(self, hand, gravity, wrist_position, wrist_orientation, solver_iterations) -> None:
        c = self.client
        p.resetSimulation(physicsClientId=c)
        p.setPhysicsEngineParameter(fixedTimeStep=self.dt / self.substeps, numSubSteps=0,
                                    numSolverIterations=int(solver_iterations),
                                    deterministicOverlappingPairs=1, physicsClientId=c)
        p.setGravity(*[float(v) for v in gravity], physicsClientId=c)
        self.gravity_world = np.asarray(gravity, dtype=float)

        # The fingertip links hang on fixed joints: pybullet gets them merged into their
        # distal links (urdf_merge.py: the same rigid bodies, 14 us less per step).
        urdf = Path(hand.urdf_path)
        text, merged = merge_fixed_leaf_links(urdf)
        with tempfile.NamedTemporaryFile("w", suffix=".urdf", delete=False) as tmp:
            tmp.write(text)
        try:
            self.hand_id = load_urdf(c, Path(tmp.name), "hand", source=urdf,
                                     useFixedBase=not self.driven_wrist,
                                     flags=p.URDF_USE_INERTIA_FROM_FILE)
        finally:
            os.unlink(tmp.name)
        tips = {m.name: m for m in merged}
        missing = [f for f in hand.fingers if f"{f}_tip" not in tips]
        if missing:
            raise RuntimeError(f"hand URDF {urdf}: no fixed joint carries the fingertip link "
                               f"of {missing} ('<finger>_tip')")
        n = p.getNumJoints(self.hand_id, physicsClientId=c)
        by_name, link_of = {}, {}
        for i in range(n):
            info = p.getJointInfo(self.hand_id, i, physicsClientId=c)
            by_name[info[1].decode()] = i
            link_of[info[12].decode()] = i
        missing = [j for j in hand.joint_names if j not in by_name]
        if missing:
            raise RuntimeError(f"hand URDF {hand.urdf_path}: pybullet finds no joints {missing}")
        #: pybullet joint index of each model joint (model order).
        self.joint_ids = [by_name[j] for j in hand.joint_names]
        infos = [p.getJointInfo(self.hand_id, j, physicsClientId=c) for j in self.joint_ids]
        self._q_index = [info[3] for info in infos]
        self._u_index = [info[4] for info in infos]
        #: pybullet link index of the link carrying each fingertip (model finger order),
        #: and the tip sphere's centre in that link's frame.
        self.tip_links = [link_of[tips[f"{f}_tip"].parent] for f in hand.fingers]
        self.tip_offsets = [tips[f"{f}_tip"].transform[:3, 3] for f in hand.fingers]
        #: Contact group (CONTACT_GROUPS index) of every link index >= 0: its finger, or 4
        #: for the palm's own links; the base (link -1) is the palm.
        self.contact_group_of_link = [4] * n
        for name, i in link_of.items():
            finger = name.split("_")[0]
            self.contact_group_of_link[i] = hand.fingers.index(finger) if finger in hand.fingers else 4
        # The base (palm) inertial frame: pybullet's base pose is that of the COM frame.
        dyn = p.getDynamicsInfo(self.hand_id, -1, physicsClientId=c)
        self._palm_inertial = (tuple(dyn[3]), tuple(dyn[4]))
        # Default velocity motors off; the friction motors take their place (force 0 now).
        p.setJointMotorControlArray(self.hand_id, self.joint_ids, p.VELOCITY_CONTROL,
                                    targetVelocities=[0.0] * len(self.joint_ids),
                                    forces=[0.0] * len(self.joint_ids), physicsClientId=c)
        for j in self.joint_ids:
            p.changeDynamics(self.hand_id, j, linearDamping=0.0, angularDamping=0.0,
                             jointDamping=0.0, physicsClientId=c)
        for link in range(-1, n):
            p.setCollisionFilterGroupMask(self.hand_id, link, _HAND, _OBJECT | _ENVIRONMENT,
                                          physicsClientId=c)
        self.set_wrist_pose(wrist_position, wrist_orientation)
        if self.driven_wrist:
            self._drive_wrist()
        self.objects: dict[int, str] = {}
        self._torque_list = [0.0] * len(self.joint_ids)
        self._zeros = [0.0] * len(self.joint_ids)
        self._friction = np.zeros(len(self.joint_ids))
        self._forces: list[tuple[int, np.ndarray, np.ndarray]] = []

    def _open_capi(self):
        # The simulator's plugin (pybullet_plugin.py): pybullet hands it a client on the same
        # server. Not in GUI mode, whose server runs beside the GUI's own thread.
        if self.gui:
            return None
        from .pybullet_plugin import FastPathWarning, open_checked

        capi = open_checked(self.client)
        if capi is None:
            return None
        capi.set_bodies(self.hand_id, self._q_index, self._u_index, -1)
        st = p.getJointStates(self.hand_id, self.joint_ids, physicsClientId=self.client)
        q, qd = capi.joint_states()
        if not (np.array_equal(q, [s[0] for s in st]) and np.array_equal(qd, [s[1] for s in st])):
            warnings.warn("dexhand.sim: pybullet's plugin client reads other joint states than its "
                          "Python API; using the Python API", FastPathWarning, stacklevel=3)
            return None
        return capi

    def set_loop_object(self, body: int | None) -> None:
        """The object whose state and contacts the loop reads each tick (None: none)."""
        if self.capi is None:
            return
        body = -1 if body is None else int(body)
        self.capi.set_bodies(self.hand_id, self._q_index, self._u_index, body)
        if body >= 0:
            mine = np.concatenate(self.capi.base_state(body))
            theirs = np.concatenate(self.body_pose(body) + self.body_velocity(body))
            if not np.array_equal(mine, theirs):
                from .pybullet_plugin import FastPathWarning

                warnings.warn("dexhand.sim: pybullet's plugin client reads another object state "
                              "than its Python API; using the Python API", FastPathWarning,
                              stacklevel=2)
                self.capi = None

    # ---------------------------------------------------------------- lifecycle
    def close(self) -> None:
        self.capi = None  # it holds the client's handle, which disconnect frees
        if self.client >= 0:
            try:
                p.disconnect(physicsClientId=self.client)
            except p.error:
                pass
            self.client = -1

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    # ---------------------------------------------------------------- the wrist
    #: The driven wrist's constraint: the most force (N) and, Bullet using one limit for
    #: every row, torque (N m) it may apply in a physics step. The hand weighs 0.5 kg and the
    #: turns of seed 000 ask well under 1 N more; the bound only keeps a blunder finite.
    WRIST_MAX_FORCE_N = 1000.0

    def set_wrist_pose(self, position, orientation_xyzw=(0.0, 0.0, 0.0, 1.0)) -> None:
        """Place the palm frame at `position` (m) with `orientation_xyzw` in the world.

        A fixed base (the default) is teleported: it moves without a velocity, so a held
        object is dragged at the contacts (call it once, before the run). With
        driven_wrist the pose is the target of the fixed constraint that holds the free
        base (pybullet changeConstraint): Bullet moves the hand there within its step, with
        the velocity and the accelerations that takes, and the fingers and the object feel
        them; wrist_position/orientation/rotation are the pose reached (sync_wrist), the
        target is wrist_target. Set a new target every tick to move the wrist along a path.
        """
        pos = np.asarray(position, dtype=float).reshape(3)
        orn = np.asarray(orientation_xyzw, dtype=float).reshape(4)
        if not (np.all(np.isfinite(pos)) and np.all(np.isfinite(orn)) and np.linalg.norm(orn) > 0.5):
            raise ValueError(f"set_wrist_pose: bad pose position={pos}, orientation={orn}")
        orn = orn / np.linalg.norm(orn)
        if self._wrist_constraint is not None:
            self.wrist_target = (pos, orn)
            com_pos, com_orn = p.multiplyTransforms(pos.tolist(), orn.tolist(), *self._palm_inertial)
            p.changeConstraint(self._wrist_constraint, jointChildPivot=com_pos,
                               jointChildFrameOrientation=com_orn,
                               maxForce=self.WRIST_MAX_FORCE_N, physicsClientId=self.client)
            return
        self.wrist_position = pos
        self.wrist_orientation = orn
        self.wrist_rotation = quat_to_matrix(orn)
        com_pos, com_orn = p.multiplyTransforms(pos.tolist(), orn.tolist(), *self._palm_inertial)
        p.resetBasePositionAndOrientation(self.hand_id, com_pos, com_orn, physicsClientId=self.client)

    def _drive_wrist(self) -> None:
        """Free base: the fixed constraint to the world at the current pose."""
        c, h = self.client, self.hand_id
        # A base left at rest would fall asleep and stop answering its constraint.
        p.changeDynamics(h, -1, linearDamping=0.0, angularDamping=0.0,
                         activationState=p.ACTIVATION_STATE_DISABLE_SLEEPING, physicsClientId=c)
        com_pos, com_orn = p.getBasePositionAndOrientation(h, physicsClientId=c)
        self._wrist_constraint = p.createConstraint(
            h, -1, -1, -1, p.JOINT_FIXED, [0.0, 0.0, 0.0], [0.0, 0.0, 0.0], com_pos,
            childFrameOrientation=com_orn, physicsClientId=c)
        p.changeConstraint(self._wrist_constraint, maxForce=self.WRIST_MAX_FORCE_N,
                           physicsClientId=c)
        self.wrist_target = (self.wrist_position.copy(), self.wrist_orientation.copy())
        self._palm_from_com = p.invertTransform(*self._palm_inertial)

    def sync_wrist(self):
        """Driven wrist: read the pose the base reached into wrist_position, _orientation and
        _rotation; returns the palm frame's twist (linear velocity of its origin, m/s, and
        angular velocity, rad/s; world frame). A fixed base: zeros."""
        if self._wrist_constraint is None:
            return np.zeros(3), np.zeros(3)
        c, h = self.client, self.hand_id
        if self.capi is not None:  # one actual-state request instead of two
            com_pos, com_orn, v, w = self.capi.base_state(h)
            com_pos, com_orn = com_pos.tolist(), com_orn.tolist()
        else:
            com_pos, com_orn = p.getBasePositionAndOrientation(h, physicsClientId=c)
            v, w = p.getBaseVelocity(h, physicsClientId=c)
        pos, orn = p.multiplyTransforms(com_pos, com_orn, *self._palm_from_com)
        # Per tick: scalar arithmetic and pybullet's matrix (quat_to_matrix and np.cross on
        # single vectors cost ~50 and ~20 us here).
        n = math.sqrt(orn[0] * orn[0] + orn[1] * orn[1] + orn[2] * orn[2] + orn[3] * orn[3])
        orn = [x / n for x in orn]
        self.wrist_position = np.array(pos, dtype=float)
        self.wrist_orientation = np.array(orn, dtype=float)
        self.wrist_rotation = np.array(p.getMatrixFromQuaternion(orn), dtype=float).reshape(3, 3)
        rx, ry, rz = pos[0] - com_pos[0], pos[1] - com_pos[1], pos[2] - com_pos[2]
        wx, wy, wz = (float(x) for x in w)
        lin = np.array([v[0] + wy * rz - wz * ry, v[1] + wz * rx - wx * rz,
                        v[2] + wx * ry - wy * rx], dtype=float)
        return lin, np.array([wx, wy, wz])

    def set_gravity(self, gravity_world) -> None:
        """World gravity (m/s^2)."""
        g = np.asarray(gravity_world, dtype=float).reshape(3)
        if not np.all(np.isfinite(g)):
            raise ValueError(f"set_gravity: gravity must be finite, got {g}")
        self.gravity_world = g
        p.setGravity(*g.tolist(), physicsClientId=self.client)

    def gravity_in_palm(self) -> np.ndarray:
        """World gravity expressed in the palm frame (for HandModel.set_gravity)."""
        return self.wrist_rotation.T @ self.gravity_world

    def to_palm(self, position_world, orientation_xyzw=None):
        """World -> palm frame: a point, or (point, orientation x, y, z, w)."""
        pos = self.wrist_rotation.T @ (np.asarray(position_world, dtype=float) - self.wrist_position)
        if orientation_xyzw is None:
            return pos
        inv_p, inv_o = p.invertTransform(self.wrist_position.tolist(), self.wrist_orientation.tolist())
        _, orn = p.multiplyTransforms(inv_p, inv_o, [0, 0, 0], list(orientation_xyzw))
        return pos, np.asarray(orn)

    def to_world(self, position_palm, orientation_xyzw=None):
        """Palm -> world frame: a point, or (point, orientation x, y, z, w)."""
        pos = self.wrist_position + self.wrist_rotation @ np.asarray(position_palm, dtype=float)
        if orientation_xyzw is None:
            return pos
        _, orn = p.multiplyTransforms([0, 0, 0], self.wrist_orientation.tolist(), [0, 0, 0],
                                      list(orientation_xyzw))
        return pos, np.asarray(orn)

    # ---------------------------------------------------------------- objects
    def add_object(self, obj: str | os.PathLike, position_palm, orientation_palm_xyzw=(0, 0, 0, 1)) -> int:
        """Load a bundled object (by name) or a .urdf at a pose given in the palm frame.

        Mass, inertia (URDF_USE_INERTIA_FROM_FILE) and the lateral, spinning and rolling
        friction come from the file's <inertial> and <contact> blocks.
        """
        path = resolve_object_urdf(obj)
        pos, orn = self.to_world(position_palm, orientation_palm_xyzw)
        body = load_urdf(self.client, path, "object", basePosition=pos.tolist(),
                         baseOrientation=orn.tolist(), flags=p.URDF_USE_INERTIA_FROM_FILE)
        p.changeDynamics(body, -1, linearDamping=0.0, angularDamping=0.0, physicsClientId=self.client)
        thin_box_margin(self.client, body)
        p.setCollisionFilterGroupMask(body, -1, _OBJECT, _HAND | _OBJECT | _ENVIRONMENT,
                                      physicsClientId=self.client)
        self.objects[body] = str(obj)
        return body

    def set_object_friction(self, body: int, lateral_friction: float) -> None:
        """Set an object's lateral friction (Bullet multiplies it with the hand links' 1.0,
        so it is the effective hand-object mu); used by sweeps over friction."""
        p.changeDynamics(body, -1, lateralFriction=float(lateral_friction),
                         physicsClientId=self.client)

    def set_object_mass(self, body: int, mass: float) -> None:
        """Set an object's mass (kg) in pybullet, its inertia scaled by the same ratio (a
        uniform body of the same shape, denser or lighter); used by sweeps over mass. The
        controller is not told: it keeps the URDF's mass (a payload it does not know)."""
        c = self.client
        info = p.getDynamicsInfo(body, -1, physicsClientId=c)
        m0, inertia = float(info[0]), info[2]
        if not (m0 > 0 and mass > 0):
            raise ValueError(f"set_object_mass: need a dynamic object and mass > 0, got {mass!r} "
                             f"(URDF mass {m0})")
        p.changeDynamics(body, -1, mass=float(mass),
                         localInertiaDiagonal=[float(mass / m0) * float(i) for i in inertia],
                         physicsClientId=c)

    def add_box(self, half_extents, position_world, orientation_xyzw=(0, 0, 0, 1), *,
                lateral_friction: float = 0.5, name: str = "box") -> int:
        """A static box (mass 0) in the world frame: a table top or a wall (seed 004)."""
        c = self.client
        he = [float(v) for v in half_extents]
        col = p.createCollisionShape(p.GEOM_BOX, halfExtents=he, physicsClientId=c)
        vis = p.createVisualShape(p.GEOM_BOX, halfExtents=he, rgbaColor=[0.6, 0.5, 0.4, 1],
                                  physicsClientId=c)
        body = p.createMultiBody(0.0, col, vis, basePosition=list(position_world),
                                 baseOrientation=list(orientation_xyzw), physicsClientId=c)
        p.changeDynamics(body, -1, lateralFriction=lateral_friction, physicsClientId=c)
        p.setCollisionFilterGroupMask(body, -1, _ENVIRONMENT, _HAND | _OBJECT, physicsClientId=c)
        self.objects[body] = name
        return body

    def add_table(self, top_z: float, *, lateral_friction: float = 0.5) -> int:
        """A 1 m x 1 m table whose top is the plane world z = top_z."""
        return self.add_box([0.5, 0.5, 0.02], [0.0, 0.0, top_z - 0.02],
                            lateral_friction=lateral_friction, name="table")

    def add_wall(self, x: float, *, lateral_friction: float = 0.5) -> int:
        """A 1 m x 1 m wall, 4 cm thick, whose face is the plane world x = x (the wall is on
        the +x side of it)."""
        return self.add_box([0.02, 0.5, 0.5], [x + 0.02, 0.0, 0.0],
                            lateral_friction=lateral_friction, name="wall")

    def body_pose(self, body: int):
        """(position (3,), orientation x, y, z, w (4,)) of a body's base (COM) frame, world."""
        pos, orn = p.getBasePositionAndOrientation(body, physicsClientId=self.client)
        return np.asarray(pos), np.asarray(orn)

    def body_velocity(self, body: int):
        """(linear (3,), angular (3,)) velocity of a body's base (COM), world frame."""
        v, w = p.getBaseVelocity(body, physicsClientId=self.client)
        return np.asarray(v), np.asarray(w)

    def reset_body(self, body: int, position_world, orientation_xyzw, linear=(0, 0, 0), angular=(0, 0, 0)):
        p.resetBasePositionAndOrientation(body, list(position_world), list(orientation_xyzw),
                                          physicsClientId=self.client)
        p.resetBaseVelocity(body, list(linear), list(angular), physicsClientId=self.client)

    # ---------------------------------------------------------------- joints
    def set_joint_positions(self, q, qd=None) -> None:
        """Teleport the joints (model order, rad; rad/s)."""
        qd = np.zeros(len(self.joint_ids)) if qd is None else qd
        for j, a, v in zip(self.joint_ids, q, qd):
            p.resetJointState(self.hand_id, j, float(a), float(v), physicsClientId=self.client)

    def joint_states(self):
        """(q (16,), qd (16,)) true joint angles (rad) and velocities (rad/s), model order."""
        st = p.getJointStates(self.hand_id, self.joint_ids, physicsClientId=self.client)
        return np.array([s[0] for s in st]), np.array([s[1] for s in st])

    def set_joint_torques(self, tau) -> None:
        """Joint torques (16, N m) to apply on every physics step until changed: a numpy
        array, or a list of floats that the caller hands over (the per-tick path)."""
        self._torque_list = tau if isinstance(tau, list) else np.asarray(tau, dtype=float).tolist()

    def set_joint_friction(self, friction, check: bool = True) -> None:
        """Coulomb friction torque bound per joint (16, N m, >= 0), applied implicitly.
        check=False skips the argument check (for callers that guarantee it, per tick)."""
        if check:
            friction = np.array(friction, dtype=float)
            if not (friction.shape == (len(self.joint_ids),) and friction.min() >= 0
                    and np.isfinite(friction).all()):
                raise ValueError(f"set_joint_friction: need {len(self.joint_ids)} finite "
                                 f"torques >= 0, got {friction}")
        if not friction.any() and not self._friction.any():
            return  # no friction constraints in the solver at all
        self._friction = friction
        p.setJointMotorControlArray(self.hand_id, self.joint_ids, p.VELOCITY_CONTROL,
                                    targetVelocities=self._zeros, forces=friction.tolist(),
                                    physicsClientId=self.client)

    # ---------------------------------------------------------------- external forces
    def set_external_wrench(self, body: int, force_world, torque_world) -> None:
        """A force (N) at the body's COM and a torque (N m), world frame, applied on every
        physics step until changed (zeros remove it)."""
        f = np.asarray(force_world, dtype=float)
        t = np.asarray(torque_world, dtype=float)
        self._forces = [e for e in self._forces if e[0] != body]
        if np.any(f != 0) or np.any(t != 0):
            self._forces.append((body, f, t))

    # ---------------------------------------------------------------- stepping
    def step(self) -> None:
        """Advance dt: `substeps` physics steps with the torques and wrenches re-applied."""
        c = self.client
        torque = self._torque_list
        if self.capi is not None and not self._forces:
            self.capi.torques_and_step(torque, self.substeps)
            return
        for _ in range(self.substeps):
            p.setJointMotorControlArray(self.hand_id, self.joint_ids, p.TORQUE_CONTROL,
                                        forces=torque, physicsClientId=c)
            for body, f, t in self._forces:
                pos, _ = p.getBasePositionAndOrientation(body, physicsClientId=c)
                if f.any():
                    p.applyExternalForce(body, -1, f.tolist(), pos, p.WORLD_FRAME, physicsClientId=c)
                if t.any():
                    p.applyExternalTorque(body, -1, t.tolist(), p.WORLD_FRAME, physicsClientId=c)
            p.stepSimulation(physicsClientId=c)

    # ---------------------------------------------------------------- fingertips
    def tip_positions_world(self) -> np.ndarray:
        """(4, 3) fingertip sphere centres in the world frame (pybullet FK)."""
        out = np.empty((len(self.tip_links), 3))
        for i, (link, offset) in enumerate(zip(self.tip_links, self.tip_offsets)):
            ls = p.getLinkState(self.hand_id, link, computeForwardKinematics=True,
                                physicsClientId=self.client)
            out[i] = np.asarray(ls[4]) + quat_to_matrix(ls[5]) @ offset
        return out
