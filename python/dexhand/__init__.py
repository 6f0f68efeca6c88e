"""dexhand: real-time grasp control for tendon-driven dexterous hands.

The C++ core (the model, the spatial algebra, the grasp analysis and the force
distribution, the controller) is the
private module ``dexhand._core``; this package re-exports it and adds the
Python-only parts (the simulator, the tasks, the command line).
"""

from __future__ import annotations

from pathlib import Path

from ._core import (
    cone_margin,
    zero_width_deviation,
    Contact,
    ContactConfig,
    ContactModel,
    ControllerConfig,
    controller_parameters,
    ControllerStatus,
    default_urdf_path,
    distribute_forces,
    distribution_feasibility,
    DistributionFeasibility,
    wrench_hull_epsilon,
    EstimatorConfig,
    FingerRole,
    ForceClosureResult,
    ForceDistribution,
    ForceDistributionResult,
    ForceStatus,
    Grasp,
    GraspController,
    HandCommand,
    HandModel,
    HandState,
    is_non_defective,
    Mode,
    null_space,
    NUM_FINGERS,
    NUM_JOINTS,
    NUM_TENDONS,
    ObjectModel,
    ObjectState,
    pyramid_generators,
    pyramid_rows,
    PyramidKind,
    rank,
    role_selection,
    Screw,
    screw_from_twist,
    screw_from_wrench,
    screw_transform,
    screw_transform_inverse,
    skew,
    slip_ratio,
    SlipReflexConfig,
    SpatialTransform,
    LinkContactForceEstimator,
    LinkContactSpec,
    TendonAllocator,
    hybrid_force_scale,
    twist_from_screw,
    twist_from_screw_coordinates,
    twist_to_screw_coordinates,
    virtual_coefficient,
    wrench_from_screw,
    __version__,
)

__all__ = [
    "cone_margin",
    "zero_width_deviation",
    "Contact",
    "ContactConfig",
    "ContactModel",
    "ControllerConfig",
    "controller_parameters",
    "ControllerStatus",
    "data_path",
    "default_urdf_path",
    "distribute_forces",
    "distribution_feasibility",
    "DistributionFeasibility",
    "wrench_hull_epsilon",
    "EstimatorConfig",
    "FingerRole",
    "ForceClosureResult",
    "ForceDistribution",
    "ForceDistributionResult",
    "ForceStatus",
    "Grasp",
    "GraspController",
    "HandCommand",
    "HandModel",
    "HandState",
    "is_non_defective",
    "Mode",
    "null_space",
    "NUM_FINGERS",
    "NUM_JOINTS",
    "NUM_TENDONS",
    "ObjectModel",
    "ObjectState",
    "pyramid_generators",
    "pyramid_rows",
    "PyramidKind",
    "rank",
    "role_selection",
    "Screw",
    "screw_from_twist",
    "screw_from_wrench",
    "screw_transform",
    "screw_transform_inverse",
    "skew",
    "slip_ratio",
    "SlipReflexConfig",
    "SpatialTransform",
    "LinkContactForceEstimator",
    "LinkContactSpec",
    "TendonAllocator",
    "hybrid_force_scale",
    "twist_from_screw",
    "twist_from_screw_coordinates",
    "twist_to_screw_coordinates",
    "utah_mit_hand",
    "virtual_coefficient",
    "wrench_from_screw",
    "__version__",
]


from . import slip  # noqa: E402  (seed 000: the controlled-slip analysis)

def data_path(*parts: str) -> Path:
    """Path of a bundled model file, e.g. ``data_path("objects", "block.urdf")``.

    The files are installed with the package (dexhand/urdf); a build used from the
    source tree falls back to the repository's urdf/ folder.
    """
    installed = Path(__file__).resolve().parent / "urdf"
    base = installed if installed.is_dir() else Path(default_urdf_path()).parent
    path = base.joinpath(*parts)
    if not path.exists():
        raise FileNotFoundError(f"no bundled model file {path}")
    return path


def utah_mit_hand() -> HandModel:
    """The bundled Utah-MIT hand (urdf/utah_mit_hand.urdf and its tendon file)."""
    return HandModel.from_urdf(str(data_path("utah_mit_hand.urdf")))


# Seed 001 (enveloping grasps) and seed 002 (several objects): their own namespaces.
from . import envelop, multi_object  # noqa: E402
