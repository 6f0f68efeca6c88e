"""Tasks scripted on the controller: the grasp sequence and what is built on it.

A task is an object with ``step(hand_state, object_state, t) -> HandCommand`` (the
Simulation's controller protocol) that drives a ``dexhand.GraspController`` through its
modes; ``run_*`` functions run one against the simulated hand and summarise it.
"""

from .controlled_slip import ControlledSlipResult, run_controlled_slip
from .grasp_task import GraspTask, Phase
from .grasp_reflex import GraspResult, grasp_summary, run_grasp, run_grasp_summary
from .hold import HoldResult, hold_summary, run_hold, run_hold_summary
from .manipulate import ObjectTrajectoryTask
from .pinch import PinchResult, pinch_summary, run_pinch, run_pinch_summary
from .registry import COMMON_KEYS, TASKS, TIMING_KEYS, TaskParam, TaskSpec, get_task, register_task
from .slip import SlipResult, run_slip
from .torque_sense import TorqueSenseResult, run_torque_sense
from .envelop import EnvelopResult, envelop_summary, run_envelop, run_envelop_summary
from .two_objects import TwoObjectsResult, run_two_objects, run_two_objects_summary, two_objects_summary
from .twiddle import TwiddleResult, run_twiddle, run_twiddle_summary, twiddle_summary

__all__ = ["COMMON_KEYS", "ControlledSlipResult", "EnvelopResult", "GraspResult", "GraspTask", "HoldResult", "grasp_summary", "run_grasp", "run_grasp_summary",
           "ObjectTrajectoryTask", "Phase",
           "PinchResult", "SlipResult", "TASKS", "TIMING_KEYS", "TaskParam", "TaskSpec",
           "TorqueSenseResult", "TwiddleResult", "TwoObjectsResult", "run_two_objects",
           "run_two_objects_summary", "two_objects_summary", "get_task", "hold_summary", "pinch_summary",
           "register_task", "run_hold", "run_hold_summary", "run_pinch", "run_pinch_summary",
           "run_controlled_slip", "run_envelop", "envelop_summary", "run_envelop_summary",
           "run_slip", "run_torque_sense", "run_twiddle", "run_twiddle_summary",
           "twiddle_summary"]
