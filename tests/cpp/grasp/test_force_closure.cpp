// Force closure by LP (force_closure.hpp) on grasps with known answers: frictionless
// contacts on a sphere are never force closure (every normal passes through the centre,
// so no moment about it: rank G <= 3); a symmetric three-finger grasp with mu = 0.5 is
// (the equal squeeze along the normals is an internal force strictly inside every cone);
// two opposing fingers are not (rank 5); contacts that all push the same way are not.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "dexhand/grasp/ferrari_canny.hpp"
#include "dexhand/grasp/force_closure.hpp"
#include "dexhand/grasp/friction_cone.hpp"
#include "grasp/grasp_fixtures.hpp"

namespace dexhand {
namespace {

using testing::kPi;
using testing::sphere_contact;

TEST(ForceClosure, FrictionlessContactsOnASphereAreNeverForceClosure) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> az(0.0, 2 * kPi), el(-1.4, 1.4);
  for (int n = 2; n <= 12; ++n) {
    std::vector<Contact> cs;
    for (int i = 0; i < n; ++i) cs.push_back(sphere_contact(az(rng), el(rng), 0.03, ContactModel::kFrictionless));
    const ForceClosureResult r = force_closure(Grasp(cs));
    EXPECT_FALSE(r.force_closure) << n << " contacts";
    EXPECT_LE(r.rank, 3);
  }
}

TEST(ForceClosure, SymmetricThreeFingerGraspWithMuHalfIs) {
  const ForceClosureResult r = force_closure(Grasp(testing::equator_contacts(3, 0.5)));
  EXPECT_TRUE(r.force_closure);
  EXPECT_EQ(r.rank, 6);
  // Lower bound from the squeeze f_n = 1/3 each, no tangential force: distance to the
  // wall (mu / 3) / sqrt(1 + mu^2).
  EXPECT_GE(r.margin, 0.5 / 3.0 / std::sqrt(1.25) - 1e-6);
  // The certificate is an internal force inside every exact cone.
  const Grasp g(testing::equator_contacts(3, 0.5));
  EXPECT_TRUE((g.grasp_matrix() * r.internal_force).isZero(1e-6));
  for (int i = 0; i < 3; ++i)
    EXPECT_GT(cone_margin(g.contact(i), r.internal_force.segment(g.offset(i), 3)), 0.0);
}

TEST(ForceClosure, SymmetricThreeFingersWithoutFrictionAreNot) {
  EXPECT_FALSE(is_force_closure(Grasp(testing::equator_contacts(3, 0.0))));
}

TEST(ForceClosure, TwoOpposingHardFingersAreNotButSoftFingersAre) {
  EXPECT_FALSE(is_force_closure(Grasp(testing::equator_contacts(2, 0.8))));
  // Soft fingers resist the axial twist (rank 6) and the squeeze is strictly inside.
  EXPECT_TRUE(is_force_closure(Grasp(testing::equator_contacts(2, 0.8, ContactModel::kSoftFinger, 0.03, 0.005))));
}

TEST(ForceClosure, ContactsPushingAllOneWayAreNot) {
  // Three contacts on the lower cap pushing up (normals within 30 deg of +z), mu 0.3:
  // friction cones of half-angle 17 deg cannot pull down, so nothing balances +z pushes.
  std::vector<Contact> cs;
  for (int i = 0; i < 3; ++i) cs.push_back(sphere_contact(2 * kPi * i / 3, -kPi / 2 + 0.5, 0.03, ContactModel::kHardFinger, 0.3));
  EXPECT_FALSE(is_force_closure(Grasp(cs)));
  // mu = 1 (45 deg) still cannot pull down: the normals are 28.6 deg from +z and
  // 28.6 + 45 < 90. With mu = 2.5 (68 deg) the horizontal inward squeeze is strictly
  // inside every cone and balances (120 deg symmetry), so it is force closure.
  std::vector<Contact> cs1;
  for (int i = 0; i < 3; ++i) cs1.push_back(sphere_contact(2 * kPi * i / 3, -kPi / 2 + 0.5, 0.03, ContactModel::kHardFinger, 1.0));
  EXPECT_FALSE(is_force_closure(Grasp(cs1)));
  std::vector<Contact> ds;
  for (int i = 0; i < 3; ++i) ds.push_back(sphere_contact(2 * kPi * i / 3, -kPi / 2 + 0.5, 0.03, ContactModel::kHardFinger, 2.5));
  EXPECT_TRUE(is_force_closure(Grasp(ds)));
}

TEST(ForceClosure, GenericFourFingerGraspIs) {
  const ForceClosureResult r = force_closure(Grasp(testing::four_finger_contacts(0.6)));
  EXPECT_TRUE(r.force_closure);
  EXPECT_GE(r.lp_solves, 1);
}

TEST(ForceClosure, AgreesWithTheConvexHullsOfInnerAndOuterPyramids) {
  // An independent decision by qhull (wrench_hull_epsilon, no closure gate): with inscribed pyramids the
  // primitive wrenches' hull containing the origin strictly (epsilon > 0) proves force
  // closure; with circumscribed pyramids epsilon = 0 proves its absence. The LP must
  // agree with both on random grasps.
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> az(0.0, 2 * kPi), el(-1.2, 1.2), mu(0.05, 1.2);
  int proven_in = 0, proven_out = 0;
  for (int k = 0; k < 90; ++k) {
    const int n = 2 + k % 3;
    const double m = mu(rng);
    std::vector<Contact> cs;
    for (int i = 0; i < n; ++i) cs.push_back(sphere_contact(az(rng), el(rng), 0.03, ContactModel::kHardFinger, m));
    const Grasp g(cs);
    FerrariCannyOptions inner, outer;
    inner.cone_sides = outer.cone_sides = 8;
    outer.kind = PyramidKind::kCircumscribed;
    const bool fc = is_force_closure(g);
    if (wrench_hull_epsilon(primitive_wrenches(g, inner)) > 1e-6) {
      ++proven_in;
      EXPECT_TRUE(fc) << k;
    }
    if (wrench_hull_epsilon(primitive_wrenches(g, outer)) == 0.0) {
      ++proven_out;
      EXPECT_FALSE(fc) << k;
    }
  }
  EXPECT_GT(proven_in, 10);
  EXPECT_GT(proven_out, 10);
}

}  // namespace
}  // namespace dexhand

// ---- issue 11: the reproducers (each failed before the exact decision) ----

namespace dexhand {
namespace {

using testing::kPi;
using testing::sphere_contact;

Grasp issue11_soft_grasp() {
  // Issue 11 item 1: one soft finger (mu_t = 8.7 mm) and two hard fingers. A 64-sided
  // inscribed-pyramid LP (the issue's reference) certifies closure; Ferrari-Canny 0.0450.
  const std::vector<Eigen::Vector3d> P = {{0.0032, 0.0013, -0.0065}, {-0.0001, -0.0090, -0.0073}, {0.0190, -0.0083, 0.0209}};
  const std::vector<Eigen::Vector3d> N = {{0.6604, -0.5584, 0.5021}, {0.8402, -0.0017, 0.5423}, {-0.1891, -0.0373, -0.9812}};
  const ContactModel M[3] = {ContactModel::kSoftFinger, ContactModel::kHardFinger, ContactModel::kHardFinger};
  const double mu[3] = {0.43, 0.55, 0.91}, mt[3] = {0.0087, 0.0, 0.0};
  std::vector<Contact> cs;
  for (int i = 0; i < 3; ++i) cs.emplace_back(P[i], N[i], M[i], mu[i], mt[i]);
  Eigen::Matrix4d pose = Eigen::Matrix4d::Identity();
  pose.topRightCorner<3, 1>() = Eigen::Vector3d(0.0122, -0.0065, 0.0043);
  return Grasp(cs, pose);
}

TEST(ForceClosure, Issue11SoftFingerGraspIsForceClosureWithItsCertificate) {
  const Grasp g = issue11_soft_grasp();
  const ForceClosureResult r = force_closure(g);
  ASSERT_TRUE(r.decided);
  EXPECT_TRUE(r.force_closure);
  // The certificate, checked again here in floating point: an internal force strictly
  // inside every exact cone.
  ASSERT_EQ(r.internal_force.size(), g.num_forces());
  EXPECT_LT((g.grasp_matrix() * r.internal_force).cwiseAbs().maxCoeff(), 1e-12);
  for (int i = 0; i < 3; ++i)
    EXPECT_GT(cone_margin(g.contact(i), r.internal_force.segment(g.offset(i), g.contact(i).size())), 0.0) << i;
  EXPECT_GT(r.margin, 0.0);
  EXPECT_GT(ferrari_canny(g), 0.0);
}

TEST(ForceClosure, Issue11RepeatedCallsGiveIdenticalResults) {
  // Issue 11 item 2: the answer flipped between calls (OSQP's time-based adaptive rho).
  const Grasp g = issue11_soft_grasp();
  const ForceClosureResult a = force_closure(g);
  const double fc = ferrari_canny(g);
  for (int k = 0; k < 25; ++k) {
    const ForceClosureResult b = force_closure(g);
    EXPECT_EQ(b.force_closure, a.force_closure);
    EXPECT_EQ(b.cone_sides, a.cone_sides);
    EXPECT_EQ(b.margin, a.margin);  // bit-identical
    EXPECT_TRUE(b.internal_force == a.internal_force);
    EXPECT_EQ(ferrari_canny(g), fc);
  }
}

TEST(ForceClosure, Issue11SoftFingerWithoutTorsionIsAHardFinger) {
  // Issue 11 item 3: the README's tripod (three fingers at 120 deg on the equator,
  // mu 0.5) is force closure as hard fingers; as soft fingers with mu_torsion = 0 the
  // torsion bound has zero width, so it is the same grasp.
  std::vector<Contact> hard, soft;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d p = 0.03 * Eigen::Vector3d(std::cos(2 * kPi * i / 3), std::sin(2 * kPi * i / 3), 0.0);
    hard.emplace_back(p, -p, ContactModel::kHardFinger, 0.5);
    soft.emplace_back(p, -p, ContactModel::kSoftFinger, 0.5, 0.0);
  }
  EXPECT_TRUE(is_force_closure(Grasp(hard)));
  EXPECT_TRUE(is_force_closure(Grasp(soft)));
  EXPECT_EQ(ferrari_canny(Grasp(soft)), ferrari_canny(Grasp(hard)));
  EXPECT_NEAR(ferrari_canny(Grasp(hard)), 0.2759, 5e-5);  // the issue's value
}

TEST(ForceClosure, FrictionlessBoxGraspIsForceClosureAndMuZeroHardFingersAgree) {
  // Twelve frictionless contacts on a cube of half-size a, two per face, offset by d
  // within the face: the +-x faces push +-x with moments +-d about z, the +-y faces give
  // +-y and moments about x, the +-z faces +-z and moments about y. Every +-e_k of R^6 is
  // a positive combination (e.g. (a, d, 0) pushing -x plus (-a, -d, 0) pushing +x is a
  // pure moment +2d about z), so it is force closure. Hard fingers with mu = 0 have a
  // zero-width friction bound: the same grasp, the same decision and Ferrari-Canny.
  const double a = 0.02, d = 0.01;
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> pn;
  for (double s : {1.0, -1.0})
    for (double o : {d, -d}) {
      pn.push_back({{s * a, o, 0.0}, {-s, 0.0, 0.0}});
      pn.push_back({{0.0, s * a, o}, {0.0, -s, 0.0}});
      pn.push_back({{o, 0.0, s * a}, {0.0, 0.0, -s}});
    }
  std::vector<Contact> fl, h0;
  for (const auto& [p, n] : pn) {
    fl.emplace_back(p, n, ContactModel::kFrictionless);
    h0.emplace_back(p, n, ContactModel::kHardFinger, 0.0);
  }
  EXPECT_TRUE(is_force_closure(Grasp(fl)));
  EXPECT_TRUE(is_force_closure(Grasp(h0)));
  EXPECT_GT(ferrari_canny(Grasp(fl)), 0.0);
  EXPECT_EQ(ferrari_canny(Grasp(h0)), ferrari_canny(Grasp(fl)));
  // Without the two contacts pushing -x nothing resists +x: not closure.
  std::vector<Contact> no_minus_x;
  for (size_t k = 0; k < pn.size(); ++k)
    if (pn[k].second.x() >= 0.0) no_minus_x.emplace_back(pn[k].first, pn[k].second, ContactModel::kFrictionless);
  const ForceClosureResult r = force_closure(Grasp(no_minus_x));
  EXPECT_FALSE(r.force_closure);
  EXPECT_TRUE(r.decided);
}

TEST(ForceClosure, NoCertificateSeparates) {
  // The separating wrench of a "no": w . (G lambda) >= 0 for every lambda in the cones;
  // checked here on the pyramid edges (inscribed in the cones) in floating point.
  std::vector<Contact> up;
  for (int i = 0; i < 3; ++i) up.push_back(sphere_contact(2 * kPi * i / 3, -kPi / 2 + 0.5, 0.03, ContactModel::kHardFinger, 0.3));
  const Grasp g(up);
  const ForceClosureResult r = force_closure(g);
  ASSERT_FALSE(r.force_closure);
  ASSERT_TRUE(r.decided);
  EXPECT_GT(r.separating_wrench.cwiseAbs().maxCoeff(), 0.0);
  for (int i = 0; i < 3; ++i) {
    const Eigen::MatrixXd V = pyramid_generators(g.contact(i), 64, PyramidKind::kInscribed);
    const Eigen::RowVectorXd s = r.separating_wrench.transpose() * g.grasp_matrix().middleCols(g.offset(i), 3) * V;
    EXPECT_GE(s.minCoeff(), -1e-12) << i;
  }
}

}  // namespace
}  // namespace dexhand
