#pragma once
/// @file
/// A scripted driver for demos and tests: plays the driver timeline of a scenario file
/// (deploy/scenarios/*.yaml, format in teleop/vehicle/scenario.hpp) through the same
/// OperatorInput interface as the real wheel and pedals.

#include <cstdint>
#include <optional>
#include <vector>

#include "teleop/master/hw/operator_input.hpp"
#include "teleop/vehicle/scenario.hpp"

namespace teleop::master::hw {

/// How the analog controls (throttle, brake, steering) move between timeline events.
enum class ScriptInterpolation : std::uint8_t {
  /// Each value holds from the event that sets it until the next one that sets it: exactly
  /// vehicle::ScriptAt's driver.
  kStep,
  /// Each analog value ramps linearly from one event that sets it to the next event that
  /// sets it, and holds after the last. Before the first event that sets it, it has its idle
  /// value (0) and jumps to the first event's value there. Gear, enable and emergency stop
  /// always step.
  kLinear,
};

/// Plays a timeline of driver inputs. Script time 0 is the `now_s` of the first Poll, so the
/// script starts when the 100 Hz loop does. Before the first event the driver is idle (park,
/// not enabled, no pedals, straight); after the last event every value holds. The script
/// never reports a fault. A `reset_request` event is a press of the reset button: the
/// controls carry reset_request for vehicle::kResetPressHold_s from the event's time. Poll and At are real-time safe (a binary search, no allocation).
class ScriptedDriver final : public OperatorInput {
 public:
  /// `timeline` sorted by time (as vehicle::LoadScenario returns it). Throws
  /// SetupError for an unsorted timeline or a steering angle beyond
  /// the DriverControls limit of 1 rad. Events that set only injected faults are ignored.
  ScriptedDriver(const std::vector<vehicle::TimelineEvent>& timeline,
                 ScriptInterpolation interpolation);

  [[nodiscard]] InputResult Poll(double now_s) noexcept override;

  /// The controls at script time `time_s` (s since the script started); `header` zero.
  [[nodiscard]] messages::DriverControls At(double time_s) const noexcept;

  /// Script time of the last Poll (0 before the first).
  [[nodiscard]] double script_time_s() const noexcept { return script_time_s_; }

 private:
  // The times at which one control is set, and the values it is set to.
  template <typename T>
  struct Track {
    std::vector<double> times_s;
    std::vector<T> values;
  };

  template <typename T>
  [[nodiscard]] static T StepValue(const Track<T>& track, double time_s, T idle) noexcept;
  [[nodiscard]] double AnalogValue(const Track<double>& track, double time_s) const noexcept;

  ScriptInterpolation interpolation_;
  Track<double> throttle_fraction_;
  Track<double> brake_fraction_;
  Track<double> steering_angle_rad_;
  Track<messages::Gear> gear_;
  Track<bool> enable_;
  Track<bool> emergency_stop_;
  std::vector<double> reset_presses_s_;  ///< times of the reset presses, sorted
  std::optional<double> start_s_;
  double script_time_s_ = 0.0;
};

}  // namespace teleop::master::hw
