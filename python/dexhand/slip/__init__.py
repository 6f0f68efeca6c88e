"""dexhand.slip: the controlled-slip analysis of seed 000 (Brock 1987, ch. 2-6).

Thin over the C++ library (cpp/include/dexhand/slip, bound as ``dexhand._core.slip``):
contact types and their unidirectional unit basis wrenches (fig. 2.2-2.3), twist
classification (eq. 2.25-2.27), permissible twists as exact polyhedral cones (eq. 2.48),
preferred twists and the motion they leave (eq. 3.1-3.2), the gravity strategy
(eq. 3.5-3.7), grasp force parameterisation (eq. 4.6-4.27), contact wrenches from
fingertip stiffness (eq. 5.1-5.9), Hertz contact and the contact type relation
(eq. 6.2-6.19), constraint states and their maps.

Conventions: twists are [v; w] (m/s, rad/s), wrenches [f; m] (N, N m), both in one
reference frame unless a function says "contact frame" (origin at the contact, z the
object's outward normal; the finger pushes along -z). Contact types may be given as
ContactType values or as the thesis's numbers (1 soft finger, 2 point with friction,
3 point without friction, 4 no contact; 5-8 the non-fingertip types).
"""

from __future__ import annotations

from typing import Iterable, Sequence

import numpy as np

from .._core import slip as _s

ConeGenerators = _s.ConeGenerators
ConstraintStateMap = _s.ConstraintStateMap
ContactType = _s.ContactType
ContactWrenches = _s.ContactWrenches
GraspForce = _s.GraspForce
GravityAngles = _s.GravityAngles
LocalSurface = _s.LocalSurface
MagnitudeInterval = _s.MagnitudeInterval
SlipContact = _s.SlipContact
SlipGrasp = _s.SlipGrasp
SlipMotion = _s.SlipMotion
SlipOutcome = _s.SlipOutcome
StateMotion = _s.StateMotion
TwistCone = _s.TwistCone

all_constraint_states = _s.all_constraint_states
classify_twist = _s.classify_twist
constraint_state_code = _s.constraint_state_code
contact_frame = _s.contact_frame
contact_type_from_wrench = _s.contact_type_from_wrench
coulomb_contact_type_2d = _s.coulomb_contact_type_2d
finite_clearance = _s.finite_clearance
finite_motion_permitted = _s.finite_motion_permitted
fingertip_contact_types = _s.fingertip_contact_types
grasp_permissible_twists = _s.grasp_permissible_twists
gravity_hand_rotation = _s.gravity_hand_rotation
gravity_strategy_angles = _s.gravity_strategy_angles
gravity_wrench = _s.gravity_wrench
gravity_work = _s.gravity_work
hertz_compliance = _s.hertz_compliance
hertz_contact_radius = _s.hertz_contact_radius
hertz_max_twisting_moment = _s.hertz_max_twisting_moment
hertz_peak_pressure = _s.hertz_peak_pressure
hertz_twisting_coefficient = _s.hertz_twisting_coefficient
internal_force_dimension = _s.internal_force_dimension
make_slip_contact = _s.make_slip_contact
optimal_external_wrench = _s.optimal_external_wrench
planar_motion_cone = _s.planar_motion_cone
slip_motion = _s.slip_motion
state_motion = _s.state_motion


def contact_type(value: ContactType | int) -> ContactType:
    """A ContactType from itself or from its number 1..8 (ValueError naming the number)."""
    if isinstance(value, ContactType):
        return value
    return _s.contact_type(int(value))


def _state(state: Iterable[ContactType | int]) -> list[ContactType]:
    return [contact_type(c) for c in state]


def basis_wrenches(contact_type_: ContactType | int) -> list[np.ndarray]:
    """Fig. 2.2-2.3: the unidirectional unit basis wrenches (6-vectors, contact frame)."""
    return [np.asarray(w) for w in _s.basis_wrenches(contact_type(contact_type_))]


def constraint_state_string(state: Iterable[ContactType | int]) -> str:
    """'[1, 1, 3]'."""
    return _s.constraint_state_string(_state(state))


def permissible_twists(points, normals, state: Sequence[ContactType | int]) -> TwistCone:
    """Eq. 2.48: the exact cone of permissible twists of contacts at ``points`` (N x 3)
    with outward ``normals`` (N x 3) in constraint ``state`` (N types)."""
    return _s.permissible_twists(np.atleast_2d(points), np.atleast_2d(normals), _state(state))


def preferred_twists(external_wrench, permissible: TwistCone | None = None):
    """Eq. 3.1 without ``permissible``: the (closed) cone of preferred twists.
    With it, eq. 3.2: the SlipMotion T = Tp n permissible (held / unique / multiple)."""
    if permissible is None:
        return _s.preferred_twist_cone(np.asarray(external_wrench, dtype=float))
    return _s.slip_motion(permissible, np.asarray(external_wrench, dtype=float))


def grasp_force(points, normals, magnitude: float, focus=None,
                focus_at_infinity: bool = False) -> GraspForce:
    """Eq. 4.6-4.14 (two contacts, no focus) or 4.17-4.26 (three contacts, a focus in the
    grasp plane or, with ``focus_at_infinity``, a direction): the full GraspForce."""
    points = np.asarray(points, dtype=float)
    normals = np.asarray(normals, dtype=float)
    if points.shape == (2, 3):
        if focus is not None:
            raise ValueError("grasp_force: two contacts take no focus (eq. 4.6-4.14)")
        return _s.grasp_force_two_full(points, normals, magnitude)
    if points.shape == (3, 3):
        if focus is None:
            raise ValueError("grasp_force: three contacts need a focus (eq. 4.17-4.26)")
        return _s.grasp_force_three_full(points, normals, np.asarray(focus, dtype=float),
                                         magnitude, focus_at_infinity)
    raise ValueError(f"grasp_force: points must be 2 x 3 or 3 x 3, got {points.shape}")


def grasp_force_two(points, normals, magnitude: float) -> np.ndarray:
    """Eq. 4.6-4.14: the two contact forces (2 x 3, N) of a squeeze of ``magnitude``."""
    return np.asarray(grasp_force(points, normals, magnitude).forces)


def grasp_force_three(points, normals, focus, magnitude: float,
                      focus_at_infinity: bool = False) -> np.ndarray:
    """Eq. 4.17-4.26: the three contact forces (3 x 3, N) for a grasp force ``focus`` and
    ``magnitude`` (m_1 + m_2 + m_3)."""
    return np.asarray(grasp_force(points, normals, magnitude, focus, focus_at_infinity).forces)


def contact_wrenches(points, normals, stiffness, external_wrench,
                     grasp_wrenches=()) -> ContactWrenches:
    """Eq. 5.1-5.9: contact-frame wrenches of fingertips with diagonal ``stiffness`` (N x 6:
    k_x, k_y, k_z in N/m, then rotational N m/rad) under ``external_wrench`` plus the grasp
    force's contact-frame wrenches."""
    return _s.contact_wrenches(np.atleast_2d(points), np.atleast_2d(normals),
                               [np.asarray(k, dtype=float) for k in stiffness],
                               np.asarray(external_wrench, dtype=float),
                               [np.asarray(w, dtype=float) for w in grasp_wrenches])


def constraint_state(grasp: SlipGrasp, grasp_wrenches, external_wrench) -> list[int]:
    """Eq. 5.9 + 6.17: the constraint state [c1..cm] as the thesis's numbers."""
    s = _s.constraint_state(grasp, [np.asarray(w, dtype=float) for w in grasp_wrenches],
                            np.asarray(external_wrench, dtype=float))
    return [int(c.value) for c in s]


def constraint_state_map(grasp: SlipGrasp, unit_grasp_wrenches, magnitudes,
                         external_wrenches) -> ConstraintStateMap:
    """The constraint state (codes: [2, 3] -> 23) and its motion for every external wrench
    (rows) and grasp force magnitude (columns); ``unit_grasp_wrenches`` are the contact-frame
    grasp wrenches of magnitude 1."""
    return _s.constraint_state_map(grasp, [np.asarray(w, dtype=float) for w in unit_grasp_wrenches],
                                   [float(m) for m in magnitudes],
                                   [np.asarray(w, dtype=float) for w in external_wrenches])


def grasp_force_range(grasp: SlipGrasp, unit_grasp_wrenches, external_wrench,
                      desired: Sequence[ContactType | int], lo: float, hi: float
                      ) -> list[tuple[float, float]]:
    """The inverse question: the grasp force magnitudes in [lo, hi] at which the grasp is in
    the ``desired`` state (and so makes that slip and no other), as (lo, hi) intervals."""
    out = _s.grasp_force_range(grasp, [np.asarray(w, dtype=float) for w in unit_grasp_wrenches],
                               np.asarray(external_wrench, dtype=float), _state(desired), lo, hi)
    return [(i.lo, i.hi) for i in out]


def narrow_by_finite_motion(grasp: SlipGrasp, state: Sequence[ContactType | int],
                            motion: SlipMotion, tol: float = 1e-12) -> np.ndarray | None:
    """Seed 000 eq. 2.42 on a "more than one twist" result (eq. 3.2): of the generators of
    ``motion``'s T (its rays, and both signs of its lineality vectors), those whose finite
    motion (at grasp.finite_step) every touching contact's local surface permits, with a
    clearance tolerance ``tol`` (m) for rounding. Returns the unit twist left if exactly one
    direction is left, else None.

    Not exact for the whole cone: only its generators are checked (a twist inside T that is
    a combination of blocked generators could be permitted, and the other way round). For
    two sliding contacts on flat parallel faces (the sec. 7.2 block, [3, 3]) it leaves the
    slide: a rotation about the contact line penetrates both faces at second order."""
    state = _state(state)
    cands = [np.asarray(r) for r in motion.closure.rays]
    for v in motion.closure.lineality:
        cands += [np.asarray(v), -np.asarray(v)]
    touching = [c for c, t in zip(grasp.contacts, state) if t != ContactType.NO_CONTACT]
    left: list[np.ndarray] = []
    for t in cands:
        n = np.linalg.norm(t)
        if n < 1e-12:
            continue
        t = t / n
        if all(_s.finite_motion_permitted(c.surface, c.frame, t, grasp.finite_step, 8, tol)
               for c in touching) and not any(np.allclose(t, u, atol=1e-9) for u in left):
            left.append(t)
    return left[0] if len(left) == 1 else None


__all__ = [
    "ConeGenerators", "ConstraintStateMap", "ContactType", "ContactWrenches", "GraspForce",
    "GravityAngles", "LocalSurface", "MagnitudeInterval", "SlipContact", "SlipGrasp",
    "SlipMotion", "SlipOutcome", "StateMotion", "TwistCone",
    "all_constraint_states", "basis_wrenches", "classify_twist", "constraint_state",
    "constraint_state_code", "constraint_state_map", "constraint_state_string", "contact_frame",
    "contact_type", "contact_type_from_wrench", "contact_wrenches", "coulomb_contact_type_2d",
    "finite_clearance", "finite_motion_permitted", "fingertip_contact_types", "grasp_force",
    "grasp_force_range", "grasp_force_three", "grasp_force_two", "grasp_permissible_twists",
    "gravity_hand_rotation", "narrow_by_finite_motion",
    "gravity_strategy_angles", "gravity_work", "gravity_wrench", "hertz_compliance",
    "hertz_contact_radius", "hertz_max_twisting_moment", "hertz_peak_pressure",
    "hertz_twisting_coefficient", "internal_force_dimension", "make_slip_contact",
    "optimal_external_wrench", "permissible_twists", "planar_motion_cone", "preferred_twists",
    "slip_motion", "state_motion",
]
