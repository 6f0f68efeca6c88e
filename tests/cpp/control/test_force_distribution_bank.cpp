// ForceDistributionBank: one workspace per subset of the grasp fingers with two or more;
// the forces it returns produce the wrench asked for (G f = w, G built here from the
// contact points), lie in the friction cones and the normal-force bounds; with two
// fingers the moment about their line is dropped (two hard fingers cannot resist it).
#include <gtest/gtest.h>

#include "dexhand/control/force_distribution_bank.hpp"
#include "dexhand/spatial/spatial_transform.hpp"
#include "tick_fixture.hpp"

namespace dexhand {
namespace {

Eigen::Matrix<double, 6, 1> net_wrench(const testing::TickFixture& fx, unsigned mask,
                                       const std::array<Eigen::Vector3d, kNumFingers>& force) {
  Eigen::Matrix<double, 6, 1> w = Eigen::Matrix<double, 6, 1>::Zero();
  for (int f = 0; f < kNumFingers; ++f) {
    if (!(mask & (1u << f))) continue;
    w.head<3>() += force[f];
    w.tail<3>() += (fx.ctx.contact[f].point - fx.pose0.translation()).cross(force[f]);
  }
  return w;
}

TEST(ForceDistributionBank, WorkspacesForEverySubsetOfTwoOrMore) {
  ForceDistributionBankSettings s;
  s.grasp_fingers = 0x7;
  ForceDistributionBank bank(s);
  for (unsigned m : {0x3u, 0x5u, 0x6u, 0x7u}) EXPECT_TRUE(bank.has(m)) << m;
  for (unsigned m : {0x0u, 0x1u, 0x2u, 0x8u, 0x9u, 0xfu}) EXPECT_FALSE(bank.has(m)) << m;
}

TEST(ForceDistributionBank, ForcesBalanceTheWrenchInsideTheCones) {
  testing::TickFixture fx;
  ForceDistributionBankSettings s;
  s.time_limit_us = 0.0;  // no wall-clock bound in a test
  ForceDistributionBank bank(s);
  Eigen::Matrix<double, 6, 1> wrench;
  wrench << 0.2, -0.1, 0.98, 0.002, -0.001, 0.0005;
  std::array<Eigen::Vector3d, kNumFingers> force = zero_per_finger<Eigen::Vector3d>();
  force[3] = Eigen::Vector3d(7, 7, 7);  // not in the set: left alone
  const BankSolve r = bank.distribute(0x7, fx.ctx.contact, fx.pose0, 2.0, wrench, force);
  ASSERT_TRUE(r.solved && r.feasible);
  EXPECT_LT((net_wrench(fx, 0x7, force) - wrench).norm(), 1e-6);
  for (int f = 0; f < 3; ++f) {
    const double fn = force[f].dot(fx.ctx.contact[f].normal);
    const double ft = (force[f] - fn * fx.ctx.contact[f].normal).norm();
    EXPECT_GE(fn, s.f_min - 1e-6);
    EXPECT_LE(fn, s.f_max + 1e-6);
    EXPECT_LE(ft, s.mu * fn + 1e-6);
  }
  EXPECT_EQ(force[3], Eigen::Vector3d(7, 7, 7));

  // Two fingers: the moment about the line through them is removed, the rest balanced.
  // The thumb's and index's contacts are ~120 deg apart on the sphere, so the line between
  // them is ~30 deg off each normal: a pinch needs mu > tan(30 deg).
  ForceDistributionBankSettings s2 = s;
  s2.mu = 0.8;
  ForceDistributionBank pinch_bank(s2);
  // A pure moment: removing its component along the line leaves what the pinch can resist.
  // (With a net force as well, what two fingers cannot resist is the wrench component
  // along the rotation about their line, f . (a x (o - c_0)) + m . a, and removing
  // m . a alone is exact only when the object origin o is on the line; see the report.)
  Eigen::Matrix<double, 6, 1> moment = Eigen::Matrix<double, 6, 1>::Zero();
  moment.tail<3>() = Eigen::Vector3d(0.002, -0.001, 0.0005);
  std::array<Eigen::Vector3d, kNumFingers> pinch = zero_per_finger<Eigen::Vector3d>();
  const BankSolve r2 = pinch_bank.distribute(0x3, fx.ctx.contact, fx.pose0, 2.0, moment, pinch);
  ASSERT_TRUE(r2.solved && r2.feasible);
  const Eigen::Vector3d a = (fx.ctx.contact[1].point - fx.ctx.contact[0].point).normalized();
  Eigen::Matrix<double, 6, 1> w2 = moment;
  w2.tail<3>() -= a * a.dot(moment.tail<3>());
  EXPECT_LT((net_wrench(fx, 0x3, pinch) - w2).norm(), 1e-6);
  // A mask without a workspace: nothing ran.
  EXPECT_FALSE(pinch_bank.distribute(0x8, fx.ctx.contact, fx.pose0, 2.0, moment, pinch).solved);
}

// The card (issue 14): the thumb against index and middle across 0.76 mm, the thumb's point
// d off the index-middle line in the card's plane. The squeeze has the twist F d about that
// line, which the cones carry only through friction at the lever t: d <= mu' t, with mu' =
// mu cos(pi / 8) the inscribed 8-sided pyramid's least radius (closed form), 0.21 mm here.
TEST(ForceDistributionBank, AThinPlatesOpposedContactIsPlannedOnTheLine) {
  const double t = 0.00076, d = 0.0003;  // d: 0.30 mm, past mu' t
  std::array<FingertipContact, kNumFingers> c{};
  c[0].point = Eigen::Vector3d(0.0, d, 0.0);  // thumb on the +x face: normal -x (inward)
  c[0].normal = -Eigen::Vector3d::UnitX();
  c[1].point = Eigen::Vector3d(-t, 0.0, 0.0135);  // index and middle on the -x face
  c[2].point = Eigen::Vector3d(-t, 0.0, -0.0135);
  c[1].normal = c[2].normal = Eigen::Vector3d::UnitX();
  c[3].point = Eigen::Vector3d(0.0, 0.0, 0.05);
  const Eigen::Isometry3d pose(Eigen::Translation3d(-t / 2, 0.0, 0.0));
  const Eigen::Matrix<double, 6, 1> none = Eigen::Matrix<double, 6, 1>::Zero();
  ForceDistributionBankSettings s;
  s.time_limit_us = 0.0;
  ASSERT_GT(d, s.mu * std::cos(M_PI / 8) * t);
  std::array<Eigen::Vector3d, kNumFingers> force = zero_per_finger<Eigen::Vector3d>();
  {
    ForceDistributionBank planned_at_d(s);  // line_contact_thickness = 0: off
    EXPECT_FALSE(planned_at_d.distribute(0x7, c, pose, 2.0, none, force).feasible);
  }
  s.line_contact_thickness = 0.002;
  ForceDistributionBank bank(s);
  const BankSolve r = bank.distribute(0x7, c, pose, 2.0, none, force);
  ASSERT_TRUE(r.solved && r.feasible);
  // On the line no friction is needed: a pure squeeze along the normals, the thumb's force
  // the sum of the other two's, equal by symmetry.
  for (int f = 0; f < 3; ++f) EXPECT_LT(force[f].cross(c[f].normal).norm(), 1e-6) << f;
  EXPECT_NEAR(-force[0].x(), force[1].x() + force[2].x(), 1e-6);
  EXPECT_NEAR(force[1].x(), force[2].x(), 1e-6);
  EXPECT_GT(force[1].x(), s.f_min);
  // Only a thin object: 3 mm apart along the normal (the cassette and the block are thicker)
  // the thumb is planned at its point, feasible there (d < mu' 3 mm), the twist carried by
  // friction: the thumb's tangential force F_n d / 3 mm (moment balance about the line).
  std::array<FingertipContact, kNumFingers> thick = c;
  thick[1].point.x() = thick[2].point.x() = -0.003;
  const Eigen::Isometry3d pose3(Eigen::Translation3d(-0.0015, 0.0, 0.0));
  ASSERT_TRUE(bank.distribute(0x7, thick, pose3, 2.0, none, force).feasible);
  EXPECT_NEAR(std::abs(force[0].y()), -force[0].x() * d / 0.003, 1e-6);
}

}  // namespace
}  // namespace dexhand
