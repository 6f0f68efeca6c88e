// hybrid_law() (seed 004 eq. 1) against its equation in the task frame, role by role.
#include <gtest/gtest.h>

#include "dexhand/control/finger_law.hpp"
#include "dexhand/control/hybrid_law.hpp"
#include "tick_fixture.hpp"

namespace dexhand {
namespace {

TEST(HybridLaw, RolePresets) {
  EXPECT_EQ(role_selection(FingerRole::kMover), Eigen::Vector3d(0, 1, 1));
  EXPECT_EQ(role_selection(FingerRole::kFulcrum), Eigen::Vector3d(1, 1, 1));
  EXPECT_EQ(role_selection(FingerRole::kPFinger), Eigen::Vector3d(1, 1, 1));
  EXPECT_EQ(role_selection(FingerRole::kFollower), Eigen::Vector3d(0, 0, 0));
  EXPECT_EQ(role_selection(FingerRole::kTFinger), Eigen::Vector3d(0, 0, 0));
  EXPECT_EQ(role_selection(FingerRole::kFree), Eigen::Vector3d(0, 0, 0));
}

TEST(HybridLaw, MoverIsForceAlongTheNormalAndStiffnessAlongTheTangents) {
  testing::TickFixture fx;
  ControllerConfig& c = fx.config;
  HybridTasks tasks;
  const int f = 1;
  tasks.role[f] = FingerRole::kMover;
  tasks.selection[f] = role_selection(FingerRole::kMover);
  tasks.position[f] = fx.ctx.tip[f] + Eigen::Vector3d(0.002, -0.001, 0.003);
  tasks.force[f] = Eigen::Vector3d(1.5, 0.0, 0.0);
  fx.ctx.force[f] = 1.0 * fx.ctx.contact[f].normal;  // measured: 1 N along the normal
  LawOutput out;
  hybrid_law(fx.ctx, c, fx.q0, tasks, out);
  const Eigen::Matrix3d R = tasks.task_frame[f].frame();
  EXPECT_LT((R.col(0) - fx.ctx.contact[f].normal).norm(), 1e-12);  // task frame = contact frame
  const Eigen::Vector3d F = R.transpose() * out.force_command[f];
  const Eigen::Vector3d dx = R.transpose() * (tasks.position[f] - fx.ctx.tip[f]);
  // Normal: f_d + k_f (f_d - f_n) = 1.5 + 0.5 * 0.5 N (qd = 0: no damping).
  EXPECT_NEAR(F[0], 1.5 + c.hybrid_force_gain * 0.5, 1e-12);
  // Tangents: K dx.
  EXPECT_NEAR(F[1], c.hybrid_stiffness * dx[1], 1e-12);
  EXPECT_NEAR(F[2], c.hybrid_stiffness * dx[2], 1e-12);
  const int o = 4 * f;
  const FingerVector g = fx.data.gravity.segment<4>(o) + fx.data.coriolis.segment<4>(o);
  const FingerVector expect = g + fx.ctx.Jc[f].transpose() * out.force_command[f] +
                              null_space_posture(fx.ctx, c, f, finger_pinv(fx.ctx, c, f), fx.q0);
  EXPECT_LT((out.tau.segment<4>(o) - expect).norm(), 1e-15);
  EXPECT_LT((out.tau_model.segment<4>(o) - g).norm(), 1e-15);
  // kFree fingers get the free-finger law: gravity compensation and no force command.
  EXPECT_EQ(out.force_command[0], Eigen::Vector3d::Zero());
  const FingerVector g0 = fx.data.gravity.segment<4>(0) + fx.data.coriolis.segment<4>(0);
  EXPECT_LT((out.tau.segment<4>(0) - g0).norm(), 1e-15);  // at the posture, at rest
}


// The tendon bound of the force-controlled part (hybrid_force_scale): the allocator's own
// "within limits" answer is the reference (tendon_allocator.cpp, closed form per pair).
TEST(HybridLaw, ForceScaleIsTheLargestWithinTheTendonLimits) {
  testing::TickFixture fx;
  const TendonAllocator al(testing::utah_hand(), fx.config.pretension);
  const int f = 1;
  const FingerVector base = fx.data.gravity.segment<4>(4 * f);
  const FingerVector push = fx.ctx.Jc[f].transpose() * (20.0 * fx.ctx.contact[f].normal);
  auto within = [&](double s) {
    JointVector tau = JointVector::Zero();
    tau.segment<4>(4 * f) = base + s * push;
    TendonVector T;
    return al.allocate(tau, T);
  };
  ASSERT_FALSE(within(1.0));  // 20 N along the normal is beyond this finger's tendons
  const double s = hybrid_force_scale(al, f, base, push);
  EXPECT_GT(s, 0.0);
  EXPECT_LT(s, 1.0);
  EXPECT_TRUE(within(s * (1.0 - 1e-9)));
  EXPECT_FALSE(within(s * (1.0 + 1e-6)));  // the bound is tight: one tendon at T_max
  EXPECT_EQ(hybrid_force_scale(al, f, base, 1e-3 * push), 1.0);  // feasible: untouched
}

// With the allocator, a MOVER's force part is scaled and its position part kept whole;
// the tensions for the law's torque are then within the limits (no clipping).
TEST(HybridLaw, MoverForceIsScaledToTheTendonsAndPositionKept) {
  testing::TickFixture fx;
  const ControllerConfig& c = fx.config;
  const TendonAllocator al(testing::utah_hand(), fx.config.pretension);
  HybridTasks tasks;
  const int f = 1;
  for (int k = 0; k < kNumFingers; ++k) tasks.role[k] = FingerRole::kFree;
  tasks.role[f] = FingerRole::kMover;
  tasks.selection[f] = role_selection(FingerRole::kMover);
  tasks.position[f] = fx.ctx.tip[f] + Eigen::Vector3d(0.0, 0.001, 0.0);
  tasks.force[f] = Eigen::Vector3d(40.0, 0.0, 0.0);
  LawOutput unbounded, bounded;
  HybridTasks t2 = tasks;
  hybrid_law(fx.ctx, c, fx.q0, tasks, unbounded);
  hybrid_law(fx.ctx, c, fx.q0, t2, bounded, &al);
  TendonVector T;
  EXPECT_FALSE(al.allocate(unbounded.tau, T));
  EXPECT_TRUE(al.allocate(bounded.tau * (1.0 - 1e-9), T));
  const Eigen::Matrix3d R = t2.task_frame[f].frame();
  const Eigen::Vector3d Fu = R.transpose() * unbounded.force_command[f];
  const Eigen::Vector3d Fb = R.transpose() * bounded.force_command[f];
  EXPECT_LT(Fb[0], Fu[0]);                   // the normal force is scaled down
  EXPECT_GT(Fb[0], 0.0);
  EXPECT_NEAR(Fb[1], Fu[1], 1e-12);          // the tangents' stiffness force is kept
  EXPECT_NEAR(Fb[2], Fu[2], 1e-12);
}


// A FULCRUM pressing by stiffness (its target inside the object): the normal press is
// scaled to the tendons like a MOVER's force, the tangents kept (the allocator's answer is
// the reference).
TEST(HybridLaw, FulcrumPressIsScaledToTheTendonsAndTangentsKept) {
  testing::TickFixture fx;
  const ControllerConfig& c = fx.config;
  const TendonAllocator al(testing::utah_hand(), fx.config.pretension);
  HybridTasks tasks;
  const int f = 1;
  for (int k = 0; k < kNumFingers; ++k) tasks.role[k] = FingerRole::kFree;
  tasks.role[f] = FingerRole::kFulcrum;
  tasks.selection[f] = role_selection(FingerRole::kFulcrum);
  HybridTasks probe = tasks;
  probe.position[f] = fx.ctx.tip[f];
  LawOutput o0;
  hybrid_law(fx.ctx, c, fx.q0, probe, o0);  // fixes the task frame
  const Eigen::Matrix3d R0 = probe.task_frame[f].frame();
  tasks.position[f] = fx.ctx.tip[f] + R0 * Eigen::Vector3d(40.0 / c.hybrid_stiffness, 0.0005, 0.0);
  LawOutput unbounded, bounded;
  HybridTasks t2 = tasks;
  hybrid_law(fx.ctx, c, fx.q0, tasks, unbounded);
  hybrid_law(fx.ctx, c, fx.q0, t2, bounded, &al);
  TendonVector T;
  EXPECT_FALSE(al.allocate(unbounded.tau, T));
  EXPECT_TRUE(al.allocate(bounded.tau * (1.0 - 1e-9), T));
  const Eigen::Matrix3d R = t2.task_frame[f].frame();
  const Eigen::Vector3d Fu = R.transpose() * unbounded.force_command[f];
  const Eigen::Vector3d Fb = R.transpose() * bounded.force_command[f];
  EXPECT_GT(Fb[0], 0.0);
  EXPECT_LT(Fb[0], Fu[0]);
  EXPECT_NEAR(Fb[1], Fu[1], 1e-12);
  EXPECT_NEAR(Fb[2], Fu[2], 1e-12);
}

}  // namespace
}  // namespace dexhand
