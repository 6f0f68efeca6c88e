#pragma once
/// \file
/// Preferred twists under an external wrench and the motion they leave (seed 000
/// sec. 3.2): Tp = {t : we . t > 0} (eq. 3.1), T = Tp intersected with the permissible
/// twists (eq. 3.2): empty (the object is held), a single twist up to a positive scale
/// (a unique, controllable slip), or more (the geometry alone does not tell the motion).

#include <vector>

#include "dexhand/slip/twist_cone.hpp"

namespace dexhand::slip {

/// Seed 000 sec. 3.2: what T = Tp n T[c1..cm] contains.
enum class SlipOutcome {
  kHeld = 0,       ///< T is empty
  kUniqueTwist,    ///< T is one ray: the object moves along \ref SlipMotion::twist
  kMultipleTwists  ///< T holds twists of more than one direction
};

/// Short name ("held", "unique twist", "multiple twists").
const char* slip_outcome_name(SlipOutcome outcome);

/// The result of eq. 3.2.
struct SlipMotion {
  SlipOutcome outcome = SlipOutcome::kHeld;
  /// For kUniqueTwist: the unit twist [v; w] of T (reference frame); zero otherwise.
  Twist twist = Twist::Zero();
  /// Generators of the closure of T (the permissible twists with we . t >= 0).
  ConeGenerators closure;
};

/// \brief Seed 000 eq. 3.1 (closed): the half-space {t : we . t >= 0} as a cone; eq. 3.1
/// itself is its interior. A zero wrench gives the whole space.
TwistCone preferred_twists(const Wrench& external_wrench);

/// \brief Seed 000 eq. 3.2: the motion left to an object with permissible twists
/// \p permissible under the external wrench \p external_wrench (reference frame, [f; m]).
/// Exact: the cone of the closure of T is enumerated in rationals and the sign of
/// we . g is exact for each generator g. T is empty iff we . g = 0 for every generator;
/// T is a single ray iff that closure is exactly one ray with we . r > 0.
SlipMotion slip_motion(const TwistCone& permissible, const Wrench& external_wrench);

/// \brief Seed 000 eq. 3.3: the indices of the candidate external wrenches whose virtual
/// coefficient with the desired twist \p desired is the largest (ties within \p tol, W).
/// \throws std::invalid_argument if \p candidates is empty.
std::vector<int> optimal_external_wrench(const std::vector<Wrench>& candidates,
                                         const Twist& desired, double tol = 0.0);

}  // namespace dexhand::slip
