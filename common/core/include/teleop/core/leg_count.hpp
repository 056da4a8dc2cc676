#pragma once
/// @file
/// The number of legs of the six-legged parallel mechanisms (the Stewart platform and the
/// measurement hexapod of potentiometers): one constant for the kinematics, the platform's
/// hardware and the PlatformState message.

namespace teleop {

/// Legs 1..6 at index 0..5. An `int` because the kinematics index Eigen vectors (signed).
inline constexpr int kLegCount = 6;

}  // namespace teleop
