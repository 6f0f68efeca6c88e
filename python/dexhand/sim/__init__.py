"""dexhand.sim: the Utah-MIT hand in Bullet (issue 5).

One concept per file: world.py (pybullet world), pybullet_plugin.py (the fast path through
pybullet's plugin interface), actuators.py (the parameters of the pneumatic tendon
actuators and tendon friction), sensors.py (of the Hall-effect angles, tension sensors,
mocap; the models themselves run in C++, dexhand.sim.SimulatedHand),
disturbances.py (force/torque on the object), initial_grasp.py (a three-finger grasp
placement), grip_controller.py (a small Python controller for tests), recording.py and
simulation.py (the lock-step host).

The simulator's C++ parts (dexhand._core) are re-exported here, not from the top-level
``dexhand`` namespace, which is the controller's user API (issue 13): the plant
(SimulatedHand, its TendonCommandCounters), the pybullet plugin client (PybulletPhysics),
the C++ lock-step loop (LockStepLoop, GraspSequence) with its object trajectories
(ObjectTrajectory, MinJerkThereAndBack, TurnBackAndForth, SteppedLevels; manipulation_base, the pose they
start from) and disturbances (WrenchProfile, WrenchKind),
the hand's C++ LCM host (LcmHandHost: what `dexhand sim --lcm` runs, dexhand.bus.sim_lcm),
and the parameter tables of the plant (actuator_parameters, sensor_parameters: the ranges
ActuatorParams.check, SensorParams.check and SimulatedHand all apply).
"""

try:
    import pybullet  # noqa: F401
except ImportError as e:  # a bare "No module named 'pybullet'" says nothing of the fix
    raise ModuleNotFoundError(
        "dexhand.sim needs pybullet, an optional extra: pip install 'dexhand[sim]' "
        "(scripts/bootstrap installs it)", name="pybullet") from e

from dexhand._core import (GraspSequence, LcmHandHost, LockStepLoop, MinJerkThereAndBack,
                           ObjectTrajectory, PybulletPhysics, SimulatedHand, SteppedLevels,
                           TendonCommandCounters, TurnBackAndForth, WrenchKind, WrenchProfile,
                           actuator_parameters, manipulation_base, object_pair_index,
                           sensor_parameters, summarise_link_contacts)

from .actuators import ActuatorParams
from .disturbances import Disturbance, Piecewise, Pulse, Ramp, Step
from .grip_controller import GripController
from .initial_grasp import GraspPlacement, three_finger_grasp
from .recording import Recording
from .sensors import SensorParams
from .simulation import Simulation
from .world import BUNDLED_OBJECTS, CONTACT_GROUPS, World

__all__ = [
    "GraspSequence", "LcmHandHost", "LockStepLoop", "MinJerkThereAndBack", "ObjectTrajectory", "PybulletPhysics",
    "SimulatedHand", "SteppedLevels", "TendonCommandCounters", "TurnBackAndForth", "WrenchKind", "WrenchProfile",
    "actuator_parameters", "manipulation_base", "object_pair_index", "sensor_parameters",
    "summarise_link_contacts",
    "ActuatorParams", "BUNDLED_OBJECTS", "CONTACT_GROUPS", "Disturbance", "GraspPlacement",
    "GripController", "Piecewise", "Pulse", "Ramp", "Recording", "SensorParams", "Simulation",
    "Step", "World", "three_finger_grasp",
]
