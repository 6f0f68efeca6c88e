#pragma once
/// \file
/// Contact types and their unidirectional unit basis wrenches (seed 000 sec. 2.3,
/// fig. 2.2-2.3), written in the contact frame: origin at the contact point, z the
/// outward normal of the object's surface, x and y in the tangent plane. A wrench
/// [f; m] (N; N m) is the one the finger exerts on the object, so a pushing finger
/// gives f_z < 0 and the normal basis wrench is [0, 0, -1, 0, 0, 0].

#include <string>
#include <vector>

#include <Eigen/Core>

#include "dexhand/spatial/spatial_transform.hpp"
#include "dexhand/spatial/wrench.hpp"

namespace dexhand::slip {

/// Seed 000 sec. 2.3: the fingertip contact types keep the thesis's numbers (1 soft
/// finger, 2 point with friction, 3 point without friction, 4 no contact); the other
/// contact types of fig. 2.2-2.3 (not fingertip contacts) are numbered 5-8. The line
/// contacts lie along the contact frame's y axis (fig. 2.2 lists moments about x).
enum class ContactType : int {
  kSoftFinger = 1,
  kPointWithFriction = 2,
  kPointWithoutFriction = 3,
  kNoContact = 4,
  kPlaneWithFriction = 5,
  kLineWithFriction = 6,
  kPlaneWithoutFriction = 7,
  kLineWithoutFriction = 8,
};

/// The four fingertip contact types of sec. 2.3, in the thesis's order 1..4.
std::vector<ContactType> fingertip_contact_types();

/// \brief The contact type of number \p number (1..8, see ContactType).
/// \throws std::invalid_argument naming the number if it is not one.
ContactType contact_type_from_number(int number);

/// Short name ("soft finger", "point with friction", ...).
std::string contact_type_name(ContactType type);

/// \brief Seed 000 fig. 2.2-2.3: the unidirectional unit basis wrenches of \p type in the
/// contact frame (each a unit force or unit moment, [f; m]); their nonnegative
/// combinations are the wrenches the contact can transmit. Counts: plane with friction
/// 11, line with friction 9, soft finger 7, plane without friction 5, point with
/// friction 5, line without friction 3, point without friction 1, no contact 0.
std::vector<Wrench> basis_wrenches(ContactType type);

/// \brief A contact frame at \p point with z along the outward normal \p normal (both in
/// the reference frame, m). x is the unit projection onto the tangent plane of the
/// reference axis least aligned with the normal (x, then y, then z on ties), y = z x x;
/// seed 000 leaves this choice free (its appendix A is not in the text).
/// \throws std::invalid_argument if the point or normal is not finite or the normal is zero.
SpatialTransform contact_frame(const Eigen::Vector3d& point, const Eigen::Vector3d& normal);

}  // namespace dexhand::slip
