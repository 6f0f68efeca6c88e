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

}  // namespace
}  // namespace dexhand
