#include "dexhand/control/tendon_allocator.hpp"

#include <Eigen/LU>
#include <stdexcept>
#include <string>

namespace dexhand {

TendonAllocator::TendonAllocator(const HandModel& model, double pretension)
    : t_max_(model.tension_max()), pretension_(pretension) {
  const TendonMatrix& R = model.tendon_matrix();
  Eigen::Matrix<double, kNumJoints, kNumJoints> A;
  for (int j = 0; j < kNumJoints; ++j) {
    A.col(j) = R.col(2 * j);
    if ((R.col(2 * j) + R.col(2 * j + 1)).cwiseAbs().maxCoeff() > 1e-12) {
      throw std::invalid_argument("TendonAllocator: tendon " + model.tendon_names()[2 * j + 1] +
                                  " is not the mirror of " + model.tendon_names()[2 * j] +
                                  " (equal and opposite moment arms); this routing needs a "
                                  "general allocator");
    }
  }
  Eigen::FullPivLU<Eigen::Matrix<double, kNumJoints, kNumJoints>> lu(A);
  if (lu.rank() < kNumJoints) {
    throw std::invalid_argument("TendonAllocator: the flexor columns of R are singular");
  }
  A_inv_ = lu.inverse();
  for (int k = 0; k < kNumTendons; ++k) {
    if (!(pretension >= model.tension_min()[k] && pretension < model.tension_max()[k])) {
      throw std::invalid_argument("TendonAllocator: pretension " + std::to_string(pretension) +
                                  " N is outside the limits of tendon " +
                                  model.tendon_names()[k]);
    }
  }
}

bool TendonAllocator::allocate(const JointVector& tau, TendonVector& T) const noexcept {
  const JointVector d = A_inv_ * tau;  // T_flexor - T_extensor per joint
  bool within = true;
  for (int j = 0; j < kNumJoints; ++j) {
    double tf = pretension_ + (d[j] > 0.0 ? d[j] : 0.0);
    double te = pretension_ + (d[j] < 0.0 ? -d[j] : 0.0);
    if (tf > t_max_[2 * j]) { tf = t_max_[2 * j]; within = false; }
    if (te > t_max_[2 * j + 1]) { te = t_max_[2 * j + 1]; within = false; }
    T[2 * j] = tf;
    T[2 * j + 1] = te;
  }
  return within;
}

}  // namespace dexhand
