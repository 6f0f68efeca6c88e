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

The simulation loop runs these models in C++ (dexhand.sim.SimulatedHand, cpp/include/dexhand/sim/
tendon_actuators.hpp); their numpy reference, for the tests only, is
tests/python/plant_reference.py (test_sim_plant.py holds the two equal tick by tick).
"""

from __future__ import annotations

from dataclasses import dataclass

from dexhand._core import actuator_parameters

from .sensors import check_against_table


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
        # The ranges are the C++ table's (cpp/include/dexhand/sim/sim_parameters.hpp), the
        # ones SimulatedHand applies to the same numbers.
        check_against_table(self, "ActuatorParams", actuator_parameters())
        if self.friction_model not in ("explicit", "implicit"):
            raise ValueError(f"ActuatorParams.friction_model must be 'explicit' or 'implicit', "
                             f"got {self.friction_model!r}")

    @property
    def has_friction(self) -> bool:
        return self.friction_offset > 0 or self.friction_coefficient > 0
