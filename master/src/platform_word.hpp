#pragma once
// The operator's word on the platform: `teleop-master home|engage|park|status` from the
// control channel's thread and --engage at start. Each word is judged on the supervisor's
// last snapshot and passed to the controller (whose requests are atomic); an engage before
// homing is done waits here, and the supervisor carries it out once the platform is parked at
// home. The lock keeps a word and the state it was judged on together; the loop never takes it.

#include <cstdint>
#include <expected>
#include <mutex>
#include <optional>
#include <string>

#include "teleop/master/control_channel.hpp"
#include "teleop/master/drive_loop.hpp"
#include "teleop/master/platform_controller.hpp"

namespace teleop::master {

class PlatformWord {
 public:
  explicit PlatformWord(PlatformController& controller) : controller_(controller) {}

  /// Supervisor: the newest snapshot, and whether the drive is ending (every word refused).
  void Observe(const LoopSnapshot& snapshot, bool ending, double now_s);
  /// Seconds since a word to home or engage that is not done yet; negative when none waits.
  [[nodiscard]] double PendingSeconds() const;
  [[nodiscard]] bool home_asked() const;

  /// `home|engage|park|status`: what was done, or why it was refused.
  std::expected<std::string, std::string> Run(ControlCommand command, double now_s);
  /// `reset`: asks the controller to clear latched faults (it does once parked). Returns what
  /// it did, or nullopt when no fault is latched.
  std::optional<std::string> Reset();
  /// --engage: the operator's word at start.
  void EngageAtStart(double now_s);

 private:
  void HomeLocked(double now_s);
  void AskEngageLocked(double now_s);
  [[nodiscard]] std::string DescribeLocked() const;

  mutable std::mutex mutex_;
  PlatformController& controller_;
  PlatformMode mode_ = PlatformMode::kOff;
  std::uint32_t faults_ = kFaultNone;
  bool ending_ = false;
  bool engage_pending_ = false;
  bool homing_asked_ = false;
  std::optional<double> word_since_s_;
  double now_s_ = 0.0;
};

}  // namespace teleop::master
