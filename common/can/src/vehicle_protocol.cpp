#include "teleop/can/vehicle_protocol.hpp"

#include "teleop/core/demand.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace teleop::can {

namespace {

using std::chrono::milliseconds;

// ---- signals shared by the messages ---------------------------------------------------------

// Every one-bit flag names both of its values, so that CAN tools show words rather than 0/1.
constexpr std::array<ValueName, 2> kEnableNames{ValueName{0, "disabled"}, ValueName{1, "enabled"}};
constexpr std::array<ValueName, 2> kFaultFlagNames{ValueName{0, "ok"}, ValueName{1, "fault"}};
constexpr std::array<ValueName, 2> kValidNames{ValueName{0, "invalid"}, ValueName{1, "valid"}};
constexpr std::array<ValueName, 2> kActiveNames{ValueName{0, "inactive"}, ValueName{1, "active"}};

// A one-bit flag at `bit`: raw 0 or 1, no unit, both values named.
constexpr SignalSpec FlagSignal(std::string_view name, std::uint8_t bit, std::string_view comment,
                                std::span<const ValueName> value_names) {
  return {.name = name, .start_bit = bit, .length = 1, .min = 0.0, .max = 1.0,
          .comment = comment, .value_names = value_names};
}

constexpr SignalSpec kCrcSignal{
    .name = "crc", .start_bit = 0, .length = 8, .min = 0.0, .max = 255.0,
    .comment = "CRC-8 SAE J1850 (poly 0x1D, init 0xFF, xor-out 0xFF) over the data ID (low byte, "
               "high byte) and bytes 1..dlc-1"};
constexpr SignalSpec kAliveCounterSignal{
    .name = "alive_counter", .start_bit = 8, .length = 4, .min = 0.0, .max = 14.0,
    .comment =
        "Alive counter 0..14, +1 per frame; the message's comment states the receiver's rule"};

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
    kCrcSignal, kAliveCounterSignal,
    FlagSignal("enable", 12, "1: hold the angle; 0: motor off", kEnableNames),
    SignalSpec{.name = "road_wheel_angle_rad", .start_bit = 16, .length = 16, .is_signed = true,
               .factor = 0.0001, .min = -0.55, .max = 0.55, .unit = "rad",
               .comment = "Road-wheel angle to hold, positive left"},
    SignalSpec{.name = "max_rate_radps", .start_bit = 32, .length = 8, .factor = 0.01,
               .min = 0.0, .max = 2.0, .unit = "rad/s",
               .comment = "Rate limit of the road-wheel angle"}};

constexpr std::array kBrakeCommandSignals{
    kCrcSignal, kAliveCounterSignal,
    FlagSignal("enable", 12, "1: hold the position; 0: motor off (cable released)", kEnableNames),
    FlagSignal("emergency_brake", 13, "1: pull to full stroke at once", kActiveNames),
    SignalSpec{.name = "cable_position_m", .start_bit = 16, .length = 16, .factor = 0.00001,
               .min = 0.0, .max = 0.05, .unit = "m",
               .comment = "Brake cable position to hold, 0 = released"}};

constexpr std::array kDriveCommandSignals{
    kCrcSignal, kAliveCounterSignal,
    FlagSignal("enable", 12, "1: drive; 0: no torque", kEnableNames),
    SignalSpec{.name = "direction", .start_bit = 13, .length = 2, .min = 0.0, .max = 2.0,
               .comment = "Direction selector", .value_names = kDirectionNames},
    SignalSpec{.name = "accelerator", .start_bit = 16, .length = 16, .factor = 0.0001,
               .min = 0.0, .max = 1.0, .comment = "Accelerator, fraction of full throttle"},
    SignalSpec{.name = "speed_limit_mps", .start_bit = 32, .length = 8, .factor = 0.05,
               .min = 0.0, .max = 6.0, .unit = "m/s",
               .comment = "The motor controller cuts throttle above this speed"}};

constexpr std::array kSteeringFeedbackSignals{
    kCrcSignal, kAliveCounterSignal,
    FlagSignal("enabled", 12, "The steering motor is enabled", kEnableNames),
    FlagSignal("fault", 13, "The steering ECU has an active fault", kFaultFlagNames),
    SignalSpec{.name = "road_wheel_angle_rad", .start_bit = 16, .length = 16, .is_signed = true,
               .factor = 0.0001, .min = -0.6, .max = 0.6, .unit = "rad",
               .comment = "Measured road-wheel angle, positive left"},
    SignalSpec{.name = "motor_current_a", .start_bit = 32, .length = 16, .is_signed = true,
               .factor = 0.01, .min = -50.0, .max = 50.0, .unit = "A",
               .comment = "Steering motor current"}};

constexpr std::array kBrakeFeedbackSignals{
    kCrcSignal, kAliveCounterSignal,
    FlagSignal("enabled", 12, "The brake motor is enabled", kEnableNames),
    FlagSignal("fault", 13, "The brake ECU has an active fault", kFaultFlagNames),
    SignalSpec{.name = "cable_position_m", .start_bit = 16, .length = 16, .factor = 0.00001,
               .min = 0.0, .max = 0.06, .unit = "m", .comment = "Measured cable position"},
    SignalSpec{.name = "motor_current_a", .start_bit = 32, .length = 16, .is_signed = true,
               .factor = 0.01, .min = -50.0, .max = 50.0, .unit = "A",
               .comment = "Brake motor current"}};

constexpr std::array kDriveFeedbackSignals{
    kCrcSignal, kAliveCounterSignal,
    FlagSignal("enabled", 12, "The motor controller is enabled", kEnableNames),
    FlagSignal("fault", 13, "The motor controller has an active fault", kFaultFlagNames),
    SignalSpec{.name = "direction", .start_bit = 14, .length = 2, .min = 0.0, .max = 2.0,
               .comment = "Engaged direction", .value_names = kDirectionNames},
    SignalSpec{.name = "motor_speed_radps", .start_bit = 16, .length = 16, .is_signed = true,
               .factor = 0.02, .min = -400.0, .max = 400.0, .unit = "rad/s",
               .comment = "Traction motor speed, positive forward (2800 rpm = 293 rad/s)"},
    SignalSpec{.name = "motor_current_a", .start_bit = 32, .length = 16, .is_signed = true,
               .factor = 0.01, .min = -300.0, .max = 300.0, .unit = "A",
               .comment = "Traction motor current, negative when regenerating"}};

constexpr std::array kBatteryStatusSignals{
    kCrcSignal, kAliveCounterSignal,
    SignalSpec{.name = "voltage_v", .start_bit = 16, .length = 16, .factor = 0.01, .min = 0.0,
               .max = 70.0, .unit = "V", .comment = "Traction battery voltage (48 V nominal)"},
    SignalSpec{.name = "current_a", .start_bit = 32, .length = 16, .is_signed = true,
               .factor = 0.01, .min = -300.0, .max = 300.0, .unit = "A",
               .comment = "Traction battery current, positive discharging"},
    SignalSpec{.name = "state_of_charge", .start_bit = 48, .length = 8, .factor = 0.005,
               .min = 0.0, .max = 1.0, .comment = "State of charge, fraction"}};

// The four wheels share their scaling; only the name and the position differ.
constexpr SignalSpec WheelSpeedSignal(std::string_view name, std::uint8_t start_bit) {
  return {.name = name, .start_bit = start_bit, .length = 12, .is_signed = true, .factor = 0.005,
          .min = -8.0, .max = 8.0, .unit = "m/s", .comment = "Wheel speed at the rolling radius"};
}
constexpr std::array kWheelSpeedsSignals{
    kCrcSignal, kAliveCounterSignal, WheelSpeedSignal("front_left_mps", 12),
    WheelSpeedSignal("front_right_mps", 24), WheelSpeedSignal("rear_left_mps", 36),
    WheelSpeedSignal("rear_right_mps", 48)};

constexpr std::array kImuSpecificForceSignals{
    kCrcSignal, kAliveCounterSignal,
    FlagSignal("valid", 12, "The IMU's self-test passes", kValidNames),
    SignalSpec{.name = "f_x_mps2", .start_bit = 16, .length = 16, .is_signed = true,
               .factor = 0.001, .min = -30.0, .max = 30.0, .unit = "m/s^2",
               .comment = "Specific force along x of V (forward)"},
    SignalSpec{.name = "f_y_mps2", .start_bit = 32, .length = 16, .is_signed = true,
               .factor = 0.001, .min = -30.0, .max = 30.0, .unit = "m/s^2",
               .comment = "Specific force along y of V (left)"},
    SignalSpec{.name = "f_z_mps2", .start_bit = 48, .length = 16, .is_signed = true,
               .factor = 0.001, .min = -30.0, .max = 30.0, .unit = "m/s^2",
               .comment = "Specific force along z of V (up)"}};

constexpr std::array kImuAngularRateSignals{
    kCrcSignal, kAliveCounterSignal,
    FlagSignal("valid", 12, "The IMU's self-test passes", kValidNames),
    SignalSpec{.name = "w_x_radps", .start_bit = 16, .length = 16, .is_signed = true,
               .factor = 0.0002, .min = -6.5, .max = 6.5, .unit = "rad/s",
               .comment = "Angular rate about x of V"},
    SignalSpec{.name = "w_y_radps", .start_bit = 32, .length = 16, .is_signed = true,
               .factor = 0.0002, .min = -6.5, .max = 6.5, .unit = "rad/s",
               .comment = "Angular rate about y of V"},
    SignalSpec{.name = "w_z_radps", .start_bit = 48, .length = 16, .is_signed = true,
               .factor = 0.0002, .min = -6.5, .max = 6.5, .unit = "rad/s",
               .comment = "Angular rate about z of V"}};

constexpr std::array kLaserRangeSignals{
    kCrcSignal, kAliveCounterSignal,
    FlagSignal("forward_valid", 12, "0: no echo within range, range reads 0", kValidNames),
    SignalSpec{.name = "forward_range_m", .start_bit = 16, .length = 16, .factor = 0.001,
               .min = 0.0, .max = 60.0, .unit = "m", .comment = "Forward laser range"}};

// The four ultrasonic sensors share their scaling; each has a validity flag in byte 1.
constexpr SignalSpec UltrasonicValidSignal(std::string_view name, std::uint8_t bit) {
  return FlagSignal(name, bit, "0: no echo within 5 m, range reads 0", kValidNames);
}
constexpr SignalSpec UltrasonicRangeSignal(std::string_view name, std::uint8_t start_bit,
                                           std::string_view comment) {
  return {.name = name, .start_bit = start_bit, .length = 12, .factor = 0.002, .min = 0.0,
          .max = 5.0, .unit = "m", .comment = comment};
}
constexpr std::array kUltrasonicRangesSignals{
    kCrcSignal,
    kAliveCounterSignal,
    UltrasonicValidSignal("front_left_valid", 12),
    UltrasonicRangeSignal("front_left_range_m", 16, "Ultrasonic range, front left"),
    UltrasonicValidSignal("front_right_valid", 13),
    UltrasonicRangeSignal("front_right_range_m", 28, "Ultrasonic range, front right"),
    UltrasonicValidSignal("rear_left_valid", 14),
    UltrasonicRangeSignal("rear_left_range_m", 40, "Ultrasonic range, rear left"),
    UltrasonicValidSignal("rear_right_valid", 15),
    UltrasonicRangeSignal("rear_right_range_m", 52, "Ultrasonic range, rear right")};

constexpr std::array kHeartbeatSignals{
    kCrcSignal, kAliveCounterSignal,
    SignalSpec{.name = "ecu_state", .start_bit = 12, .length = 4, .min = 0.0, .max = 4.0,
               .comment = "State of the sending node", .value_names = kEcuStateNames},
    SignalSpec{.name = "uptime_s", .start_bit = 16, .length = 16, .min = 0.0, .max = 65535.0,
               .unit = "s", .comment = "Whole seconds since the node started"}};

constexpr std::array kFaultSignals{
    kCrcSignal, kAliveCounterSignal,
    SignalSpec{.name = "severity", .start_bit = 12, .length = 2, .min = 0.0, .max = 3.0,
               .comment = "Worst active fault", .value_names = kSeverityNames},
    SignalSpec{.name = "active_faults", .start_bit = 16, .length = 32, .min = 0.0,
               .max = 4294967295.0,
               .comment = "Bit flags: 0 supply voltage, 1 overtemperature, 2 overcurrent, "
                          "3 sensor, 4 command timeout, 5 command E2E error, 6 position error, "
                          "7 internal",
               .value_names = kFaultBitNames},
    SignalSpec{.name = "fault_code", .start_bit = 48, .length = 16, .min = 0.0, .max = 65535.0,
               .comment = "Most recent fault, node-specific"}};

// ---- receivers -------------------------------------------------------------------------------

constexpr std::array kToSlave{Ecu::kSlave};
constexpr std::array kToSteering{Ecu::kSteering};
constexpr std::array kToBrake{Ecu::kBrake};
constexpr std::array kToDrive{Ecu::kDrive};
constexpr std::array kToEcus{Ecu::kSteering, Ecu::kBrake, Ecu::kDrive, Ecu::kSensor, Ecu::kImu};

// The slave's per-node messages go to every ECU, an ECU's to the slave.
constexpr std::span<const Ecu> PerNodeReceivers(Ecu sender) {
  return sender == Ecu::kSlave ? std::span<const Ecu>(kToEcus) : std::span<const Ecu>(kToSlave);
}

// The heartbeat of `ecu`, one per node (id 0x700 + node id, data ID 0x0D00 + node id).
constexpr MessageSpec HeartbeatMessage(Ecu ecu, std::string_view name) {
  return {.id = message_id::Heartbeat(ecu),
          .name = name,
          .dlc = 4,
          .sender = ecu,
          .receivers = PerNodeReceivers(ecu),
          .send_type = SendType::kCyclic,
          .cycle = milliseconds{100},
          .timeout = milliseconds{300},
          .data_id = static_cast<std::uint16_t>(0x0D00U + static_cast<unsigned>(ecu)),
          .max_delta_counter = 2,
          .signals = kHeartbeatSignals,
          .comment = "Node alive and its state"};
}

// The fault report of `ecu`, one per node (id 0x080 + node id, data ID 0x0E00 + node id).
constexpr MessageSpec FaultMessage(Ecu ecu, std::string_view name) {
  return {.id = message_id::Fault(ecu),
          .name = name,
          .dlc = 8,
          .sender = ecu,
          .receivers = PerNodeReceivers(ecu),
          .send_type = SendType::kOnChangeCyclicWhileActive,
          .cycle = milliseconds{100},
          .timeout = milliseconds{0},
          .data_id = static_cast<std::uint16_t>(0x0E00U + static_cast<unsigned>(ecu)),
          .max_delta_counter = 1,
          .signals = kFaultSignals,
          .comment = "Active faults of the node: on change, then every 100 ms while any is active"};
}

// ---- THE TABLE: the single source of truth of the vehicle bus --------------------------------
// The largest accepted counter step of each message is TightestMaxDeltaCounter(cycle, timeout)
// (checked below): 1 for the 10 and 20 ms messages and the fault reports, 2 for the 50 and
// 100 ms ones.
constexpr std::array kMessages{
    FaultMessage(Ecu::kSlave, "SlaveFault"),
    FaultMessage(Ecu::kSteering, "SteeringFault"),
    FaultMessage(Ecu::kBrake, "BrakeFault"),
    FaultMessage(Ecu::kDrive, "DriveFault"),
    FaultMessage(Ecu::kSensor, "SensorFault"),
    FaultMessage(Ecu::kImu, "ImuFault"),
    MessageSpec{.id = message_id::kSteeringCommand, .name = "SteeringCommand", .dlc = 5,
                .sender = Ecu::kSlave, .receivers = kToSteering, .send_type = SendType::kCyclic,
                .cycle = milliseconds{10}, .timeout = milliseconds{50}, .data_id = 0x0A01,
                .max_delta_counter = 1, .signals = kSteeringCommandSignals,
                .comment = "Steering setpoint"},
    MessageSpec{.id = message_id::kBrakeCommand, .name = "BrakeCommand", .dlc = 4,
                .sender = Ecu::kSlave, .receivers = kToBrake, .send_type = SendType::kCyclic,
                .cycle = milliseconds{10}, .timeout = milliseconds{50}, .data_id = 0x0A02,
                .max_delta_counter = 1, .signals = kBrakeCommandSignals,
                .comment = "Brake setpoint"},
    MessageSpec{.id = message_id::kDriveCommand, .name = "DriveCommand", .dlc = 5,
                .sender = Ecu::kSlave, .receivers = kToDrive, .send_type = SendType::kCyclic,
                .cycle = milliseconds{10}, .timeout = milliseconds{50}, .data_id = 0x0A03,
                .max_delta_counter = 1, .signals = kDriveCommandSignals,
                .comment = "Accelerator and direction"},
    MessageSpec{.id = message_id::kSteeringFeedback, .name = "SteeringFeedback", .dlc = 6,
                .sender = Ecu::kSteering, .receivers = kToSlave, .send_type = SendType::kCyclic,
                .cycle = milliseconds{10}, .timeout = milliseconds{50}, .data_id = 0x0B01,
                .max_delta_counter = 1, .signals = kSteeringFeedbackSignals,
                .comment = "Steering actuator state"},
    MessageSpec{.id = message_id::kBrakeFeedback, .name = "BrakeFeedback", .dlc = 6,
                .sender = Ecu::kBrake, .receivers = kToSlave, .send_type = SendType::kCyclic,
                .cycle = milliseconds{10}, .timeout = milliseconds{50}, .data_id = 0x0B02,
                .max_delta_counter = 1, .signals = kBrakeFeedbackSignals,
                .comment = "Brake actuator state"},
    MessageSpec{.id = message_id::kDriveFeedback, .name = "DriveFeedback", .dlc = 6,
                .sender = Ecu::kDrive, .receivers = kToSlave, .send_type = SendType::kCyclic,
                .cycle = milliseconds{10}, .timeout = milliseconds{50}, .data_id = 0x0B03,
                .max_delta_counter = 1, .signals = kDriveFeedbackSignals,
                .comment = "Traction motor state"},
    MessageSpec{.id = message_id::kBatteryStatus, .name = "BatteryStatus", .dlc = 7,
                .sender = Ecu::kDrive, .receivers = kToSlave, .send_type = SendType::kCyclic,
                .cycle = milliseconds{100}, .timeout = milliseconds{300}, .data_id = 0x0B04,
                .max_delta_counter = 2, .signals = kBatteryStatusSignals,
                .comment = "Traction battery"},
    MessageSpec{.id = message_id::kWheelSpeeds, .name = "WheelSpeeds", .dlc = 8,
                .sender = Ecu::kSensor, .receivers = kToSlave, .send_type = SendType::kCyclic,
                .cycle = milliseconds{10}, .timeout = milliseconds{50}, .data_id = 0x0C01,
                .max_delta_counter = 1, .signals = kWheelSpeedsSignals,
                .comment = "Wheel speeds"},
    MessageSpec{.id = message_id::kImuSpecificForce, .name = "ImuSpecificForce", .dlc = 8,
                .sender = Ecu::kImu, .receivers = kToSlave, .send_type = SendType::kCyclic,
                .cycle = milliseconds{10}, .timeout = milliseconds{50}, .data_id = 0x0C02,
                .max_delta_counter = 1, .signals = kImuSpecificForceSignals,
                .comment = "IMU specific force in the body frame"},
    MessageSpec{.id = message_id::kImuAngularRate, .name = "ImuAngularRate", .dlc = 8,
                .sender = Ecu::kImu, .receivers = kToSlave, .send_type = SendType::kCyclic,
                .cycle = milliseconds{10}, .timeout = milliseconds{50}, .data_id = 0x0C03,
                .max_delta_counter = 1, .signals = kImuAngularRateSignals,
                .comment = "IMU angular rate in the body frame"},
    MessageSpec{.id = message_id::kLaserRange, .name = "LaserRange", .dlc = 4,
                .sender = Ecu::kSensor, .receivers = kToSlave, .send_type = SendType::kCyclic,
                .cycle = milliseconds{20}, .timeout = milliseconds{100}, .data_id = 0x0C04,
                .max_delta_counter = 1, .signals = kLaserRangeSignals,
                .comment = "Forward laser range finder"},
    MessageSpec{.id = message_id::kUltrasonicRanges, .name = "UltrasonicRanges", .dlc = 8,
                .sender = Ecu::kSensor, .receivers = kToSlave, .send_type = SendType::kCyclic,
                .cycle = milliseconds{50}, .timeout = milliseconds{150}, .data_id = 0x0C05,
                .max_delta_counter = 2, .signals = kUltrasonicRangesSignals,
                .comment = "Four ultrasonic range sensors"},
    HeartbeatMessage(Ecu::kSlave, "SlaveHeartbeat"),
    HeartbeatMessage(Ecu::kSteering, "SteeringHeartbeat"),
    HeartbeatMessage(Ecu::kBrake, "BrakeHeartbeat"),
    HeartbeatMessage(Ecu::kDrive, "DriveHeartbeat"),
    HeartbeatMessage(Ecu::kSensor, "SensorHeartbeat"),
    HeartbeatMessage(Ecu::kImu, "ImuHeartbeat"),
};

static_assert(std::all_of(kMessages.begin(), kMessages.end(),
                          [](const MessageSpec& message) {
                            return message.max_delta_counter ==
                                   TightestMaxDeltaCounter(message.cycle, message.timeout);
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
                                         std::uint8_t counter, std::uint8_t epoch) noexcept {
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
  frame.data[0] = E2eCrc(spec.data_id, epoch, std::span(frame.data.data(), spec.dlc));
  return frame;
}

// The alive counter of a frame (the low nibble of byte 1).
std::uint8_t CounterOf(const CanFrame& frame) noexcept {
  return static_cast<std::uint8_t>(frame.data[1] & 0x0FU);
}

// The checks of a frame of `spec` in a known epoch that come before its values: its length,
// its CRC and its counter's value.
std::optional<CodecError> CheckFrame(const MessageSpec& spec, const CanFrame& frame,
                                     std::uint8_t epoch) noexcept {
  if (frame.dlc != spec.dlc) {
    return CodecError::kWrongDlc;
  }
  if (frame.data[0] != E2eCrc(spec.data_id, epoch, std::span(frame.data.data(), spec.dlc))) {
    return CodecError::kWrongCrc;
  }
  if (CounterOf(frame) > kAliveCounterMax) {
    return CodecError::kInvalidCounter;
  }
  return std::nullopt;
}

// The physical values of a frame that passed its checks; kOutOfRange for a raw value outside
// its signal's range.
std::optional<CodecError> UnpackValues(const MessageSpec& spec, const CanFrame& frame,
                                       Values& values) noexcept {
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

// A flag's physical value (0 or 1) and back.
double FlagValue(bool flag) noexcept { return flag ? 1.0 : 0.0; }
bool IsSet(double value) noexcept { return value != 0.0; }
// An enumerated signal's physical value (the enumerator's number) and back; the codec has
// checked the value against the signal's range, which lists only defined enumerators.
template <class Enum>
double EnumValue(Enum value) noexcept {
  return static_cast<double>(static_cast<std::uint8_t>(value));
}
template <class Enum>
Enum EnumFromValue(double value) noexcept {
  return static_cast<Enum>(static_cast<std::uint8_t>(value));
}
// A range reading as sent: an invalid one is sent as 0, and read back as invalid with 0.
double SentRange(const RangeReading& reading) noexcept {
  return reading.valid ? reading.range_m : 0.0;
}
RangeReading ReceivedReading(double valid, double range_m) noexcept {
  return IsSet(valid) ? RangeReading{true, range_m} : RangeReading{false, 0.0};
}

// Whether `id` is one of the per-node ids base + 1 .. base + 6 (heartbeats, fault reports).
bool IsPerNodeId(std::uint32_t id, std::uint32_t base) noexcept {
  return id > base && id <= base + static_cast<std::uint32_t>(Ecu::kImu);
}

// MessageFields<Message>: the message's table entry (Spec), the ids it decodes (Accepts), and
// its fields in the order of the entry's value signals (ToValues, FromValues).
template <class Message>
struct MessageFields;

template <>
struct MessageFields<SteeringCommand> {
  static const MessageSpec* Spec(const SteeringCommand&) noexcept {
    return FindMessage(message_id::kSteeringCommand);
  }
  static bool Accepts(std::uint32_t id) noexcept { return id == message_id::kSteeringCommand; }
  static Values ToValues(const SteeringCommand& message) noexcept {
    return {FlagValue(message.enable), message.road_wheel_angle_rad, message.max_rate_radps};
  }
  static SteeringCommand FromValues(const MessageSpec&, const Values& values) noexcept {
    return {IsSet(values[0]), values[1], values[2]};
  }
};

template <>
struct MessageFields<BrakeCommand> {
  static const MessageSpec* Spec(const BrakeCommand&) noexcept {
    return FindMessage(message_id::kBrakeCommand);
  }
  static bool Accepts(std::uint32_t id) noexcept { return id == message_id::kBrakeCommand; }
  static Values ToValues(const BrakeCommand& message) noexcept {
    return {FlagValue(message.enable), FlagValue(message.emergency_brake),
            message.cable_position_m};
  }
  static BrakeCommand FromValues(const MessageSpec&, const Values& values) noexcept {
    return {IsSet(values[0]), IsSet(values[1]), values[2]};
  }
};

template <>
struct MessageFields<DriveCommand> {
  static const MessageSpec* Spec(const DriveCommand&) noexcept {
    return FindMessage(message_id::kDriveCommand);
  }
  static bool Accepts(std::uint32_t id) noexcept { return id == message_id::kDriveCommand; }
  static Values ToValues(const DriveCommand& message) noexcept {
    return {FlagValue(message.enable), EnumValue(message.direction), message.accelerator,
            message.speed_limit_mps};
  }
  static DriveCommand FromValues(const MessageSpec&, const Values& values) noexcept {
    return {IsSet(values[0]), EnumFromValue<DriveDirection>(values[1]), values[2], values[3]};
  }
};

template <>
struct MessageFields<SteeringFeedback> {
  static const MessageSpec* Spec(const SteeringFeedback&) noexcept {
    return FindMessage(message_id::kSteeringFeedback);
  }
  static bool Accepts(std::uint32_t id) noexcept { return id == message_id::kSteeringFeedback; }
  static Values ToValues(const SteeringFeedback& message) noexcept {
    return {FlagValue(message.enabled), FlagValue(message.fault), message.road_wheel_angle_rad,
            message.motor_current_a};
  }
  static SteeringFeedback FromValues(const MessageSpec&, const Values& values) noexcept {
    return {IsSet(values[0]), IsSet(values[1]), values[2], values[3]};
  }
};

template <>
struct MessageFields<BrakeFeedback> {
  static const MessageSpec* Spec(const BrakeFeedback&) noexcept {
    return FindMessage(message_id::kBrakeFeedback);
  }
  static bool Accepts(std::uint32_t id) noexcept { return id == message_id::kBrakeFeedback; }
  static Values ToValues(const BrakeFeedback& message) noexcept {
    return {FlagValue(message.enabled), FlagValue(message.fault), message.cable_position_m,
            message.motor_current_a};
  }
  static BrakeFeedback FromValues(const MessageSpec&, const Values& values) noexcept {
    return {IsSet(values[0]), IsSet(values[1]), values[2], values[3]};
  }
};

template <>
struct MessageFields<DriveFeedback> {
  static const MessageSpec* Spec(const DriveFeedback&) noexcept {
    return FindMessage(message_id::kDriveFeedback);
  }
  static bool Accepts(std::uint32_t id) noexcept { return id == message_id::kDriveFeedback; }
  static Values ToValues(const DriveFeedback& message) noexcept {
    return {FlagValue(message.enabled), FlagValue(message.fault), EnumValue(message.direction),
            message.motor_speed_radps, message.motor_current_a};
  }
  static DriveFeedback FromValues(const MessageSpec&, const Values& values) noexcept {
    return {IsSet(values[0]), IsSet(values[1]), EnumFromValue<DriveDirection>(values[2]), values[3],
            values[4]};
  }
};

template <>
struct MessageFields<BatteryStatus> {
  static const MessageSpec* Spec(const BatteryStatus&) noexcept {
    return FindMessage(message_id::kBatteryStatus);
  }
  static bool Accepts(std::uint32_t id) noexcept { return id == message_id::kBatteryStatus; }
  static Values ToValues(const BatteryStatus& message) noexcept {
    return {message.voltage_v, message.current_a, message.state_of_charge};
  }
  static BatteryStatus FromValues(const MessageSpec&, const Values& values) noexcept {
    return {values[0], values[1], values[2]};
  }
};

template <>
struct MessageFields<WheelSpeeds> {
  static const MessageSpec* Spec(const WheelSpeeds&) noexcept {
    return FindMessage(message_id::kWheelSpeeds);
  }
  static bool Accepts(std::uint32_t id) noexcept { return id == message_id::kWheelSpeeds; }
  static Values ToValues(const WheelSpeeds& message) noexcept {
    return {message.front_left_mps, message.front_right_mps, message.rear_left_mps,
            message.rear_right_mps};
  }
  static WheelSpeeds FromValues(const MessageSpec&, const Values& values) noexcept {
    return {values[0], values[1], values[2], values[3]};
  }
};

template <>
struct MessageFields<ImuSpecificForce> {
  static const MessageSpec* Spec(const ImuSpecificForce&) noexcept {
    return FindMessage(message_id::kImuSpecificForce);
  }
  static bool Accepts(std::uint32_t id) noexcept { return id == message_id::kImuSpecificForce; }
  static Values ToValues(const ImuSpecificForce& message) noexcept {
    return {FlagValue(message.valid), message.f_x_mps2, message.f_y_mps2, message.f_z_mps2};
  }
  static ImuSpecificForce FromValues(const MessageSpec&, const Values& values) noexcept {
    return {IsSet(values[0]), values[1], values[2], values[3]};
  }
};

template <>
struct MessageFields<ImuAngularRate> {
  static const MessageSpec* Spec(const ImuAngularRate&) noexcept {
    return FindMessage(message_id::kImuAngularRate);
  }
  static bool Accepts(std::uint32_t id) noexcept { return id == message_id::kImuAngularRate; }
  static Values ToValues(const ImuAngularRate& message) noexcept {
    return {FlagValue(message.valid), message.w_x_radps, message.w_y_radps, message.w_z_radps};
  }
  static ImuAngularRate FromValues(const MessageSpec&, const Values& values) noexcept {
    return {IsSet(values[0]), values[1], values[2], values[3]};
  }
};

template <>
struct MessageFields<LaserRange> {
  static const MessageSpec* Spec(const LaserRange&) noexcept {
    return FindMessage(message_id::kLaserRange);
  }
  static bool Accepts(std::uint32_t id) noexcept { return id == message_id::kLaserRange; }
  static Values ToValues(const LaserRange& message) noexcept {
    return {FlagValue(message.forward.valid), SentRange(message.forward)};
  }
  static LaserRange FromValues(const MessageSpec&, const Values& values) noexcept {
    return {ReceivedReading(values[0], values[1])};
  }
};

template <>
struct MessageFields<UltrasonicRanges> {
  static const MessageSpec* Spec(const UltrasonicRanges&) noexcept {
    return FindMessage(message_id::kUltrasonicRanges);
  }
  static bool Accepts(std::uint32_t id) noexcept { return id == message_id::kUltrasonicRanges; }
  static Values ToValues(const UltrasonicRanges& message) noexcept {
    return {FlagValue(message.front_left.valid),  SentRange(message.front_left),
            FlagValue(message.front_right.valid), SentRange(message.front_right),
            FlagValue(message.rear_left.valid),   SentRange(message.rear_left),
            FlagValue(message.rear_right.valid),  SentRange(message.rear_right)};
  }
  static UltrasonicRanges FromValues(const MessageSpec&, const Values& values) noexcept {
    return {ReceivedReading(values[0], values[1]), ReceivedReading(values[2], values[3]),
            ReceivedReading(values[4], values[5]), ReceivedReading(values[6], values[7])};
  }
};

template <>
struct MessageFields<Heartbeat> {
  static const MessageSpec* Spec(const Heartbeat& message) noexcept {
    return FindMessage(message_id::Heartbeat(message.ecu));
  }
  static bool Accepts(std::uint32_t id) noexcept {
    return IsPerNodeId(id, message_id::kHeartbeatBase);
  }
  static Values ToValues(const Heartbeat& message) noexcept {
    return {EnumValue(message.state), message.uptime_s};
  }
  static Heartbeat FromValues(const MessageSpec& spec, const Values& values) noexcept {
    return {spec.sender, EnumFromValue<EcuState>(values[0]), values[1]};
  }
};

template <>
struct MessageFields<FaultReport> {
  static const MessageSpec* Spec(const FaultReport& message) noexcept {
    return FindMessage(message_id::Fault(message.ecu));
  }
  static bool Accepts(std::uint32_t id) noexcept { return IsPerNodeId(id, message_id::kFaultBase); }
  static Values ToValues(const FaultReport& message) noexcept {
    return {EnumValue(message.severity), static_cast<double>(message.active_faults),
            static_cast<double>(message.fault_code)};
  }
  static FaultReport FromValues(const MessageSpec& spec, const Values& values) noexcept {
    return {spec.sender, EnumFromValue<FaultSeverity>(values[0]),
            static_cast<std::uint32_t>(values[1]), static_cast<std::uint16_t>(values[2])};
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
          "stream is dropped until two frames follow each other), a counter already seen in the "
          "epoch is stale, a larger jump is a wrong sequence (resynchronised, not used), a copy "
          "of a frame of an earlier epoch fails the CRC; none of them is new data.";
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
std::expected<CanFrame, CodecError> Encode(const Message& message, std::uint8_t counter,
                                           std::uint8_t epoch) noexcept {
  const MessageSpec* spec = MessageFields<Message>::Spec(message);
  if (spec == nullptr) {
    return std::unexpected(CodecError::kWrongId);  // a node id outside the Ecu enumeration
  }
  return Pack(*spec, MessageFields<Message>::ToValues(message), counter, epoch);
}

template <VehicleMessage Message>
std::expected<Decoded<Message>, CodecError> Decode(const CanFrame& frame,
                                                   std::uint8_t epoch) noexcept {
  const MessageSpec* spec = MessageFields<Message>::Accepts(frame.id) ? FindMessage(frame.id) : nullptr;
  if (spec == nullptr || frame.extended) {
    return std::unexpected(CodecError::kWrongId);
  }
  Values values{};
  std::optional<CodecError> error = CheckFrame(*spec, frame, epoch);
  if (!error) error = UnpackValues(*spec, frame, values);
  if (error) {
    return std::unexpected(*error);
  }
  return Decoded<Message>{MessageFields<Message>::FromValues(*spec, values), CounterOf(frame)};
}

template <VehicleMessage Message>
Checked<Message> DecodeChecked(const CanFrame& frame, E2eReceiver& receiver,
                               FreshnessReceiver& freshness) noexcept {
  Checked<Message> result;
  const MessageSpec* spec = MessageFields<Message>::Accepts(frame.id) ? FindMessage(frame.id) : nullptr;
  if (spec == nullptr || frame.extended) {
    result.error = CodecError::kWrongId;
    return result;
  }
  if (frame.dlc != spec->dlc) {
    result.error = CodecError::kWrongDlc;
    result.e2e = receiver.RecordError();
    return result;
  }
  const std::uint8_t counter = CounterOf(frame);
  if (counter > kAliveCounterMax) {
    result.error = CodecError::kInvalidCounter;
    result.e2e = receiver.RecordError();
    return result;
  }
  switch (freshness.Resolve(spec->data_id, std::span(frame.data.data(), spec->dlc), counter,
                            receiver)) {
    case FreshnessReceiver::Verdict::kSynchronising:
      result.e2e = E2eStatus::kSynchronising;
      return result;
    case FreshnessReceiver::Verdict::kNoEpoch:
      result.error = CodecError::kWrongCrc;
      result.e2e = receiver.RecordError();
      return result;
    case FreshnessReceiver::Verdict::kSeenInEpoch:
      // A copy of a frame of this epoch: the last one (a repeat, or a conflict when the bytes
      // differ) goes to the counter check, an older one is stale.
      if (!receiver.IsLastCounter(counter)) {
        result.e2e = E2eStatus::kStale;
        return result;
      }
      break;
    case FreshnessReceiver::Verdict::kInEpoch:
      break;
  }
  receiver.MarkSeen(freshness.epoch(), counter);
  Values values{};
  result.error = UnpackValues(*spec, frame, values);
  result.e2e = receiver.Check(counter, LoadLittleEndian(frame));
  if (!result.error) {
    result.message = MessageFields<Message>::FromValues(*spec, values);
  }
  return result;
}

#define TELEOP_CAN_INSTANTIATE(Message)                                                       \
  template std::expected<CanFrame, CodecError> Encode<Message>(const Message&, std::uint8_t,  \
                                                               std::uint8_t) noexcept;        \
  template std::expected<Decoded<Message>, CodecError> Decode<Message>(const CanFrame&,       \
                                                                       std::uint8_t) noexcept; \
  template Checked<Message> DecodeChecked<Message>(const CanFrame&, E2eReceiver&,              \
                                                   FreshnessReceiver&) noexcept;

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
