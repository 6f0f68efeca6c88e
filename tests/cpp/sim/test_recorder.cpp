// Recorder: rows land where appended, padding is NaN, names are unique.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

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

TEST(Recorder, StreamsEveryRowInChannelOrderWithNaNForMissingRows) {
  // Expected bytes built here: the header line, then per row a's 2 numbers and b's 1.
  Recorder r;
  const int a = r.add("a", {2});
  const int b = r.add("b", {});
  const std::string path = ::testing::TempDir() + "recorder_stream.bin";
  r.open_stream(path, "{\"k\": 1}");
  for (int k = 0; k < 3; ++k) {
    double* row = r.append(a);
    row[0] = k;
    row[1] = 10 + k;
    if (k != 1) *r.append(b) = 100 + k;
    r.stream_row(0);
    r.clear();
  }
  EXPECT_EQ(r.streamed_rows(), 3u);
  r.close_stream();
  std::FILE* f = std::fopen(path.c_str(), "rb");
  ASSERT_NE(f, nullptr);
  std::string bytes;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof(buf), f)) > 0;) bytes.append(buf, n);
  std::fclose(f);
  const std::string header =
      "DEXHAND-RECORDING-STREAM 2\n{\"fields\": {\"a\": [2], \"b\": []}, \"meta\": {\"k\": 1}}\n";
  ASSERT_EQ(bytes.substr(0, header.size()), header);
  ASSERT_EQ(bytes.size(), header.size() + 3 * 3 * sizeof(double));
  std::vector<double> v(9);
  std::memcpy(v.data(), bytes.data() + header.size(), 9 * sizeof(double));
  EXPECT_EQ(v[0], 0.0);
  EXPECT_EQ(v[1], 10.0);
  EXPECT_EQ(v[2], 100.0);
  EXPECT_TRUE(std::isnan(v[5]));  // b had no row at k = 1
  EXPECT_EQ(v[8], 102.0);
  EXPECT_THROW(r.open_stream("/nonexistent/dir/x.bin", ""), std::runtime_error);
}

}  // namespace
}  // namespace dexhand::sim
