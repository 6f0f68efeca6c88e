// Ferrari-Canny epsilon (L1) from qhull, against a brute-force computation on small
// cases: every 6-subset of the primitive wrenches that spans a hyperplane with all the
// other wrenches on one side is a facet; epsilon is the smallest distance from the
// origin to such a hyperplane (and 0 if the origin is not strictly inside).
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "dexhand/grasp/ferrari_canny.hpp"
#include "dexhand/grasp/grasp_properties.hpp"
#include "grasp/grasp_fixtures.hpp"

namespace dexhand {
namespace {

using testing::kPi;
using testing::sphere_contact;

double brute_force_epsilon(const Eigen::MatrixXd& W) {
  const int K = static_cast<int>(W.cols());
  double eps = std::numeric_limits<double>::infinity();
  std::vector<int> idx(6);
  std::vector<bool> pick(static_cast<size_t>(K), false);
  std::fill(pick.begin(), pick.begin() + 6, true);
  bool any = false;
  do {
    int k = 0;
    for (int j = 0; j < K; ++j)
      if (pick[static_cast<size_t>(j)]) idx[static_cast<size_t>(k++)] = j;
    // Hyperplane a.x = b through the 6 points: a in the null space of [p_j - p_0].
    Eigen::MatrixXd D(5, 6);
    for (int r = 0; r < 5; ++r) D.row(r) = (W.col(idx[r + 1]) - W.col(idx[0])).transpose();
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(D, Eigen::ComputeFullV);
    if (svd.singularValues()(4) < 1e-9) continue;  // affinely dependent subset
    Eigen::Matrix<double, 6, 1> a = svd.matrixV().col(5);
    double b = a.dot(W.col(idx[0]));
    if (b < 0) {
      a = -a;
      b = -b;
    }
    const Eigen::VectorXd s = W.transpose() * a;
    if (s.maxCoeff() <= b + 1e-9) {  // supporting: every point on the origin's side
      any = true;
      eps = std::min(eps, b);
    }
  } while (std::prev_permutation(pick.begin(), pick.end()));
  return any && eps > 1e-12 ? eps : 0.0;
}

TEST(FerrariCanny, MatchesBruteForceOnThreeHardFingers) {
  // 3 contacts x 4-sided pyramids = 12 wrenches, 924 subsets.
  for (double mu : {0.3, 0.5, 0.9}) {
    const Grasp g(testing::equator_contacts(3, mu));
    FerrariCannyOptions o;
    o.cone_sides = 4;
    const double eps = ferrari_canny(g, o);
    EXPECT_GT(eps, 0.0);
    EXPECT_NEAR(eps, brute_force_epsilon(primitive_wrenches(g, o)), 1e-9) << "mu " << mu;
  }
}

TEST(FerrariCanny, MatchesBruteForceOnAnAsymmetricGrasp) {
  const Grasp g({sphere_contact(0.1, 0.4, 0.03, ContactModel::kHardFinger, 0.7),
                 sphere_contact(2.2, -0.3, 0.03, ContactModel::kHardFinger, 0.6),
                 sphere_contact(4.0, 0.1, 0.03, ContactModel::kHardFinger, 0.8)});
  FerrariCannyOptions o;
  o.cone_sides = 4;
  o.torque_length = 0.05;
  const double eps = ferrari_canny(g, o);
  EXPECT_NEAR(eps, brute_force_epsilon(primitive_wrenches(g, o)), 1e-9);
  // The L1 epsilon is at most the smallest primitive wrench norm... and at most that
  // of any single wrench direction: a sanity bound from the definition.
  EXPECT_LE(eps, primitive_wrenches(g, o).colwise().norm().minCoeff());
}

TEST(FerrariCanny, ZeroWhenNotForceClosure) {
  // Frictionless on a sphere: the hull is flat in the moment directions.
  std::vector<Contact> cs;
  for (int i = 0; i < 7; ++i) cs.push_back(sphere_contact(0.9 * i, 0.3 * (i - 3), 0.03, ContactModel::kFrictionless));
  EXPECT_EQ(ferrari_canny(Grasp(cs)), 0.0);
  // Two opposing hard fingers: rank 5.
  EXPECT_EQ(ferrari_canny(Grasp(testing::equator_contacts(2))), 0.0);
  // Contacts all pushing up with little friction: the origin is outside the hull.
  std::vector<Contact> up;
  for (int i = 0; i < 3; ++i) up.push_back(sphere_contact(2 * kPi * i / 3, -kPi / 2 + 0.5, 0.03, ContactModel::kHardFinger, 0.3));
  EXPECT_EQ(ferrari_canny(Grasp(up)), 0.0);
}

TEST(FerrariCanny, GrowsWithFrictionAndRejectsBadSides) {
  FerrariCannyOptions o;
  EXPECT_LT(ferrari_canny(Grasp(testing::equator_contacts(3, 0.3)), o),
            ferrari_canny(Grasp(testing::equator_contacts(3, 0.8)), o));
  o.cone_sides = 2;
  EXPECT_THROW(ferrari_canny(Grasp(testing::equator_contacts(3)), o), std::invalid_argument);
}

}  // namespace
}  // namespace dexhand

namespace dexhand {
namespace {

TEST(FerrariCanny, Issue11ContactsSharingOneNormalGiveZeroNotAnError) {
  // Issue 11 item 4: every primitive wrench has n . f = 1, so the hull is flat (affine
  // rank 5) although the wrenches span R^6 linearly; qhull failed on it. Not force
  // closure (nothing pulls along -n), so epsilon is 0.
  std::vector<Contact> cs;
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(0.01, 0, 0.02), Eigen::Vector3d(-0.01, 0.01, 0.02), Eigen::Vector3d(0, -0.01, 0.02)})
    cs.emplace_back(p, Eigen::Vector3d(0, 0, -1), ContactModel::kHardFinger, 0.5);
  const Grasp g(cs);
  EXPECT_EQ(ferrari_canny(g), 0.0);
  EXPECT_EQ(wrench_hull_epsilon(primitive_wrenches(g)), 0.0);
  EXPECT_EQ(rank(primitive_wrenches(g)), 6);  // linear rank 6: the old flatness test passed
  FerrariCannyOptions o;
  o.kind = PyramidKind::kCircumscribed;
  EXPECT_EQ(ferrari_canny(g, o), 0.0);
}

}  // namespace
}  // namespace dexhand
