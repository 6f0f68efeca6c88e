#include "dexhand/rt/realtime_host.hpp"

#include <fcntl.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <dirent.h>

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

int quietest_cpu(const std::vector<std::int64_t>& interrupts, const std::vector<int>& allowed,
                 const std::vector<int>& loops_per_cpu) {
  auto loops = [&](int c) {
    return c >= 0 && static_cast<std::size_t>(c) < loops_per_cpu.size() ? loops_per_cpu[static_cast<std::size_t>(c)] : 0;
  };
  int fewest = -1;
  for (const int c : allowed) fewest = fewest < 0 ? loops(c) : std::min(fewest, loops(c));
  std::vector<int> free;
  for (const int c : allowed) {
    if (loops(c) == fewest) free.push_back(c);
  }
  return quietest_cpu(interrupts, free);
}

namespace {
/// "0-2,5" -> {0, 1, 2, 5}; empty on anything else.
std::vector<int> parse_cpu_list(const std::string& text) {
  std::vector<int> out;
  std::istringstream in(text);
  std::string part;
  while (std::getline(in, part, ',')) {
    int a = 0, b = 0;
    char dash = 0;
    std::istringstream p(part);
    if (!(p >> a)) return {};
    b = a;
    if (p >> dash) {
      if (dash != '-' || !(p >> b) || b < a) return {};
    }
    for (int c = a; c <= b; ++c) out.push_back(c);
  }
  return out;
}

std::string read_text(const std::string& path) {
  std::ifstream f(path);
  std::stringstream text;
  text << f.rdbuf();
  return text.str();
}
}  // namespace

int pinned_realtime_cpu(const std::string& stat, const std::string& status, int min_priority) {
  // stat: "pid (comm) state ..." with comm free text: fields counted after the last ')';
  // field 40 is rt_priority, 41 policy (proc(5)), i.e. the 38th and 39th after it.
  const std::size_t close = stat.rfind(')');
  if (close == std::string::npos) return -1;
  std::istringstream in(stat.substr(close + 1));
  std::vector<std::string> f;
  for (std::string w; in >> w;) f.push_back(w);
  if (f.size() < 39) return -1;
  // Kernel threads (PF_KTHREAD in field 9, flags): the per-CPU ones (migration/N at FIFO 99)
  // sit on every CPU alike and are not another process's loop.
  constexpr unsigned long kPfKthread = 0x00200000UL;
  if (std::strtoul(f[6].c_str(), nullptr, 10) & kPfKthread) return -1;
  const int priority = std::atoi(f[37].c_str()), policy = std::atoi(f[38].c_str());
  if ((policy != SCHED_FIFO && policy != SCHED_RR) || priority < min_priority) return -1;
  const std::string key = "Cpus_allowed_list:";
  const std::size_t at = status.find(key);
  if (at == std::string::npos) return -1;
  const std::size_t end = status.find('\n', at);
  std::string list = status.substr(at + key.size(), end == std::string::npos ? std::string::npos : end - at - key.size());
  list.erase(std::remove_if(list.begin(), list.end(), [](unsigned char ch) { return std::isspace(ch); }), list.end());
  const std::vector<int> cpus = parse_cpu_list(list);
  return cpus.size() == 1 ? cpus.front() : -1;
}

std::vector<int> realtime_loops_per_cpu(int min_priority) {
  std::vector<int> out;
  const std::string self = std::to_string(getpid());
  DIR* proc = opendir("/proc");
  if (proc == nullptr) return out;
  while (const dirent* p = readdir(proc)) {
    const std::string pid = p->d_name;
    if (pid.empty() || !std::all_of(pid.begin(), pid.end(), [](unsigned char ch) { return std::isdigit(ch); }) ||
        pid == self) {
      continue;
    }
    const std::string tasks = "/proc/" + pid + "/task";
    DIR* t = opendir(tasks.c_str());
    if (t == nullptr) continue;  // gone meanwhile
    while (const dirent* e = readdir(t)) {
      if (e->d_name[0] == '.') continue;
      const std::string dir = tasks + "/" + e->d_name;
      const int c = pinned_realtime_cpu(read_text(dir + "/stat"), read_text(dir + "/status"), min_priority);
      if (c < 0) continue;
      if (static_cast<std::size_t>(c) >= out.size()) out.resize(static_cast<std::size_t>(c) + 1, 0);
      ++out[static_cast<std::size_t>(c)];
    }
    closedir(t);
  }
  closedir(proc);
  return out;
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

int choose_loop_cpu(int priority) {
  return quietest_cpu(device_interrupts_per_cpu(read_text("/proc/interrupts")), allowed_cpu_list(),
                      realtime_loops_per_cpu(priority));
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
