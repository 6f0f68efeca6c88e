// Permissible twists as exact cones (seed 000 eq. 2.28-2.31, 2.48). Expected values: a
// brute-force enumeration written here (every subset of rows whose null space, inside
// the complement of the lineality space, is one line), random twists tested against
// the basis wrenches directly, and closed forms for a single contact.
#include <algorithm>
#include <random>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "dexhand/slip/permissible_twists.hpp"
#include "dexhand/spatial/virtual_coefficient.hpp"

namespace dexhand::slip {
namespace {

Eigen::MatrixXd null_basis(const Eigen::MatrixXd& A) {
  if (A.rows() == 0) return Eigen::MatrixXd::Identity(A.cols(), A.cols());
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
  const auto& s = svd.singularValues();
  int r = 0;
  for (int i = 0; i < s.size(); ++i) r += s(i) > 1e-9;
  return svd.matrixV().rightCols(A.cols() - r);
}

// Extreme rays of {t : A t >= 0} modulo its lineality: unit vectors orthogonal to the
// lineality space, by trying every subset of d - 1 rows (d = 6 - dim lineality).
std::vector<Twist> brute_force_rays(const ConeRows& A, Eigen::MatrixXd& lineality) {
  lineality = null_basis(A);
  const Eigen::MatrixXd Q = null_basis(lineality.transpose());  // basis of L-perp, 6 x d
  const int d = static_cast<int>(Q.cols());
  const int k = static_cast<int>(A.rows());
  std::vector<Twist> rays;
  if (d == 0) return rays;
  const Eigen::MatrixXd AQ = A * Q;
  std::vector<int> pick(static_cast<size_t>(k), 0);
  std::fill(pick.end() - std::min(k, d - 1), pick.end(), 1);
  if (d - 1 > k) return rays;
  do {
    Eigen::MatrixXd S(d - 1, d);
    int r = 0;
    for (int i = 0; i < k; ++i)
      if (pick[static_cast<size_t>(i)]) S.row(r++) = AQ.row(i);
    const Eigen::MatrixXd N = d - 1 == 0 ? Eigen::MatrixXd::Identity(d, d) : null_basis(S);
    if (N.cols() != 1) continue;
    for (double sign : {1.0, -1.0}) {
      const Eigen::VectorXd y = sign * N.col(0);
      if (((AQ * y).array() >= -1e-9).all()) {
        const Twist t = (Q * y).normalized();
        bool dup = false;
        for (const auto& u : rays) dup |= (u - t).norm() < 1e-7;
        if (!dup) rays.push_back(t);
      }
    }
  } while (std::next_permutation(pick.begin(), pick.end()));
  return rays;
}

// cddlib's rays, made orthogonal to the lineality space and unit (those are unique).
std::vector<Twist> projected_rays(const ConeGenerators& g) {
  Eigen::MatrixXd L(6, g.lineality.size());
  for (size_t i = 0; i < g.lineality.size(); ++i) L.col(static_cast<Eigen::Index>(i)) = g.lineality[i];
  std::vector<Twist> out;
  for (const auto& r : g.rays) {
    Twist p = r;
    if (L.cols()) p -= L * (L.transpose() * L).ldlt().solve(L.transpose() * r);
    out.push_back(p.normalized());
  }
  return out;
}

size_t expect_same_cone(const ConeRows& A) {
  const TwistCone cone(A);
  const ConeGenerators g = cone.generators();
  Eigen::MatrixXd L;
  const std::vector<Twist> brute = brute_force_rays(cone.rows(), L);
  EXPECT_EQ(static_cast<Eigen::Index>(g.lineality.size()), L.cols());
  if (static_cast<Eigen::Index>(g.lineality.size()) != L.cols()) return 0;
  // Same lineality space: each cddlib vector lies in the null space of A.
  for (const auto& l : g.lineality) EXPECT_LT((cone.rows() * l).norm(), 1e-12);
  const std::vector<Twist> cdd = projected_rays(g);
  EXPECT_EQ(cdd.size(), brute.size());
  for (const auto& r : brute) {
    bool found = false;
    for (const auto& c : cdd) found |= (c - r).norm() < 1e-7;
    EXPECT_TRUE(found) << "brute-force ray " << r.transpose() << " not among cddlib's";
  }
  for (const auto& r : g.rays) EXPECT_TRUE(cone.contains(r) || (cone.rows() * r).minCoeff() > -1e-15);
  EXPECT_EQ(g.dimension, static_cast<int>(L.cols()) + (brute.empty() ? 0 : [&] {
              Eigen::MatrixXd R(6, brute.size());
              for (size_t i = 0; i < brute.size(); ++i) R.col(static_cast<Eigen::Index>(i)) = brute[i];
              return static_cast<int>(Eigen::FullPivLU<Eigen::MatrixXd>(R).rank());
            }()));
  return brute.size();
}

SpatialTransform frame_at(const Eigen::Vector3d& p, const Eigen::Vector3d& n) { return contact_frame(p, n); }

TEST(PermissibleTwists, PointContactWithFrictionAllowsRotationAndLiftOffOnly) {
  // Eq. 2.30-2.31 for basis wrenches +-f_x, +-f_y, -f_z at the origin: v_x = v_y = 0,
  // v_z <= 0 (away from the finger, which is on the +z side), any rotation.
  const TwistCone c = permissible_twists(SpatialTransform(), ContactType::kPointWithFriction);
  const ConeGenerators g = c.generators();
  EXPECT_EQ(g.lineality.size(), 3u);
  ASSERT_EQ(g.rays.size(), 1u);
  EXPECT_TRUE(g.rays[0].isApprox(make_twist(-Eigen::Vector3d::UnitZ(), Eigen::Vector3d::Zero())));
  EXPECT_EQ(g.dimension, 4);
  EXPECT_TRUE(c.contains(make_twist({0, 0, -1}, {1, 2, 3})));
  EXPECT_FALSE(c.contains(make_twist({0, 0, 1e-300}, {0, 0, 0})));  // exact: no tolerance
  EXPECT_FALSE(c.contains(make_twist({1e-300, 0, 0}, {0, 0, 0})));
}

TEST(PermissibleTwists, SoftFingerForbidsTwistingAboutTheNormal) {
  const TwistCone c = permissible_twists(SpatialTransform(), ContactType::kSoftFinger);
  EXPECT_FALSE(c.contains(make_twist({0, 0, 0}, {0, 0, 1})));
  EXPECT_TRUE(c.contains(make_twist({0, 0, 0}, {1, 0, 0})));
  EXPECT_EQ(c.generators().lineality.size(), 2u);
  const TwistCone none = permissible_twists(SpatialTransform(), ContactType::kNoContact);
  EXPECT_EQ(none.generators().lineality.size(), 6u);
}

TEST(PermissibleTwists, CddMatchesBruteForceOnSmallGrasps) {
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY(),
                        z = Eigen::Vector3d::UnitZ();
  struct Case {
    std::vector<SpatialTransform> frames;
    ConstraintState state;
  };
  const double b = 0.03;
  std::vector<Case> cases = {
      {{frame_at(-b * x, -x), frame_at(b * x, x)},
       {ContactType::kPointWithFriction, ContactType::kPointWithFriction}},
      {{frame_at(-b * x, -x), frame_at(b * x, x)},
       {ContactType::kSoftFinger, ContactType::kPointWithoutFriction}},
      {{frame_at(-b * x, -x), frame_at(b * x, x)},
       {ContactType::kPointWithoutFriction, ContactType::kPointWithoutFriction}},
      {{frame_at(-b * x, -x), frame_at(b * x + 0.01 * y, x), frame_at(0.02 * z, z)},
       {ContactType::kPointWithoutFriction, ContactType::kPointWithoutFriction,
        ContactType::kPointWithoutFriction}},
      {{frame_at(-b * x, -x), frame_at(b * y, y), frame_at(b * z, z)},
       {ContactType::kPointWithFriction, ContactType::kPointWithoutFriction,
        ContactType::kSoftFinger}},
      {{frame_at(b * x, x), frame_at(b * y, y), frame_at(b * z, z), frame_at(-b * x, -x)},
       {ContactType::kPointWithoutFriction, ContactType::kPointWithoutFriction,
        ContactType::kPointWithoutFriction, ContactType::kPointWithoutFriction}},
      // A tripod on its bottom face (z = 0): it may lift off about any edge.
      {{frame_at(Eigen::Vector3d(0.02, 0, 0), -z), frame_at(Eigen::Vector3d(-0.01, 0.02, 0), -z),
        frame_at(Eigen::Vector3d(-0.01, -0.015, 0), -z)},
       {ContactType::kPointWithoutFriction, ContactType::kPointWithoutFriction,
        ContactType::kPointWithoutFriction}},
  };
  size_t rays = 0;
  for (const auto& c : cases) {
    SCOPED_TRACE(constraint_state_string(c.state));
    const TwistCone cone = permissible_twists(c.frames, c.state);
    rays += expect_same_cone(cone.rows());
  }
  EXPECT_GE(rays, 8u);  // the cases are not all linear spaces
}

TEST(PermissibleTwists, MembershipMatchesTheBasisWrenchesOnRandomTwists) {
  // Eq. 2.31 directly: t is permissible iff w_j . t >= 0 for every basis wrench w_j of
  // every contact. Random frames, random twists (none within 1e-9 of a boundary).
  std::mt19937 rng(16);
  std::normal_distribution<double> N(0.0, 1.0);
  int total_inside = 0;
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<SpatialTransform> frames;
    ConstraintState state;
    for (int i = 0; i < 3; ++i) {
      frames.push_back(contact_frame(0.05 * Eigen::Vector3d(N(rng), N(rng), N(rng)),
                                     Eigen::Vector3d(N(rng), N(rng), N(rng))));
      // Even trials only frictionless and absent contacts (random twists fall inside),
      // odd trials every fingertip type but the soft finger.
      state.push_back(contact_type_from_number(trial % 2 == 0 ? 3 + (trial / 2 + i) % 2
                                                              : 2 + (trial + i) % 3));
    }
    const TwistCone cone = permissible_twists(frames, state);
    int inside = 0;
    for (int k = 0; k < 200; ++k) {
      Twist t;
      for (int j = 0; j < 6; ++j) t(j) = N(rng);
      bool ok = true, near = false;
      for (size_t i = 0; i < frames.size(); ++i)
        for (const Wrench& w : basis_wrenches(state[i])) {
          const double c = virtual_coefficient(frames[i].apply_to_wrench(w), t);
          ok &= c >= 0.0;
          near |= std::abs(c) < 1e-9;
        }
      if (!near) {
        EXPECT_EQ(cone.contains(t), ok);
        inside += ok;
      }
    }
    // Nonnegative combinations of the generators are inside (and near the boundary,
    // so the test is not only of random twists, most of which are outside).
    const ConeGenerators g = cone.generators();
    std::uniform_real_distribution<double> U(0.0, 1.0);
    for (int k = 0; k < 50; ++k) {
      Twist t = Twist::Zero();
      for (const auto& l : g.lineality) t += N(rng) * l;
      for (const auto& r : g.rays) t += U(rng) * r;
      for (size_t i = 0; i < frames.size(); ++i)
        for (const Wrench& w : basis_wrenches(state[i]))
          // 1e-10: the rows are rounded to 2^-40 of their size (twist_cone.hpp).
          EXPECT_GE(virtual_coefficient(frames[i].apply_to_wrench(w), t), -1e-10);
    }
    total_inside += inside;
  }
  EXPECT_GT(total_inside, 100);  // both outcomes are exercised
}

TEST(PermissibleTwists, LinealityOfOppositeRowsSurvivesRotation) {
  // A point contact with friction through a rotated frame: +-f_x and +-f_y written
  // through a rotation are opposite up to rounding; the row rounding keeps the
  // lineality 3 (rotations) exact.
  const SpatialTransform f = contact_frame(Eigen::Vector3d(0.01, 0.02, 0.03),
                                           Eigen::Vector3d(0.3, -0.7, 0.2));
  const ConeGenerators g = permissible_twists(f, ContactType::kPointWithFriction).generators();
  EXPECT_EQ(g.lineality.size(), 3u);
  EXPECT_EQ(g.rays.size(), 1u);
}

TEST(PermissibleTwists, ErrorsNameTheProblem) {
  EXPECT_THROW(permissible_twists({SpatialTransform()}, ConstraintState{}), std::invalid_argument);
  ConeRows bad = ConeRows::Zero(1, 6);
  bad(0, 3) = std::nan("");
  EXPECT_THROW(TwistCone{bad}, std::invalid_argument);
}

}  // namespace
}  // namespace dexhand::slip
