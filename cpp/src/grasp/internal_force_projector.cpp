#include "dexhand/grasp/internal_force_projector.hpp"

#include <algorithm>

#include "dexhand/spatial/spatial_transform.hpp"

namespace dexhand {

PalmGraspMatrix palm_grasp_matrix(const std::array<Eigen::Vector3d, kNumFingers>& points,
                                  unsigned mask, const Eigen::Vector3d& origin) noexcept {
  PalmGraspMatrix G = PalmGraspMatrix::Zero();
  for (int f = 0; f < kNumFingers; ++f) {
    if (!(mask & (1u << f))) continue;
    G.block<3, 3>(0, 3 * f).setIdentity();
    G.block<3, 3>(3, 3 * f) = skew(points[f] - origin);
  }
  return G;
}

InternalForceProjector::InternalForceProjector(const PalmGraspMatrix& G) noexcept : G_(G) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(G_ * G_.transpose());
  Eigen::Matrix<double, 6, 1> inv = Eigen::Matrix<double, 6, 1>::Zero();
  const double tol = 1e-9 * std::max(1.0, eig.eigenvalues().maxCoeff());
  for (int i = 0; i < 6; ++i) inv[i] = eig.eigenvalues()[i] > tol ? 1.0 / eig.eigenvalues()[i] : 0.0;
  // Built as a new matrix, then copied: assigning the product to the member directly
  // takes Eigen's aliasing-safe path, which rounds differently (1 ulp) from the
  // controller's former local computation, and the lock-step runs would no longer be
  // bit-identical.
  const Eigen::Matrix<double, 6, 6> pinv =
      eig.eigenvectors() * inv.asDiagonal() * eig.eigenvectors().transpose();
  GGt_pinv_ = pinv;
}

}  // namespace dexhand
