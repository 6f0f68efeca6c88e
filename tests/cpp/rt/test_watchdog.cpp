// Watchdog: lost hand vs host stall, resume vs idle, estop latch (offline, on fake times).
#include <gtest/gtest.h>

#include <stdexcept>

#include "dexhand/rt/watchdog.hpp"

namespace dexhand {
namespace {

constexpr std::int64_t kMs = 1'000'000;
using A = Watchdog::Action;
using S = Watchdog::State;

TEST(Watchdog, StaleUntilTheFirstStateThenOk) {
  Watchdog w;
  EXPECT_EQ(w.state(), S::kStale);
  EXPECT_EQ(w.update(1 * kMs, 0, false), A::kNone);
  EXPECT_EQ(w.update(2 * kMs, 0, true), A::kNone);
  EXPECT_EQ(w.state(), S::kOk);
}

TEST(Watchdog, TripsAfterTheTimeoutWhileOnTime) {
  Watchdog w;  // 20 ms
  w.update(0, 0, true);
  w.update(0, 0, true);
  for (std::int64_t t = 1; t <= 20; ++t) EXPECT_EQ(w.update(t * kMs, 10'000, false), A::kNone) << t;
  EXPECT_EQ(w.update(21 * kMs, 10'000, false), A::kTrip);
  EXPECT_EQ(w.state(), S::kStale);
  EXPECT_EQ(w.trips(), 1);
  EXPECT_EQ(w.host_stalls(), 0);
}

TEST(Watchdog, AHostStallIsCountedNotTripped) {
  Watchdog w;
  w.update(0, 0, true);
  w.update(1 * kMs, 0, true);
  // The daemon itself woke 100 ms late: the whole host stalled.
  EXPECT_EQ(w.update(101 * kMs, 100 * kMs, false), A::kNone);
  EXPECT_EQ(w.host_stalls(), 1);
  EXPECT_EQ(w.state(), S::kOk);
  // The hand gets a full timeout from the end of the stall ...
  EXPECT_EQ(w.update(120 * kMs, 0, false), A::kNone);
  // ... and trips only when it does not answer within it.
  EXPECT_EQ(w.update(122 * kMs, 0, false), A::kTrip);
}

TEST(Watchdog, ShortGapResumesLongGapIdles) {
  Watchdog w;  // resume within 200 ms
  w.update(0, 0, true);
  w.update(1 * kMs, 0, true);
  EXPECT_EQ(w.update(30 * kMs, 0, false), A::kTrip);
  EXPECT_EQ(w.update(150 * kMs, 0, true), A::kResume);
  EXPECT_NEAR(w.last_gap(), 0.149, 1e-9);
  EXPECT_EQ(w.update(200 * kMs, 0, false), A::kTrip);
  EXPECT_EQ(w.update(500 * kMs, 0, true), A::kIdle);
  EXPECT_EQ(w.resumes(), 1);
}

TEST(Watchdog, EstopLatchesUntilReset) {
  Watchdog w;
  w.update(0, 0, true);
  w.estop();
  w.update(1 * kMs, 0, true);
  EXPECT_EQ(w.state(), S::kEstop);
  w.reset();
  EXPECT_EQ(w.state(), S::kOk);
}

// Ride-through (watchdog.ride_through, 150 ms by default): past the timeout the daemon
// holds its last good command; a state within timeout + ride_through ends it with no trip.
TEST(Watchdog, RidesThroughALateStateWithoutATrip) {
  Watchdog w;  // 20 ms + 150 ms
  w.update(0, 0, true);
  w.update(1 * kMs, 0, true, true);
  for (std::int64_t t = 2; t <= 21; ++t) EXPECT_EQ(w.update(t * kMs, 0, false, true), A::kNone) << t;
  EXPECT_EQ(w.update(22 * kMs, 0, false, true), A::kRideThrough);
  EXPECT_EQ(w.state(), S::kRidingThrough);
  EXPECT_FALSE(w.stale());
  for (std::int64_t t = 23; t <= 120; ++t) EXPECT_EQ(w.update(t * kMs, 0, false, true), A::kNone) << t;
  // 120 ms after the last state: no resume needed, the task never stopped.
  EXPECT_EQ(w.update(121 * kMs, 0, true, true), A::kNone);
  EXPECT_EQ(w.state(), S::kOk);
  EXPECT_EQ(w.trips(), 0);
  EXPECT_EQ(w.ride_throughs(), 1);
  EXPECT_NEAR(w.ride_through_max(), 0.120, 1e-9);
}

TEST(Watchdog, TripsAtTheEndOfTheRideThrough) {
  Watchdog w;
  w.update(0, 0, true, true);
  w.update(1 * kMs, 0, true, true);
  EXPECT_EQ(w.update(22 * kMs, 0, false, true), A::kRideThrough);
  // The window counts from the last state (1 ms): 20 + 150 ms, so SAFE after 171 ms.
  EXPECT_EQ(w.update(171 * kMs, 0, false, true), A::kNone);
  EXPECT_EQ(w.update(172 * kMs, 0, false, true), A::kTrip);
  EXPECT_EQ(w.state(), S::kStale);
  EXPECT_EQ(w.trips(), 1);
  EXPECT_EQ(w.ride_throughs(), 0);
  // Stale stays stale (no second ride-through without a state), and the gap resumes.
  EXPECT_EQ(w.update(180 * kMs, 0, false, true), A::kNone);
  EXPECT_EQ(w.update(190 * kMs, 0, true, true), A::kResume);
}

TEST(Watchdog, NoRideThroughWhenTheDaemonMayNotRide) {
  Watchdog w;
  w.update(0, 0, true);
  EXPECT_EQ(w.update(21 * kMs, 0, false, false), A::kTrip);  // as before the ride-through
}

TEST(Watchdog, ZeroRideThroughTripsAtTheTimeout) {
  WatchdogConfig c;
  c.ride_through = 0.0;
  Watchdog w(c);
  w.update(0, 0, true, true);
  EXPECT_EQ(w.update(20 * kMs, 0, false, true), A::kNone);
  EXPECT_EQ(w.update(21 * kMs, 0, false, true), A::kTrip);
}

TEST(Watchdog, OnlyAStateEndsARideThroughNothingExtendsItButAHostStall) {
  // Ticks without a state (a flood of refused inputs gives exactly these) do not move the
  // window; only the daemon's own stall gives a fresh timeout, as before.
  Watchdog w;
  w.update(0, 0, true, true);
  EXPECT_EQ(w.update(21 * kMs, 0, false, true), A::kRideThrough);
  for (std::int64_t t = 22; t <= 170; ++t) EXPECT_EQ(w.update(t * kMs, 0, false, true), A::kNone);
  EXPECT_EQ(w.update(171 * kMs, 0, false, true), A::kTrip);
}

TEST(Watchdog, RideThroughMustEndBeforeTheResumeWindow) {
  WatchdogConfig c;
  c.ride_through = 0.19;  // 0.02 + 0.19 > resume_within 0.2
  try {
    c.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("watchdog.ride_through"), std::string::npos) << what;
    EXPECT_NE(what.find("resume_within"), std::string::npos) << what;
  }
  c.ride_through = -0.01;
  EXPECT_THROW(c.validate(), std::invalid_argument);
  c.ride_through = 0.6;
  c.resume_within = 2.0;
  EXPECT_THROW(c.validate(), std::invalid_argument);  // above 0.5 s
  c.ride_through = 0.5;
  EXPECT_NO_THROW(c.validate());
}

TEST(Watchdog, RefusesBadConfigNamingTheKey) {
  WatchdogConfig c;
  c.timeout = 0.0;
  try {
    Watchdog w(c);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("watchdog.timeout"), std::string::npos);
  }
}

}  // namespace
}  // namespace dexhand
