#pragma once
/// \file
/// WakeupSignal: a futex-backed event counter. One thread notify()s after it put
/// something into a lock-free box; another waits for it with an absolute deadline
/// (CLOCK_MONOTONIC). No lock is taken: the waiter sleeps in the kernel only while the
/// counter still holds the value it saw, so no notification is lost.

#include <atomic>
#include <cstdint>

namespace dexhand {

class WakeupSignal {
 public:
  /// The counter now; pass it to wait_until() to wait for the next notify().
  std::uint32_t value() const noexcept { return word_.load(std::memory_order_acquire); }

  /// Bump the counter and wake a waiter.
  /// @note Real-time safe: no allocation, no locks, no I/O (one futex syscall, none when
  /// nobody waits).
  void notify() noexcept;

  /// Sleep until the counter differs from \p seen or until \p deadline_ns (monotonic).
  /// \return true if it changed (false on timeout).
  /// @note Real-time safe: no allocation, no locks, no I/O (a bounded futex wait).
  bool wait_until(std::uint32_t seen, std::int64_t deadline_ns) noexcept;

 private:
  std::atomic<std::uint32_t> word_{0};
  std::atomic<int> waiters_{0};
};

}  // namespace dexhand
