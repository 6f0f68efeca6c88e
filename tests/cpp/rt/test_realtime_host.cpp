// The loop's CPU choice: device interrupts per CPU read from /proc/interrupts text, and
// the quietest allowed CPU. The text below is this VM's /proc/interrupts (issue 19, cut to
// a few lines): the expected sums are those lines' numbered rows added by hand.
#include <gtest/gtest.h>

#include <sched.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "dexhand/rt/realtime_host.hpp"

namespace dexhand {
namespace {

const char* kTwoCpus =
    "           CPU0       CPU1       \n"
    " 24:          2          0  IO-APIC   5-edge      ACPI:Ged\n"
    " 32:       2738          0 PCI-MSIX-0000:00:01.0   4-edge      virtio0-reporting_vq\n"
    " 36:          0    1306514 PCI-MSIX-0000:00:02.0   1-edge      virtio1-req.0\n"
    " 39:      51174          0 PCI-MSIX-0000:00:03.0   2-edge      virtio2-output.0\n"
    " 42:          0      70686 PCI-MSIX-0000:00:04.0   2-edge      virtio3-tx\n"
    "NMI:          0          0   Non-maskable interrupts\n"
    "LOC:   23165251   36230830   Local timer interrupts\n"
    "RES:   13243464   11172938   Rescheduling interrupts\n"
    "ERR:          0\n";

TEST(RealtimeHost, DeviceInterruptsAreTheNumberedLinesOnly) {
  const std::vector<std::int64_t> n = device_interrupts_per_cpu(kTwoCpus);
  ASSERT_EQ(n.size(), 2u);
  EXPECT_EQ(n[0], 2 + 2738 + 51174);        // LOC and RES left out
  EXPECT_EQ(n[1], 1306514 + 70686);
}

TEST(RealtimeHost, ColumnsFollowTheHeaderNotThePosition) {
  // CPU 1 offline: the columns are CPU0 and CPU2.
  const std::vector<std::int64_t> n = device_interrupts_per_cpu(
      "   CPU0  CPU2\n"
      " 5:   10    3  IO-APIC x\n"
      " 7:    1    4  IO-APIC y\n");
  ASSERT_EQ(n.size(), 3u);
  EXPECT_EQ(n[0], 11);
  EXPECT_EQ(n[1], 0);
  EXPECT_EQ(n[2], 7);
}

TEST(RealtimeHost, NoHeaderNoCounts) {
  EXPECT_TRUE(device_interrupts_per_cpu("").empty());
  EXPECT_TRUE(device_interrupts_per_cpu("garbage here\n 1: 2 3\n").empty());
}

TEST(RealtimeHost, TheLoopGoesToTheQuietestAllowedCpu) {
  const std::vector<std::int64_t> n = device_interrupts_per_cpu(kTwoCpus);
  EXPECT_EQ(quietest_cpu(n, {0, 1}), 0);   // the block device's interrupts are on CPU 1
  EXPECT_EQ(quietest_cpu(n, {1}), 1);      // only what is allowed
  EXPECT_EQ(quietest_cpu({}, {0, 1, 2}), 2);  // no counts: the last, as before
  EXPECT_EQ(quietest_cpu({5, 5}, {0, 1}), 1);  // a tie: the last
  EXPECT_EQ(quietest_cpu(n, {}), -1);
}

TEST(RealtimeHost, ASecondDaemonTakesTheCpuWithoutALoop) {
  const std::vector<std::int64_t> n = device_interrupts_per_cpu(kTwoCpus);
  EXPECT_EQ(quietest_cpu(n, {0, 1}, {}), 0);        // no loops anywhere: the interrupts decide
  EXPECT_EQ(quietest_cpu(n, {0, 1}, {0, 0}), 0);
  EXPECT_EQ(quietest_cpu(n, {0, 1}, {1, 0}), 1);    // a soak's daemon on CPU 0: the bench's goes to 1
  EXPECT_EQ(quietest_cpu(n, {0, 1}, {1, 1}), 0);    // one on each: the interrupts again
  EXPECT_EQ(quietest_cpu(n, {0, 1}, {2, 1}), 1);
  EXPECT_EQ(quietest_cpu(n, {0}, {1, 0}), 0);       // only CPU 0 allowed: shared, not refused
  EXPECT_EQ(quietest_cpu(n, {}, {0, 0}), -1);
}

// Lines cut from this VM's /proc/self/task/TID/stat (proc(5): field 40 rt_priority, 41
// policy; a comm with spaces and a ')' in it) and status.
const std::string kStatHead = "4242 (dexhand (loop) x) S 1 4242 4242 0 -1 4194560 100 0 0 0 5 3 0 0 ";
const std::string kStatTail = " 0 0 0 0 0 0 0 0 0 0\n";
std::string stat_with(int priority, int policy, const std::string& head = kStatHead) {
  // fields 18-39 (priority .. processor), then rt_priority and policy
  std::string mid = "-81 0 3 0 1234 100000 500 18446744073709551615 1 1 0 0 0 0 0 0 0 0 0 0 17 1 ";
  return head + mid + std::to_string(priority) + " " + std::to_string(policy) + kStatTail;
}

TEST(RealtimeHost, APinnedFifoThreadIsAnotherLoop) {
  const std::string pinned1 = "Name:\tdexhand-daemon\nCpus_allowed:\t2\nCpus_allowed_list:\t1\nMems_allowed:\t1\n";
  const std::string both = "Cpus_allowed_list:\t0-1\n";
  EXPECT_EQ(pinned_realtime_cpu(stat_with(80, SCHED_FIFO), pinned1, 80), 1);
  EXPECT_EQ(pinned_realtime_cpu(stat_with(90, SCHED_RR), pinned1, 80), 1);
  EXPECT_EQ(pinned_realtime_cpu(stat_with(79, SCHED_FIFO), pinned1, 80), -1);  // below ours: we preempt it
  EXPECT_EQ(pinned_realtime_cpu(stat_with(0, SCHED_OTHER), pinned1, 1), -1);   // not real-time
  EXPECT_EQ(pinned_realtime_cpu(stat_with(80, SCHED_FIFO), both, 80), -1);     // free to move: holds no CPU
  EXPECT_EQ(pinned_realtime_cpu(stat_with(80, SCHED_FIFO), "Cpus_allowed_list:\t3,5\n", 80), -1);
  EXPECT_EQ(pinned_realtime_cpu("garbage", pinned1, 80), -1);
  // migration/1 as this VM shows it: a kernel thread (flags 69238848 = 0x4208040 has PF_KTHREAD
  // 0x200000), FIFO 99 on CPU 1
  const std::string kthread = "23 (migration/1) S 2 0 0 0 -1 69238848 0 0 0 0 0 4 0 0 ";
  EXPECT_EQ(pinned_realtime_cpu(stat_with(99, SCHED_FIFO, kthread), pinned1, 80), -1);
  EXPECT_EQ(pinned_realtime_cpu(stat_with(80, SCHED_FIFO), "", 80), -1);
}

// A real process: a child pinned at FIFO 80 (where the host grants it) is found in /proc.
TEST(RealtimeHost, ALiveFifoChildIsCountedOnItsCpu) {
  const std::vector<int> allowed = allowed_cpu_list();
  ASSERT_FALSE(allowed.empty());
  const int cpu = allowed.back();
  int ready[2];
  ASSERT_EQ(pipe(ready), 0);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    char ok = pin_this_thread(cpu).empty() && request_fifo(80).empty() ? 'y' : 'n';
    (void)!write(ready[1], &ok, 1);
    for (;;) pause();
  }
  char ok = 'n';
  ASSERT_EQ(read(ready[0], &ok, 1), 1);
  auto text = [&](const char* what) {
    std::ifstream f("/proc/" + std::to_string(child) + "/task/" + std::to_string(child) + "/" + what);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
  };
  const int found = pinned_realtime_cpu(text("stat"), text("status"), 80);
  const int above = pinned_realtime_cpu(text("stat"), text("status"), 81);
  const std::vector<int> loops = realtime_loops_per_cpu(80);
  kill(child, SIGKILL);
  waitpid(child, nullptr, 0);
  close(ready[0]);
  close(ready[1]);
  if (ok != 'y') GTEST_SKIP() << "no SCHED_FIFO 80 or pinning for the child here";
  EXPECT_EQ(found, cpu);
  EXPECT_EQ(above, -1);
  ASSERT_GT(loops.size(), static_cast<std::size_t>(cpu));
  EXPECT_GE(loops[static_cast<std::size_t>(cpu)], 1);
}

TEST(RealtimeHost, TheIoThreadsGoElsewhere) {
  const std::vector<int> allowed = allowed_cpu_list();
  ASSERT_FALSE(allowed.empty());
  const int loop = allowed.front();
  const int io = choose_io_cpu(loop);
  if (allowed.size() > 1) {
    EXPECT_NE(io, loop);
  } else {
    EXPECT_EQ(io, loop);
  }
  // The live choice is one of the allowed CPUs.
  const int c = choose_loop_cpu(80);
  EXPECT_NE(std::find(allowed.begin(), allowed.end(), c), allowed.end());
}

}  // namespace
}  // namespace dexhand
