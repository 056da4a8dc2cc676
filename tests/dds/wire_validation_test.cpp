// The wire -> message validation of every message type, field by field: a NaN or an infinity
// in any number of a sample makes it kNonFinite, whichever field it is in. Direct, without
// DDS, so that no field escapes by timing.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "teleop/dds/wire.hpp"
#include "sample_messages.hpp"
#include "teleop/dds/serialized.hpp"

namespace teleop::dds {
namespace {

namespace m = teleop::messages;

template <class Msg>
using Mutator = std::pair<std::string, std::function<void(Msg&, double)>>;

// One mutator per number of `Msg`, named after its field.
#define TELEOP_FIELD(field) {#field, [](Msg& s, double v) { s.field = v; }}
#define TELEOP_ARRAY(field)                                               \
  for (std::size_t i = 0; i < Msg{}.field.size(); ++i) {                 \
    out.push_back({#field "[" + std::to_string(i) + "]",                  \
                   [i](Msg& s, double v) { s.field[i] = v; }});            \
  }
#define TELEOP_POSE(pose)                                                               \
  for (auto [name, member] : std::vector<std::pair<const char*, double m::PoseMessage::*>>{ \
           {"x_m", &m::PoseMessage::x_m}, {"y_m", &m::PoseMessage::y_m},                \
           {"z_m", &m::PoseMessage::z_m}, {"roll_rad", &m::PoseMessage::roll_rad},     \
           {"pitch_rad", &m::PoseMessage::pitch_rad},                                   \
           {"yaw_rad", &m::PoseMessage::yaw_rad}}) {                                    \
    out.push_back({std::string{#pose "."} + name,                                        \
                   [member](Msg& s, double v) { s.pose.*member = v; }});                \
  }

std::vector<Mutator<m::VehicleState>> NumbersOf(const m::VehicleState&) {
  using Msg = m::VehicleState;
  std::vector<Mutator<Msg>> out{
      TELEOP_FIELD(speed_mps),          TELEOP_FIELD(roll_rad),
      TELEOP_FIELD(pitch_rad),          TELEOP_FIELD(yaw_rad),
      TELEOP_FIELD(steering_angle_rad), TELEOP_FIELD(brake_position_fraction),
      TELEOP_FIELD(applied_throttle_fraction), TELEOP_FIELD(motor_speed_radps),
      TELEOP_FIELD(motor_current_a),
      TELEOP_FIELD(battery_voltage_v),  TELEOP_FIELD(battery_current_a),
      TELEOP_FIELD(battery_charge_fraction), TELEOP_FIELD(last_command_age_s)};
  TELEOP_ARRAY(specific_force_V_mps2)
  TELEOP_ARRAY(angular_rate_V_radps)
  return out;
}

std::vector<Mutator<m::DriverControls>> NumbersOf(const m::DriverControls&) {
  using Msg = m::DriverControls;
  return {TELEOP_FIELD(throttle_fraction), TELEOP_FIELD(brake_fraction),
          TELEOP_FIELD(steering_angle_rad)};
}

std::vector<Mutator<m::PlatformState>> NumbersOf(const m::PlatformState&) {
  using Msg = m::PlatformState;
  std::vector<Mutator<Msg>> out{TELEOP_FIELD(fk_residual_m), TELEOP_FIELD(loop_period_s),
                                TELEOP_FIELD(loop_cycle_time_max_s)};
  TELEOP_ARRAY(leg_length_commanded_m)
  TELEOP_ARRAY(leg_length_encoder_m)
  TELEOP_ARRAY(potentiometer_length_m)
  TELEOP_ARRAY(actuator_force_n)
  TELEOP_POSE(X_AB_commanded)
  TELEOP_POSE(X_AB_encoder)
  TELEOP_POSE(X_AB_potentiometer)
  return out;
}

std::vector<Mutator<m::Ranges>> NumbersOf(const m::Ranges&) {
  using Msg = m::Ranges;
  std::vector<Mutator<Msg>> out{TELEOP_FIELD(laser_range_m)};
  TELEOP_ARRAY(ultrasonic_range_m)
  return out;
}

std::vector<Mutator<m::Health>> NumbersOf(const m::Health&) {
  using Msg = m::Health;
  return {TELEOP_FIELD(uptime_s)};
}

#undef TELEOP_FIELD
#undef TELEOP_ARRAY
#undef TELEOP_POSE

// The verdict on `message` sent with one wire field changed by `set`.
template <class Msg, class Set>
SampleVerdict VerdictWithWire(const Msg& message, Set set) {
  typename internal::Wire<Msg>::Type wire;
  internal::Wire<Msg>::ToWire(message, wire);
  set(wire);
  Msg back{};
  return internal::Wire<Msg>::FromWire(wire, back);
}

template <class Msg>
SampleVerdict VerdictOf(const Msg& message) {
  return VerdictWithWire(message, [](auto&) {});
}

template <class Msg>
class WireValidation : public ::testing::Test {};
using MessageTypes = ::testing::Types<m::VehicleState, m::DriverControls, m::PlatformState,
                                      m::Ranges, m::Health>;
TYPED_TEST_SUITE(WireValidation, MessageTypes);

TYPED_TEST(WireValidation, ANonFiniteNumberInAnyFieldIsRejected) {
  TypeParam sample = test::SampleMessage<TypeParam>();
  if constexpr (std::is_same_v<TypeParam, m::Ranges>) {
    sample.laser_valid = true;  // an invalid range carries no meaning and is not checked
    sample.ultrasonic_valid.fill(true);
  }
  ASSERT_EQ(VerdictOf(sample), SampleVerdict::kValid);
  const auto mutators = NumbersOf(sample);
  ASSERT_FALSE(mutators.empty());
  for (const auto& [field, set] : mutators) {
    for (const double bad : {std::numeric_limits<double>::quiet_NaN(),
                             std::numeric_limits<double>::infinity(),
                             -std::numeric_limits<double>::infinity()}) {
      TypeParam broken = sample;
      set(broken, bad);
      EXPECT_EQ(VerdictOf(broken), SampleVerdict::kNonFinite) << field << " = " << bad;
    }
  }
}

// Fast CDR throws for a bool byte other than 0 or 1 (found by tests/fuzz dds_samples): the
// sample must be refused as malformed, on the reader's path and the recorder's, not end the
// process from a Fast DDS thread.
TEST(WireDeserialization, ABoolByteOtherThanZeroOrOneIsAMalformedSample) {
  std::vector<std::uint8_t> cdr(240, 0);
  cdr[1] = 0x01;  // encapsulation: CDR little-endian
  for (std::size_t i = 40; i <= 66; ++i) cdr[i] = 0xE0;

  internal::Wire<m::DriverControls>::PubSub type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload{static_cast<std::uint32_t>(cdr.size())};
  std::copy(cdr.begin(), cdr.end(), payload.data);
  payload.length = static_cast<std::uint32_t>(cdr.size());
  internal::Wire<m::DriverControls>::Type wire;
  EXPECT_FALSE(type.deserialize(&payload, &wire));

  SerializedSample described;
  EXPECT_FALSE(DescribeSerialized(TopicId::kDriverControls, cdr, described));
}

// An enumeration field with a number past the last value its type defines (another vendor's
// writer can send any number) is refused as out of range, in every enumerated field of every
// message; the last value defined passes.
TEST(WireValidationEnums, AValuePastTheLastOneDefinedIsOutOfRange) {
  const auto expect_bounded = [](const auto& message, std::uint32_t last, auto set,
                                 const char* field) {
    EXPECT_EQ(VerdictWithWire(message, [&](auto& w) { set(w, last); }), SampleVerdict::kValid)
        << field << " = " << last;
    for (const std::uint32_t past : {last + 1, last + 2, 255u, 0xFFFFFFFFu}) {
      EXPECT_EQ(VerdictWithWire(message, [&](auto& w) { set(w, past); }),
                SampleVerdict::kOutOfRange)
          << field << " = " << past;
    }
  };
  expect_bounded(test::SampleMessage<m::DriverControls>(),
                 static_cast<std::uint32_t>(m::Gear::kDrive),
                 [](teleop::msg::DriverControls& w, std::uint32_t raw) {
                   w.gear(static_cast<teleop::msg::Gear>(raw));
                 },
                 "gear");
  expect_bounded(test::SampleMessage<m::VehicleState>(), m::kSupervisorModeCount - 1,
                 [](teleop::msg::VehicleState& w, std::uint32_t raw) {
                   w.supervisor_mode(static_cast<teleop::msg::SupervisorMode>(raw));
                 },
                 "supervisor_mode");
  expect_bounded(test::SampleMessage<m::VehicleState>(), m::kStopCauseCount - 1,
                 [](teleop::msg::VehicleState& w, std::uint32_t raw) {
                   w.stop_cause(static_cast<teleop::msg::StopCause>(raw));
                 },
                 "stop_cause");
  expect_bounded(test::SampleMessage<m::PlatformState>(),
                 static_cast<std::uint32_t>(m::PlatformMode::kFault),
                 [](teleop::msg::PlatformState& w, std::uint32_t raw) {
                   w.mode(static_cast<teleop::msg::PlatformMode>(raw));
                 },
                 "mode");
  expect_bounded(test::SampleMessage<m::Health>(), static_cast<std::uint32_t>(m::Role::kTool),
                 [](teleop::msg::Health& w, std::uint32_t raw) {
                   w.role(static_cast<teleop::msg::Role>(raw));
                 },
                 "role");
}

}  // namespace
}  // namespace teleop::dds
