// GraspController::set_gravity (issue 16: the wrist turning during a grasp): the gravity
// terms of the next step follow the new vector. The references: KDL's ChainDynParam built
// for that vector (a second implementation, itself checked against pybullet in
// tests/python/test_model.py), and the closed form g(q; a) = sum_k a_k g(q; e_k) (the
// gravity torques are linear in the gravity vector) on the controller's own terms.
#include <cmath>

#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "dexhand/control/grasp_controller.hpp"
#include "dexhand/model/hand_data.hpp"

namespace dexhand {
namespace {

const HandModel& hand() {
  static const HandModel m = HandModel::from_urdf(HandModel::default_urdf_path());
  return m;
}

JointVector posture() {
  JointVector q;
  q << -0.224, 0.104, 1.104, 1.254, 0.023, 0.183, 1.342, 0.926, -0.121, 0.09, 1.541, 0.942,
      0.0, 0.5, 0.5, 0.5;
  return q;
}

HandState state_at(const JointVector& q, std::int64_t seq, double t) {
  HandState s;
  s.time = t;
  s.seq = seq;
  s.q = q;
  s.qd.setZero();
  s.tension = TendonVector::Constant(5.0);
  return s;
}

// g(q) at qd = 0 from KDL for gravity \p g (palm frame).
JointVector kdl_gravity(const JointVector& q, const Eigen::Vector3d& g) {
  HandData d(hand());
  set_gravity(hand(), d, g);
  joint_dynamics(hand(), d, q, JointVector::Zero());
  return d.gravity;
}

// The controller's g(q) after one IDLE tick at q.
struct Idle {
  GraspController ctrl{hand(), ObjectModel::bundled("soda_can"), ControllerConfig()};
  std::int64_t seq = 0;
  JointVector tick(const JointVector& q) {
    ctrl.step(state_at(q, seq, 1e-3 * static_cast<double>(seq)), ObjectState{}, 1e-3 * static_cast<double>(seq));
    ++seq;
    return ctrl.data().model.gravity;
  }
};

TEST(GraspControllerGravity, TheGravityTermsFollowTheSetterAsKdlBuiltForThatGravity) {
  Idle idle;
  const JointVector q = posture();
  const JointVector up = idle.tick(q);
  EXPECT_LT((up - kdl_gravity(q, Eigen::Vector3d(0, 0, -9.81))).norm(), 1e-12);
  // The hand turned 40 deg about palm x, then on its side (run_wrist_turn's path, and more).
  const double a = 40.0 * M_PI / 180.0;
  for (const Eigen::Vector3d g : {Eigen::Vector3d(0.0, -9.81 * std::sin(a), -9.81 * std::cos(a)),
                                  Eigen::Vector3d(9.81, 0.0, 0.0), Eigen::Vector3d(0.0, 0.0, 9.81)}) {
    ASSERT_TRUE(idle.ctrl.set_gravity(g));
    EXPECT_EQ(idle.ctrl.config().gravity, g);
    const JointVector terms = idle.tick(q);
    const JointVector ref = kdl_gravity(q, g);
    EXPECT_GT((terms - up).norm(), 1e-3) << "the terms did not move";
    EXPECT_LT((terms - ref).norm(), 1e-12 * (1.0 + ref.norm())) << g.transpose();
    EXPECT_EQ(idle.ctrl.data().model.gravity_vector, g);
  }
}

TEST(GraspControllerGravity, TheGravityTermsAreLinearInTheGravityVector) {
  // Closed form: g(q; a) = sum_k a_k g(q; e_k), on the controller's terms alone.
  Idle idle;
  const JointVector q = posture();
  std::array<JointVector, 3> unit;
  for (int k = 0; k < 3; ++k) {
    ASSERT_TRUE(idle.ctrl.set_gravity(Eigen::Vector3d::Unit(k)));
    unit[static_cast<std::size_t>(k)] = idle.tick(q);
  }
  const Eigen::Vector3d a(1.3, -4.1, -8.7);
  ASSERT_TRUE(idle.ctrl.set_gravity(a));
  const JointVector sum = a.x() * unit[0] + a.y() * unit[1] + a.z() * unit[2];
  EXPECT_LT((idle.tick(q) - sum).norm(), 1e-12 * (1.0 + sum.norm()));
}

TEST(GraspControllerGravity, BadGravityIsRefusedAndKeepsTheLastOne) {
  Idle idle;
  const Eigen::Vector3d g(0.0, -3.0, -9.0);
  ASSERT_TRUE(idle.ctrl.set_gravity(g));
  EXPECT_FALSE(idle.ctrl.set_gravity(Eigen::Vector3d(0.0, std::nan(""), -9.81)));
  EXPECT_FALSE(idle.ctrl.set_gravity(Eigen::Vector3d(0.0, 0.0, -100.0)));  // |g| < 100 (config rule)
  EXPECT_FALSE(idle.ctrl.set_gravity(Eigen::Vector3d(0.0, 0.0, INFINITY)));
  EXPECT_EQ(idle.ctrl.config().gravity, g);
  EXPECT_LT((idle.tick(posture()) - kdl_gravity(posture(), g)).norm(), 1e-12 * 10.0);
}

TEST(GraspControllerGravity, SettingGravityEveryTickAllocatesNothing) {
  Idle idle;
  const JointVector q = posture();
  for (int k = 0; k < 10; ++k) idle.tick(q);  // warm-up
  long allocations = 0;
  for (int k = 0; k < 2000; ++k) {
    const double a = 1e-3 * k;
    const Eigen::Vector3d g(0.0, -9.81 * std::sin(a), -9.81 * std::cos(a));
    const HandState s = state_at(q, idle.seq, 1e-3 * static_cast<double>(idle.seq));
    {
      testing::AllocationCounter counter;
      idle.ctrl.set_gravity(g);
      idle.ctrl.step(s, ObjectState{}, s.time);
      allocations += counter.count();
    }
    ++idle.seq;
  }
  EXPECT_EQ(allocations, 0);
}

}  // namespace
}  // namespace dexhand
