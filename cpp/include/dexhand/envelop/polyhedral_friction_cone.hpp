#pragma once
/// \file
/// Seed 001 eq. 3-4 and fig. 2: the friction cone of a contact approximated by an
/// L-faced polyhedral convex cone, f = V lambda, lambda >= 0, with V = [v^1 .. v^L] the
/// unit span vectors (edges) in the palm frame. Inscribed ("inner tangential", inside the
/// exact cone) or circumscribed ("outer tangential", containing it): the geometry of
/// grasp/friction_cone.hpp's pyramids, whose edges are reused here.

#include <Eigen/Core>

#include "dexhand/grasp/contact.hpp"
#include "dexhand/grasp/friction_cone.hpp"

namespace dexhand {

/// \brief The span matrix V_ij (3 x L, palm frame, unit columns) of seed 001 eq. 4.
/// \param[in] contact a hard-finger contact (point contact with friction, mu > 0)
/// \param[in] sides   L >= 3
/// \param[in] kind    inscribed or circumscribed
/// \throws std::invalid_argument if the contact is not kHardFinger, mu <= 0 or L < 3.
Eigen::MatrixXd polyhedral_cone_span(const Contact& contact, int sides, PyramidKind kind);

/// \brief Block-diagonal V = diag(V_1 .. V_m) (3m x Lm) for several contacts (eq. 5).
/// \throws std::invalid_argument on an empty contact list, or as polyhedral_cone_span().
Eigen::MatrixXd polyhedral_cone_span(const std::vector<Contact>& contacts, int sides,
                                     PyramidKind kind);

}  // namespace dexhand
