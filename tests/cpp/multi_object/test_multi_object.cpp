// Seed 002: motion constraint (eq. 1-3), I_M (Def. 1), Conditions 1-3, I_I and I_IO
// (Def. 2) on the four planar grasps of table 1 (the expected outcomes are table 1's),
// with the numerical ranks cross-checked against exact rational ranks of the same
// integer-millimetre geometry (Gaussian elimination in GMP rationals, written here).
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <gmpxx.h>

#include <cmath>

#include "dexhand/multi_object/acceleration_condition.hpp"
#include "dexhand/multi_object/grasp_conditions.hpp"
#include "dexhand/multi_object/table1_grasps.hpp"

using namespace dexhand;

namespace {

// Exact rank of M / 1e-3 in the length columns... rank does not change under column
// scaling, and the planar rows [1, 0, -r_y; 0, 1, r_x] have integer entries once r is
// in mm: scale the rotation columns by 1000 and round (exact: the mm are integers).
int exact_rank_mm(const Eigen::MatrixXd& M) {
  const long R = M.rows(), C = M.cols();
  std::vector<std::vector<mpq_class>> a(R, std::vector<mpq_class>(C));
  for (long i = 0; i < R; ++i) {
    for (long j = 0; j < C; ++j) {
      const double scale = (j % 3 == 2) ? 1000.0 : 1.0;
      const double v = std::round(M(i, j) * scale);
      EXPECT_NEAR(v, M(i, j) * scale, 1e-9);  // the geometry is integer millimetres
      a[i][j] = mpq_class(v);
    }
  }
  int rank = 0;
  for (long col = 0; col < C && rank < R; ++col) {
    long piv = -1;
    for (long i = rank; i < R; ++i) {
      if (a[i][col] != 0) {
        piv = i;
        break;
      }
    }
    if (piv < 0) continue;
    std::swap(a[rank], a[piv]);
    for (long i = 0; i < R; ++i) {
      if (i == rank || a[i][col] == 0) continue;
      const mpq_class f = a[i][col] / a[rank][col];
      for (long j = col; j < C; ++j) a[i][j] -= f * a[rank][j];
    }
    ++rank;
  }
  return rank;
}

struct Row {
  char which;
  int DB_rows, DB_cols, rank_DB, rank_LB, IM, II, IIO;
  bool c1, c2, c3;
};

}  // namespace

// Table 1 (sizes and ranks of D_B and [-D_L D_B], I_M, I_I, I_IO, conditions).
// (d)'s Condition 3 is not judged in the paper (Condition 2 fails); here: not evaluated.
TEST(MultiObject, TableOneOutcomes) {
  const Row rows[] = {
      {'a', 6, 6, 6, 6, 4, 0, 0, true, true, false},
      {'b', 6, 6, 5, 6, 4, 1, 0, false, true, false},
      {'c', 10, 6, 6, 10, 4, 4, 0, true, true, true},
      {'d', 18, 12, 12, 17, 3, 6, 1, true, false, false},
  };
  for (const Row& r : rows) {
    SCOPED_TRACE(std::string("grasp ") + r.which);
    const MultiObjectGrasp g = table1_grasp(r.which);
    const Eigen::MatrixXd DB = g.D_B();
    EXPECT_EQ(DB.rows(), r.DB_rows);
    EXPECT_EQ(DB.cols(), r.DB_cols);
    EXPECT_EQ(numerical_rank(DB), r.rank_DB);
    EXPECT_EQ(exact_rank_mm(DB), r.rank_DB);
    Eigen::MatrixXd LB(DB.rows(), g.D_L().cols() + DB.cols());
    LB << -g.D_L(), DB;
    EXPECT_EQ(numerical_rank(LB), r.rank_LB);
    EXPECT_EQ(exact_rank_mm(g.D_O()), numerical_rank(g.D_O()));
    EXPECT_EQ(motion_dimension(g), r.IM);
    const InternalForceDimensions d = internal_force_dimensions(g);
    EXPECT_EQ(d.total, r.II);
    EXPECT_EQ(d.among_objects, r.IIO);
    EXPECT_EQ(condition_1(g), r.c1);
    EXPECT_EQ(condition_2(g), r.c2);
    const Condition3Result c3 = condition_3(g);
    EXPECT_EQ(c3.holds, r.c3) << c3.reason;
    EXPECT_EQ(c3.evaluated, r.which != 'd');
  }
}

TEST(MultiObject, ConditionThreeFailsInAForTheReasonTheTextGives) {
  // (a): every edge of both finger cones points up (f_y > 0), and object-object forces
  // cancel in the pair's total: no total force can accelerate the pair's mass centre
  // down. Every +-e_k pair contains a direction with downward mass-centre acceleration
  // (or the pair is purely internal), so no k is feasible.
  const MultiObjectGrasp g = table1_grasp('a');
  const Eigen::MatrixXd V = contact_cone_edges(g);
  for (long k = 0; k < 4; ++k) EXPECT_GT(V(1, k) + V(3, k), 0.0);  // finger edges' f_y
  const Eigen::MatrixXd B = object_motion_basis(g);
  const Condition3Result c3 = condition_3(g);
  for (long k = 0; k < B.cols(); ++k) {
    const double down = B(1, k) + B(4, k);  // mass-centre y acceleration (equal masses)
    if (std::abs(down) > 1e-9) {
      EXPECT_FALSE(c3.direction_feasible[static_cast<size_t>(k)]);
    }
  }
  // (c) holds, with a positive pair margin for some k.
  const Condition3Result cc = condition_3(table1_grasp('c'));
  EXPECT_TRUE(cc.holds);
  EXPECT_GT(cc.pair_margin.maxCoeff(), 0.0);
}

TEST(MultiObject, ObjectContactForcesSolveTheDependency) {
  // Eq. 10-11: f_CO from finger forces satisfies A f_C = b, and the objects then move
  // within Ker D_O (D_O p_B'' = 0 at rest).
  const MultiObjectGrasp g = table1_grasp('c');
  Eigen::VectorXd fCB(8);
  fCB << 1, 2, -0.5, 1, 0.3, -2, 2, -1;
  const Eigen::VectorXd b = Eigen::VectorXd::Zero(2);
  const Eigen::VectorXd fCO = object_contact_forces(g, fCB, b);
  Eigen::VectorXd fC(10);
  fC << fCB, fCO;
  EXPECT_LT((dependency_matrix(g) * fC - b).norm(), 1e-12);
  const Eigen::VectorXd acc = g.mass_matrix().inverse() * g.D_B().transpose() * fC;
  EXPECT_LT((g.D_O() * acc).norm(), 1e-10);
  // (d): not unique.
  const MultiObjectGrasp d = table1_grasp('d');
  EXPECT_THROW(object_contact_forces(d, Eigen::VectorXd::Zero(8), Eigen::VectorXd::Zero(10)),
               std::domain_error);
  EXPECT_THROW(object_contact_forces(g, Eigen::VectorXd::Zero(3), b), std::invalid_argument);
}

TEST(MultiObject, SpatialTwoSpheres) {
  // Two spheres in contact on the x axis, three fingers each (tripods): I_M = 12 - 4
  // = 8 (the pair rolls on itself), I_IO = 0, and the motion is fixed by the fingers.
  std::vector<GraspObject> objs(2);
  objs[0].center = Eigen::Vector3d(-0.03, 0, 0);
  objs[1].center = Eigen::Vector3d(0.03, 0, 0);
  for (auto& o : objs) o.inertia = Eigen::Matrix3d::Identity() * 0.4 * 0.03 * 0.03;
  std::vector<FingerObjectContact> fingers;
  for (int i = 0; i < 2; ++i) {
    const double s = i == 0 ? -1.0 : 1.0;
    for (double a : {0.0, 2 * M_PI / 3, 4 * M_PI / 3}) {
      FingerObjectContact c;
      c.object = i;
      const Eigen::Vector3d dir(s * 0.5, std::cos(a) * 0.866, std::sin(a) * 0.866);
      c.point = objs[i].center + 0.03 * dir.normalized();
      c.normal = -dir;
      c.mu_torsion = 0.005;
      fingers.push_back(c);
    }
  }
  ObjectObjectContact oc;
  oc.object_i = 0;
  oc.object_l = 1;
  oc.point = Eigen::Vector3d::Zero();
  oc.normal = Eigen::Vector3d(-1, 0, 0);
  oc.mu_torsion = 0.005;
  const MultiObjectGrasp g(GraspSpace::kSpatial, objs, fingers, {oc});
  EXPECT_EQ(g.D_B().rows(), 28);
  EXPECT_EQ(motion_dimension(g), 8);
  EXPECT_TRUE(condition_1(g));
  EXPECT_TRUE(condition_2(g));
  EXPECT_EQ(internal_force_dimensions(g).among_objects, 0);
  EXPECT_EQ(internal_force_dimensions(g).total, 28 - 12);
  EXPECT_TRUE(condition_3(g).evaluated);
}

TEST(MultiObject, BadInputIsNamed) {
  GraspObject o;
  FingerObjectContact f;
  f.object = 0;
  EXPECT_THROW(MultiObjectGrasp(GraspSpace::kPlanar, {}, {f}, {}), std::invalid_argument);
  try {
    MultiObjectGrasp(GraspSpace::kPlanar, {o}, {}, {});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no contact"), std::string::npos);
  }
  FingerObjectContact off = f;
  off.object = 3;
  EXPECT_THROW(MultiObjectGrasp(GraspSpace::kPlanar, {o}, {off}, {}), std::invalid_argument);
  FingerObjectContact zero = f;
  zero.normal = Eigen::Vector3d::UnitZ();  // zero in the plane
  EXPECT_THROW(MultiObjectGrasp(GraspSpace::kPlanar, {o}, {zero}, {}), std::invalid_argument);
  GraspObject light = o;
  light.mass = 0.0;
  EXPECT_THROW(MultiObjectGrasp(GraspSpace::kPlanar, {light}, {f}, {}), std::invalid_argument);
  ObjectObjectContact self;
  self.object_i = 0;
  self.object_l = 0;
  EXPECT_THROW(MultiObjectGrasp(GraspSpace::kPlanar, {o, o}, {f}, {self}), std::invalid_argument);
  FingerObjectContact nofriction = f;
  nofriction.mu = 0.0;
  EXPECT_THROW(MultiObjectGrasp(GraspSpace::kPlanar, {o}, {nofriction}, {}),
               std::invalid_argument);
  EXPECT_THROW(table1_grasp('e'), std::invalid_argument);
}

// A sphere (r = 30 mm) held by fingers on its equator, spatial, mu = 0.5.
MultiObjectGrasp sphere_on_equator(const std::vector<double>& angles, double mu_torsion) {
  GraspObject o;
  o.inertia = Eigen::Matrix3d::Identity() * 0.4 * 0.03 * 0.03;
  std::vector<FingerObjectContact> fingers;
  for (double a : angles) {
    FingerObjectContact c;
    c.object = 0;
    const Eigen::Vector3d dir(std::cos(a), std::sin(a), 0.0);
    c.point = 0.03 * dir;
    c.normal = -dir;
    c.mu = 0.5;
    c.mu_torsion = mu_torsion;
    fingers.push_back(c);
  }
  return MultiObjectGrasp(GraspSpace::kSpatial, {o}, fingers, {});
}

TEST(MultiObject, SpatialCondition3WithoutSpinFriction) {
  // mu_torsion = 0: the contacts' cones have no moment about the normal (n_n = 0). The
  // expected values are closed forms for one object (Condition 3 is then "every +-e_k
  // acceleration is made by forces in the cones", i.e. force closure):
  // - two antipodal fingers: no force at the two contacts has a moment about their common
  //   axis (every force there meets the axis), so it fails; with spin friction the two
  //   normal moments make it, and it holds;
  // - three fingers at 120 degrees: a hard-finger force-closure grasp (frictional forces
  //   tangent to the equator turn the sphere about z, vertical ones about x and y), so it
  //   holds without spin friction.
  const Condition3Result two_hard = condition_3(sphere_on_equator({0.0, M_PI}, 0.0));
  EXPECT_TRUE(two_hard.evaluated);
  EXPECT_FALSE(two_hard.holds);
  EXPECT_TRUE(condition_3(sphere_on_equator({0.0, M_PI}, 0.005)).holds);
  const Condition3Result three_hard =
      condition_3(sphere_on_equator({0.0, 2 * M_PI / 3, 4 * M_PI / 3}, 0.0));
  EXPECT_TRUE(three_hard.evaluated);
  EXPECT_TRUE(three_hard.holds) << three_hard.reason;
  // The n_n = 0 cone lies inside every mu_torsion > 0 cone: the edges at 0 are the means
  // of the +-mu_torsion edges (sides + sides columns against 2 sides).
  const MultiObjectGrasp g0 = sphere_on_equator({0.0, M_PI}, 0.0);
  const MultiObjectGrasp g1 = sphere_on_equator({0.0, M_PI}, 0.005);
  const Eigen::MatrixXd V0 = contact_cone_edges(g0, 4), V1 = contact_cone_edges(g1, 4);
  ASSERT_EQ(V0.cols() * 2, V1.cols());
  EXPECT_TRUE(V0.row(3).isZero(0.0));
  EXPECT_TRUE(V0.row(7).isZero(0.0));
}
