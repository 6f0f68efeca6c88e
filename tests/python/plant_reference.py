"""The numpy plant models of the simulated hand: the readable reference for the C++ plant
(dexhand.sim.SimulatedHand, cpp/include/dexhand/sim), test code only, not dexhand's API.
tests/python/test_sim_plant.py drives both with the same truth and the same seeded
generators and holds them equal tick by tick; test_sim_actuators.py and test_sim_sensors.py
check these against closed forms. The models and their numbers are documented in
python/dexhand/sim/actuators.py (ActuatorParams: command check, pneumatic lag, tendon
friction) and sensors.py (SensorParams: Hall-effect angles, tension sensors, mocap).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

import dexhand
from dexhand.sim import ActuatorParams, SensorParams


@dataclass
class CommandCounters:
    """How many tendon-command entries were not applied as sent (since construction)."""

    nonfinite: int = 0
    negative: int = 0
    above_max: int = 0
    commands: int = 0
    rejected_commands: int = 0  # commands with at least one bad entry
    per_tendon: np.ndarray = field(default_factory=lambda: np.zeros(dexhand.NUM_TENDONS, dtype=np.int64))

    @property
    def total(self) -> int:
        return self.nonfinite + self.negative + self.above_max


class TendonActuators:
    """The 32 tendon actuators: command -> actuator tension -> joint torque and friction.

    ``command(T)`` checks and latches a tension command; ``update(dt)`` advances the
    actuators by dt and returns the true tensions; ``joint_torque()`` is R T and
    ``joint_friction()`` the Coulomb friction bound per joint.
    """

    def __init__(self, hand: dexhand.HandModel, params: ActuatorParams | None = None,
                 initial_tension: float | np.ndarray | None = None):
        self.params = params or ActuatorParams()
        self.params.check()
        self.R = np.asarray(hand.tendon_matrix())
        self.absR = np.abs(self.R)
        self.t_min, self.t_max = (np.asarray(a) for a in hand.tension_limits())
        init = self.t_min if initial_tension is None else initial_tension
        self.tension = np.broadcast_to(np.asarray(init, dtype=float), (dexhand.NUM_TENDONS,)).copy()
        self.commanded = self.tension.copy()
        self.counters = CommandCounters()
        self._dt = None
        # [tau; F] = [R; mu |R|] T + [0; f0 |R| 1]: the torque and the friction bound in one
        # product per tick.
        prm = self.params
        self._stack = np.vstack([self.R, prm.friction_coefficient * self.absR])
        self._offset = np.r_[np.zeros(self.R.shape[0]), prm.friction_offset * self.absR.sum(axis=1)]

    def command(self, tension, *, copy: bool = True) -> np.ndarray:
        """Check and latch a commanded tension vector (32, N); returns what will be applied.

        Raises ValueError if it is not 32 numbers. Non-finite entries keep the previous
        command, negative ones become 0, ones above T_max become T_max; all are counted.
        copy=False: the caller hands over `tension` (a float array it will not change).
        """
        T = np.asarray(tension, dtype=float)
        if T.shape != (dexhand.NUM_TENDONS,):
            raise ValueError(f"tendon tension command must have shape ({dexhand.NUM_TENDONS},), "
                             f"got {T.shape}")
        c = self.counters
        c.commands += 1
        if not (T.min() >= 0.0 and (T <= self.t_max).all()):  # NaN fails the first test
            bad_nf = ~np.isfinite(T)
            bad_neg = (T < 0) & ~bad_nf
            bad_hi = (T > self.t_max) & ~bad_nf
            c.rejected_commands += 1
            c.nonfinite += int(bad_nf.sum())
            c.negative += int(bad_neg.sum())
            c.above_max += int(bad_hi.sum())
            c.per_tendon += bad_nf | bad_neg | bad_hi
            T = np.where(bad_nf, self.commanded, T)
            T = np.clip(T, 0.0, self.t_max)
        elif copy:
            T = T.copy()
        self.commanded = T
        return self.commanded

    def update(self, dt: float) -> np.ndarray:
        """Advance the actuators by dt (s) toward the latched command; returns T (32, N)."""
        prm = self.params
        if dt != self._dt:
            self._dt = dt
            self._gain = 1.0 - np.exp(-dt / prm.time_constant) if prm.time_constant > 0 else 1.0
            self._rate = prm.max_rate * dt
        step = (self.commanded - self.tension) * self._gain
        if self._rate < np.inf:
            step = np.minimum(np.maximum(step, -self._rate), self._rate)
        # No saturation needed: the command is within [0, T_max] (command()) and the step
        # moves toward it by at most the whole distance, so T stays within [0, T_max].
        self.tension = self.tension + step
        return self.tension

    def torque_and_friction(self) -> tuple[np.ndarray, np.ndarray]:
        """(R T, |R| (f0 + mu T)) at the current tensions, in one product (16 + 16, N m)."""
        y = self._stack @ self.tension + self._offset
        n = self.R.shape[0]
        return y[:n], y[n:]

    def joint_torque(self) -> np.ndarray:
        """tau = R T (16, N m) of the current actuator tensions."""
        return self.R @ self.tension

    def tendon_friction(self) -> np.ndarray:
        """Coulomb friction force of each tendon (32, N) at the current tensions."""
        prm = self.params
        return prm.friction_offset + prm.friction_coefficient * self.tension

    def joint_friction(self) -> np.ndarray:
        """Friction torque bound of each joint (16, N m): |R| (f0 + mu T)."""
        return self.absR @ self.tendon_friction()


class ElastoPlasticFriction:
    """Coulomb friction with sticking for an explicit time step (a bristle model).

    Per joint j: the bristle deflection z_j follows the joint, z += qd dt, and is held
    within +-F_j / k_j (beyond it the contact slides and z stays at the bound); the
    torque is tau_f = -k_j z_j - c_j qd_j, the viscous part damping the bristle's
    oscillation. So |tau_f + c_j qd_j| <= F_j when sliding, and a stuck joint holds any
    load below F_j after a presliding deflection of load / k_j.

    Stability of the explicit step: with I_j = 1 / (M^-1)_jj, the inertia joint j shows
    when the other joints are free (smaller than M_jj), k_j = stiffness_ratio I_j / dt^2
    and c_j = damping_ratio I_j / dt. Then the stuck finger's fastest mode has
    (omega dt)^2 <= trace(M^-1 K) dt^2 = 4 stiffness_ratio (four joints per finger) and
    its damping c dt / I <= 4 damping_ratio, both well inside the explicit step's limits
    (omega dt < 2). Using M_jj instead let the coupled stuck thumb chatter at 500 Hz.
    ``set_inertia`` is called as the posture changes (M^-1 depends on it).
    """

    def __init__(self, inverse_inertia: np.ndarray, dt: float, stiffness_ratio: float = 0.1,
                 damping_ratio: float = 0.05):
        self.dt = dt
        self.stiffness_ratio = stiffness_ratio
        self.damping_ratio = damping_ratio
        self.set_inertia(inverse_inertia)
        self.z = np.zeros_like(self.k)

    def set_inertia(self, inverse_inertia: np.ndarray) -> None:
        """Gains from diag(M^-1) (16,), 1/(kg m^2)."""
        inertia = 1.0 / np.asarray(inverse_inertia, dtype=float)
        self.k = self.stiffness_ratio * inertia / self.dt ** 2
        self.inv_k = 1.0 / self.k
        self.neg_k = -self.k
        self.c = self.damping_ratio * inertia / self.dt

    def torque(self, qd: np.ndarray, bound: np.ndarray) -> np.ndarray:
        """Friction torque (16, N m) for true joint velocities qd and bounds F (16, N m).

        A zero bound relaxes the bristle (z = 0, no torque): Simulation passes 0 for joints
        resting on a joint limit, so friction does not fight Bullet's limit constraint
        (which otherwise made the joint kick into the limit every ~170 ms, a 0.2 mrad
        artefact).
        """
        zmax = bound * self.inv_k
        z = self.z + qd * self.dt
        z = np.minimum(np.maximum(z, -zmax), zmax)
        self.z = z
        return self.neg_k * z - self.c * qd



def quantise(x: np.ndarray, quantum: float) -> np.ndarray:
    return np.rint(x / quantum) * quantum if quantum > 0 else x


class JointSensors:
    """Hall-effect joint angles and velocities estimated from them."""

    def __init__(self, params: SensorParams, rng: np.random.Generator, dt: float):
        self.p = params
        self.rng = rng
        self.dt = dt
        n = dexhand.NUM_JOINTS
        self.bias = rng.normal(0.0, params.joint_bias_std, n) if params.joint_bias_std > 0 else np.zeros(n)
        fc = params.velocity_cutoff_hz
        self.alpha = 1.0 if fc <= 0 else dt / (dt + 1.0 / (2.0 * np.pi * fc))
        self._last_q: np.ndarray | None = None
        self._qd = np.zeros(n)

    def read(self, q_true: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(q_meas (16, rad), qd_est (16, rad/s)) from the true angles; call once per tick."""
        pr = self.p
        q = q_true + self.bias if pr.joint_bias_std > 0 else q_true
        if pr.joint_noise_std > 0:
            q = q + self.rng.normal(0.0, pr.joint_noise_std, q.shape)
        if pr.joint_quantum > 0:
            q = np.rint(q * (1.0 / pr.joint_quantum)) * pr.joint_quantum
        elif q is q_true:
            q = q_true.copy()
        if self._last_q is not None:
            # qd += alpha ((q - q_last) / dt - qd), a new array each tick (the caller keeps it)
            self._qd = self._qd + self.alpha * ((q - self._last_q) / self.dt - self._qd)
        self._last_q = q
        return q, self._qd


class TensionSensors:
    """Tendon tension sensors with a play-operator hysteresis, a fixed bias and noise."""

    def __init__(self, params: SensorParams, rng: np.random.Generator):
        self.p = params
        self.rng = rng
        n = dexhand.NUM_TENDONS
        self.bias = rng.normal(0.0, params.tension_bias_std, n) if params.tension_bias_std > 0 else np.zeros(n)
        self._play: np.ndarray | None = None

    def hysteresis(self, T_true: np.ndarray) -> np.ndarray:
        """The play operator's output: follows T_true with a dead band of +- h."""
        h = self.p.tension_hysteresis
        if self._play is None:
            self._play = T_true.astype(float).copy()
        elif h > 0:
            self._play = np.minimum(np.maximum(self._play, T_true - h), T_true + h)
        else:
            self._play = T_true.astype(float).copy()
        return self._play

    def read(self, T_true: np.ndarray) -> np.ndarray:
        """Measured tensions (32, N) from the true actuator tensions; call once per tick."""
        T = self.hysteresis(T_true) + self.bias
        if self.p.tension_noise_std > 0:
            T = T + self.rng.normal(0.0, self.p.tension_noise_std, T.shape)
        return T


def _rotvec_to_quat_wxyz(v) -> tuple:
    a = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) ** 0.5
    if a < 1e-15:
        return (1.0, 0.5 * v[0], 0.5 * v[1], 0.5 * v[2])
    s = math.sin(0.5 * a) / a
    return (math.cos(0.5 * a), s * v[0], s * v[1], s * v[2])


def quat_mul_wxyz(a, b) -> tuple:
    w1, x1, y1, z1 = a
    w2, x2, y2, z2 = b
    return (w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
            w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
            w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
            w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2)


class MotionCapture:
    """Object pose and twist in the palm frame, with optional noise (a mocap stand-in)."""

    def __init__(self, params: SensorParams, rng: np.random.Generator):
        self.p = params
        self.rng = rng

    def read(self, position, quaternion_wxyz, linear, angular):
        """(position, quaternion w x y z, linear velocity, angular velocity) measured, as
        numpy arrays, from 3-, 4-, 3- and 3-sequences (tuples are fastest: plain floats)."""
        pr = self.p
        sp, so, sv = (pr.object_position_noise_std, pr.object_orientation_noise_std,
                      pr.object_velocity_noise_std)
        if sp > 0 or so > 0:
            n = self.rng.standard_normal(6).tolist()  # one draw per tick: position, rotation
            if sp > 0:
                position = (position[0] + sp * n[0], position[1] + sp * n[1], position[2] + sp * n[2])
            if so > 0:
                dq = _rotvec_to_quat_wxyz((so * n[3], so * n[4], so * n[5]))
                quaternion_wxyz = quat_mul_wxyz(dq, quaternion_wxyz)  # unit times unit: unit
        pos = np.array(position, dtype=float)
        quat = np.array(quaternion_wxyz, dtype=float)
        v = np.array(linear, dtype=float)
        w = np.array(angular, dtype=float)
        if sv > 0:
            v += self.rng.normal(0.0, sv, 3)
            w += self.rng.normal(0.0, sv, 3)
        return pos, quat, v, w
