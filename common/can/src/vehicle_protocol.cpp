#include "teleop/can/vehicle_protocol.hpp"

#include "teleop/core/demand.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace teleop::can {

namespace {

using std::chrono::milliseconds;

// ---- signal helpers (the table below is written with these) ---------------------------------

constexpr SignalSpec Unsigned(std::string_view name, std::uint8_t start, std::uint8_t length,
                              double factor, double min, double max, std::string_view unit,
                              std::string_view comment,
                              std::span<const ValueName> value_names = {}) {
  return {name, start, length, ByteOrder::kLittleEndian, false, factor, 0.0, min, max, unit,
          comment, value_names};
}
constexpr SignalSpec Signed(std::string_view name, std::uint8_t start, std::uint8_t length,
                            double factor, double min, double max, std::string_view unit,
                            std::string_view comment) {
  return {name, start, length, ByteOrder::kLittleEndian, true, factor, 0.0, min, max, unit,
          comment, {}};
}
// Every one-bit flag names both of its values, so that CAN tools show words rather than 0/1.
constexpr std::array<ValueName, 2> kEnableNames{ValueName{0, "disabled"}, ValueName{1, "enabled"}};
constexpr std::array<ValueName, 2> kFaultFlagNames{ValueName{0, "ok"}, ValueName{1, "fault"}};
constexpr std::array<ValueName, 2> kValidNames{ValueName{0, "invalid"}, ValueName{1, "valid"}};
constexpr std::array<ValueName, 2> kActiveNames{ValueName{0, "inactive"}, ValueName{1, "active"}};

constexpr SignalSpec Flag(std::string_view name, std::uint8_t bit, std::string_view comment,
                          std::span<const ValueName> value_names) {
  return Unsigned(name, bit, 1, 1.0, 0.0, 1.0, "", comment, value_names);
}

constexpr SignalSpec kCrc =
    Unsigned("crc", 0, 8, 1.0, 0.0, 255.0, "",
             "CRC-8 SAE J1850 (poly 0x1D, init 0xFF, xor-out 0xFF) over the data ID (low byte, "
             "high byte) and bytes 1..dlc-1");
constexpr SignalSpec kCounter =
    Unsigned("alive_counter", 8, 4, 1.0, 0.0, 14.0, "",
             "Alive counter 0..14, +1 per frame; the message's comment states the receiver's rule");

constexpr std::array<ValueName, 3> kDirectionNames{
    ValueName{0, "neutral"}, ValueName{1, "forward"}, ValueName{2, "reverse"}};
constexpr std::array<ValueName, 5> kEcuStateNames{
    ValueName{0, "init"}, ValueName{1, "operational"}, ValueName{2, "degraded"},
    ValueName{3, "fault"}, ValueName{4, "safe_stop"}};
// A single active fault reads as its name; several at once read as the sum of their bits.
constexpr std::array<ValueName, 9> kFaultBitNames{
    ValueName{0, "none"},
    ValueName{fault_bit::kSupplyVoltage, "supply_voltage"},
    ValueName{fault_bit::kOvertemperature, "overtemperature"},
    ValueName{fault_bit::kOvercurrent, "overcurrent"},
    ValueName{fault_bit::kSensor, "sensor"},
    ValueName{fault_bit::kCommandTimeout, "command_timeout"},
    ValueName{fault_bit::kCommandE2e, "command_e2e_error"},
    ValueName{fault_bit::kPositionError, "position_error"},
    ValueName{fault_bit::kInternal, "internal"}};
constexpr std::array<ValueName, 4> kSeverityNames{
    ValueName{0, "none"}, ValueName{1, "warning"}, ValueName{2, "degraded"}, ValueName{3, "fatal"}};

// ---- signals of each message, in the order of the typed struct's fields ---------------------

constexpr std::array kSteeringCommandSignals{
    kCrc, kCounter, Flag("enable", 12, "1: hold the angle; 0: motor off", kEnableNames),
    Signed("road_wheel_angle_rad", 16, 16, 0.0001, -0.55, 0.55, "rad",
           "Road-wheel angle to hold, positive left"),
    Unsigned("max_rate_radps", 32, 8, 0.01, 0.0, 2.0, "rad/s", "Rate limit of the road-wheel angle")};

constexpr std::array kBrakeCommandSignals{
    kCrc, kCounter, Flag("enable", 12, "1: hold the position; 0: motor off (cable released)", kEnableNames),
    Flag("emergency_brake", 13, "1: pull to full stroke at once", kActiveNames),
    Unsigned("cable_position_m", 16, 16, 0.00001, 0.0, 0.05, "m",
             "Brake cable position to hold, 0 = released")};

constexpr std::array kDriveCommandSignals{
    kCrc, kCounter, Flag("enable", 12, "1: drive; 0: no torque", kEnableNames),
    Unsigned("direction", 13, 2, 1.0, 0.0, 2.0, "", "Direction selector", kDirectionNames),
    Unsigned("accelerator", 16, 16, 0.0001, 0.0, 1.0, "", "Accelerator, fraction of full throttle"),
    Unsigned("speed_limit_mps", 32, 8, 0.05, 0.0, 6.0, "m/s",
             "The motor controller cuts throttle above this speed")};

constexpr std::array kSteeringFeedbackSignals{
    kCrc, kCounter, Flag("enabled", 12, "The steering motor is enabled", kEnableNames),
    Flag("fault", 13, "The steering ECU has an active fault", kFaultFlagNames),
    Signed("road_wheel_angle_rad", 16, 16, 0.0001, -0.6, 0.6, "rad",
           "Measured road-wheel angle, positive left"),
    Signed("motor_current_a", 32, 16, 0.01, -50.0, 50.0, "A", "Steering motor current")};

constexpr std::array kBrakeFeedbackSignals{
    kCrc, kCounter, Flag("enabled", 12, "The brake motor is enabled", kEnableNames),
    Flag("fault", 13, "The brake ECU has an active fault", kFaultFlagNames),
    Unsigned("cable_position_m", 16, 16, 0.00001, 0.0, 0.06, "m", "Measured cable position"),
    Signed("motor_current_a", 32, 16, 0.01, -50.0, 50.0, "A", "Brake motor current")};

constexpr std::array kDriveFeedbackSignals{
    kCrc, kCounter, Flag("enabled", 12, "The motor controller is enabled", kEnableNames),
    Flag("fault", 13, "The motor controller has an active fault", kFaultFlagNames),
    Unsigned("direction", 14, 2, 1.0, 0.0, 2.0, "", "Engaged direction", kDirectionNames),
    Signed("motor_speed_radps", 16, 16, 0.02, -400.0, 400.0, "rad/s",
           "Traction motor speed, positive forward (2800 rpm = 293 rad/s)"),
    Signed("motor_current_a", 32, 16, 0.01, -300.0, 300.0, "A",
           "Traction motor current, negative when regenerating")};

constexpr std::array kBatteryStatusSignals{
    kCrc, kCounter,
    Unsigned("voltage_v", 16, 16, 0.01, 0.0, 70.0, "V", "Traction battery voltage (48 V nominal)"),
    Signed("current_a", 32, 16, 0.01, -300.0, 300.0, "A",
           "Traction battery current, positive discharging"),
    Unsigned("state_of_charge", 48, 8, 0.005, 0.0, 1.0, "", "State of charge, fraction")};

constexpr std::array kWheelSpeedsSignals{
    kCrc, kCounter,
    Signed("front_left_mps", 12, 12, 0.005, -8.0, 8.0, "m/s", "Wheel speed at the rolling radius"),
    Signed("front_right_mps", 24, 12, 0.005, -8.0, 8.0, "m/s", "Wheel speed at the rolling radius"),
    Signed("rear_left_mps", 36, 12, 0.005, -8.0, 8.0, "m/s", "Wheel speed at the rolling radius"),
    Signed("rear_right_mps", 48, 12, 0.005, -8.0, 8.0, "m/s", "Wheel speed at the rolling radius")};

constexpr std::array kImuSpecificForceSignals{
    kCrc, kCounter, Flag("valid", 12, "The IMU's self-test passes", kValidNames),
    Signed("f_x_mps2", 16, 16, 0.001, -30.0, 30.0, "m/s^2", "Specific force along x of V (forward)"),
    Signed("f_y_mps2", 32, 16, 0.001, -30.0, 30.0, "m/s^2", "Specific force along y of V (left)"),
    Signed("f_z_mps2", 48, 16, 0.001, -30.0, 30.0, "m/s^2", "Specific force along z of V (up)")};

constexpr std::array kImuAngularRateSignals{
    kCrc, kCounter, Flag("valid", 12, "The IMU's self-test passes", kValidNames),
    Signed("w_x_radps", 16, 16, 0.0002, -6.5, 6.5, "rad/s", "Angular rate about x of V"),
    Signed("w_y_radps", 32, 16, 0.0002, -6.5, 6.5, "rad/s", "Angular rate about y of V"),
    Signed("w_z_radps", 48, 16, 0.0002, -6.5, 6.5, "rad/s", "Angular rate about z of V")};

constexpr std::array kLaserRangeSignals{
    kCrc, kCounter, Flag("forward_valid", 12, "0: no echo within range, range reads 0", kValidNames),
    Unsigned("forward_range_m", 16, 16, 0.001, 0.0, 60.0, "m", "Forward laser range")};

constexpr std::array kUltrasonicRangesSignals{
    kCrc,
    kCounter,
    Flag("front_left_valid", 12, "0: no echo within 5 m, range reads 0", kValidNames),
    Unsigned("front_left_range_m", 16, 12, 0.002, 0.0, 5.0, "m", "Ultrasonic range, front left"),
    Flag("front_right_valid", 13, "0: no echo within 5 m, range reads 0", kValidNames),
    Unsigned("front_right_range_m", 28, 12, 0.002, 0.0, 5.0, "m", "Ultrasonic range, front right"),
    Flag("rear_left_valid", 14, "0: no echo within 5 m, range reads 0", kValidNames),
    Unsigned("rear_left_range_m", 40, 12, 0.002, 0.0, 5.0, "m", "Ultrasonic range, rear left"),
    Flag("rear_right_valid", 15, "0: no echo within 5 m, range reads 0", kValidNames),
    Unsigned("rear_right_range_m", 52, 12, 0.002, 0.0, 5.0, "m", "Ultrasonic range, rear right")};

constexpr std::array kHeartbeatSignals{
    kCrc, kCounter,
    Unsigned("ecu_state", 12, 4, 1.0, 0.0, 4.0, "", "State of the sending node", kEcuStateNames),
    Unsigned("uptime_s", 16, 16, 1.0, 0.0, 65535.0, "s", "Whole seconds since the node started")};

constexpr std::array kFaultSignals{
    kCrc, kCounter,
    Unsigned("severity", 12, 2, 1.0, 0.0, 3.0, "", "Worst active fault", kSeverityNames),
    Unsigned("active_faults", 16, 32, 1.0, 0.0, 4294967295.0, "",
             "Bit flags: 0 supply voltage, 1 overtemperature, 2 overcurrent, 3 sensor, "
             "4 command timeout, 5 command E2E error, 6 position error, 7 internal",
             kFaultBitNames),
    Unsigned("fault_code", 48, 16, 1.0, 0.0, 65535.0, "", "Most recent fault, node-specific")};

// ---- receivers -------------------------------------------------------------------------------

constexpr std::array kToSlave{Ecu::kSlave};
constexpr std::array kToSteering{Ecu::kSteering};
constexpr std::array kToBrake{Ecu::kBrake};
constexpr std::array kToDrive{Ecu::kDrive};
constexpr std::array kToEcus{Ecu::kSteering, Ecu::kBrake, Ecu::kDrive, Ecu::kSensor, Ecu::kImu};

constexpr MessageSpec HeartbeatSpec(Ecu ecu, std::string_view name) {
  const bool slave = ecu == Ecu::kSlave;
  return {message_id::Heartbeat(ecu),
          name,
          4,
          ecu,
          slave ? std::span<const Ecu>(kToEcus) : std::span<const Ecu>(kToSlave),
          SendType::kCyclic,
          milliseconds{100},
          milliseconds{300},
          static_cast<std::uint16_t>(0x0D00U + static_cast<unsigned>(ecu)),
          2,
          kHeartbeatSignals,
          "Node alive and its state"};
}

constexpr MessageSpec FaultSpec(Ecu ecu, std::string_view name) {
  const bool slave = ecu == Ecu::kSlave;
  return {message_id::Fault(ecu),
          name,
          8,
          ecu,
          slave ? std::span<const Ecu>(kToEcus) : std::span<const Ecu>(kToSlave),
          SendType::kOnChangeCyclicWhileActive,
          milliseconds{100},
          milliseconds{0},
          static_cast<std::uint16_t>(0x0E00U + static_cast<unsigned>(ecu)),
          1,
          kFaultSignals,
          "Active faults of the node: on change, then every 100 ms while any is active"};
}

// ---- THE TABLE: the single source of truth of the vehicle bus --------------------------------
// Each MessageSpec: id, name, dlc, sender, receivers, send type, cycle, timeout, data ID and
// the largest accepted counter step, which is TightestMaxDeltaCounter(cycle, timeout) (checked
// below): 1 for the 10 and 20 ms messages and the fault reports, 2 for the 50 and 100 ms ones.
constexpr std::array kMessages{
    FaultSpec(Ecu::kSlave, "SlaveFault"),
    FaultSpec(Ecu::kSteering, "SteeringFault"),
    FaultSpec(Ecu::kBrake, "BrakeFault"),
    FaultSpec(Ecu::kDrive, "DriveFault"),
    FaultSpec(Ecu::kSensor, "SensorFault"),
    FaultSpec(Ecu::kImu, "ImuFault"),
    MessageSpec{message_id::kSteeringCommand, "SteeringCommand", 5, Ecu::kSlave, kToSteering,
                SendType::kCyclic, milliseconds{10}, milliseconds{50}, 0x0A01, 1,
                kSteeringCommandSignals, "Steering setpoint"},
    MessageSpec{message_id::kBrakeCommand, "BrakeCommand", 4, Ecu::kSlave, kToBrake,
                SendType::kCyclic, milliseconds{10}, milliseconds{50}, 0x0A02, 1,
                kBrakeCommandSignals, "Brake setpoint"},
    MessageSpec{message_id::kDriveCommand, "DriveCommand", 5, Ecu::kSlave, kToDrive,
                SendType::kCyclic, milliseconds{10}, milliseconds{50}, 0x0A03, 1,
                kDriveCommandSignals, "Accelerator and direction"},
    MessageSpec{message_id::kSteeringFeedback, "SteeringFeedback", 6, Ecu::kSteering, kToSlave,
                SendType::kCyclic, milliseconds{10}, milliseconds{50}, 0x0B01, 1,
                kSteeringFeedbackSignals, "Steering actuator state"},
    MessageSpec{message_id::kBrakeFeedback, "BrakeFeedback", 6, Ecu::kBrake, kToSlave,
                SendType::kCyclic, milliseconds{10}, milliseconds{50}, 0x0B02, 1,
                kBrakeFeedbackSignals, "Brake actuator state"},
    MessageSpec{message_id::kDriveFeedback, "DriveFeedback", 6, Ecu::kDrive, kToSlave,
                SendType::kCyclic, milliseconds{10}, milliseconds{50}, 0x0B03, 1,
                kDriveFeedbackSignals, "Traction motor state"},
    MessageSpec{message_id::kBatteryStatus, "BatteryStatus", 7, Ecu::kDrive, kToSlave,
                SendType::kCyclic, milliseconds{100}, milliseconds{300}, 0x0B04, 2,
                kBatteryStatusSignals, "Traction battery"},
    MessageSpec{message_id::kWheelSpeeds, "WheelSpeeds", 8, Ecu::kSensor, kToSlave,
                SendType::kCyclic, milliseconds{10}, milliseconds{50}, 0x0C01, 1,
                kWheelSpeedsSignals, "Wheel speeds"},
    MessageSpec{message_id::kImuSpecificForce, "ImuSpecificForce", 8, Ecu::kImu, kToSlave,
                SendType::kCyclic, milliseconds{10}, milliseconds{50}, 0x0C02, 1,
                kImuSpecificForceSignals, "IMU specific force in the body frame"},
    MessageSpec{message_id::kImuAngularRate, "ImuAngularRate", 8, Ecu::kImu, kToSlave,
                SendType::kCyclic, milliseconds{10}, milliseconds{50}, 0x0C03, 1,
                kImuAngularRateSignals, "IMU angular rate in the body frame"},
    MessageSpec{message_id::kLaserRange, "LaserRange", 4, Ecu::kSensor, kToSlave,
                SendType::kCyclic, milliseconds{20}, milliseconds{100}, 0x0C04, 1,
                kLaserRangeSignals, "Forward laser range finder"},
    MessageSpec{message_id::kUltrasonicRanges, "UltrasonicRanges", 8, Ecu::kSensor, kToSlave,
                SendType::kCyclic, milliseconds{50}, milliseconds{150}, 0x0C05, 2,
                kUltrasonicRangesSignals, "Four ultrasonic range sensors"},
    HeartbeatSpec(Ecu::kSlave, "SlaveHeartbeat"),
    HeartbeatSpec(Ecu::kSteering, "SteeringHeartbeat"),
    HeartbeatSpec(Ecu::kBrake, "BrakeHeartbeat"),
    HeartbeatSpec(Ecu::kDrive, "DriveHeartbeat"),
    HeartbeatSpec(Ecu::kSensor, "SensorHeartbeat"),
    HeartbeatSpec(Ecu::kImu, "ImuHeartbeat"),
};

static_assert(std::all_of(kMessages.begin(), kMessages.end(),
                          [](const MessageSpec& m) {
                            return m.max_delta_counter ==
                                   TightestMaxDeltaCounter(m.cycle, m.timeout);
                          }),
              "every message's counter rule is the tightest its cycle and timeout allow");

static_assert(std::is_sorted(kMessages.begin(), kMessages.end(),
                             [](const MessageSpec& a, const MessageSpec& b) { return a.id < b.id; }),
              "the table is kept in id order");

// ---- the generic codec: the only place where raw values meet physical ones -------------------

constexpr std::size_t kMaxValues = 10;
using Values = std::array<double, kMaxValues>;  // physical values of signals[2..]

constexpr std::size_t kFirstValue = 2;  // signals[0] is the CRC, signals[1] the counter

std::uint64_t Mask(std::uint8_t length) noexcept {
  return length >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << length) - 1U;
}

// The raw range a signal's [min, max] allows (min/max are multiples of the factor, within
// rounding).
std::int64_t RawMin(const SignalSpec& signal) noexcept {
  return static_cast<std::int64_t>(std::ceil((signal.min - signal.offset) / signal.factor - 1e-6));
}
std::int64_t RawMax(const SignalSpec& signal) noexcept {
  return static_cast<std::int64_t>(std::floor((signal.max - signal.offset) / signal.factor + 1e-6));
}

bool ToRaw(const SignalSpec& signal, double physical, std::uint64_t& raw) noexcept {
  if (!std::isfinite(physical) || physical < signal.min || physical > signal.max) {
    return false;
  }
  const std::int64_t scaled = std::llround((physical - signal.offset) / signal.factor);
  const std::int64_t clamped = std::clamp(scaled, RawMin(signal), RawMax(signal));
  raw = static_cast<std::uint64_t>(clamped) & Mask(signal.length);
  return true;
}

std::int64_t SignExtend(const SignalSpec& signal, std::uint64_t raw) noexcept {
  if (!signal.is_signed || signal.length >= 64) {
    return static_cast<std::int64_t>(raw);
  }
  const std::uint64_t sign = std::uint64_t{1} << (signal.length - 1U);
  return static_cast<std::int64_t>((raw ^ sign)) - static_cast<std::int64_t>(sign);
}

std::uint64_t LoadLittleEndian(const CanFrame& frame) noexcept {
  std::uint64_t bits = 0;
  for (std::size_t i = 0; i < CanFrame::kMaxDlc; ++i) {
    bits |= std::uint64_t{frame.data[i]} << (8U * i);
  }
  return bits;
}

std::expected<CanFrame, CodecError> Pack(const MessageSpec& spec, const Values& values,
                                         std::uint8_t counter) noexcept {
  if (counter > kAliveCounterMax) {
    return std::unexpected(CodecError::kInvalidCounter);
  }
  std::uint64_t bits = std::uint64_t{counter} << 8U;
  for (std::size_t i = kFirstValue; i < spec.signals.size(); ++i) {
    const SignalSpec& signal = spec.signals[i];
    std::uint64_t raw = 0;
    if (!ToRaw(signal, values[i - kFirstValue], raw)) {
      return std::unexpected(CodecError::kOutOfRange);
    }
    bits |= raw << signal.start_bit;
  }
  CanFrame frame;
  frame.id = spec.id;
  frame.dlc = spec.dlc;
  for (std::size_t i = 0; i < spec.dlc; ++i) {
    frame.data[i] = static_cast<std::uint8_t>((bits >> (8U * i)) & 0xFFU);
  }
  frame.data[0] = E2eCrc(spec.data_id, std::span(frame.data.data(), spec.dlc));
  return frame;
}

// Checks and unpacks; `counter` is set as soon as the CRC has passed, so that a frame with an
// implausible value still advances the receiver.
std::optional<CodecError> Unpack(const MessageSpec& spec, const CanFrame& frame, Values& values,
                                 std::optional<std::uint8_t>& counter) noexcept {
  if (frame.extended || frame.id != spec.id) {
    return CodecError::kWrongId;
  }
  if (frame.dlc != spec.dlc) {
    return CodecError::kWrongDlc;
  }
  if (frame.data[0] != E2eCrc(spec.data_id, std::span(frame.data.data(), spec.dlc))) {
    return CodecError::kWrongCrc;
  }
  const auto raw_counter = static_cast<std::uint8_t>(frame.data[1] & 0x0FU);
  if (raw_counter > kAliveCounterMax) {
    return CodecError::kInvalidCounter;
  }
  counter = raw_counter;
  const std::uint64_t bits = LoadLittleEndian(frame);
  for (std::size_t i = kFirstValue; i < spec.signals.size(); ++i) {
    const SignalSpec& signal = spec.signals[i];
    const std::int64_t raw = SignExtend(signal, (bits >> signal.start_bit) & Mask(signal.length));
    if (raw < RawMin(signal) || raw > RawMax(signal)) {
      return CodecError::kOutOfRange;
    }
    values[i - kFirstValue] = static_cast<double>(raw) * signal.factor + signal.offset;
  }
  return std::nullopt;
}

// ---- per-message mapping between the typed struct and the table's value order ---------------

const MessageSpec* Exact(std::uint32_t id) noexcept { return FindMessage(id); }

double B(bool flag) noexcept { return flag ? 1.0 : 0.0; }
bool Bit(double value) noexcept { return value != 0.0; }
template <class Enum>
Enum E(double value) noexcept {
  return static_cast<Enum>(static_cast<std::uint8_t>(value));
}
template <class Enum>
double D(Enum value) noexcept {
  return static_cast<double>(static_cast<std::uint8_t>(value));
}
// A range reading: an invalid one is sent as 0.
double Range(const RangeReading& reading) noexcept { return reading.valid ? reading.range_m : 0.0; }
RangeReading Reading(double valid, double range_m) noexcept {
  return Bit(valid) ? RangeReading{true, range_m} : RangeReading{false, 0.0};
}

bool IsNode(std::uint32_t id, std::uint32_t base) noexcept {
  return id > base && id <= base + static_cast<std::uint32_t>(Ecu::kImu);
}

template <class Message>
struct Traits;

template <>
struct Traits<SteeringCommand> {
  static const MessageSpec* Spec(const SteeringCommand&) noexcept {
    return Exact(message_id::kSteeringCommand);
  }
  static bool Accepts(std::uint32_t id) noexcept { return id == message_id::kSteeringCommand; }
  static Values ToValues(const SteeringCommand& m) noexcept {
    return {B(m.enable), m.road_wheel_angle_rad, m.max_rate_radps};
  }
  static SteeringCommand FromValues(const MessageSpec&, const Values& v) noexcept {
    return {Bit(v[0]), v[1], v[2]};
  }
};

template <>
struct Traits<BrakeCommand> {
  static const MessageSpec* Spec(const BrakeCommand&) noexcept {
    return Exact(message_id::kBrakeCommand);
  }
  static bool Accepts(std::uint32_t id) noexcept { return id == message_id::kBrakeCommand; }
  static Values ToValues(const BrakeCommand& m) noexcept {
    return {B(m.enable), B(m.emergency_brake), m.cable_position_m};
  }
  static BrakeCommand FromValues(const MessageSpec&, const Values& v) noexcept {
    return {Bit(v[0]), Bit(v[1]), v[2]};
  }
};

template <>
struct Traits<DriveCommand> {
  static const MessageSpec* Spec(const DriveCommand&) noexcept {
    return Exact(message_id::kDriveCommand);
  }
  static bool Accepts(std::uint32_t id) noexcept { return id == message_id::kDriveCommand; }
  static Values ToValues(const DriveCommand& m) noexcept {
    return {B(m.enable), D(m.direction), m.accelerator, m.speed_limit_mps};
  }
  static DriveCommand FromValues(const MessageSpec&, const Values& v) noexcept {
    return {Bit(v[0]), E<DriveDirection>(v[1]), v[2], v[3]};
  }
};

template <>
struct Traits<SteeringFeedback> {
  static const MessageSpec* Spec(const SteeringFeedback&) noexcept {
    return Exact(message_id::kSteeringFeedback);
  }
  static bool Accepts(std::uint32_t id) noexcept { return id == message_id::kSteeringFeedback; }
  static Values ToValues(const SteeringFeedback& m) noexcept {
    return {B(m.enabled), B(m.fault), m.road_wheel_angle_rad, m.motor_current_a};
  }
  static SteeringFeedback FromValues(const MessageSpec&, const Values& v) noexcept {
    return {Bit(v[0]), Bit(v[1]), v[2], v[3]};
  }
};

template <>
struct Traits<BrakeFeedback> {
  static const MessageSpec* Spec(const BrakeFeedback&) noexcept {
    return Exact(message_id::kBrakeFeedback);
  }
  static bool Accepts(std::uint32_t id) noexcept { return id == message_id::kBrakeFeedback; }
  static Values ToValues(const BrakeFeedback& m) noexcept {
    return {B(m.enabled), B(m.fault), m.cable_position_m, m.motor_current_a};
  }
  static BrakeFeedback FromValues(const MessageSpec&, const Values& v) noexcept {
    return {Bit(v[0]), Bit(v[1]), v[2], v[3]};
  }
};

template <>
struct Traits<DriveFeedback> {
  static const MessageSpec* Spec(const DriveFeedback&) noexcept {
    return Exact(message_id::kDriveFeedback);
  }
  static bool Accepts(std::uint32_t id) noexcept { return id == message_id::kDriveFeedback; }
  static Values ToValues(const DriveFeedback& m) noexcept {
    return {B(m.enabled), B(m.fault), D(m.direction), m.motor_speed_radps, m.motor_current_a};
  }
  static DriveFeedback FromValues(const MessageSpec&, const Values& v) noexcept {
    return {Bit(v[0]), Bit(v[1]), E<DriveDirection>(v[2]), v[3], v[4]};
  }
};

template <>
struct Traits<BatteryStatus> {
  static const MessageSpec* Spec(const BatteryStatus&) noexcept {
    return Exact(message_id::kBatteryStatus);
  }
  static bool Accepts(std::uint32_t id) noexcept { return id == message_id::kBatteryStatus; }
  static Values ToValues(const BatteryStatus& m) noexcept {
    return {m.voltage_v, m.current_a, m.state_of_charge};
  }
  static BatteryStatus FromValues(const MessageSpec&, const Values& v) noexcept {
    return {v[0], v[1], v[2]};
  }
};

template <>
struct Traits<WheelSpeeds> {
  static const MessageSpec* Spec(const WheelSpeeds&) noexcept {
    return Exact(message_id::kWheelSpeeds);
  }
  static bool Accepts(std::uint32_t id) noexcept { return id == message_id::kWheelSpeeds; }
  static Values ToValues(const WheelSpeeds& m) noexcept {
    return {m.front_left_mps, m.front_right_mps, m.rear_left_mps, m.rear_right_mps};
  }
  static WheelSpeeds FromValues(const MessageSpec&, const Values& v) noexcept {
    return {v[0], v[1], v[2], v[3]};
  }
};

template <>
struct Traits<ImuSpecificForce> {
  static const MessageSpec* Spec(const ImuSpecificForce&) noexcept {
    return Exact(message_id::kImuSpecificForce);
  }
  static bool Accepts(std::uint32_t id) noexcept { return id == message_id::kImuSpecificForce; }
  static Values ToValues(const ImuSpecificForce& m) noexcept {
    return {B(m.valid), m.f_x_mps2, m.f_y_mps2, m.f_z_mps2};
  }
  static ImuSpecificForce FromValues(const MessageSpec&, const Values& v) noexcept {
    return {Bit(v[0]), v[1], v[2], v[3]};
  }
};

template <>
struct Traits<ImuAngularRate> {
  static const MessageSpec* Spec(const ImuAngularRate&) noexcept {
    return Exact(message_id::kImuAngularRate);
  }
  static bool Accepts(std::uint32_t id) noexcept { return id == message_id::kImuAngularRate; }
  static Values ToValues(const ImuAngularRate& m) noexcept {
    return {B(m.valid), m.w_x_radps, m.w_y_radps, m.w_z_radps};
  }
  static ImuAngularRate FromValues(const MessageSpec&, const Values& v) noexcept {
    return {Bit(v[0]), v[1], v[2], v[3]};
  }
};

template <>
struct Traits<LaserRange> {
  static const MessageSpec* Spec(const LaserRange&) noexcept {
    return Exact(message_id::kLaserRange);
  }
  static bool Accepts(std::uint32_t id) noexcept { return id == message_id::kLaserRange; }
  static Values ToValues(const LaserRange& m) noexcept {
    return {B(m.forward.valid), Range(m.forward)};
  }
  static LaserRange FromValues(const MessageSpec&, const Values& v) noexcept {
    return {Reading(v[0], v[1])};
  }
};

template <>
struct Traits<UltrasonicRanges> {
  static const MessageSpec* Spec(const UltrasonicRanges&) noexcept {
    return Exact(message_id::kUltrasonicRanges);
  }
  static bool Accepts(std::uint32_t id) noexcept { return id == message_id::kUltrasonicRanges; }
  static Values ToValues(const UltrasonicRanges& m) noexcept {
    return {B(m.front_left.valid), Range(m.front_left),  B(m.front_right.valid),
            Range(m.front_right),  B(m.rear_left.valid), Range(m.rear_left),
            B(m.rear_right.valid), Range(m.rear_right)};
  }
  static UltrasonicRanges FromValues(const MessageSpec&, const Values& v) noexcept {
    return {Reading(v[0], v[1]), Reading(v[2], v[3]), Reading(v[4], v[5]), Reading(v[6], v[7])};
  }
};

template <>
struct Traits<Heartbeat> {
  static const MessageSpec* Spec(const Heartbeat& m) noexcept {
    return Exact(message_id::Heartbeat(m.ecu));
  }
  static bool Accepts(std::uint32_t id) noexcept {
    return IsNode(id, message_id::kHeartbeatBase);
  }
  static Values ToValues(const Heartbeat& m) noexcept { return {D(m.state), m.uptime_s}; }
  static Heartbeat FromValues(const MessageSpec& spec, const Values& v) noexcept {
    return {spec.sender, E<EcuState>(v[0]), v[1]};
  }
};

template <>
struct Traits<FaultReport> {
  static const MessageSpec* Spec(const FaultReport& m) noexcept {
    return Exact(message_id::Fault(m.ecu));
  }
  static bool Accepts(std::uint32_t id) noexcept { return IsNode(id, message_id::kFaultBase); }
  static Values ToValues(const FaultReport& m) noexcept {
    return {D(m.severity), static_cast<double>(m.active_faults), static_cast<double>(m.fault_code)};
  }
  static FaultReport FromValues(const MessageSpec& spec, const Values& v) noexcept {
    return {spec.sender, E<FaultSeverity>(v[0]), static_cast<std::uint32_t>(v[1]),
            static_cast<std::uint16_t>(v[2])};
  }
};

}  // namespace

std::string_view DbcNodeName(Ecu ecu) noexcept {
  switch (ecu) {
    case Ecu::kSlave: return "SLAVE";
    case Ecu::kSteering: return "STEER";
    case Ecu::kBrake: return "BRAKE";
    case Ecu::kDrive: return "DRIVE";
    case Ecu::kSensor: return "SENSOR";
    case Ecu::kImu: return "IMU";
  }
  return "Vector__XXX";
}

std::span<const MessageSpec> VehicleMessages() noexcept { return kMessages; }

const MessageSpec* FindMessage(std::uint32_t id) noexcept {
  const auto* it = std::lower_bound(
      kMessages.begin(), kMessages.end(), id,
      [](const MessageSpec& spec, std::uint32_t wanted) { return spec.id < wanted; });
  return it != kMessages.end() && it->id == id ? &*it : nullptr;
}

const SignalSpec* FindSignal(std::uint32_t id, std::string_view name) noexcept {
  const MessageSpec* message = FindMessage(id);
  if (message == nullptr) return nullptr;
  const auto it = std::find_if(message->signals.begin(), message->signals.end(),
                               [name](const SignalSpec& signal) { return signal.name == name; });
  return it != message->signals.end() ? &*it : nullptr;
}

std::string CounterRuleText(const MessageSpec& message) {
  const unsigned max_delta = message.max_delta_counter;
  std::string text = "Receiver's counter rule: ";
  if (max_delta == 1) {
    text += "exactly +1 per frame";
  } else {
    text += "+1, or +" + std::to_string(max_delta) + " with " +
            (max_delta == 2 ? std::string("one lost frame")
                            : "up to " + std::to_string(max_delta - 1) + " lost frames") +
            " (" + std::to_string(message.cycle.count()) + " ms cycle, " +
            std::to_string(message.timeout.count()) + " ms timeout)";
  }
  text += "; the same counter with the same bytes is a repeat, with other bytes a conflict (the "
          "stream is dropped until two frames follow each other), a larger jump or an older "
          "counter is a wrong sequence (resynchronised, not used); none of them is new data.";
  return text;
}

E2eReceiver MakeE2eReceiver(std::uint32_t id) noexcept {
  const MessageSpec* spec = FindMessage(id);
  TELEOP_DEMAND(spec != nullptr, "MakeE2eReceiver: the id is not a vehicle message");
  return E2eReceiver(spec->max_delta_counter);
}

std::vector<CanFilter> ReceiveFiltersFor(Ecu ecu) {
  std::vector<CanFilter> filters;
  for (const MessageSpec& message : kMessages) {
    if (std::find(message.receivers.begin(), message.receivers.end(), ecu) !=
        message.receivers.end()) {
      filters.push_back(CanFilter::Standard(message.id));
    }
  }
  return filters;
}

std::string_view ToString(CodecError error) noexcept {
  switch (error) {
    case CodecError::kWrongId: return "wrong id";
    case CodecError::kWrongDlc: return "wrong dlc";
    case CodecError::kWrongCrc: return "wrong CRC";
    case CodecError::kInvalidCounter: return "invalid alive counter";
    case CodecError::kOutOfRange: return "value out of range";
  }
  return "unknown";
}

template <VehicleMessage Message>
std::expected<CanFrame, CodecError> Encode(const Message& message, std::uint8_t counter) noexcept {
  const MessageSpec* spec = Traits<Message>::Spec(message);
  if (spec == nullptr) {
    return std::unexpected(CodecError::kWrongId);  // a node id outside the Ecu enumeration
  }
  return Pack(*spec, Traits<Message>::ToValues(message), counter);
}

template <VehicleMessage Message>
std::expected<Decoded<Message>, CodecError> Decode(const CanFrame& frame) noexcept {
  const MessageSpec* spec = Traits<Message>::Accepts(frame.id) ? FindMessage(frame.id) : nullptr;
  if (spec == nullptr || frame.extended) {
    return std::unexpected(CodecError::kWrongId);
  }
  Values values{};
  std::optional<std::uint8_t> counter;
  if (const std::optional<CodecError> error = Unpack(*spec, frame, values, counter)) {
    return std::unexpected(*error);
  }
  return Decoded<Message>{Traits<Message>::FromValues(*spec, values), *counter};
}

template <VehicleMessage Message>
Checked<Message> DecodeChecked(const CanFrame& frame, E2eReceiver& receiver) noexcept {
  Checked<Message> result;
  const MessageSpec* spec = Traits<Message>::Accepts(frame.id) ? FindMessage(frame.id) : nullptr;
  if (spec == nullptr || frame.extended) {
    result.error = CodecError::kWrongId;
    return result;
  }
  Values values{};
  std::optional<std::uint8_t> counter;
  result.error = Unpack(*spec, frame, values, counter);
  if (!counter) {
    result.e2e = receiver.RecordError();
    return result;
  }
  result.e2e = receiver.Check(*counter, LoadLittleEndian(frame));
  if (!result.error) {
    result.message = Traits<Message>::FromValues(*spec, values);
  }
  return result;
}

#define TELEOP_CAN_INSTANTIATE(Message)                                                       \
  template std::expected<CanFrame, CodecError> Encode<Message>(const Message&,                \
                                                               std::uint8_t) noexcept;        \
  template std::expected<Decoded<Message>, CodecError> Decode<Message>(const CanFrame&) noexcept; \
  template Checked<Message> DecodeChecked<Message>(const CanFrame&, E2eReceiver&) noexcept;

TELEOP_CAN_INSTANTIATE(SteeringCommand)
TELEOP_CAN_INSTANTIATE(BrakeCommand)
TELEOP_CAN_INSTANTIATE(DriveCommand)
TELEOP_CAN_INSTANTIATE(SteeringFeedback)
TELEOP_CAN_INSTANTIATE(BrakeFeedback)
TELEOP_CAN_INSTANTIATE(DriveFeedback)
TELEOP_CAN_INSTANTIATE(BatteryStatus)
TELEOP_CAN_INSTANTIATE(WheelSpeeds)
TELEOP_CAN_INSTANTIATE(ImuSpecificForce)
TELEOP_CAN_INSTANTIATE(ImuAngularRate)
TELEOP_CAN_INSTANTIATE(LaserRange)
TELEOP_CAN_INSTANTIATE(UltrasonicRanges)
TELEOP_CAN_INSTANTIATE(Heartbeat)
TELEOP_CAN_INSTANTIATE(FaultReport)
#undef TELEOP_CAN_INSTANTIATE

}  // namespace teleop::can
