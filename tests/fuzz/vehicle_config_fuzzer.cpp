// The simulated vehicle's configuration (deploy/config/vehicle.yaml).

#include <cstddef>
#include <cstdint>

#include "fuzz_support.hpp"
#include "teleop/vehicle/vehicle_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  teleop::fuzz::CheckConfigLoader(teleop::fuzz::AsText(data, size), [](auto text, auto name) {
    return teleop::vehicle::ParseVehicleConfig(text, name);
  });
  return 0;
}
