#include "teleop/slave/attitude_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "teleop/core/demand.hpp"
#include "teleop/core/units.hpp"

namespace teleop::slave {
namespace {

struct Tilt {
  double roll_rad;
  double pitch_rad;
};

// The tilt of V that puts the specific force `f` (gravity's reaction only, in V) along the
// level frame's +z: f = |f| (-sin(pitch), cos(pitch) sin(roll), cos(pitch) cos(roll)).
Tilt GravityTilt(double f_x, double f_y, double f_z) noexcept {
  return {std::atan2(f_y, f_z), std::atan2(-f_x, std::hypot(f_y, f_z))};
}

double WrapAngle(double angle_rad) noexcept {
  return std::remainder(angle_rad, 2.0 * std::numbers::pi);
}

}  // namespace

AttitudeEstimator::AttitudeEstimator(double levelling_time_constant_s) noexcept
    : time_constant_s_(levelling_time_constant_s) {
  TELEOP_DEMAND(std::isfinite(time_constant_s_) && time_constant_s_ > 0.0,
                "AttitudeEstimator: the levelling time constant must be positive");
}

void AttitudeEstimator::Update(const can::ImuSpecificForce& force,
                               const can::ImuAngularRate& rate, double speed_mps,
                               double dt_s) noexcept {
  // The vehicle's own acceleration at the IMU as far as the slave measures it: across, the
  // centripetal v r; along x, the rate of change of the speed. That one enters as the speed's
  // step over the time constant (its small-angle share of the pitch, a_x dt / (g tau)): the
  // steps telescope over the filter, so the wheel speeds' noise and their frames arriving
  // less often than the steps are not amplified into spikes of acceleration.
  const double speed_step_mps = initialised_ ? speed_mps - last_speed_mps_ : 0.0;
  last_speed_mps_ = speed_mps;
  const Tilt measured = GravityTilt(force.f_x_mps2, force.f_y_mps2 - speed_mps * rate.w_z_radps,
                                    force.f_z_mps2);
  if (!initialised_) {
    initialised_ = true;
    roll_rad_ = measured.roll_rad;
    pitch_rad_ = std::clamp(measured.pitch_rad, -kMaxPitch_rad, kMaxPitch_rad);
    return;
  }
  if (!(dt_s > 0.0)) return;
  // ZYX Euler rates from the body rates.
  const double sin_roll = std::sin(roll_rad_);
  const double cos_roll = std::cos(roll_rad_);
  const double tan_pitch = std::tan(pitch_rad_);
  const double roll_rate_radps =
      rate.w_x_radps + tan_pitch * (sin_roll * rate.w_y_radps + cos_roll * rate.w_z_radps);
  const double pitch_rate_radps = cos_roll * rate.w_y_radps - sin_roll * rate.w_z_radps;
  const double gain = std::min(dt_s / time_constant_s_, 1.0);
  const double roll_rad = roll_rad_ + roll_rate_radps * dt_s;
  const double pitch_rad = pitch_rad_ + pitch_rate_radps * dt_s;
  roll_rad_ = WrapAngle(roll_rad + gain * WrapAngle(measured.roll_rad - roll_rad));
  const double acceleration_share_rad = speed_step_mps / (kStandardGravity_mps2 * time_constant_s_);
  pitch_rad_ = std::clamp(
      pitch_rad + gain * (measured.pitch_rad - pitch_rad) + acceleration_share_rad,
      -kMaxPitch_rad, kMaxPitch_rad);
}

}  // namespace teleop::slave
