#include "dexhand/envelop/finger_contacts.hpp"

#include <stdexcept>
#include <string>

namespace dexhand {

void check_finger_contacts(const FingerContacts& finger, const char* what) {
  const std::string w(what);
  if (finger.contacts.empty()) {
    throw std::invalid_argument(w + ": finger has no contact (empty contact set)");
  }
  if (finger.jacobian.cols() < 1) {
    throw std::invalid_argument(w + ": finger Jacobian has no joint column");
  }
  if (finger.jacobian.rows() != 3 * finger.num_contacts()) {
    throw std::invalid_argument(w + ": Jacobian has " + std::to_string(finger.jacobian.rows()) +
                                " rows, expected 3 x " + std::to_string(finger.num_contacts()) +
                                " contacts");
  }
  if (!finger.jacobian.allFinite()) {
    throw std::invalid_argument(w + ": non-finite entry in the Jacobian");
  }
}

Eigen::MatrixXd revolute_point_jacobian(const Eigen::Matrix3Xd& joint_origins,
                                        const Eigen::Matrix3Xd& joint_axes, int link,
                                        const Eigen::Vector3d& point) {
  const long s = joint_axes.cols();
  if (s < 1 || joint_origins.cols() != s) {
    throw std::invalid_argument("revolute_point_jacobian: " + std::to_string(s) + " axes and " +
                                std::to_string(joint_origins.cols()) + " origins");
  }
  if (link < 0 || link >= s) {
    throw std::invalid_argument("revolute_point_jacobian: link " + std::to_string(link) +
                                " out of range [0, " + std::to_string(s) + ")");
  }
  if (!joint_origins.allFinite() || !joint_axes.allFinite() || !point.allFinite()) {
    throw std::invalid_argument("revolute_point_jacobian: non-finite input");
  }
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(3, s);
  for (long k = 0; k <= link; ++k) {
    const double norm = joint_axes.col(k).norm();
    if (norm < 1e-12) {
      throw std::invalid_argument("revolute_point_jacobian: joint axis " + std::to_string(k) +
                                  " is zero");
    }
    const Eigen::Vector3d a = joint_axes.col(k) / norm;
    J.col(k) = a.cross(point - joint_origins.col(k));
  }
  return J;
}

}  // namespace dexhand
