// `teleop-master kinematics dynamics`: JSON Lines requests
// {"pose":[6],"twist":[6],"accel":[6],"wrench":[6]} on the deployed platform.

#include <cstddef>
#include <cstdint>

#include "teleop/master/dynamics_command.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const teleop::master::PlatformConfig config =
      teleop::master::LoadPlatformConfig(TELEOP_FUZZ_PLATFORM_CONFIG);
  teleop::fuzz::CheckJsonLinesCommand(teleop::fuzz::AsText(data, size), [](auto& in, auto& out) {
    return teleop::master::RunDynamicsCommand(config, in, out);
  });
  return 0;
}
