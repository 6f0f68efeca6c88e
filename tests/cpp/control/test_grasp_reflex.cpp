// grasp_reflex() (CLOSE, seed 004 sec. 6.1) against its equations: the set-points
// advance at close_speed toward the object, the fingertip force is K (c* - tip) - D v
// bounded by F_max, and closing ends after the debounce of the thumb's normal force.
#include <gtest/gtest.h>

#include "dexhand/control/grasp_reflex.hpp"
#include "tick_fixture.hpp"

namespace dexhand {
namespace {

TEST(GraspReflex, SetPointsAdvanceTowardTheObjectAndTheForceIsTheStiffness) {
  testing::TickFixture fx;
  ControllerConfig& c = fx.config;
  for (int f = 0; f < kNumFingers; ++f) fx.ctx.normal_force[f] = 0.0;
  GraspReflexState state;
  LawOutput out;
  grasp_reflex(fx.ctx, c, 1.0, fx.q0, state, out);
  ASSERT_TRUE(state.started);
  for (int f = 0; f < 3; ++f) {  // grasp fingers 0x7
    const Eigen::Vector3d dir = (fx.pose0.translation() - fx.ctx.tip[f]).normalized();
    const Eigen::Vector3d step = c.close_speed * c.dt * dir;
    EXPECT_LT((state.setpoint[f] - fx.ctx.tip[f] - step).norm(), 1e-15) << f;
    // qd = 0: F = K (c* - tip) = K v dt along the direction (0.06 N, inside F_max).
    EXPECT_LT((out.force_command[f] - c.close_stiffness * step).norm(), 1e-12) << f;
    const int o = 4 * f;
    const FingerVector expect = fx.data.gravity.segment<4>(o) + fx.data.coriolis.segment<4>(o) +
                                fx.ctx.Jc[f].transpose() * out.force_command[f];
    EXPECT_LT((out.tau.segment<4>(o) - expect).norm(), 1e-15) << f;
  }
  // After many ticks without motion the set-point is held at F_max / K from the tip and
  // the force at F_max (no wind-up).
  for (int k = 0; k < 200; ++k) grasp_reflex(fx.ctx, c, 1.0, fx.q0, state, out);
  for (int f = 0; f < 3; ++f) {
    EXPECT_NEAR((state.setpoint[f] - fx.ctx.tip[f]).norm(), c.close_max_force / c.close_stiffness, 1e-12);
    EXPECT_NEAR(out.force_command[f].norm(), c.close_max_force, 1e-12);
  }
}

TEST(GraspReflex, ClosingEndsAfterTheDebounceOfTheThumbForce) {
  testing::TickFixture fx;
  ControllerConfig& c = fx.config;
  c.close_debounce_ticks = 5;
  GraspReflexState state;
  LawOutput out;
  fx.ctx.in_contact[0] = true;
  fx.ctx.normal_force[0] = 1.5;  // above the 1 N threshold
  for (int k = 0; k < 4; ++k) grasp_reflex(fx.ctx, c, 1.0, fx.q0, state, out);
  EXPECT_FALSE(state.done);
  fx.ctx.normal_force[0] = 0.5;  // one tick below: the count starts over
  grasp_reflex(fx.ctx, c, 1.0, fx.q0, state, out);
  EXPECT_EQ(state.count, 0);
  fx.ctx.normal_force[0] = 1.5;
  for (int k = 0; k < 5; ++k) grasp_reflex(fx.ctx, c, 1.0, fx.q0, state, out);
  EXPECT_TRUE(state.done);
  // Done: no set-point moves any more.
  const auto held = state.setpoint;
  grasp_reflex(fx.ctx, c, 1.0, fx.q0, state, out);
  for (int f = 0; f < 3; ++f) EXPECT_EQ(state.setpoint[f], held[f]);
  state.reopen();
  EXPECT_FALSE(state.done);
  EXPECT_TRUE(state.started);  // reopening keeps the set-points
}

}  // namespace
}  // namespace dexhand
