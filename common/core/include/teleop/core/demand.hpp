#pragma once
/// @file
/// TELEOP_DEMAND: the first error tier. A violated demand is a bug in teleop, never bad input:
/// it prints the condition, the message and the place, then aborts.

namespace teleop::internal {
[[noreturn]] void DemandFailed(const char* condition, const char* message, const char* file,
                               int line) noexcept;
}  // namespace teleop::internal

/// Aborts with a message when `condition` is false. Active in every build type.
#define TELEOP_DEMAND(condition, message)                                          \
  do {                                                                             \
    if (!(condition)) [[unlikely]] {                                               \
      ::teleop::internal::DemandFailed(#condition, (message), __FILE__, __LINE__); \
    }                                                                              \
  } while (false)
