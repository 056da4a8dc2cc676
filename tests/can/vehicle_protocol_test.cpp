// The vehicle protocol: byte-exact frames, round trips, every rejection, table invariants.
#include "teleop/can/vehicle_protocol.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <expected>
#include <limits>
#include <optional>
#include <set>
#include <string>

namespace teleop::can {
namespace {

CanFrame FrameOf(std::uint32_t id, std::initializer_list<std::uint8_t> bytes) {
  CanFrame frame;
  frame.id = id;
  frame.dlc = static_cast<std::uint8_t>(bytes.size());
  std::size_t i = 0;
  for (const std::uint8_t byte : bytes) {
    frame.data[i++] = byte;
  }
  return frame;
}

void ExpectBytes(const CanFrame& frame, std::uint32_t id,
                 std::initializer_list<std::uint8_t> bytes) {
  EXPECT_EQ(frame.id, id);
  EXPECT_FALSE(frame.extended);
  const CanFrame expected = FrameOf(id, bytes);
  EXPECT_TRUE(SameContent(frame, expected))
      << "got " << ToCandumpString(frame) << ", expected " << ToCandumpString(expected);
}

// The error of a codec's result, or nullopt when it succeeded (calling error() on a value
// would be undefined, and could happen to compare equal).
template <class T>
std::optional<CodecError> ErrorOf(const std::expected<T, CodecError>& result) {
  if (result.has_value()) return std::nullopt;
  return result.error();
}

// ---- byte-exact vectors (CRCs computed independently with a bitwise python CRC-8) ------------

// The sender's epoch of the vectors and of the receivers below.
constexpr std::uint8_t kEpoch = 0x5A;

TEST(VehicleProtocolBytes, SteeringCommandPositiveAngle) {
  // counter 5, enable -> byte 1 = 0x15; 0.1234 rad -> 1234 = 0x04D2; 1.5 rad/s -> 150 = 0x96.
  const auto frame = Encode(SteeringCommand{true, 0.1234, 1.5}, 5, kEpoch);
  ASSERT_TRUE(frame.has_value());
  ExpectBytes(*frame, 0x101, {0xC6, 0x15, 0xD2, 0x04, 0x96});
}

TEST(VehicleProtocolBytes, SteeringCommandNegativeAngleIsTwosComplement) {
  // counter 14, disabled; -0.25 rad -> -2500 = 0xF63C.
  const auto frame = Encode(SteeringCommand{false, -0.25, 0.0}, 14, kEpoch);
  ASSERT_TRUE(frame.has_value());
  ExpectBytes(*frame, 0x101, {0x83, 0x0E, 0x3C, 0xF6, 0x00});
}

TEST(VehicleProtocolBytes, WheelSpeedsTwelveBitFieldsCrossBytes) {
  // counter 3; FL 1.0 m/s -> 200 (bits 12..23), FR -1.0 -> -200 = 0xF38 (24..35),
  // RL 2.5 -> 500 = 0x1F4 (36..47), RR 0.
  const auto frame = Encode(WheelSpeeds{1.0, -1.0, 2.5, 0.0}, 3, kEpoch);
  ASSERT_TRUE(frame.has_value());
  ExpectBytes(*frame, 0x185, {0x4D, 0x83, 0x0C, 0x38, 0x4F, 0x1F, 0x00, 0x00});
}

TEST(VehicleProtocolBytes, DecodeHandWrittenFrame) {
  const auto decoded = Decode<SteeringCommand>(FrameOf(0x101, {0x83, 0x0E, 0x3C, 0xF6, 0x00}), kEpoch);
  ASSERT_TRUE(decoded.has_value());
  EXPECT_EQ(decoded->counter, 14);
  EXPECT_FALSE(decoded->message.enable);
  EXPECT_DOUBLE_EQ(decoded->message.road_wheel_angle_rad, -0.25);
  EXPECT_DOUBLE_EQ(decoded->message.max_rate_radps, 0.0);
}

// ---- round trips of every message -------------------------------------------------------------

template <class Message>
Message RoundTrip(const Message& message, std::uint8_t counter = 9) {
  const auto frame = Encode(message, counter, kEpoch);
  EXPECT_TRUE(frame.has_value());
  if (!frame) {
    return {};
  }
  const MessageSpec* spec = FindMessage(frame->id);
  EXPECT_NE(spec, nullptr);
  if (spec != nullptr) {
    EXPECT_EQ(frame->dlc, spec->dlc);
  }
  const auto decoded = Decode<Message>(*frame, kEpoch);
  EXPECT_TRUE(decoded.has_value());
  if (!decoded) {
    return {};
  }
  EXPECT_EQ(decoded->counter, counter);
  return decoded->message;
}

TEST(VehicleProtocolRoundTrip, Commands) {
  const BrakeCommand brake = RoundTrip(BrakeCommand{true, true, 0.03217});
  EXPECT_TRUE(brake.enable);
  EXPECT_TRUE(brake.emergency_brake);
  EXPECT_NEAR(brake.cable_position_m, 0.03217, 0.5e-5);

  const DriveCommand drive = RoundTrip(DriveCommand{true, DriveDirection::kReverse, 0.4321, 2.5});
  EXPECT_TRUE(drive.enable);
  EXPECT_EQ(drive.direction, DriveDirection::kReverse);
  EXPECT_NEAR(drive.accelerator, 0.4321, 0.5e-4);
  EXPECT_NEAR(drive.speed_limit_mps, 2.5, 0.025);
}

TEST(VehicleProtocolRoundTrip, Feedback) {
  const SteeringFeedback steering = RoundTrip(SteeringFeedback{true, false, -0.5358, -12.34});
  EXPECT_TRUE(steering.enabled);
  EXPECT_FALSE(steering.fault);
  EXPECT_NEAR(steering.road_wheel_angle_rad, -0.5358, 0.5e-4);
  EXPECT_NEAR(steering.motor_current_a, -12.34, 0.005);

  const BrakeFeedback brake = RoundTrip(BrakeFeedback{false, true, 0.0123, 3.21});
  EXPECT_TRUE(brake.fault);
  EXPECT_NEAR(brake.cable_position_m, 0.0123, 0.5e-5);
  EXPECT_NEAR(brake.motor_current_a, 3.21, 0.005);

  // 2800 rpm at the motor = 293.2 rad/s; 46 A is 2.2 kW at 48 V.
  const DriveFeedback drive =
      RoundTrip(DriveFeedback{true, false, DriveDirection::kForward, 293.2153, 45.83});
  EXPECT_EQ(drive.direction, DriveDirection::kForward);
  EXPECT_NEAR(drive.motor_speed_radps, 293.2153, 0.01);
  EXPECT_NEAR(drive.motor_current_a, 45.83, 0.005);

  const BatteryStatus battery = RoundTrip(BatteryStatus{51.37, -21.0, 0.815});
  EXPECT_NEAR(battery.voltage_v, 51.37, 0.005);
  EXPECT_NEAR(battery.current_a, -21.0, 0.005);
  EXPECT_NEAR(battery.state_of_charge, 0.815, 0.0025);
}

TEST(VehicleProtocolRoundTrip, Sensors) {
  const WheelSpeeds wheels = RoundTrip(WheelSpeeds{5.5, 5.45, -7.995, 8.0});
  EXPECT_NEAR(wheels.front_left_mps, 5.5, 0.0025);
  EXPECT_NEAR(wheels.rear_left_mps, -7.995, 0.0025);
  EXPECT_NEAR(wheels.rear_right_mps, 8.0, 0.0025);

  const ImuSpecificForce force = RoundTrip(ImuSpecificForce{true, 1.234, -0.5, 9.80665});
  EXPECT_TRUE(force.valid);
  EXPECT_NEAR(force.f_z_mps2, 9.80665, 0.0005);
  EXPECT_NEAR(force.f_y_mps2, -0.5, 0.0005);

  const ImuAngularRate rate = RoundTrip(ImuAngularRate{true, -0.01, 0.3, -6.5});
  EXPECT_NEAR(rate.w_x_radps, -0.01, 0.0001);
  EXPECT_NEAR(rate.w_z_radps, -6.5, 0.0001);

  const LaserRange laser = RoundTrip(LaserRange{{true, 12.345}});
  EXPECT_TRUE(laser.forward.valid);
  EXPECT_NEAR(laser.forward.range_m, 12.345, 0.0005);

  const UltrasonicRanges ultrasonic = RoundTrip(
      UltrasonicRanges{{true, 0.2}, {false, 3.0}, {true, 4.998}, {true, 5.0}});
  EXPECT_TRUE(ultrasonic.front_left.valid);
  EXPECT_NEAR(ultrasonic.front_left.range_m, 0.2, 0.001);
  EXPECT_FALSE(ultrasonic.front_right.valid);
  EXPECT_EQ(ultrasonic.front_right.range_m, 0.0);  // invalid readings are sent as 0
  EXPECT_NEAR(ultrasonic.rear_left.range_m, 4.998, 0.001);
  EXPECT_NEAR(ultrasonic.rear_right.range_m, 5.0, 0.001);
}

TEST(VehicleProtocolRoundTrip, HeartbeatAndFaultCarryTheNodeInTheId) {
  for (const Ecu ecu : kAllEcus) {
    const auto frame = Encode(Heartbeat{ecu, EcuState::kDegraded, 3601.0}, 0, kEpoch);
    ASSERT_TRUE(frame.has_value());
    EXPECT_EQ(frame->id, 0x700U + static_cast<unsigned>(ecu));
    const auto heartbeat = Decode<Heartbeat>(*frame, kEpoch);
    ASSERT_TRUE(heartbeat.has_value());
    EXPECT_EQ(heartbeat->message.ecu, ecu);
    EXPECT_EQ(heartbeat->message.state, EcuState::kDegraded);
    EXPECT_EQ(heartbeat->message.uptime_s, 3601.0);

    const FaultReport report{ecu, FaultSeverity::kFatal,
                             fault_bit::kCommandTimeout | fault_bit::kOvercurrent, 0xBEEF};
    const auto fault_frame = Encode(report, 1, kEpoch);
    ASSERT_TRUE(fault_frame.has_value());
    EXPECT_EQ(fault_frame->id, 0x080U + static_cast<unsigned>(ecu));
    const auto fault = Decode<FaultReport>(*fault_frame, kEpoch);
    ASSERT_TRUE(fault.has_value());
    EXPECT_EQ(fault->message.ecu, ecu);
    EXPECT_EQ(fault->message.severity, FaultSeverity::kFatal);
    EXPECT_EQ(fault->message.active_faults, report.active_faults);
    EXPECT_EQ(fault->message.fault_code, 0xBEEF);
  }
}

// ---- rejections --------------------------------------------------------------------------------

CanFrame GoodSteering(std::uint8_t counter = 5) {
  return *Encode(SteeringCommand{true, 0.1234, 1.5}, counter, kEpoch);
}

TEST(VehicleProtocolDecode, CorruptedPayloadFailsTheCrc) {
  CanFrame frame = GoodSteering();
  frame.data[3] ^= 0x01;
  EXPECT_EQ(ErrorOf(Decode<SteeringCommand>(frame, kEpoch)), CodecError::kWrongCrc);
}

TEST(VehicleProtocolDecode, CorruptedCrcByteFailsTheCrc) {
  CanFrame frame = GoodSteering();
  frame.data[0] ^= 0x80;
  EXPECT_EQ(ErrorOf(Decode<SteeringCommand>(frame, kEpoch)), CodecError::kWrongCrc);
}

TEST(VehicleProtocolDecode, WrongDlcIsRejectedBeforeTheCrc) {
  CanFrame frame = GoodSteering();
  frame.dlc = 8;
  EXPECT_EQ(ErrorOf(Decode<SteeringCommand>(frame, kEpoch)), CodecError::kWrongDlc);
  frame.dlc = 4;
  EXPECT_EQ(ErrorOf(Decode<SteeringCommand>(frame, kEpoch)), CodecError::kWrongDlc);
}

TEST(VehicleProtocolDecode, WrongIdAndExtendedFramesAreRejected) {
  CanFrame frame = GoodSteering();
  EXPECT_EQ(ErrorOf(Decode<BrakeCommand>(frame, kEpoch)), CodecError::kWrongId);
  frame.extended = true;
  EXPECT_EQ(ErrorOf(Decode<SteeringCommand>(frame, kEpoch)), CodecError::kWrongId);
}

TEST(VehicleProtocolDecode, FrameMovedToAnotherIdFailsTheCrcThroughTheDataId) {
  // A steering command re-labelled as a drive command (both 5 bytes): the data ID differs.
  CanFrame frame = GoodSteering();
  frame.id = message_id::kDriveCommand;
  EXPECT_EQ(ErrorOf(Decode<DriveCommand>(frame, kEpoch)), CodecError::kWrongCrc);
}

TEST(VehicleProtocolDecode, CounterFifteenIsInvalidEvenWithAGoodCrc) {
  CanFrame frame = GoodSteering();
  frame.data[1] = static_cast<std::uint8_t>((frame.data[1] & 0xF0U) | 0x0FU);
  frame.data[0] = E2eCrc(FindMessage(frame.id)->data_id, kEpoch, std::span(frame.data.data(), frame.dlc));
  EXPECT_EQ(ErrorOf(Decode<SteeringCommand>(frame, kEpoch)), CodecError::kInvalidCounter);
}

TEST(VehicleProtocolDecode, RawValueOutsideTheRangeIsRejected) {
  // 0.6 rad (raw 6000 = 0x1770) is representable but above the command's 0.55 rad.
  CanFrame frame = FrameOf(0x101, {0x00, 0x15, 0x70, 0x17, 0x00});
  frame.data[0] = E2eCrc(0x0A01, kEpoch, std::span(frame.data.data(), frame.dlc));
  EXPECT_EQ(ErrorOf(Decode<SteeringCommand>(frame, kEpoch)), CodecError::kOutOfRange);
  // An enumerated value with no meaning: direction 3.
  CanFrame drive = *Encode(DriveCommand{true, DriveDirection::kForward, 0.1, 1.0}, 0, kEpoch);
  drive.data[1] = static_cast<std::uint8_t>(drive.data[1] | 0x60U);  // bits 13..14 = 3
  drive.data[0] = E2eCrc(0x0A03, kEpoch, std::span(drive.data.data(), drive.dlc));
  EXPECT_EQ(ErrorOf(Decode<DriveCommand>(drive, kEpoch)), CodecError::kOutOfRange);
}

TEST(VehicleProtocolEncode, OutOfRangeOrNonFiniteValuesAreNotEncoded) {
  EXPECT_EQ(ErrorOf(Encode(SteeringCommand{true, 0.56, 1.0}, 0, kEpoch)), CodecError::kOutOfRange);
  EXPECT_EQ(ErrorOf(Encode(SteeringCommand{true, std::nan(""), 1.0}, 0, kEpoch)), CodecError::kOutOfRange);
  EXPECT_EQ(ErrorOf(Encode(BrakeCommand{true, false, -0.001}, 0, kEpoch)), CodecError::kOutOfRange);
  EXPECT_EQ(ErrorOf(Encode(DriveCommand{true, static_cast<DriveDirection>(3), 0.0, 0.0}, 0, kEpoch)),
            CodecError::kOutOfRange);
  EXPECT_EQ(ErrorOf(Encode(WheelSpeeds{std::numeric_limits<double>::infinity(), 0, 0, 0}, 0, kEpoch)),
            CodecError::kOutOfRange);
  EXPECT_EQ(ErrorOf(Encode(Heartbeat{static_cast<Ecu>(9), EcuState::kInit, 0.0}, 0, kEpoch)),
            CodecError::kWrongId);
  EXPECT_EQ(ErrorOf(Encode(SteeringCommand{}, 15, kEpoch)), CodecError::kInvalidCounter);
}

// ---- decoding with the receiver's state -------------------------------------------------------

TEST(VehicleProtocolChecked, SequenceOfGoodRepeatedReplayedAndCorruptFrames) {
  E2eReceiver receiver = MakeE2eReceiver(message_id::kSteeringCommand);
  FreshnessReceiver freshness(kEpoch);
  // The first frame only sets the reference.
  auto result = DecodeChecked<SteeringCommand>(GoodSteering(0), receiver, freshness);
  EXPECT_EQ(result.e2e, E2eStatus::kInitial);
  EXPECT_FALSE(result.usable());

  result = DecodeChecked<SteeringCommand>(GoodSteering(1), receiver, freshness);
  EXPECT_EQ(result.e2e, E2eStatus::kOk);
  EXPECT_TRUE(result.usable());
  EXPECT_DOUBLE_EQ(result.message.road_wheel_angle_rad, 0.1234);

  // The same frame again (stuck sender or a replay of the last frame).
  result = DecodeChecked<SteeringCommand>(GoodSteering(1), receiver, freshness);
  EXPECT_EQ(result.e2e, E2eStatus::kRepeated);
  EXPECT_FALSE(result.usable());

  // The command's rule is exactly +1: a lost frame makes the next one a wrong sequence, on
  // which the receiver resynchronises.
  result = DecodeChecked<SteeringCommand>(GoodSteering(3), receiver, freshness);
  EXPECT_EQ(result.e2e, E2eStatus::kWrongSequence);
  EXPECT_FALSE(result.usable());
  result = DecodeChecked<SteeringCommand>(GoodSteering(4), receiver, freshness);
  EXPECT_EQ(result.e2e, E2eStatus::kOk);
  EXPECT_TRUE(result.usable());

  // An older frame of the epoch replayed: stale, and the reference stays.
  result = DecodeChecked<SteeringCommand>(GoodSteering(0), receiver, freshness);
  EXPECT_EQ(result.e2e, E2eStatus::kStale);
  EXPECT_FALSE(result.usable());

  // A corrupted frame is an error and does not move the reference.
  CanFrame corrupt = GoodSteering(5);
  corrupt.data[2] ^= 0x40;
  result = DecodeChecked<SteeringCommand>(corrupt, receiver, freshness);
  EXPECT_EQ(result.e2e, E2eStatus::kError);
  EXPECT_EQ(result.error, CodecError::kWrongCrc);
  EXPECT_FALSE(result.usable());
  EXPECT_EQ(receiver.errors_in_a_row(), 1U);

  result = DecodeChecked<SteeringCommand>(GoodSteering(5), receiver, freshness);
  EXPECT_EQ(result.e2e, E2eStatus::kOk);
  EXPECT_TRUE(result.usable());

  // A frame of the previous epoch with the next counter fails the CRC; the same frame in the
  // next epoch is new (the sender advanced) and the receiver follows.
  const CanFrame previous_epoch =
      *Encode(SteeringCommand{true, 0.1234, 1.5}, 6, static_cast<std::uint8_t>(kEpoch - 1));
  result = DecodeChecked<SteeringCommand>(previous_epoch, receiver, freshness);
  EXPECT_EQ(result.error, CodecError::kWrongCrc);
  const CanFrame next_epoch =
      *Encode(SteeringCommand{true, 0.1234, 1.5}, 6, static_cast<std::uint8_t>(kEpoch + 1));
  result = DecodeChecked<SteeringCommand>(next_epoch, receiver, freshness);
  EXPECT_EQ(result.e2e, E2eStatus::kOk);
  EXPECT_EQ(freshness.epoch(), static_cast<std::uint8_t>(kEpoch + 1));
}

TEST(VehicleProtocolChecked, FramesBeforeTheEpochIsFoundAreSynchronisingNotErrors) {
  E2eReceiver receiver = MakeE2eReceiver(message_id::kSteeringCommand);
  FreshnessReceiver freshness;
  for (std::uint8_t counter = 0; counter < 3; ++counter) {
    const auto result = DecodeChecked<SteeringCommand>(GoodSteering(counter), receiver, freshness);
    EXPECT_EQ(result.e2e, E2eStatus::kSynchronising);
    EXPECT_FALSE(result.error);
    EXPECT_EQ(receiver.errors_in_a_row(), 0U);
  }
  EXPECT_EQ(DecodeChecked<SteeringCommand>(GoodSteering(3), receiver, freshness).e2e,
            E2eStatus::kInitial);
  EXPECT_EQ(freshness.epoch(), kEpoch);
  EXPECT_TRUE(DecodeChecked<SteeringCommand>(GoodSteering(4), receiver, freshness).usable());
}

TEST(VehicleProtocolChecked, WrongDlcIsAnErrorForTheReceiver) {
  E2eReceiver receiver = MakeE2eReceiver(message_id::kSteeringCommand);
  FreshnessReceiver freshness(kEpoch);
  CanFrame frame = GoodSteering(0);
  frame.dlc = 6;
  const auto result = DecodeChecked<SteeringCommand>(frame, receiver, freshness);
  EXPECT_EQ(result.e2e, E2eStatus::kError);
  EXPECT_EQ(result.error, CodecError::kWrongDlc);
  EXPECT_EQ(receiver.errors_in_a_row(), 1U);
}

TEST(VehicleProtocolChecked, OutOfRangeValueIsUnusableButAdvancesTheCounter) {
  E2eReceiver receiver = MakeE2eReceiver(message_id::kSteeringCommand);
  FreshnessReceiver freshness(kEpoch);
  (void)DecodeChecked<SteeringCommand>(GoodSteering(4), receiver, freshness);
  CanFrame frame = FrameOf(0x101, {0x00, 0x15, 0x70, 0x17, 0x00});  // counter 5, 0.6 rad
  frame.data[0] = E2eCrc(0x0A01, kEpoch, std::span(frame.data.data(), frame.dlc));
  const auto result = DecodeChecked<SteeringCommand>(frame, receiver, freshness);
  EXPECT_EQ(result.error, CodecError::kOutOfRange);
  EXPECT_EQ(result.e2e, E2eStatus::kOk);
  EXPECT_FALSE(result.usable());
  EXPECT_EQ(DecodeChecked<SteeringCommand>(GoodSteering(6), receiver, freshness).e2e, E2eStatus::kOk);
}

TEST(VehicleProtocolChecked, WrongIdLeavesTheReceiverUntouched) {
  E2eReceiver receiver = MakeE2eReceiver(message_id::kBrakeCommand);
  FreshnessReceiver freshness(kEpoch);
  const auto result = DecodeChecked<BrakeCommand>(GoodSteering(0), receiver, freshness);
  EXPECT_EQ(result.error, CodecError::kWrongId);
  EXPECT_EQ(receiver.errors_in_a_row(), 0U);
}

TEST(VehicleProtocolChecked, TheLastCounterWithOtherDataIsAConflict) {
  E2eReceiver receiver = MakeE2eReceiver(message_id::kSteeringCommand);
  FreshnessReceiver freshness(kEpoch);
  (void)DecodeChecked<SteeringCommand>(GoodSteering(4), receiver, freshness);
  ASSERT_TRUE(DecodeChecked<SteeringCommand>(GoodSteering(5), receiver, freshness).usable());
  SteeringCommand other;
  other.enable = true;
  other.road_wheel_angle_rad = -0.2;
  const auto replayed = Encode(other, 5, kEpoch);
  ASSERT_TRUE(replayed);
  EXPECT_EQ(DecodeChecked<SteeringCommand>(*replayed, receiver, freshness).e2e, E2eStatus::kConflict);
  EXPECT_EQ(DecodeChecked<SteeringCommand>(GoodSteering(6), receiver, freshness).e2e, E2eStatus::kInitial);
  EXPECT_TRUE(DecodeChecked<SteeringCommand>(GoodSteering(7), receiver, freshness).usable());
}

// ---- the counter rule of each message ----------------------------------------------------------

TEST(VehicleProtocolCounterRule, TightestRuleFollowsCycleAndTimeout) {
  using std::chrono::milliseconds;
  EXPECT_EQ(TightestMaxDeltaCounter(milliseconds{10}, milliseconds{50}), 1);
  EXPECT_EQ(TightestMaxDeltaCounter(milliseconds{20}, milliseconds{100}), 1);
  EXPECT_EQ(TightestMaxDeltaCounter(milliseconds{100}, milliseconds{0}), 1);  // event-driven
  EXPECT_EQ(TightestMaxDeltaCounter(milliseconds{33}, milliseconds{100}), 1);  // 99 < 100
  EXPECT_EQ(TightestMaxDeltaCounter(milliseconds{34}, milliseconds{100}), 2);  // 102 >= 100
  EXPECT_EQ(TightestMaxDeltaCounter(milliseconds{50}, milliseconds{150}), 2);
  EXPECT_EQ(TightestMaxDeltaCounter(milliseconds{100}, milliseconds{300}), 2);
}

// The decided rule of every message: its largest accepted step.
struct CounterRuleCase {
  std::uint32_t id;
  int max_delta;
};
constexpr std::array kCounterRules{
    CounterRuleCase{message_id::Fault(Ecu::kSlave), 1},
    CounterRuleCase{message_id::Fault(Ecu::kSteering), 1},
    CounterRuleCase{message_id::Fault(Ecu::kBrake), 1},
    CounterRuleCase{message_id::Fault(Ecu::kDrive), 1},
    CounterRuleCase{message_id::Fault(Ecu::kSensor), 1},
    CounterRuleCase{message_id::Fault(Ecu::kImu), 1},
    CounterRuleCase{message_id::kSteeringCommand, 1},
    CounterRuleCase{message_id::kBrakeCommand, 1},
    CounterRuleCase{message_id::kDriveCommand, 1},
    CounterRuleCase{message_id::kSteeringFeedback, 1},
    CounterRuleCase{message_id::kBrakeFeedback, 1},
    CounterRuleCase{message_id::kDriveFeedback, 1},
    CounterRuleCase{message_id::kBatteryStatus, 2},
    CounterRuleCase{message_id::kWheelSpeeds, 1},
    CounterRuleCase{message_id::kImuSpecificForce, 1},
    CounterRuleCase{message_id::kImuAngularRate, 1},
    CounterRuleCase{message_id::kLaserRange, 1},
    CounterRuleCase{message_id::kUltrasonicRanges, 2},
    CounterRuleCase{message_id::Heartbeat(Ecu::kSlave), 2},
    CounterRuleCase{message_id::Heartbeat(Ecu::kSteering), 2},
    CounterRuleCase{message_id::Heartbeat(Ecu::kBrake), 2},
    CounterRuleCase{message_id::Heartbeat(Ecu::kDrive), 2},
    CounterRuleCase{message_id::Heartbeat(Ecu::kSensor), 2},
    CounterRuleCase{message_id::Heartbeat(Ecu::kImu), 2},
};

TEST(VehicleProtocolCounterRule, EveryMessageHasItsDecidedRule) {
  ASSERT_EQ(kCounterRules.size(), VehicleMessages().size());
  for (const CounterRuleCase& rule : kCounterRules) {
    const MessageSpec* message = FindMessage(rule.id);
    ASSERT_NE(message, nullptr) << rule.id;
    EXPECT_EQ(message->max_delta_counter, rule.max_delta) << message->name;
    EXPECT_EQ(message->max_delta_counter, TightestMaxDeltaCounter(message->cycle, message->timeout))
        << message->name;
  }
}

// Just inside and just past the rule on both sides, for every message, starting from
// counters that exercise the wrap 14 -> 0.
TEST(VehicleProtocolCounterRule, EachMessageAcceptsItsLargestStepAndRejectsOneMoreAndAnyStepBack) {
  for (const CounterRuleCase& rule : kCounterRules) {
    const auto max_delta = static_cast<std::uint8_t>(rule.max_delta);
    for (std::uint8_t start = 0; start < kAliveCounterModulo; ++start) {
      SCOPED_TRACE("id " + std::to_string(rule.id) + " start " + std::to_string(start));
      const auto at = [start](int step) {
        return static_cast<std::uint8_t>((start + step + 2 * kAliveCounterModulo) %
                                         kAliveCounterModulo);
      };
      const auto synced = [&] {
        E2eReceiver receiver = MakeE2eReceiver(rule.id);
        EXPECT_EQ(receiver.Check(at(-1), 1), E2eStatus::kInitial);
        EXPECT_EQ(receiver.Check(at(0), 2), E2eStatus::kOk);
        return receiver;
      };
      E2eReceiver receiver = synced();
      EXPECT_TRUE(IsUsable(receiver.Check(at(max_delta), 3)));  // the largest step
      receiver = synced();
      EXPECT_EQ(receiver.Check(at(max_delta + 1), 3), E2eStatus::kWrongSequence);  // one more
      receiver = synced();
      EXPECT_EQ(receiver.Check(at(0), 2), E2eStatus::kRepeated);  // no step, same bytes
      receiver = synced();
      EXPECT_EQ(receiver.Check(at(0), 3), E2eStatus::kConflict);  // no step, other bytes
      receiver = synced();
      EXPECT_EQ(receiver.Check(at(-1), 1), E2eStatus::kWrongSequence);  // one step back
    }
  }
}

TEST(VehicleProtocolCounterRule, TheCounterAloneWouldTakeAReplayWithTheNextCounter) {
  // Given a receiver synchronised on counter 7, a replayed frame of each older counter value
  // (a capture 1..14 frames old) passes the counter check when it carries exactly the next
  // counter (or within the loss allowance): max_delta of the 15 values. This is why the CRC
  // also covers the sender's epoch (next test).
  for (const CounterRuleCase& rule : kCounterRules) {
    int taken = 0;
    for (std::uint8_t replayed = 0; replayed < kAliveCounterModulo; ++replayed) {
      E2eReceiver receiver = MakeE2eReceiver(rule.id);
      (void)receiver.Check(6, 1);
      ASSERT_EQ(receiver.Check(7, 2), E2eStatus::kOk);
      if (IsUsable(receiver.Check(replayed, 100U + replayed))) ++taken;
    }
    EXPECT_EQ(taken, rule.max_delta) << rule.id;
  }
}

// A sender of one message through its node's FreshnessSender, and a receiver that found the
// node's epoch from the frames.
template <class Message>
struct Link {
  Link(std::uint8_t first_epoch, std::uint32_t id)
      : sender(first_epoch), receiver(MakeE2eReceiver(id)) {}
  CanFrame Send(const Message& message) {
    const FreshnessSender::Stamp stamp = sender.Next(0);
    return *Encode(message, stamp.counter, stamp.epoch);
  }
  Checked<Message> Receive(const CanFrame& frame) {
    return DecodeChecked<Message>(frame, receiver, freshness);
  }
  FreshnessSender sender;
  E2eReceiver receiver;
  FreshnessReceiver freshness;
};

template <class Message>
void ExpectNoReplayTaken(const Message& message, std::uint8_t first_epoch) {
  Link<Message> link(first_epoch, Encode(message, 0, 0)->id);
  // Captures: every frame of the first three epochs, each with its own value.
  std::vector<CanFrame> captured;
  for (int i = 0; i < 45; ++i) captured.push_back(link.Send(message));
  // 150 epochs later the receiver starts and finds the epoch; the replays below are then 150
  // to 157 epochs old (a copy 255 or 256 epochs old is the CRC's limit: e2e_test.cpp).
  for (int i = 0; i < 15 * 150; ++i) (void)link.Send(message);
  int usable = 0;
  for (int i = 0; i < 6; ++i) usable += link.Receive(link.Send(message)).usable() ? 1 : 0;
  ASSERT_TRUE(link.freshness.synchronised());
  ASSERT_GE(usable, 1);
  // Each capture is replayed once at each of the 15 counter positions, before the genuine
  // frame, and so are copies of the frames of the current epoch: none is new data, and the
  // genuine frame after each is.
  int replays = 0;
  int taken = 0;
  std::vector<CanFrame> this_epoch;
  for (int position = 0; position < 15 * 4; ++position) {
    for (const CanFrame& old : captured) {
      ++replays;
      taken += link.Receive(old).usable() ? 1 : 0;
    }
    for (const CanFrame& recent : this_epoch) {
      ++replays;
      taken += link.Receive(recent).usable() ? 1 : 0;
    }
    const CanFrame genuine = link.Send(message);
    const auto checked = link.Receive(genuine);
    EXPECT_TRUE(checked.usable() || checked.e2e == E2eStatus::kInitial)
        << "genuine frame at position " << position << ": " << ToString(checked.e2e);
    this_epoch.push_back(genuine);
    if (this_epoch.size() > 14) this_epoch.erase(this_epoch.begin());
  }
  EXPECT_GT(replays, 2700);
  EXPECT_EQ(taken, 0) << "replays taken as new data";
}

TEST(VehicleProtocolReplay, NoCopyOfAnEarlierFrameIsNewDataForAnyCounterRule) {
  ExpectNoReplayTaken(SteeringCommand{true, 0.1, 1.0}, 17);   // exactly +1
  ExpectNoReplayTaken(BatteryStatus{48.0, 2.0, 0.8}, 250);   // +2, and the epoch wraps
  ExpectNoReplayTaken(FaultReport{Ecu::kBrake, FaultSeverity::kFatal, 1U, 7}, 0);
}

TEST(VehicleProtocolCounterRule, TheDbcCommentStatesEachMessagesRule) {
  for (const MessageSpec& message : VehicleMessages()) {
    const std::string text = CounterRuleText(message);
    SCOPED_TRACE(text);
    if (message.max_delta_counter == 1) {
      EXPECT_NE(text.find("exactly +1 per frame"), std::string::npos);
    } else {
      EXPECT_NE(text.find("+" + std::to_string(message.max_delta_counter) + " with one lost frame"),
                std::string::npos);
    }
    EXPECT_NE(text.find("none of them is new data"), std::string::npos);
  }
}

// ---- the table's invariants --------------------------------------------------------------------

TEST(VehicleProtocolTable, IdsNamesAndDataIdsAreUniqueAndEveryFrameIsProtected) {
  std::set<std::uint32_t> ids;
  std::set<std::uint16_t> data_ids;
  std::set<std::string> names;
  for (const MessageSpec& message : VehicleMessages()) {
    SCOPED_TRACE(std::string(message.name));
    EXPECT_TRUE(ids.insert(message.id).second);
    EXPECT_TRUE(data_ids.insert(message.data_id).second);
    EXPECT_TRUE(names.insert(std::string(message.name)).second);
    EXPECT_LE(message.id, CanFrame::kMaxStandardId);
    EXPECT_GE(message.dlc, 2);
    EXPECT_LE(message.dlc, 8);
    ASSERT_GE(message.signals.size(), 2U);
    EXPECT_EQ(message.signals[0].name, "crc");
    EXPECT_EQ(message.signals[0].start_bit, 0);
    EXPECT_EQ(message.signals[0].length, 8);
    EXPECT_EQ(message.signals[1].name, "alive_counter");
    EXPECT_EQ(message.signals[1].start_bit, 8);
    EXPECT_EQ(message.signals[1].length, 4);
    EXPECT_EQ(FindMessage(message.id), &message);
    EXPECT_GE(message.max_delta_counter, 1);
    if (message.send_type == SendType::kCyclic) {
      EXPECT_GT(message.timeout, message.cycle);
    }
  }
  EXPECT_EQ(VehicleMessages().size(), 24U);
}

TEST(VehicleProtocolTable, FindSignalFindsEachSignalOfItsMessageAndNothingElse) {
  for (const MessageSpec& message : VehicleMessages()) {
    for (const SignalSpec& signal : message.signals) {
      EXPECT_EQ(FindSignal(message.id, signal.name), &signal) << message.name << "." << signal.name;
    }
  }
  const SignalSpec* angle = FindSignal(message_id::kSteeringCommand, "road_wheel_angle_rad");
  ASSERT_NE(angle, nullptr);
  EXPECT_EQ(angle->max, 0.55);
  EXPECT_EQ(FindSignal(message_id::kSteeringCommand, "cable_position_m"), nullptr);
  EXPECT_EQ(FindSignal(0x7FF, "crc"), nullptr);
}

TEST(VehicleProtocolTable, SignalsFitTheDlcDoNotOverlapAndTheirRangesAreRepresentable) {
  for (const MessageSpec& message : VehicleMessages()) {
    std::uint64_t used = 0;
    std::set<std::string> names;
    for (const SignalSpec& signal : message.signals) {
      SCOPED_TRACE(std::string(message.name) + "." + std::string(signal.name));
      EXPECT_TRUE(names.insert(std::string(signal.name)).second);
      EXPECT_EQ(signal.byte_order, ByteOrder::kLittleEndian);
      ASSERT_GE(signal.length, 1);
      ASSERT_LE(signal.start_bit + signal.length, 8 * message.dlc);
      const std::uint64_t bits = (signal.length == 64 ? ~0ULL : ((1ULL << signal.length) - 1))
                                 << signal.start_bit;
      EXPECT_EQ(used & bits, 0U) << "overlaps another signal";
      used |= bits;
      // min and max are whole multiples of the factor and fit the raw width.
      const double raw_min = (signal.min - signal.offset) / signal.factor;
      const double raw_max = (signal.max - signal.offset) / signal.factor;
      EXPECT_NEAR(raw_min, std::round(raw_min), 1e-6);
      EXPECT_NEAR(raw_max, std::round(raw_max), 1e-6);
      const double lowest = signal.is_signed ? -std::ldexp(1.0, signal.length - 1) : 0.0;
      const double highest = signal.is_signed ? std::ldexp(1.0, signal.length - 1) - 1.0
                                              : std::ldexp(1.0, signal.length) - 1.0;
      EXPECT_GE(std::round(raw_min), lowest);
      EXPECT_LE(std::round(raw_max), highest);
      EXPECT_LT(signal.min, signal.max);
    }
  }
}

TEST(VehicleProtocolTable, VehicleLimitsFitTheSignals) {
  // Table 5: 2800 rpm motor, 12.3:1 gear, 0.229 m rolling radius -> about 5.46 m/s; turning
  // radius 2.7 m and wheelbase 1.605 m -> about 0.536 rad road-wheel angle.
  const double motor_radps = 2800.0 * 2.0 * 3.141592653589793 / 60.0;
  const double top_speed_mps = motor_radps / 12.3 * 0.229;
  EXPECT_NEAR(top_speed_mps, 5.46, 0.01);
  ASSERT_TRUE(Encode(WheelSpeeds{top_speed_mps, top_speed_mps, top_speed_mps, top_speed_mps}, 0, kEpoch));
  ASSERT_TRUE(Encode(DriveFeedback{true, false, DriveDirection::kForward, motor_radps, 46.0}, 0, kEpoch));
  const double max_angle_rad = std::atan(1.605 / 2.7);
  ASSERT_TRUE(Encode(SteeringCommand{true, max_angle_rad, 1.0}, 0, kEpoch));
  ASSERT_TRUE(Encode(SteeringCommand{true, -max_angle_rad, 1.0}, 0, kEpoch));
  ASSERT_TRUE(Encode(BatteryStatus{48.0, 21.0, 1.0}, 0, kEpoch));
}

TEST(VehicleProtocolTable, BusLoadAtFiveHundredKilobitIsUnderFortyPercent) {
  // Worst-case bits of a standard data frame with n bytes: 47 + 8n fixed and data bits plus
  // stuff bits, at most (34 + 8n - 1) / 4 (ISO 11898-1), and 3 bits of interframe space.
  double bits_per_second = 0.0;
  for (const MessageSpec& message : VehicleMessages()) {
    if (message.send_type != SendType::kCyclic) {
      continue;
    }
    const int n = message.dlc;
    const int bits = 47 + 8 * n + (34 + 8 * n - 1) / 4;
    bits_per_second += bits * 1000.0 / static_cast<double>(message.cycle.count());
  }
  const double load = bits_per_second / kVehicleBusBitrate_bps;
  EXPECT_LT(load, 0.40) << "bus load " << load;
  EXPECT_GT(load, 0.10);  // a sanity check that the sum counted something
}

}  // namespace
}  // namespace teleop::can

namespace teleop::can {
namespace {

TEST(VehicleProtocolFilters, EachNodeReceivesWhatIsAddressedToIt) {
  const std::vector<CanFilter> steering = ReceiveFiltersFor(Ecu::kSteering);
  std::set<std::uint32_t> ids;
  for (const CanFilter& filter : steering) {
    EXPECT_EQ(filter.mask, CanFrame::kMaxStandardId);
    EXPECT_FALSE(filter.extended);
    ids.insert(filter.id);
  }
  EXPECT_EQ(ids, (std::set<std::uint32_t>{message_id::Fault(Ecu::kSlave),
                                          message_id::kSteeringCommand,
                                          message_id::Heartbeat(Ecu::kSlave)}));
  // The slave hears every frame but its own.
  const std::vector<CanFilter> slave = ReceiveFiltersFor(Ecu::kSlave);
  EXPECT_EQ(slave.size(), VehicleMessages().size() - 2 - 3);  // own fault, heartbeat, commands
  CanFrame frame;
  frame.id = message_id::kWheelSpeeds;
  EXPECT_TRUE(PassesAny(slave, frame));
  EXPECT_FALSE(PassesAny(steering, frame));
}

}  // namespace
}  // namespace teleop::can
