#pragma once
/// @file
/// Vehicle state (slave -> master). Frame V: vehicle body, origin at the IMU, x forward, y left,
/// z up.

#include <array>
#include <cstdint>
#include <string_view>

#include "teleop/messages/sample_header.hpp"

namespace teleop::messages {

/// The slave's safety supervisor's mode: one vocabulary from the supervisor through the IDL,
/// the logs, the summaries and the spy (ToString gives the word every one of them uses).
enum class SupervisorMode : std::uint8_t {
  kStandby,        ///< booted or reset: brake held, waiting for a safe first command
  kDriving,        ///< the commander's commands are applied
  kStopping,       ///< dead-man released, link loss or a stalled loop: controlled stop, then hold
  kObstacleStop,   ///< an obstacle within the stopping distance: maximum brake, then hold
  kEmergencyStop,  ///< latched: maximum brake
  kFaultStop,      ///< latched: maximum brake
};
inline constexpr std::uint32_t kSupervisorModeCount = 6;

/// Why the vehicle is stopping or stopped; kNone while driving or in standby.
enum class StopCause : std::uint8_t {
  kNone,
  kDeadManReleased,  ///< the operator let go of the dead-man switch
  kLinkLoss,         ///< no valid command from the commander within the link-loss time
  kLoopStall,        ///< the slave's own cycle stalled for longer than the link-loss time
  kObstacle,         ///< a range in the direction of travel within the stopping distance
  kEmergencyStop,    ///< an engaged emergency stop
  kFault,            ///< a latched fault
};
inline constexpr std::uint32_t kStopCauseCount = 7;

[[nodiscard]] constexpr const char* ToString(SupervisorMode mode) noexcept {
  switch (mode) {
    case SupervisorMode::kStandby: return "standby";
    case SupervisorMode::kDriving: return "driving";
    case SupervisorMode::kStopping: return "stopping";
    case SupervisorMode::kObstacleStop: return "obstacle_stop";
    case SupervisorMode::kEmergencyStop: return "emergency_stop";
    case SupervisorMode::kFaultStop: return "fault_stop";
  }
  return "unknown";
}

[[nodiscard]] constexpr const char* ToString(StopCause cause) noexcept {
  switch (cause) {
    case StopCause::kNone: return "none";
    case StopCause::kDeadManReleased: return "dead_man_released";
    case StopCause::kLinkLoss: return "link_loss";
    case StopCause::kLoopStall: return "loop_stall";
    case StopCause::kObstacle: return "obstacle";
    case StopCause::kEmergencyStop: return "emergency_stop";
    case StopCause::kFault: return "fault";
  }
  return "unknown";
}

/// `header.key` is the vehicle id.
struct VehicleState {
  SampleHeader header;
  double speed_mps = 0.0;
  std::array<double, 3> specific_force_V_mps2{};  ///< accelerometer, in V
  std::array<double, 3> angular_rate_V_radps{};   ///< gyro, in V
  /// Attitude of V in the local level frame, ZYX: roll positive left side up, pitch positive
  /// nose down (the slave's estimate from the IMU, attitude_estimator.hpp); yaw the integrated
  /// yaw rate from 0 at the slave's start.
  double roll_rad = 0.0;
  double pitch_rad = 0.0;
  double yaw_rad = 0.0;
  double steering_angle_rad = 0.0;                ///< measured road-wheel angle, positive left
  double brake_position_fraction = 0.0;           ///< brake actuator, [0, 1]
  double applied_throttle_fraction = 0.0;         ///< after the supervisor, [0, 1]
  double motor_speed_radps = 0.0;
  double motor_current_a = 0.0;
  double battery_voltage_v = 0.0;
  double battery_current_a = 0.0;                 ///< positive = discharging
  double battery_charge_fraction = 0.0;           ///< [0, 1]
  SupervisorMode supervisor_mode = SupervisorMode::kStandby;
  StopCause stop_cause = StopCause::kNone;
  std::uint32_t latched_faults = 0;               ///< bit set owned by the slave's supervisor
  std::uint64_t last_command_sequence = 0;        ///< last driver-controls sample accepted
  double last_command_age_s = 0.0;                ///< its age when this sample was made

  constexpr bool operator==(const VehicleState&) const noexcept = default;
};

}  // namespace teleop::messages
