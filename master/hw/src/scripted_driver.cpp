#include "teleop/master/hw/scripted_driver.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <string>

#include "teleop/core/setup_error.hpp"

namespace teleop::master::hw {
namespace {

// DriverControls' steering limit (|angle| <= 1 rad).
constexpr double kMaxSteeringAngle_rad = 1.0;

messages::Gear ToGear(vehicle::ScriptedGear gear) noexcept {
  switch (gear) {
    case vehicle::ScriptedGear::kPark:
      return messages::Gear::kPark;
    case vehicle::ScriptedGear::kReverse:
      return messages::Gear::kReverse;
    case vehicle::ScriptedGear::kNeutral:
      return messages::Gear::kNeutral;
    case vehicle::ScriptedGear::kDrive:
      return messages::Gear::kDrive;
  }
  return messages::Gear::kPark;
}

template <typename Track, typename T>
void AddIfSet(Track& track, double time_s, const std::optional<T>& value) {
  if (value) {
    track.times_s.push_back(time_s);
    track.values.push_back(*value);
  }
}

// The index of the last entry at or before `time_s`, or -1 when there is none.
std::ptrdiff_t LastAtOrBefore(const std::vector<double>& times_s, double time_s) noexcept {
  const auto after = std::upper_bound(times_s.begin(), times_s.end(), time_s);
  return std::distance(times_s.begin(), after) - 1;
}

}  // namespace

ScriptedDriver::ScriptedDriver(const std::vector<vehicle::TimelineEvent>& timeline,
                               ScriptInterpolation interpolation)
    : interpolation_{interpolation} {
  double previous_s = -INFINITY;
  for (const vehicle::TimelineEvent& event : timeline) {
    if (!(event.time_s >= previous_s) || !std::isfinite(event.time_s)) {
      throw SetupError("scripted driver: timeline event at " +
                       std::to_string(event.time_s) + " s is out of time order");
    }
    previous_s = event.time_s;
    if (event.steering_angle_rad && std::abs(*event.steering_angle_rad) > kMaxSteeringAngle_rad) {
      throw SetupError("scripted driver: the steering angle at " +
                       std::to_string(event.time_s) +
                       " s is beyond the driver controls' limit of 1 rad");
    }
    AddIfSet(throttle_fraction_, event.time_s, event.throttle_fraction);
    AddIfSet(brake_fraction_, event.time_s, event.brake_fraction);
    AddIfSet(steering_angle_rad_, event.time_s, event.steering_angle_rad);
    if (event.gear) AddIfSet(gear_, event.time_s, std::optional{ToGear(*event.gear)});
    AddIfSet(enable_, event.time_s, event.enable);
    AddIfSet(emergency_stop_, event.time_s, event.emergency_stop);
    if (event.reset_request) reset_presses_s_.push_back(event.time_s);
  }
}

template <typename T>
T ScriptedDriver::StepValue(const Track<T>& track, double time_s, T idle) noexcept {
  const std::ptrdiff_t i = LastAtOrBefore(track.times_s, time_s);
  return i < 0 ? idle : track.values[static_cast<std::size_t>(i)];
}

double ScriptedDriver::AnalogValue(const Track<double>& track, double time_s) const noexcept {
  const std::ptrdiff_t signed_i = LastAtOrBefore(track.times_s, time_s);
  if (signed_i < 0) return 0.0;
  const auto i = static_cast<std::size_t>(signed_i);
  if (interpolation_ == ScriptInterpolation::kStep || i + 1 >= track.times_s.size()) {
    return track.values[i];
  }
  // upper_bound put i at the last entry at or before time_s, so times_s[i + 1] > time_s >=
  // times_s[i]: the span is positive.
  // Of several entries at the next time, the last is the one in effect there: ramp to it.
  const std::size_t next = static_cast<std::size_t>(LastAtOrBefore(track.times_s, track.times_s[i + 1]));
  const double t0 = track.times_s[i];
  const double t1 = track.times_s[next];
  const double v0 = track.values[i];
  const double v1 = track.values[next];
  return v0 + (v1 - v0) * ((time_s - t0) / (t1 - t0));
}

messages::DriverControls ScriptedDriver::At(double time_s) const noexcept {
  messages::DriverControls controls;
  controls.throttle_fraction = AnalogValue(throttle_fraction_, time_s);
  controls.brake_fraction = AnalogValue(brake_fraction_, time_s);
  controls.steering_angle_rad = AnalogValue(steering_angle_rad_, time_s);
  controls.gear = StepValue(gear_, time_s, messages::Gear::kPark);
  controls.enable = StepValue(enable_, time_s, false);
  controls.emergency_stop = StepValue(emergency_stop_, time_s, false);
  const std::ptrdiff_t press = LastAtOrBefore(reset_presses_s_, time_s);
  controls.reset_request =
      press >= 0 &&
      time_s < reset_presses_s_[static_cast<std::size_t>(press)] + vehicle::kResetPressHold_s;
  return controls;
}

InputResult ScriptedDriver::Poll(double now_s) noexcept {
  if (!start_s_) start_s_ = now_s;
  script_time_s_ = now_s - *start_s_;
  return At(script_time_s_);
}

}  // namespace teleop::master::hw
