"""Seed 002 (Harada and Kaneko, *Manipulation of Multiple Objects under Rolling
Contacts*), thin over the C++.

A planar or spatial grasp of several objects from objects, finger-object and
object-object contacts (``MultiObjectGrasp``), with the motion constraint of eq. 1-3
(``D_L``, ``D_B``, ``D_O``), ``motion_dimension()`` (I_M, Def. 1),
``internal_force_dimensions()`` ((I_I, I_IO), Def. 2), ``condition_1()`` (eq. 7),
``condition_2()`` (eq. 12), ``condition_3()`` (eq. 16-19, exact LPs), and the four
grasps of table 1 (``table1_grasp('a'..'d')``), and the controller of eq. 22-24
(``RollingController``).
"""

from __future__ import annotations

from ._core import (
    Condition3Result,
    FingerObjectContact,
    GraspObject,
    GraspSpace,
    MultiObjectGrasp,
    ObjectObjectContact,
    RollingController,
    table1_grasp,
)

__all__ = [
    "Condition3Result",
    "FingerObjectContact",
    "GraspObject",
    "GraspSpace",
    "MultiObjectGrasp",
    "ObjectObjectContact",
    "RollingController",
    "table1_grasp",
]
