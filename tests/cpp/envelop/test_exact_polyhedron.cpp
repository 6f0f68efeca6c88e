// Exact vertex enumeration and LPs (cddlib, GMP rationals) on polyhedra whose answers
// are known in closed form.
#include <gtest/gtest.h>

#include <algorithm>

#include "dexhand/envelop/exact_polyhedron.hpp"

using namespace dexhand;

namespace {
const Eigen::MatrixXd kNone(0, 2);
const Eigen::VectorXd kNoB(0);

bool has_column(const Eigen::MatrixXd& M, const Eigen::VectorXd& v) {
  for (long k = 0; k < M.cols(); ++k) {
    if ((M.col(k) - v).norm() < 1e-12) return true;
  }
  return false;
}
}  // namespace

TEST(ExactPolyhedron, UnitSquareHasItsFourCorners) {
  Eigen::MatrixXd A(4, 2);
  A << 1, 0, -1, 0, 0, 1, 0, -1;
  Eigen::VectorXd b(4);
  b << 1, 0, 1, 0;
  const PolyhedronGenerators g = polyhedron_generators(kNone, kNoB, A, b);
  ASSERT_EQ(g.vertices.cols(), 4);
  EXPECT_TRUE(g.bounded());
  for (auto [x, y] : {std::pair{0., 0.}, {1., 0.}, {0., 1.}, {1., 1.}}) {
    EXPECT_TRUE(has_column(g.vertices, Eigen::Vector2d(x, y))) << x << " " << y;
  }
}

TEST(ExactPolyhedron, SimplexSliceAndUnboundedCone) {
  // {x >= 0, x1 + x2 + x3 = 1}: the three unit vectors.
  Eigen::MatrixXd Aeq(1, 3);
  Aeq << 1, 1, 1;
  const PolyhedronGenerators s = polyhedron_generators(
      Aeq, Eigen::VectorXd::Ones(1), -Eigen::MatrixXd::Identity(3, 3), Eigen::VectorXd::Zero(3));
  ASSERT_EQ(s.vertices.cols(), 3);
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(has_column(s.vertices, Eigen::Vector3d::Unit(i)));
  // {y >= |x|}: apex 0, rays (1, 1) and (-1, 1) (up to scale).
  Eigen::MatrixXd A(2, 2);
  A << 1, -1, -1, -1;
  const PolyhedronGenerators c = polyhedron_generators(kNone, kNoB, A, Eigen::VectorXd::Zero(2));
  ASSERT_EQ(c.vertices.cols(), 1);
  EXPECT_LT(c.vertices.col(0).norm(), 1e-15);
  ASSERT_EQ(c.rays.cols(), 2);
  for (long k = 0; k < 2; ++k) {
    const Eigen::Vector2d r = c.rays.col(k).normalized();
    EXPECT_NEAR(std::abs(r.x()), std::sqrt(0.5), 1e-12);
    EXPECT_NEAR(r.y(), std::sqrt(0.5), 1e-12);
  }
  // A line {x2 = 0}: two opposite rays.
  Eigen::MatrixXd L(1, 2);
  L << 0, 1;
  const PolyhedronGenerators l = polyhedron_generators(L, Eigen::VectorXd::Zero(1), kNone, kNoB);
  EXPECT_EQ(l.rays.cols(), 2);
}

TEST(ExactPolyhedron, EmptySetHasNoVertex) {
  Eigen::MatrixXd A(2, 1);
  A << 1, -1;
  Eigen::VectorXd b(2);
  b << -1, 0;  // x <= -1 and x >= 0
  EXPECT_TRUE(polyhedron_generators(Eigen::MatrixXd(0, 1), kNoB, A, b).empty());
}

TEST(ExactPolyhedron, LinearProgramStatusesAreExact) {
  // max x + y on the unit square: 2 at (1, 1).
  Eigen::MatrixXd A(4, 2);
  A << 1, 0, -1, 0, 0, 1, 0, -1;
  Eigen::VectorXd b(4);
  b << 1, 0, 1, 0;
  const LinearProgramResult r = exact_lp_maximize(Eigen::Vector2d(1, 1), kNone, kNoB, A, b);
  ASSERT_EQ(r.status, LpStatus::kOptimal);
  EXPECT_EQ(r.value, 2.0);
  EXPECT_EQ(r.value_sign, 1);
  EXPECT_LT((r.x - Eigen::Vector2d(1, 1)).norm(), 1e-15);
  // A zero optimum has sign exactly 0: max -x on the square is 0 at x = 0.
  const LinearProgramResult z = exact_lp_maximize(Eigen::Vector2d(-1, 0), kNone, kNoB, A, b);
  ASSERT_EQ(z.status, LpStatus::kOptimal);
  EXPECT_EQ(z.value_sign, 0);
  // Unbounded: max x on x >= 0.
  Eigen::MatrixXd A1(1, 1);
  A1 << -1;
  EXPECT_EQ(exact_lp_maximize(Eigen::VectorXd::Ones(1), Eigen::MatrixXd(0, 1), kNoB, A1,
                              Eigen::VectorXd::Zero(1))
                .status,
            LpStatus::kUnbounded);
  // Infeasible by 1e-12: x <= 1 and x >= 1 + 1e-12 (exact rationals see the gap).
  Eigen::MatrixXd A2(2, 1);
  A2 << 1, -1;
  Eigen::VectorXd b2(2);
  b2 << 1, -(1 + 1e-12);
  EXPECT_EQ(exact_lp_maximize(Eigen::VectorXd::Ones(1), Eigen::MatrixXd(0, 1), kNoB, A2, b2)
                .status,
            LpStatus::kInfeasible);
}

TEST(ExactPolyhedron, BadInputIsNamed) {
  EXPECT_THROW(polyhedron_generators(kNone, kNoB, kNone, kNoB), std::invalid_argument);
  Eigen::MatrixXd A(1, 2);
  A << 1, std::nan("");
  EXPECT_THROW(polyhedron_generators(kNone, kNoB, A, Eigen::VectorXd::Zero(1)),
               std::invalid_argument);
  EXPECT_THROW(polyhedron_generators(kNone, kNoB, Eigen::MatrixXd::Ones(2, 2),
                                     Eigen::VectorXd::Zero(3)),
               std::invalid_argument);
  EXPECT_THROW(exact_lp_maximize(Eigen::VectorXd::Ones(3), kNone, kNoB,
                                 Eigen::MatrixXd::Ones(1, 2), Eigen::VectorXd::Zero(1)),
               std::invalid_argument);
}
