#pragma once
/// @file
/// Roll and pitch of the vehicle body V in the local level frame (ZYX Euler angles, the
/// VehicleState's convention: roll positive left side up, pitch positive nose down) from the
/// IMU's CAN frames and the wheel-speed estimate of the vehicle's speed.
///
/// A complementary filter: the gyro's body rates, turned into Euler rates, carry the fast
/// motion (a bump's pitch and roll); the direction of gravity in the accelerometer's specific
/// force, once the vehicle's own acceleration is taken out of it, pulls the estimate back to
/// level with the time constant `levelling_time_constant_s`, so that the gyro's bias does not
/// drift it (a bias b leaves an error of about b times the time constant). The acceleration
/// taken out is the one the slave can measure: along x the rate of change of the speed, across
/// the speed times the yaw rate; pitch is levelled through its tangent, in which that
/// acceleration is a plain sum. What remains (the yaw motion's lever-arm terms at the IMU's
/// mount, the accelerometer's bias, the speed known up to a wheel-speed frame late) shows as a
/// small tilt. While the specific force in V's y-z plane is below half of g (airborne, a
/// failed IMU) or its frame is marked invalid the gyro alone carries the estimate; an invalid
/// rate frame reads as no rotation.
///
/// Real-time safe: no allocation, no exceptions. Every input is finite (the CAN codecs
/// validate their ranges); roll stays in [-pi, pi] and pitch in [-kMaxPitch_rad,
/// kMaxPitch_rad] whatever the IMU reads.

#include "teleop/can/vehicle_protocol.hpp"

namespace teleop::slave {

/// The levelling time constant of the shipped slave: long against a bump's ride motion (body
/// heave and pitch near 1.5 Hz), short against the gyro bias' drift (1 mrad/s: about 1 mrad).
inline constexpr double kAttitudeLevellingTimeConstant_s = 1.0;
/// The largest pitch the estimate reports: away from the ZYX angles' singularity at pi/2,
/// far beyond any attitude a road vehicle survives.
inline constexpr double kMaxPitch_rad = 1.4;

class AttitudeEstimator {
 public:
  /// `levelling_time_constant_s` > 0.
  explicit AttitudeEstimator(
      double levelling_time_constant_s = kAttitudeLevellingTimeConstant_s) noexcept;

  /// One step of `dt_s` (s, >= 0) with the latest IMU readings (in V) and the speed along x_V
  /// (m/s, positive forward). The first step takes the tilt from the accelerometer alone.
  void Update(const can::ImuSpecificForce& force, const can::ImuAngularRate& rate,
              double speed_mps, double dt_s) noexcept;

  [[nodiscard]] double roll_rad() const noexcept { return roll_rad_; }
  [[nodiscard]] double pitch_rad() const noexcept { return pitch_rad_; }

 private:
  double time_constant_s_;
  bool initialised_ = false;
  double last_speed_mps_ = 0.0;
  double roll_rad_ = 0.0;
  double pitch_rad_ = 0.0;
};

}  // namespace teleop::slave
