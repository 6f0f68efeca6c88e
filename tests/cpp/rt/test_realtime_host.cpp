// The loop's CPU choice: device interrupts per CPU read from /proc/interrupts text, and
// the quietest allowed CPU. The text below is this VM's /proc/interrupts (issue 19, cut to
// a few lines): the expected sums are those lines' numbered rows added by hand.
#include <gtest/gtest.h>

#include <algorithm>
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
  const int c = choose_loop_cpu();
  EXPECT_NE(std::find(allowed.begin(), allowed.end(), c), allowed.end());
}

}  // namespace
}  // namespace dexhand
