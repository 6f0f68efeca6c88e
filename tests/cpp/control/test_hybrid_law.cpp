// hybrid_law() (seed 004 eq. 1) against its equation in the task frame, role by role.
#include <gtest/gtest.h>

#include <cmath>

#include "dexhand/control/finger_law.hpp"
#include "dexhand/control/hybrid_law.hpp"
#include "dexhand/control/hybrid_push_range.hpp"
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

// Issue 16 (the index pivot's catch): on the Utah routing a thumb's tangential force can
// alone exceed the tendon limits (its abduction flexor) while a push along the normal brings
// them back. The reference is the allocator's own "within limits" on a grid of 4001 s.
namespace {
struct PushCase {
  FingerVector base, push;
  Eigen::Vector3d tangent;  // task frame, N
  double press = 0.0;       // N along the normal
};

// The first (tangent, press) on a coarse search whose tangents alone are outside the limits
// and for which some s in [0, 1] of the press is inside.
bool find_push_case(const testing::TickFixture& fx, const TendonAllocator& al, int f,
                    const Eigen::Matrix3d& R, PushCase& out) {
  const FingerVector g = fx.data.gravity.segment<4>(4 * f);
  auto within = [&](const FingerVector& tau_f) {
    JointVector tau = JointVector::Zero();
    tau.segment<4>(4 * f) = tau_f;
    TendonVector T;
    return al.allocate(tau, T);
  };
  for (int k = 0; k < 36; ++k) {
    const double a = 2.0 * M_PI * k / 36.0;
    for (double mag = 1.0; mag <= 20.0; mag += 1.0) {
      const Eigen::Vector3d t(0.0, mag * std::cos(a), mag * std::sin(a));
      const FingerVector base = g + fx.ctx.Jc[f].transpose() * (R * t);
      if (within(base)) continue;
      for (double press = 1.0; press <= 20.0; press += 1.0) {
        const FingerVector push = fx.ctx.Jc[f].transpose() * (R * Eigen::Vector3d(press, 0, 0));
        for (int i = 0; i <= 100; ++i) {
          if (within(base + (i / 100.0) * push)) {
            out = {base, push, t, press};
            return true;
          }
        }
      }
    }
  }
  return false;
}
}  // namespace

TEST(HybridLaw, PushRangeIsExactlyWhereTheTensionsAreWithinTheLimits) {
  testing::TickFixture fx;
  const TendonAllocator al(testing::utah_hand(), fx.config.pretension);
  const int f = 0;  // the thumb
  const Eigen::Matrix3d R = Contact(fx.ctx.contact[f].point, fx.ctx.contact[f].normal).frame();
  PushCase pc;
  ASSERT_TRUE(find_push_case(fx, al, f, R, pc)) << "no tangent the push relieves: the case is gone";
  auto within = [&](double s) {
    JointVector tau = JointVector::Zero();
    tau.segment<4>(4 * f) = pc.base + s * pc.push;
    TendonVector T;
    return al.allocate(tau, T);
  };
  double lo = -1, hi = -1;
  ASSERT_TRUE(hybrid_push_range(al, f, pc.base, pc.push, lo, hi));
  EXPECT_GT(lo, 0.0);  // the tangents alone (s = 0) are outside
  EXPECT_LE(lo, hi);
  for (int i = 0; i <= 4000; ++i) {
    const double s = i / 4000.0;
    if (s < lo - 1e-9 || s > hi + 1e-9) EXPECT_FALSE(within(s)) << s;
    if (s > lo + 1e-9 && s < hi - 1e-9) EXPECT_TRUE(within(s)) << s;
  }
  // Tight at lo (and at hi when it is below 1): one tendon at its limit.
  EXPECT_FALSE(within(lo - 1e-6));
  if (hi < 1.0) EXPECT_FALSE(within(hi + 1e-6));
  // No push at all brings a far larger tangent back: empty.
  EXPECT_FALSE(hybrid_push_range(al, f, fx.data.gravity.segment<4>(0) + 50.0 * (pc.base - fx.data.gravity.segment<4>(0)),
                                 pc.push, lo, hi));
}

// The law change that would use hybrid_push_range (issue 16, not done: it makes the can's
// pinch spin slide at the thumb, test_controlled_pinch seed 0): a FULCRUM whose tangents
// alone exceed the limits keeps them whole and presses as much as the tendons allow; with
// tangents no press relieves, the whole command is scaled and the contact force keeps its
// direction. Disabled: it fails on the current law, which drops the press there.
TEST(HybridLaw, DISABLED_TangentsThePushRelievesAreKeptAndTheFallbackKeepsTheForceDirection) {
  testing::TickFixture fx;
  ControllerConfig c = fx.config;
  c.hybrid_damping = 0.0;
  const TendonAllocator al(testing::utah_hand(), fx.config.pretension);
  const int f = 0;
  HybridTasks tasks;
  for (int k = 0; k < kNumFingers; ++k) tasks.role[k] = FingerRole::kFree;
  tasks.role[f] = FingerRole::kFulcrum;
  tasks.selection[f] = role_selection(FingerRole::kFulcrum);
  HybridTasks probe = tasks;
  probe.position[f] = fx.ctx.tip[f];
  LawOutput o0;
  hybrid_law(fx.ctx, c, fx.q0, probe, o0);
  const Eigen::Matrix3d R = probe.task_frame[f].frame();
  PushCase pc;
  ASSERT_TRUE(find_push_case(fx, al, f, R, pc));
  // The posture's null-space term is part of the law's base: leave it out of the case by
  // holding the finger at its posture target (q0), where it vanishes.
  for (double scale : {1.0, 50.0}) {
    const Eigen::Vector3d Ft = scale * pc.tangent;
    tasks.position[f] = fx.ctx.tip[f] + R * (Eigen::Vector3d(pc.press, Ft[1], Ft[2]) / c.hybrid_stiffness);
    HybridTasks t1 = tasks, t2 = tasks;
    LawOutput unbounded, bounded;
    hybrid_law(fx.ctx, c, fx.q0, t1, unbounded);
    hybrid_law(fx.ctx, c, fx.q0, t2, bounded, &al);
    TendonVector T;
    EXPECT_TRUE(al.allocate(bounded.tau * (1.0 - 1e-9), T)) << scale;
    const Eigen::Vector3d Fu = R.transpose() * unbounded.force_command[f];
    const Eigen::Vector3d Fb = R.transpose() * bounded.force_command[f];
    if (scale == 1.0) {
      EXPECT_NEAR(Fb[1], Fu[1], 1e-9);  // the tangents whole
      EXPECT_NEAR(Fb[2], Fu[2], 1e-9);
      EXPECT_GT(Fb[0], 0.0);            // and a press
      double lo, hi;
      ASSERT_TRUE(hybrid_push_range(al, f, pc.base, pc.push, lo, hi));
      EXPECT_NEAR(Fb[0], hi * Fu[0], 1e-6 * Fu[0]);
    } else {
      EXPECT_LT(Fb.norm(), Fu.norm());
      EXPECT_GT(Fb.norm(), 0.0);
      EXPECT_LT((Fb.normalized() - Fu.normalized()).norm(), 1e-9);  // the direction kept
    }
  }
}

}  // namespace
}  // namespace dexhand
