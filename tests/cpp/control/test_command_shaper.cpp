// shape_command() and safe_command(): the allocation's R T = tau inside the limits, the
// rate limit |T - T_prev| <= rate dt, the tendon limits, the push back near a joint
// limit, and a non-finite torque refused with its fault bit.
#include <limits>

#include <gtest/gtest.h>

#include "dexhand/control/command_shaper.hpp"
#include "dexhand/control/input_check.hpp"
#include "tick_fixture.hpp"

namespace dexhand {
namespace {

struct Shaper {
  const HandModel& hand = testing::utah_hand();
  ControllerConfig config;
  TendonAllocator allocator{hand, config.pretension};
  CommandShaperState state;
  HandCommand cmd;
  JointVector q = 0.5 * (hand.lower_limits() + hand.upper_limits());
  Shaper() { safe_command(allocator, state, cmd); }
};

TEST(CommandShaper, SmallTorquesAreAllocatedExactly) {
  Shaper s;
  s.config.max_tension_rate = 1e9;
  JointVector tau;
  for (int j = 0; j < kNumJoints; ++j) tau[j] = 0.01 * std::cos(j);
  bool saturated = true;
  ASSERT_EQ(shape_command(s.hand, s.config, s.allocator, s.q, tau, s.state, s.cmd, saturated), 0u);
  EXPECT_FALSE(saturated);
  EXPECT_LT((s.hand.tendon_matrix() * s.cmd.tension - tau).norm(), 1e-12);
  EXPECT_LT((s.cmd.joint_torque - tau).norm(), 1e-12);
  EXPECT_EQ(s.state.tension_prev, s.cmd.tension);
}

TEST(CommandShaper, RateAndTendonLimits) {
  Shaper s;
  JointVector tau = JointVector::Constant(0.5);
  bool saturated = false;
  const TendonVector before = s.cmd.tension;
  ASSERT_EQ(shape_command(s.hand, s.config, s.allocator, s.q, tau, s.state, s.cmd, saturated), 0u);
  const double step = s.config.max_tension_rate * s.config.dt;
  EXPECT_LE((s.cmd.tension - before).cwiseAbs().maxCoeff(), step + 1e-12);
  EXPECT_GT((s.cmd.tension - before).cwiseAbs().maxCoeff(), step - 1e-12);  // it was limited
  EXPECT_TRUE((s.cmd.tension.array() >= s.hand.tension_min().array()).all());
  EXPECT_TRUE((s.cmd.tension.array() <= s.hand.tension_max().array()).all());
}

TEST(CommandShaper, JointLimitPushAndNonFiniteTorque) {
  Shaper s;
  s.config.max_tension_rate = 1e9;
  s.q[2] = s.hand.lower_limits()[2];  // 0.05 rad inside the band
  bool saturated = false;
  ASSERT_EQ(shape_command(s.hand, s.config, s.allocator, s.q, JointVector::Zero(), s.state, s.cmd,
                          saturated), 0u);
  JointVector expect = JointVector::Zero();
  expect[2] = s.config.joint_limit_stiffness * 0.05;
  EXPECT_LT((s.cmd.joint_torque - expect).norm(), 1e-12);

  const HandCommand kept = s.cmd;
  JointVector bad = JointVector::Zero();
  bad[7] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(shape_command(s.hand, s.config, s.allocator, s.q, bad, s.state, s.cmd, saturated),
            static_cast<std::uint32_t>(kFaultNonFiniteCommand));
  EXPECT_EQ(s.cmd.tension, kept.tension);  // nothing written
  safe_command(s.allocator, s.state, s.cmd);
  EXPECT_EQ(s.cmd.tension, TendonVector::Constant(s.config.pretension));
  EXPECT_EQ(s.cmd.joint_torque, JointVector::Zero());
}

}  // namespace
}  // namespace dexhand
