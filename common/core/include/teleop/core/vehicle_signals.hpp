#pragma once
/// @file
/// Values that the simulated vehicle (common/vehicle), the vehicle's CAN protocol
/// (common/can), the slave and the messages (common/messages) all speak of: the range
/// readings of the forward laser and the four ultrasonic sensors, the wheel speeds and the
/// drive's direction selector. One type each, so that no layer converts between twins.

#include <array>
#include <cstddef>
#include <cstdint>

namespace teleop {

/// One range measurement. When `valid` is false there was no echo (nothing in range, or the
/// sensor failed) and `range_m` is 0.
struct RangeReading {
  bool valid = false;
  double range_m = 0.0;

  constexpr bool operator==(const RangeReading&) const noexcept = default;
};

/// Index of each ultrasonic sensor in every array of ultrasonic values.
enum class Ultrasonic : std::size_t { kFrontLeft, kFrontRight, kRearLeft, kRearRight };
inline constexpr std::size_t kUltrasonicCount = 4;

/// All range readings of one moment: the laser faces forward, the ultrasonic sensors sit at
/// the bumpers' corners (indexed by Ultrasonic).
struct RangeReadings {
  RangeReading laser;
  std::array<RangeReading, kUltrasonicCount> ultrasonic{};

  constexpr bool operator==(const RangeReadings&) const noexcept = default;
};

/// Speeds of the four wheels' contact points at the rolling radius, positive forward (m/s).
struct WheelSpeeds {
  double front_left_mps = 0.0;
  double front_right_mps = 0.0;
  double rear_left_mps = 0.0;
  double rear_right_mps = 0.0;

  constexpr bool operator==(const WheelSpeeds&) const noexcept = default;
};

/// The direction selector of the traction motor controller; the values are the CAN signal's.
enum class DriveDirection : std::uint8_t { kNeutral = 0, kForward = 1, kReverse = 2 };

}  // namespace teleop
