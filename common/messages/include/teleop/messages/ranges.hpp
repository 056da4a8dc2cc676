#pragma once
/// @file
/// Range sensors (slave -> master): a forward laser and four ultrasonic sensors.

#include <array>

#include "teleop/core/vehicle_signals.hpp"
#include "teleop/messages/sample_header.hpp"

namespace teleop::messages {

/// `header.key` is the vehicle id. A range whose `_valid` flag is false carries no meaning.
/// The ultrasonic arrays are indexed by teleop::Ultrasonic.
struct Ranges {
  SampleHeader header;
  double laser_range_m = 0.0;
  bool laser_valid = false;
  std::array<double, kUltrasonicCount> ultrasonic_range_m{};
  std::array<bool, kUltrasonicCount> ultrasonic_valid{};

  constexpr bool operator==(const Ranges&) const noexcept = default;
};

}  // namespace teleop::messages
