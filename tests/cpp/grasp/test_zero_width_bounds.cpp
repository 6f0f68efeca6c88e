// Zero-width friction bounds (issue 11): a soft finger with mu_torsion = 0 is a hard
// finger and a hard finger with mu = 0 a frictionless contact, for the margin inside the
// cones as for force closure. Expected values: the closed-form distance to a circular
// cone, (mu f_n - |f_t, f_o|) / sqrt(1 + mu^2) (friction_cone.hpp); before the fix the
// torsion bound |m_n| <= 0 was a wall and every margin of such a finger was <= 0.
#include <cmath>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "dexhand/grasp/force_distribution.hpp"
#include "dexhand/grasp/friction_cone.hpp"
#include "grasp/grasp_fixtures.hpp"

namespace dexhand {
namespace {

TEST(ZeroWidthBounds, SoftFingerWithoutTorsionHasTheMarginOfAHardFinger) {
  const Contact s(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), ContactModel::kSoftFinger, 0.5, 0.0);
  const Contact h(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), ContactModel::kHardFinger, 0.5);
  const double expected = (0.5 * 2.0 - 0.5) / std::sqrt(1.25);  // |f_t, f_o| = |0.3, 0.4| = 0.5
  Eigen::Vector4d ls(2.0, 0.3, 0.4, 0.0);
  EXPECT_NEAR(cone_margin(s, ls), expected, 1e-15);
  EXPECT_NEAR(cone_margin(h, Eigen::Vector3d(2.0, 0.3, 0.4)), expected, 1e-15);
  EXPECT_EQ(zero_width_deviation(s, ls), 0.0);
  EXPECT_TRUE(in_friction_cone(s, ls));
  // Rounding in m_n (as a QP leaves it) does not turn the margin into ~0 ...
  ls[3] = 1e-16;
  EXPECT_NEAR(cone_margin(s, ls), expected, 1e-15);
  EXPECT_TRUE(in_friction_cone(s, ls, 1e-12));
  // ... but a real torsion moment is outside the (zero-width) bound.
  ls[3] = 0.01;
  EXPECT_EQ(zero_width_deviation(s, ls), 0.01);
  EXPECT_FALSE(in_friction_cone(s, ls, 1e-3));
  EXPECT_TRUE(in_friction_cone(s, ls, 0.02));
}

TEST(ZeroWidthBounds, HardFingerWithoutFrictionHasTheMarginOfAFrictionlessContact) {
  const Contact h(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), ContactModel::kHardFinger, 0.0);
  EXPECT_EQ(cone_margin(h, Eigen::Vector3d(3.0, 0.0, 0.0)), 3.0);  // frictionless: f_n
  EXPECT_EQ(zero_width_deviation(h, Eigen::Vector3d(3.0, 0.0, -0.2)), 0.2);
  EXPECT_FALSE(in_friction_cone(h, Eigen::Vector3d(3.0, 0.0, -0.2), 0.1));
  // A soft finger with both bounds of zero width: frictionless too.
  const Contact s(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), ContactModel::kSoftFinger, 0.0, 0.0);
  EXPECT_EQ(cone_margin(s, Eigen::Vector4d(3.0, 0.0, 0.0, 0.0)), 3.0);
  // With mu_torsion > 0 the torsion bound still counts.
  const Contact t(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), ContactModel::kSoftFinger, 0.0, 0.01);
  EXPECT_NEAR(cone_margin(t, Eigen::Vector4d(3.0, 0.0, 0.0, 0.0)), 0.03 / std::sqrt(1.0 + 1e-4), 1e-15);
}

TEST(ZeroWidthBounds, DistributionMarginOfSoftFingersWithoutTorsionIsTheHardFingerOne) {
  // Three equator soft fingers (mu = 0.5, mu_torsion = 0) hold 0.5 kg with f_n >= 5 N:
  // each carries 9.81 * 0.5 / 3 N upward as friction at f_n = 5 N, so the margin that the
  // controller reports as qp_margin is (0.5 * 5 - 1.635) / sqrt(1.25) (closed form, up to
  // the QP's tolerance); before the fix it was ~0 (rounding in m_n against |m_n| <= 0).
  const Grasp g(testing::equator_contacts(3, 0.5, ContactModel::kSoftFinger, 0.03, 0.0));
  ForceDistributionSettings st;
  st.time_limit_us = 0.0;  // no wall-clock in a test
  ForceDistribution fd(g, st);
  const Wrench w = make_wrench(Eigen::Vector3d(0, 0, -9.81 * 0.5), Eigen::Vector3d::Zero());
  const ForceDistributionResult& r = fd.solve(g, w, 5.0, 50.0);
  ASSERT_EQ(r.status, ForceStatus::kSolved) << to_string(r.status);
  EXPECT_NEAR(r.margin, (2.5 - 9.81 * 0.5 / 3.0) / std::sqrt(1.25), 1e-5);
}

TEST(ZeroWidthBounds, ACentringMarginAppliesOnlyToBoundsWithWidth) {
  // cone_margin keeps the forces that far inside each friction face; a zero-width bound
  // (the torsion rows |m_n| <= 0 of a soft finger with mu_torsion = 0) has no inside, so
  // the margin must not apply to it: the same tripod as hard fingers is solved, and so
  // must it be as soft fingers without torsion. Before, +-m_n <= -margin was infeasible.
  ForceDistributionSettings st;
  st.time_limit_us = 0.0;
  st.cone_margin = 0.01;
  const Wrench w = make_wrench(Eigen::Vector3d(0, 0, -9.81 * 0.5), Eigen::Vector3d::Zero());
  for (const ContactModel model : {ContactModel::kHardFinger, ContactModel::kSoftFinger}) {
    const Grasp g(testing::equator_contacts(3, 0.5, model, 0.03, 0.0));
    ForceDistribution fd(g, st);
    const ForceDistributionResult& r = fd.solve(g, w, 5.0, 50.0);
    ASSERT_EQ(r.status, ForceStatus::kSolved) << to_string(r.status) << " " << to_string(model);
    EXPECT_GE(r.margin, 0.01 - 1e-6);  // the faces with width keep the asked margin
  }
}

}  // namespace
}  // namespace dexhand
