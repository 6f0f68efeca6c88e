#include "dexhand/rt/realtime_host.hpp"

#include <fcntl.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

namespace dexhand {

CpuLatencyRequest::CpuLatencyRequest(int max_latency_us) {
  if (max_latency_us < 0) return;
  asked_ = true;
  fd_ = open("/dev/cpu_dma_latency", O_WRONLY | O_CLOEXEC);
  if (fd_ < 0) {
    error_ = std::string("/dev/cpu_dma_latency: ") + std::strerror(errno);
    return;
  }
  // The value is a binary s32 in microseconds; the request lasts while the file is open.
  const std::int32_t v = max_latency_us;
  if (write(fd_, &v, sizeof(v)) != static_cast<ssize_t>(sizeof(v))) {
    error_ = std::string("/dev/cpu_dma_latency write: ") + std::strerror(errno);
    close(fd_);
    fd_ = -1;
  }
}

CpuLatencyRequest::~CpuLatencyRequest() {
  if (fd_ >= 0) close(fd_);
}

std::string request_fifo(int priority) {
  sched_param sp{};
  sp.sched_priority = priority;
  if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0) return std::string("SCHED_FIFO (") + std::strerror(errno) + ")";
  return "";
}

std::string lock_memory() {
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) return std::string("mlockall (") + std::strerror(errno) + ")";
  return "";
}

std::string request_timer_slack() {
  if (prctl(PR_SET_TIMERSLACK, 1000UL, 0, 0, 0) != 0) {
    return std::string("timer slack (") + std::strerror(errno) + ")";
  }
  return "";
}

namespace {
bool allowed(int cpu, const cpu_set_t& set) { return cpu >= 0 && cpu < CPU_SETSIZE && CPU_ISSET(cpu, &set); }
}  // namespace

std::string allowed_cpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof(set), &set) != 0) return "";
  std::string out;
  for (int c = 0; c < CPU_SETSIZE; ++c) {
    if (CPU_ISSET(c, &set)) out += (out.empty() ? "" : ",") + std::to_string(c);
  }
  return out;
}

int choose_cpu(int cpu, bool last) {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof(set), &set) != 0) return -1;
  if (cpu >= 0) return allowed(cpu, set) ? cpu : -1;
  int found = -1;
  for (int c = 0; c < CPU_SETSIZE; ++c) {
    if (!CPU_ISSET(c, &set)) continue;
    found = c;
    if (!last) break;
  }
  return found;
}

std::vector<std::int64_t> device_interrupts_per_cpu(const std::string& proc_interrupts) {
  std::istringstream in(proc_interrupts);
  std::string line;
  if (!std::getline(in, line)) return {};
  std::vector<int> columns;  // the CPU number of each count column
  {
    std::istringstream header(line);
    std::string word;
    while (header >> word) {
      if (word.size() < 4 || word.compare(0, 3, "CPU") != 0 ||
          !std::all_of(word.begin() + 3, word.end(), [](unsigned char ch) { return std::isdigit(ch); })) {
        return {};
      }
      columns.push_back(std::atoi(word.c_str() + 3));
    }
  }
  if (columns.empty()) return {};
  std::vector<std::int64_t> out(static_cast<std::size_t>(*std::max_element(columns.begin(), columns.end())) + 1, 0);
  while (std::getline(in, line)) {
    std::istringstream l(line);
    std::string label;
    if (!(l >> label) || label.size() < 2 || label.back() != ':' ||
        !std::all_of(label.begin(), label.end() - 1, [](unsigned char ch) { return std::isdigit(ch); })) {
      continue;  // LOC, RES, CAL, ...: the kernel's own, on every CPU
    }
    for (const int c : columns) {
      long long v = 0;
      if (!(l >> v)) break;
      out[static_cast<std::size_t>(c)] += v;
    }
  }
  return out;
}

int quietest_cpu(const std::vector<std::int64_t>& interrupts, const std::vector<int>& allowed) {
  int best = -1;
  std::int64_t fewest = 0;
  for (const int c : allowed) {
    const std::int64_t n = c >= 0 && static_cast<std::size_t>(c) < interrupts.size()
                               ? interrupts[static_cast<std::size_t>(c)] : 0;
    if (best < 0 || n <= fewest) {
      best = c;
      fewest = n;
    }
  }
  return best;
}

std::vector<int> allowed_cpu_list() {
  std::vector<int> out;
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof(set), &set) != 0) return out;
  for (int c = 0; c < CPU_SETSIZE; ++c) {
    if (CPU_ISSET(c, &set)) out.push_back(c);
  }
  return out;
}

int choose_loop_cpu() {
  std::ifstream f("/proc/interrupts");
  std::stringstream text;
  text << f.rdbuf();
  return quietest_cpu(device_interrupts_per_cpu(text.str()), allowed_cpu_list());
}

int choose_io_cpu(int loop_cpu) {
  const std::vector<int> allowed = allowed_cpu_list();
  for (const int c : allowed) {
    if (c != loop_cpu) return c;
  }
  return allowed.empty() ? -1 : allowed.front();
}

std::string pin_this_thread(int cpu) {
  if (cpu < 0 || cpu >= CPU_SETSIZE) return "no such CPU";
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  const int err = pthread_setaffinity_np(pthread_self(), sizeof(set), &set);
  return err == 0 ? std::string() : std::string(std::strerror(err));
}

}  // namespace dexhand
