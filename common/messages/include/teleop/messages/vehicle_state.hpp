#pragma once
/// @file
/// Vehicle state (slave -> master). Frame V: vehicle body, origin at the IMU, x forward, y left,
/// z up.

#include <array>
#include <cstdint>

#include "teleop/messages/sample_header.hpp"

namespace teleop::messages {

enum class SupervisorMode : std::uint8_t { kStartup, kIdle, kDriving, kSafeStop, kEmergency };

/// `header.key` is the vehicle id.
struct VehicleState {
  SampleHeader header;
  double speed_mps = 0.0;
  std::array<double, 3> specific_force_V_mps2{};  ///< accelerometer, in V
  std::array<double, 3> angular_rate_V_radps{};   ///< gyro, in V
  double roll_rad = 0.0;                          ///< attitude of V, ZYX
  double pitch_rad = 0.0;
  double yaw_rad = 0.0;
  double steering_angle_rad = 0.0;                ///< measured road-wheel angle, positive left
  double brake_position_fraction = 0.0;           ///< brake actuator, [0, 1]
  double applied_throttle_fraction = 0.0;         ///< after the supervisor, [0, 1]
  double motor_speed_radps = 0.0;
  double motor_current_a = 0.0;
  double motor_temperature_degc = 0.0;
  double battery_voltage_v = 0.0;
  double battery_current_a = 0.0;                 ///< positive = discharging
  double battery_charge_fraction = 0.0;           ///< [0, 1]
  SupervisorMode supervisor_mode = SupervisorMode::kStartup;
  std::uint32_t latched_faults = 0;               ///< bit set owned by the slave's supervisor
  std::uint64_t last_command_sequence = 0;        ///< last driver-controls sample accepted
  double last_command_age_s = 0.0;                ///< its age when this sample was made

  constexpr bool operator==(const VehicleState&) const noexcept = default;
};

}  // namespace teleop::messages
