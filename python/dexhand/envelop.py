"""Seed 001 (Harada and Kaneko, *Manipulation of 3D Enveloped Object*), thin over the C++.

Polyhedral friction cones (fig. 2), the contact force set of a T-finger for given
joint torques with its exact vertices and extreme rays (eq. 7-9, cddlib in GMP
rationals), the T-total force/moment sets (eq. 10-13), Theorem 1's torque set T_c
(eq. 14-18), Theorem 2's sufficient condition for positive manipulation along a
P-finger, and the sphere example of sec. 4.2 (our construction of fig. 8).
"""

from __future__ import annotations

from ._core import (
    ContactForceSet,
    DesiredRegion,
    FingerContacts,
    LinearProgramResult,
    LpStatus,
    ManipulationCheck,
    PolyhedronGenerators,
    ProjectionPlane,
    SphereEnvelopExample,
    TorqueSetMembership,
    TotalForceSet,
    contact_force_set,
    desired_region,
    exact_lp_maximize,
    link_point_jacobian,
    polyhedral_cone_span,
    polyhedron_generators,
    positive_manipulation,
    revolute_point_jacobian,
    sphere_envelop_example,
    torque_set_membership,
    total_force_set,
    total_wrench_map,
)

__all__ = [
    "ContactForceSet",
    "DesiredRegion",
    "FingerContacts",
    "LinearProgramResult",
    "LpStatus",
    "ManipulationCheck",
    "PolyhedronGenerators",
    "ProjectionPlane",
    "SphereEnvelopExample",
    "TorqueSetMembership",
    "TotalForceSet",
    "contact_force_set",
    "desired_region",
    "exact_lp_maximize",
    "link_point_jacobian",
    "polyhedral_cone_span",
    "polyhedron_generators",
    "positive_manipulation",
    "revolute_point_jacobian",
    "sphere_envelop_example",
    "torque_set_membership",
    "total_force_set",
    "total_wrench_map",
]
