// The in-place decoders of HAND_STATE and TASK_COMMAND (the daemon's tick runs them with
// direct I/O, issue 19) against the generated LCM encoding: MessageEncoder encodes with
// lcm-gen's code, so a round trip through it checks the field order, the byte order and
// the fingerprint; and neither decoder allocates.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "alloc_counter.hpp"
#include "dexhand/io/lcm_codec.hpp"

namespace dexhand {
namespace {

HandState random_state(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  HandState s;
  s.seq = static_cast<std::int64_t>(rng() % 100000);
  for (int i = 0; i < kNumJoints; ++i) {
    s.q[i] = u(rng);
    s.qd[i] = 3.0 * u(rng);
  }
  for (int k = 0; k < kNumTendons; ++k) s.tension[k] = 5.0 + 4.0 * u(rng);
  return s;
}

TEST(LcmCodec, HandStateDecodesInPlaceAsLcmEncodedIt) {
  std::mt19937 rng(19);
  MessageEncoder enc;
  for (int trial = 0; trial < 20; ++trial) {
    const HandState s = random_state(rng);
    const std::int64_t utime = 1'700'000'000'000'000LL + trial;
    const std::vector<std::uint8_t> bytes = enc.hand_state(s, utime);
    ASSERT_EQ(bytes.size(), kHandStateBytes);
    HandStateMessage out;
    testing::AllocationCounter counter;
    const DecodeStatus st = decode_hand_state(bytes.data(), bytes.size(), out);
    const long allocated = counter.count();
    ASSERT_EQ(st, DecodeStatus::kOk);
    EXPECT_EQ(allocated, 0);
    EXPECT_EQ(out.utime, utime);
    EXPECT_EQ(out.state.seq, s.seq);
    EXPECT_EQ(out.state.q, s.q);  // bit for bit: doubles are copied, not converted
    EXPECT_EQ(out.state.qd, s.qd);
    EXPECT_EQ(out.state.tension, s.tension);
  }
}

TEST(LcmCodec, HandStateRefusesAnotherFingerprintTrailingBytesAndNaN) {
  std::mt19937 rng(7);
  MessageEncoder enc;
  const HandState s = random_state(rng);
  std::vector<std::uint8_t> bytes = enc.hand_state(s, 1);
  HandStateMessage out;
  std::vector<std::uint8_t> b = bytes;
  b[3] ^= 0x10;  // the fingerprint (first 8 bytes)
  EXPECT_EQ(decode_hand_state(b.data(), b.size(), out), DecodeStatus::kMalformed);
  b = bytes;
  b.push_back(0);
  EXPECT_EQ(decode_hand_state(b.data(), b.size(), out), DecodeStatus::kMalformed);
  b = bytes;
  b.pop_back();
  EXPECT_EQ(decode_hand_state(b.data(), b.size(), out), DecodeStatus::kMalformed);
  HandState bad = s;
  bad.qd[3] = std::numeric_limits<double>::quiet_NaN();
  b = enc.hand_state(bad, 1);
  EXPECT_EQ(decode_hand_state(b.data(), b.size(), out), DecodeStatus::kNonFinite);
  bad = s;
  bad.tension[31] = std::numeric_limits<double>::infinity();
  b = enc.hand_state(bad, 1);
  EXPECT_EQ(decode_hand_state(b.data(), b.size(), out), DecodeStatus::kNonFinite);
}

HandCommand random_command(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  HandCommand c;
  c.seq = static_cast<std::int64_t>(rng() % 100000);
  c.state_seq = c.seq - 1;
  for (int k = 0; k < kNumTendons; ++k) c.tension[k] = 5.0 + 4.0 * u(rng);
  for (int j = 0; j < kNumJoints; ++j) c.joint_torque[j] = 0.1 * u(rng);
  c.mode = Mode::kHold;
  return c;
}

// HAND_COMMAND as the simulated hand's C++ host reads it (sim/lcm_hand_host).
TEST(LcmCodec, HandCommandDecodesInPlaceAsLcmEncodedIt) {
  std::mt19937 rng(12);
  MessageEncoder enc;
  for (int trial = 0; trial < 20; ++trial) {
    const HandCommand c = random_command(rng);
    const std::vector<std::uint8_t> bytes = enc.hand_command(c, 1'700'000'000'000'000LL + trial);
    ASSERT_EQ(bytes.size(), kHandCommandBytes);
    HandCommandMessage out;
    testing::AllocationCounter counter;
    const DecodeStatus st = decode_hand_command(bytes.data(), bytes.size(), out);
    const long allocated = counter.count();
    ASSERT_EQ(st, DecodeStatus::kOk);
    EXPECT_EQ(allocated, 0);
    EXPECT_EQ(out.utime, 1'700'000'000'000'000LL + trial);
    EXPECT_EQ(out.command.seq, c.seq);
    EXPECT_EQ(out.command.state_seq, c.state_seq);
    EXPECT_EQ(out.command.tension, c.tension);  // bit for bit
    EXPECT_EQ(out.command.joint_torque, c.joint_torque);
    EXPECT_EQ(out.command.mode, Mode::kHold);
  }
}

TEST(LcmCodec, HandCommandRefusesBadSizesFingerprintAndModeAndPassesNaNOn) {
  std::mt19937 rng(3);
  MessageEncoder enc;
  const HandCommand c = random_command(rng);
  const std::vector<std::uint8_t> bytes = enc.hand_command(c, 1);
  HandCommandMessage out;
  std::vector<std::uint8_t> b = bytes;
  b[0] ^= 0x01;
  EXPECT_EQ(decode_hand_command(b.data(), b.size(), out), DecodeStatus::kMalformed);
  b = bytes;
  b.pop_back();
  EXPECT_EQ(decode_hand_command(b.data(), b.size(), out), DecodeStatus::kMalformed);
  b = bytes;
  b.push_back(0);
  EXPECT_EQ(decode_hand_command(b.data(), b.size(), out), DecodeStatus::kMalformed);
  EXPECT_EQ(decode_hand_command(b.data(), 20, out), DecodeStatus::kMalformed);  // truncated header
  b = bytes;
  b[32 + 3] = 31;  // num_tendons (big-endian, after hash, utime, seq, state_seq) = 31
  EXPECT_EQ(decode_hand_command(b.data(), b.size(), out), DecodeStatus::kBadSize);
  b = bytes;
  b.back() = 9;  // mode 9: not a Mode
  EXPECT_EQ(decode_hand_command(b.data(), b.size(), out), DecodeStatus::kOutOfRange);
  HandCommand bad = c;
  bad.tension[5] = std::numeric_limits<double>::quiet_NaN();
  b = enc.hand_command(bad, 1);
  out = HandCommandMessage{};
  EXPECT_EQ(decode_hand_command(b.data(), b.size(), out), DecodeStatus::kNonFinite);
  EXPECT_TRUE(std::isnan(out.command.tension[5]));  // filled: the driver's checks see it
  EXPECT_EQ(out.command.tension[4], c.tension[4]);
}

TaskRequest sample_task(int num_fingers) {
  TaskRequest t;
  t.utime = 123456789;
  t.request = TaskRequest::kMode;
  t.mode = Mode::kManipulate;
  t.object_position = Eigen::Vector3d(0.01, -0.02, 0.07);
  t.object_quaternion = Eigen::Vector4d(0.9, 0.1, -0.3, 0.2).normalized();
  for (int i = 0; i < 6; ++i) t.object_twist[i] = 0.1 * (i - 2.5);
  t.grip_force = 2.5;
  t.num_fingers = num_fingers;
  for (int f = 0; f < num_fingers; ++f) {
    t.finger_role[f] = static_cast<std::int8_t>(f + 1);
    t.selection[f] = Eigen::Vector3d(f % 2, 1.0, 0.5);
    t.finger_position[f] = Eigen::Vector3d(0.01 * f, -0.02, 0.08);
    t.finger_force[f] = Eigen::Vector3d(1.5, -0.25 * f, 0.0);
  }
  t.slip_threshold = 0.4;
  t.grasp_force_threshold = 1.2;
  t.task_id = 987654321012LL;
  // A stepped pinch: three levels along palm -z.
  t.trajectory = TaskRequest::kSteps;
  t.trajectory_vector = Eigen::Vector3d(0.0, 0.0, -1.0);
  t.trajectory_point = Eigen::Vector3d(0.01, -0.0135, 0.07);
  t.trajectory_amplitude = 0.0;
  t.trajectory_period = 1.0;
  t.trajectory_cycles = 1;
  t.trajectory_dwell = 0.5;
  t.num_levels = 3;
  t.levels[0] = 0.01;
  t.levels[1] = 0.02;
  t.levels[2] = 0.0;
  return t;
}

TEST(LcmCodec, TaskCommandDecodesInPlaceWithAndWithoutRoles) {
  MessageEncoder enc;
  for (int nf : {0, kNumFingers, 0}) {  // 4 after 0 and back: the generated decode reallocates
    const TaskRequest t = sample_task(nf);
    const std::vector<std::uint8_t> bytes = enc.task_command(t);
    TaskRequest out;
    testing::AllocationCounter counter;
    const DecodeStatus st = decode_task_command(bytes.data(), bytes.size(), out);
    const long allocated = counter.count();
    ASSERT_EQ(st, DecodeStatus::kOk) << nf;
    EXPECT_EQ(allocated, 0);
    EXPECT_EQ(out.utime, t.utime);
    EXPECT_EQ(out.request, t.request);
    EXPECT_EQ(out.mode, t.mode);
    EXPECT_EQ(out.object_position, t.object_position);
    EXPECT_EQ(out.object_quaternion, t.object_quaternion);
    EXPECT_EQ(out.object_twist, t.object_twist);
    EXPECT_EQ(out.grip_force, t.grip_force);
    EXPECT_EQ(out.num_fingers, nf);
    for (int f = 0; f < nf; ++f) {
      EXPECT_EQ(out.finger_role[f], t.finger_role[f]);
      EXPECT_EQ(out.selection[f], t.selection[f]);
    }
    EXPECT_EQ(out.slip_threshold, t.slip_threshold);
    EXPECT_EQ(out.grasp_force_threshold, t.grasp_force_threshold);
    for (int f = 0; f < nf; ++f) {
      EXPECT_EQ(out.finger_position[f], t.finger_position[f]);
      EXPECT_EQ(out.finger_force[f], t.finger_force[f]);
    }
    EXPECT_EQ(out.task_id, t.task_id);
    EXPECT_EQ(out.trajectory, t.trajectory);
    EXPECT_EQ(out.trajectory_vector, t.trajectory_vector);
    EXPECT_EQ(out.trajectory_point, t.trajectory_point);
    EXPECT_EQ(out.trajectory_period, t.trajectory_period);
    EXPECT_EQ(out.trajectory_cycles, t.trajectory_cycles);
    EXPECT_EQ(out.trajectory_dwell, t.trajectory_dwell);
    ASSERT_EQ(out.num_levels, 3);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(out.levels[k], t.levels[k]);
  }
}

TEST(LcmCodec, TaskCommandRefusesATrajectoryTheDaemonCouldNotBuild) {
  // Each of these would make a trajectory constructor throw in the tick (or reach beyond
  // the hand): the decoder refuses it first, naming it out of range or non-finite.
  MessageEncoder enc;
  TaskRequest out;
  auto refused = [&](auto change, DecodeStatus expected) {
    TaskRequest t = sample_task(0);
    change(t);
    const std::vector<std::uint8_t> b = enc.task_command(t);
    return decode_task_command(b.data(), b.size(), out) == expected;
  };
  EXPECT_TRUE(refused([](TaskRequest& t) { t.mode = Mode::kHold; }, DecodeStatus::kOutOfRange));
  EXPECT_TRUE(refused([](TaskRequest& t) { t.trajectory_vector.setZero(); }, DecodeStatus::kOutOfRange));
  EXPECT_TRUE(refused([](TaskRequest& t) { t.trajectory_period = 0.0; }, DecodeStatus::kOutOfRange));
  EXPECT_TRUE(refused([](TaskRequest& t) { t.trajectory_dwell = -0.1; }, DecodeStatus::kOutOfRange));
  EXPECT_TRUE(refused([](TaskRequest& t) { t.num_levels = 0; }, DecodeStatus::kOutOfRange));
  EXPECT_TRUE(refused([](TaskRequest& t) { t.levels[1] = 0.5; }, DecodeStatus::kOutOfRange));
  EXPECT_TRUE(refused([](TaskRequest& t) { t.trajectory = static_cast<TaskRequest::Trajectory>(7); },
                      DecodeStatus::kOutOfRange));
  EXPECT_TRUE(refused([](TaskRequest& t) { t.levels[2] = std::numeric_limits<double>::quiet_NaN(); },
                      DecodeStatus::kNonFinite));
  EXPECT_TRUE(refused(
      [](TaskRequest& t) {
        t.trajectory = TaskRequest::kTurnBackAndForth;
        t.trajectory_amplitude = 4.0;  // rad: more than a half turn each way
      },
      DecodeStatus::kOutOfRange));
  EXPECT_TRUE(refused(
      [](TaskRequest& t) {
        t.trajectory = TaskRequest::kThereAndBack;
        t.trajectory_cycles = -1;
      },
      DecodeStatus::kOutOfRange));
  // More levels than the type's MAX_LEVELS: a size the decoder refuses before reading.
  TaskRequest t = sample_task(0);
  std::vector<std::uint8_t> b = enc.task_command(t);
  const std::size_t nl_at = b.size() - 3 * 8 - 4;
  b[nl_at + 3] = 101;
  b.resize(b.size() + 98 * 8);
  EXPECT_EQ(decode_task_command(b.data(), b.size(), out), DecodeStatus::kBadSize);
  // And a HYBRID fingertip target a metre away from the palm.
  t = sample_task(kNumFingers);
  t.trajectory = TaskRequest::kNoTrajectory;
  t.mode = Mode::kHybrid;
  t.finger_position[1][0] = 1.5;
  b = enc.task_command(t);
  EXPECT_EQ(decode_task_command(b.data(), b.size(), out), DecodeStatus::kOutOfRange);
}

TEST(LcmCodec, TaskCommandRefusesOutOfRangeRolesNaNAndAnotherFingerprint) {
  MessageEncoder enc;
  TaskRequest out;
  TaskRequest t = sample_task(kNumFingers);
  t.finger_role[2] = 9;
  std::vector<std::uint8_t> b = enc.task_command(t);
  EXPECT_EQ(decode_task_command(b.data(), b.size(), out), DecodeStatus::kOutOfRange);
  t = sample_task(kNumFingers);
  t.selection[1][2] = 1.5;
  b = enc.task_command(t);
  EXPECT_EQ(decode_task_command(b.data(), b.size(), out), DecodeStatus::kOutOfRange);
  t = sample_task(kNumFingers);
  t.selection[3][0] = std::numeric_limits<double>::quiet_NaN();
  b = enc.task_command(t);
  EXPECT_EQ(decode_task_command(b.data(), b.size(), out), DecodeStatus::kNonFinite);
  t = sample_task(0);
  t.grasp_force_threshold = std::numeric_limits<double>::infinity();
  b = enc.task_command(t);
  EXPECT_EQ(decode_task_command(b.data(), b.size(), out), DecodeStatus::kNonFinite);
  b = enc.task_command(sample_task(0));
  b[0] ^= 0x01;
  EXPECT_EQ(decode_task_command(b.data(), b.size(), out), DecodeStatus::kMalformed);
}

}  // namespace
}  // namespace dexhand
