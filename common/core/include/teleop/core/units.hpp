#pragma once
/// @file
/// Unit conversions for the edges (CLI, config files); everything inside is SI.

#include <numbers>

namespace teleop {

/// Standard gravity (m/s^2), along -z of the base frame.
inline constexpr double kStandardGravity_mps2 = 9.80665;

[[nodiscard]] constexpr double DegToRad(double degrees) noexcept {
  return degrees * (std::numbers::pi / 180.0);
}
[[nodiscard]] constexpr double RadToDeg(double radians) noexcept {
  return radians * (180.0 / std::numbers::pi);
}

}  // namespace teleop
