#pragma once
/// \file
/// Fingertip contact geometry: the closest point between a fingertip sphere and an
/// object primitive (its inward normal and the gap), and the Jacobian of the fingertip
/// point that touches the object. Geometry only: whether a finger is in contact is the
/// ContactTracker's decision (control/), on the estimated forces.

#include <Eigen/Geometry>

#include "dexhand/model/hand_model.hpp"
#include "dexhand/model/object_model.hpp"

namespace dexhand {

/// Closest-point geometry between a fingertip sphere and an object primitive.
struct FingertipContact {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();   ///< on the object surface, palm frame (m)
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX(); ///< inward: from the finger into the object
  double gap = 0.0;  ///< surface distance minus the fingertip radius (m); < 0 = penetrating
};

/// \brief Closest point of \p object (at pose \p object_pose, palm frame) to a sphere of
/// \p radius centred at \p centre (palm frame).
/// @note Real-time safe: no allocation, no locks, no I/O.
FingertipContact fingertip_contact(const ObjectModel& object, const Eigen::Isometry3d& object_pose,
                                   const Eigen::Vector3d& centre, double radius) noexcept;

/// \brief Linear Jacobian (3 x 4, m/rad, palm frame) of the fingertip point that touches
/// the object: the tip sphere's centre plus \p radius times the inward \p normal,
/// Jc = Jv - [r]x Jw with r = radius * normal.
/// \param[in] tip_jacobian the fingertip Jacobian [linear; angular] at the sphere's centre (6 x 4)
/// @note Real-time safe: no allocation, no locks, no I/O.
Eigen::Matrix<double, 3, kJointsPerFinger> contact_point_jacobian(
    const FingerJacobian& tip_jacobian, const Eigen::Vector3d& normal, double radius) noexcept;

}  // namespace dexhand
