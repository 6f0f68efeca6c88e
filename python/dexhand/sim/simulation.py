"""The in-process lock-step host: the simulated hand, an object, and a controller stepped
together on simulated time, every millisecond.

    sim = Simulation(object="block", seed=0)          # block placed in a 3-finger grasp
    ctrl = GripController(sim.hand, sim.placement, object_mass=sim.object_mass,
                          gravity_palm=sim.gravity_palm)
    rec = sim.run(ctrl, duration=2.0)                  # -> Recording
    rec.save("run.npz")

The controller protocol (duck typing): any object with
``step(hand_state: dexhand.HandState, object_state: dexhand.ObjectState, t: float)``
returning a ``dexhand.HandCommand`` (or anything with a 32-vector ``tension``, or the
32-vector itself). If it has a ``status`` attribute (a dict of numbers, an object with
numeric attributes, or a callable returning either), its numbers are recorded as
``status_<name>`` (a dexhand.ControllerStatus is recorded in C++, the rest here).

One tick at time t: read the true state -> sensors -> controller.step -> command check
-> record the row for t -> actuators advance dt (lag, saturation) -> tau = R T and the
tendon friction on the joints, disturbances on the object -> physics advances dt.
The controller only ever sees the sensor models' output; the truth is recorded beside.
Same seed, same arguments, same controller: bit-identical recordings.

Where the time goes: pybullet owns the world (this module, world.py); the per-tick plant
models (sensors, command check, actuators, tendon friction, contact summary, recording)
run in C++ (dexhand._core.SimulatedHand, cpp/include/dexhand/sim), one call to sense and
one to actuate per tick, so the loop's glue is a few pybullet queries and two C++ calls.
tests/python/plant_reference.py keeps the same models in numpy as their readable reference.
"""

from __future__ import annotations

import sys
import time as _time
from pathlib import Path

import numpy as np
import pybullet as p

import dexhand
from dexhand._core import (GraspSequence, LockStepLoop, ObjectTrajectory,
                           SimulatedHand, TendonCommandCounters, object_pair_index)

from .actuators import ActuatorParams
from .disturbances import Disturbance
from .initial_grasp import GraspPlacement, three_finger_grasp
from .recording import Recording
from .sensors import SensorParams
from .world import World, resolve_object_urdf, wxyz_to_xyzw


_ZERO3 = np.zeros(3)
_NO_TURN = np.array([0.0, 0.0, 0.0, 1.0])
_NO_CONTACTS = np.empty((0, 24))


def contact_rows(points) -> np.ndarray:
    """pybullet getContactPoints tuples -> (n, 24): each tuple's fields flattened in order
    (flag, bodyA, bodyB, linkA, linkB, positionOnA, positionOnB, normalOnB, distance,
    normalForce, friction1, dir1, friction2, dir2), what SimulatedHand.sense takes."""
    if not points:
        return _NO_CONTACTS
    return np.array([(*c[:5], *c[5], *c[6], *c[7], c[8], c[9], c[10], *c[11], c[12], *c[13])
                     for c in points], dtype=float)


def _status_fields(status) -> dict[str, np.ndarray]:
    """Numbers of a controller's status (dict, object with attributes, or callable)."""
    if callable(status):
        status = status()
    if status is None:
        return {}
    items = status.items() if isinstance(status, dict) else (
        (k, getattr(status, k)) for k in dir(status) if not k.startswith("_"))
    out = {}
    for k, v in items:
        if callable(v):
            continue
        if hasattr(v, "value") and isinstance(getattr(v, "value"), (int, np.integer)):
            v = v.value  # pybind11 enums
        try:
            a = np.asarray(v, dtype=float)
        except (TypeError, ValueError):
            continue
        out[k] = a
    return out


class Simulation:
    """The simulated Utah-MIT hand with one object, sensors, actuators and disturbances.

    Parameters (keyword-only after seed; palm frame, SI units, quaternions w, x, y, z)
    ----------
    object : a bundled object name (block, cassette, card, soda_can, sphere, pen), a path
        to a .urdf, or None for no object.
    seed : seeds every noise source (sensor noise and biases); same seed, same run.
    grasp : place the object in a thumb-index-middle grasp (initial_grasp.py) and set
        the hand posture to match; ignored when object_position is given.
    object_position, object_quaternion : where to put the object instead (palm frame).
    q0 : initial joint angles (16, rad) when not grasping (default zeros).
    dt, substeps : control period (s) and physics steps per period.
    wrist_position, wrist_quaternion : pose of the palm in the world (default: identity,
        palm facing up, gravity -z).
    driven_wrist : the hand's base is free, held to the world by a fixed constraint whose
        target set_wrist_pose moves (World.set_wrist_pose): the wrist moves physically, the
        fingers and the object feel its accelerations, the objects' twists are measured
        relative to the moving palm and gravity_palm follows the pose reached, every tick.
        It runs in the Python loop (run), not in run_sequence's C++ loop. False (the
        default): a fixed base, which set_wrist_pose teleports.
    actuators, sensors : ActuatorParams, SensorParams (defaults documented there).
    table : world z of a table top (None: no table), or "below": a table
        TABLE_BELOW_OBJECT_M under the object's start (and at least TABLE_HAND_CLEARANCE_M
        under the hand's lowest link at t = 0), for a dropped object to land on instead of
        falling forever (the tasks' default, report.TASK_TABLE); wall : world x of a wall face.
    record_contacts : record the ground-truth contact forces (getContactPoints) per tick.
    gui : pybullet GUI if a display exists.
    preload : the actuators start at the first command's tensions, as if the grasp had
        been made before t = 0 (else they start at the tendon minimum and lag up).
    solver_iterations : Bullet's constraint-solver iterations per physics step (contacts
        and the implicit tendon friction); fewer is faster and softer.
    pybullet_capi : the loop's pybullet calls through its C API on the client pybullet hands
        the simulator's plugin (World, pybullet_plugin.py); False: its Python API (the same
        numbers, ~30 us a tick slower).
    extra_objects : more objects beside ``object`` (issue 17: several objects at once), each
        (name or URDF path, position, quaternion w x y z), palm frame. Their truth is
        recorded every tick (extra_object_*_true, extra_contact_link_*: the hand's contacts
        with each per link, object_contact_*: every object pair's contacts, the loop object
        being object 0; see recording.py); the sensors and the controller see the loop
        object alone. Their pybullet ids: ``extra_object_ids``.
    """

    def __init__(self, object: str | Path | None = "block", seed: int = 0, *, grasp: bool = True,
                 object_position=None, object_quaternion=(1.0, 0.0, 0.0, 0.0), q0=None,
                 dt: float = 1e-3, substeps: int = 1, wrist_position=(0.0, 0.0, 0.0),
                 wrist_quaternion=(1.0, 0.0, 0.0, 0.0), actuators: ActuatorParams | None = None,
                 sensors: SensorParams | None = None, table: float | str | None = None,
                 wall: float | None = None, record_contacts: bool = True, gui: bool = False,
                 hand: dexhand.HandModel | None = None, grasp_center=(0.085, -0.0135, 0.075),
                 preload: bool = True, solver_iterations: int = 50, pybullet_capi: bool = True,
                 extra_objects=(), driven_wrist: bool = False):
        if int(seed) != seed or seed < 0:
            raise ValueError(f"Simulation: seed must be a non-negative integer, got {seed!r}")
        self.seed = int(seed)
        self.hand = hand if hand is not None else dexhand.utah_mit_hand()
        self.dt = float(dt)
        self.sensor_params = sensors or SensorParams()
        self.sensor_params.check()
        self.actuator_params = actuators or ActuatorParams()
        self.actuator_params.check()
        self.object_name = None if object is None else str(object)
        object_path = None if object is None else resolve_object_urdf(object)
        self.object_model = (None if object_path is None else
                             dexhand.ObjectModel.from_urdf(str(object_path)))
        self.placement: GraspPlacement | None = None
        if q0 is None:
            q0 = np.zeros(self.hand.num_joints)
        q0 = np.asarray(q0, dtype=float)
        if q0.shape != (self.hand.num_joints,) or not np.all(np.isfinite(q0)):
            raise ValueError(f"Simulation: q0 must be {self.hand.num_joints} finite angles, got {q0}")
        if self.object_model is not None and object_position is None:
            if grasp:
                self.placement = three_finger_grasp(self.hand, self.object_model,
                                                    center=grasp_center, seed=self.seed)
                q0 = self.placement.q.copy()
                object_position = self.placement.object_position
                object_quaternion = self.placement.object_quaternion
            else:
                object_position = np.asarray(grasp_center, dtype=float)

        if object_position is not None:
            object_position = np.asarray(object_position, dtype=float).reshape(3)
            object_quaternion = np.asarray(object_quaternion, dtype=float).reshape(4)
            if not (np.all(np.isfinite(object_position)) and np.all(np.isfinite(object_quaternion))
                    and np.linalg.norm(object_quaternion) > 0.5):
                raise ValueError(f"Simulation: bad object pose: position {object_position}, "
                                 f"quaternion (w, x, y, z) {object_quaternion}")
            object_quaternion = object_quaternion / np.linalg.norm(object_quaternion)
        self.preload = bool(preload)
        self.world = World(self.hand, dt=self.dt, substeps=substeps, gui=gui,
                           solver_iterations=solver_iterations, pybullet_capi=pybullet_capi,
                           wrist_position=wrist_position,
                           wrist_orientation=wxyz_to_xyzw(wrist_quaternion),
                           driven_wrist=driven_wrist)
        try:
            w = self.world
            w.set_joint_positions(q0)
            self.object_id = None
            if object_path is not None:
                self.object_id = w.add_object(object_path, object_position,
                                              wxyz_to_xyzw(object_quaternion))
            w.set_loop_object(self.object_id)
            self.extra_object_ids = []
            for k, extra in enumerate(extra_objects):
                try:
                    name, pos, quat = extra
                    pos = np.asarray(pos, dtype=float).reshape(3)
                    quat = np.asarray(quat, dtype=float).reshape(4)
                except (TypeError, ValueError):
                    raise ValueError(f"Simulation: extra_objects[{k}] must be (object, position (3,), "
                                     f"quaternion w x y z (4,)), got {extra!r}") from None
                if not (np.all(np.isfinite(pos)) and np.all(np.isfinite(quat))
                        and np.linalg.norm(quat) > 0.5):
                    raise ValueError(f"Simulation: extra_objects[{k}]: bad pose: position {pos}, "
                                     f"quaternion (w, x, y, z) {quat}")
                if self.object_id is None:
                    raise ValueError("Simulation: extra_objects need a loop object (object=...)")
                self.extra_object_ids.append(
                    w.add_object(resolve_object_urdf(name), pos, wxyz_to_xyzw(quat / np.linalg.norm(quat))))
            if w.capi is not None:
                w.capi.set_extra_objects(self.extra_object_ids)
            #: world z of the table top, or None (no table).
            self.table_top = None
            self.table_id = None
            if isinstance(table, str):
                if table != "below":
                    raise ValueError(f"Simulation: table must be a world z (m), None or "
                                     f"'below', got {table!r}")
                table = self._table_below()
            if table is not None:
                if not np.isfinite(table):
                    raise ValueError(f"Simulation: table must be a finite world z, got {table!r}")
                self.table_top = float(table)
                self.table_id = w.add_table(self.table_top)
            if wall is not None:
                w.add_wall(float(wall))
        except Exception:
            self.world.close()
            raise
        self.gravity_palm = self.world.gravity_in_palm()
        self.object_mass = 0.0 if self.object_model is None else float(self.object_model.mass)
        # Noise: one numpy generator per sensor, drawn in blocks for the C++ plant (the same
        # streams, in the same order, as the per-tick draws of the Python models in sensors.py).
        ss = np.random.SeedSequence(self.seed)
        self._rng_joint, self._rng_tension, self._rng_mocap = (np.random.default_rng(s) for s in ss.spawn(3))
        sp = self.sensor_params
        n_j, n_t = self.hand.num_joints, self.hand.num_tendons
        #: Fixed sensor biases (rad per joint, N per tendon), drawn once from the seed.
        self.joint_bias = (self._rng_joint.normal(0.0, sp.joint_bias_std, n_j) if sp.joint_bias_std > 0
                           else np.zeros(n_j))
        self.tension_bias = (self._rng_tension.normal(0.0, sp.tension_bias_std, n_t) if sp.tension_bias_std > 0
                             else np.zeros(n_t))
        self.R = np.asarray(self.hand.tendon_matrix())
        prm = self.actuator_params
        self._explicit_friction = prm.friction_model == "explicit"
        self._implicit_friction = prm.has_friction and not self._explicit_friction
        # The per-tick models (actuators, tendon friction, sensors, the recording) run in C++:
        # dexhand._core.SimulatedHand (cpp/include/dexhand/sim), the same equations as the
        # numpy reference tests/python/plant_reference.py (test_sim_plant.py holds them equal).
        self.plant = SimulatedHand(
            self.hand, dt=self.dt, has_object=self.object_id is not None,
            record_contacts=bool(record_contacts),
            actuators={k: getattr(prm, k) for k in ("time_constant", "max_rate", "friction_offset",
                                                     "friction_coefficient", "joint_damping")},
            explicit_friction=self._explicit_friction, sensors=dict(vars(sp)),
            joint_bias=self.joint_bias, tension_bias=self.tension_bias)
        self.plant.set_preload_first_command(self.preload)
        self.plant.set_contact_groups(self.world.contact_group_of_link)
        if self.extra_object_ids:
            self.plant.set_extra_objects(len(self.extra_object_ids))
        self._set_plant_wrist()
        if self.world.driven_wrist:
            self.plant.set_wrist_twist(*self.world.sync_wrist())
        if self._implicit_friction:
            self.world.set_joint_friction(np.asarray(self.plant.joint_friction), check=False)
        self.disturbances: list[Disturbance] = []
        self.record_contacts = record_contacts
        self.tick = 0
        self._obs = None
        self._python_status: dict[int, dict[str, np.ndarray]] = {}  # tick -> fields
        self._recording_start = 0  # the tick of the recording's first row (take_recording)

    # ---------------------------------------------------------------- lifecycle
    @property
    def time(self) -> float:
        """Simulated time of the current tick (s)."""
        return self.tick * self.dt

    def close(self) -> None:
        self.world.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def add_disturbance(self, disturbance: Disturbance) -> None:
        """Add an external force/torque profile on the object (disturbances.py)."""
        if self.object_id is None:
            raise ValueError("add_disturbance: this simulation has no object")
        if not isinstance(disturbance, Disturbance):
            raise TypeError(f"add_disturbance: expected a Disturbance (Step, Ramp, Pulse), "
                            f"got {type(disturbance).__name__}")
        self.disturbances.append(disturbance)

    def pin_object(self) -> None:
        """Hold the object where it is now (as if in a fixture): after every step it is put
        back with zero velocity, until release_object(). For hosts whose controller starts
        late (dexhand sim --lcm)."""
        if self.object_id is None:
            raise ValueError("pin_object: this simulation has no object")
        self._pinned = self.world.body_pose(self.object_id)

    def release_object(self, preload: bool = True) -> None:
        """Let the pinned object go; with preload, the actuators jump to the latest command's
        tensions (the grasp is taken as made, as Simulation(preload=True) does at t = 0)."""
        self._pinned = None
        if preload:
            self.plant.preload()

    _pinned = None

    #: Table="below": its top this far under the object's start (m): a drop ends there.
    TABLE_BELOW_OBJECT_M = 0.12
    #: ... and at least this far under the hand's lowest link at t = 0 (m), so that a hold
    #: never touches it (palm up, the lowest link is the palm's base at z = -17 mm).
    TABLE_HAND_CLEARANCE_M = 0.01

    def _table_below(self) -> float | None:
        """The world z of the table="below" top (None without an object)."""
        w = self.world
        if self.object_id is None:
            return None
        c = w.client
        n = p.getNumJoints(w.hand_id, physicsClientId=c)
        hand_min = min(p.getAABB(w.hand_id, link, physicsClientId=c)[0][2] for link in range(-1, n))
        obj_z = float(w.body_pose(self.object_id)[0][2])
        return min(obj_z - self.TABLE_BELOW_OBJECT_M, hand_min - self.TABLE_HAND_CLEARANCE_M)

    def set_wrist_pose(self, position, quaternion_wxyz) -> None:
        """Move the wrist (palm frame pose in the world); gravity_palm follows.

        A fixed base (the default) is teleported: a held object gets no velocity from it
        and is dragged at the contacts. With Simulation(driven_wrist=True) this is the
        target the wrist's constraint pulls the free base to in the next step (call it
        every tick along a path); the pose reached, its twist and gravity_palm are read
        after every step."""
        self.world.set_wrist_pose(position, wxyz_to_xyzw(quaternion_wxyz))
        if self.world.driven_wrist:
            return
        self.gravity_palm = self.world.gravity_in_palm()
        self._set_plant_wrist()

    def _follow_wrist(self) -> None:
        """Driven wrist, after a step: the pose reached and its twist to the plant."""
        lin, ang = self.world.sync_wrist()
        self._set_plant_wrist()
        self.plant.set_wrist_twist(lin, ang)
        self.gravity_palm = self.world.gravity_in_palm()

    def _set_plant_wrist(self) -> None:
        w = self.world
        self.plant.set_wrist(w.wrist_position, w.wrist_orientation, w.wrist_rotation)

    def set_gravity_in_palm(self, gravity_palm) -> None:
        """Set gravity as seen in the palm frame (m/s^2), e.g. to turn the hand under a held
        object step by step; the world's gravity is turned to match."""
        g = np.asarray(gravity_palm, dtype=float).reshape(3)
        self.world.set_gravity(self.world.wrist_rotation @ g)
        self.gravity_palm = self.world.gravity_in_palm()

    # ---------------------------------------------------------------- truth and sensing
    @property
    def command_counters(self) -> TendonCommandCounters:
        """How many tendon-command entries were clamped or rejected so far."""
        return self.plant.counters

    @property
    def stale_commands(self) -> int:
        """Commands whose state_seq did not answer the current tick's HandState.seq."""
        return self.plant.stale_commands

    def truth(self) -> dict:
        """The true state of the current tick (palm frame) as numpy arrays, for tests and
        plots only: q, qd, tension, object_* and contact_* (see recording.py)."""
        if self._obs is None:
            self.observe()
        tr = self.plant.truth()
        if self.object_id is None:
            tr = {k: v for k, v in tr.items() if not k.startswith(("object_", "contact_"))}
        elif not self.record_contacts:
            tr = {k: v for k, v in tr.items() if not k.startswith("contact_")}
        return tr

    #: Ticks of noise drawn at a time (one numpy call per sensor per block).
    NOISE_BLOCK = 1000

    def _refill_noise(self) -> None:
        n = self.NOISE_BLOCK
        dj, dt_, dm = self.plant.noise_draws
        self.plant.set_noise(self._rng_joint.standard_normal((n, dj)) if dj else np.empty((n, 0)),
                             self._rng_tension.standard_normal((n, dt_)) if dt_ else np.empty((n, 0)),
                             self._rng_mocap.standard_normal((n, dm)) if dm else np.empty((n, 0)))

    def observe(self) -> tuple[dexhand.HandState, dexhand.ObjectState]:
        """The measured (HandState, ObjectState) of the current tick, as the controller sees
        them. Reading draws the sensor noise once per tick; calling again returns the same."""
        if self._obs is None:
            plant = self.plant
            if plant.noise_ticks_left == 0:
                self._refill_noise()
            w = self.world
            if w.capi is not None:
                self._obs = plant.sense_capi(w.capi, self.tick, self.time, self.record_contacts)
                return self._obs
            q, qd = w.joint_states()
            if self.object_id is None:
                plant.sense(self.tick, self.time, q, qd, _ZERO3, _NO_TURN, _ZERO3, _ZERO3, _NO_CONTACTS)
            else:
                o, c = self.object_id, w.client
                pos, orn = p.getBasePositionAndOrientation(o, physicsClientId=c)
                v, om = p.getBaseVelocity(o, physicsClientId=c)
                contacts = (contact_rows(p.getContactPoints(w.hand_id, o, physicsClientId=c))
                            if self.record_contacts else _NO_CONTACTS)
                plant.sense(self.tick, self.time, q, qd, pos, orn, v, om, contacts)
                if self.extra_object_ids:
                    self._sense_extra_objects()
            self._obs = (plant.hand_state, plant.object_state)
        return self._obs

    def _sense_extra_objects(self) -> None:
        """The extra objects' truth through pybullet's Python API (sense_capi reads it
        through the C API)."""
        w, c, plant, record = self.world, self.world.client, self.plant, self.record_contacts
        for k, b in enumerate(self.extra_object_ids):
            pos, orn = p.getBasePositionAndOrientation(b, physicsClientId=c)
            v, om = p.getBaseVelocity(b, physicsClientId=c)
            rows = (contact_rows(p.getContactPoints(w.hand_id, b, physicsClientId=c)) if record
                    else _NO_CONTACTS)
            plant.sense_extra_object(k, pos, orn, v, om, rows)
        if record:
            bodies = [self.object_id, *self.extra_object_ids]
            n = len(bodies)
            for i in range(n):
                for j in range(i + 1, n):
                    rows = contact_rows(p.getContactPoints(bodies[i], bodies[j], physicsClientId=c))
                    plant.sense_object_pair(object_pair_index(i, j, n), rows)

    # ---------------------------------------------------------------- stepping
    def _disturbance_world(self, t: float):
        f = np.zeros(3)
        tq = np.zeros(3)
        Rw = self.world.wrist_rotation
        for d in self.disturbances:
            df, dt_ = d.wrench(t)
            if d.frame == "palm":
                df, dt_ = Rw @ df, Rw @ dt_
            f += df
            tq += dt_
        return f, tq

    def record_status(self, status) -> None:
        """Record a controller's status for the current tick (fields status_<name>): a
        dexhand.ControllerStatus, a dict of numbers, an object with numeric attributes, or a
        callable returning one. run() calls it when the controller has ``status``."""
        if callable(status):
            status = status()
        if isinstance(status, dexhand.ControllerStatus):
            self.plant.record_status(status)
            return
        fields = _status_fields(status)
        if fields:
            self._python_status[self.tick - self._recording_start] = fields  # a second one replaces the first

    def _status_recorder(self, status):
        """A callable recording `status` once per tick (None: nothing to record). A callable
        returning a dexhand.ControllerStatus goes straight to the C++ recorder."""
        if status is None:
            return None
        if callable(status) and isinstance(status(), dexhand.ControllerStatus):
            to_cpp = self.plant.record_status
            return lambda: to_cpp(status())
        return lambda: self.record_status(status)

    def step(self, command=None) -> None:
        """Apply `command` for the current tick (HandCommand, a 32-vector of tensions, or None
        to keep the last one), record the tick and advance one period."""
        if self._obs is None:
            self.observe()
        plant = self.plant
        if self.disturbances:
            f_dist, t_dist = self._disturbance_world(self.time)
        else:
            f_dist = t_dist = None
        if command is None:
            tau = plant.actuate(None, -1, -1, f_dist, t_dist)
        elif isinstance(command, dexhand.HandCommand):
            tau = plant.actuate_command(command, f_dist, t_dist)
        else:
            sent = np.array(getattr(command, "tension", command), dtype=float)
            if sent.shape != (self.hand.num_tendons,):
                raise ValueError(f"tendon tension command must have shape ({self.hand.num_tendons},), "
                                 f"got {sent.shape}")
            ss = getattr(command, "state_seq", None)
            m = getattr(command, "mode", None)
            tau = plant.actuate(sent, -1 if m is None else int(getattr(m, "value", m)),
                                -1 if ss is None else int(ss), f_dist, t_dist)
        w = self.world
        if self._implicit_friction:
            w.set_joint_friction(np.asarray(plant.joint_friction), check=False)
        w.set_joint_torques(tau)
        if self.disturbances:
            w.set_external_wrench(self.object_id, f_dist, t_dist)
        w.step()
        if self._pinned is not None:
            w.reset_body(self.object_id, *self._pinned)
        if w.driven_wrist:
            self._follow_wrist()
        self.tick += 1
        self._obs = None

    def run(self, controller, duration: float, *, progress: bool | None = None) -> Recording:
        """Step `controller` in lock-step for `duration` seconds of simulated time and return
        the whole recording so far. progress: print to stderr every 10 % (default: when
        duration >= 10 s)."""
        step_fn = getattr(controller, "step", None)
        if not callable(step_fn):
            raise TypeError(f"run: the controller ({type(controller).__name__}) needs a "
                            f"step(hand_state, object_state, t) -> HandCommand method")
        if not (duration >= 0 and np.isfinite(duration)):
            raise ValueError(f"run: duration must be a finite number of seconds >= 0, got {duration!r}")
        n = int(round(duration / self.dt))
        record = self._status_recorder(getattr(controller, "status", None))
        if progress is None:
            progress = duration >= 10.0
        every = max(1, n // 10)
        self.plant.reserve(n)
        observe, step, dt = self.observe, self.step, self.dt
        wall0 = _time.perf_counter()
        for k in range(n):
            hs, os_ = observe()
            cmd = step_fn(hs, os_, self.tick * dt)
            if record is not None:
                record()
            step(cmd)
            if progress and ((k + 1) % every == 0 or k + 1 == n):
                wall = _time.perf_counter() - wall0
                print(f"[sim] t = {self.time:7.3f} s  ({k + 1}/{n} ticks, "
                      f"{(k + 1) * self.dt / max(wall, 1e-9):.1f}x real time)", file=sys.stderr)
        return self.recording()

    def lock_step_available(self) -> str | None:
        """None when run_sequence can run in C++ here, else why not (the fast path is off, the
        implicit friction or a pinned object need the Python loop)."""
        if self.world.capi is None:
            return "pybullet's fast path is off (see the FastPathWarning)"
        if self._implicit_friction:
            return "the implicit tendon friction is set through pybullet's Python API"
        if self._pinned is not None:
            return "a pinned object is put back through pybullet's Python API"
        if self.world.driven_wrist:
            return "the driven wrist's pose is read through pybullet's Python API"
        return None

    def run_sequence(self, controller: dexhand.GraspController, duration: float, *,
                     trajectory: ObjectTrajectory | None = None, close_timeout: float = 1.0,
                     hold_before_then: float = 0.5, ticks_per_call: int | None = None,
                     timed: bool = False, sequence: GraspSequence | None = None) -> Recording:
        """Drive the C++ `controller` CLOSE -> HOLD (-> MANIPULATE along `trajectory`, a
        MinJerkThereAndBack or TurnBackAndForth) for `duration` s in the C++ lock-step
        loop (LockStepLoop): physics, plant, controller, reference and disturbances
        with no Python per tick. The same run as ``run(GraspTask(...))`` or
        ``run(ObjectTrajectoryTask(...))`` (tests/python/test_sim_lock_step.py). Where the C++
        loop cannot run (lock_step_available()), the same sequence runs tick by tick in
        Python, with a FastPathWarning. `ticks_per_call`: ticks per C++ call (default: up to
        the noise block; 1 steps tick by tick from Python, the same numbers). `sequence`: go
        on with the one of an earlier call (self.sequence) instead of a new one.
        The sequence (t_hold, t_manipulate, base) is self.sequence afterwards, its loop
        self.lock_step (timing, slip_events())."""
        if not (duration >= 0 and np.isfinite(duration)):
            raise ValueError(f"run_sequence: duration must be a finite number of seconds >= 0, got {duration!r}")
        n = int(round(duration / self.dt))
        if sequence is None:
            sequence = GraspSequence(controller, close_timeout=close_timeout,
                                     hold_before_then=hold_before_then, dt=self.dt,
                                     trajectory=trajectory)
        self.sequence = sequence
        why = self.lock_step_available()
        if why is not None:
            import warnings

            from .pybullet_plugin import FastPathWarning

            warnings.warn(f"Simulation.run_sequence: the C++ loop cannot run ({why}); running it "
                          f"tick by tick in Python", FastPathWarning, stacklevel=2)
            self.lock_step = None
            self.plant.reserve(n)
            for _ in range(n):
                hs, os_ = self.observe()
                cmd = controller.step(hs, os_, self.time)
                self.plant.record_status(controller.status())
                sequence.after_step(self.time, os_)
                self.step(cmd)
            return self.recording()
        loop = LockStepLoop(self.world.capi, self.plant, controller, sequence, self.dt,
                            self.world.substeps, bool(self.record_contacts))
        loop.set_wrist_rotation(self.world.wrist_rotation)
        loop.set_disturbances([d.wrench_profile() for d in self.disturbances])
        loop.set_timed(timed)
        self.lock_step = loop
        self.plant.reserve(n)
        if self._obs is not None:
            raise RuntimeError("run_sequence: this tick was already observed from Python; "
                               "step it first")
        left = n
        per_call = ticks_per_call or self.NOISE_BLOCK
        while left > 0:
            if self.plant.noise_ticks_left == 0:
                self._refill_noise()
            done, self.tick = loop.run(self.tick, min(left, per_call))
            left -= done
        return self.recording()

    sequence: GraspSequence | None = None
    lock_step: LockStepLoop | None = None

    def recording(self) -> Recording:
        """Everything recorded so far as a Recording (arrays over ticks)."""
        arrays = self.plant.recording()
        for k in ("mode", "command_rejected", "contact_count", "contact_link_count"):
            if k in arrays:
                arrays[k] = arrays[k].astype(np.int64)
        n = len(arrays["t"])
        # Statuses that were not ControllerStatus, NaN on ticks without one; a status of the
        # current tick waits for its step().
        done = {tick: f for tick, f in self._python_status.items() if tick < n}
        for name in dict.fromkeys(name for f in done.values() for name in f):
            ticks = [tick for tick, f in done.items() if name in f]
            values = np.asarray([done[tick][name] for tick in ticks], dtype=float)
            full = np.full((n,) + values.shape[1:], np.nan)
            full[ticks] = values
            arrays[f"status_{name}"] = full
        c = self.plant.counters
        meta = self._meta()
        meta.update(stale_commands=self.stale_commands,
                    rejected={"nonfinite": c.nonfinite, "negative": c.negative,
                              "above_max": c.above_max})
        return Recording(arrays, meta)

    def _meta(self) -> dict:
        return {"object": self.object_name, "seed": self.seed, "dt": self.dt,
                "substeps": self.world.substeps,
                "contact_groups": ["thumb", "index", "middle", "ring", "palm"],
                "joint_names": list(self.hand.joint_names),
                "tendon_names": list(self.hand.tendon_names)}

    def stream_recording(self, path) -> None:
        """From now on write every tick to ``path`` (Recording.load reads it) and keep only
        the current tick in memory: constant memory and a constant cost per tick for runs of
        hours (dexhand sim --lcm --record). Python-side statuses are not streamed.
        Raises OSError naming the path if it cannot be written."""
        import json

        try:
            self.plant.stream_recording(str(path), json.dumps(self._meta()))
        except RuntimeError as e:
            raise OSError(str(e)) from e
        self._python_status.clear()
        self._recording_start = self.tick

    def close_recording_stream(self) -> int:
        """Flush and close the stream; returns the ticks written."""
        self.plant.close_recording_stream()
        return self.plant.streamed_ticks

    def take_recording(self) -> Recording:
        """The rows recorded since the last take (or the start) as a Recording, then forget
        them, keeping their memory: a long run (dexhand sim --lcm) drains its recording in
        chunks, streams or drops them, and stays bounded with no reallocation."""
        rec = self.recording()
        self.drop_recording()
        return rec

    def drop_recording(self) -> None:
        """Forget the rows recorded so far (no copy; their memory is kept for the next)."""
        self.plant.clear_recording()
        self._python_status.clear()
        self._recording_start = self.tick
