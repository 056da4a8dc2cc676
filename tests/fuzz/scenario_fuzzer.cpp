// Scenario files (deploy/scenarios/*.yaml): world, road, timeline.

#include <cstddef>
#include <cstdint>

#include "fuzz_support.hpp"
#include "teleop/vehicle/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  teleop::fuzz::CheckConfigLoader(teleop::fuzz::AsText(data, size), [](auto text, auto name) {
    return teleop::vehicle::ParseScenario(text, name);
  });
  return 0;
}
