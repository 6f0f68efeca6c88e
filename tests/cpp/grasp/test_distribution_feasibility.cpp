// distribution_feasibility (the distribution's problem decided exactly, issue 11).
// Expected values: a two-finger pinch whose limit is closed form (each finger carries
// half the weight as friction, f_n >= W / (2 mu), on an inscribed-pyramid edge), a
// torque two hard fingers cannot resist, and the Farkas identity of the returned
// certificate re-checked here from the documented row order.
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "dexhand/grasp/distribution_feasibility.hpp"
#include "grasp/grasp_fixtures.hpp"

namespace dexhand {
namespace {

using testing::equator_contacts;

Wrench gravity(double mass) { return make_wrench(Eigen::Vector3d(0, 0, -9.81 * mass), Eigen::Vector3d::Zero()); }

// G^T u + A^T v (should be 0) and -w . u + b . v (should be -1), rows as documented.
void expect_farkas(const Grasp& g, const DistributionFeasibility& r, const Wrench& w, double f_min, double f_max) {
  ASSERT_FALSE(r.feasible);
  Eigen::VectorXd s = g.grasp_matrix().transpose() * r.dual_balance;
  double gap = -w.dot(r.dual_balance);
  int row = 0;
  for (int i = 0; i < g.num_contacts(); ++i) {
    const Contact& c = g.contact(i);
    const int np = num_pyramid_rows(c.model(), r.cone_sides);
    Eigen::MatrixXd P(np, c.size());
    if (np > 0) pyramid_rows(c, r.cone_sides, r.kind, P);
    for (int k = 0; k < np; ++k) {
      ASSERT_GE(r.dual_rows[row], 0.0);
      s.segment(g.offset(i), c.size()) += r.dual_rows[row++] * P.row(k).transpose();
    }
    s[g.offset(i)] -= r.dual_rows[row];
    gap -= f_min * r.dual_rows[row++];
    if (!std::isinf(f_max)) {
      s[g.offset(i)] += r.dual_rows[row];
      gap += f_max * r.dual_rows[row++];
    }
  }
  EXPECT_EQ(row, r.dual_rows.size());
  EXPECT_LE(s.cwiseAbs().maxCoeff(), 1e-9 * (1.0 + r.dual_rows.cwiseAbs().maxCoeff()));
  EXPECT_NEAR(gap, -1.0, 1e-9);
}

TEST(DistributionFeasibility, TwoFingerPinchLimitIsTheClosedForm) {
  // 0.2 kg: each finger needs f_n >= 0.981 / 0.5 = 1.962 N.
  const Grasp g(equator_contacts(2, 0.5));
  const Wrench w = gravity(0.2);
  const DistributionFeasibility yes = distribution_feasibility(g, w, 0.1, 2.0);
  ASSERT_TRUE(yes.feasible);
  EXPECT_LE((g.grasp_matrix() * yes.forces + w).cwiseAbs().maxCoeff(), 1e-12);
  for (int i = 0; i < 2; ++i) {
    EXPECT_GE(yes.forces[3 * i], 1.962 - 1e-12);
    EXPECT_LE(yes.forces[3 * i], 2.0 + 1e-12);
  }
  const DistributionFeasibility no = distribution_feasibility(g, w, 0.1, 1.95);
  expect_farkas(g, no, w, 0.1, 1.95);
  // Without an upper bound any weight is held.
  EXPECT_TRUE(distribution_feasibility(g, gravity(50.0), 0.1, std::numeric_limits<double>::infinity()).feasible);
  // A larger f_min is no obstacle (the squeeze is free). (f_min = f_max would pin both
  // f_n to one value that the rounded balance rows may not allow exactly: not asked.)
  EXPECT_TRUE(distribution_feasibility(g, w, 3.0, 3.5).feasible);
  EXPECT_EQ(yes.rank, 5);
}

TEST(DistributionFeasibility, TorqueAboutTheAxisOfTwoHardFingersIsInfeasible) {
  const Grasp g(equator_contacts(2, 0.5));
  const Wrench w = make_wrench(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.01, 0, 0));
  const DistributionFeasibility r = distribution_feasibility(g, w, 0.1, 10.0, 8, PyramidKind::kCircumscribed);
  expect_farkas(g, r, w, 0.1, 10.0);
  EXPECT_TRUE(r.unbalanceable);  // rank 5: m_x is outside range(G)
  EXPECT_GT(r.dual_balance.cwiseAbs().maxCoeff(), 0.0);
  // Soft fingers with torsion hold it: |m_n| <= mu_t f_n, 2 * 0.01 * 10 N m > 0.01 N m.
  const Grasp s(equator_contacts(2, 0.5, ContactModel::kSoftFinger, 0.03, 0.01));
  EXPECT_TRUE(distribution_feasibility(s, w, 0.1, 10.0).feasible);
  EXPECT_FALSE(distribution_feasibility(s, w, 0.1, 0.4).feasible);  // 2 * 0.01 * 0.4 = 0.008 < 0.01
}

TEST(DistributionFeasibility, SameInputSameAnswer) {
  const Grasp g(equator_contacts(3, 0.4, ContactModel::kSoftFinger, 0.03, 0.005));
  const Wrench w = make_wrench(Eigen::Vector3d(0.3, -0.2, -2.0), Eigen::Vector3d(0.004, 0.001, -0.002));
  const DistributionFeasibility a = distribution_feasibility(g, w, 0.5, 5.0);
  for (int k = 0; k < 5; ++k) {
    const DistributionFeasibility b = distribution_feasibility(g, w, 0.5, 5.0);
    EXPECT_EQ(a.feasible, b.feasible);
    EXPECT_EQ(a.forces, b.forces);
    EXPECT_EQ(a.dual_rows, b.dual_rows);
  }
}

TEST(DistributionFeasibility, BadInputIsNamed) {
  const Grasp g(equator_contacts(2, 0.5));
  const Wrench w = gravity(0.1);
  auto msg = [&](double f_min, double f_max, int L, Wrench ww) {
    try {
      distribution_feasibility(g, ww, f_min, f_max, L);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no throw");
  };
  EXPECT_NE(msg(-1.0, 2.0, 8, w).find("f_min"), std::string::npos);
  EXPECT_NE(msg(3.0, 2.0, 8, w).find("f_max"), std::string::npos);
  EXPECT_NE(msg(0.1, 2.0, 2, w).find("cone_sides"), std::string::npos);
  Wrench nan = w;
  nan[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(msg(0.1, 2.0, 8, nan).find("w_ext"), std::string::npos);
}

}  // namespace
}  // namespace dexhand
