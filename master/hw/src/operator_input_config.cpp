#include "teleop/master/hw/operator_input_config.hpp"

#include <linux/input-event-codes.h>

#include <limits>
#include <string>
#include <utility>

#include "teleop/core/config_reader.hpp"
#include "teleop/core/units.hpp"
#include "teleop/messages/driver_controls.hpp"

namespace teleop::master::hw {

namespace {

constexpr int kMaxDevices = 16;
// Room for every ABS_* and KEY_* code of linux/input-event-codes.h.
constexpr long long kMaxAbsCode = ABS_MAX;
constexpr long long kMaxKeyCode = KEY_MAX;

std::string EntryKey(std::string_view prefix, int number) {
  return std::string{prefix} + "_" + std::to_string(number);
}

std::size_t ReadDeviceIndex(ConfigMap& map, std::size_t device_count) {
  // Devices are numbered from 1 in the file, as they are listed (device_1, device_2, ...).
  const long long number = map.Integer("device", 1, static_cast<long long>(device_count));
  return static_cast<std::size_t>(number - 1);
}

AxisConfig ReadAxis(ConfigMap map, std::size_t device_count) {
  AxisConfig axis;
  axis.device_index = ReadDeviceIndex(map, device_count);
  axis.code = static_cast<std::uint16_t>(map.Integer("code", 0, kMaxAbsCode));
  const bool has_min = map.Has("raw_min");
  const bool has_max = map.Has("raw_max");
  if (has_min != has_max) {
    map.Fail(has_min ? "raw_max" : "raw_min",
             "give both raw_min and raw_max, or neither (then the device reports them)");
  }
  if (has_min) {
    constexpr long long kLo = std::numeric_limits<std::int32_t>::min();
    constexpr long long kHi = std::numeric_limits<std::int32_t>::max();
    axis.raw_min = static_cast<std::int32_t>(map.Integer("raw_min", kLo, kHi));
    axis.raw_max = static_cast<std::int32_t>(map.Integer("raw_max", kLo, kHi));
    if (!(*axis.raw_min < *axis.raw_max)) {
      map.Fail("raw_max", "must be greater than raw_min");
    }
  }
  // Half the travel or more ignored would leave no usable control.
  axis.dead_zone_fraction =
      map.Number("dead_zone_fraction", {0.0, 0.5, false, true});
  axis.inverted = map.Boolean("inverted");
  map.Finish();
  return axis;
}

ButtonConfig ReadButton(ConfigMap map, std::size_t device_count) {
  ButtonConfig button;
  button.device_index = ReadDeviceIndex(map, device_count);
  button.code = static_cast<std::uint16_t>(map.Integer("code", 0, kMaxKeyCode));
  map.Finish();
  return button;
}

std::optional<ButtonConfig> ReadOptionalButton(ConfigMap& buttons, std::string_view key,
                                               std::size_t device_count) {
  if (!buttons.Has(key)) {
    return std::nullopt;
  }
  return ReadButton(buttons.Map(key), device_count);
}

OperatorInputConfig ReadConfig(ConfigMap root) {
  OperatorInputConfig config;
  {
    ConfigMap devices = root.Map("devices");
    for (int number = 1; number <= kMaxDevices && devices.Has(EntryKey("device", number));
         ++number) {
      ConfigMap device = devices.Map(EntryKey("device", number));
      InputDeviceConfig entry;
      const bool by_path = device.Has("path");
      const bool by_name = device.Has("name");
      if (by_path == by_name) {
        device.Fail(by_path ? "name" : "path", "give exactly one of path and name");
      }
      if (by_path) {
        entry.path = device.String("path");
        if (entry.path.empty()) device.Fail("path", "must not be empty");
      } else {
        entry.name = device.String("name");
        if (entry.name.empty()) device.Fail("name", "must not be empty");
      }
      device.Finish();
      config.devices.push_back(std::move(entry));
    }
    if (config.devices.empty()) {
      devices.Fail("device_1", "at least one device (device_1) is required");
    }
    devices.Finish();
  }
  if (root.Has("search_directory")) {
    config.search_directory = root.String("search_directory");
  }
  const std::size_t count = config.devices.size();
  {
    ConfigMap axes = root.Map("axes");
    config.steering = ReadAxis(axes.Map("steering"), count);
    config.throttle = ReadAxis(axes.Map("throttle"), count);
    config.brake = ReadAxis(axes.Map("brake"), count);
    axes.Finish();
  }
  // No wider than a driver-controls sample may carry (the vehicle protocol's SteeringCommand):
  // a wheel mapped beyond it would ask for angles the vehicle refuses.
  config.max_road_wheel_angle_rad = DegToRad(root.Number(
      "max_road_wheel_angle_deg", {0.0, RadToDeg(messages::kMaxSteeringAngleRad), true, false}));
  {
    ConfigMap buttons = root.Map("buttons");
    config.enable = ReadButton(buttons.Map("enable"), count);
    config.emergency_stop = ReadButton(buttons.Map("emergency_stop"), count);
    config.emergency_stop_clear = ReadButton(buttons.Map("emergency_stop_clear"), count);
    config.reset = ReadOptionalButton(buttons, "reset", count);
    config.gear_up = ReadOptionalButton(buttons, "gear_up", count);
    config.gear_down = ReadOptionalButton(buttons, "gear_down", count);
    config.gear_park = ReadOptionalButton(buttons, "gear_park", count);
    config.gear_reverse = ReadOptionalButton(buttons, "gear_reverse", count);
    config.gear_neutral = ReadOptionalButton(buttons, "gear_neutral", count);
    config.gear_drive = ReadOptionalButton(buttons, "gear_drive", count);
    if (config.gear_up.has_value() != config.gear_down.has_value()) {
      buttons.Fail(config.gear_up ? "gear_down" : "gear_up", "give both gear_up and gear_down");
    }
    if (!config.gear_up && !config.gear_park && !config.gear_reverse && !config.gear_neutral &&
        !config.gear_drive) {
      buttons.Fail("gear_up", "no button selects a gear: give gear_up and gear_down, or one "
                              "or more of gear_park, gear_reverse, gear_neutral, gear_drive");
    }
    buttons.Finish();
  }
  config.reopen_interval_s = root.Number("reopen_interval_s", NumberRange::Closed(0.01, 60.0));
  root.Finish();
  return config;
}

}  // namespace

OperatorInputConfig LoadOperatorInputConfig(const std::filesystem::path& path) {
  return ReadConfig(ConfigMap::LoadFile(path));
}

OperatorInputConfig ParseOperatorInputConfig(std::string_view yaml_text, std::string source_name) {
  return ReadConfig(ConfigMap::LoadString(yaml_text, std::move(source_name)));
}

}  // namespace teleop::master::hw
