#include "dexhand/control/tendon_force_estimator.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

namespace dexhand {

TendonForceEstimator::TendonForceEstimator(const TendonForceEstimatorConfig& config)
    : config_(config) {
  const double tc = config_.filter_hz > 0.0 ? 1.0 / (2.0 * M_PI * config_.filter_hz) : 0.0;
  alpha_ = config_.dt / (tc + config_.dt);
  reset();
}

void TendonForceEstimator::reset() noexcept {
  primed_ = false;
  for (int f = 0; f < kNumFingers; ++f) {
    raw_[f].setZero();
    filtered_[f].setZero();
    near_singular_[f] = false;
    sigma_min_[f] = 0.0;
  }
}

void TendonForceEstimator::update(const TendonMatrix& R, const TendonVector& tension,
                                  const JointVector& tau_model,
                                  const std::array<FingerJacobian, kNumFingers>& jacobians,
                                  const Eigen::Matrix<double, kNumJoints, kNumJoints>& mass) noexcept {
  // Seed 004 sec. 6: joint torque from the tendons, less what the finger's own
  // dynamics take, is what the fingertip force costs: tau_ext = Jv^T F.
  const JointVector tau = R * tension - tau_model;
  for (int f = 0; f < kNumFingers; ++f) {
    const int o = f * kJointsPerFinger;
    const Eigen::Matrix<double, 3, kJointsPerFinger> Jv = jacobians[f].topRows<3>();
    const Eigen::Matrix<double, kJointsPerFinger, 1> tau_f = tau.segment<kJointsPerFinger>(o);
    // Smallest singular value of Jv from the eigenvalues of Jv Jv^T (3 x 3).
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(Jv * Jv.transpose(),
                                                             Eigen::EigenvaluesOnly);
    const double s_min = std::sqrt(std::max(0.0, eig.eigenvalues()[0]));
    sigma_min_[f] = s_min;
    near_singular_[f] = s_min < config_.singular_threshold;
    double lambda2 = 0.0;
    if (near_singular_[f]) {
      const double r = s_min / config_.singular_threshold;
      lambda2 = (1.0 - r * r) * config_.max_damping * config_.max_damping;
    }
    const Eigen::Matrix<double, kJointsPerFinger, kJointsPerFinger> Minv =
        mass.block<kJointsPerFinger, kJointsPerFinger>(o, o).ldlt().solve(
            Eigen::Matrix<double, kJointsPerFinger, kJointsPerFinger>::Identity());
    // Damping scaled into the units of Jv M^-1 Jv^T (1/kg).
    const double scale = Minv.trace() / kJointsPerFinger;
    const Eigen::Matrix3d A =
        Jv * Minv * Jv.transpose() + lambda2 * scale * Eigen::Matrix3d::Identity();
    raw_[f] = A.ldlt().solve(Jv * (Minv * tau_f));
    filtered_[f] = primed_ ? Eigen::Vector3d(filtered_[f] + alpha_ * (raw_[f] - filtered_[f]))
                           : raw_[f];
  }
  primed_ = true;
}

}  // namespace dexhand
