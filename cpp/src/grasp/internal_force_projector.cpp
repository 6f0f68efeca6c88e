#include "dexhand/grasp/internal_force_projector.hpp"

#include <algorithm>
#include <array>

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
  // The projector G^T (G G^T)^+ G depends on the row space of G only, which moments about
  // another point do not change: G = T G' with T = [I 0; [d]x I] and G' the grasp matrix
  // about the centroid c of the contacts (d = c - o, o the moment point of G). About the
  // centroid G' G'^T = diag(n I, M) with M = sum_f -[r_f]x^2 (r_f = p_f - c, the
  // contacts' inertia-like tensor), so only a 3 x 3 eigen-decomposition is needed, and
  // G^T K G = G'^T (G' G'^T)^+ G' with K = T^-T (G' G'^T)^+ T^-1. Eigenvalues of M below
  // 1e-9 max(1, lambda_max) are taken as zero (a two-finger pinch: the line's moment).
  // The fingers in use are the nonzero column blocks (palm_grasp_matrix); their points
  // and o are read back from G: block f is [I; [p_f - o]x].
  int n = 0;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  std::array<Eigen::Vector3d, kNumFingers> q;  // p_f - o
  std::array<bool, kNumFingers> used{};
  for (int f = 0; f < kNumFingers; ++f) {
    used[f] = G_(0, 3 * f) != 0.0;
    if (!used[f]) continue;
    q[f] = Eigen::Vector3d(G_(5, 3 * f + 1), G_(3, 3 * f + 2), G_(4, 3 * f));
    sum += q[f];
    ++n;
  }
  GGt_pinv_.setZero();
  if (n == 0) return;
  const Eigen::Vector3d d = sum / n;
  Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
  for (int f = 0; f < kNumFingers; ++f) {
    if (!used[f]) continue;
    const Eigen::Vector3d r = q[f] - d;
    M.noalias() += r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(M);
  const double tol = 1e-9 * std::max({1.0, static_cast<double>(n), eig.eigenvalues().maxCoeff()});
  Eigen::Vector3d inv = Eigen::Vector3d::Zero();
  for (int i = 0; i < 3; ++i) inv[i] = eig.eigenvalues()[i] > tol ? 1.0 / eig.eigenvalues()[i] : 0.0;
  const Eigen::Matrix3d Mp = eig.eigenvectors() * inv.asDiagonal() * eig.eigenvectors().transpose();
  // K = [I D; 0 I] diag(I/n, Mp) [I 0; -D I], D = [d]x (D^T = -D).
  const Eigen::Matrix3d D = skew(d);
  const Eigen::Matrix3d DMp = D * Mp;
  GGt_pinv_.topLeftCorner<3, 3>() = Eigen::Matrix3d::Identity() / n - DMp * D;
  GGt_pinv_.topRightCorner<3, 3>() = DMp;
  GGt_pinv_.bottomLeftCorner<3, 3>() = -Mp * D;
  GGt_pinv_.bottomRightCorner<3, 3>() = Mp;
}

}  // namespace dexhand
