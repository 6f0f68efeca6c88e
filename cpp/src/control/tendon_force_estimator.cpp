#include "dexhand/control/tendon_force_estimator.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

#include "dexhand/control/spd_inverse.hpp"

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
    JJt_[f].setZero();
  }
}

void TendonForceEstimator::update(const TendonMatrix& R, const TendonVector& tension,
                                  const JointVector& tau_model,
                                  const std::array<FingerJacobian, kNumFingers>& jacobians,
                                  const Eigen::Matrix<double, kNumJoints, kNumJoints>& mass) noexcept {
  std::array<Eigen::Matrix4d, kNumFingers> Minv;
  for (int f = 0; f < kNumFingers; ++f) {
    const int o = f * kJointsPerFinger;
    Minv[f] = spd_inverse(Eigen::Matrix4d(mass.block<kJointsPerFinger, kJointsPerFinger>(o, o)));
  }
  update_from_inverse(R, tension, tau_model, jacobians, Minv);
}

void TendonForceEstimator::update_from_inverse(
    const TendonMatrix& R, const TendonVector& tension, const JointVector& tau_model,
    const std::array<FingerJacobian, kNumFingers>& jacobians,
    const std::array<Eigen::Matrix4d, kNumFingers>& mass_inverse) noexcept {
  // Seed 004 sec. 6: joint torque from the tendons, less what the finger's own
  // dynamics take, is what the fingertip force costs: tau_ext = Jv^T F.
  const JointVector tau = R * tension - tau_model;
  const double t2 = config_.singular_threshold * config_.singular_threshold;
  for (int f = 0; f < kNumFingers; ++f) {
    const int o = f * kJointsPerFinger;
    const Eigen::Matrix<double, 3, kJointsPerFinger> Jv = jacobians[f].topRows<3>();
    const Eigen::Matrix<double, kJointsPerFinger, 1> tau_f = tau.segment<kJointsPerFinger>(o);
    // sigma_min(Jv) < threshold  <=>  lambda_min(Jv Jv^T) < threshold^2  <=>
    // Jv Jv^T - threshold^2 I is not positive definite: a 3 x 3 Cholesky decides it, and
    // the eigensolver runs only for a finger that is near-singular (its sigma_min sets the
    // damping) or when sigma_min() is asked for.
    JJt_[f] = Jv * Jv.transpose();
    double lambda2 = 0.0;
    near_singular_[f] = config_.singular_threshold > 0.0 && JJt_[f].allFinite() &&
                        !spd_positive_definite(Eigen::Matrix3d(JJt_[f] - t2 * Eigen::Matrix3d::Identity()));
    if (near_singular_[f]) {
      const double r = smallest_singular_value(JJt_[f]) / config_.singular_threshold;
      lambda2 = (1.0 - r * r) * config_.max_damping * config_.max_damping;
    }
    const Eigen::Matrix4d& Minv = mass_inverse[f];
    // Damping scaled into the units of Jv M^-1 Jv^T (1/kg).
    const double scale = Minv.trace() / kJointsPerFinger;
    const Eigen::Matrix<double, kJointsPerFinger, 3> MinvJt = Minv * Jv.transpose();
    Eigen::Matrix3d A = Jv * MinvJt;
    A.diagonal().array() += lambda2 * scale;
    raw_[f] = spd_inverse(A) * (MinvJt.transpose() * tau_f);
    filtered_[f] = primed_ ? Eigen::Vector3d(filtered_[f] + alpha_ * (raw_[f] - filtered_[f]))
                           : raw_[f];
  }
  primed_ = true;
}

double TendonForceEstimator::smallest_singular_value(const Eigen::Matrix3d& JJt) noexcept {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(JJt, Eigen::EigenvaluesOnly);
  return std::sqrt(std::max(0.0, eig.eigenvalues()[0]));
}

double TendonForceEstimator::sigma_min(int finger) const { return smallest_singular_value(JJt_[finger]); }

}  // namespace dexhand
