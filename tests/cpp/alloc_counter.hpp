#pragma once
// The tests' name for the allocation counter of cpp/include/dexhand/rt/allocation_counter.hpp
// (one header for the tests and the daemon; include it in exactly ONE translation unit):
//
//   dexhand::testing::AllocationCounter counter;
//   ... code under test ...
//   EXPECT_EQ(counter.count(), 0);
#include "dexhand/rt/allocation_counter.hpp"

namespace dexhand::testing {
using AllocationCounter = dexhand::ProcessAllocationCounter;
}  // namespace dexhand::testing
