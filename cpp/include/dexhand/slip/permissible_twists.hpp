#pragma once
/// \file
/// Permissible twists (seed 000 sec. 2.4.4 and 2.7): the infinitesimal motions of an
/// object that do no negative virtual work against any unidirectional basis wrench of
/// its contacts, for one contact (eq. 2.28-2.31) and for a grasp in a constraint state
/// [c1..cm] (eq. 2.47-2.48), as exact polyhedral cones.

#include <string>
#include <vector>

#include "dexhand/slip/contact_type.hpp"
#include "dexhand/slip/twist_cone.hpp"
#include "dexhand/spatial/spatial_transform.hpp"

namespace dexhand::slip {

/// Seed 000 eq. 2.47: a constraint state, one contact type per contact.
using ConstraintState = std::vector<ContactType>;

/// "[1, 1, 3]": the thesis's notation (contact type numbers).
std::string constraint_state_string(const ConstraintState& state);

/// \brief Every constraint state of \p num_contacts contacts over \p types (sec. 2.6:
/// types.size()^num_contacts of them, e.g. 4^3 = 64 for three fingertips), in
/// lexicographic order of \p types.
/// \throws std::invalid_argument if num_contacts < 0 or the count exceeds 2^20.
std::vector<ConstraintState> all_constraint_states(int num_contacts,
                                                   const std::vector<ContactType>& types);

/// \brief Seed 000 eq. 2.28: the basis wrenches of \p type at the contact frame \p frame
/// (written in the reference frame), as rows (k x 6) in the reference frame: w_j = T_i w_cj.
ConeRows contact_wrench_rows(const SpatialTransform& frame, ContactType type);

/// \brief Seed 000 eq. 2.30-2.31: the permissible twists (reference frame) of an object
/// touched at \p frame by a contact of \p type.
TwistCone permissible_twists(const SpatialTransform& frame, ContactType type);

/// \brief Seed 000 eq. 2.48: the permissible twists of an object in the constraint state
/// \p state at contacts \p frames (the intersection over the contacts).
/// \throws std::invalid_argument if the sizes differ.
TwistCone permissible_twists(const std::vector<SpatialTransform>& frames,
                             const ConstraintState& state);

}  // namespace dexhand::slip
