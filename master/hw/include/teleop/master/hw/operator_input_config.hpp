#pragma once
/// @file
/// The mapping of the operator's evdev devices (deploy/config/operator.yaml): which device
/// and code is the wheel, each pedal and each button, with ranges, dead zones and inversion;
/// and its loader. Read once at start-up; the mapper (operator_input_mapper.hpp) and the
/// device reader (operator_input.hpp) take the validated struct.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace teleop::master::hw {

/// One input device: by its node path, or by the name it reports (EVIOCGNAME), searched for
/// among `<search_directory>/event*`. Exactly one of `path` and `name` is non-empty.
struct InputDeviceConfig {
  std::filesystem::path path;
  std::string name;
};

/// One EV_ABS axis.
struct AxisConfig {
  std::size_t device_index = 0;  ///< into OperatorInputConfig::devices
  std::uint16_t code = 0;        ///< ABS_* code (linux/input-event-codes.h), e.g. ABS_X = 0
  /// Raw range; when absent, read from the device (EVIOCGABS) each time it is opened, and a
  /// device that cannot report it counts as not opened.
  std::optional<std::int32_t> raw_min;
  std::optional<std::int32_t> raw_max;
  /// Fraction of the travel ignored: at the released end of a pedal, around the centre of
  /// the wheel (of each half-travel). The rest is rescaled to the full output range.
  double dead_zone_fraction = 0.0;
  /// Raw max means released pedal / full left. Most wheels report raw max at full right, so
  /// a wheel normally needs `inverted: true` for the positive-left convention.
  bool inverted = false;
};

/// One EV_KEY button.
struct ButtonConfig {
  std::size_t device_index = 0;
  std::uint16_t code = 0;  ///< KEY_* / BTN_* code, e.g. BTN_TRIGGER = 288
};

/// The evdev mapping, as loaded from deploy/config/operator.yaml.
struct OperatorInputConfig {
  std::vector<InputDeviceConfig> devices;  ///< at least one
  std::filesystem::path search_directory = "/dev/input";
  AxisConfig steering;
  AxisConfig throttle;
  AxisConfig brake;
  /// Road-wheel angle at full lock either way (rad), in (0, 1].
  double max_road_wheel_angle_rad = 0.5;
  ButtonConfig enable;                ///< the dead-man: enabled only while held
  ButtonConfig emergency_stop;        ///< latches on press
  ButtonConfig emergency_stop_clear;  ///< clears the latch (while the stop is not held)
  /// Asks the vehicle to clear a latched stop: reset_request while held (the master holds a
  /// press for at least its reset hold time). Optional: a terminal can give the reset too.
  std::optional<ButtonConfig> reset;
  std::optional<ButtonConfig> gear_up;  ///< park -> reverse -> neutral -> drive
  std::optional<ButtonConfig> gear_down;
  std::optional<ButtonConfig> gear_park;
  std::optional<ButtonConfig> gear_reverse;
  std::optional<ButtonConfig> gear_neutral;
  std::optional<ButtonConfig> gear_drive;
  /// Least time between reopening attempts of a lost device (s).
  double reopen_interval_s = 0.5;
};

/// Loads and validates operator.yaml (format in that file). Throws teleop::ConfigError naming
/// file, line and key. Does not touch any device: a device that does not exist is a run-time
/// "device lost", not a configuration error.
[[nodiscard]] OperatorInputConfig LoadOperatorInputConfig(const std::filesystem::path& path);
/// The same for text in memory; `source_name` stands for the file name in errors.
[[nodiscard]] OperatorInputConfig ParseOperatorInputConfig(std::string_view yaml_text,
                                                           std::string source_name);

}  // namespace teleop::master::hw
