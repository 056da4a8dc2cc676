#pragma once
/// @file
/// The simulated IMU and wheel-speed sensors: what the real sensors would read from a
/// VehicleState, with seeded noise, a constant bias and injectable faults.
/// Frames as in vehicle_model.hpp (V: rear-axle centre, x forward, y left, z up; flat ground).
/// Every function here is real-time safe: no allocation, no exceptions.

#include <Eigen/Core>

#include "teleop/vehicle/noise_source.hpp"
#include "teleop/vehicle/ride_model.hpp"
#include "teleop/vehicle/vehicle_model.hpp"

namespace teleop::vehicle {

/// A fault injected into a sensor.
enum class SensorFault : std::uint8_t {
  kNone = 0,
  /// The sensor reads garbage: uniformly random values over its full scale, flagged valid.
  kGarbage = 1,
};

/// The inertial measurement unit, rigidly mounted on the vehicle with its axes along V's.
struct ImuModel {
  /// Mount point in V (x forward of the rear axle, y left), m. Off the rear-axle centre the
  /// accelerometer also reads the centripetal and tangential terms of the yaw motion.
  Eigen::Vector2d p_VoI_V_m{0.8, 0.0};
  /// Constant biases added to every reading (x, y, z of V).
  Eigen::Vector3d accel_bias_mps2{0.02, -0.015, 0.03};
  Eigen::Vector3d gyro_bias_radps{0.001, -0.0005, 0.0008};
  /// Standard deviations of the white noise on each axis.
  double accel_noise_sigma_mps2 = 0.02;
  double gyro_noise_sigma_radps = 0.002;
  /// Readings saturate at +-full scale (and garbage spans it).
  double accel_full_scale_mps2 = 29.42;  ///< +-3 g
  double gyro_full_scale_radps = 4.363;  ///< +-250 deg/s
};

/// One IMU sample in V: the specific force (what an accelerometer reads: acceleration minus
/// gravity, so +g on z at rest) and the angular velocity of V in W.
struct ImuReading {
  bool valid = false;
  Eigen::Vector3d specific_force_V_mps2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d w_WV_V_radps = Eigen::Vector3d::Zero();
};

/// The IMU's reading of `state` on flat ground: specific force x = dv/dt - r^2 p_x - dr/dt p_y,
/// y = v r + dr/dt p_x - r^2 p_y, z = +g (no pitch or roll); angular rate (0, 0, r); then
/// bias, noise and saturation. With `fault` kGarbage: uniform garbage.
[[nodiscard]] ImuReading MeasureImu(const ImuModel& imu, const VehicleState& state,
                                    SensorFault fault, NoiseSource& noise) noexcept;

/// The same with the body's ride motion over the road (road.hpp: heave, pitch and roll about
/// static equilibrium): the flat-ground x and y terms plus the ride's specific force
/// RideSpecificForce_V (gravity and heave acceleration turned into the pitched and rolled
/// body), angular rate (roll rate, pitch rate, r). The ride is taken at the centre of mass
/// (0.8 m ahead of the rear axle, where the default IMU sits). A ride at rest reads exactly
/// as the flat-ground overload.
[[nodiscard]] ImuReading MeasureImu(const ImuModel& imu, const VehicleState& state,
                                    const RideMotion& ride, SensorFault fault,
                                    NoiseSource& noise) noexcept;

/// The wheel-speed sensors (one per wheel, at the rolling radius).
struct WheelSpeedModel {
  double noise_sigma_mps = 0.005;
  double full_scale_mps = 8.0;  ///< readings saturate at +-full scale
};

/// The exact wheel speeds of the kinematic bicycle: a rear wheel at lateral offset y moves at
/// v - r y; a front wheel (steered along its own path) at sqrt((v - r y)^2 + (r L)^2), signed
/// as v.
[[nodiscard]] WheelSpeeds ComputeWheelSpeeds(const VehicleModel& model,
                                             const VehicleState& state) noexcept;

/// The wheel-speed sensors' reading: the exact speeds plus noise, saturated; garbage under
/// the fault.
[[nodiscard]] WheelSpeeds MeasureWheelSpeeds(const WheelSpeedModel& sensor,
                                             const VehicleModel& model,
                                             const VehicleState& state, SensorFault fault,
                                             NoiseSource& noise) noexcept;

}  // namespace teleop::vehicle
