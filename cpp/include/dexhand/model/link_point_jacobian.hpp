#pragma once
/// \file
/// The Jacobian of a point fixed to any link of a finger, not only the fingertip: what
/// a contact on an inner link needs (seed 001 eq. 1-2, enveloping grasps). Off the
/// real-time path (it walks the KDL chain and allocates nothing big, but throws).

#include <string>

#include <Eigen/Core>

#include "dexhand/model/hand_model.hpp"

namespace dexhand {

struct LinkPointJacobian {
  int finger = -1;  ///< finger whose chain carries the link
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  ///< the point in the palm frame (m)
  /// 3 x 4, palm frame (m/rad): linear velocity of the point per joint velocity of the
  /// finger (abd, mcp, pip, dip); zero for joints after the link.
  Eigen::Matrix<double, 3, kJointsPerFinger> jacobian =
      Eigen::Matrix<double, 3, kJointsPerFinger>::Zero();
};

/// A finger link found once by name (off the loop), for the allocation-free form below.
struct LinkRef {
  int finger = -1;   ///< finger whose chain carries the link
  int segment = -1;  ///< the link's segment index on that chain
};

/// \brief The finger chain and segment of URDF link \p link_name.
/// \throws std::invalid_argument naming the link if no finger chain has it.
LinkRef find_link(const HandModel& model, const std::string& link_name);

/// \brief The same Jacobian as link_point_jacobian() for a link found by find_link(),
/// written into \p point (palm frame, m), \p jacobian (3 x 4, m/rad) and \p rotation (the
/// link frame's orientation in the palm frame, for normals fixed to the link).
/// Preconditions (not checked): \p link from find_link() on \p model, finite q and point.
/// @note Real-time safe: no allocation, no exception.
void link_point_jacobian_into(const HandModel& model, const JointVector& q, const LinkRef& link,
                              const Eigen::Vector3d& point_in_link, Eigen::Vector3d& point,
                              Eigen::Matrix<double, 3, kJointsPerFinger>& jacobian,
                              Eigen::Matrix3d& rotation) noexcept;

/// \brief Jacobian of a point on link \p link_name (a URDF link on one of the fingers'
/// chains, e.g. "index_middle", "index_tip") at joint positions \p q.
/// \param[in] point_in_link the point in the link's frame (m)
/// \throws std::invalid_argument if no finger chain has that link, or q or the point
///         is not finite.
LinkPointJacobian link_point_jacobian(const HandModel& model, const JointVector& q,
                                      const std::string& link_name,
                                      const Eigen::Vector3d& point_in_link);

}  // namespace dexhand
