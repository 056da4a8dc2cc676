#include "teleop/vehicle/motion_sensors.hpp"

#include <algorithm>
#include <cmath>

#include "teleop/core/units.hpp"

namespace teleop::vehicle {
namespace {

double Saturate(double value, double full_scale) noexcept {
  return std::clamp(value, -full_scale, full_scale);
}

double FrontWheelSpeed(double speed_mps, double yaw_rate_radps, double y_m,
                       double wheelbase_m) noexcept {
  const double along = speed_mps - yaw_rate_radps * y_m;
  const double across = yaw_rate_radps * wheelbase_m;
  return std::copysign(std::hypot(along, across), speed_mps);
}

}  // namespace

ImuReading MeasureImu(const ImuModel& imu, const VehicleState& state, SensorFault fault,
                      NoiseSource& noise) noexcept {
  return MeasureImu(imu, state, RideMotion{}, fault, noise);
}

ImuReading MeasureImu(const ImuModel& imu, const VehicleState& state, const RideMotion& ride,
                      SensorFault fault, NoiseSource& noise) noexcept {
  ImuReading reading;
  reading.valid = true;
  if (fault == SensorFault::kGarbage) {
    for (int i = 0; i < 3; ++i) {
      reading.specific_force_V_mps2[i] =
          noise.Uniform(-imu.accel_full_scale_mps2, imu.accel_full_scale_mps2);
      reading.w_WV_V_radps[i] =
          noise.Uniform(-imu.gyro_full_scale_radps, imu.gyro_full_scale_radps);
    }
    return reading;
  }
  const double v = state.speed_mps;
  const double r = state.yaw_rate_radps;
  const double r_dot = state.yaw_accel_radps2;
  const double px = imu.p_VoI_V_m.x();
  const double py = imu.p_VoI_V_m.y();
  // Acceleration of the mount point in V: the reference point's (dv/dt along x, v r across)
  // plus the rigid-body terms dr/dt x p and r x (r x p) of the yaw motion; then gravity and
  // the heave acceleration in the pitched and rolled body (+g on z at rest).
  const Eigen::Vector3d true_force_V =
      Eigen::Vector3d{state.longitudinal_accel_mps2 - r * r * px - r_dot * py,
                      v * r + r_dot * px - r * r * py, 0.0} +
      RideSpecificForce_V(ride);
  const Eigen::Vector3d true_rate_V = RideAngularRate_V(ride) + Eigen::Vector3d{0.0, 0.0, r};
  for (int i = 0; i < 3; ++i) {
    reading.specific_force_V_mps2[i] =
        Saturate(true_force_V[i] + imu.accel_bias_mps2[i] +
                     imu.accel_noise_sigma_mps2 * noise.Gaussian(),
                 imu.accel_full_scale_mps2);
    reading.w_WV_V_radps[i] = Saturate(
        true_rate_V[i] + imu.gyro_bias_radps[i] + imu.gyro_noise_sigma_radps * noise.Gaussian(),
        imu.gyro_full_scale_radps);
  }
  return reading;
}

WheelSpeeds ComputeWheelSpeeds(const VehicleModel& model, const VehicleState& state) noexcept {
  const double v = state.speed_mps;
  const double r = state.yaw_rate_radps;
  const double half_front = 0.5 * model.track_front_m;
  const double half_rear = 0.5 * model.track_rear_m;
  WheelSpeeds speeds;
  speeds.front_left_mps = FrontWheelSpeed(v, r, half_front, model.wheelbase_m);
  speeds.front_right_mps = FrontWheelSpeed(v, r, -half_front, model.wheelbase_m);
  speeds.rear_left_mps = v - r * half_rear;
  speeds.rear_right_mps = v + r * half_rear;
  return speeds;
}

WheelSpeeds MeasureWheelSpeeds(const WheelSpeedModel& sensor, const VehicleModel& model,
                               const VehicleState& state, SensorFault fault,
                               NoiseSource& noise) noexcept {
  WheelSpeeds speeds;
  double* const fields[] = {&speeds.front_left_mps, &speeds.front_right_mps,
                            &speeds.rear_left_mps, &speeds.rear_right_mps};
  if (fault == SensorFault::kGarbage) {
    for (double* field : fields) {
      *field = noise.Uniform(-sensor.full_scale_mps, sensor.full_scale_mps);
    }
    return speeds;
  }
  speeds = ComputeWheelSpeeds(model, state);
  for (double* field : fields) {
    *field = Saturate(*field + sensor.noise_sigma_mps * noise.Gaussian(), sensor.full_scale_mps);
  }
  return speeds;
}

}  // namespace teleop::vehicle
