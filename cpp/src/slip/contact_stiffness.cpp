#include "dexhand/slip/contact_stiffness.hpp"

#include <stdexcept>
#include <string>

#include <Eigen/LU>

namespace dexhand::slip {

Matrix6d reference_stiffness(const SpatialTransform& frame, const FingertipStiffness& k) {
  const Matrix6d X = frame.wrench_matrix();
  return X * k.asDiagonal() * X.transpose();  // eq. 5.2
}

ContactWrenches contact_wrenches(const std::vector<SpatialTransform>& frames,
                                 const std::vector<FingertipStiffness>& stiffness,
                                 const Wrench& external_wrench,
                                 const std::vector<Wrench>& grasp_wrenches) {
  if (frames.size() != stiffness.size()) {
    throw std::invalid_argument("contact_wrenches: " + std::to_string(frames.size()) +
                                " contact frames but " + std::to_string(stiffness.size()) +
                                " stiffnesses");
  }
  if (!grasp_wrenches.empty() && grasp_wrenches.size() != frames.size()) {
    throw std::invalid_argument("contact_wrenches: " + std::to_string(frames.size()) +
                                " contact frames but " + std::to_string(grasp_wrenches.size()) +
                                " grasp wrenches");
  }
  if (!external_wrench.allFinite()) {
    throw std::invalid_argument("contact_wrenches: the external wrench is not finite");
  }
  ContactWrenches out;
  for (size_t i = 0; i < frames.size(); ++i) {
    if (!stiffness[i].allFinite() || (stiffness[i].array() < 0.0).any()) {
      throw std::invalid_argument("contact_wrenches: stiffness of contact " + std::to_string(i) +
                                  " is not finite or is negative");
    }
    if (!grasp_wrenches.empty() && !grasp_wrenches[i].allFinite()) {
      throw std::invalid_argument("contact_wrenches: grasp wrench of contact " +
                                  std::to_string(i) + " is not finite");
    }
    out.stiffness += reference_stiffness(frames[i], stiffness[i]);  // eq. 5.3
  }
  Eigen::FullPivLU<Matrix6d> lu(out.stiffness);
  lu.setThreshold(1e-12);
  if (lu.rank() < 6) {
    throw std::invalid_argument("contact_wrenches: the object stiffness K has rank " +
                                std::to_string(lu.rank()) +
                                " < 6, so the springs leave a freedom unresisted (eq. 5.6)");
  }
  out.displacement = lu.solve(external_wrench);  // eq. 5.6
  for (size_t i = 0; i < frames.size(); ++i) {
    const Twist ti = frames[i].inverse_apply_to_twist(out.displacement);  // eq. 5.7
    Wrench w = -(stiffness[i].asDiagonal() * ti);                         // eq. 5.8, on the object
    if (!grasp_wrenches.empty()) w += grasp_wrenches[i];                  // eq. 5.9
    out.contact_wrenches.push_back(w);
  }
  return out;
}

}  // namespace dexhand::slip
