#include "teleop/slave/attitude_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "teleop/core/demand.hpp"
#include "teleop/core/units.hpp"

namespace teleop::slave {
namespace {

// Below this much specific force in V's y-z plane (gravity gives g cos(pitch) there; half of
// g: the vehicle is airborne, or the IMU reads garbage) the accelerometer says nothing about
// gravity's direction, and the gyro alone carries the estimate.
constexpr double kMinVerticalForce_mps2 = 0.5 * kStandardGravity_mps2;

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
  // Gravity's reaction in V, f = |f| (-sin(pitch), cos(pitch) sin(roll), cos(pitch) cos(roll)),
  // plus the vehicle's own acceleration at the IMU as far as the slave measures it: across,
  // the centripetal v r; along x, the rate of change of the speed a_x. Roll is the direction of
  // f across; pitch has tan(pitch) = (a_x - f_x) / vertical, exactly (also while the body
  // heaves, which scales f). a_x enters that sum linearly, as the speed's step over the
  // vertical force and the time constant: the steps telescope over the filter, so the wheel
  // speeds' noise and their frames arriving less often than the steps do not become spikes.
  const double speed_step_mps = initialised_ ? speed_mps - last_speed_mps_ : 0.0;
  last_speed_mps_ = speed_mps;
  // A frame its sensor marks invalid reads as no rotation and no gravity.
  const double w_x_radps = rate.valid ? rate.w_x_radps : 0.0;
  const double w_y_radps = rate.valid ? rate.w_y_radps : 0.0;
  const double w_z_radps = rate.valid ? rate.w_z_radps : 0.0;
  const double across_mps2 = force.f_y_mps2 - speed_mps * w_z_radps;
  const double vertical_mps2 = std::hypot(across_mps2, force.f_z_mps2);
  const bool sees_gravity = force.valid && vertical_mps2 >= kMinVerticalForce_mps2;
  const double measured_roll_rad = std::atan2(across_mps2, force.f_z_mps2);
  const double measured_tan_pitch = sees_gravity ? -force.f_x_mps2 / vertical_mps2 : 0.0;
  if (!initialised_) {
    if (!sees_gravity) return;
    initialised_ = true;
    roll_rad_ = measured_roll_rad;
    pitch_rad_ = std::clamp(std::atan(measured_tan_pitch), -kMaxPitch_rad, kMaxPitch_rad);
    return;
  }
  if (!(dt_s > 0.0)) return;
  // ZYX Euler rates from the body rates.
  const double sin_roll = std::sin(roll_rad_);
  const double cos_roll = std::cos(roll_rad_);
  const double tan_pitch = std::tan(pitch_rad_);
  const double roll_rate_radps =
      w_x_radps + tan_pitch * (sin_roll * w_y_radps + cos_roll * w_z_radps);
  const double pitch_rate_radps = cos_roll * w_y_radps - sin_roll * w_z_radps;
  const double roll_rad = WrapAngle(roll_rad_ + roll_rate_radps * dt_s);
  const double pitch_rad =
      std::clamp(pitch_rad_ + pitch_rate_radps * dt_s, -kMaxPitch_rad, kMaxPitch_rad);
  if (!sees_gravity) {
    roll_rad_ = roll_rad;
    pitch_rad_ = pitch_rad;
    return;
  }
  const double gain = std::min(dt_s / time_constant_s_, 1.0);
  roll_rad_ = WrapAngle(roll_rad + gain * WrapAngle(measured_roll_rad - roll_rad));
  const double predicted_tan_pitch = std::tan(pitch_rad);
  const double levelled_tan_pitch =
      predicted_tan_pitch + gain * (measured_tan_pitch - predicted_tan_pitch) +
      speed_step_mps / (vertical_mps2 * time_constant_s_);
  pitch_rad_ = std::clamp(std::atan(levelled_tan_pitch), -kMaxPitch_rad, kMaxPitch_rad);
}

}  // namespace teleop::slave
