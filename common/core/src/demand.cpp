#include "teleop/core/demand.hpp"

#include <cstdio>
#include <cstdlib>

namespace teleop::internal {

void DemandFailed(const char* condition, const char* message, const char* file,
                  int line) noexcept {
  std::fprintf(stderr, "teleop: internal error at %s:%d: demand '%s' failed: %s\n", file, line,
               condition, message);
  std::fflush(stderr);
  std::abort();
}

}  // namespace teleop::internal
