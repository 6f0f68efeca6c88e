// ForceDistribution (the OSQP force-distribution QP of the loop). Expected values: a
// closed-form two-finger pinch holding a weight, the exact-cone/balance/bound checks of
// the returned forces, infeasible cases with a known reason, the input checks, and zero
// heap allocations per call (tests/cpp/alloc_counter.hpp counts new/delete AND malloc,
// so OSQP's C allocations count too). The comparison with a second QP solver (the Python
// osqp package, scipy) is in tests/python/test_grasp.py.
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "dexhand/grasp/force_closure.hpp"
#include "dexhand/grasp/force_distribution.hpp"
#include "dexhand/grasp/friction_cone.hpp"
#include "grasp/grasp_fixtures.hpp"

namespace dexhand {
namespace {

using testing::equator_contacts;
using testing::sphere_contact;

// Tests never depend on wall-clock time: the time limit (a wall-clock bound, for the
// loop) is off here, so a loaded machine cannot change an outcome; max_iter still bounds.
ForceDistributionSettings det() {
  ForceDistributionSettings s;
  s.time_limit_us = 0.0;
  return s;
}

Wrench gravity(double mass) { return make_wrench(Eigen::Vector3d(0, 0, -9.81 * mass), Eigen::Vector3d::Zero()); }

void expect_valid(const Grasp& g, const ForceDistributionResult& r, const Wrench& w, double f_min, double f_max) {
  ASSERT_TRUE(r.feasible) << to_string(r.status);
  EXPECT_TRUE((g.grasp_matrix() * r.forces + w).isZero(1e-9));
  for (int i = 0; i < g.num_contacts(); ++i) {
    const auto li = r.forces.segment(g.offset(i), g.contact(i).size());
    EXPECT_GE(cone_margin(g.contact(i), li), -1e-5);
    EXPECT_GE(li[0], f_min - 1e-5);
    EXPECT_LE(li[0], f_max + 1e-5);
  }
  EXPECT_LE(r.balance_residual, 1e-9);
}

TEST(ForceDistribution, TwoFingerPinchHoldingAWeightHasTheClosedFormForces) {
  // Fingers at +-x pinching a 0.2 kg object: each carries half the weight, 0.981 N, as
  // friction. The gentlest grip (lambda_d = 0) puts f_n at the pyramid edge. With the
  // contact-frame convention, the upward force is along -o (contact at +x: n = -x,
  // t = y, o = -z), an inscribed-pyramid edge for L = 8 (phi = 270 deg), so the edge
  // is on the exact cone: f_n = 0.981 / mu.
  const Grasp g(equator_contacts(2, 0.5));
  ForceDistributionSettings s = det();
  s.eps_abs = s.eps_rel = 1e-8;
  ForceDistribution fd(g, s);
  EXPECT_EQ(fd.grasp_rank(), 5);
  EXPECT_EQ(fd.num_variables(), 1);
  const Wrench w = gravity(0.2);
  const ForceDistributionResult& r = fd.solve(g, w, 0.1, 50.0);
  expect_valid(g, r, w, 0.1, 50.0);
  const double ft = 0.981, fn = ft / 0.5;
  for (int i = 0; i < 2; ++i) {
    // Contact i's o axis is -z at +x and also -z at -x ((+x) x (-y)... see contact.hpp).
    const Contact& c = g.contact(i);
    const Eigen::Vector3d F = c.frame() * r.forces.segment<3>(3 * i);
    EXPECT_NEAR(r.forces[3 * i], fn, 1e-5);
    EXPECT_NEAR(F.z(), ft, 1e-7);
  }
  EXPECT_NEAR(r.margin, 0.0, 1e-5);  // on the cone wall: the gentlest grip
  EXPECT_EQ(r.status, ForceStatus::kSolved);
}

TEST(ForceDistribution, DesiredSqueezeIsMetWhenItIsFeasible) {
  // Three fingers, no external wrench, desired internal force: 3 N along each normal
  // (an internal force by symmetry). It is feasible, so the QP returns it exactly.
  const Grasp g(equator_contacts(3, 0.5));
  ForceDistribution fd(g, det());
  Eigen::VectorXd d = Eigen::VectorXd::Zero(9);
  d[0] = d[3] = d[6] = 3.0;
  const ForceDistributionResult& r = fd.solve(g, Wrench::Zero(), 0.5, 10.0, d);
  expect_valid(g, r, Wrench::Zero(), 0.5, 10.0);
  EXPECT_TRUE(r.forces.isApprox(d, 1e-5));
  EXPECT_NEAR(r.margin, 3.0 * 0.5 / std::sqrt(1.25), 1e-4);
}

TEST(ForceDistribution, RandomFeasibleGraspsGiveValidForces) {
  std::mt19937 rng(8);
  std::normal_distribution<double> n;
  const Grasp g0(testing::four_finger_contacts(0.6));
  ForceDistribution fd(g0, det());
  Grasp g = g0;
  int feasible = 0;
  for (int k = 0; k < 200; ++k) {
    for (int i = 0; i < 4; ++i) {
      const Contact& c = g0.contact(i);
      const Eigen::Vector3d dp(0.002 * n(rng), 0.002 * n(rng), 0.002 * n(rng));
      g.update_contact(i, c.point() + dp, -(c.point() + dp));
    }
    Wrench w;
    w << 2.0 * n(rng), 2.0 * n(rng), 2.0 * n(rng), 0.02 * n(rng), 0.02 * n(rng), 0.02 * n(rng);
    const ForceDistributionResult& r = fd.solve(g, w, 0.5, 40.0);
    if (r.feasible) {
      ++feasible;
      expect_valid(g, r, w, 0.5, 40.0);
      EXPECT_TRUE(r.polished);
    } else {
      EXPECT_TRUE(r.forces.array().isNaN().all());
    }
  }
  EXPECT_GT(feasible, 150);  // a force-closure grasp with generous bounds: nearly all
}

TEST(ForceDistribution, PolishedAnswerEqualsOsqpRunToATightTolerance) {
  // The verified active-set answer (default settings) against OSQP alone (no polishing,
  // no reuse) run to eps 1e-10 on the same moving grasp: the same optimum.
  std::mt19937 rng(12);
  std::normal_distribution<double> n;
  const Grasp g0(testing::four_finger_contacts(0.6));
  Grasp g = g0;
  ForceDistribution fast(g0, det());
  ForceDistributionSettings tight = det();
  tight.polish_interval = 0;
  tight.reuse_active_set = false;
  tight.eps_abs = tight.eps_rel = 1e-10;
  tight.max_iter = 200000;
  ForceDistribution slow(g0, tight);
  int compared = 0;
  for (int k = 0; k < 100; ++k) {
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector3d p = g0.contact(i).point() + Eigen::Vector3d(0.001 * n(rng), 0.001 * n(rng), 0.001 * n(rng));
      g.update_contact(i, p, -p);
    }
    const Wrench w = make_wrench(Eigen::Vector3d(0.3 * n(rng), 0.3 * n(rng), -1.0), Eigen::Vector3d(0.003 * n(rng), 0.003 * n(rng), 0.003 * n(rng)));
    const ForceDistributionResult a = fast.solve(g, w, 0.2, 20.0);
    const ForceDistributionResult& b = slow.solve(g, w, 0.2, 20.0);
    ASSERT_EQ(a.feasible, b.feasible) << k;
    if (!a.feasible) continue;
    ++compared;
    EXPECT_TRUE(a.polished);
    EXPECT_LT((a.forces - b.forces).cwiseAbs().maxCoeff(), 1e-6) << k;
  }
  EXPECT_GT(compared, 90);
}

TEST(ForceDistribution, ThreeFingersAtPyramidEdgesGiveTheClosedForm) {
  // Three equator fingers holding 0.3 kg, gentlest grip: each carries 0.981 N upward
  // as friction. By the contact.hpp convention "up" is +t (n horizontal, t = z) or, for
  // the contact at +x where y and z tie, -o: both pyramid edges (phi = 0, 270 deg), on
  // the exact cone, so f_n = 0.981 / mu exactly. Six active faces for three variables:
  // a degenerate vertex that polishing must handle.
  const Grasp g(equator_contacts(3, 0.5));
  ForceDistribution fd(g, det());
  const ForceDistributionResult& r = fd.solve(g, gravity(0.3), 0.1, 10.0);
  expect_valid(g, r, gravity(0.3), 0.1, 10.0);
  EXPECT_TRUE(r.polished);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(r.forces[3 * i], 0.981 / 0.5, 1e-9);
    const Eigen::Vector3d F = g.contact(i).frame() * r.forces.segment<3>(3 * i);
    EXPECT_NEAR(F.z(), 0.981, 1e-9);
  }
}

TEST(ForceDistribution, EveryTickOfAFastMovingGraspIsSolvedAndPolished) {
  // The benchmark's trajectory (bench_force_distribution.cpp, gentlest grip): contacts
  // rolling at up to ~15 mm/s and a disturbance varying at 3-10 rad/s, 20,000 ticks.
  // Every tick is feasible (a force-closure grasp with generous bounds), and every
  // answer is the KKT-verified optimum, degenerate vertices included.
  const double r = 0.03;
  const double base[4][2] = {{0.1, 0.5}, {2.0, -0.2}, {3.1, -0.3}, {4.3, -0.1}};
  std::vector<Contact> cs;
  for (const auto& b : base) cs.push_back(sphere_contact(b[0], b[1], r, ContactModel::kHardFinger, 0.6));
  Grasp g(cs);
  ForceDistribution fd(g, det());
  int feasible = 0, polished = 0;
  const int ticks = 20000;
  for (int t = 0; t < ticks; ++t) {
    const double time = 1e-3 * t;
    for (int i = 0; i < 4; ++i) {
      const double az = base[i][0] + 0.15 * std::sin(3.5 * time + i);
      const double el = base[i][1] + 0.10 * std::sin(2.5 * time + 2 * i);
      const Eigen::Vector3d p(r * std::cos(el) * std::cos(az), r * std::cos(el) * std::sin(az), r * std::sin(el));
      g.update_contact(i, p, -p);
    }
    Wrench w;
    w << 0.3 * std::sin(6.5 * time), 0.2 * std::cos(4.5 * time), -0.981 + 0.2 * std::sin(10.5 * time),
        0.004 * std::sin(5.5 * time), 0.003 * std::cos(3.0 * time), 0.002 * std::sin(8.5 * time);
    const ForceDistributionResult& res = fd.solve(g, w, 0.2, 20.0);
    feasible += res.feasible ? 1 : 0;
    polished += res.polished ? 1 : 0;
  }
  EXPECT_EQ(feasible, ticks);
  EXPECT_EQ(polished, ticks);
}

TEST(ForceDistribution, InfeasibleCasesSaySoAndReturnNoForces) {
  const Grasp g(equator_contacts(3, 0.2));
  ForceDistribution fd(g, det());
  // f_max too low to hold 5 kg with mu = 0.2: needs sum f_n >= 49 / 0.2.
  const ForceDistributionResult& r = fd.solve(g, gravity(5.0), 0.1, 5.0);
  EXPECT_FALSE(r.feasible);
  EXPECT_NE(r.status, ForceStatus::kSolved);
  EXPECT_TRUE(r.forces.array().isNaN().all());
  EXPECT_TRUE(std::isnan(r.margin));
  // Same grasp, enough force allowed: feasible again (the warm start recovers).
  const ForceDistributionResult& r2 = fd.solve(g, gravity(0.1), 0.1, 50.0);
  expect_valid(g, r2, gravity(0.1), 0.1, 50.0);
}

TEST(ForceDistribution, PrimalInfeasibleIsDetected) {
  const Grasp g(equator_contacts(3, 0.2));
  ForceDistributionSettings s;
  s.max_iter = 4000;
  s.time_limit_us = 0.0;
  ForceDistribution fd(g, s);
  EXPECT_EQ(fd.solve(g, gravity(5.0), 0.1, 5.0).status, ForceStatus::kInfeasible);
}

TEST(ForceDistribution, TwoFingersCannotResistATorqueAboutTheirAxis) {
  const Grasp g(equator_contacts(2, 0.5));
  ForceDistribution fd(g, det());
  const Wrench w = make_wrench(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.01, 0, 0));
  const ForceDistributionResult& r = fd.solve(g, w, 0.1, 50.0);
  EXPECT_EQ(r.status, ForceStatus::kUnbalanceable);
  EXPECT_FALSE(r.feasible);
  EXPECT_NEAR(r.balance_residual, 0.01, 1e-12);
}

TEST(ForceDistribution, SoftFingersResistTheAxialTorqueWithinTheTorsionLimit) {
  // Two soft fingers along x, mu_t = 0.01 m: a torque tau about x needs |m_n| = tau / 2
  // per finger <= 0.01 f_n, so with f_max = 5 N at most 0.1 N m.
  const Grasp g(equator_contacts(2, 0.5, ContactModel::kSoftFinger, 0.03, 0.01));
  ForceDistribution fd(g, det());
  const Wrench ok = make_wrench(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.05, 0, 0));
  expect_valid(g, fd.solve(g, ok, 0.1, 5.0), ok, 0.1, 5.0);
  const Wrench too_much = make_wrench(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.15, 0, 0));
  EXPECT_FALSE(fd.solve(g, too_much, 0.1, 5.0).feasible);
}

TEST(ForceDistribution, FrictionlessContactsAndWeights) {
  // Seven frictionless contacts on the faces of the cube [-1, 1]^3 (normals inward),
  // in form closure (checked below by the force-closure LP): rank 6, m = 7, one
  // internal force.
  const ContactModel F = ContactModel::kFrictionless;
  std::vector<Contact> cs = {
      Contact(Eigen::Vector3d(-1, -0.2, -0.3), Eigen::Vector3d(1, 0, 0), F),
      Contact(Eigen::Vector3d(1, 0.5, -0.1), Eigen::Vector3d(-1, 0, 0), F),
      Contact(Eigen::Vector3d(-0.2, -1, 0.6), Eigen::Vector3d(0, 1, 0), F),
      Contact(Eigen::Vector3d(0.5, 1, 0.4), Eigen::Vector3d(0, -1, 0), F),
      Contact(Eigen::Vector3d(0.1, 0.6, -1), Eigen::Vector3d(0, 0, 1), F),
      Contact(Eigen::Vector3d(-0.5, -0.4, 1), Eigen::Vector3d(0, 0, -1), F),
      Contact(Eigen::Vector3d(-1, 0.4, 0.7), Eigen::Vector3d(1, 0, 0), F)};
  const Grasp g(cs);
  ASSERT_TRUE(is_force_closure(g));
  ForceDistributionSettings s = det();
  s.weights = {1, 2, 1, 1, 3, 1, 1};
  ForceDistribution fd(g, s);
  EXPECT_EQ(fd.num_variables(), 1);
  const Wrench w = make_wrench(Eigen::Vector3d(0.3, -0.2, 0.1), Eigen::Vector3d(0.01, 0.0, -0.02));
  expect_valid(g, fd.solve(g, w, 0.2, 20.0), w, 0.2, 20.0);
}

TEST(ForceDistribution, BadInputIsRejectedWithoutThrowing) {
  const Grasp g(equator_contacts(3));
  ForceDistribution fd(g, det());
  Wrench w = gravity(0.1);
  EXPECT_EQ(fd.solve(g, w, 2.0, 1.0).status, ForceStatus::kBadInput);   // f_min > f_max
  EXPECT_EQ(fd.solve(g, w, -1.0, 1.0).status, ForceStatus::kBadInput);  // f_min < 0
  w[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(fd.solve(g, w, 0.1, 1.0).status, ForceStatus::kBadInput);
  EXPECT_TRUE(fd.result().forces.array().isNaN().all());
  EXPECT_EQ(fd.solve(g, gravity(0.1), 0.1, 10.0, Eigen::VectorXd::Zero(4)).status, ForceStatus::kBadInput);
  const Grasp other(equator_contacts(4));
  EXPECT_EQ(fd.solve(other, gravity(0.1), 0.1, 10.0).status, ForceStatus::kBadInput);
  ForceDistributionSettings s;
  s.cone_sides = 2;
  EXPECT_THROW(ForceDistribution(g, s), std::invalid_argument);
  s = {};
  s.weights = {1, 2};
  EXPECT_THROW(ForceDistribution(g, s), std::invalid_argument);
  EXPECT_EQ(fd.solve(g, gravity(0.1), 0.1, std::numeric_limits<double>::infinity()).status, ForceStatus::kSolved);
}

TEST(ForceDistribution, RankChangeIsReported) {
  Grasp g(equator_contacts(3));
  ForceDistribution fd(g, det());
  // Move contact 2 next to contact 0: still rank 6 in general... put all three on one
  // line instead (x axis), which drops the rank to 5.
  g.update_contact(1, Eigen::Vector3d(-0.03, 0, 0), Eigen::Vector3d(1, 0, 0));
  g.update_contact(2, Eigen::Vector3d(0.01, 0, 0), Eigen::Vector3d(-1, 0, 0));
  EXPECT_EQ(fd.solve(g, gravity(0.1), 0.1, 10.0).status, ForceStatus::kRankChanged);
}

TEST(ForceDistribution, AllocatesNothingPerCall) {
  std::mt19937 rng(9);
  std::normal_distribution<double> n;
  const Grasp g0(testing::four_finger_contacts(0.6));
  Grasp g = g0;
  ForceDistributionSettings s = det();
  ForceDistribution fd(g0, s);
  ForceDistributionSettings s_osqp = det();  // OSQP's ADMM on every call (no active-set reuse)
  s_osqp.reuse_active_set = false;
  ForceDistribution fdo(g0, s_osqp);
  std::vector<Contact> soft = testing::four_finger_contacts(0.6);
  soft[1] = sphere_contact(2.0, -0.2, 0.03, ContactModel::kSoftFinger, 0.6, 0.005);
  Grasp gs(soft);
  s.weights.assign(static_cast<size_t>(gs.num_forces()), 1.0);
  s.weights[0] = 2.0;
  ForceDistribution fds(gs, s);
  Eigen::VectorXd d = Eigen::VectorXd::Zero(g.num_forces());
  Eigen::VectorXd ds = Eigen::VectorXd::Zero(gs.num_forces());
  // Warm up, then count over 10,000 calls, feasible and infeasible alike.
  fd.solve(g, gravity(0.1), 0.5, 30.0, d);
  fdo.solve(g, gravity(0.1), 0.5, 30.0, d);
  fds.solve(gs, gravity(0.1), 0.5, 30.0, ds);
  std::vector<Eigen::Vector3d> dps(64);
  for (auto& v : dps) v = Eigen::Vector3d(0.001 * n(rng), 0.001 * n(rng), 0.001 * n(rng));
  int feasible = 0, feasible_osqp = 0;
  dexhand::testing::AllocationCounter counter;
  for (int k = 0; k < 10000; ++k) {
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector3d p = g0.contact(i).point() + dps[static_cast<size_t>((k + i) % 64)];
      g.update_contact(i, p, -p);
      gs.update_contact(i, p, -p);
    }
    const double mass = (k % 100 == 0) ? 50.0 : 0.1;  // now and then infeasible
    d[0] = d[3] = 1.0 + 0.001 * (k % 7);
    feasible += fd.solve(g, gravity(mass), 0.5, 30.0, d).feasible ? 1 : 0;
    fds.solve(gs, gravity(mass), 0.5, 30.0, ds);
    feasible_osqp += fdo.solve(g, gravity(mass), 0.5, 30.0, d).feasible ? 1 : 0;
  }
  EXPECT_EQ(counter.count(), 0);
  EXPECT_GT(feasible, 9000);
  EXPECT_GT(feasible_osqp, 9000);
}

}  // namespace
}  // namespace dexhand

// ---- issue 11: the reproducers of items 5-7 ----

namespace dexhand {
namespace {

TEST(ForceDistribution, Issue11PolishingIsBoundedByACount) {
  // Item 5: an infeasible pure grip (1 hard + 4 soft contacts on the lower cap, all
  // pushing up: nothing balances their normal forces) spent 2-3 ms polishing after a
  // 500 us limit. The polishing work is now bounded by max_polish_solves whatever the
  // clock says (the wall-clock bound is measured in bench_force_distribution.cpp).
  std::vector<Contact> cs{sphere_contact(0.0, -1.2, 0.03, ContactModel::kHardFinger, 0.3)};
  for (int i = 1; i <= 4; ++i) cs.push_back(sphere_contact(1.0 * i, -1.0 - 0.1 * i, 0.03, ContactModel::kSoftFinger, 0.3, 0.005));
  const Grasp g(cs);
  ForceDistributionSettings s = det();
  s.max_polish_solves = 40;
  ForceDistribution fd(g, s);
  for (int k = 0; k < 3; ++k) {
    const ForceDistributionResult& r = fd.solve(g, Wrench::Zero(), 1.0, 50.0);
    EXPECT_FALSE(r.feasible);
    EXPECT_LE(r.polish_solves, 40);
    EXPECT_TRUE(r.status == ForceStatus::kInfeasible || r.status == ForceStatus::kMaxIterations) << to_string(r.status);
  }
  // A limit below any unit of work: no ADMM chunk and no polish is started (the first
  // check after the set-up arithmetic already finds the limit passed, on any machine).
  s.time_limit_us = 1e-3;
  ForceDistribution fd1(g, s);
  const ForceDistributionResult& r = fd1.solve(g, Wrench::Zero(), 1.0, 50.0);
  EXPECT_EQ(r.status, ForceStatus::kTimeLimit);
  EXPECT_EQ(r.iterations, 0);
  EXPECT_EQ(r.polish_solves, 0);
}

Grasp issue11_large_force_grasp() {
  // Item 6: three hard fingers, a wrench with 0.8 N m of moment 3 cm from the contacts:
  // the gentlest grip needs normal forces of ~550 N (f_max = inf).
  const Eigen::Vector3d P[3] = {{0.0287436061541594, 0.00603258715569775, -0.00611661650452932},
                                {0.01832514828541584, 0.0101240229748185, 0.02148704491368852},
                                {0.00483761635204675, 0.02221218214604407, -0.01957591459782584}};
  const Eigen::Vector3d N[3] = {{-0.6040623014758844, 0.5402490724624314, -0.07623613595972814},
                                {-0.7095251662835644, 0.06462628203507464, -0.6486252805785272},
                                {0.14893485325397557, -1.0801116771338457, 0.48624496204076645}};
  const double mu[3] = {0.4716806797449634, 0.6544052448883035, 0.9662863268782403};
  std::vector<Contact> cs;
  for (int i = 0; i < 3; ++i) cs.emplace_back(P[i], N[i], ContactModel::kHardFinger, mu[i]);
  return Grasp(cs);
}

TEST(ForceDistribution, Issue11FeasibleLargeForceProblemIsNeverGivenUpWithNaN) {
  const Grasp g = issue11_large_force_grasp();
  Wrench w;
  w << -0.08242245755605841, -0.02260902824068794, 1.4496697610216893, -0.306125612864292, -0.8340052152277532,
      -0.19218740287379402;
  const double inf = std::numeric_limits<double>::infinity();
  // Reference: the same QP run to convergence (17,825 ADMM iterations at fixed rho).
  ForceDistributionSettings ref = det();
  ref.max_iter = 200000;
  ForceDistribution fr(g, ref);
  const ForceDistributionResult rr = fr.solve(g, w, 0.1, inf);
  ASSERT_EQ(rr.status, ForceStatus::kSolved);
  EXPECT_GT(rr.forces[0], 500.0);
  // 4,000 iterations (the one-shot's budget), fixed or iteration-adapted rho: solved
  // (it was max_iterations with NaN forces: OSQP's eps_rel at 550 N exceeded the
  // absolute check slack), and equal to the reference.
  for (int ari : {0, 5}) {
    ForceDistributionSettings s = det();
    s.max_iter = 4000;
    s.adaptive_rho_interval = ari;
    ForceDistribution fd(g, s);
    const ForceDistributionResult& r = fd.solve(g, w, 0.1, inf);
    ASSERT_EQ(r.status, ForceStatus::kSolved) << ari;
    EXPECT_LE((r.forces - rr.forces).cwiseAbs().maxCoeff(), 1e-4 * rr.forces.cwiseAbs().maxCoeff()) << ari;
  }
  // 20 iterations: not converged, and said so, with the last iterate: finite,
  // balancing exactly, its margin reported.
  ForceDistributionSettings s = det();
  s.max_iter = 20;
  ForceDistribution fd(g, s);
  const ForceDistributionResult& r = fd.solve(g, w, 0.1, inf);
  EXPECT_EQ(r.status, ForceStatus::kMaxIterations);
  EXPECT_FALSE(r.feasible);
  ASSERT_TRUE(r.forces.allFinite());
  EXPECT_LE(r.balance_residual, 1e-9);
  EXPECT_TRUE(std::isfinite(r.margin));
}

TEST(ForceDistribution, Issue11UniqueForcesOutsideTheConesAreInfeasible) {
  // Item 7: six frictionless contacts on a cube with rank G = 6: no internal forces, so
  // lambda = -G^-1 w is unique. For w = -G lambda0 with one negative normal force in
  // lambda0, no forces can do better: infeasible (it was reported as check_failed).
  const double a = 0.02, d = 0.01;
  const std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> pn = {
      {{a, d, 0}, {-1, 0, 0}}, {{-a, -d, 0}, {1, 0, 0}}, {{0, a, d}, {0, -1, 0}},
      {{0, -a, -d}, {0, 1, 0}}, {{d, 0, a}, {0, 0, -1}}, {{-d, 0, -a}, {0, 0, 1}}};
  std::vector<Contact> cs;
  for (const auto& [p, n] : pn) cs.emplace_back(p, n, ContactModel::kFrictionless);
  const Grasp g(cs);
  ForceDistribution fd(g, det());
  ASSERT_EQ(fd.num_variables(), 0);
  Eigen::VectorXd lam0(6);
  lam0 << 1, 1, 1, 1, 1, -1;
  const Wrench w = -g.grasp_matrix() * lam0;
  const ForceDistributionResult& r = fd.solve(g, w, 0.0, 50.0);
  EXPECT_EQ(r.status, ForceStatus::kInfeasible);
  EXPECT_EQ(r.iterations, 0);
  // With lambda0 >= 0 the same grasp is solved, with exactly lambda0.
  const Wrench w2 = -g.grasp_matrix() * Eigen::VectorXd::Ones(6);
  const ForceDistributionResult& r2 = fd.solve(g, w2, 0.0, 50.0);
  ASSERT_EQ(r2.status, ForceStatus::kSolved);
  EXPECT_TRUE(r2.forces.isApprox(Eigen::VectorXd::Ones(6), 1e-12));
}

}  // namespace
}  // namespace dexhand

// ---- issue 14: linear rows lo <= D lambda <= hi (the tendon limits of the controller) ----

namespace dexhand {
namespace {

TEST(ForceDistribution, Issue14ALinearRowCapsTheSqueezeAtItsBound) {
  // Two fingers at +-x, no wrench: the only internal force is the squeeze (k = 1), both
  // normals equal by balance. Desired 5 N; the row f_n,0 <= 3 N makes the closed-form
  // optimum 3 N on both (the nearest squeeze to 5 that meets the row).
  const Grasp g(equator_contacts(2, 0.5));
  ForceDistributionSettings s = det();
  s.num_linear_rows = 1;
  ForceDistribution fd(g, s);
  EXPECT_EQ(fd.num_linear_rows(), 1);
  Eigen::VectorXd d = Eigen::VectorXd::Zero(6);
  d[0] = d[3] = 5.0;
  // Without bounds set the row is free: the desired squeeze is met.
  const ForceDistributionResult& r0 = fd.solve(g, Wrench::Zero(), 0.1, 20.0, d);
  expect_valid(g, r0, Wrench::Zero(), 0.1, 20.0);
  EXPECT_NEAR(r0.forces[0], 5.0, 1e-6);
  EXPECT_TRUE(std::isinf(r0.row_slack));
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(1, 6);
  D(0, 0) = 2.0;  // 2 f_n,0 <= 6: the row's scale must not matter
  ASSERT_TRUE(fd.set_linear_rows(D, Eigen::VectorXd::Constant(1, -1e300), Eigen::VectorXd::Constant(1, 6.0)));
  const ForceDistributionResult& r = fd.solve(g, Wrench::Zero(), 0.1, 20.0, d);
  expect_valid(g, r, Wrench::Zero(), 0.1, 20.0);
  EXPECT_NEAR(r.forces[0], 3.0, 1e-7);
  EXPECT_NEAR(r.forces[3], 3.0, 1e-7);
  EXPECT_NEAR(r.row_slack, 0.0, 1e-6);
  // A row that no force within the bounds meets (f_n,0 <= 0.05 with f_min 0.1): infeasible.
  ASSERT_TRUE(fd.set_linear_rows(D, Eigen::VectorXd::Constant(1, -1.0), Eigen::VectorXd::Constant(1, 0.1)));
  const ForceDistributionResult& ri = fd.solve(g, Wrench::Zero(), 0.1, 20.0, d);
  EXPECT_FALSE(ri.feasible);
  EXPECT_TRUE(ri.forces.array().isNaN().all());
}

TEST(ForceDistribution, Issue14SetLinearRowsRefusesBadRows) {
  const Grasp g(equator_contacts(3, 0.5));
  ForceDistributionSettings s = det();
  s.num_linear_rows = 2;
  ForceDistribution fd(g, s);
  const Eigen::VectorXd lo = Eigen::VectorXd::Zero(2), hi = Eigen::VectorXd::Ones(2);
  EXPECT_FALSE(fd.set_linear_rows(Eigen::MatrixXd::Zero(3, 9), Eigen::VectorXd::Zero(3), Eigen::VectorXd::Ones(3)));
  EXPECT_FALSE(fd.set_linear_rows(Eigen::MatrixXd::Zero(2, 8), lo, hi));
  EXPECT_FALSE(fd.set_linear_rows(Eigen::MatrixXd::Zero(2, 9), hi, lo));  // lo > hi
  Eigen::MatrixXd nan = Eigen::MatrixXd::Zero(2, 9);
  nan(1, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(fd.set_linear_rows(nan, lo, hi));
  EXPECT_TRUE(fd.set_linear_rows(Eigen::MatrixXd::Ones(2, 9), lo, hi));
  ForceDistributionSettings bad = det();
  bad.num_linear_rows = -1;
  EXPECT_THROW(ForceDistribution(g, bad), std::invalid_argument);
}

TEST(ForceDistribution, Issue14PolishedAnswerWithRowsEqualsOsqpRunToATightTolerance) {
  // Random rows, many of them active, on a moving four-finger grasp: the verified
  // active-set answer against OSQP alone (no polishing, no reuse) run to eps 1e-10 -- the
  // same optimum -- and every row met.
  std::mt19937 rng(14);
  std::normal_distribution<double> n;
  const Grasp g0(testing::four_finger_contacts(0.6));
  Grasp g = g0;
  ForceDistributionSettings s = det();
  s.num_linear_rows = 8;
  ForceDistribution fast(g0, s);
  ForceDistributionSettings tight = s;
  tight.polish_interval = 0;
  tight.reuse_active_set = false;
  tight.eps_abs = tight.eps_rel = 1e-10;
  tight.max_iter = 200000;
  ForceDistribution slow(g0, tight);
  Eigen::MatrixXd D(8, 12);
  for (int i = 0; i < D.size(); ++i) D.data()[i] = n(rng);
  Eigen::VectorXd d = Eigen::VectorXd::Zero(12);
  for (int i = 0; i < 4; ++i) d[3 * i] = 4.0;
  // The unconstrained optimum's row values, then bounds that cut into them.
  ASSERT_TRUE(fast.solve(g0, gravity(0.1), 0.2, 20.0, d).feasible);
  const Eigen::VectorXd v = D * fast.result().forces;
  const Eigen::VectorXd lo = v.array() - 1.0, hi = v.array() - 0.3;  // every upper bound cuts
  ASSERT_TRUE(fast.set_linear_rows(D, lo, hi));
  ASSERT_TRUE(slow.set_linear_rows(D, lo, hi));
  int compared = 0, active = 0;
  for (int k = 0; k < 60; ++k) {
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector3d p = g0.contact(i).point() + Eigen::Vector3d(0.001 * n(rng), 0.001 * n(rng), 0.001 * n(rng));
      g.update_contact(i, p, -p);
    }
    const Wrench w = make_wrench(Eigen::Vector3d(0.2 * n(rng), 0.2 * n(rng), -1.0), Eigen::Vector3d::Zero());
    const ForceDistributionResult a = fast.solve(g, w, 0.2, 20.0, d);
    const ForceDistributionResult& b = slow.solve(g, w, 0.2, 20.0, d);
    ASSERT_EQ(a.feasible, b.feasible) << k;
    if (!a.feasible) continue;
    ++compared;
    expect_valid(g, a, w, 0.2, 20.0);
    const Eigen::VectorXd va = D * a.forces;
    EXPECT_TRUE(((va - hi).array() <= 1e-6).all() && ((lo - va).array() <= 1e-6).all()) << k;
    if (a.row_slack < 1e-6) ++active;
    EXPECT_LT((a.forces - b.forces).cwiseAbs().maxCoeff(), 1e-6) << k;
  }
  EXPECT_GE(compared, 40);  // both solvers agree on the rest: infeasible (50 of 60 at seed 14)
  EXPECT_GT(active, compared / 2);  // the rows did shape most answers
}

}  // namespace
}  // namespace dexhand

// ---- issue 14: soft linear rows (one slack s, the largest exceedance, exact penalty) ----

#include "dexhand/control/force_distribution_bank.hpp"
#include "dexhand/grasp/exact_lp.hpp"

namespace dexhand {
namespace {

TEST(ForceDistribution, Issue14SoftRowHasTheClosedFormLeastExceedance) {
  // The squeeze of Issue14ALinearRowCapsTheSqueezeAtItsBound. A reachable row (2 f_n,0 <=
  // 6): soft = hard, 3 N on both and no exceedance. An unreachable one (2 f_n,0 <= 0.1
  // with f_min 0.1): the hard QP is infeasible; the soft one gives the least exceedance,
  // closed form f_n = f_min = 0.1, exceedance 2 * 0.1 - 0.1 = 0.1 (D's units).
  const Grasp g(equator_contacts(2, 0.5));
  ForceDistributionSettings s = det();
  s.num_linear_rows = 1;
  s.soft_linear_rows = true;
  ForceDistribution fd(g, s);
  EXPECT_TRUE(fd.soft_rows());
  EXPECT_EQ(fd.num_variables(), 2);  // the squeeze and the slack
  Eigen::VectorXd d = Eigen::VectorXd::Zero(6);
  d[0] = d[3] = 5.0;
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(1, 6);
  D(0, 0) = 2.0;
  ASSERT_TRUE(fd.set_linear_rows(D, Eigen::VectorXd::Constant(1, -1e300), Eigen::VectorXd::Constant(1, 6.0)));
  const ForceDistributionResult& r = fd.solve(g, Wrench::Zero(), 0.1, 20.0, d);
  expect_valid(g, r, Wrench::Zero(), 0.1, 20.0);
  EXPECT_NEAR(r.forces[0], 3.0, 1e-7);
  EXPECT_NEAR(r.forces[3], 3.0, 1e-7);
  EXPECT_EQ(r.row_violation, 0.0);
  ASSERT_TRUE(fd.set_linear_rows(D, Eigen::VectorXd::Constant(1, -1.0), Eigen::VectorXd::Constant(1, 0.1)));
  const ForceDistributionResult& ri = fd.solve(g, Wrench::Zero(), 0.1, 20.0, d);
  expect_valid(g, ri, Wrench::Zero(), 0.1, 20.0);
  EXPECT_NEAR(ri.forces[0], 0.1, 1e-7);
  EXPECT_NEAR(ri.forces[3], 0.1, 1e-7);
  EXPECT_NEAR(ri.row_violation, 0.1, 1e-7);
  EXPECT_NEAR(ri.row_slack, -0.1, 1e-7);
  // The same from the lower side: 2 f_n,0 >= 50 with f_max 20: f_n = 20, exceedance 10.
  ASSERT_TRUE(fd.set_linear_rows(D, Eigen::VectorXd::Constant(1, 50.0), Eigen::VectorXd::Constant(1, 1e300)));
  const ForceDistributionResult& rl = fd.solve(g, Wrench::Zero(), 0.1, 20.0, d);
  expect_valid(g, rl, Wrench::Zero(), 0.1, 20.0);
  EXPECT_NEAR(rl.forces[0], 20.0, 1e-6);
  EXPECT_NEAR(rl.row_violation, 10.0, 1e-6);
  ForceDistributionSettings bad = s;
  bad.soft_row_cost = 0.0;
  EXPECT_THROW(ForceDistribution(g, bad), std::invalid_argument);
}

// The least largest exceedance of the rows over the forces that balance w within the
// pyramids and bounds, by an exact rational LP (cddlib, exact_lp.hpp): variables [lambda; s],
// maximise -s subject to G lambda = -w, the inscribed pyramid faces, f_min <= f_n <= f_max,
// D lambda - s <= hi, lo - D lambda - s <= 0, s >= 0.
double least_exceedance(const Grasp& g, const Wrench& w, double f_min, double f_max, int L,
                        const Eigen::MatrixXd& D, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
  const int m = g.num_forces(), n = m + 1, nc = g.num_contacts(), ne = static_cast<int>(D.rows());
  ExactLp lp;
  lp.c = Eigen::VectorXd::Zero(n);
  lp.c[m] = -1.0;
  lp.A_eq = Eigen::MatrixXd::Zero(6, n);
  lp.A_eq.leftCols(m) = g.grasp_matrix();
  lp.b_eq = -w;
  const int rows = nc * (L + 2) + 2 * ne + 1;
  lp.A_in = Eigen::MatrixXd::Zero(rows, n);
  lp.b_in = Eigen::VectorXd::Zero(rows);
  int r = 0;
  for (int i = 0; i < nc; ++i) {
    const int o = g.offset(i);
    const double slope = g.contact(i).mu() * std::cos(M_PI / L);
    for (int k = 0; k < L; ++k) {
      const double th = 2.0 * M_PI * (k + 0.5) / L;
      lp.A_in(r, o) = -slope;
      lp.A_in(r, o + 1) = std::cos(th);
      lp.A_in(r, o + 2) = std::sin(th);
      ++r;
    }
    lp.A_in(r, o) = -1.0;
    lp.b_in[r++] = -f_min;
    lp.A_in(r, o) = 1.0;
    lp.b_in[r++] = f_max;
  }
  for (int e = 0; e < ne; ++e) {
    lp.A_in.row(r).head(m) = D.row(e);
    lp.A_in(r, m) = -1.0;
    lp.b_in[r++] = hi[e];
    lp.A_in.row(r).head(m) = -D.row(e);
    lp.A_in(r, m) = -1.0;
    lp.b_in[r++] = -lo[e];
  }
  lp.A_in(r, m) = -1.0;
  const ExactLpSolution sol = solve_exact_lp(lp);
  EXPECT_EQ(sol.status, ExactLpStatus::kOptimal);
  return sol.status == ExactLpStatus::kOptimal ? sol.x_rounded[m] : std::numeric_limits<double>::quiet_NaN();
}

TEST(ForceDistribution, Issue14SoftRowsExceedAsLittleAsAnExactLpSaysAndEqualHardRowsWhereTheyAreMet) {
  // The moving four-finger grasp of Issue14PolishedAnswerWithRowsEqualsOsqpRunToATightTolerance,
  // its rows cutting into the unconstrained optimum (most ticks infeasible with hard rows).
  // Soft rows: every tick is solved in one call; where the hard rows are feasible the
  // forces are the hard-row optimum (exact penalty) and the exceedance 0; where not, the
  // exceedance is the least one, from an exact rational LP (cddlib).
  std::mt19937 rng(14);
  std::normal_distribution<double> n;
  const Grasp g0(testing::four_finger_contacts(0.6));
  Grasp g = g0;
  ForceDistributionSettings s = det();
  s.num_linear_rows = 8;
  ForceDistribution hard(g0, s);
  ForceDistributionSettings ss = s;
  ss.soft_linear_rows = true;
  soft_row_solver_settings(ss);  // the bank's (force_distribution_bank.hpp)
  ForceDistribution soft(g0, ss);
  Eigen::MatrixXd D(8, 12);
  for (int i = 0; i < D.size(); ++i) D.data()[i] = n(rng);
  Eigen::VectorXd d = Eigen::VectorXd::Zero(12);
  for (int i = 0; i < 4; ++i) d[3 * i] = 4.0;
  ASSERT_TRUE(hard.solve(g0, gravity(0.1), 0.2, 20.0, d).feasible);
  const Eigen::VectorXd v = D * hard.result().forces;
  const Eigen::VectorXd lo = v.array() - 1.0, hi = v.array() - 0.3;
  ASSERT_TRUE(hard.set_linear_rows(D, lo, hi));
  ASSERT_TRUE(soft.set_linear_rows(D, lo, hi));
  int met = 0, exceeded = 0, verified = 0;
  for (int k = 0; k < 60; ++k) {
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector3d p = g0.contact(i).point() + Eigen::Vector3d(0.001 * n(rng), 0.001 * n(rng), 0.001 * n(rng));
      g.update_contact(i, p, -p);
    }
    const Wrench w = make_wrench(Eigen::Vector3d(0.2 * n(rng), 0.2 * n(rng), -1.0), Eigen::Vector3d::Zero());
    const ForceDistributionResult h = hard.solve(g, w, 0.2, 20.0, d);
    const ForceDistributionResult& r = soft.solve(g, w, 0.2, 20.0, d);
    expect_valid(g, r, w, 0.2, 20.0);
    verified += r.polished;
    const Eigen::VectorXd vr = D * r.forces;
    const double exceed = std::max(0.0, std::max((vr - hi).maxCoeff(), (lo - vr).maxCoeff()));
    EXPECT_NEAR(r.row_violation, exceed > 1e-5 ? exceed : 0.0, 1e-9) << k;
    if (h.feasible) {
      ++met;
      EXPECT_LT((r.forces - h.forces).cwiseAbs().maxCoeff(), 1e-7) << k;
      EXPECT_EQ(r.row_violation, 0.0) << k;
    } else {
      ++exceeded;
      const double ref = least_exceedance(g, w, 0.2, 20.0, s.cone_sides, D, lo, hi);
      EXPECT_GT(ref, 1e-3) << k;  // the LP agrees that the rows cannot all be met
      // Never below the exact least exceedance; above it where the objective gains more
      // than soft_row_cost (100) per unit of exceedance (measured: 2.4 to 5.2 % above, on
      // ticks 22, 27, 41 at seed 14), so soft_row_cost is not a strict hierarchy there.
      EXPECT_GE(r.row_violation, ref - 1e-7) << k;
      EXPECT_LE(r.row_violation, 1.1 * ref) << k;
    }
  }
  EXPECT_GE(met, 40);       // 50 of 60 at seed 14
  EXPECT_GE(exceeded, 5);   // 10 of 60
  EXPECT_GE(verified, 58);  // (nearly) every answer is the exact active-set optimum
}

TEST(ForceDistribution, Issue15RememberedFailedPolishesGiveTheSameAnswersBitForBit) {
  // Issue 15: a failed active set's verdict is replayed on a revisit within a call. The
  // reference is the same solver solving every visit (remember_failed_polishes = false):
  // on the moving four-finger grasp with rows cutting into the optimum (hard rows, and
  // soft rows with the bank's settings, whose degenerate vertices revisit most), every
  // call must give the same status, forces, iterations and polish count, bit for bit,
  // and the memory must have replayed some sets.
  for (const bool soft_rows : {false, true}) {
    std::mt19937 rng(14);
    std::normal_distribution<double> n;
    const Grasp g0(testing::four_finger_contacts(0.6));
    Grasp g = g0;
    ForceDistributionSettings s = det();
    s.num_linear_rows = 8;
    s.soft_linear_rows = soft_rows;
    if (soft_rows) soft_row_solver_settings(s);
    ForceDistribution memo(g0, s);
    s.remember_failed_polishes = false;
    ForceDistribution plain(g0, s);
    Eigen::MatrixXd D(8, 12);
    for (int i = 0; i < D.size(); ++i) D.data()[i] = n(rng);
    Eigen::VectorXd d = Eigen::VectorXd::Zero(12);
    for (int i = 0; i < 4; ++i) d[3 * i] = 4.0;
    // Both see the same calls from the start (the warm start carries over between calls).
    ASSERT_TRUE(plain.solve(g0, gravity(0.1), 0.2, 20.0, d).feasible);
    ASSERT_TRUE(memo.solve(g0, gravity(0.1), 0.2, 20.0, d).feasible);
    const Eigen::VectorXd v = D * plain.result().forces;
    const Eigen::VectorXd lo = v.array() - 1.0, hi = v.array() - 0.3;
    ASSERT_TRUE(memo.set_linear_rows(D, lo, hi));
    ASSERT_TRUE(plain.set_linear_rows(D, lo, hi));
    memo.solve(g0, gravity(0.1), 0.2, 20.0, d);
    plain.solve(g0, gravity(0.1), 0.2, 20.0, d);
    int replays = 0, feasible = 0;
    for (int k = 0; k < 120; ++k) {
      for (int i = 0; i < 4; ++i) {
        const Eigen::Vector3d p = g0.contact(i).point() + Eigen::Vector3d(0.003 * n(rng), 0.003 * n(rng), 0.003 * n(rng));
        g.update_contact(i, p, -p);
      }
      const Wrench w = make_wrench(Eigen::Vector3d(0.3 * n(rng), 0.3 * n(rng), -1.0), Eigen::Vector3d::Zero());
      const ForceDistributionResult a = memo.solve(g, w, 0.2, 20.0, d);
      const ForceDistributionResult& b = plain.solve(g, w, 0.2, 20.0, d);
      ASSERT_EQ(a.status, b.status) << k;
      ASSERT_EQ(a.iterations, b.iterations) << k;
      ASSERT_EQ(a.polish_solves, b.polish_solves) << k;
      ASSERT_EQ(a.polished, b.polished) << k;
      ASSERT_EQ(b.polish_replays, 0) << k;
      ASSERT_EQ(a.forces.size(), b.forces.size());
      for (int j = 0; j < a.forces.size(); ++j) {
        // Bit for bit (NaN in the same places when not feasible).
        ASSERT_TRUE(a.forces[j] == b.forces[j] || (std::isnan(a.forces[j]) && std::isnan(b.forces[j]))) << k << " " << j;
      }
      replays += a.polish_replays;
      feasible += a.feasible;
    }
    EXPECT_GT(replays, 0) << soft_rows;
    EXPECT_GT(feasible, 0) << soft_rows;
    std::printf("soft rows %d: %d feasible of 120, %d polishes replayed\n", soft_rows, feasible, replays);
  }
}

TEST(ForceDistribution, Issue14SoftRowsAllocateNothing) {
  const Grasp g0(testing::four_finger_contacts(0.6));
  Grasp g = g0;
  ForceDistributionSettings s = det();
  s.num_linear_rows = 8;
  s.soft_linear_rows = true;
  soft_row_solver_settings(s);
  ForceDistribution fd(g0, s);
  std::mt19937 rng(3);
  std::normal_distribution<double> n;
  Eigen::MatrixXd D(8, 12);
  for (int i = 0; i < D.size(); ++i) D.data()[i] = n(rng);
  const Eigen::VectorXd lo = Eigen::VectorXd::Constant(8, -0.5), hi = Eigen::VectorXd::Constant(8, 0.5);
  Eigen::VectorXd d = Eigen::VectorXd::Zero(12);
  for (int i = 0; i < 4; ++i) d[3 * i] = 4.0;
  ASSERT_TRUE(fd.set_linear_rows(D, lo, hi));
  fd.solve(g0, gravity(0.1), 0.2, 20.0, d);  // warm-up (the rows here are often out of reach)
  testing::AllocationCounter counter;
  for (int k = 0; k < 200; ++k) {
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector3d p = g0.contact(i).point() + Eigen::Vector3d(0.001 * n(rng), 0.001 * n(rng), 0.0);
      g.update_contact(i, p, -p);
    }
    fd.set_linear_rows(D, lo, hi);
    fd.solve(g, gravity(0.1), 0.2, 20.0, d);
  }
  EXPECT_EQ(counter.count(), 0);
}

}  // namespace
}  // namespace dexhand
