// Seed 001: polyhedral cones (fig. 2), contact force sets (eq. 7-9), T-total F/M sets
// (eq. 10-13), Theorem 1's torque set (eq. 14-18) and Theorem 2 on the sphere example
// of sec. 4.2. References: closed-form cone geometry; exact LPs over the same
// polyhedra (support functions: an independent way to the same sets); brute-force
// sampling of torques and of contact forces inside each set.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "dexhand/envelop/contact_force_set.hpp"
#include "dexhand/envelop/exact_polyhedron.hpp"
#include "dexhand/envelop/polyhedral_friction_cone.hpp"
#include "dexhand/envelop/positive_manipulation.hpp"
#include "dexhand/envelop/sphere_envelop_example.hpp"
#include "dexhand/envelop/torque_set.hpp"
#include "dexhand/envelop/total_force_set.hpp"

using namespace dexhand;

namespace {

constexpr auto kOuter = PyramidKind::kCircumscribed;

// The joint lambda polyhedron of all fingers: block-diagonal J^T V, lambda >= 0.
struct JointPolyhedron {
  Eigen::MatrixXd JtV, W;  // torques, total wrench (6 x K) per lambda
  Eigen::VectorXd tau;
};
JointPolyhedron joint_polyhedron(const SphereEnvelopExample& ex,
                                 const std::vector<Eigen::VectorXd>& taus) {
  std::vector<Eigen::MatrixXd> V, W;
  long rows = 0, cols = 0;
  for (const auto& f : ex.fingers) {
    V.push_back(polyhedral_cone_span(f.contacts, ex.sides, kOuter));
    W.push_back(total_wrench_map(f, ex.center) * V.back());
    rows += f.num_joints();
    cols += V.back().cols();
  }
  JointPolyhedron p;
  p.JtV = Eigen::MatrixXd::Zero(rows, cols);
  p.W = Eigen::MatrixXd::Zero(6, cols);
  p.tau.resize(rows);
  long r = 0, c = 0;
  for (size_t i = 0; i < ex.fingers.size(); ++i) {
    const long s = ex.fingers[i].num_joints(), k = V[i].cols();
    p.JtV.block(r, c, s, k) = ex.fingers[i].jacobian.transpose() * V[i];
    p.W.block(0, c, 6, k) = W[i];
    p.tau.segment(r, s) = taus[i];
    r += s;
    c += k;
  }
  return p;
}

// min over the polyhedron of a^T W lambda by an exact LP: -inf if unbounded, NaN if empty.
double lp_min(const JointPolyhedron& p, const Eigen::VectorXd& a) {
  const long K = p.JtV.cols();
  const LinearProgramResult r =
      exact_lp_maximize(-(p.W.transpose() * a), p.JtV, p.tau, -Eigen::MatrixXd::Identity(K, K),
                        Eigen::VectorXd::Zero(K));
  if (r.status == LpStatus::kInfeasible) return std::nan("");
  if (r.status == LpStatus::kUnbounded) return -INFINITY;
  return -r.value;
}

}  // namespace

TEST(PolyhedralCone, InscribedEdgesOnTheConeCircumscribedFacesTangent) {
  const double mu = std::tan(M_PI / 8);
  const Contact c(Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0.3, -0.2, 1.0),
                  ContactModel::kHardFinger, mu);
  for (int L : {3, 4, 6}) {
    const Eigen::MatrixXd in = polyhedral_cone_span(c, L, PyramidKind::kInscribed);
    const Eigen::MatrixXd out = polyhedral_cone_span(c, L, kOuter);
    ASSERT_EQ(in.cols(), L);
    for (long k = 0; k < L; ++k) {
      EXPECT_NEAR(in.col(k).norm(), 1.0, 1e-12);
      // Inscribed edges lie on the exact cone: angle atan(mu) from the normal.
      EXPECT_NEAR(std::acos(in.col(k).dot(c.normal())), M_PI / 8, 1e-12);
      // Circumscribed edges: tan(angle) = mu / cos(pi / L) (outside the cone).
      EXPECT_NEAR(std::tan(std::acos(out.col(k).dot(c.normal()))), mu / std::cos(M_PI / L),
                  1e-12);
    }
  }
  EXPECT_THROW(polyhedral_cone_span(c, 2, kOuter), std::invalid_argument);
  EXPECT_THROW(polyhedral_cone_span(std::vector<Contact>{}, 4, kOuter), std::invalid_argument);
  const Contact soft(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), ContactModel::kSoftFinger,
                     0.5, 0.01);
  EXPECT_THROW(polyhedral_cone_span(soft, 4, kOuter), std::invalid_argument);
}

TEST(ContactForceSet, VerticesBalanceTheTorquesAndSpanTheWholeSet) {
  const SphereEnvelopExample ex = sphere_envelop_example();
  const FingerContacts& f = ex.fingers[0];
  const Eigen::VectorXd tau = ex.torques(0.7, 0.05)[0];
  const ContactForceSet s = contact_force_set(f, tau, ex.sides, kOuter);
  ASSERT_FALSE(s.empty());
  EXPECT_TRUE(s.bounded());  // no zero-torque contact force: each link's cone misses its joint
  const Eigen::MatrixXd JtV = f.jacobian.transpose() * s.span;
  for (long k = 0; k < s.lambda_vertices.cols(); ++k) {
    EXPECT_LT((JtV * s.lambda_vertices.col(k) - tau).norm(), 1e-12);
    EXPECT_GE(s.lambda_vertices.col(k).minCoeff(), 0.0);
    EXPECT_LT((f.jacobian.transpose() * s.force_vertices.col(k) - tau).norm(), 1e-12);
  }
  // Support function in random directions: max over the vertices = exact LP optimum.
  std::mt19937 rng(17);
  std::normal_distribution<double> n01;
  const long K = s.span.cols();
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd a(K);
    for (long i = 0; i < K; ++i) a(i) = n01(rng);
    const LinearProgramResult lp = exact_lp_maximize(
        a, JtV, tau, -Eigen::MatrixXd::Identity(K, K), Eigen::VectorXd::Zero(K));
    ASSERT_EQ(lp.status, LpStatus::kOptimal);
    EXPECT_NEAR((a.transpose() * s.lambda_vertices).maxCoeff(), lp.value, 1e-12);
  }
  // Torques no contact force can balance (negative: the cones cannot pull): empty.
  EXPECT_TRUE(contact_force_set(f, -tau, ex.sides, kOuter).empty());
}

TEST(TotalForceSet, MinkowskiSumMatchesTheJointPolyhedron) {
  const SphereEnvelopExample ex = sphere_envelop_example();
  const auto taus = ex.torques(0.6, 0.03);
  const TotalForceSet t = total_force_set(ex.fingers, taus, ex.center, ex.sides, kOuter);
  ASSERT_FALSE(t.empty());
  const JointPolyhedron p = joint_polyhedron(ex, taus);
  std::mt19937 rng(3);
  std::normal_distribution<double> n01;
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd a(6);
    for (int i = 0; i < 6; ++i) a(i) = n01(rng);
    EXPECT_NEAR((a.transpose() * t.vertices).minCoeff(), lp_min(p, a), 1e-9);
  }
}

TEST(TorqueSet, TheoremOneAgreesWithExactLpAndBruteForceSampling) {
  const SphereEnvelopExample ex = sphere_envelop_example();
  const DesiredRegion region = desired_region(ex.planes);
  const std::vector<Eigen::VectorXd> lo(2, Eigen::Vector2d(0.0, 0.0));
  const std::vector<Eigen::VectorXd> hi(2, Eigen::Vector2d(1.0, 0.2));
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  int inside = 0, outside = 0;
  for (double t11 = 0.1; t11 <= 1.0 + 1e-9; t11 += 0.1) {
    for (double t12 = 0.0; t12 <= 0.2 + 1e-9; t12 += 0.01) {
      const auto taus = ex.torques(t11, t12);
      const TorqueSetMembership m =
          torque_set_membership(ex.fingers, taus, ex.center, region, lo, hi, ex.sides, kOuter);
      ASSERT_TRUE(m.realizable);
      // Independent decision: per hyperplane, the exact LP minimum of c^T f_T >= 0.
      const JointPolyhedron p = joint_polyhedron(ex, taus);
      bool lp_in = true;
      for (long h = 0; h < region.force_normals.cols(); ++h) {
        Eigen::VectorXd a = Eigen::VectorXd::Zero(6);
        a.head<3>() = region.force_normals.col(h);
        const double mn = lp_min(p, a);
        EXPECT_NEAR(mn, m.margins(h), 1e-9);
        EXPECT_EQ(m.hyperplane_holds[static_cast<size_t>(h)], mn >= 0.0);
        lp_in = lp_in && mn >= 0.0;
      }
      EXPECT_EQ(m.in_set, lp_in) << t11 << " " << t12;
      if (m.in_set) {
        ++inside;
        // Brute force: random contact forces in the set (convex combinations of the
        // vertices of each finger's set) give total forces in the desired region.
        const TotalForceSet t = total_force_set(ex.fingers, taus, ex.center, ex.sides, kOuter);
        for (int trial = 0; trial < 50; ++trial) {
          Eigen::VectorXd w = Eigen::VectorXd::Zero(t.vertices.cols());
          for (long k = 0; k < w.size(); ++k) w(k) = std::pow(u01(rng), 4);
          const Eigen::Vector3d f = (t.vertices * (w / w.sum())).head<3>();
          EXPECT_GE((region.force_normals.transpose() * f).minCoeff(), -1e-12);
        }
      } else {
        ++outside;
        // The certificate: a feasible contact force whose total force leaves the region.
        ASSERT_GE(m.witness_hyperplane, 0);
        Eigen::VectorXd lam(p.JtV.cols());
        lam << m.witness_lambda[0], m.witness_lambda[1];
        EXPECT_LT((p.JtV * lam - p.tau).norm(), 1e-12);
        EXPECT_GE(lam.minCoeff(), 0.0);
        const Eigen::Vector3d f = (p.W * lam).head<3>();
        EXPECT_LT(region.force_normals.col(m.witness_hyperplane).dot(f), 0.0);
      }
    }
  }
  // Fig. 9(a): a non-empty torque set, and torques outside it.
  EXPECT_GT(inside, 5);
  EXPECT_GT(outside, 5);
  // Limits: the same torques beyond tau_max are not in T_c.
  const TorqueSetMembership big = torque_set_membership(
      ex.fingers, ex.torques(2.0, 0.1), ex.center, region, lo, hi, ex.sides, kOuter);
  EXPECT_FALSE(big.within_limits);
  EXPECT_FALSE(big.in_set);
}

TEST(PositiveManipulation, TheoremTwoOnTheSphereExample) {
  // With the T-fingers close to the sphere's mid-plane (l = 0.02 m, base 70 degrees) the
  // projected cones are narrow enough: at torques inside T_c, case 1 holds on both
  // planes (the T-total moment about the P-contact is clockwise, negative).
  const SphereEnvelopExample near = sphere_envelop_example(M_PI / 36, 70 * M_PI / 180, 0.02);
  const auto good = near.torques(0.8, 0.08);
  ASSERT_TRUE(torque_set_membership(near.fingers, good, near.center, desired_region(near.planes),
                                    {}, {}, near.sides, kOuter)
                  .in_set);
  const ManipulationCheck c =
      positive_manipulation(near.fingers, good, near.center, near.planes, near.sides, kOuter);
  EXPECT_TRUE(c.force_in_region);
  EXPECT_TRUE(c.case1);
  EXPECT_FALSE(c.case2);  // a point contact: m_Tc1 = m_Tc2, case 2 cannot hold
  EXPECT_TRUE(c.holds);
  EXPECT_LT(c.moment_edge1_max, 0.0);
  EXPECT_EQ(c.moment_edge1_max, c.moment_edge2_max);
  // Brute force on the moment: sampled total wrenches have a negative moment about p.
  const TotalForceSet t = total_force_set(near.fingers, good, near.center, near.sides, kOuter);
  const ProjectionPlane& pl = near.planes[0];
  const Eigen::Vector3d k = pl.push.cross(pl.up);
  for (long v = 0; v < t.vertices.cols(); ++v) {
    const Eigen::Vector3d f = t.vertices.col(v).head<3>(), m = t.vertices.col(v).tail<3>();
    EXPECT_LT(k.dot(m + (near.center - pl.edge1).cross(f)), 0.0);
  }
  // Too much torque at joint 2 pushes the sphere down: (i) fails, no manipulation.
  const ManipulationCheck bad = positive_manipulation(near.fingers, near.torques(0.4, 0.4),
                                                      near.center, near.planes, near.sides, kOuter);
  EXPECT_FALSE(bad.force_in_region);
  EXPECT_FALSE(bad.holds);
  // The paper's l = 0.1 m: T_c is non-empty, but the contacts 0.05 m off the mid-plane
  // widen the projected cones and some T-total forces pass below the P-contact: (ii)
  // fails (a finding on our construction, not the paper's figure).
  const SphereEnvelopExample paper = sphere_envelop_example();
  const auto in_tc = paper.torques(0.8, 0.04);
  ASSERT_TRUE(torque_set_membership(paper.fingers, in_tc, paper.center,
                                    desired_region(paper.planes), {}, {}, paper.sides, kOuter)
                  .in_set);
  const ManipulationCheck p =
      positive_manipulation(paper.fingers, in_tc, paper.center, paper.planes, paper.sides, kOuter);
  EXPECT_TRUE(p.force_in_region);
  EXPECT_GT(p.moment_edge1_max, 0.0);
  EXPECT_FALSE(p.holds);
}

TEST(EnvelopSets, BadInputIsNamed) {
  const SphereEnvelopExample ex = sphere_envelop_example();
  FingerContacts empty;
  empty.jacobian.resize(0, 2);
  EXPECT_THROW(contact_force_set(empty, Eigen::Vector2d(1, 1), 4, kOuter), std::invalid_argument);
  try {
    contact_force_set(ex.fingers[0], Eigen::Vector3d(1, 1, 1), 4, kOuter);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("tau has 3 entries"), std::string::npos);
  }
  EXPECT_THROW(contact_force_set(ex.fingers[0], Eigen::Vector2d(NAN, 1), 4, kOuter),
               std::invalid_argument);
  EXPECT_THROW(total_force_set({}, {}, ex.center, 4, kOuter), std::invalid_argument);
  EXPECT_THROW(total_force_set(ex.fingers, ex.torques(1, 1), Eigen::Vector3d(NAN, 0, 0), 4,
                               kOuter),
               std::invalid_argument);
  DesiredRegion none;
  none.force_normals.resize(3, 0);
  none.moment_normals.resize(3, 0);
  EXPECT_THROW(torque_set_membership(ex.fingers, ex.torques(1, 0.1), ex.center, none, {}, {}, 4,
                                     kOuter),
               std::invalid_argument);
  ProjectionPlane p = ex.planes[0];
  p.up = p.push;  // not orthogonal
  EXPECT_THROW(positive_manipulation(ex.fingers, ex.torques(1, 0.1), ex.center, p, 4, kOuter),
               std::invalid_argument);
  // Torques no contact force balances: Theorem 2 has no set to judge.
  EXPECT_THROW(positive_manipulation(ex.fingers, ex.torques(-1, 0.1), ex.center, ex.planes[0], 4,
                                     kOuter),
               std::invalid_argument);
  EXPECT_THROW(sphere_envelop_example(0.0), std::invalid_argument);
  EXPECT_THROW(revolute_point_jacobian(Eigen::Matrix3Xd::Zero(3, 2), Eigen::Matrix3Xd::Zero(3, 2),
                                       0, Eigen::Vector3d::Zero()),
               std::invalid_argument);
}

TEST(TorqueSet, MomentHyperplanesAreDecidedOnTheTotalMomentSet) {
  // Eq. 15/17: c_j^T G_M V y >= 0. Reference: the exact LP minimum of c_j^T m_T over the
  // joint lambda polyhedron, for +-y (the sphere example's moments about the centre
  // have both signs about y, so exactly one of +-c can hold, or neither).
  const SphereEnvelopExample ex = sphere_envelop_example();
  const auto taus = ex.torques(0.8, 0.04);
  const JointPolyhedron p = joint_polyhedron(ex, taus);
  for (double s : {1.0, -1.0}) {
    DesiredRegion r;
    r.force_normals.resize(3, 0);
    r.moment_normals = Eigen::Vector3d(0, s, 0);
    const TorqueSetMembership m =
        torque_set_membership(ex.fingers, taus, ex.center, r, {}, {}, ex.sides, kOuter);
    Eigen::VectorXd a = Eigen::VectorXd::Zero(6);
    a(4) = s;
    const double mn = lp_min(p, a);
    EXPECT_NEAR(m.margins(0), mn, 1e-9);
    EXPECT_EQ(m.in_set, mn >= 0.0);
  }
}

TEST(PositiveManipulation, SurfaceContactEdgesMatchTheVertices) {
  // A contact segment 2 cm long along t_1 (fig. 6(a)): the reported moment ranges about
  // both edges equal min/max over the T-total set's vertices (brute force), and the
  // cases follow from those signs.
  const SphereEnvelopExample near = sphere_envelop_example(M_PI / 36, 70 * M_PI / 180, 0.02);
  const auto taus = near.torques(0.8, 0.08);
  const TotalForceSet t = total_force_set(near.fingers, taus, near.center, near.sides, kOuter);
  for (double half : {0.01, 0.05}) {
    ProjectionPlane pl = near.planes[0];
    pl.edge1 = pl.edge1 + half * pl.up;
    pl.edge2 = pl.edge2 - half * pl.up;
    const ManipulationCheck c =
        positive_manipulation(near.fingers, taus, near.center, pl, near.sides, kOuter);
    const Eigen::Vector3d k = pl.push.cross(pl.up);
    double lo1 = INFINITY, hi1 = -INFINITY, lo2 = INFINITY, hi2 = -INFINITY;
    for (long v = 0; v < t.vertices.cols(); ++v) {
      const Eigen::Vector3d f = t.vertices.col(v).head<3>(), m = t.vertices.col(v).tail<3>();
      const double m1 = k.dot(m + (near.center - pl.edge1).cross(f));
      const double m2 = k.dot(m + (near.center - pl.edge2).cross(f));
      lo1 = std::min(lo1, m1);
      hi1 = std::max(hi1, m1);
      lo2 = std::min(lo2, m2);
      hi2 = std::max(hi2, m2);
    }
    EXPECT_NEAR(c.moment_edge1_min, lo1, 1e-9);
    EXPECT_NEAR(c.moment_edge1_max, hi1, 1e-9);
    EXPECT_NEAR(c.moment_edge2_min, lo2, 1e-9);
    EXPECT_NEAR(c.moment_edge2_max, hi2, 1e-9);
    EXPECT_EQ(c.case1, c.force_in_region && hi1 < 0 && hi2 < 0);
    EXPECT_EQ(c.case2, c.force_in_region && lo1 > 0 && hi2 < 0);
  }
}
