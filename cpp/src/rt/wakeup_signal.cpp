#include "dexhand/rt/wakeup_signal.hpp"

#include <linux/futex.h>
#include <sys/syscall.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <climits>

namespace dexhand {

static_assert(sizeof(std::atomic<std::uint32_t>) == sizeof(std::uint32_t),
              "futex needs a plain 32-bit word");

void WakeupSignal::notify() noexcept {
  // seq_cst on both sides (here: word then waiters; in wait_until: waiters then word):
  // either the waiter sees the new word or this sees the waiter, so no wake-up is lost,
  // and with nobody waiting there is no syscall.
  word_.fetch_add(1, std::memory_order_seq_cst);
  if (waiters_.load(std::memory_order_seq_cst) == 0) return;
  syscall(SYS_futex, reinterpret_cast<std::uint32_t*>(&word_), FUTEX_WAKE_PRIVATE, INT_MAX,
          nullptr, nullptr, 0);
}

bool WakeupSignal::wait_until(std::uint32_t seen, std::int64_t deadline_ns) noexcept {
  timespec ts{};
  ts.tv_sec = deadline_ns / 1'000'000'000;
  ts.tv_nsec = deadline_ns % 1'000'000'000;
  waiters_.fetch_add(1, std::memory_order_seq_cst);
  bool changed = true;
  while (word_.load(std::memory_order_seq_cst) == seen) {
    // FUTEX_WAIT_BITSET takes an absolute CLOCK_MONOTONIC deadline.
    const long r = syscall(SYS_futex, reinterpret_cast<std::uint32_t*>(&word_),
                           FUTEX_WAIT_BITSET_PRIVATE, seen, &ts, nullptr, FUTEX_BITSET_MATCH_ANY);
    if (r == -1 && errno == ETIMEDOUT) {
      changed = word_.load(std::memory_order_acquire) != seen;
      break;
    }
  }
  waiters_.fetch_sub(1, std::memory_order_seq_cst);
  return changed;
}

}  // namespace dexhand
