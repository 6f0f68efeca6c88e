// The LCM bridge on memq://: messages <-> controller values, and what is refused
// (truncated, wrong fingerprint, wrong sizes, non-finite, out of order), counted.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "dexhand/io/input_bridge.hpp"
#include "dexhand/io/lcm_codec.hpp"
#include "dexhand/io/message_transport.hpp"
#include "dexhand/rt/periodic_loop.hpp"

namespace dexhand {
namespace {

HandState make_state(std::int64_t seq) {
  HandState s;
  s.seq = seq;
  for (int j = 0; j < kNumJoints; ++j) {
    s.q[j] = 0.01 * j;
    s.qd[j] = -0.02 * j;
  }
  for (int k = 0; k < kNumTendons; ++k) s.tension[k] = 2.0 + 0.1 * k;
  return s;
}

// Busy-waits at least ns on the monotonic clock (the bridge's silence is judged on it).
void spin_for(std::int64_t ns) {
  const std::int64_t t0 = monotonic_ns();
  while (monotonic_ns() - t0 < ns) {
  }
}

struct MemqFixture : ::testing::Test {
  std::unique_ptr<MessageTransport> lcm = make_lcm_transport("memq://");
  InputBridge bridge{*lcm, InputChannels{}, 50'000'000};
  MessageEncoder enc;

  void send(const std::string& channel, const std::vector<std::uint8_t>& bytes) {
    ASSERT_EQ(lcm->publish(channel, bytes.data(), bytes.size()), 0);
    // memq delivers on handle(); bounded wait.
    ASSERT_GT(lcm->handle(1000), 0) << channel;
  }
};

TEST_F(MemqFixture, HandStateRoundTripsIntoTheBox) {
  const HandState s = make_state(7);
  send("HAND_STATE", enc.hand_state(s, 123456));
  StampedHandState got;
  ASSERT_TRUE(bridge.hand_state().try_read_from_consumer(got));
  EXPECT_EQ(got.message.utime, 123456);
  EXPECT_EQ(got.message.state.seq, 7);
  EXPECT_EQ(got.message.state.q, s.q);
  EXPECT_EQ(got.message.state.qd, s.qd);
  EXPECT_EQ(got.message.state.tension, s.tension);
  EXPECT_GT(got.received_ns, 0);
  EXPECT_EQ(bridge.counters().hand_states.load(), 1);
  EXPECT_EQ(bridge.counters().rejected(), 0);
}

TEST_F(MemqFixture, ObjectAndTaskRoundTrip) {
  ObjectState o;
  o.valid = true;
  o.position = {0.01, -0.02, 0.1};
  o.quaternion = {0.0, 1.0, 0.0, 0.0};
  o.linear_velocity = {1, 2, 3};
  send("OBJECT_STATE", enc.object_state(o, 3, 99));
  StampedObjectState got;
  ASSERT_TRUE(bridge.object_state().try_read_from_consumer(got));
  EXPECT_EQ(got.message.seq, 3);
  EXPECT_TRUE(got.message.object.valid);
  EXPECT_EQ(got.message.object.position, o.position);
  EXPECT_EQ(got.message.object.quaternion, o.quaternion);

  TaskRequest t;
  t.request = TaskRequest::kMode;
  t.mode = Mode::kHold;
  t.grip_force = 3.0;
  t.num_fingers = 4;
  t.finger_role = {1, 2, 3, 0};
  for (auto& s : t.selection) s = {0, 1, 1};
  t.slip_threshold = 0.35;
  send("TASK_COMMAND", enc.task_command(t));
  TaskRequest r;
  ASSERT_TRUE(bridge.tasks().pop(r));
  EXPECT_EQ(r.mode, Mode::kHold);
  EXPECT_EQ(r.grip_force, 3.0);
  EXPECT_EQ(r.finger_role[2], 3);
  EXPECT_EQ(r.selection[1], Eigen::Vector3d(0, 1, 1));
  EXPECT_EQ(r.slip_threshold, 0.35);
}

TEST_F(MemqFixture, RefusesAndCountsBadInput) {
  auto good = enc.hand_state(make_state(1), 1);
  // Truncated at every length: malformed or bad size, never accepted, never a crash.
  for (std::size_t n = 0; n < good.size(); ++n) {
    std::vector<std::uint8_t> cut(good.begin(), good.begin() + static_cast<long>(n));
    send("HAND_STATE", cut);
  }
  // Wrong fingerprint.
  auto bad_hash = good;
  bad_hash[0] ^= 0xff;
  send("HAND_STATE", bad_hash);
  // A hostile length (2^31 - 1 joints) is refused before decoding.
  auto huge = good;
  huge[24] = 0x7f;
  huge[25] = huge[26] = huge[27] = 0xff;
  send("HAND_STATE", huge);
  // Non-finite.
  HandState nan_state = make_state(2);
  nan_state.q[3] = std::numeric_limits<double>::quiet_NaN();
  send("HAND_STATE", enc.hand_state(nan_state, 2));
  StampedHandState got;
  EXPECT_FALSE(bridge.hand_state().try_read_from_consumer(got));
  const auto& c = bridge.counters();
  EXPECT_EQ(c.hand_states.load(), 0);
  EXPECT_EQ(c.non_finite.load(), 1);
  EXPECT_GE(c.bad_size.load(), 1);
  EXPECT_EQ(c.rejected(), static_cast<std::int64_t>(good.size()) + 3);

  // Object with a zero quaternion, task with an unknown request.
  ObjectState o;
  o.valid = true;
  o.quaternion.setZero();
  send("OBJECT_STATE", enc.object_state(o, 1, 1));
  EXPECT_EQ(c.out_of_range.load(), 1);
  TaskRequest t;
  t.request = static_cast<TaskRequest::Request>(9);
  send("TASK_COMMAND", enc.task_command(t));
  EXPECT_EQ(c.out_of_range.load(), 2);
}

TEST_F(MemqFixture, DropsOutOfOrderAndAcceptsARestartedSource) {
  send("HAND_STATE", enc.hand_state(make_state(10), 1000));
  send("HAND_STATE", enc.hand_state(make_state(10), 1001));  // repeated seq
  send("HAND_STATE", enc.hand_state(make_state(9), 1002));   // older seq
  send("HAND_STATE", enc.hand_state(make_state(11), 900));   // utime went back
  send("HAND_STATE", enc.hand_state(make_state(12), 1003));
  const auto& c = bridge.counters();
  EXPECT_EQ(c.out_of_order.load(), 3);
  EXPECT_EQ(c.hand_states.load(), 2);
  StampedHandState got;
  ASSERT_TRUE(bridge.hand_state().try_read_from_consumer(got));
  EXPECT_EQ(got.message.state.seq, 12);
  EXPECT_EQ(bridge.hand_state().overwritten(), 1);  // seq 10 was never read: skipped
  // Silent for longer than restart_after (50 ms), then from seq 0: a new source.
  spin_for(60'000'000);
  send("HAND_STATE", enc.hand_state(make_state(0), 5));
  EXPECT_EQ(c.source_restarts.load(), 1);
  ASSERT_TRUE(bridge.hand_state().try_read_from_consumer(got));
  EXPECT_EQ(got.message.state.seq, 0);
}

TEST_F(MemqFixture, RandomBytesNeverGetThrough) {
  std::mt19937 rng(11);
  for (int i = 0; i < 2000; ++i) {
    std::vector<std::uint8_t> bytes(static_cast<std::size_t>(rng() % 700));
    for (auto& b : bytes) b = static_cast<std::uint8_t>(rng());
    const char* ch[] = {"HAND_STATE", "OBJECT_STATE", "TASK_COMMAND"};
    send(ch[i % 3], bytes);
  }
  EXPECT_EQ(bridge.counters().hand_states.load(), 0);
  EXPECT_EQ(bridge.counters().object_states.load(), 0);
  EXPECT_EQ(bridge.counters().tasks.load(), 0);
  EXPECT_EQ(bridge.counters().rejected(), 2000);
}

// Issue 12 item 6: a decodable but out-of-range HAND_STATE with a seq ahead used to reach
// the controller (its tick became the pretension labelled HOLD) and move the order, so
// the real hand's next states read as out of order. Now it changes nothing but a counter.
TEST(InputBridgeLimits, AnOutOfRangeStateChangesNothingButACounter) {
  static const HandModel hand = HandModel::from_urdf(HandModel::default_urdf_path());
  std::unique_ptr<MessageTransport> lcm = make_lcm_transport("memq://");
  InputBridge bridge(*lcm, InputChannels{}, 50'000'000, StateLimits::from(hand, ControllerConfig()));
  MessageEncoder enc;
  auto send = [&](const HandState& s, std::int64_t utime) {
    const auto& b = enc.hand_state(s, utime);
    ASSERT_EQ(lcm->publish("HAND_STATE", b.data(), b.size()), 0);
    ASSERT_GT(lcm->handle(1000), 0);
  };
  send(make_state(10), 1000);
  HandState bad = make_state(500);
  bad.q[0] = hand.upper_limits()[0] + 1.0;  // beyond the limit + the 0.3 rad margin
  send(bad, 1001);
  HandState fast = make_state(501);
  fast.qd[5] = 1e3;  // rad/s, above max_joint_velocity (60)
  send(fast, 1002);
  send(make_state(11), 1003);  // the real hand's next state: accepted
  const auto& c = bridge.counters();
  EXPECT_EQ(c.out_of_range.load(), 2);
  EXPECT_EQ(c.out_of_order.load(), 0);
  EXPECT_EQ(c.hand_states.load(), 2);
  StampedHandState got;
  ASSERT_TRUE(bridge.hand_state().try_read_from_consumer(got));
  EXPECT_EQ(got.message.state.seq, 11);
}

TEST_F(MemqFixture, AForgedSeqFarAheadDoesNotLockTheRealSourceOut) {
  // OrderRules: seq may jump by at most 1000, utime by at most 1 s, unless the source was
  // silent for restart_after (50 ms in this fixture).
  send("HAND_STATE", enc.hand_state(make_state(10), 1000));
  send("HAND_STATE", enc.hand_state(make_state(std::int64_t{1} << 50), 1001));  // forged seq
  send("HAND_STATE", enc.hand_state(make_state(12), 5'000'000'000));            // forged utime
  send("HAND_STATE", enc.hand_state(make_state(11), 1002));  // the real hand goes on
  send("HAND_STATE", enc.hand_state(make_state(1011), 1003));  // a jump of 1000: still fine
  const auto& c = bridge.counters();
  EXPECT_EQ(c.seq_jumps.load(), 2);
  EXPECT_EQ(c.out_of_order.load(), 2);
  EXPECT_EQ(c.hand_states.load(), 3);
  StampedHandState got;
  ASSERT_TRUE(bridge.hand_state().try_read_from_consumer(got));
  EXPECT_EQ(got.message.state.seq, 1011);
  // After the source's silence a jump far ahead is still refused: it is neither a seq
  // from the start nor a utime going on by the silence (9000 s after 60 ms). Before, it
  // was taken as a restart, and the real source was then refused for restart_after.
  spin_for(60'000'000);
  send("HAND_STATE", enc.hand_state(make_state(5'000'000), 9'000'000'000));
  EXPECT_EQ(c.source_restarts.load(), 0);
  EXPECT_EQ(c.restarts_refused.load(), 1);
  EXPECT_EQ(c.hand_states.load(), 3);
  send("HAND_STATE", enc.hand_state(make_state(1012), 1004));  // the real hand, at once
  EXPECT_EQ(c.hand_states.load(), 4);
  EXPECT_EQ(c.out_of_order.load(), 3);
}

// The seq-restart hole (issue 12): a replayed HAND_STATE (lcm-logplayer on the hand's URL:
// a past utime and a seq from mid-run) after a silence of restart_after used to be taken
// as a restart, after which the real stream was refused as out of order (its seq jumped
// by more than 1000 from the replay's) until restart_after had passed again.
TEST_F(MemqFixture, AReplayedStateAfterASilenceIsRefusedAndTheRealStreamGoesOn) {
  const std::int64_t u = 1'700'000'000'000'000;  // us, a wall-clock utime as the sim sends
  send("HAND_STATE", enc.hand_state(make_state(5000), u));
  send("HAND_STATE", enc.hand_state(make_state(5001), u + 1000));
  spin_for(60'000'000);  // silent past restart_after (50 ms)
  send("HAND_STATE", enc.hand_state(make_state(3000), u - 2'000'000));  // replayed, 2 s old
  send("HAND_STATE", enc.hand_state(make_state(7000), u - 1'000));      // replayed, seq ahead
  const auto& c = bridge.counters();
  EXPECT_EQ(c.restarts_refused.load(), 2);
  EXPECT_EQ(c.source_restarts.load(), 0);
  send("HAND_STATE", enc.hand_state(make_state(5002), u + 62'000));  // the real hand goes on
  EXPECT_EQ(c.hand_states.load(), 3);
  EXPECT_EQ(c.out_of_order.load(), 2);
  StampedHandState got;
  ASSERT_TRUE(bridge.hand_state().try_read_from_consumer(got));
  EXPECT_EQ(got.message.state.seq, 5002);
}

// Within restart_after (the daemon: watchdog.resume_within, a gap it resumes a task
// from) no back step is a restart, however plausible its seq or utime: only the same
// stream's continuation is taken, so a grasp never resumes on another source's states.
// restart_after is 10 s here, so that no stall of this process can reach it.
TEST(InputBridgeOrder, ASilenceShorterThanRestartAfterTakesNoRestart) {
  std::unique_ptr<MessageTransport> lcm = make_lcm_transport("memq://");
  InputBridge bridge(*lcm, InputChannels{}, OrderRules{10'000'000'000});
  MessageEncoder enc;
  auto send = [&](std::int64_t seq, std::int64_t utime) {
    const auto& b = enc.hand_state(make_state(seq), utime);
    ASSERT_EQ(lcm->publish("HAND_STATE", b.data(), b.size()), 0);
    ASSERT_GT(lcm->handle(1000), 0);
  };
  const std::int64_t u = 1'700'000'000'000'000;
  send(5000, u);
  spin_for(25'000'000);  // past the daemon's 20 ms timeout: the old restart window
  send(0, u + 25'000);     // from the start
  send(4999, u + 25'000);  // back by one
  const auto& c = bridge.counters();
  EXPECT_EQ(c.out_of_order.load(), 2);
  EXPECT_EQ(c.source_restarts.load(), 0);
  EXPECT_EQ(c.restarts_refused.load(), 0);  // not judged as restarts at all
  send(5001, u + 26'000);
  EXPECT_EQ(c.hand_states.load(), 2);
  // A seq or utime at the ends of int64 must not wrap the order's differences (signed
  // overflow: a forged INT64_MIN seq would read as a jump ahead).
  constexpr std::int64_t kMin = std::numeric_limits<std::int64_t>::min();
  constexpr std::int64_t kMax = std::numeric_limits<std::int64_t>::max();
  send(kMin, u + 27'000);
  send(kMax, u + 27'000);
  send(5002, kMax);
  send(5002, kMin);
  EXPECT_EQ(c.out_of_order.load(), 6);
  EXPECT_EQ(c.seq_jumps.load(), 2);  // the kMax seq and the kMax utime
  send(5002, u + 27'000);
  EXPECT_EQ(c.hand_states.load(), 3);
}

// What a restarted source does send is taken after the silence: a driver (or `dexhand sim
// --lcm`) counting its seq from 0 again, whatever its utime (a lock-step simulator's runs
// ahead of the wall clock, so its successor's is behind); or a second source with its own
// seq whose utime goes on from the first's by about the silence. The forward bound is
// the silence plus max_utime_jump_us (1 s), measured here by the bridge's own clock: the
// spin below is at least 60 ms, so 1.05 s ahead is inside it and 1 s + 1 h is not.
TEST_F(MemqFixture, ARestartedSourceIsTakenAfterTheSilence) {
  const std::int64_t u = 1'700'000'000'000'000;
  const auto& c = bridge.counters();
  send("HAND_STATE", enc.hand_state(make_state(90'000), u));
  spin_for(60'000'000);
  send("HAND_STATE", enc.hand_state(make_state(0), u - 30'000'000));  // from seq 0, utime behind
  EXPECT_EQ(c.source_restarts.load(), 1);
  send("HAND_STATE", enc.hand_state(make_state(1), u - 29'999'000));  // and on
  EXPECT_EQ(c.hand_states.load(), 3);
  spin_for(60'000'000);
  send("HAND_STATE", enc.hand_state(make_state(40'000), u - 29'999'000 + 3'600'000'000 + 1'000'000));
  EXPECT_EQ(c.restarts_refused.load(), 1);  // seq mid-run, utime an hour on: refused
  send("HAND_STATE", enc.hand_state(make_state(40'000), u - 29'999'000 + 1'050'000));
  EXPECT_EQ(c.source_restarts.load(), 2);  // a second source's seq, its utime going on
  EXPECT_EQ(c.hand_states.load(), 4);
  StampedHandState got;
  ASSERT_TRUE(bridge.hand_state().try_read_from_consumer(got));
  EXPECT_EQ(got.message.state.seq, 40'000);
}

// After the silence, states at the ends of int64 are refused too (neither from the start
// nor a utime going on by the silence).
TEST_F(MemqFixture, SeqAndUtimeAtTheInt64EndsAreRefusedAfterASilence) {
  constexpr std::int64_t kMin = std::numeric_limits<std::int64_t>::min();
  constexpr std::int64_t kMax = std::numeric_limits<std::int64_t>::max();
  send("HAND_STATE", enc.hand_state(make_state(10), 1000));
  spin_for(60'000'000);
  send("HAND_STATE", enc.hand_state(make_state(kMin), 999));
  send("HAND_STATE", enc.hand_state(make_state(kMax), kMax));
  send("HAND_STATE", enc.hand_state(make_state(kMax), kMin));
  const auto& c = bridge.counters();
  EXPECT_EQ(c.restarts_refused.load(), 3);
  send("HAND_STATE", enc.hand_state(make_state(11), 1001));
  EXPECT_EQ(c.hand_states.load(), 2);
}

TEST(LcmTransport, RefusesUrlsWithoutTtl0) {
  EXPECT_THROW(make_lcm_transport("udpm://239.255.76.67:7667"), std::invalid_argument);
  EXPECT_THROW(make_lcm_transport("udpm://239.255.76.67:7667?ttl=1"), std::invalid_argument);
  EXPECT_THROW(make_lcm_transport("tcpq://localhost"), std::invalid_argument);
  EXPECT_NO_THROW(check_lcm_url("udpm://239.255.76.67:7667?ttl=0"));
}

TEST(MessageEncoder, CommandCarriesStateSeqAndMode) {
  MessageEncoder enc;
  HandCommand c;
  c.seq = 5;
  c.state_seq = 4;
  c.mode = Mode::kHold;
  const auto& b = enc.hand_command(c, 77);
  // hash 8 + utime 8 + seq 8 + state_seq 8 + n 4 + 32*8 + n 4 + 16*8 + mode 1
  EXPECT_EQ(b.size(), 8u + 8 + 8 + 8 + 4 + 256 + 4 + 128 + 1);
  EXPECT_EQ(b.back(), 2);
}

}  // namespace
}  // namespace dexhand
