"""Tasks scripted on the controller: the grasp sequence and what is built on it.

A task is an object with ``step(hand_state, object_state, t) -> HandCommand`` (the
Simulation's controller protocol) that drives a ``dexhand.GraspController`` through its
modes; ``run_*`` functions run one against the simulated hand and summarise it.
"""

from .grasp_task import GraspTask, Phase
from .hold import HoldResult, run_hold
from .manipulate import ObjectTrajectoryTask
from .pinch import PinchResult, run_pinch
from .slip import SlipResult, run_slip
from .torque_sense import TorqueSenseResult, run_torque_sense
from .twiddle import TwiddleResult, run_twiddle

__all__ = ["GraspTask", "HoldResult", "ObjectTrajectoryTask", "Phase", "PinchResult",
           "SlipResult", "TorqueSenseResult", "TwiddleResult", "run_hold", "run_pinch",
           "run_slip", "run_torque_sense", "run_twiddle"]
