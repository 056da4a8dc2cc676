#pragma once
// Counting allocations, for tests and benchmarks that prove a loop allocates nothing (Drake's
// LimitMalloc, in miniature). Linking teleop::test_allocation_counter replaces the global
// operator new and delete of the whole executable with counting ones.

namespace teleop::testing {

/// Calls of any global operator new in this process so far. Thread-safe.
[[nodiscard]] long AllocationCount() noexcept;

}  // namespace teleop::testing
