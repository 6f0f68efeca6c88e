// PeriodicLoop: runs its ticks, counts them, stops on request. No wall-clock
// deadline is asserted (the machine stalls at random): only counts and consistency.
#include <gtest/gtest.h>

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

}  // namespace
}  // namespace dexhand
