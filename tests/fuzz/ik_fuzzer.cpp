// `teleop-master kinematics ik`: JSON Lines requests {"pose":[6]} on the deployed platform.

#include <cstddef>
#include <cstdint>

#include "fuzz_support.hpp"
#include "teleop/master/kinematics_commands.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const teleop::master::PlatformConfig config =
      teleop::master::LoadPlatformConfig(TELEOP_FUZZ_PLATFORM_CONFIG);
  teleop::fuzz::CheckJsonLinesCommand(teleop::fuzz::AsText(data, size), [](auto& in, auto& out) {
    return teleop::master::RunInverseKinematicsCommand(config, in, out);
  });
  return 0;
}
