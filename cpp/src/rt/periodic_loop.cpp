#include "dexhand/rt/periodic_loop.hpp"

#include <sched.h>
#include <time.h>

#include <cerrno>

#include "dexhand/rt/realtime_host.hpp"

namespace dexhand {

std::int64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

std::string configure_realtime(int priority) {
  std::string missing;
  for (const std::string& m : {request_fifo(priority), lock_memory(), request_timer_slack()}) {
    if (!m.empty()) missing += m + " ";
  }
  return missing;
}

PeriodicLoop::PeriodicLoop(std::int64_t period_ns) : period_ns_(period_ns) {}

void PeriodicLoop::run(const std::function<bool(const TickTiming&)>& tick) {
  running_.store(true);
  std::int64_t deadline = monotonic_ns() + period_ns_;
  TickTiming t;
  std::int64_t previous_end = monotonic_ns();
  while (running_.load(std::memory_order_relaxed)) {
    timespec ts{};
    ts.tv_sec = deadline / 1'000'000'000;
    ts.tv_nsec = deadline % 1'000'000'000;
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    }
    const std::int64_t wake = monotonic_ns();
    t.deadline_ns = deadline;
    t.wakeup_ns = wake;
    t.wakeup_latency_us = static_cast<double>(wake - deadline) * 1e-3;
    t.skipped = 0;
    stats_.wakeup.add(t.wakeup_latency_us);
    if (wake - deadline > period_ns_) {
      stats_.late_log[static_cast<std::size_t>(stats_.late_ticks % LoopStats::kLateLog)] =
          LateTick{deadline, wake, previous_end, sched_getcpu()};
      ++stats_.late_ticks;
      // Skip the deadlines that passed during the stall instead of bursting through them.
      t.skipped = (wake - deadline) / period_ns_;
      stats_.skipped += t.skipped;
      deadline += t.skipped * period_ns_;
    }
    const bool more = tick(t);
    const std::int64_t done = monotonic_ns();
    previous_end = done;
    stats_.compute.add(static_cast<double>(done - wake) * 1e-3);
    ++stats_.ticks;
    ++t.tick;
    deadline += period_ns_ + shift_ns_;
    shift_ns_ = 0;
    if (done > deadline) ++stats_.overruns;
    if (!more) break;
  }
  running_.store(false);
}

}  // namespace dexhand
