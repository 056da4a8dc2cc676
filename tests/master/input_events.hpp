#pragma once
// For the tests of the operator's input: `struct input_event` records as a device sends them,
// and the button codes both the mapper's and the evdev reader's test mappings use.

#include <linux/input.h>

#include <cstdint>

namespace teleop::master::hw::test_support {

constexpr std::uint16_t kEnableButton = BTN_TRIGGER;
constexpr std::uint16_t kStopButton = BTN_THUMB;
constexpr std::uint16_t kClearButton = BTN_THUMB2;
constexpr std::uint16_t kGearUpButton = BTN_TOP;
constexpr std::uint16_t kGearDownButton = BTN_TOP2;
constexpr std::uint16_t kDriveButton = BTN_PINKIE;

inline input_event InputEvent(std::uint16_t type, std::uint16_t code, std::int32_t value) {
  input_event event{};
  event.type = type;
  event.code = code;
  event.value = value;
  return event;
}

}  // namespace teleop::master::hw::test_support
