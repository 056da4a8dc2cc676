#pragma once
/// @file
/// Driver controls (master -> slave) and the emergency stop.

#include <cstdint>

#include "teleop/messages/bounded_string.hpp"
#include "teleop/messages/sample_header.hpp"

namespace teleop::messages {

enum class Gear : std::uint8_t { kPark, kReverse, kNeutral, kDrive };

/// The operator's controls. `header.key` is the vehicle id.
struct DriverControls {
  SampleHeader header;
  double throttle_fraction = 0.0;   ///< accelerator pedal, [0, 1]
  double brake_fraction = 0.0;      ///< brake pedal, [0, 1]
  double steering_angle_rad = 0.0;  ///< commanded road-wheel angle, positive left, |.| <= 1 rad
  Gear gear = Gear::kPark;
  bool enable = false;              ///< dead-man switch held
  bool emergency_stop = false;      ///< operator's emergency stop

  constexpr bool operator==(const DriverControls&) const noexcept = default;
};

/// The emergency stop on its own reliable, late-joiner-visible topic. `header.key` is the
/// vehicle id.
struct EmergencyStop {
  SampleHeader header;
  bool engaged = false;
  BoundedString<64> reason;

  constexpr bool operator==(const EmergencyStop&) const noexcept = default;
};

}  // namespace teleop::messages
