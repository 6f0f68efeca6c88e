// palm_grasp_matrix() and InternalForceProjector against grasp_properties' SVD basis
// N(G) (a second, independent route): P_N = N N^T, G P_N = 0, P_N idempotent, for three
// fingers (rank 6) and a two-finger pinch (rank 5).
#include <random>

#include <gtest/gtest.h>

#include "dexhand/grasp/grasp_properties.hpp"
#include "dexhand/grasp/internal_force_projector.hpp"

namespace dexhand {
namespace {

void check(unsigned mask, const std::array<Eigen::Vector3d, kNumFingers>& p, const Eigen::Vector3d& o,
           double tol = 1e-12) {
  const PalmGraspMatrix G = palm_grasp_matrix(p, mask, o);
  // Built by hand: f = sum f_i, m = sum (c_i - o) x f_i.
  FingerForces x;
  for (int i = 0; i < 12; ++i) x[i] = std::sin(0.7 * i + 0.3);
  Eigen::Matrix<double, 6, 1> w = Eigen::Matrix<double, 6, 1>::Zero();
  for (int f = 0; f < kNumFingers; ++f) {
    if (!(mask & (1u << f))) continue;
    w.head<3>() += x.segment<3>(3 * f);
    w.tail<3>() += (p[f] - o).cross(Eigen::Vector3d(x.segment<3>(3 * f)));
  }
  EXPECT_LT((G * x - w).norm(), 1e-15);
  const InternalForceProjector P(G);
  // Columns of fingers outside the mask are zero, so the SVD basis is taken over the mask's
  // columns and padded.
  const Eigen::MatrixXd N = internal_force_basis(Eigen::MatrixXd(G));
  const Eigen::MatrixXd PN = N * N.transpose();
  EXPECT_LT((Eigen::VectorXd(P(x)) - PN * x).norm(), tol * x.norm()) << mask;
  EXPECT_LT((G * P(x)).norm(), tol * x.norm());
  EXPECT_LT((P(P(x)) - P(x)).norm(), tol * x.norm());
}

TEST(InternalForceProjector, MatchesTheSvdBasisOfTheInternalForces) {
  const std::array<Eigen::Vector3d, kNumFingers> p{Eigen::Vector3d(0.03, 0.0, 0.0), Eigen::Vector3d(-0.02, 0.025, 0.004),
                                                   Eigen::Vector3d(-0.015, -0.028, -0.003), Eigen::Vector3d(0.0, 0.0, 0.03)};
  const Eigen::Vector3d o(0.001, -0.002, 0.0005);
  check(0x7, p, o);
  check(0xf, p, o);
  check(0x3, p, o);  // pinch: rank 5, (G G^T)^+ drops the line's moment
}

TEST(InternalForceProjector, MatchesTheSvdBasisOnRandomGrasps) {
  // The projector takes (G G^T)^+ from the contacts' 3 x 3 tensor about their centroid;
  // the SVD of G (grasp_properties) is the independent route, on random contacts (a few cm
  // apart, as on the hand) about a random moment point, for every mask of 2 to 4 fingers.
  std::mt19937 rng(15);
  std::uniform_real_distribution<double> u(-0.04, 0.04);
  for (int trial = 0; trial < 200; ++trial) {
    std::array<Eigen::Vector3d, kNumFingers> p;
    for (auto& v : p) v = Eigen::Vector3d(u(rng), u(rng), u(rng));
    const Eigen::Vector3d o(u(rng), u(rng), u(rng));
    // Random triples can be nearly collinear (ill-conditioned G G^T): measured worst here
    // 1.4e-12 |x| (|G P x|), 9e-12 |x| over 20,000 such grasps (commit c2dad12); the
    // hand-placed grasps above hold 1e-12 absolute.
    for (unsigned mask : {0x3u, 0x5u, 0x6u, 0x9u, 0x7u, 0xbu, 0xdu, 0xeu, 0xfu}) check(mask, p, o, 1e-11);
  }
}

}  // namespace
}  // namespace dexhand
