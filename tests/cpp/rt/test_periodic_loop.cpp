// PeriodicLoop: runs its ticks, counts them, stops on request. No wall-clock
// deadline is asserted (the machine stalls at random): only counts and consistency.
#include <gtest/gtest.h>

#include <vector>

#include "dexhand/rt/periodic_loop.hpp"

namespace dexhand {
namespace {

TEST(PeriodicLoop, RunsUntilTheTickSaysStop) {
  PeriodicLoop loop(1'000'000);
  std::int64_t seen = 0, last_deadline = 0, late = 0, skipped = 0;
  bool ordered = true;
  loop.run([&](const TickTiming& t) {
    ordered = ordered && t.deadline_ns > last_deadline && t.wakeup_ns >= t.deadline_ns;
    last_deadline = t.deadline_ns;
    // Late: woke more than one period after its deadline (then deadlines were skipped).
    if (t.wakeup_ns - t.deadline_ns > 1'000'000) {
      ++late;
      ordered = ordered && t.skipped >= 1;
    }
    skipped += t.skipped;
    return ++seen < 200;
  });
  EXPECT_TRUE(ordered);
  EXPECT_EQ(seen, 200);
  EXPECT_EQ(loop.stats().ticks, 200);
  EXPECT_EQ(loop.stats().wakeup.count(), 200);
  EXPECT_EQ(loop.stats().compute.count(), 200);
  // The counters agree with what the ticks saw (however loaded the machine was).
  EXPECT_EQ(loop.stats().late_ticks, late);
  EXPECT_EQ(loop.stats().skipped, skipped);
}

TEST(PeriodicLoop, AStallSkipsDeadlinesInsteadOfBursting) {
  // A tick that takes 5.5 periods: the next tick wakes late and the passed deadlines
  // are skipped and counted (no burst of catch-up ticks).
  PeriodicLoop loop(1'000'000);
  int n = 0;
  std::int64_t skipped_seen = 0;
  loop.run([&](const TickTiming& t) {
    skipped_seen += t.skipped;
    if (n == 1) {
      const std::int64_t until = monotonic_ns() + 5'500'000;
      while (monotonic_ns() < until) {
      }
    }
    return ++n < 4;
  });
  EXPECT_GE(skipped_seen, 4);
  EXPECT_EQ(loop.stats().skipped, skipped_seen);
  EXPECT_GE(loop.stats().overruns, 1);
}

TEST(PeriodicLoop, StopEndsTheLoop) {
  PeriodicLoop loop(1'000'000);
  int n = 0;
  loop.run([&](const TickTiming&) {
    if (++n == 10) loop.stop();
    return true;
  });
  EXPECT_EQ(n, 10);
}

TEST(PeriodicLoop, ShiftedDeadlinesMoveByTheShiftAndStayOnTheNewPhase) {
  // Expected from the definition: deadline(k+1) = deadline(k) + period + shift(k) + the
  // periods skipped after a stall (whole periods, however loaded the machine is).
  const std::int64_t period = 1'000'000;
  PeriodicLoop loop(period);
  const std::int64_t shifts[] = {0, 20'000, -7'000, 0, 150'000, -2'000, 0, 0};
  std::vector<std::int64_t> deadlines, skipped;
  int k = 0;
  loop.run([&](const TickTiming& t) {
    deadlines.push_back(t.deadline_ns);
    skipped.push_back(t.skipped);
    loop.shift_deadlines(shifts[k]);
    return ++k < 8;
  });
  ASSERT_EQ(deadlines.size(), 8u);
  for (std::size_t i = 0; i + 1 < deadlines.size(); ++i) {
    // t.deadline_ns is the deadline before the tick's own skip.
    const std::int64_t expected = period + shifts[i];
    const std::int64_t extra = deadlines[i + 1] - deadlines[i] - expected;
    EXPECT_EQ(extra, skipped[i] * period) << i;
  }
}

}  // namespace
}  // namespace dexhand
