#include "teleop/master/hw/operator_input_mapper.hpp"

#include <algorithm>
#include <cmath>

#include "teleop/core/demand.hpp"

namespace teleop::master::hw {

enum class OperatorInputMapper::Control : std::uint8_t {
  kEnable,
  kEmergencyStop,
  kEmergencyStopClear,
  kGearUp,
  kGearDown,
  kGearPark,
  kGearReverse,
  kGearNeutral,
  kGearDrive,
  kReset,
};

namespace {

constexpr std::size_t kControlCount = 10;

// evdev key values: the kernel sends only these three.
constexpr std::int32_t kKeyReleased = 0;
constexpr std::int32_t kKeyPressed = 1;
constexpr std::int32_t kKeyRepeated = 2;

// The part of the travel in [0, 1] past the dead zone, rescaled to [0, 1].
double PastDeadZone(double fraction, double dead_zone) noexcept {
  if (fraction <= dead_zone) return 0.0;
  return (fraction - dead_zone) / (1.0 - dead_zone);
}

messages::Gear StepGear(messages::Gear gear, int step) noexcept {
  const int index = std::clamp(static_cast<int>(gear) + step, 0,
                               static_cast<int>(messages::Gear::kDrive));
  return static_cast<messages::Gear>(index);
}

}  // namespace

OperatorInputMapper::OperatorInputMapper(const OperatorInputConfig& config)
    : device_count_{config.devices.size()},
      max_road_wheel_angle_rad_{config.max_road_wheel_angle_rad},
      devices_(config.devices.size()) {
  axes_[static_cast<std::size_t>(MappedAxis::kSteering)].config = config.steering;
  axes_[static_cast<std::size_t>(MappedAxis::kThrottle)].config = config.throttle;
  axes_[static_cast<std::size_t>(MappedAxis::kBrake)].config = config.brake;
  for (Axis& axis : axes_) {
    TELEOP_DEMAND(axis.config.device_index < device_count_, "axis device index out of range");
    if (axis.config.raw_min && axis.config.raw_max) {
      TELEOP_DEMAND(*axis.config.raw_min < *axis.config.raw_max, "axis raw range is empty");
      axis.raw_min = *axis.config.raw_min;
      axis.raw_max = *axis.config.raw_max;
    }
  }
  buttons_.reserve(kControlCount);
  const auto add = [&](Control control, const std::optional<ButtonConfig>& button) {
    if (!button) return;
    TELEOP_DEMAND(button->device_index < device_count_, "button device index out of range");
    buttons_.push_back(Button{control, *button, false, false, false});
  };
  add(Control::kEnable, config.enable);
  add(Control::kEmergencyStop, config.emergency_stop);
  add(Control::kEmergencyStopClear, config.emergency_stop_clear);
  add(Control::kGearUp, config.gear_up);
  add(Control::kGearDown, config.gear_down);
  add(Control::kGearPark, config.gear_park);
  add(Control::kGearReverse, config.gear_reverse);
  add(Control::kGearNeutral, config.gear_neutral);
  add(Control::kGearDrive, config.gear_drive);
  add(Control::kReset, config.reset);
  static_assert(kControlCount == 10);
}

std::optional<std::uint16_t> OperatorInputMapper::AxisCodeOn(std::size_t device,
                                                             MappedAxis axis) const noexcept {
  const Axis& mapped = axes_[static_cast<std::size_t>(axis)];
  if (mapped.config.device_index != device) return std::nullopt;
  return mapped.config.code;
}

OpenVerdict OperatorInputMapper::DeviceOpened(std::size_t device,
                                              const AxisReports& reports) noexcept {
  TELEOP_DEMAND(device < device_count_, "no such device");
  for (std::size_t i = 0; i < axes_.size(); ++i) {
    const Axis& axis = axes_[i];
    if (axis.config.device_index != device || axis.config.raw_min) continue;
    if (!reports[i]) return OpenVerdict::kRangeNotReported;
    if (!(reports[i]->minimum < reports[i]->maximum)) return OpenVerdict::kRangeEmpty;
  }
  for (std::size_t i = 0; i < axes_.size(); ++i) {
    Axis& axis = axes_[i];
    if (axis.config.device_index != device) continue;
    if (!axis.config.raw_min) {
      axis.raw_min = reports[i]->minimum;
      axis.raw_max = reports[i]->maximum;
    }
    // Without a reading (a pipe, or an ioctl that failed) the axis rests until its first
    // event.
    axis.known = reports[i].has_value();
    axis.raw = reports[i] ? reports[i]->value : 0;
  }
  ForgetFrame(device);
  // A fresh open starts with the dead-man released: holding it through an unplug must not
  // re-enable the vehicle by itself.
  ReleaseButtons(device);
  devices_[device] = DeviceState{true, false};
  return OpenVerdict::kUsable;
}

void OperatorInputMapper::DeviceLost(std::size_t device) noexcept {
  TELEOP_DEMAND(device < device_count_, "no such device");
  ForgetFrame(device);
  ReleaseButtons(device);
  devices_[device] = DeviceState{false, false};
}

bool OperatorInputMapper::open(std::size_t device) const noexcept {
  return device < device_count_ && devices_[device].open;
}

void OperatorInputMapper::ForgetFrame(std::size_t device) noexcept {
  for (Axis& axis : axes_) {
    if (axis.config.device_index == device) axis.pending = false;
  }
  for (Button& button : buttons_) {
    if (button.config.device_index != device) continue;
    button.pressed_in_frame = false;
    button.pending_held = button.held;
  }
}

void OperatorInputMapper::ReleaseButtons(std::size_t device) noexcept {
  for (Button& button : buttons_) {
    if (button.config.device_index != device) continue;
    button.held = false;
    button.pending_held = false;
    button.pressed_in_frame = false;
  }
}

void OperatorInputMapper::CommitFrame(std::size_t device) noexcept {
  for (Axis& axis : axes_) {
    if (axis.config.device_index == device && axis.pending) {
      axis.raw = axis.pending_raw;
      axis.known = true;
      axis.pending = false;
    }
  }
  for (Button& button : buttons_) {
    if (button.config.device_index != device) continue;
    const bool pressed = button.pressed_in_frame;
    button.held = button.pending_held;
    button.pressed_in_frame = false;
    if (!pressed) continue;
    switch (button.control) {
      case Control::kEmergencyStopClear:
        if (!EmergencyStopHeld()) emergency_stop_latched_ = false;
        break;
      case Control::kGearUp:
        gear_ = StepGear(gear_, +1);
        break;
      case Control::kGearDown:
        gear_ = StepGear(gear_, -1);
        break;
      case Control::kGearPark:
        gear_ = messages::Gear::kPark;
        break;
      case Control::kGearReverse:
        gear_ = messages::Gear::kReverse;
        break;
      case Control::kGearNeutral:
        gear_ = messages::Gear::kNeutral;
        break;
      case Control::kGearDrive:
        gear_ = messages::Gear::kDrive;
        break;
      case Control::kEnable:
      case Control::kEmergencyStop:
      case Control::kReset:
        break;
    }
  }
}

bool OperatorInputMapper::Held(Control control) const noexcept {
  return std::any_of(buttons_.begin(), buttons_.end(), [control](const Button& button) {
    return button.control == control && button.held;
  });
}

bool OperatorInputMapper::EmergencyStopHeld() const noexcept {
  return Held(Control::kEmergencyStop);
}

EventEffect OperatorInputMapper::Handle(std::size_t device, const input_event& event) noexcept {
  TELEOP_DEMAND(device < device_count_, "no such device");
  DeviceState& state = devices_[device];
  if (!state.open) return EventEffect::kNone;
  if (event.type == EV_SYN) {
    if (event.code == SYN_DROPPED) {
      state.dropping = true;
      return EventEffect::kDropped;
    }
    if (event.code != SYN_REPORT) return EventEffect::kNone;
    if (!state.dropping) {
      CommitFrame(device);
      return EventEffect::kNone;
    }
    // The frame in progress is unreliable: forget it; presses and releases may have been
    // lost, so the dead-man and the reset count as released until pressed again.
    state.dropping = false;
    ForgetFrame(device);
    for (Button& button : buttons_) {
      if (button.config.device_index == device &&
          (button.control == Control::kEnable || button.control == Control::kReset)) {
        button.held = false;
        button.pending_held = false;
      }
    }
    return EventEffect::kResyncAxes;
  }
  if (event.type == EV_KEY && event.value == kKeyPressed) {
    // A safety stop must not wait for the end of the frame, nor be lost with a discarded
    // one: a press that arrived is a press, whatever was dropped around it.
    for (const Button& button : buttons_) {
      if (button.control == Control::kEmergencyStop && button.config.device_index == device &&
          button.config.code == event.code) {
        emergency_stop_latched_ = true;
      }
    }
  }
  if (state.dropping) return EventEffect::kNone;
  if (event.type == EV_ABS) {
    for (Axis& axis : axes_) {
      if (axis.config.device_index == device && axis.config.code == event.code) {
        axis.pending_raw = event.value;
        axis.pending = true;
      }
    }
  } else if (event.type == EV_KEY) {
    for (Button& button : buttons_) {
      if (button.config.device_index != device || button.config.code != event.code) continue;
      switch (event.value) {
        case kKeyReleased:
          button.pending_held = false;
          break;
        case kKeyPressed:
          button.pending_held = true;
          button.pressed_in_frame = true;
          break;
        case kKeyRepeated:
          // No new press: it keeps a button held, but does not hold one that a (re)open or
          // dropped events released, so the dead-man needs a fresh press. The stop button
          // counts as held, so that its latch cannot be cleared while it repeats.
          if (button.control == Control::kEmergencyStop) button.pending_held = true;
          break;
        default:
          break;  // the kernel sends no other value
      }
    }
  }
  return EventEffect::kNone;
}

void OperatorInputMapper::Resync(std::size_t device, const AxisReports& reports) noexcept {
  TELEOP_DEMAND(device < device_count_, "no such device");
  for (std::size_t i = 0; i < axes_.size(); ++i) {
    Axis& axis = axes_[i];
    if (axis.config.device_index != device || !reports[i]) continue;
    axis.raw = reports[i]->value;
    axis.known = true;
  }
}

messages::DriverControls OperatorInputMapper::Controls() const noexcept {
  const auto travel = [](const Axis& axis) {
    const double span = static_cast<double>(axis.raw_max) - static_cast<double>(axis.raw_min);
    const double t = std::clamp(
        (static_cast<double>(axis.raw) - static_cast<double>(axis.raw_min)) / span, 0.0, 1.0);
    return axis.config.inverted ? 1.0 - t : t;
  };
  const auto pedal = [&](const Axis& axis) {
    return axis.known ? PastDeadZone(travel(axis), axis.config.dead_zone_fraction) : 0.0;
  };
  // -1 full right .. +1 full left (after inversion), with the dead zone around the centre.
  const Axis& steering = axes_[static_cast<std::size_t>(MappedAxis::kSteering)];
  double steering_fraction = 0.0;
  if (steering.known) {
    const double centred = 2.0 * travel(steering) - 1.0;
    steering_fraction = std::copysign(
        PastDeadZone(std::abs(centred), steering.config.dead_zone_fraction), centred);
  }
  messages::DriverControls controls;
  controls.throttle_fraction = pedal(axes_[static_cast<std::size_t>(MappedAxis::kThrottle)]);
  controls.brake_fraction = pedal(axes_[static_cast<std::size_t>(MappedAxis::kBrake)]);
  controls.steering_angle_rad = steering_fraction * max_road_wheel_angle_rad_;
  controls.gear = gear_;
  controls.enable = Held(Control::kEnable);
  controls.reset_request = Held(Control::kReset);
  controls.emergency_stop = emergency_stop_latched_;
  return controls;
}

}  // namespace teleop::master::hw
