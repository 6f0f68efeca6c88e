// The allocation counter of rt/allocation_counter.hpp is live in this build, the normal one
// (malloc and operator new replaced) and the ASan one (scripts/test --sanitize: a malloc
// hook installed in ASan's allocator before main), and counts what it should: every other
// allocation test's 0 is a real 0 only if this one passes.
#include <gtest/gtest.h>

#include <cstdlib>
#include <memory>
#include <thread>
#include <vector>

#include "alloc_counter.hpp"

namespace {

TEST(AllocationCounter, IsLiveInThisBuild) { ASSERT_TRUE(dexhand::allocation_counting_active()); }

TEST(AllocationCounter, CountsEachKindOfAllocationOnce) {
  {
    dexhand::testing::AllocationCounter counter;
    void* volatile p = std::malloc(24);
    std::free(p);
    EXPECT_EQ(counter.count(), 1) << "malloc";
  }
  {
    dexhand::testing::AllocationCounter counter;
    auto q = std::make_unique<double>(1.0);  // operator new
    EXPECT_EQ(counter.count(), 1) << "operator new";
  }
  {
    dexhand::testing::AllocationCounter counter;
    std::vector<int> v;
    v.reserve(100);  // one block
    for (int i = 0; i < 100; ++i) v.push_back(i);  // within it: nothing more
    EXPECT_EQ(counter.count(), 1) << "vector";
  }
  {
    dexhand::testing::AllocationCounter counter;
    int sum = 0;
    for (int i = 0; i < 1000; ++i) sum += i;  // no allocation
    EXPECT_EQ(sum, 499500);
    EXPECT_EQ(counter.count(), 0);
  }
}

TEST(AllocationCounter, AThreadScopeCountsOnlyItsThread) {
  const long before = dexhand::counted_allocations();
  std::thread other;
  {
    dexhand::ThreadAllocationScope scope;
    auto mine = std::make_unique<int>(1);
    EXPECT_EQ(dexhand::counted_allocations(), before + 1);
  }
  const long after_mine = dexhand::counted_allocations();
  other = std::thread([] {
    auto theirs = std::make_unique<int>(2);  // no scope in this thread, no process counter
    (void)theirs;
  });
  other.join();
  EXPECT_EQ(dexhand::counted_allocations(), after_mine);
}

}  // namespace
