// The operator's evdev mapping (deploy/config/operator.yaml).

#include <cstddef>
#include <cstdint>

#include "fuzz_support.hpp"
#include "teleop/master/hw/operator_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  teleop::fuzz::CheckConfigLoader(teleop::fuzz::AsText(data, size), [](auto text, auto name) {
    return teleop::master::hw::ParseOperatorInputConfig(text, name);
  });
  return 0;
}
