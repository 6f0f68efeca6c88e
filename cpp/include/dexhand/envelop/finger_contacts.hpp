#pragma once
/// \file
/// The contacts of one finger on an enveloped object, anywhere on its links (seed 001
/// sec. 3.1, eq. 1-2): the contacts j = 1..m and the stacked contact Jacobian
/// J_i = [J_i1; ..; J_im] (3m x s), J_ij the linear-velocity Jacobian of the link point
/// at contact j, so that the joint torques balance the contact forces: tau_i = J_i^T f_i.

#include <vector>

#include <Eigen/Core>

#include "dexhand/grasp/contact.hpp"

namespace dexhand {

struct FingerContacts {
  /// Contacts in the palm (world) frame, normals pointing into the object.
  std::vector<Contact> contacts;
  /// 3m x s, palm frame (m/rad); rows 3j..3j+2 belong to contact j.
  Eigen::MatrixXd jacobian;

  int num_contacts() const { return static_cast<int>(contacts.size()); }
  int num_joints() const { return static_cast<int>(jacobian.cols()); }
};

/// \brief Check a finger at an API boundary.
/// \throws std::invalid_argument naming \p what: no contact, no joint, a Jacobian that
///         is not 3m x s, or a non-finite entry.
void check_finger_contacts(const FingerContacts& finger, const char* what);

/// \brief Linear-velocity Jacobian (3 x s) of a point on link \p link of a serial chain
/// of s revolute joints: column k = a_k x (p - o_k) for k <= link, zero beyond (a contact
/// on link k does not move with the joints after it).
/// \param[in] joint_origins 3 x s, a point on each joint axis (m, palm frame)
/// \param[in] joint_axes    3 x s, unit axes (palm frame)
/// \param[in] link          index of the link carrying the point (0 = the link after
///                          joint 0), 0 <= link < s
/// \param[in] point         the point (m, palm frame)
/// \throws std::invalid_argument on sizes, link out of range, zero or non-finite axes.
Eigen::MatrixXd revolute_point_jacobian(const Eigen::Matrix3Xd& joint_origins,
                                        const Eigen::Matrix3Xd& joint_axes, int link,
                                        const Eigen::Vector3d& point);

}  // namespace dexhand
