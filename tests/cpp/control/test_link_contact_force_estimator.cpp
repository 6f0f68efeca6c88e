// LinkContactForceEstimator: contacts on inner links and the tip, forces recovered from
// tensions made with R and the Jacobians of model/link_point_jacobian (the string form,
// an independent path from the estimator's allocation-free one).
#include <random>

#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "dexhand/control/link_contact_force_estimator.hpp"
#include "dexhand/control/tendon_allocator.hpp"
#include "dexhand/model/hand_data.hpp"

namespace dexhand {
namespace {

const HandModel& hand() {
  static const HandModel m = HandModel::from_urdf(HandModel::default_urdf_path());
  return m;
}

// A curled index and ring (an enveloping posture), the rest straight.
JointVector curled() {
  JointVector q = JointVector::Zero();
  for (int f : {1, 3}) {
    q[4 * f + 1] = 0.6;
    q[4 * f + 2] = 0.9;
    q[4 * f + 3] = 0.7;
  }
  return q;
}

// Contacts on the palm side (-z of the link frames at q = 0 faces the palm's +z) of the
// middle and distal links of index and ring: the links' +x runs along the finger.
std::vector<LinkContactSpec> envelop_contacts() {
  std::vector<LinkContactSpec> c;
  for (const char* f : {"index", "ring"}) {
    c.push_back({std::string(f) + "_middle", Eigen::Vector3d(0.015, 0.0, 0.008), Eigen::Vector3d(0.0, 0.0, 1.0)});
    c.push_back({std::string(f) + "_distal", Eigen::Vector3d(0.012, 0.0, 0.007), Eigen::Vector3d(0.0, 0.0, 1.0)});
  }
  return c;
}

// tau = g + sum_i J_i^T f_i with the string-form Jacobian, then tensions through the allocator.
TendonVector tensions_for(const HandModel& m, const JointVector& q, const std::vector<LinkContactSpec>& cs,
                          const std::vector<Eigen::Vector3d>& f, const JointVector& g) {
  JointVector tau = g;
  for (std::size_t i = 0; i < cs.size(); ++i) {
    const LinkPointJacobian J = link_point_jacobian(m, q, cs[i].link, cs[i].point_in_link);
    tau.segment<4>(4 * J.finger) += J.jacobian.transpose() * f[i];
  }
  const TendonAllocator alloc(m, 2.0);
  TendonVector T;
  EXPECT_TRUE(alloc.allocate(tau, T));
  return T;
}

TEST(LinkContactForceEstimator, RecoversNormalForcesOnInnerLinksExactly) {
  // Normal-only forces are the least-friction member of the contact force set, so the
  // estimate is them (up to the weights' bias, normal_weight / friction_weight = 1e-8
  // relative): expected = the forces put in.
  const HandModel& m = hand();
  HandData d(m);
  const JointVector q = curled();
  joint_dynamics(m, d, q, JointVector::Zero());
  const auto cs = envelop_contacts();
  LinkContactForceEstimator est(m, cs);
  std::vector<Eigen::Vector3d> f;
  const double fn[4] = {0.8, 0.5, 1.2, 0.3};
  for (int i = 0; i < 4; ++i) {
    est.update(q, TendonVector::Constant(2.0), d.gravity);  // fills normal(i)
    f.push_back(fn[i] * est.normal(i));
  }
  est.update(q, tensions_for(m, q, cs, f, d.gravity), d.gravity);
  for (int i = 0; i < 4; ++i) {
    EXPECT_LT((est.force(i) - f[i]).norm(), 1e-6) << "contact " << i << " on " << cs[i].link;
    const LinkPointJacobian J = link_point_jacobian(m, q, cs[i].link, cs[i].point_in_link);
    EXPECT_LT((est.point(i) - J.point).norm(), 1e-12);
  }
  EXPECT_EQ(est.finger(0), 1);
  EXPECT_EQ(est.finger(2), 3);
  EXPECT_LT(est.torque_residual(1), 1e-6);
  EXPECT_EQ(est.observed_components(1), 4);
  EXPECT_EQ(est.observed_components(0), 0);
}

TEST(LinkContactForceEstimator, FrictionInTheForceSetIsNotSeenButTheTorquesAre) {
  // With friction the true forces are one member of seed 001's set {f : J^T f = tau}; the
  // estimate is another: it matches every joint torque and has no more friction than the
  // truth (its defining property), and it moves with the truth along what the torques see.
  const HandModel& m = hand();
  HandData d(m);
  const JointVector q = curled();
  joint_dynamics(m, d, q, JointVector::Zero());
  const auto cs = envelop_contacts();
  LinkContactForceEstimator est(m, cs);
  est.update(q, TendonVector::Constant(2.0), d.gravity);
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-0.3, 0.3), un(0.3, 1.5);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<Eigen::Vector3d> f;
    double friction_true = 0.0;
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector3d n = est.normal(i);
      Eigen::Vector3d t(u(rng), u(rng), u(rng));
      t -= n.dot(t) * n;
      f.push_back(un(rng) * n + t);
      friction_true += t.squaredNorm();
    }
    const TendonVector T = tensions_for(m, q, cs, f, d.gravity);
    est.update(q, T, d.gravity);
    const JointVector tau_ext = m.tendon_matrix() * T - d.gravity;
    double friction_est = 0.0;
    JointVector tau_hat = JointVector::Zero();
    for (int i = 0; i < 4; ++i) {
      const LinkPointJacobian J = link_point_jacobian(m, q, cs[i].link, cs[i].point_in_link);
      tau_hat.segment<4>(4 * J.finger) += J.jacobian.transpose() * est.force(i);
      const Eigen::Vector3d n = est.normal(i);
      friction_est += (est.force(i) - n.dot(est.force(i)) * n).squaredNorm();
    }
    EXPECT_LT((tau_hat - tau_ext).cwiseAbs().maxCoeff(), 1e-4) << "trial " << trial;
    EXPECT_LE(friction_est, friction_true + 1e-9) << "trial " << trial;
  }
}

TEST(LinkContactForceEstimator, SetContactMovesAContactAndRefusesBadNumbers) {
  const HandModel& m = hand();
  const auto cs = envelop_contacts();
  LinkContactForceEstimator est(m, cs);
  EXPECT_FALSE(est.set_contact(4, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ()));
  EXPECT_FALSE(est.set_contact(0, Eigen::Vector3d::Zero(), Eigen::Vector3d(0.0, 0.0, 2.0)));
  EXPECT_FALSE(est.set_contact(0, Eigen::Vector3d(NAN, 0, 0), Eigen::Vector3d::UnitZ()));
  const Eigen::Vector3d p(0.02, 0.0, 0.008);
  EXPECT_TRUE(est.set_contact(0, p, Eigen::Vector3d::UnitZ()));
  const JointVector q = curled();
  est.update(q, TendonVector::Constant(2.0), JointVector::Zero());
  EXPECT_LT((est.point(0) - link_point_jacobian(m, q, cs[0].link, p).point).norm(), 1e-12);
}

TEST(LinkContactForceEstimator, UpdateDoesNotAllocate) {
  const HandModel& m = hand();
  HandData d(m);
  const JointVector q = curled();
  joint_dynamics(m, d, q, JointVector::Zero());
  LinkContactForceEstimatorConfig cfg;
  cfg.filter_hz = 50.0;
  LinkContactForceEstimator est(m, envelop_contacts(), cfg);
  const TendonVector T = TendonVector::Constant(3.0);
  est.update(q, T, d.gravity);
  // As test_rolling_controller: under ASan the counter is not live, elsewhere it must be.
  const bool counting = dexhand::allocation_counting_active();
#if !defined(DEXHAND_ALLOCATIONS_VIA_ASAN)
  ASSERT_TRUE(counting);
#endif
  testing::AllocationCounter counter;
  for (int k = 0; k < 1000; ++k) {
    est.update(q, T, d.gravity);
    est.set_contact(1, Eigen::Vector3d(0.012, 0.0, 0.007), Eigen::Vector3d::UnitZ());
  }
  if (counting) {
    EXPECT_EQ(counter.count(), 0) << "update allocated";
  }
}

TEST(LinkContactForceEstimator, BadInputNamesTheContact) {
  const HandModel& m = hand();
  const auto expect_error = [&](const std::vector<LinkContactSpec>& cs, const std::string& part) {
    try {
      LinkContactForceEstimator est(m, cs);
      ADD_FAILURE() << "no error for " << part;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  expect_error({}, "no contacts");
  expect_error({{"index_elbow", Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ()}}, "'index_elbow'");
  expect_error({{"index_middle", Eigen::Vector3d(NAN, 0, 0), Eigen::Vector3d::UnitZ()}}, "non-finite point");
  expect_error({{"index_middle", Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 0.5)}}, "unit vector");
  std::vector<LinkContactSpec> five(5, {"ring_distal", Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ()});
  expect_error(five, "more than 4 contacts on finger ring");
}

}  // namespace
}  // namespace dexhand
