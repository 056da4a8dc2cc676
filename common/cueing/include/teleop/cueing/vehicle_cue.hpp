#pragma once
/// @file
/// The motion a cue source hands to the washout: what an IMU on the vehicle would read.
///
/// Frame V: the vehicle body, x forward, y left, z up (the same frame as the vehicle-state
/// message). Specific force is what an accelerometer reads, f = a - g with g pointing down:
/// a vehicle at rest on level ground reads f_V = (0, 0, +9.80665) m/s^2; accelerating forward
/// gives f_x > 0; turning left gives f_y > 0 (centripetal acceleration to the left).
/// Angular rate is the body rate in V (roll rate about x, pitch rate about y, yaw rate about
/// z; pitch rate positive = nose going down, yaw rate positive = turning left).

#include <Eigen/Core>

namespace teleop::cueing {

struct VehicleCue {
  Eigen::Vector3d specific_force_V_mps2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular_rate_V_radps = Eigen::Vector3d::Zero();
};

/// True when every component is finite. Real-time safe.
[[nodiscard]] inline bool IsFinite(const VehicleCue& cue) noexcept {
  return cue.specific_force_V_mps2.allFinite() && cue.angular_rate_V_radps.allFinite();
}

}  // namespace teleop::cueing
