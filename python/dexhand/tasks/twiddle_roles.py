"""The twiddle's finger roles as seed 004 sec. 5 partitions the task: one finger a
FULCRUM ("stationary throughout the task: it remains stiff"), one a MOVER ("the motion is
imparted by f_1"), one a compliant FOLLOWER ("stabilize the grasp and follow the motion
of the object"), run on the controller's HYBRID law (control/hybrid_law.hpp, seed 004
eq. 1) through GraspController.set_finger_task every tick.

Geometry (sim/initial_grasp.py): the thumb on the object's -x face, index and middle on
the +x face on either side of the thumb along palm y. The twiddle axis is the thumb's
contact normal through the thumb's contact point: the thumb only spins about its normal,
so it is the fulcrum; the index (mover) and middle (follower) contacts move along palm z
in opposite directions. Each fingertip's target is where its contact point would be if
the object had turned by the reference angle about the axis (a flat face turned about
its own normal stays in its plane, so the fingertip translates with the contact), plus:
- along the normal: the mover and follower push with the grip (force control), the
  fulcrum is position controlled ``fulcrum_press`` times the grip over the stiffness
  into the object, so that it takes the other two's normal forces;
- along the tangents: an integral of the measured error of each contact's point on the
  object (the object pose the controller is given), which takes the weight and the slip
  (without it the block sinks 2.4 mm and tips 6 deg about the contact line in one
  +-10 deg cycle, measured at seed 0);
- along palm y the mover and the follower are free (RolePlan.lateral_free).

Measured (seed 0, `run_twiddle(..., roles=True)`, at twiddle.ROLES_GRASP_CENTER, the
object 10 mm nearer the palm than the other tasks place it): +-10 deg on the block meets
every goal tolerance (RMS 0.61 deg, off-axis 0.38, estimate within 0.32). +-30 deg for 3
cycles (8 s each) meets issue 14's goal on block and cassette, seeds 0-3: block RMS
0.73-0.74 deg, off-axis 1.27-1.79, estimate within 0.43-0.61; cassette 0.44-0.45,
1.58-2.05, 0.48-0.68; legs to +29.9 / -29.8 deg or more; no tendon at its bound (with the
lead held through the stops, RolePlan.lead_flip_time, twiddle.ROLES_LEAD; with the tanh
lead: block 0.92, cassette 0.59, legs +29.3 / -29.2). Before
(issue 14, last stop): block RMS 1.40, estimate 4.18; cassette 1.34, 18.4. What changed,
each measured on the block, one cycle unless said:
- the turnarounds stuck and then snapped: at +30 deg the joints stood still 0.35 s while
  the reference turned back (the error grew to 3.2 deg), then the block jumped 9 deg in
  0.2 s and the contacts slipped (the rolling estimate lost 2.3 deg; later turnarounds
  added to it). A higher grip holds the contacts through it (3 -> 4 N: estimate 4.2 ->
  0.73 deg over one cycle; the block at 3 N with the other changes below still slips
  once, 2.31 deg over 3 cycles, so its grip is 3.5 N, twiddle.ROLES_GRIP); the friction
  lead (RolePlan.friction_lead, 0.5 mm: RMS 1.46 -> 1.30; 1 mm: 1.52, it overshoots)
  flips the stiffness force at the turnaround instead of waiting for the reference;
- the fingertips roll: the object's material under the index and middle moves 1.31 x
  their tip centres (rolling_gain), so targets that moved the tip centres by the contact
  points' reference displacement turned the block ahead of the reference (+1.5 deg at
  +15, then a larger overshoot on the way back); scaled by 1 / 1.31 (RolePlan.
  reference_gain None): 1.20 -> 0.95 deg (0.7 and 0.85 fixed: 0.95 both);
- at -28.5 deg the block's corner met the palm (pybullet's palm contact, 0.1-0.4 N) and
  stayed there while the reference went on to -30 and back to -27 (5.5 deg of error):
  the placement 3 mm farther from the palm (z 0.078): -29.7 deg, RMS 1.30 -> 1.20.
Tried and dropped: damping 20 N s/m (estimate 5.2 deg), raising the grip only as the
reference slows toward a turnaround (3 N + 1 N: the estimate still 2.12 deg off over 3
cycles), a proportional term on the contact-point error (0.5: RMS 1.46 -> 1.24; 1.0
dropped the block). The turnaround stick that was left (the block still about 0.3-0.6 s
at each +-30 deg, RMS 0.94-1.11 deg in the 2 s around it) was the tanh lead fading as the
reference stopped (twiddle.ROLES_LEAD has the trace): held through the stops and turned
over 0.4 s at a reversal, those windows are 0.71-0.87 deg (block) and 0.30-0.43
(cassette). What the tips lag their targets by at a reversal, 0.7 (index) and 1.45 mm
(middle), is the friction band still to cross; what it is made of is as traced below
(the palm-y friction the index and middle carry, +-1.5 N of mu F_n, reverses with the
turn), not measured further.

What resists the turn, traced from pybullet's contact forces per tick (scripts/
twiddle_trace.py --tasks-placement, block +-30 deg, one cycle, seed 0, issue 14):
- torsion: the moment about the axis that no reported contact force explains is Bullet's
  spinning friction at its bound, +-3.6-3.7 mN m against the sum of c F_n = 3.7 mN m
  (c = 0.28 mm: tip 0.3 mm x block mu 0.6 + block 0.1 mm x tip mu 1); gravity's moment is
  under 1.6 mN m, the inertia's under 1.1. Overcoming it takes 0.27 N of tangential force
  on a 13.5 mm arm: not what saturates the index and middle;
- what does: friction along palm y. The index and middle carry +-1.5-1.8 N along palm y
  (outward while |angle| grows, inward while it shrinks) of their mu F_n = 2.0 N, which
  leaves 0.2-1.6 N along z for the turn. The face's material under them converges
  R (1 - cos a) along y (1.8 mm at 30 deg) and the tips do not follow: in the grasp
  posture a finger moves its contact point along y only through its abduction (axis palm
  z), by the point's distance from that axis: 1.35 / 1.51 mm/rad (the tip centre's is
  9.6, the 11 mm tip radius back toward the axis; flexion: 0). The y force is held by
  the joint structure and the abduction's tendon friction (J^T f on the abduction
  0.017 N m = applied 0.002 + friction bound 0.015, sim/actuators.py), unseen by the
  controller's estimate (f_y 0.00 N). The tips slide along y, and sliding friction points
  along the slip.
- the y friction also turns against the turn: once the contacts are 13-20 mm off the
  axis along z, r_z f_y of the index and middle cancels most of their r_y f_z (the
  contacts together give only +4 mN m net, against the torsion's -3.7).
- tracking palm y instead (lateral_free False) does not free them: the HYBRID law maps a
  force through the contact point's Jacobian, whose y row for the abduction is nearly
  zero there, so a -7 N y command asked +0.014 N m of the abduction (the wrong sign, under
  the tendon friction) and the abduction stayed within 0.5 deg for 1.3 s, then the middle
  snapped into its +20 deg limit at 11 N (measured, with the per-finger rate limit).
So the bound was the placement: there the block's contact points lie on the abduction axes
(0.0 mm/rad planned, 1.35-1.51 in the sim), so nothing the law asks moves them along y.
The roles' placement (twiddle.ROLES_GRASP_CENTER) puts them 10 mm off those axes: +-30
deg then reaches +30.2 / -28.5 deg (above).

The card (0.76 mm, issue 14): it had dropped 0.2 s into the first leg. Traced (seed 0,
pybullet's contact forces): not the line-contact twist (the thumb stayed within 0.05 mm
of the index-middle line), but the tangential stiffness: the three tips and the 4.85 g
card oscillated together at 65 Hz (the commands' std 0.28 -> 0.83 -> 3.5 N), the thumb
abduction extensor reached 50 N, hybrid_force_scale took the thumb's push to 0.05 N and
the contacts slid at mu. The card's HYBRID gains are lower (twiddle.ROLES_GAINS, with the
numbers), and on a thin plate the mover's and follower's normal forces follow the
thin-plate rule (TwiddleRoles.update): +-30 deg for 3 cycles, seeds 0-3, held, RMS
0.74-0.75 deg, estimate within 0.64-0.76, no tendon at its bound; the off-axis rotation
4.03-4.39 deg misses the 3 deg goal (the card's tilt about the finger line grows about
1.2 deg a cycle; test_tasks_twiddle_roles.GOAL_OFF_AXIS_XFAIL has what was tried).

The angle is estimated as seed 004 sec. 5 reads it off the contacts, "the change in the
angle formed by lines between contact points", with the fingertips' rolling taken into
account (rolling_contact_angle: the object's material at the mover's and the follower's
contacts moved by the fingertips' material there, from the measured joint angles). The
plain line through the estimated contact points (contact_line_angle) reads the rolling
as less turn: 3.99 deg off at +-10 deg against 0.40 (block, seed 0).
"""

from __future__ import annotations

import dataclasses

import numpy as np

import dexhand

from .grasp_task import GraspTask
from .manipulate import HOLD_BEFORE_MANIPULATE, AxisRotation, quat_to_matrix


#: rad/s: RolePlan.lead_flip_time's lead follows the reference's direction only while it
#: turns faster than this (a minimum-jerk leg is under it for its first and last 11 ms)
LEAD_MOVING_RATE = 1e-3


@dataclasses.dataclass
class RolePlan:
    """Which finger plays which role and how stiff (seed 004 sec. 5). Defaults measured on
    the block (tests/python/test_tasks_twiddle.py)."""

    fulcrum: str = "thumb"
    mover: str = "index"
    follower: str = "middle"
    #: N/m, HYBRID stiffness along the position axes. 2000 N/m: the cassette's roles go
    #: unstable 0.26 s in (the middle DIP at 60 rad/s, max_joint_velocity: SAFE, dropped);
    #: 1000: held, +27.2 / -26.0 deg of +-30 (measured, seed 0, one 8 s cycle)
    stiffness: float = 1000.0
    damping: float = 8.9             # N s/m, 2 sqrt(K m) for m = 20 g at the fingertip
    #: the follower's selection along its two tangents: 0 is seed 004's purely compliant
    #: follower (measured: the block then turns about the mover, -9.5 deg in 0.2 s, and the
    #: fulcrum slides), 1 tracks like the mover (+-10 deg: RMS 0.86 deg against 1.30 at 0.3)
    follower_selection: float = 1.0
    #: N, the mover's and the follower's normal force (2 N: +-30 deg drops); the twiddle
    #: task sets it per object (twiddle.ROLES_GRIP)
    grip: float = 3.0
    fulcrum_press: float = 2.0       # the fulcrum's press, in grips (it takes both)
    #: 1/s on the contact-point error (tangential). +-30 deg, one cycle: block 5 -> off-axis
    #: 2.3 deg, 10 -> 17.8 deg and tendons at 50 N; cassette 5 -> RMS 2.8 deg, 20 -> 1.5 deg
    #: with the thumb abduction extensor at 50 N for 245 ticks
    integral_gain: float = 5.0
    #: the mover and the follower free (zero force) along palm y, the direction their
    #: abduction moves the tip: it moves there 0.19 mm/deg (block placement), so tracking
    #: the 1.8 mm the contacts converge at +-30 deg drove the middle abduction into its
    #: limit (+20.1 deg) and then the thumb MCP flexor to 50 N (measured, seed 0)
    lateral_free: bool = True
    #: m: the mover's and the follower's targets led along the way their contacts move by
    #: lead tanh(w / lead_rate), w the reference's angular rate (rad/s), so that at a
    #: turnaround the stiffness force flips through the joints' tendon friction band
    #: at once instead of as the reference creeps back (0: no lead); lead_flip_time: how
    #: its direction turns instead
    friction_lead: float = 0.0005
    #: the mover's and the follower's targets (their tip centres) move by this share of
    #: their contacts' reference displacement; None: 1 / rolling_gain at the start, from
    #: the model (the object's material under a rolling tip moves 1.31 x the tip centre
    #: on the block)
    reference_gain: float | None = None
    lead_rate: float = 0.05         # rad/s
    #: s: None, the lead is lead tanh(w / lead_rate) (it fades to 0 wherever the reference
    #: stops); a number: the lead keeps the direction the reference last moved in
    #: (|w| > LEAD_MOVING_RATE) through a stop and turns to the new one, at a reversal,
    #: over this time (linear)
    lead_flip_time: float | None = None

    def check(self) -> None:
        names = (self.fulcrum, self.mover, self.follower)
        if len(set(names)) != 3 or not set(names) <= set(dexhand.utah_mit_hand().fingers):
            raise ValueError(f"RolePlan: fulcrum, mover and follower must be three different "
                             f"fingers, got {names}")
        for k in ("stiffness", "damping", "grip", "fulcrum_press"):
            v = getattr(self, k)
            if not (np.isfinite(v) and v > 0):
                raise ValueError(f"RolePlan.{k} must be a finite number > 0, got {v!r}")
        if not 0.0 <= self.follower_selection <= 1.0:
            raise ValueError(f"RolePlan.follower_selection must be in [0, 1], got "
                             f"{self.follower_selection!r}")
        for k in ("friction_lead", "reference_gain"):
            v = getattr(self, k)
            if v is None and k == "reference_gain":
                continue
            if not (np.isfinite(v) and v >= 0):
                raise ValueError(f"RolePlan.{k} must be a finite number >= 0, got {v!r}")
        if self.lead_flip_time is not None and not (np.isfinite(self.lead_flip_time)
                                                    and self.lead_flip_time > 0):
            raise ValueError(f"RolePlan.lead_flip_time must be None or a finite number > 0, "
                             f"got {self.lead_flip_time!r}")
        if not (np.isfinite(self.lead_rate) and self.lead_rate > 0):
            raise ValueError(f"RolePlan.lead_rate must be a finite number > 0, got "
                             f"{self.lead_rate!r}")
        if not (np.isfinite(self.integral_gain) and self.integral_gain >= 0):
            raise ValueError(f"RolePlan.integral_gain must be a finite number >= 0, got "
                             f"{self.integral_gain!r}")


def contact_line_angle(points: np.ndarray, a: int, b: int, axis: np.ndarray) -> np.ndarray:
    """Seed 004 sec. 5: the angle (rad, unwrapped, per row) of the line from contact ``a``
    to contact ``b`` in the plane normal to the unit ``axis``; ``points`` (n, fingers, 3)."""
    axis = np.asarray(axis, dtype=float)
    axis = axis / np.linalg.norm(axis)
    e1 = np.cross(axis, [0.0, 0.0, 1.0] if abs(axis[2]) < 0.9 else [1.0, 0.0, 0.0])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(axis, e1)
    d = points[:, b] - points[:, a]
    return np.unwrap(np.arctan2(d @ e2, d @ e1))


def rolling_contact_angle(hand: dexhand.HandModel, q: np.ndarray, points: np.ndarray, a: int,
                          b: int, axis: np.ndarray, start: int = 0) -> np.ndarray:
    """Seed 004 sec. 5 with the fingertips' rolling: the object's turn (rad, per row, 0 up to
    ``start``) about the unit ``axis``, from the measured joint angles ``q`` (n, 16) and the
    estimated contact points ``points`` (n, fingers, 3) of fingers ``a`` and ``b``. Without
    slip the object's material at a contact moves with the fingertip's material there,
    d_k = J_p(q_k) (q_k+1 - q_k) with J_p the contact point's Jacobian (v_p = v_c + w x
    (p - c), from the tip Jacobian); the two contacts' relative motion turns the line
    between them by (l x (d_b - d_a)) . axis / |l|^2, l the line in the plane normal to
    the axis. The line through the contact points themselves reads the rolling as less
    turn (they move with the tip centres: 7.1 of 10.7 deg, block +-10 deg roles, seed 0);
    this one is within 0.40 deg there. Slip is not seen: it adds up."""
    axis = np.asarray(axis, dtype=float)
    axis = axis / np.linalg.norm(axis)
    names = hand.fingers
    theta = np.zeros(len(q))

    def moved(f: int, k: int) -> np.ndarray:
        J = np.asarray(hand.fingertip_jacobian(names[f], q[k]))
        off = points[k, f] - np.asarray(hand.fingertip_pose(names[f], q[k]))[:3, 3]
        Jp = J[:3] - np.cross(off, J[3:].T).T
        return Jp @ (q[k + 1, 4 * f:4 * f + 4] - q[k, 4 * f:4 * f + 4])

    for k in range(start, len(q) - 1):
        line = points[k, b] - points[k, a]
        line = line - (line @ axis) * axis
        l2 = line @ line
        turn = np.cross(line, moved(b, k) - moved(a, k)) @ axis / l2 if l2 > 1e-10 else np.nan
        # no line (contacts lost, the object dropped): the estimate stops where it was
        theta[k + 1] = theta[k] + (turn if np.isfinite(turn) else 0.0)
    return theta


def rolling_gain(hand: dexhand.HandModel, finger: str, q: np.ndarray, point: np.ndarray,
                 way: np.ndarray) -> float:
    """How far the material under ``finger``'s tip at the contact ``point`` (palm frame, m)
    moves along ``way`` per unit of tip-centre motion along it, without slip: the tip
    centre moved along the unit ``way`` by the least-norm joint motion dq = J_c^+ way
    (measured joint angles ``q``), the material point by J_p dq (v_p = v_c + w x (p - c),
    as rolling_contact_angle). 1 for a tip that translates; 1.31 for the block's index and
    middle in the roles' grasp (their tips turn as they flex)."""
    way = np.asarray(way, dtype=float) / np.linalg.norm(way)
    J = np.asarray(hand.fingertip_jacobian(finger, q))
    off = np.asarray(point, dtype=float) - np.asarray(hand.fingertip_pose(finger, q))[:3, 3]
    Jp = J[:3] - np.cross(off, J[3:].T).T
    dq = np.linalg.pinv(J[:3]) @ way
    return float(way @ Jp @ dq)


class TwiddleRoles:
    """Sets the three roles on ``controller`` every tick (see the module docstring).
    ``start`` in HOLD switches to HYBRID and captures the fingertips, contacts and object
    pose; ``update(angle, object_state, hand_state)`` sends the finger tasks for the
    reference angle (rad) about ``axis`` through the fulcrum's contact."""

    def __init__(self, controller: dexhand.GraspController, hand: dexhand.HandModel, plan: RolePlan,
                 axis=(1.0, 0.0, 0.0), dt: float = 1e-3):
        plan.check()
        self.controller, self.hand, self.plan, self.dt = controller, hand, plan, dt
        self.axis = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
        self.turn = AxisRotation(self.axis)
        self.fingers = list(hand.fingers)
        self.ids = [self.fingers.index(n) for n in (plan.fulcrum, plan.mover, plan.follower)]
        self.started = False

    def start(self, hand_state, object_state) -> None:
        st = self.controller.status()
        cp, n = np.asarray(st.contact_point), np.asarray(st.contact_normal)
        q = np.asarray(hand_state.q)
        self.contact0 = np.array([cp[i] for i in self.ids])
        self.normal = np.array([n[i] / np.linalg.norm(n[i]) for i in self.ids])
        self.tip0 = np.array([self.hand.fingertip_pose(self.fingers[i], q)[:3, 3] for i in self.ids])
        self.pivot = self.contact0[0].copy()
        self.R0 = quat_to_matrix(np.asarray(object_state.quaternion))
        self.p0 = np.asarray(object_state.position, dtype=float).copy()
        self.correction = np.zeros((3, 3))
        self.last_angle = None
        self.lead_dir = 0.0  # lead_flip_time: the lead's direction, -1 .. 1
        # The thin-plate rule (issue 14, the card; the force distribution's
        # ControllerConfig.line_contact_thickness, the same test): the fulcrum's contact
        # nearer the other two along its normal than that thickness.
        # A controller in dexhand-daemon (bus/lcm_host.py RemoteRoles) has no config here:
        # the default, as daemon.yaml's.
        cfg = getattr(self.controller, "config", None) or dexhand.ControllerConfig()
        sep = abs((self.contact0[1:] - self.contact0[0]) @ self.normal[0])
        self.thin_plate = bool(sep.max() < cfg.line_contact_thickness)
        self.gain = np.ones(3)
        for k in (1, 2):
            if self.plan.reference_gain is not None:
                self.gain[k] = self.plan.reference_gain
            else:
                way = np.cross(self.axis, self.contact0[k] - self.pivot)
                self.gain[k] = 1.0 / rolling_gain(self.hand, self.fingers[self.ids[k]], q,
                                                  self.contact0[k], way)
        self.controller.set_mode(dexhand.Mode.HYBRID)
        self.started = True

    def update(self, angle: float, object_state, hand_state) -> None:
        p, R = self.plan, self.turn(angle)
        Rm = quat_to_matrix(np.asarray(object_state.quaternion)) @ self.R0.T
        pm = np.asarray(object_state.position, dtype=float)
        q = np.asarray(hand_state.q)
        rate = 0.0 if self.last_angle is None else (angle - self.last_angle) / self.dt
        self.last_angle = angle
        if p.lead_flip_time is None:
            lead = p.friction_lead * np.tanh(rate / p.lead_rate)
        else:
            if abs(rate) > LEAD_MOVING_RATE:
                step = self.dt * 2.0 / p.lead_flip_time
                self.lead_dir = float(np.clip(np.sign(rate), self.lead_dir - step, self.lead_dir + step))
            lead = p.friction_lead * self.lead_dir
        grips = (p.grip, p.grip)
        if self.thin_plate:
            # Round tips on a thin plate push along its normal through their centres, and
            # the plate gives friction no lever (0.76 mm): about the plate's in-plane axis
            # across the finger line the mover's and the follower's normal forces balance
            # only through their arms. The fulcrum's line of action (its tip centre along
            # the plate's normal) must meet the force-weighted mean of their centres,
            # F_m s_m + F_f s_f = 0 with F_m + F_f = 2 grip (s: each centre's place along
            # the finger line from the fulcrum's, measured q), or the plate tilts until it
            # does: equal grips on unequal arms tipped the card +-1.9-3.7 deg about that
            # axis mid-leg, growing each cycle (+-30 deg, seed 0); with this rule +-1.3.
            tips = [np.asarray(self.hand.fingertip_pose(self.fingers[i], q))[:3, 3] for i in self.ids]
            u = R @ self.normal[0]                     # the plate's reference normal
            line = tips[2] - tips[1]
            line -= (line @ u) * u
            line /= np.linalg.norm(line)
            s_m, s_f = (tips[1] - tips[0]) @ line, (tips[2] - tips[0]) @ line
            if s_m < 0.0 < s_f:
                grips = (2.0 * p.grip * s_f / (s_f - s_m), -2.0 * p.grip * s_m / (s_f - s_m))
        targets = []
        for k in range(3):
            c = self.contact0[k]
            desired = self.pivot + R @ (c - self.pivot)
            err = desired - (pm + Rm @ (c - self.p0))
            err -= (err @ self.normal[k]) * self.normal[k]      # tangential only
            self.correction[k] += p.integral_gain * self.dt * err
            x = self.tip0[k] + self.gain[k] * (desired - c) + self.correction[k]
            if k > 0 and lead != 0.0:
                # only the target: the integral still drives the object to the reference
                way = np.cross(self.axis, desired - self.pivot)
                x = x + lead * way / np.linalg.norm(way)
            if k > 0 and p.lateral_free:
                # zero stiffness force along palm y: the target's y is the tip's own
                x[1] = self.hand.fingertip_pose(self.fingers[self.ids[k]], q)[1, 3]
                self.correction[k][1] = 0.0
            targets.append(x)
        role = dexhand.FingerRole
        press = p.fulcrum_press * p.grip / p.stiffness
        c, s = self.controller, p.follower_selection
        c.set_finger_task(p.fulcrum, role.FULCRUM, position=targets[0] + self.normal[0] * press)
        c.set_finger_task(p.mover, role.MOVER, position=targets[1], force=(grips[0], 0.0, 0.0))
        c.set_finger_task(p.follower, role.FOLLOWER, selection=(0.0, s, s), position=targets[2],
                          force=(grips[1], 0.0, 0.0))


class RolesTwiddleTask(GraspTask):
    """CLOSE -> HOLD -> HYBRID with the roles along ``profile(s)`` (the angle in units of
    ``amplitude``, s since the roles began), the Python per-tick loop. As
    ObjectTrajectoryTask, the angle sent at tick t is the profile's at t + dt (the
    controller uses it at its next step)."""

    def __init__(self, controller, hand, plan: RolePlan, axis, amplitude: float, profile,
                 hold_before_then: float = HOLD_BEFORE_MANIPULATE, dt: float = 1e-3):
        super().__init__(controller, then=self._then, hold_before_then=hold_before_then)
        self.roles = TwiddleRoles(controller, hand, plan, axis, dt)
        self.amplitude, self.profile, self.dt = amplitude, profile, dt
        self.t_manipulate: float | None = None
        self.reference: list[tuple[float, float]] = []   # (time used, angle rad)
        self._last = None

    def step(self, hand_state, object_state, t: float):
        self._last = (hand_state, object_state)
        return super().step(hand_state, object_state, t)

    def _then(self, task, t: float) -> None:
        hs, os_ = self._last
        if self.t_manipulate is None:
            self.roles.start(hs, os_)
            self.t_manipulate = t
        angle = self.amplitude * self.profile(t + self.dt - self.t_manipulate)[0]
        self.roles.update(angle, os_, hs)
        self.reference.append((t + self.dt, angle))

    def angle_at(self, t: np.ndarray) -> np.ndarray:
        """The reference angle (rad) the controller used at each time of ``t`` (0 before)."""
        out = np.zeros(len(t))
        if self.reference:
            times = np.array([r[0] for r in self.reference])
            vals = np.array([r[1] for r in self.reference])
            idx = np.searchsorted(times, np.asarray(t) + 1e-9, side="right") - 1
            out[idx >= 0] = vals[idx[idx >= 0]]
        return out

