// Recorder: rows land where appended, padding is NaN, names are unique.
#include <cmath>

#include <gtest/gtest.h>

#include "dexhand/sim/recorder.hpp"

namespace dexhand::sim {
namespace {

TEST(Recorder, KeepsRowsInOrderAndPadsWithNaN) {
  Recorder r;
  r.reserve(10);
  const int a = r.add("a", {2, 3});
  const int b = r.add("b", {});
  EXPECT_EQ(r.channel(a).width, 6);
  EXPECT_EQ(r.find("b"), b);
  EXPECT_EQ(r.find("c"), -1);
  for (int k = 0; k < 3; ++k) {
    double* row = r.append(a);
    for (int i = 0; i < 6; ++i) row[i] = 10 * k + i;
  }
  r.pad(b, 2);
  *r.append(b) = 7.0;
  EXPECT_EQ(r.channel(a).rows(), 3u);
  EXPECT_EQ(r.channel(a).data[2 * 6 + 4], 24.0);
  EXPECT_TRUE(std::isnan(r.channel(b).data[1]));
  EXPECT_EQ(r.channel(b).data[2], 7.0);
  r.row(a, 1)[0] = -1.0;
  EXPECT_EQ(r.channel(a).data[6], -1.0);
  EXPECT_THROW(r.add("a", {1}), std::invalid_argument);
}

TEST(Recorder, ClearDropsTheRowsAndKeepsTheMemory) {
  // A long run drains its rows in chunks: after clear() the same memory is reused (the
  // buffer's address is unchanged), so the recording is bounded and never reallocates.
  Recorder r;
  const int a = r.add("a", {4});
  r.reserve(100);
  for (int k = 0; k < 100; ++k) r.append(a)[0] = k;
  const double* before = r.channel(a).data.data();
  r.clear();
  EXPECT_EQ(r.channel(a).rows(), 0u);
  for (int chunk = 0; chunk < 50; ++chunk) {
    for (int k = 0; k < 100; ++k) r.append(a)[0] = k;
    EXPECT_EQ(r.channel(a).data.data(), before);
    EXPECT_EQ(r.channel(a).rows(), 100u);
    r.clear();
  }
}

}  // namespace
}  // namespace dexhand::sim
