#pragma once
/// @file
/// Geometry of a six-legged parallel mechanism (a Stewart platform, or the measurement hexapod
/// of six potentiometers) and the pose convention shared by every piece of teleop.
///
/// Frames: base frame A (origin at the centre of the base joint circle, z up, x forward) and
/// platform frame B (origin at the centre of the platform joint circle). Units: m and rad.

#include <array>

#include <Eigen/Core>

#include "teleop/core/leg_count.hpp"

namespace teleop::kinematics {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

/// Pose of B in A as `[x, y, z, roll, pitch, yaw]` (m, rad), with
/// `R_AB = Rz(yaw) * Ry(pitch) * Rx(roll)` (the thesis' ZYX convention).
using PoseVector = Vector6d;

/// Six leg lengths (m), pin to pin, leg 1..6 at index 0..5.
using LegLengths = Vector6d;

/// The joint layout and length limits of one hexapod. Plain data; validated by the config
/// loader, trusted here.
struct Hexapod {
  /// Base joint centres A_i, expressed in A (m).
  std::array<Eigen::Vector3d, kLegCount> p_AoAi_A;
  /// Platform joint centres B_i, expressed in B (m).
  std::array<Eigen::Vector3d, kLegCount> p_BoBi_B;
  /// Shortest and longest pin-to-pin length the legs can take (m).
  double min_length_m = 0.0;
  double max_length_m = 0.0;
};

/// A hexapod whose joints lie on two circles in the z = 0 planes of A and B.
/// Angles are measured from +x, counter-clockwise seen from above (rad).
/// Real-time safe (no allocation).
[[nodiscard]] Hexapod MakeCircularHexapod(double base_radius_m,
                                          const std::array<double, kLegCount>& base_angles_rad,
                                          double platform_radius_m,
                                          const std::array<double, kLegCount>& platform_angles_rad,
                                          double min_length_m, double max_length_m) noexcept;

/// R_AB for a pose: Rz(yaw) * Ry(pitch) * Rx(roll). Real-time safe.
[[nodiscard]] Eigen::Matrix3d RotationAB(const PoseVector& X_AB) noexcept;

}  // namespace teleop::kinematics
