// The slave's configuration file: the shipped file loads, and every kind of bad file is an
// error naming the file, the line and the key.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "config_error.hpp"
#include "teleop/can/vehicle_protocol.hpp"
#include "teleop/core/config_reader.hpp"
#include "teleop/slave/config_bounds.hpp"
#include "teleop/slave/slave_config.hpp"

namespace teleop::slave {
namespace {

std::string ShippedText() {
  std::ifstream in(TELEOP_SLAVE_YAML);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

TEST(SlaveConfig, ShippedFileLoadsWithTheDefaults) {
  const SlaveConfig config = LoadSlaveConfig(TELEOP_SLAVE_YAML);
  EXPECT_EQ(config.loop_rate_hz, 200.0);
  EXPECT_EQ(config.can_interface, "vcan0");
  EXPECT_EQ(config.brake.full_stroke_m, 0.05);
  EXPECT_EQ(config.brake.cable_pid.output_max, 0.05);
  EXPECT_EQ(config.steering.pid.output_min, -config.supervisor.max_steering_angle_rad);
  const SafetySupervisorConfig defaults;
  EXPECT_EQ(config.supervisor.link_loss_timeout_s, defaults.link_loss_timeout_s);
  EXPECT_EQ(config.supervisor.loop_stall_timeout_s, defaults.loop_stall_timeout_s);
  EXPECT_EQ(config.supervisor.max_consecutive_e2e_errors, defaults.max_consecutive_e2e_errors);
  EXPECT_EQ(config.supervisor.hold_brake_fraction, defaults.hold_brake_fraction);
}

void ExpectError(const std::string& text, const std::string& key, const std::string& what) {
  SCOPED_TRACE(key);
  const ConfigError error = test::ConfigErrorOf([&] { (void)ParseSlaveConfig(text, "slave.yaml"); });
  EXPECT_EQ(error.file(), "slave.yaml");
  EXPECT_EQ(error.key(), key) << error.what();
  EXPECT_GT(error.line(), 0) << error.what();
  EXPECT_NE(std::string(error.what()).find(what), std::string::npos) << error.what();
}

TEST(SlaveConfig, UnknownKeyIsAnError) {
  ExpectError(Replace(ShippedText(), "  rate_hz: 200", "  rate_hz: 200\n  rate_khz: 0.2"),
              "loop.rate_khz", "");
}

TEST(SlaveConfig, MissingKeyIsAnError) {
  ExpectError(Replace(ShippedText(), "  tracking_error_rad: 0.1", "  # tracking_error_rad: 0.1"),
              "steering.tracking_error_rad", "");
}

TEST(SlaveConfig, OutOfRangeValueIsAnError) {
  ExpectError(Replace(ShippedText(), "hold_brake_fraction: 0.6", "hold_brake_fraction: 1.5"),
              "supervisor.hold_brake_fraction", "");
  ExpectError(Replace(ShippedText(), "max_rate_radps: 0.6", "max_rate_radps: -1"),
              "steering.max_rate_radps", "");
  ExpectError(Replace(ShippedText(), "cable_slack_m: 0.005", "cable_slack_m: 0.06"),
              "brake.cable_slack_m", "full_stroke_m");
}

TEST(SlaveConfig, WrongTypeIsAnError) {
  ExpectError(Replace(ShippedText(), "kp: 0.3", "kp: fast"), "brake.cable_pid.kp", "");
}

TEST(SlaveConfig, AGainWithoutItsUnitIsAnError) {
  // The deceleration loop's gains have units (brake fraction per m/s^2 ...): a bare `kp`
  // there is not taken for them.
  try {
    (void)ParseSlaveConfig(Replace(ShippedText(), "kp_s2pm: 0.1", "kp: 0.1"), "slave.yaml");
    FAIL() << "a bare kp accepted";
  } catch (const ConfigError& error) {
    EXPECT_EQ(error.key().rfind("brake.deceleration_pid.", 0), 0U) << error.what();
    EXPECT_NE(std::string(error.what()).find("kp_s2pm"), std::string::npos) << error.what();
  }
}

// --- Hard bounds ------------------------------------------------------------------------------

// One change to the shipped file: `from` (the first occurrence after `section`) becomes `to`.
struct Edit {
  const char* section;  // e.g. "\nsupervisor:\n"; the edit applies after it
  const char* from;
  const char* to;
};

struct Edited {
  std::string text;
  int line = 0;  // 1-based line of the edit
};

// The 1-based line of the character at `at`.
int LineAt(const std::string& text, std::size_t at) {
  return 1 + static_cast<int>(
                 std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
}

Edited Apply(std::string text, const Edit& edit) {
  const std::size_t section = text.find(edit.section);
  EXPECT_NE(section, std::string::npos) << edit.section;
  const std::size_t at = text.find(edit.from, section == std::string::npos ? 0 : section);
  EXPECT_NE(at, std::string::npos) << edit.from;
  if (section == std::string::npos || at == std::string::npos) return {text, 0};
  text.replace(at, std::string(edit.from).size(), edit.to);
  const int line = LineAt(text, at);
  return {text, line};
}

constexpr const char* kCan = "\ncan:\n";
constexpr const char* kThrottle = "\nthrottle:\n";
constexpr const char* kBrake = "\nbrake:\n";
constexpr const char* kDecelerationPid = "\n  deceleration_pid:";
constexpr const char* kCablePid = "\n  cable_pid:";
constexpr const char* kSteering = "\nsteering:\n";
constexpr const char* kSupervisor = "\nsupervisor:\n";

struct DangerousSetting {
  Edit edit;
  const char* key;   // the key the error must name
  const char* what;  // a part of its message
  // The text (its first occurrence) on whose line the error is, when not the edited line: a
  // rule between two sections blames the key it is about.
  const char* error_at = nullptr;
};

// Each setting that would loosen safety, beyond its bound: refused, naming the file, the line
// of the value and the key. Values just past a bound sit beside absurd ones, so that a bound
// that is off (or compares the wrong way) fails here.
const DangerousSetting kDangerousSettings[] = {
    {{kSupervisor, "link_loss_timeout_s: 0.100", "link_loss_timeout_s: 1e12"},
     "supervisor.link_loss_timeout_s", "out of range"},
    {{kSupervisor, "link_loss_timeout_s: 0.100", "link_loss_timeout_s: 0.5001"},
     "supervisor.link_loss_timeout_s", "out of range"},
    {{kSupervisor, "link_loss_timeout_s: 0.100", "link_loss_timeout_s: 0"},
     "supervisor.link_loss_timeout_s", "out of range"},
    {{kSupervisor, "max_command_age_s: 0.100", "max_command_age_s: 1e12"},
     "supervisor.max_command_age_s", "out of range"},
    {{kSupervisor, "max_command_age_s: 0.100", "max_command_age_s: 0.5001"},
     "supervisor.max_command_age_s", "out of range"},
    {{kSupervisor, "max_command_lead_s: 0.020", "max_command_lead_s: 0.11"},
     "supervisor.max_command_lead_s", "out of range"},
    {{kSupervisor, "controlled_stop_deceleration_mps2: 2.5",
      "controlled_stop_deceleration_mps2: 9"},
     "supervisor.controlled_stop_deceleration_mps2", "out of range"},
    {{kSupervisor, "controlled_stop_deceleration_mps2: 2.5",
      "controlled_stop_deceleration_mps2: 0.9"},
     "supervisor.controlled_stop_deceleration_mps2", "out of range"},
    {{kSupervisor, "controlled_stop_deceleration_mps2: 2.5",
      "controlled_stop_deceleration_mps2: 3.1"},
     "supervisor.controlled_stop_deceleration_mps2", "max_brake_deceleration_mps2"},
    {{kSupervisor, "max_brake_deceleration_mps2: 3.0", "max_brake_deceleration_mps2: 9.81"},
     "supervisor.max_brake_deceleration_mps2", "out of range"},
    {{kBrake, "max_deceleration_mps2: 3.5", "max_deceleration_mps2: 2.9"},
     "supervisor.max_brake_deceleration_mps2", "brake.max_deceleration_mps2",
     "max_brake_deceleration_mps2:"},
    {{kSupervisor, "obstacle_margin_m: 0.5", "obstacle_margin_m: 0.19"},
     "supervisor.obstacle_margin_m", "out of range"},
    {{kSupervisor, "obstacle_reaction_time_s: 0.2", "obstacle_reaction_time_s: 0.09"},
     "supervisor.obstacle_reaction_time_s", "out of range"},
    {{kSupervisor, "max_consecutive_e2e_errors: 3", "max_consecutive_e2e_errors: 6"},
     "supervisor.max_consecutive_e2e_errors", "out of range"},
    {{kSupervisor, "arm_max_throttle_fraction: 0.02", "arm_max_throttle_fraction: 1"},
     "supervisor.arm_max_throttle_fraction", "out of range"},
    {{kSupervisor, "arm_max_throttle_fraction: 0.02", "arm_max_throttle_fraction: 0.051"},
     "supervisor.arm_max_throttle_fraction", "out of range"},
    {{kSupervisor, "arm_min_brake_fraction: 0.2", "arm_min_brake_fraction: 0.09"},
     "supervisor.arm_min_brake_fraction", "out of range"},
    {{kSupervisor, "hold_brake_fraction: 0.6", "hold_brake_fraction: 0.29"},
     "supervisor.hold_brake_fraction", "out of range"},
    {{kSupervisor, "standstill_speed_mps: 0.05", "standstill_speed_mps: 1e9"},
     "supervisor.standstill_speed_mps", "out of range"},
    {{kSupervisor, "standstill_speed_mps: 0.05", "standstill_speed_mps: 0.11"},
     "supervisor.standstill_speed_mps", "out of range"},
    {{kSupervisor, "max_steering_angle_rad: 0.536", "max_steering_angle_rad: 0.5501"},
     "supervisor.max_steering_angle_rad", "out of range"},
    {{kThrottle, "rise_rate_per_s: 0.5", "rise_rate_per_s: 1e9"}, "throttle.rise_rate_per_s",
     "out of range"},
    {{kThrottle, "rise_rate_per_s: 0.5", "rise_rate_per_s: 2.01"}, "throttle.rise_rate_per_s",
     "out of range"},
    {{kThrottle, "fall_rate_per_s: 4.0", "fall_rate_per_s: 0.99"}, "throttle.fall_rate_per_s",
     "out of range"},
    {{kThrottle, "fall_rate_per_s: 4.0", "fall_rate_per_s: 1e300"}, "throttle.fall_rate_per_s",
     "out of range"},
    {{kThrottle, "speed_limit_mps: 5.5", "speed_limit_mps: 6.05"}, "throttle.speed_limit_mps",
     "out of range"},
    {{kBrake, "full_stroke_m: 0.05", "full_stroke_m: 0.0501"}, "brake.full_stroke_m",
     "out of range"},
    {{kBrake, "max_deceleration_mps2: 3.5", "max_deceleration_mps2: 3.51"},
     "brake.max_deceleration_mps2", "out of range"},
    {{kBrake, "tracking_error_m: 0.01", "tracking_error_m: 0.021"}, "brake.tracking_error_m",
     "out of range"},
    {{kBrake, "tracking_time_s: 0.8", "tracking_time_s: 1e9"}, "brake.tracking_time_s",
     "out of range"},
    {{kDecelerationPid, "kp_s2pm: 0.1", "kp_s2pm: 1e300"}, "brake.deceleration_pid.kp_s2pm",
     "out of range"},
    {{kDecelerationPid, "kp_s2pm: 0.1", "kp_s2pm: 1.01"}, "brake.deceleration_pid.kp_s2pm",
     "out of range"},
    {{kDecelerationPid, "ki_spm: 1.5", "ki_spm: 20.1"}, "brake.deceleration_pid.ki_spm",
     "out of range"},
    {{kCablePid, "kp: 0.3", "kp: 2.01"}, "brake.cable_pid.kp", "out of range"},
    {{kCablePid, "ki_per_s: 4.0", "ki_per_s: 50.1"}, "brake.cable_pid.ki_per_s", "out of range"},
    {{kCablePid, "kd_s: 0.0", "kd_s: 0.051"}, "brake.cable_pid.kd_s", "out of range"},
    {{kCablePid, "derivative_filter_time_constant_s: 0.02",
      "derivative_filter_time_constant_s: 0.51"},
     "brake.cable_pid.derivative_filter_time_constant_s", "out of range"},
    {{kCablePid, "back_calculation_gain_per_s: 10.0", "back_calculation_gain_per_s: 100.1"},
     "brake.cable_pid.back_calculation_gain_per_s", "out of range"},
    {{kSteering, "max_rate_radps: 0.6", "max_rate_radps: 2.01"}, "steering.max_rate_radps",
     "out of range"},
    {{kSteering, "kp: 0.3", "kp: 1e300"}, "steering.pid.kp", "out of range"},
    {{kSteering, "ki_per_s: 3.0", "ki_per_s: 1e9"}, "steering.pid.ki_per_s", "out of range"},
    {{kSteering, "tracking_error_rad: 0.1", "tracking_error_rad: 0.21"},
     "steering.tracking_error_rad", "out of range"},
    {{kSteering, "tracking_time_s: 0.5", "tracking_time_s: 1.01"}, "steering.tracking_time_s",
     "out of range"},
    {{kCan, "timeout_scale: 1.0", "timeout_scale: 20.1"}, "can.timeout_scale", "out of range"},
    {{kCan, "startup_grace_s: 1.0", "startup_grace_s: 5.1"}, "can.startup_grace_s",
     "out of range"},
};

TEST(SlaveConfigBounds, EachDangerousSettingIsRefusedNamingItsFileLineAndKey) {
  for (const DangerousSetting& setting : kDangerousSettings) {
    SCOPED_TRACE(setting.edit.to);
    const Edited edited = Apply(ShippedText(), setting.edit);
    int line = edited.line;
    if (setting.error_at != nullptr) {
      const std::size_t at = edited.text.find(setting.error_at);
      ASSERT_NE(at, std::string::npos);
      line = LineAt(edited.text, at);
    }
    try {
      (void)ParseSlaveConfig(edited.text, "slave.yaml");
      ADD_FAILURE() << "accepted";
    } catch (const ConfigError& error) {
      EXPECT_EQ(error.file(), "slave.yaml");
      EXPECT_EQ(error.line(), line) << error.what();
      EXPECT_EQ(error.key(), setting.key) << error.what();
      EXPECT_NE(std::string(error.what()).find(setting.what), std::string::npos) << error.what();
    }
  }
}

// Every value at its bound is accepted: the bounds are where their comments say, inclusive.
TEST(SlaveConfigBounds, ValuesAtTheirBoundsLoad) {
  const std::vector<std::vector<Edit>> at_bounds = {
      {{kSupervisor, "link_loss_timeout_s: 0.100", "link_loss_timeout_s: 0.5"},
       {kSupervisor, "max_command_age_s: 0.100", "max_command_age_s: 0.5"}},
      {{kSupervisor, "max_command_lead_s: 0.020", "max_command_lead_s: 0.1"}},
      {{kSupervisor, "controlled_stop_deceleration_mps2: 2.5",
        "controlled_stop_deceleration_mps2: 1"}},
      {{kSupervisor, "max_brake_deceleration_mps2: 3.0", "max_brake_deceleration_mps2: 3.5"},
       {kSupervisor, "controlled_stop_deceleration_mps2: 2.5",
        "controlled_stop_deceleration_mps2: 3.5"}},
      {{kSupervisor, "obstacle_margin_m: 0.5", "obstacle_margin_m: 0.2"},
       {kSupervisor, "obstacle_reaction_time_s: 0.2", "obstacle_reaction_time_s: 0.1"}},
      {{kSupervisor, "max_consecutive_e2e_errors: 3", "max_consecutive_e2e_errors: 5"}},
      {{kSupervisor, "arm_max_throttle_fraction: 0.02", "arm_max_throttle_fraction: 0.05"},
       {kSupervisor, "arm_min_brake_fraction: 0.2", "arm_min_brake_fraction: 0.1"},
       {kSupervisor, "hold_brake_fraction: 0.6", "hold_brake_fraction: 0.3"}},
      {{kSupervisor, "standstill_speed_mps: 0.05", "standstill_speed_mps: 0.1"}},
      {{kSupervisor, "max_steering_angle_rad: 0.536", "max_steering_angle_rad: 0.55"}},
      {{kThrottle, "rise_rate_per_s: 0.5", "rise_rate_per_s: 2"},
       {kThrottle, "fall_rate_per_s: 4.0", "fall_rate_per_s: 1"},
       {kThrottle, "speed_limit_mps: 5.5", "speed_limit_mps: 6"}},
      {{kThrottle, "fall_rate_per_s: 4.0", "fall_rate_per_s: 1000"}},
      {{kBrake, "tracking_error_m: 0.01", "tracking_error_m: 0.02"},
       {kBrake, "tracking_time_s: 0.8", "tracking_time_s: 1"}},
      {{kDecelerationPid, "kp_s2pm: 0.1", "kp_s2pm: 1"},
       {kDecelerationPid, "ki_spm: 1.5", "ki_spm: 20"},
       {kCablePid, "kp: 0.3", "kp: 2"},
       {kCablePid, "ki_per_s: 4.0", "ki_per_s: 50"},
       {kCablePid, "kd_s: 0.0", "kd_s: 0.05"},
       {kCablePid, "derivative_filter_time_constant_s: 0.02",
        "derivative_filter_time_constant_s: 0.5"},
       {kCablePid, "back_calculation_gain_per_s: 10.0", "back_calculation_gain_per_s: 100"}},
      {{kSteering, "max_rate_radps: 0.6", "max_rate_radps: 2"},
       {kSteering, "tracking_error_rad: 0.1", "tracking_error_rad: 0.2"},
       {kSteering, "tracking_time_s: 0.5", "tracking_time_s: 1"}},
      {{kCan, "timeout_scale: 1.0", "timeout_scale: 20"},
       {kCan, "startup_grace_s: 1.0", "startup_grace_s: 5"}},
  };
  for (const std::vector<Edit>& edits : at_bounds) {
    std::string text = ShippedText();
    for (const Edit& edit : edits) text = Apply(text, edit).text;
    SCOPED_TRACE(edits.front().to);
    EXPECT_NO_THROW((void)ParseSlaveConfig(text, "slave.yaml"));
  }
}

// The limits that the CAN commands carry are the protocol table's, not copies of them.
TEST(SlaveConfigBounds, CommandLimitsAreTheProtocolTablesSignalRanges) {
  using can::FindSignal;
  namespace id = can::message_id;
  EXPECT_EQ(bounds::MaxSteeringAngle_rad(),
            FindSignal(id::kSteeringCommand, "road_wheel_angle_rad")->max);
  EXPECT_EQ(bounds::MaxSteeringRate_radps(),
            FindSignal(id::kSteeringCommand, "max_rate_radps")->max);
  EXPECT_EQ(bounds::MaxBrakeStroke_m(), FindSignal(id::kBrakeCommand, "cable_position_m")->max);
  EXPECT_EQ(bounds::MaxSpeedLimit_mps(), FindSignal(id::kDriveCommand, "speed_limit_mps")->max);
}

// The supervisor's own precondition (SafetySupervisorConfigError) applies the bounds the
// loader applies: one step beyond each finite bound is refused there too, naming the field.
TEST(SlaveConfigBounds, TheSupervisorsPreconditionUsesTheSameBounds) {
  for (const bounds::SupervisorSetting& setting : bounds::SupervisorSettings()) {
    SCOPED_TRACE(std::string(setting.key));
    for (const double beyond : {setting.range.max * 1.0001 + 1e-9, setting.range.min - 1e-9,
                                std::numeric_limits<double>::quiet_NaN()}) {
      if (std::isinf(beyond)) continue;
      SafetySupervisorConfig config;
      config.*setting.field = beyond;
      EXPECT_EQ(SafetySupervisorConfigError(config).rfind(std::string(setting.key), 0), 0U)
          << beyond << ": " << SafetySupervisorConfigError(config);
    }
  }
  for (const bounds::SupervisorSetting& setting : bounds::SupervisorSettings()) {
    // An exclusive lower bound is itself refused.
    if (!setting.range.min_exclusive) continue;
    SCOPED_TRACE(std::string(setting.key));
    SafetySupervisorConfig config;
    config.*setting.field = setting.range.min;
    EXPECT_EQ(SafetySupervisorConfigError(config).rfind(std::string(setting.key), 0), 0U);
  }
  SafetySupervisorConfig config;
  for (const long long accepted :
       {bounds::kMinConsecutiveE2eErrors, bounds::kMaxConsecutiveE2eErrors}) {
    config.max_consecutive_e2e_errors = static_cast<std::uint32_t>(accepted);
    EXPECT_EQ(SafetySupervisorConfigError(config), "") << accepted;
  }
  config.max_consecutive_e2e_errors =
      static_cast<std::uint32_t>(bounds::kMaxConsecutiveE2eErrors + 1);
  EXPECT_EQ(SafetySupervisorConfigError(config).rfind("max_consecutive_e2e_errors", 0), 0U);
  config.max_consecutive_e2e_errors = 0;
  EXPECT_EQ(SafetySupervisorConfigError(config).rfind("max_consecutive_e2e_errors", 0), 0U);
  EXPECT_EQ(SafetySupervisorConfigError(SafetySupervisorConfig{}), "");
  // A controlled stop harder than maximum braking is refused; as hard is not.
  SafetySupervisorConfig hard;
  hard.max_brake_deceleration_mps2 = 3.0;
  hard.controlled_stop_deceleration_mps2 = 3.0;
  EXPECT_EQ(SafetySupervisorConfigError(hard), "");
  hard.controlled_stop_deceleration_mps2 = 3.01;
  EXPECT_EQ(SafetySupervisorConfigError(hard).rfind("controlled_stop_deceleration_mps2", 0), 0U);
}

}  // namespace
}  // namespace teleop::slave
