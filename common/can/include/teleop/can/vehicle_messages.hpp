#pragma once
/// @file
/// The typed messages of the vehicle bus (SI units) and the nodes that send them. The codecs
/// of vehicle_protocol.hpp turn these into frames and back; code that only reads or fills a
/// message needs this header alone.

#include <cstdint>

#include "teleop/can/vehicle_ecu.hpp"
#include "teleop/core/vehicle_signals.hpp"

namespace teleop::can {

// The range frames carry teleop::RangeReading, the wheel-speed frame is teleop::WheelSpeeds
// (each speed in [-8, 8] m/s) and the drive frames' direction is teleop::DriveDirection: the
// vocabulary of teleop/core/vehicle_signals.hpp.

/// SLAVE -> STEER: the road-wheel angle to hold (positive turns left).
struct SteeringCommand {
  bool enable = false;
  double road_wheel_angle_rad = 0.0;  ///< [-0.55, 0.55]
  double max_rate_radps = 0.0;        ///< [0, 2]: the steering ECU's rate limit
};

/// SLAVE -> BRAKE: the cable position to hold (0 = released).
struct BrakeCommand {
  bool enable = false;
  /// Pull the cable to its full stroke at once, whatever `cable_position_m` says.
  bool emergency_brake = false;
  double cable_position_m = 0.0;  ///< [0, 0.05]
};

/// SLAVE -> DRIVE: the accelerator and the direction selector.
struct DriveCommand {
  bool enable = false;
  DriveDirection direction = DriveDirection::kNeutral;
  double accelerator = 0.0;      ///< fraction of full throttle, [0, 1]
  double speed_limit_mps = 0.0;  ///< [0, 6]: the motor controller cuts throttle above it
};

/// STEER -> SLAVE.
struct SteeringFeedback {
  bool enabled = false;
  bool fault = false;
  double road_wheel_angle_rad = 0.0;  ///< [-0.6, 0.6], measured
  double motor_current_a = 0.0;       ///< [-50, 50]
};

/// BRAKE -> SLAVE.
struct BrakeFeedback {
  bool enabled = false;
  bool fault = false;
  double cable_position_m = 0.0;  ///< [0, 0.06], measured
  double motor_current_a = 0.0;   ///< [-50, 50]
};

/// DRIVE -> SLAVE.
struct DriveFeedback {
  bool enabled = false;
  bool fault = false;
  DriveDirection direction = DriveDirection::kNeutral;
  double motor_speed_radps = 0.0;  ///< [-400, 400], positive drives forward
  double motor_current_a = 0.0;    ///< [-300, 300], negative when regenerating
};

/// DRIVE -> SLAVE: the traction battery.
struct BatteryStatus {
  double voltage_v = 0.0;        ///< [0, 70]
  double current_a = 0.0;        ///< [-300, 300], positive discharging
  double state_of_charge = 0.0;  ///< fraction, [0, 1]
};

/// IMU -> SLAVE: specific force of the IMU in the body frame V.
struct ImuSpecificForce {
  bool valid = false;
  double f_x_mps2 = 0.0;  ///< each [-30, 30]
  double f_y_mps2 = 0.0;
  double f_z_mps2 = 0.0;
};

/// IMU -> SLAVE: angular rate of the body in V.
struct ImuAngularRate {
  bool valid = false;
  double w_x_radps = 0.0;  ///< each [-6.5, 6.5]
  double w_y_radps = 0.0;
  double w_z_radps = 0.0;
};

/// SENSOR -> SLAVE: the forward laser range finder, [0, 60] m.
struct LaserRange {
  RangeReading forward;
};

/// SENSOR -> SLAVE: the four ultrasonic sensors, measuring 0.2 .. 5 m (a target inside the
/// 0.2 m blind zone reads 0.2 m; none within 5 m reads invalid). Encodable range [0, 5].
struct UltrasonicRanges {
  RangeReading front_left;
  RangeReading front_right;
  RangeReading rear_left;
  RangeReading rear_right;
};

enum class EcuState : std::uint8_t {
  kInit = 0,
  kOperational = 1,
  kDegraded = 2,
  kFault = 3,
  kSafeStop = 4,
};

/// Every node -> the others: alive and in which state. Id 0x700 + node id.
struct Heartbeat {
  Ecu ecu = Ecu::kSlave;
  EcuState state = EcuState::kInit;
  double uptime_s = 0.0;  ///< whole seconds, [0, 65535]
};

enum class FaultSeverity : std::uint8_t { kNone = 0, kWarning = 1, kDegraded = 2, kFatal = 3 };

/// Bits of FaultReport::active_faults, the same for every node.
namespace fault_bit {
inline constexpr std::uint32_t kSupplyVoltage = 1U << 0U;
inline constexpr std::uint32_t kOvertemperature = 1U << 1U;
inline constexpr std::uint32_t kOvercurrent = 1U << 2U;
inline constexpr std::uint32_t kSensor = 1U << 3U;
inline constexpr std::uint32_t kCommandTimeout = 1U << 4U;
inline constexpr std::uint32_t kCommandE2e = 1U << 5U;
inline constexpr std::uint32_t kPositionError = 1U << 6U;
inline constexpr std::uint32_t kInternal = 1U << 7U;
}  // namespace fault_bit

/// Every node -> the others: its active faults. Id 0x080 + node id. Sent when the set of
/// active faults changes and every 100 ms while one is active.
struct FaultReport {
  Ecu ecu = Ecu::kSlave;
  FaultSeverity severity = FaultSeverity::kNone;
  std::uint32_t active_faults = 0;  ///< fault_bit::* flags
  std::uint16_t fault_code = 0;     ///< the most recent fault, node-specific, 0 = none
};

}  // namespace teleop::can
