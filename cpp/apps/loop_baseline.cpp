// dexhand-loop-baseline: a bare clock_nanosleep loop at a fixed rate (absolute deadlines,
// CLOCK_MONOTONIC, SCHED_FIFO + mlockall + 1 us timer slack when allowed, as the daemon),
// doing nothing: the host's own timing, the baseline scripts/bench_daemon.py compares the
// daemon's late ticks to. Prints one JSON line at the end.
#include <sched.h>
#include <sys/types.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <time.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace {
std::int64_t now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}
}  // namespace

int main(int argc, char** argv) {
  double rate = 1000.0, duration = 10.0;
  int prio = 80, cpu = -1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::printf("usage: dexhand-loop-baseline [--rate HZ] [--duration S] [--priority P] [--cpu N]\n"
                  "A bare clock_nanosleep loop; prints {ticks, late, wakeup percentiles} as JSON.\n");
      return 0;
    }
    if (i + 1 >= argc) {
      std::fprintf(stderr, "dexhand-loop-baseline: %s needs a value\n", a.c_str());
      return 2;
    }
    const double v = std::atof(argv[++i]);
    if (a == "--rate") rate = v;
    else if (a == "--duration") duration = v;
    else if (a == "--priority") prio = static_cast<int>(v);
    else if (a == "--cpu") cpu = static_cast<int>(v);
    else {
      std::fprintf(stderr, "dexhand-loop-baseline: unknown option %s\n", a.c_str());
      return 2;
    }
  }
  if (!(rate >= 10 && rate <= 10000 && duration > 0)) {
    std::fprintf(stderr, "dexhand-loop-baseline: need 10 <= rate <= 10000 and duration > 0\n");
    return 2;
  }
  std::string missing;
  if (prio > 0) {
    sched_param sp{};
    sp.sched_priority = prio;
    if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0) missing += "SCHED_FIFO ";
    if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) missing += "mlockall ";
  }
  prctl(PR_SET_TIMERSLACK, 1000UL, 0, 0, 0);
  if (cpu >= 0) {
    // On one CPU (the daemon's loop CPU): the same vCPU's stalls as the loop it is compared to.
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(cpu, &set);
    if (sched_setaffinity(0, sizeof(set), &set) != 0) missing += "pinning ";
  }
  const auto period = static_cast<std::int64_t>(1e9 / rate);
  const auto n = static_cast<std::size_t>(duration * rate);
  std::vector<double> lat;
  lat.reserve(n + 16);
  struct Late {
    std::int64_t deadline, wake, previous_end;
    int cpu;
  };
  std::vector<Late> late_log;
  late_log.reserve(4096);
  std::int64_t late = 0, skipped = 0, previous_end = now_ns();
  std::int64_t deadline = now_ns() + period;
  const std::int64_t end = deadline + static_cast<std::int64_t>(duration * 1e9);
  while (deadline < end) {
    timespec ts{deadline / 1'000'000'000, deadline % 1'000'000'000};
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) != 0) {
    }
    const std::int64_t w = now_ns();
    lat.push_back(static_cast<double>(w - deadline) * 1e-3);
    if (w - deadline > period) {
      if (late_log.size() < late_log.capacity()) late_log.push_back({deadline, w, previous_end, sched_getcpu()});
      ++late;
      const std::int64_t s = (w - deadline) / period;
      skipped += s;
      deadline += s * period;
    }
    deadline += period;
    previous_end = now_ns();
  }
  std::vector<double> sorted = lat;
  std::sort(sorted.begin(), sorted.end());
  auto pct = [&](double p) {
    if (sorted.empty()) return 0.0;
    return sorted[std::min(sorted.size() - 1, static_cast<std::size_t>(p * static_cast<double>(sorted.size())))];
  };
  std::printf("{\"ticks\": %zu, \"late\": %lld, \"skipped\": %lld, \"wakeup_p50_us\": %.1f, "
              "\"wakeup_p99_us\": %.1f, \"wakeup_p999_us\": %.1f, \"wakeup_max_us\": %.1f, "
              "\"missing\": \"%s\", \"late_log\": [",
              lat.size(), static_cast<long long>(late), static_cast<long long>(skipped), pct(0.5),
              pct(0.99), pct(0.999), sorted.empty() ? 0.0 : sorted.back(), missing.c_str());
  // [deadline ns, woke us after it, previous tick ended us after it, cpu] per late tick.
  for (std::size_t i = 0; i < late_log.size(); ++i) {
    const Late& l = late_log[i];
    std::printf("%s[%lld, %.0f, %.0f, %d]", i ? ", " : "", static_cast<long long>(l.deadline),
                static_cast<double>(l.wake - l.deadline) * 1e-3,
                static_cast<double>(l.previous_end - l.deadline) * 1e-3, l.cpu);
  }
  std::printf("]}\n");
  return 0;
}
