"""Tendon actuators of the simulated Utah-MIT hand: command check, pneumatic lag and
saturation, tendon friction (sticking), then tau = R T on the joints.

The Utah-MIT hand is pneumatic and tendon-driven (seed 004 §6); its authors name "tendon
sticking, hysteresis, sensor inaccuracies" as what made force measurement hard. The
chain modelled here, per 1 ms tick:

1. command check: a tension command must be 32 numbers. Non-finite entries are rejected
   (the previous command of that tendon is kept) and counted; negative ones are clamped
   to 0 and counted; ones above T_max are clamped to T_max and counted. A bad number
   never reaches the tendons.
2. pneumatic actuator: a first-order lag of time constant ``time_constant`` with a slew
   limit ``max_rate`` (a valve's flow limit), output saturated to [0, T_max].
3. tendon friction: each tendon rubs on its sheath and pulleys with a Coulomb friction
   force ``friction_offset + friction_coefficient * T`` (tension-proportional, like the
   capstan effect for small wrap angles). Mapped to the joints it crosses through |R|,
   it becomes a joint friction torque bound F_j: the joint sticks until the net torque
   exceeds it, so a load/unload cycle of tension shows hysteresis in joint angle and
   contact force. Two ways to apply it (ActuatorParams.friction_model):
   - "explicit" (default): an elasto-plastic (bristle) model, tau_f = -k z - c qd, with
     the bristle deflection z following the joint and saturating at F_j / k (then it
     slides at the Coulomb bound). k and c are set from the joint's inertia so that the
     explicit 1 ms step stays stable (ElastoPlasticFriction). Sticking comes with a
     presliding compliance of a few mrad (tendon stretch). Joints resting on a joint
     limit get no bristle (Bullet's limit holds them).
   - "implicit": a Bullet velocity motor with target 0 and maximum force F_j
     (World.set_joint_friction), solved as a constraint: exact sticking, but it doubles
     the cost of stepSimulation for the 16 joints.
4. tau = R T - b qd (+ the explicit friction): the joint torque from the actuator
   tensions and a small viscous joint damping b (World.set_joint_torques).

All numbers are assumed (urdf/README.md: no Utah-MIT actuator figure was found); they
are set in ActuatorParams and documented there.

The simulation loop runs these models in C++ (dexhand.SimulatedHand, cpp/include/dexhand/sim/
tendon_actuators.hpp, the same equations); the classes here are their readable reference and
stay usable on their own (tests/python/test_sim_plant.py holds the two equal tick by tick).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

import dexhand


@dataclass
class ActuatorParams:
    """Actuator and tendon-friction parameters (all assumed, see the module doc).

    time_constant : s, pneumatic first-order lag (0 = none). 5 ms is a valve + line
        bandwidth of ~32 Hz. (With 10 ms, a joint PD of Kp = 0.3 N m/rad on the 4.8e-6
        kg m^2 dip link, ~40 Hz, oscillates unless tendon friction damps it.)
    max_rate : N/s, slew limit of the actuator tension (inf = none).
    friction_offset : N, tension-independent Coulomb friction of each tendon.
    friction_coefficient : friction force per newton of tension (0.03 = 3 %).
    joint_damping : N m s/rad, viscous damping of each joint (tendon sheaths, seals),
        applied explicitly as -b qd: it must stay well below I_dip / dt = 4.8e-3 at 1 ms
        (urdf/README.md: 2e-3 was already too much). 3e-4 is b dt / I = 0.06 at the dip.
    """

    time_constant: float = 0.005
    max_rate: float = 5000.0
    friction_offset: float = 0.02
    friction_coefficient: float = 0.03
    joint_damping: float = 3e-4
    friction_model: str = "explicit"

    def check(self) -> None:
        for name in ("time_constant", "max_rate", "friction_offset", "friction_coefficient",
                     "joint_damping"):
            v = getattr(self, name)
            if not (v >= 0) or np.isnan(v):
                raise ValueError(f"ActuatorParams.{name} must be >= 0, got {v!r}")
        if self.friction_model not in ("explicit", "implicit"):
            raise ValueError(f"ActuatorParams.friction_model must be 'explicit' or 'implicit', "
                             f"got {self.friction_model!r}")

    @property
    def has_friction(self) -> bool:
        return self.friction_offset > 0 or self.friction_coefficient > 0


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
