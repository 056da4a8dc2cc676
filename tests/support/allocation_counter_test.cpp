// The allocation counter counts every global operator new, so that the no-allocation tests
// that link it cannot pass for nothing.

#include "allocation_counter.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <new>
#include <vector>

namespace teleop::testing {
namespace {

TEST(AllocationCounter, CountsEachOperatorNewOnce) {
  const long before = AllocationCount();
  std::vector<double> buffer(100, 1.0);  // one allocation
  EXPECT_EQ(AllocationCount() - before, 1);
  auto one = std::make_unique<int>(7);    // operator new
  auto many = std::make_unique<int[]>(9);  // operator new[]
  EXPECT_EQ(AllocationCount() - before, 3);
  int* quiet = new (std::nothrow) int{5};  // the nothrow form
  EXPECT_EQ(AllocationCount() - before, 4);
  delete quiet;
  EXPECT_EQ(buffer[99] + *one + many[8], 8.0);
}

TEST(AllocationCounter, CountsNothingWithoutAnAllocation) {
  std::vector<double> buffer;
  buffer.reserve(16);
  const long before = AllocationCount();
  for (int i = 0; i < 16; ++i) buffer.push_back(i);  // within the reserve
  EXPECT_EQ(AllocationCount() - before, 0);
  EXPECT_EQ(buffer.size(), 16U);
}

}  // namespace
}  // namespace teleop::testing
