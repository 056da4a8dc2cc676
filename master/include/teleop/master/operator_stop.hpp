#pragma once
// The master's emergency stop and reset, as the operator gives them: a pure state, fed by the
// operator's input (the wheel's latched e-stop button or the scenario's emergency_stop, and
// the reset button or the scenario's reset press) and by a person at a terminal
// (`teleop-master estop engage|release`, `teleop-master reset`).
//
// Rules:
// - Engaged while the input's e-stop is engaged or the terminal's is; each source has its own
//   latch and only that source releases it (the wheel's clear button, the scenario's event,
//   `estop release`). Nothing releases a stop by itself.
// - A reset is a press: reset_request is set from the press for kResetHold_s, and as long as
//   the input's reset button is held. It is never sent while the master's own stop is engaged
//   (the vehicle would refuse it), and a terminal reset is refused then, with the reason.
// Times are monotonic seconds of one clock; no IO, no clock, no allocation but the replies.

#include <cstdint>
#include <expected>
#include <optional>
#include <string>

namespace teleop::master {

/// How long one reset press is held in the driver controls (s): fifty 100 Hz samples, so
/// that losing some on the best-effort topic cannot lose the press.
inline constexpr double kResetHold_s = 0.5;

/// What the driver controls and the emergency-stop topic carry at one time.
struct OperatorStopOutput {
  bool engaged = false;        ///< the master's e-stop (flag in driver_controls and topic)
  bool reset_request = false;  ///< reset_request in driver_controls
};

class OperatorStop {
 public:
  /// The operator input's levels at `now_s`: its e-stop (already latched by the device, or the
  /// scenario's level) and its reset button (held or pressed). Returns what to send now.
  OperatorStopOutput Update(double now_s, bool input_estop, bool input_reset) noexcept;
  /// What to send at `now_s` without new input (no operator input, or between its samples).
  [[nodiscard]] OperatorStopOutput Output(double now_s) const noexcept;

  /// The terminal's commands. Each returns what happened (for the person at the terminal) or
  /// why nothing did.
  std::expected<std::string, std::string> Engage(double now_s);
  std::expected<std::string, std::string> Release(double now_s);
  std::expected<std::string, std::string> Reset(double now_s);
  /// "engaged (terminal)", "released", ... for `estop status` and the log.
  [[nodiscard]] std::string Describe() const;

  [[nodiscard]] bool engaged() const noexcept { return input_estop_ || terminal_estop_; }
  /// Whether the master's stop was engaged at some time in [now_s - window_s, now_s]: a stop
  /// the vehicle reports shortly after the operator released it was still the operator's.
  [[nodiscard]] bool EngagedWithin(double now_s, double window_s) const noexcept;
  /// How many times the stop went from released to engaged.
  [[nodiscard]] std::uint64_t engagements() const noexcept { return engagements_; }

 private:
  void Track(double now_s, bool was_engaged) noexcept;

  bool input_estop_ = false;
  bool terminal_estop_ = false;
  bool input_reset_ = false;
  std::optional<double> reset_until_s_;
  std::optional<double> released_at_s_;
  std::uint64_t engagements_ = 0;
};

}  // namespace teleop::master
