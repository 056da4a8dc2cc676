#pragma once
/// @file
/// The vehicle's CAN protocol: which frames the slave computer and the vehicle's ECUs
/// exchange, each signal's bits and scaling, cycle times and timeouts.
///
/// One table in code (VehicleMessages()) is the single source of truth: the codecs below pack
/// and unpack through it, and `teleop-can-dbc` prints it as deploy/can/vehicle.dbc so that
/// other tools can read the bus. Raw scaling happens only inside these codecs; everything
/// outside sees typed structs in SI units.
///
/// Conventions: classic CAN, 11-bit ids, 500 kbit/s; every signal is little-endian (Intel
/// bit numbering: bit 0 is the least significant bit of byte 0, a signal's start bit is its
/// least significant bit); signed signals are two's complement. Every message is protected
/// end to end as described in e2e.hpp: byte 0 is the CRC-8 SAE J1850 over the message's data
/// ID and bytes 1..dlc-1, the low nibble of byte 1 is the alive counter (0..14). The body
/// frame V of the IMU signals is the vehicle's: x forward, y left, z up.
///
/// All functions here are pure and real-time safe (no allocation, no exceptions).

#include <array>
#include <chrono>
#include <concepts>
#include <cstdint>
#include <expected>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "teleop/can/can_frame.hpp"
#include "teleop/can/can_port.hpp"
#include "teleop/can/e2e.hpp"
#include "teleop/can/vehicle_ecu.hpp"
#include "teleop/core/vehicle_signals.hpp"

namespace teleop::can {

/// The bus's bit rate, for bus-load figures and the DBC.
inline constexpr std::uint32_t kVehicleBusBitrate_bps = 500'000;
/// The protocol's version, the DBC's VERSION: the major number changes when a frame's layout
/// or scaling changes (old and new nodes cannot talk), the minor one when only names, value
/// tables or attributes do.
inline constexpr std::string_view kVehicleProtocolVersion = "1.2";

/// The node's name in the DBC ("SLAVE", "STEER", ...).
[[nodiscard]] std::string_view DbcNodeName(Ecu ecu) noexcept;

/// Message ids. Lower ids win arbitration: faults first, then commands, feedback, sensors,
/// heartbeats.
namespace message_id {
inline constexpr std::uint32_t kFaultBase = 0x080;  ///< + node id
inline constexpr std::uint32_t kSteeringCommand = 0x101;
inline constexpr std::uint32_t kBrakeCommand = 0x102;
inline constexpr std::uint32_t kDriveCommand = 0x103;
inline constexpr std::uint32_t kSteeringFeedback = 0x181;
inline constexpr std::uint32_t kBrakeFeedback = 0x182;
inline constexpr std::uint32_t kDriveFeedback = 0x183;
inline constexpr std::uint32_t kBatteryStatus = 0x184;
inline constexpr std::uint32_t kWheelSpeeds = 0x185;
inline constexpr std::uint32_t kImuSpecificForce = 0x186;
inline constexpr std::uint32_t kImuAngularRate = 0x187;
inline constexpr std::uint32_t kLaserRange = 0x190;
inline constexpr std::uint32_t kUltrasonicRanges = 0x191;
inline constexpr std::uint32_t kHeartbeatBase = 0x700;  ///< + node id
[[nodiscard]] constexpr std::uint32_t Fault(Ecu ecu) noexcept {
  return kFaultBase + static_cast<std::uint32_t>(ecu);
}
[[nodiscard]] constexpr std::uint32_t Heartbeat(Ecu ecu) noexcept {
  return kHeartbeatBase + static_cast<std::uint32_t>(ecu);
}
}  // namespace message_id

// ---------------------------------------------------------------------------------------------
// The table.

enum class ByteOrder : std::uint8_t { kLittleEndian };

/// A named raw value of an enumerated signal (DBC VAL_).
struct ValueName {
  std::uint32_t raw;
  std::string_view name;
};

/// One signal: physical = raw * factor + offset, valid when within [min, max].
struct SignalSpec {
  std::string_view name;
  std::uint8_t start_bit;
  std::uint8_t length;
  ByteOrder byte_order;
  bool is_signed;
  double factor;
  double offset;
  double min;
  double max;
  std::string_view unit;
  std::string_view comment;
  std::span<const ValueName> value_names;
};

enum class SendType : std::uint8_t {
  kCyclic,                 ///< Every `cycle`.
  kOnChangeCyclicWhileActive,  ///< On change, then every `cycle` while a fault is active.
};

/// One message. signals[0] is the CRC and signals[1] the alive counter (see e2e.hpp).
struct MessageSpec {
  std::uint32_t id;
  std::string_view name;
  std::uint8_t dlc;
  Ecu sender;
  std::span<const Ecu> receivers;
  SendType send_type;
  std::chrono::milliseconds cycle;
  /// A receiver that has had no valid frame for this long treats the data as lost; zero for
  /// event-driven messages that are not monitored.
  std::chrono::milliseconds timeout;
  /// The E2E data ID (never sent; part of the CRC).
  std::uint16_t data_id;
  /// The largest accepted counter step (E2eReceiver): TightestMaxDeltaCounter(cycle, timeout).
  std::uint8_t max_delta_counter;
  std::span<const SignalSpec> signals;
  std::string_view comment;
};

/// The tightest counter rule for a message sent every `cycle` and monitored with `timeout`
/// (zero: not monitored) by a receiver that reads every frame as it arrives (the slave drains
/// its socket every 5 ms cycle, faster than any message's cycle, so it sees each frame and
/// never has to skip a counter value between two reads).
///
/// On CAN a frame is lost only when a receive queue overflows or a controller goes bus-off;
/// a step of exactly one is the rule. A loss is recovered without accepting any jump: the
/// frame after the gap is kWrongSequence (not used, the receiver resynchronises on it) and
/// the next one is used again, so one lost frame leaves a gap of three cycles without data.
/// Where three cycles reach the timeout (the 50 and 100 ms messages) that would turn every
/// single lost frame into a timeout, so one lost frame is accepted (step 2, a gap of two
/// cycles). Event-driven messages have no timeout: exactly one.
[[nodiscard]] constexpr std::uint8_t TightestMaxDeltaCounter(
    std::chrono::milliseconds cycle, std::chrono::milliseconds timeout) noexcept {
  return timeout.count() == 0 || 3 * cycle < timeout ? 1 : 2;
}

/// The receiver's counter rule of `message` in words, for the DBC's comments (allocates).
[[nodiscard]] std::string CounterRuleText(const MessageSpec& message);

/// Every message of the vehicle bus, in id order.
[[nodiscard]] std::span<const MessageSpec> VehicleMessages() noexcept;
/// The message with this id, or nullptr.
[[nodiscard]] const MessageSpec* FindMessage(std::uint32_t id) noexcept;
/// The signal `name` of the message `id`, or nullptr. Configuration bounds read a signal's
/// [min, max] through this rather than typing the protocol's ranges again.
[[nodiscard]] const SignalSpec* FindSignal(std::uint32_t id, std::string_view name) noexcept;

/// An E2E receiver configured for the message `id` (which must be in the table).
[[nodiscard]] E2eReceiver MakeE2eReceiver(std::uint32_t id) noexcept;

/// Exact-id receive filters for every message `ecu` is a receiver of, for
/// CanPort::SetReceiveFilters. Allocates: for setup, not for the loop.
[[nodiscard]] std::vector<CanFilter> ReceiveFiltersFor(Ecu ecu);

// ---------------------------------------------------------------------------------------------
// Typed messages (SI units). The range frames carry teleop::RangeReading, the wheel-speed
// frame is teleop::WheelSpeeds (each speed in [-8, 8] m/s) and the drive frames' direction is
// teleop::DriveDirection: the vocabulary of teleop/core/vehicle_signals.hpp.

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

// ---------------------------------------------------------------------------------------------
// Codecs.

enum class CodecError : std::uint8_t {
  kWrongId,         ///< The frame is not this message (or is an extended frame).
  kWrongDlc,        ///< The frame's length is not the message's.
  kWrongCrc,        ///< The CRC does not match: corrupted, or built for another data ID.
  kInvalidCounter,  ///< The counter is 15 (or, when encoding, above 14).
  kOutOfRange,      ///< A value is outside its signal's [min, max] (or not finite).
};

[[nodiscard]] std::string_view ToString(CodecError error) noexcept;

/// A decoded message and its alive counter.
template <class Message>
struct Decoded {
  Message message{};
  std::uint8_t counter = 0;
};

/// The types the codecs take.
template <class Message>
concept VehicleMessage =
    std::same_as<Message, SteeringCommand> || std::same_as<Message, BrakeCommand> ||
    std::same_as<Message, DriveCommand> || std::same_as<Message, SteeringFeedback> ||
    std::same_as<Message, BrakeFeedback> || std::same_as<Message, DriveFeedback> ||
    std::same_as<Message, BatteryStatus> || std::same_as<Message, WheelSpeeds> ||
    std::same_as<Message, ImuSpecificForce> || std::same_as<Message, ImuAngularRate> ||
    std::same_as<Message, LaserRange> || std::same_as<Message, UltrasonicRanges> ||
    std::same_as<Message, Heartbeat> || std::same_as<Message, FaultReport>;

/// Builds the frame of `message` with alive counter `counter` (0..14) and its CRC.
/// kOutOfRange for a value outside its signal's range or not finite, kInvalidCounter.
template <VehicleMessage Message>
[[nodiscard]] std::expected<CanFrame, CodecError> Encode(const Message& message,
                                                         std::uint8_t counter) noexcept;

/// Reads a frame as `Message`: checks id, dlc, CRC, counter value and every value's range.
template <VehicleMessage Message>
[[nodiscard]] std::expected<Decoded<Message>, CodecError> Decode(const CanFrame& frame) noexcept;

/// The outcome of DecodeChecked: the codec's verdict and the E2E receiver's.
template <class Message>
struct Checked {
  E2eStatus e2e = E2eStatus::kError;
  /// Set when the frame failed decoding; for kOutOfRange the counter was still checked.
  std::optional<CodecError> error;
  Message message{};

  /// The data is valid, new and within the counter tolerance.
  [[nodiscard]] bool usable() const noexcept { return !error && IsUsable(e2e); }
};

/// Decode() followed by the receiver's counter check. A frame with a wrong length, CRC or
/// counter value counts as kError for `receiver`; one with a wrong id leaves it untouched.
template <VehicleMessage Message>
[[nodiscard]] Checked<Message> DecodeChecked(const CanFrame& frame, E2eReceiver& receiver) noexcept;

}  // namespace teleop::can
