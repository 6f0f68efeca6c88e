// check_input(): a pure function from the measurements to fault bits (input_check.hpp);
// each bit from the one bad number that should set it, the limits from the config.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "dexhand/control/input_check.hpp"
#include "tick_fixture.hpp"

namespace dexhand {
namespace {

struct Inputs {
  ControllerConfig config;
  HandState s;
  ObjectState o;
  double time = 1.0;
  Inputs() {
    const HandModel& h = testing::utah_hand();
    s.time = 1.0;
    s.q = 0.5 * (h.lower_limits() + h.upper_limits());
    s.tension.setConstant(2.0);
    o.time = 1.0;
    o.valid = true;
    o.position = Eigen::Vector3d(0.05, 0.0, 0.05);
  }
  std::uint32_t check(bool needs_object = true, double last = -1e300) const {
    return check_input(testing::utah_hand(), config, needs_object, s, o, time, last);
  }
};

TEST(InputCheck, GoodInputHasNoFault) { EXPECT_EQ(Inputs().check(), 0u); }

TEST(InputCheck, EachBadNumberSetsItsBit) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const HandModel& h = testing::utah_hand();
  Inputs in;
  in.s.qd[3] = nan;
  EXPECT_EQ(in.check(), kFaultNonFiniteState);
  in = Inputs();
  in.time = nan;
  EXPECT_EQ(in.check(false), kFaultNonFiniteState);
  // joint_margin (0.3 rad) beyond a limit: rejected; just inside it: accepted.
  in = Inputs();
  in.s.q[5] = h.upper_limits()[5] + in.config.joint_margin + 1e-9;
  EXPECT_EQ(in.check(), kFaultStateOutOfRange);
  in.s.q[5] = h.upper_limits()[5] + in.config.joint_margin - 1e-9;
  EXPECT_EQ(in.check(), 0u);
  in = Inputs();
  in.s.qd[0] = -(in.config.max_joint_velocity + 1.0);
  EXPECT_EQ(in.check(), kFaultStateOutOfRange);
  in = Inputs();
  in.s.tension[7] = -5.1;  // a tension reading below -5 N
  EXPECT_EQ(in.check(), kFaultStateOutOfRange);
  in.s.tension[7] = in.config.max_tension_reading + 1.0;
  EXPECT_EQ(in.check(), kFaultStateOutOfRange);
  // Stale: older than stale_after, or older than the last accepted state.
  in = Inputs();
  in.s.time = in.time - in.config.stale_after - 1e-6;
  in.o.time = in.time;
  EXPECT_EQ(in.check(), kFaultStaleState);
  in = Inputs();
  EXPECT_EQ(in.check(true, in.s.time + 1e-3), kFaultStaleState);
}

TEST(InputCheck, TheObjectIsCheckedOnlyWhereTheModeReadsIt) {
  Inputs in;
  in.o.valid = false;
  EXPECT_EQ(in.check(true), kFaultObjectInvalid);
  EXPECT_EQ(in.check(false), 0u);
  in = Inputs();
  in.o.position.x() = in.config.max_object_distance + 0.1;
  EXPECT_EQ(in.check(true), kFaultObjectInvalid);
  in = Inputs();
  in.o.quaternion = Eigen::Vector4d(1.2, 0.0, 0.0, 0.0);  // |q| off 1 by more than 0.1
  EXPECT_EQ(in.check(true), kFaultObjectInvalid);
  in = Inputs();
  in.o.time = in.time - in.config.stale_after - 1e-6;
  EXPECT_EQ(in.check(true), kFaultObjectInvalid);
  // After a plant's pause: the object is from the tick of the last accepted state (the
  // plant publishes the hand state first), as new as it, so not stale; one tick older
  // than the last accepted state (a tracker that stopped) it is.
  EXPECT_EQ(in.check(true, in.o.time), 0u);
  EXPECT_EQ(in.check(true, in.o.time + 1e-3), kFaultObjectInvalid);
  in.o.time = in.time - 1e-3;  // within stale_after: accepted whatever the last state
  EXPECT_EQ(in.check(true, in.time), 0u);
  in.o.time = in.time - in.config.stale_after - 1e-6;
  // Bits add up: a NaN joint velocity and a bad object together.
  in.s.qd[1] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(in.check(true), kFaultNonFiniteState | kFaultObjectInvalid);
  for (Mode m : {Mode::kClose, Mode::kHold, Mode::kManipulate, Mode::kHybrid}) {
    EXPECT_TRUE(mode_needs_object(m));
  }
  for (Mode m : {Mode::kIdle, Mode::kSafe}) EXPECT_FALSE(mode_needs_object(m));
}

}  // namespace
}  // namespace dexhand
