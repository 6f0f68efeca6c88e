// Grasp force parameterisation (seed 000 eq. 4.6-4.27). Expected values: equilibrium
// (the wrenches sum to zero, eq. 4.4), the forces' lines through the focus (eq. 4.17),
// the magnitudes summing to m_g (eq. 4.9, 4.18), and the internal-force dimension
// against the null space of the grasp matrix of the grasp/ folder (a second code path).
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "dexhand/grasp/grasp.hpp"
#include "dexhand/grasp/grasp_properties.hpp"
#include "dexhand/slip/contact_type.hpp"
#include "dexhand/slip/grasp_force.hpp"

namespace dexhand::slip {
namespace {

Wrench total(const GraspForce& g) {
  Wrench w = Wrench::Zero();
  for (const auto& x : g.wrenches) w += x;
  return w;
}

TEST(GraspForceTwo, SqueezesABlockAlongTheContactLine) {
  Eigen::Matrix<double, 2, 3> p, n;
  p << -0.03, 0.01, 0.0, 0.03, 0.01, 0.0;
  n << -1, 0, 0, 1, 0, 0;
  const GraspForce g = grasp_force_two(p, n, 10.0);
  EXPECT_TRUE(g.forces.row(0).isApprox(Eigen::RowVector3d(5, 0, 0)));  // eq. 4.11: m_g / 2
  EXPECT_TRUE(g.forces.row(1).isApprox(Eigen::RowVector3d(-5, 0, 0)));
  EXPECT_TRUE(total(g).isZero(1e-14));
  EXPECT_TRUE(g.all_pressing);
  // Eq. 4.13-4.14: in each contact frame the force is a pure push -5 z.
  for (const auto& w : g.contact_wrenches) {
    EXPECT_TRUE(w.isApprox(make_wrench({0, 0, -5}, {0, 0, 0}), 1e-14));
  }
  // Inside a ring (normals pointing at each other): the force points outward.
  const GraspForce ring = grasp_force_two(p, -n, 10.0);
  EXPECT_TRUE(ring.forces.row(0).isApprox(Eigen::RowVector3d(-5, 0, 0)));
  EXPECT_THROW(grasp_force_two(p, Eigen::Matrix<double, 2, 3>::Constant(0.0), 1.0), std::invalid_argument);
}

TEST(GraspForceThree, ForcesSumToZeroPointAtTheFocusAndSumToTheMagnitude) {
  // Three contacts on a disc of radius 0.04 (normals outward), foci inside the triangle.
  const double r = 0.04;
  Eigen::Matrix3d p, n;
  for (int i = 0; i < 3; ++i) {
    const double a = 2.0 * M_PI * i / 3.0 + 0.3 * i * i;
    n.row(i) << std::cos(a), std::sin(a), 0.0;
    p.row(i) = r * n.row(i);
  }
  std::mt19937 rng(4);
  // The edge between contacts 2 and 3 passes 2.8 mm from the centre: foci within 1.9 mm
  // of it are inside the triangle.
  std::uniform_real_distribution<double> U(-0.0013, 0.0013);
  for (int k = 0; k < 20; ++k) {
    const Eigen::Vector3d focus(U(rng), U(rng), 0.0);
    const double mg = 12.0;
    const GraspForce g = grasp_force_three(p, n, focus, mg);
    EXPECT_TRUE(total(g).isZero(1e-12)) << total(g).transpose();  // eq. 4.4
    EXPECT_NEAR(g.magnitudes.sum(), mg, 1e-12);                    // eq. 4.18
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector3d f = g.forces.row(i).transpose();
      const Eigen::Vector3d d = focus - p.row(i).transpose();
      EXPECT_LT(d.normalized().cross(f).norm(), 1e-12 * mg);  // along the axis through the focus
      EXPECT_NEAR(f.norm(), std::abs(g.magnitudes(i)), 1e-12);
    }
    EXPECT_TRUE(g.all_pressing);  // a focus near the centre: every finger pushes in
  }
  // A focus outside the triangle: the magnitudes still balance, one contact would pull.
  const GraspForce out = grasp_force_three(p, n, Eigen::Vector3d(-0.03, 0.0, 0.0), 12.0);
  EXPECT_TRUE(total(out).isZero(1e-12));
  EXPECT_FALSE(out.all_pressing);
  EXPECT_LT(out.magnitudes.minCoeff(), 0.0);
  // A focus beyond contact 1 on the line through contacts 2 and 1: contact 2 pushes
  // toward it and contact 1 back (their pressing axes are opposite): the two-finger
  // squeeze along that chord, contact 3 idle.
  const Eigen::Vector3d beyond = p.row(0).transpose() + 0.5 * (p.row(0) - p.row(1)).transpose();
  const GraspForce chord = grasp_force_three(p, n, beyond, 1.0);
  EXPECT_TRUE(chord.magnitudes.isApprox(Eigen::Vector3d(0.5, 0.5, 0.0), 1e-12));
  // Two contacts on one face with the focus on their line: their pressing axes are
  // parallel and the same way, so eq. 4.23 is singular.
  Eigen::Matrix3d pf, nf;
  pf << -0.03, 0.01, 0, -0.03, -0.01, 0, 0.03, 0, 0;
  nf << -1, 0, 0, -1, 0, 0, 1, 0, 0;
  EXPECT_THROW(grasp_force_three(pf, nf, Eigen::Vector3d(-0.03, 0.05, 0), 1.0), std::invalid_argument);
  // A focus off the grasp plane is refused.
  EXPECT_THROW(grasp_force_three(p, n, Eigen::Vector3d(0, 0, 0.01), 1.0), std::invalid_argument);
  EXPECT_THROW(grasp_force_three(p, n, p.row(1).transpose(), 1.0), std::invalid_argument);
}

TEST(GraspForceThree, FocusAtInfinityGivesParallelForcesInEquilibrium) {
  // Two fingers on the left face of a block and one on the right, all forces along x.
  Eigen::Matrix3d p, n;
  p << -0.03, 0.02, 0, -0.03, -0.01, 0, 0.03, 0.0, 0;
  n << -1, 0, 0, -1, 0, 0, 1, 0, 0;
  const GraspForce g = grasp_force_three(p, n, Eigen::Vector3d::UnitX(), 9.0, true);
  EXPECT_TRUE(total(g).isZero(1e-12));
  EXPECT_NEAR(g.magnitudes.sum(), 9.0, 1e-12);
  EXPECT_NEAR(g.magnitudes(2), 4.5, 1e-12);  // the lone finger balances the other two
  EXPECT_NEAR(g.magnitudes(0), 1.5, 1e-12);  // moment balance: 1.5 * 0.02 = 3 * 0.01
  EXPECT_NEAR(g.magnitudes(1), 3.0, 1e-12);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(std::abs(g.forces(i, 1)) + std::abs(g.forces(i, 2)), 0.0, 1e-15);
  EXPECT_TRUE(g.all_pressing);
}

TEST(GraspForceThree, CollinearContactsWithAFocusOnTheirLine) {
  // Eq. 4.24: contacts at x = -0.03 (pushing +x) and x = 0.01, 0.03 (pushing -x); the
  // focus at x = 0: each side carries m_g / 2, split by distance (0.01 : 0.03).
  Eigen::Matrix3d p, n;
  p << -0.03, 0, 0, 0.01, 0, 0, 0.03, 0, 0;
  n << -1, 0, 0, 1, 0, 0, 1, 0, 0;
  const GraspForce g = grasp_force_three(p, n, Eigen::Vector3d::Zero(), 8.0);
  EXPECT_TRUE(total(g).isZero(1e-12));
  EXPECT_NEAR(g.magnitudes(0), 4.0, 1e-12);
  EXPECT_NEAR(g.magnitudes(1), 1.0, 1e-12);
  EXPECT_NEAR(g.magnitudes(2), 3.0, 1e-12);
  // A focus off the line defines the plane with it: still in equilibrium.
  const GraspForce g2 = grasp_force_three(p, n, Eigen::Vector3d(0, 0.02, 0), 8.0);
  EXPECT_TRUE(total(g2).isZero(1e-12));
  EXPECT_NEAR(g2.magnitudes.sum(), 8.0, 1e-12);
}

TEST(InternalForceDimension, Eq427MatchesTheNullSpaceOfTheGraspMatrix) {
  EXPECT_EQ(internal_force_dimension(2, 1), 1);
  EXPECT_EQ(internal_force_dimension(3, 0), 3);
  EXPECT_EQ(internal_force_dimension(4, 0), 6);  // sec. 4.5: the Utah-MIT hand's six
  EXPECT_THROW(internal_force_dimension(0, 0), std::invalid_argument);
  std::vector<Eigen::Matrix<double, Eigen::Dynamic, 3>> sets;
  Eigen::Matrix<double, Eigen::Dynamic, 3> two(2, 3), three(3, 3), line(3, 3), four(4, 3);
  two << -0.03, 0, 0, 0.03, 0, 0;
  three << 0.04, 0, 0, -0.02, 0.03, 0, -0.02, -0.03, 0;
  line << -0.03, 0, 0, 0.0, 0, 0, 0.05, 0, 0;
  four << 0.04, 0, 0, -0.02, 0.03, 0, -0.02, -0.03, 0, 0, 0, 0.05;
  const std::vector<int> expected = {1, 3, 4, 6};
  int k = 0;
  for (const auto& pts : {two, three, line, four}) {
    std::vector<Contact> contacts;
    for (Eigen::Index i = 0; i < pts.rows(); ++i) {
      const Eigen::Vector3d q = pts.row(i).transpose();
      contacts.emplace_back(q, q.norm() > 0 ? Eigen::Vector3d(-q.normalized()) : Eigen::Vector3d::UnitY(),
                            ContactModel::kHardFinger, 0.5);
    }
    const Grasp grasp(contacts);
    const int from_grasp = static_cast<int>(null_space(grasp.grasp_matrix()).cols());
    EXPECT_EQ(internal_force_dimension(pts), expected[static_cast<size_t>(k)]);
    EXPECT_EQ(internal_force_dimension(pts), from_grasp);
    ++k;
  }
}

}  // namespace
}  // namespace dexhand::slip
