#pragma once
/// \file
/// PeriodicLoop: a fixed-rate loop on clock_nanosleep with absolute deadlines
/// (CLOCK_MONOTONIC), measuring each tick's wake-up latency and compute time.

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>

#include "dexhand/rt/latency_histogram.hpp"

namespace dexhand {

/// Monotonic time in nanoseconds.
std::int64_t monotonic_ns();

/// What a tick knows about its own timing.
struct TickTiming {
  std::int64_t tick = 0;          ///< tick number since start
  std::int64_t deadline_ns = 0;   ///< when it should have started (monotonic)
  std::int64_t wakeup_ns = 0;     ///< when it did start
  double wakeup_latency_us = 0;   ///< wakeup - deadline
  std::int64_t skipped = 0;       ///< deadlines skipped before this tick (a stall)
};

/// One late tick, for telling where its time went (issue 19): a tick that woke late
/// because its own previous tick ran past this deadline (previous_end_ns > deadline_ns),
/// or one whose sleep was woken late (the host: a stall of its vCPU, an interrupt).
struct LateTick {
  std::int64_t deadline_ns = 0;      ///< its (shifted) deadline (CLOCK_MONOTONIC)
  std::int64_t wakeup_ns = 0;        ///< when it started
  std::int64_t previous_end_ns = 0;  ///< when the tick before it returned (the sleep began)
  int cpu = -1;                      ///< the CPU it woke on
};

struct LoopStats {
  /// The most recent late ticks kept (a ring: late_log[i % kLateLog] for i < late_ticks).
  static constexpr int kLateLog = 256;
  std::int64_t ticks = 0;
  std::int64_t overruns = 0;     ///< ticks whose compute ran past the next deadline
  std::int64_t late_ticks = 0;   ///< ticks that woke more than one period late
  std::int64_t skipped = 0;      ///< deadlines skipped after stalls
  LatencyHistogram wakeup;       ///< wake-up latency (us)
  LatencyHistogram compute;      ///< callback time (us)
  std::array<LateTick, kLateLog> late_log{};  ///< the last kLateLog late ticks
};

/// Ask for real-time scheduling: SCHED_FIFO at \p priority, memory locked, and a
/// 1 us timer slack (the 50 us default is most of the median wake-up latency here).
/// \return a human-readable list of what could not be had (empty if all was granted).
std::string configure_realtime(int priority);

class PeriodicLoop {
 public:
  /// \param period_ns the tick period (1'000'000 for 1 kHz).
  explicit PeriodicLoop(std::int64_t period_ns);

  /// Run \p tick every period until stop() or until \p tick returns false. When a tick
  /// wakes more than one period late (the host stalled), the missed deadlines are
  /// skipped, not run in a burst, and counted.
  void run(const std::function<bool(const TickTiming&)>& tick);
  void stop() { running_.store(false); }
  /// Move every following deadline by \p ns (from the tick callback only): a loop that
  /// locks its phase to an input stream nudges it a few microseconds at a time. A tick
  /// is late (LoopStats::late_ticks) against its own shifted deadline.
  void shift_deadlines(std::int64_t ns) { shift_ns_ += ns; }

  /// Statistics; read from the loop thread, or after run() returned.
  const LoopStats& stats() const { return stats_; }
  std::int64_t period_ns() const { return period_ns_; }

 private:
  std::int64_t period_ns_;
  std::atomic<bool> running_{false};
  std::int64_t shift_ns_ = 0;  // asked by the tick, applied after it
  LoopStats stats_;
};

}  // namespace dexhand
