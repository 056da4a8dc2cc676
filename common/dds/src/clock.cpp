#include "teleop/dds/clock.hpp"

#include <ctime>

namespace teleop::dds {

std::uint64_t RealtimeNowNs() noexcept {
  timespec now{};
  clock_gettime(CLOCK_REALTIME, &now);
  return static_cast<std::uint64_t>(now.tv_sec) * 1'000'000'000ULL +
         static_cast<std::uint64_t>(now.tv_nsec);
}

}  // namespace teleop::dds
