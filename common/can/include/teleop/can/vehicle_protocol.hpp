#pragma once
/// @file
/// The vehicle's CAN protocol: which frames the slave computer and the vehicle's ECUs
/// exchange, each signal's bits and scaling, cycle times and timeouts.
///
/// One table in code (VehicleMessages()) is the single source of truth: the codecs below pack
/// and unpack through it, and `teleop-can-dbc` prints it as deploy/can/vehicle.dbc so that
/// other tools can read the bus. Raw scaling happens only inside these codecs; everything
/// outside sees the typed structs of vehicle_messages.hpp, in SI units.
///
/// Conventions: classic CAN, 11-bit ids, 500 kbit/s; every signal is little-endian (Intel
/// bit numbering: bit 0 is the least significant bit of byte 0, a signal's start bit is its
/// least significant bit); signed signals are two's complement. Every message is protected
/// end to end as described in e2e.hpp: byte 0 is the CRC-8 SAE J1850 over the message's data
/// ID, the sending node's freshness epoch and bytes 1..dlc-1, the low nibble of byte 1 is the
/// alive counter (0..14). The body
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
#include "teleop/can/vehicle_messages.hpp"

namespace teleop::can {

/// The bus's bit rate, for bus-load figures and the DBC.
inline constexpr std::uint32_t kVehicleBusBitrate_bps = 500'000;
/// The protocol's version, the DBC's VERSION: the major number changes when a frame's layout
/// or scaling changes (old and new nodes cannot talk), the minor one when only names, value
/// tables or attributes do.
inline constexpr std::string_view kVehicleProtocolVersion = "2.0";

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
  std::string_view name = {};
};

/// One signal: physical = raw * factor + offset, valid when within [min, max]. The defaults
/// are the common case (little-endian, unsigned, unscaled, no unit, no value names), so that
/// the table names only what a signal sets.
struct SignalSpec {
  std::string_view name = {};
  std::uint8_t start_bit = 0;
  std::uint8_t length = 0;
  ByteOrder byte_order = ByteOrder::kLittleEndian;
  bool is_signed = false;
  double factor = 1.0;
  double offset = 0.0;
  double min = 0.0;
  double max = 0.0;
  std::string_view unit = {};
  std::string_view comment = {};
  std::span<const ValueName> value_names = {};
};

enum class SendType : std::uint8_t {
  kCyclic,                 ///< Every `cycle`.
  kOnChangeCyclicWhileActive,  ///< On change, then every `cycle` while a fault is active.
};

/// One message. signals[0] is the CRC and signals[1] the alive counter (see e2e.hpp).
struct MessageSpec {
  std::uint32_t id = 0;
  std::string_view name = {};
  std::uint8_t dlc = 0;
  Ecu sender = Ecu::kSlave;
  std::span<const Ecu> receivers = {};
  SendType send_type = SendType::kCyclic;
  std::chrono::milliseconds cycle{0};
  /// A receiver that has had no valid frame for this long treats the data as lost; zero for
  /// event-driven messages that are not monitored.
  std::chrono::milliseconds timeout{0};
  /// The E2E data ID (never sent; part of the CRC).
  std::uint16_t data_id = 0;
  /// The largest accepted counter step (E2eReceiver): TightestMaxDeltaCounter(cycle, timeout).
  std::uint8_t max_delta_counter = 0;
  std::span<const SignalSpec> signals = {};
  std::string_view comment = {};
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

/// Builds the frame of `message` with alive counter `counter` (0..14) and its CRC in the
/// sender's epoch `epoch` (both from the node's FreshnessSender).
/// kOutOfRange for a value outside its signal's range or not finite, kInvalidCounter.
template <VehicleMessage Message>
[[nodiscard]] std::expected<CanFrame, CodecError> Encode(const Message& message,
                                                         std::uint8_t counter,
                                                         std::uint8_t epoch) noexcept;

/// Reads a frame as `Message` of a known epoch: checks id, dlc, CRC, counter value and every
/// value's range. For tools and tests; a receiver follows the epoch with DecodeChecked.
template <VehicleMessage Message>
[[nodiscard]] std::expected<Decoded<Message>, CodecError> Decode(const CanFrame& frame,
                                                                 std::uint8_t epoch) noexcept;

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

/// Decode() in the epoch `freshness` (the sending node's) finds for the frame, followed by the
/// receiver's counter check. A frame with a wrong length, CRC or counter value counts as
/// kError for `receiver`; one with a wrong id leaves it untouched; while `freshness` is still
/// synchronising the frame is kSynchronising.
template <VehicleMessage Message>
[[nodiscard]] Checked<Message> DecodeChecked(const CanFrame& frame, E2eReceiver& receiver,
                                             FreshnessReceiver& freshness) noexcept;

}  // namespace teleop::can
