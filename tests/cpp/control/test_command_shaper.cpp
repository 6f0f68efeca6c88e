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

// The rate limit scales a finger's change as a whole (issue 14). From the pretension
// (zero joint torque) a torque tau_f on one finger asks T = p + |A^-1 tau| per pair; the
// shaper must command p + s (T - p) with s = step / max|T - p| (closed form), so that
// finger's joint torque is exactly s tau_f: the same direction, none added. A finger whose
// change is within the step is left whole, and the other fingers are untouched.
TEST(CommandShaper, RateLimitScalesAFingerAsAWhole) {
  Shaper s;
  const double step = s.config.max_tension_rate * s.config.dt;
  JointVector tau = JointVector::Zero();
  tau.segment<4>(4) << 0.05, -0.08, 0.04, 0.02;     // index: far above one step
  tau.segment<4>(8) << 1e-4, 2e-4, -1e-4, 5e-5;      // middle: within one step
  TendonVector asked;
  ASSERT_TRUE(s.allocator.allocate(tau, asked));
  const TendonVector before = s.cmd.tension;
  const double change = (asked - before).segment<8>(8).cwiseAbs().maxCoeff();
  ASSERT_GT(change, 2.0 * step);
  ASSERT_LT((asked - before).segment<8>(16).cwiseAbs().maxCoeff(), step);
  bool saturated = true;
  ASSERT_EQ(shape_command(s.hand, s.config, s.allocator, s.q, tau, s.state, s.cmd, saturated), 0u);
  EXPECT_FALSE(saturated);
  const double k = step / change;
  const Eigen::Matrix<double, 8, 1> expect_index = before.segment<8>(8) + k * (asked - before).segment<8>(8);
  EXPECT_LT((s.cmd.tension.segment<8>(8) - expect_index).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR((s.cmd.tension - before).segment<8>(8).cwiseAbs().maxCoeff(), step, 1e-12);
  EXPECT_LT((s.cmd.joint_torque.segment<4>(4) - k * tau.segment<4>(4)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((s.cmd.tension.segment<8>(16) - asked.segment<8>(16)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((s.cmd.joint_torque.segment<4>(8) - tau.segment<4>(8)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(s.cmd.tension.segment<8>(0), before.segment<8>(0));
  EXPECT_EQ(s.cmd.tension.segment<8>(24), before.segment<8>(24));
  // A per-tendon clip would have moved every index tendon that asked more than a step by
  // exactly a step: a different torque direction (the bug this replaces).
  const TendonVector per_tendon =
      asked.array().max(before.array() - step).min(before.array() + step).matrix();
  const JointVector tau_clip = s.hand.tendon_matrix() * per_tendon;
  const double cos_clip = tau_clip.segment<4>(4).normalized().dot(tau.segment<4>(4).normalized());
  EXPECT_LT(cos_clip, 1.0 - 1e-3);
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
