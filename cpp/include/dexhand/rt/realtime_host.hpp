#pragma once
/// \file
/// The host's real-time levers beyond the scheduler (PeriodicLoop's configure_realtime):
/// the CPU wake-up latency request (/dev/cpu_dma_latency, PM QoS) and CPU pinning. Each
/// says what it could not get, so the daemon can report it at start and in
/// CONTROLLER_STATS (realtime_missing, the bits below).

#include <cstdint>
#include <string>
#include <vector>

namespace dexhand {

/// Bits of CONTROLLER_STATS.realtime_missing: what the daemon asked for and did not get.
enum RealtimeMissing : std::int32_t {
  kMissingLoopFifo = 1 << 0,       ///< SCHED_FIFO for the loop
  kMissingMemoryLock = 1 << 1,     ///< mlockall(MCL_CURRENT | MCL_FUTURE)
  kMissingTimerSlack = 1 << 2,     ///< 1 us timer slack
  kMissingCpuLatency = 1 << 3,     ///< /dev/cpu_dma_latency held at the asked value
  kMissingLoopPinning = 1 << 4,    ///< the loop thread on its CPU
  kMissingIoPinning = 1 << 5,      ///< the I/O threads on theirs
  kMissingIoFifo = 1 << 6,         ///< SCHED_FIFO for the I/O threads
};

/// Holds a PM QoS CPU latency request while it lives: the kernel's cpuidle keeps every CPU
/// in idle states that wake within the asked time (0 us: polling idle only; on this VM's
/// haltpoll driver, no halt). Released when destroyed (the kernel drops it on close).
class CpuLatencyRequest {
 public:
  /// \param max_latency_us the latency to hold (>= 0); < 0 asks for nothing.
  explicit CpuLatencyRequest(int max_latency_us);
  ~CpuLatencyRequest();
  CpuLatencyRequest(const CpuLatencyRequest&) = delete;
  CpuLatencyRequest& operator=(const CpuLatencyRequest&) = delete;

  bool asked() const { return asked_; }
  bool held() const { return fd_ >= 0; }
  /// Why it is not held (empty if held or not asked).
  const std::string& error() const { return error_; }

 private:
  int fd_ = -1;
  bool asked_ = false;
  std::string error_;
};

/// The scheduler and memory levers one at a time (configure_realtime asks for all three).
/// Each returns empty when granted, else what failed and why ("SCHED_FIFO (Operation not
/// permitted)"), for the host to report at start.
/// SCHED_FIFO at \p priority (1-99) for the calling thread.
std::string request_fifo(int priority);
/// mlockall(MCL_CURRENT | MCL_FUTURE): the whole process, now and from now on.
std::string lock_memory();
/// A 1 us timer slack for the calling thread (the 50 us default is most of the median
/// wake-up latency here).
std::string request_timer_slack();

/// The CPUs this process may run on, lowest first ("0,1"); empty if unknown.
std::string allowed_cpus();
/// \p cpu if >= 0; for -1 the last allowed CPU (\p last = true) or the first one.
/// \return -1 if there is no such CPU.
int choose_cpu(int cpu, bool last);
/// Device interrupts taken so far per CPU, from the text of /proc/interrupts: the sum of
/// the numbered lines (the devices' IRQs; not LOC, RES, CAL...), indexed by CPU number
/// (CPUs missing from the header count 0). Empty if the text has no "CPUn" header.
std::vector<std::int64_t> device_interrupts_per_cpu(const std::string& proc_interrupts);
/// Of \p allowed, the CPU that took the fewest device interrupts (\p interrupts, from
/// device_interrupts_per_cpu), the highest-numbered on a tie (so, without counts, the last
/// allowed CPU). A real-time loop pinned there is not held up by the devices' interrupt
/// handlers and their softirqs (on this VM the block device's interrupts all go to CPU 1,
/// and a bare loop pinned there was late 2-4x as often as one on CPU 0: issue 19). Only a
/// prior: in issue 19's interleaved runs (bench_daemon --swap) bare loops on CPU 0 and CPU 1
/// were late 196 and 251 times over 12 minutes, but which CPU was worse flipped between
/// 2-minute runs (up to 3x either way), so no short probe at start predicts it.
/// \return -1 if \p allowed is empty.
int quietest_cpu(const std::vector<std::int64_t>& interrupts, const std::vector<int>& allowed);
/// The same, and first the CPU with the fewest real-time loops of other processes pinned
/// to it (\p loops_per_cpu, indexed by CPU, from realtime_loops_per_cpu): two daemons (a
/// soak's and a bench's) would otherwise both take the quietest CPU and, at the same FIFO
/// priority, wait for each other's ticks there while the other CPU is free of loops.
int quietest_cpu(const std::vector<std::int64_t>& interrupts, const std::vector<int>& allowed,
                 const std::vector<int>& loops_per_cpu);
/// Whether one thread, from the text of its /proc/PID/task/TID/stat and .../status, is a
/// real-time loop that holds a CPU: a user thread (not a kernel thread such as migration/N,
/// which every CPU has) at SCHED_FIFO or SCHED_RR at \p min_priority or above, allowed on
/// exactly one CPU (Cpus_allowed_list). \return that CPU, or -1.
int pinned_realtime_cpu(const std::string& stat, const std::string& status, int min_priority);
/// Per CPU (indexed by CPU number), the threads of other processes that pinned_realtime_cpu
/// finds at \p min_priority or above, read from /proc now (this process's own left out).
std::vector<int> realtime_loops_per_cpu(int min_priority);
/// The CPUs this process may use, lowest first.
std::vector<int> allowed_cpu_list();
/// The loop's CPU for "-1": quietest_cpu of /proc/interrupts over the allowed CPUs, the
/// CPUs without other processes' real-time loops at \p priority or above first.
int choose_loop_cpu(int priority);
/// The I/O threads' CPU for "-1": the first allowed CPU other than \p loop_cpu (the loop's
/// own when it is the only one). \return -1 if none.
int choose_io_cpu(int loop_cpu);
/// Pin the calling thread to \p cpu. \return empty on success, else why not.
std::string pin_this_thread(int cpu);

}  // namespace dexhand
