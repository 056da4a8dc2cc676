#pragma once
// Per message, its wire type, the conversions both ways and the range checks.
// Conversions are the only place that knows both representations. The DDS adapter's own
// header (target teleop::dds_wire): unlike teleop/dds's other headers it includes the generated
// wire types and Fast DDS, so only the adapter and the tests and benchmarks of the conversions
// include it.

#include <fastcdr/exceptions/Exception.h>
#include <fastrtps/rtps/common/SerializedPayload.h>

#include <driver_controls.h>
#include <driver_controlsPubSubTypes.h>
#include <health.h>
#include <healthPubSubTypes.h>
#include <platform_state.h>
#include <platform_statePubSubTypes.h>
#include <ranges.h>
#include <rangesPubSubTypes.h>
#include <vehicle_state.h>
#include <vehicle_statePubSubTypes.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <type_traits>

#include "teleop/dds/status.hpp"
#include "teleop/dds/topics.hpp"
#include "teleop/messages/driver_controls.hpp"
#include "teleop/messages/health.hpp"
#include "teleop/messages/platform_state.hpp"
#include "teleop/messages/ranges.hpp"
#include "teleop/messages/vehicle_state.hpp"

namespace teleop::dds::internal {

namespace m = teleop::messages;

/// Accumulates the first failure of a sample's checks.
class Checker {
 public:
  void Finite(double value) noexcept {
    if (!std::isfinite(value)) Fail(SampleVerdict::kNonFinite);
  }
  void Within(double value, double low, double high) noexcept {
    Finite(value);
    if (std::isfinite(value) && (value < low || value > high)) Fail(SampleVerdict::kOutOfRange);
  }
  template <std::size_t N>
  void Finite(const std::array<double, N>& values) noexcept {
    for (double v : values) Finite(v);
  }
  template <std::size_t N>
  void Within(const std::array<double, N>& values, double low, double high) noexcept {
    for (double v : values) Within(v, low, high);
  }
  void Fail(SampleVerdict verdict) noexcept {
    if (verdict_ == SampleVerdict::kValid) verdict_ = verdict;
  }
  [[nodiscard]] SampleVerdict Verdict() const noexcept { return verdict_; }

 private:
  SampleVerdict verdict_ = SampleVerdict::kValid;
};

/// Maps a wire enumerator to the domain enum, or fails the check when the value is unknown
/// (another vendor's writer can send any number).
template <class Domain, class WireEnum>
Domain EnumFromWire(WireEnum value, std::uint32_t count, Checker& check) noexcept {
  const auto raw = static_cast<std::uint32_t>(value);
  if (raw >= count) {
    check.Fail(SampleVerdict::kOutOfRange);
    return Domain{};
  }
  return static_cast<Domain>(raw);
}

template <class Domain, class WireEnum>
WireEnum EnumToWire(Domain value) noexcept {
  return static_cast<WireEnum>(static_cast<std::uint32_t>(value));
}

template <class Wire>
void HeaderToWire(const m::SampleHeader& header, Wire& wire) {
  wire.sequence_number(header.sequence_number);
  wire.source_stamp_ns(header.source_stamp_ns);
}
template <class Wire>
void HeaderFromWire(const Wire& wire, m::SampleHeader& header) {
  header.sequence_number = wire.sequence_number();
  header.source_stamp_ns = wire.source_stamp_ns();
}

template <std::size_t N, std::size_t M>
void StringToWire(const m::BoundedString<N>& text, eprosima::fastrtps::fixed_string<M>& wire) {
  static_assert(N <= M);
  wire.assign(text.View().data(), text.View().size());
}
template <std::size_t N, std::size_t M>
void StringFromWire(const eprosima::fastrtps::fixed_string<M>& wire, m::BoundedString<N>& text) {
  text.Assign(std::string_view{wire.c_str(), wire.size()});
}

/// The generated type support of a wire type, whose deserialize reports a malformed sample
/// as false instead of throwing: fastddsgen's catches only a short buffer, and Fast CDR
/// throws for others (a bool byte other than 0 or 1, a string length past its bound), which
/// would escape a reader's listener or the recorder on a Fast DDS thread and end the process.
template <class Generated>
class CheckedPubSub final : public Generated {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    try {
      return Generated::deserialize(payload, data);
    } catch (const eprosima::fastcdr::exception::Exception&) {
      return false;
    }
  }
};

template <class Msg>
struct Wire;

// ---------------------------------------------------------------------------------------------
template <>
struct Wire<m::DriverControls> {
  using Type = teleop::msg::DriverControls;
  using PubSub = CheckedPubSub<teleop::msg::DriverControlsPubSubType>;
  static std::uint32_t Key(const Type& w) { return w.vehicle_id(); }
  static void ToWire(const m::DriverControls& d, Type& w) {
    w.vehicle_id(d.header.key);
    HeaderToWire(d.header, w);
    w.throttle_fraction(d.throttle_fraction);
    w.brake_fraction(d.brake_fraction);
    w.steering_angle_rad(d.steering_angle_rad);
    w.gear(EnumToWire<m::Gear, teleop::msg::Gear>(d.gear));
    w.enable(d.enable);
    w.emergency_stop(d.emergency_stop);
    w.reset_request(d.reset_request);
  }
  static SampleVerdict FromWire(const Type& w, m::DriverControls& d) {
    Checker check;
    d.header.key = w.vehicle_id();
    HeaderFromWire(w, d.header);
    d.throttle_fraction = w.throttle_fraction();
    d.brake_fraction = w.brake_fraction();
    d.steering_angle_rad = w.steering_angle_rad();
    d.gear = EnumFromWire<m::Gear>(w.gear(), 4, check);
    d.enable = w.enable();
    d.emergency_stop = w.emergency_stop();
    d.reset_request = w.reset_request();
    check.Within(d.throttle_fraction, 0.0, 1.0);
    check.Within(d.brake_fraction, 0.0, 1.0);
    check.Within(d.steering_angle_rad, -m::kMaxSteeringAngleRad, m::kMaxSteeringAngleRad);
    return check.Verdict();
  }
};

template <>
struct Wire<m::EmergencyStop> {
  using Type = teleop::msg::EmergencyStop;
  using PubSub = CheckedPubSub<teleop::msg::EmergencyStopPubSubType>;
  static std::uint32_t Key(const Type& w) { return w.vehicle_id(); }
  static void ToWire(const m::EmergencyStop& d, Type& w) {
    w.vehicle_id(d.header.key);
    StringToWire(d.station, w.station());
    HeaderToWire(d.header, w);
    w.engaged(d.engaged);
    StringToWire(d.reason, w.reason());
  }
  static SampleVerdict FromWire(const Type& w, m::EmergencyStop& d) {
    d.header.key = w.vehicle_id();
    StringFromWire(w.station(), d.station);
    HeaderFromWire(w, d.header);
    d.engaged = w.engaged();
    StringFromWire(w.reason(), d.reason);
    return SampleVerdict::kValid;
  }
};

// ---------------------------------------------------------------------------------------------
template <>
struct Wire<m::VehicleState> {
  using Type = teleop::msg::VehicleState;
  using PubSub = CheckedPubSub<teleop::msg::VehicleStatePubSubType>;
  static std::uint32_t Key(const Type& w) { return w.vehicle_id(); }
  static void ToWire(const m::VehicleState& d, Type& w) {
    w.vehicle_id(d.header.key);
    HeaderToWire(d.header, w);
    w.speed_mps(d.speed_mps);
    w.specific_force_V_mps2(d.specific_force_V_mps2);
    w.angular_rate_V_radps(d.angular_rate_V_radps);
    w.roll_rad(d.roll_rad);
    w.pitch_rad(d.pitch_rad);
    w.yaw_rad(d.yaw_rad);
    w.steering_angle_rad(d.steering_angle_rad);
    w.brake_position_fraction(d.brake_position_fraction);
    w.applied_throttle_fraction(d.applied_throttle_fraction);
    w.motor_speed_radps(d.motor_speed_radps);
    w.motor_current_a(d.motor_current_a);
    w.battery_voltage_v(d.battery_voltage_v);
    w.battery_current_a(d.battery_current_a);
    w.battery_charge_fraction(d.battery_charge_fraction);
    w.supervisor_mode(EnumToWire<m::SupervisorMode, teleop::msg::SupervisorMode>(d.supervisor_mode));
    w.stop_cause(EnumToWire<m::StopCause, teleop::msg::StopCause>(d.stop_cause));
    w.latched_faults(d.latched_faults);
    w.last_command_sequence(d.last_command_sequence);
    w.last_command_age_s(d.last_command_age_s);
  }
  static SampleVerdict FromWire(const Type& w, m::VehicleState& d) {
    Checker check;
    d.header.key = w.vehicle_id();
    HeaderFromWire(w, d.header);
    d.speed_mps = w.speed_mps();
    d.specific_force_V_mps2 = w.specific_force_V_mps2();
    d.angular_rate_V_radps = w.angular_rate_V_radps();
    d.roll_rad = w.roll_rad();
    d.pitch_rad = w.pitch_rad();
    d.yaw_rad = w.yaw_rad();
    d.steering_angle_rad = w.steering_angle_rad();
    d.brake_position_fraction = w.brake_position_fraction();
    d.applied_throttle_fraction = w.applied_throttle_fraction();
    d.motor_speed_radps = w.motor_speed_radps();
    d.motor_current_a = w.motor_current_a();
    d.battery_voltage_v = w.battery_voltage_v();
    d.battery_current_a = w.battery_current_a();
    d.battery_charge_fraction = w.battery_charge_fraction();
    d.supervisor_mode =
        EnumFromWire<m::SupervisorMode>(w.supervisor_mode(), m::kSupervisorModeCount, check);
    d.stop_cause = EnumFromWire<m::StopCause>(w.stop_cause(), m::kStopCauseCount, check);
    d.latched_faults = w.latched_faults();
    d.last_command_sequence = w.last_command_sequence();
    d.last_command_age_s = w.last_command_age_s();
    // Ranges are physical plausibility bounds, far outside what the vehicle does.
    check.Within(d.speed_mps, -50.0, 50.0);
    check.Finite(d.specific_force_V_mps2);
    check.Finite(d.angular_rate_V_radps);
    check.Within(d.roll_rad, -std::numbers::pi, std::numbers::pi);
    check.Within(d.pitch_rad, -std::numbers::pi, std::numbers::pi);
    check.Within(d.yaw_rad, -2.0 * std::numbers::pi, 2.0 * std::numbers::pi);
    check.Within(d.steering_angle_rad, -1.0, 1.0);
    check.Within(d.brake_position_fraction, 0.0, 1.0);
    check.Within(d.applied_throttle_fraction, 0.0, 1.0);
    check.Finite(d.motor_speed_radps);
    check.Finite(d.motor_current_a);
    check.Finite(d.battery_voltage_v);
    check.Finite(d.battery_current_a);
    check.Within(d.battery_charge_fraction, 0.0, 1.0);
    check.Within(d.last_command_age_s, 0.0, 1e9);
    return check.Verdict();
  }
};

// ---------------------------------------------------------------------------------------------
template <>
struct Wire<m::Ranges> {
  using Type = teleop::msg::Ranges;
  using PubSub = CheckedPubSub<teleop::msg::RangesPubSubType>;
  static std::uint32_t Key(const Type& w) { return w.vehicle_id(); }
  static void ToWire(const m::Ranges& d, Type& w) {
    w.vehicle_id(d.header.key);
    HeaderToWire(d.header, w);
    w.laser_range_m(d.laser_range_m);
    w.laser_valid(d.laser_valid);
    w.ultrasonic_range_m(d.ultrasonic_range_m);
    w.ultrasonic_valid(d.ultrasonic_valid);
  }
  static SampleVerdict FromWire(const Type& w, m::Ranges& d) {
    Checker check;
    d.header.key = w.vehicle_id();
    HeaderFromWire(w, d.header);
    d.laser_range_m = w.laser_range_m();
    d.laser_valid = w.laser_valid();
    d.ultrasonic_range_m = w.ultrasonic_range_m();
    d.ultrasonic_valid = w.ultrasonic_valid();
    // A range flagged invalid carries no meaning and is not checked.
    if (d.laser_valid) check.Within(d.laser_range_m, 0.0, 1000.0);
    for (std::size_t i = 0; i < kUltrasonicCount; ++i) {
      if (d.ultrasonic_valid[i]) check.Within(d.ultrasonic_range_m[i], 0.0, 100.0);
    }
    return check.Verdict();
  }
};

// ---------------------------------------------------------------------------------------------
inline void PoseToWire(const m::PoseMessage& d, teleop::msg::Pose& w) {
  w.x_m(d.x_m);
  w.y_m(d.y_m);
  w.z_m(d.z_m);
  w.roll_rad(d.roll_rad);
  w.pitch_rad(d.pitch_rad);
  w.yaw_rad(d.yaw_rad);
}
inline void PoseFromWire(const teleop::msg::Pose& w, m::PoseMessage& d, Checker& check) {
  d = {w.x_m(), w.y_m(), w.z_m(), w.roll_rad(), w.pitch_rad(), w.yaw_rad()};
  check.Within(d.x_m, -10.0, 10.0);
  check.Within(d.y_m, -10.0, 10.0);
  check.Within(d.z_m, -10.0, 10.0);
  check.Within(d.roll_rad, -std::numbers::pi, std::numbers::pi);
  check.Within(d.pitch_rad, -std::numbers::pi, std::numbers::pi);
  check.Within(d.yaw_rad, -std::numbers::pi, std::numbers::pi);
}

template <>
struct Wire<m::PlatformState> {
  using Type = teleop::msg::PlatformState;
  using PubSub = CheckedPubSub<teleop::msg::PlatformStatePubSubType>;
  static std::uint32_t Key(const Type& w) { return w.platform_id(); }
  static void ToWire(const m::PlatformState& d, Type& w) {
    w.platform_id(d.header.key);
    HeaderToWire(d.header, w);
    w.mode(EnumToWire<m::PlatformMode, teleop::msg::PlatformMode>(d.mode));
    PoseToWire(d.X_AB_commanded, w.X_AB_commanded());
    PoseToWire(d.X_AB_encoder, w.X_AB_encoder());
    PoseToWire(d.X_AB_potentiometer, w.X_AB_potentiometer());
    w.fk_iterations(d.fk_iterations);
    w.fk_residual_m(d.fk_residual_m);
    w.leg_length_commanded_m(d.leg_length_commanded_m);
    w.leg_length_encoder_m(d.leg_length_encoder_m);
    w.potentiometer_length_m(d.potentiometer_length_m);
    w.actuator_force_n(d.actuator_force_n);
    w.latched_faults(d.latched_faults);
    w.loop_period_s(d.loop_period_s);
    w.loop_cycle_time_max_s(d.loop_cycle_time_max_s);
    w.loop_overruns(d.loop_overruns);
  }
  static SampleVerdict FromWire(const Type& w, m::PlatformState& d) {
    Checker check;
    d.header.key = w.platform_id();
    HeaderFromWire(w, d.header);
    d.mode = EnumFromWire<m::PlatformMode>(w.mode(), 6, check);
    PoseFromWire(w.X_AB_commanded(), d.X_AB_commanded, check);
    PoseFromWire(w.X_AB_encoder(), d.X_AB_encoder, check);
    PoseFromWire(w.X_AB_potentiometer(), d.X_AB_potentiometer, check);
    d.fk_iterations = w.fk_iterations();
    d.fk_residual_m = w.fk_residual_m();
    d.leg_length_commanded_m = w.leg_length_commanded_m();
    d.leg_length_encoder_m = w.leg_length_encoder_m();
    d.potentiometer_length_m = w.potentiometer_length_m();
    d.actuator_force_n = w.actuator_force_n();
    d.latched_faults = w.latched_faults();
    d.loop_period_s = w.loop_period_s();
    d.loop_cycle_time_max_s = w.loop_cycle_time_max_s();
    d.loop_overruns = w.loop_overruns();
    check.Within(d.fk_residual_m, 0.0, 1e3);
    check.Within(d.leg_length_commanded_m, 0.0, 10.0);
    check.Within(d.leg_length_encoder_m, 0.0, 10.0);
    check.Within(d.potentiometer_length_m, 0.0, 10.0);
    check.Finite(d.actuator_force_n);
    check.Within(d.loop_period_s, 0.0, 10.0);
    check.Within(d.loop_cycle_time_max_s, 0.0, 1e3);
    return check.Verdict();
  }
};

// ---------------------------------------------------------------------------------------------
template <>
struct Wire<m::Health> {
  using Type = teleop::msg::Health;
  using PubSub = CheckedPubSub<teleop::msg::HealthPubSubType>;
  static std::uint32_t Key(const Type& w) {
    // The instance is (system id, role); fold both into one number for the per-key checks.
    return w.system_id() * 16U + static_cast<std::uint32_t>(w.role());
  }
  static void ToWire(const m::Health& d, Type& w) {
    w.system_id(d.header.key);
    HeaderToWire(d.header, w);
    w.role(EnumToWire<m::Role, teleop::msg::Role>(d.role));
    w.mode_code(d.mode_code);
    StringToWire(d.mode_name, w.mode_name());
    w.latched_faults(d.latched_faults);
    w.active_faults(d.active_faults);
    StringToWire(d.version, w.version());
    w.uptime_s(d.uptime_s);
    w.rejected_samples(d.rejected_samples);
    w.foreign_writers(d.foreign_writers);
  }
  static SampleVerdict FromWire(const Type& w, m::Health& d) {
    Checker check;
    d.header.key = w.system_id();
    HeaderFromWire(w, d.header);
    d.role = EnumFromWire<m::Role>(w.role(), 6, check);
    d.mode_code = w.mode_code();
    StringFromWire(w.mode_name(), d.mode_name);
    d.latched_faults = w.latched_faults();
    d.active_faults = w.active_faults();
    StringFromWire(w.version(), d.version);
    d.uptime_s = w.uptime_s();
    d.rejected_samples = w.rejected_samples();
    d.foreign_writers = w.foreign_writers();
    check.Within(d.uptime_s, 0.0, 1e10);
    return check.Verdict();
  }
};

// Calls fn(std::type_identity<WireTraits>{}) for the wire type of `topic`.
template <class Fn>
decltype(auto) WithWire(TopicId topic, Fn&& fn) {
  switch (topic) {
    case TopicId::kDriverControls: return fn(std::type_identity<Wire<m::DriverControls>>{});
    case TopicId::kEmergencyStop: return fn(std::type_identity<Wire<m::EmergencyStop>>{});
    case TopicId::kVehicleState: return fn(std::type_identity<Wire<m::VehicleState>>{});
    case TopicId::kRanges: return fn(std::type_identity<Wire<m::Ranges>>{});
    case TopicId::kPlatformState: return fn(std::type_identity<Wire<m::PlatformState>>{});
    case TopicId::kHealth: break;
  }
  return fn(std::type_identity<Wire<m::Health>>{});
}

}  // namespace teleop::dds::internal
