// The platform configuration (deploy/config/platform.yaml), through the common config reader.

#include <cstddef>
#include <cstdint>

#include "fuzz_support.hpp"
#include "teleop/master/platform_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  teleop::fuzz::CheckConfigLoader(teleop::fuzz::AsText(data, size), [](auto text, auto name) {
    return teleop::master::ParsePlatformConfig(text, name);
  });
  return 0;
}
