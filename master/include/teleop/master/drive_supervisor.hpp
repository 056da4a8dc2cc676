#pragma once
// The drive's supervisor as a pure state machine: at each tick (50 Hz by default) the wiring
// (drive_command.cpp) hands it what the loop's snapshot, the stop flag and the operator's
// pending word say, and carries out the actions it returns (start the operator, park, end).
// No clock, no thread, no I/O: the tests step it tick by tick (drive_supervisor_test.cpp).
//
// Phases: running (homing, engaged, waiting for the operator's word) -> parking (an end was
// decided: the operator stops and the controller parks) -> done (at rest, or the parking gave
// up after kDriveSettleTimeout_s).

#include <cstdint>
#include <optional>

#include "teleop/master/drive_command.hpp"
#include "teleop/master/platform_controller.hpp"
#include "teleop/master/vehicle_watch.hpp"

namespace teleop::master {

/// One tick's input: the loop's newest snapshot (the fields the supervisor judges), the time
/// and the requests.
struct SupervisorInput {
  double elapsed_s = 0.0;        ///< since the drive started (s, monotonic)
  bool stop_requested = false;   ///< SIGINT, SIGTERM or the caller
  std::uint64_t cycle = 0;       ///< LoopSnapshot::cycle
  PlatformMode mode = PlatformMode::kOff;
  std::uint32_t faults = kFaultNone;  ///< latched in the controller
  std::uint64_t vehicle_samples = 0;  ///< vehicle states the loop has taken
  double vehicle_stale_s = 0.0;  ///< LoopSnapshot::vehicle_stale_s
  double cue_engagement = 0.0;   ///< LoopSnapshot::cue_engagement (0: washed out to home)
  /// Since the operator's last word to home or engage, while it is not done yet (s);
  /// negative when no such word waits (PlatformWord::PendingSeconds, after this tick's
  /// Observe).
  double pending_word_s = -1.0;
};

/// The supervisor's rule for ending a drive, checked at every tick; nullopt: go on. `engaged`:
/// the platform has engaged since homing (false: still homing). A latched fault ends the drive
/// only with `options.engage_at_start` (--engage); without it the platform waits parked for the
/// operator. The first rule that holds wins. Before the first engage: a stop request ->
/// kSignal, the duration -> kDuration, a latched fault (with --engage) or a word to home or
/// engage still not done after kDriveSettleTimeout_s -> kHomingFailed. Once engaged: a latched
/// fault (with --engage) -> kFault; a vehicle seen once and not fresh for longer than
/// `options.park_after_vehicle_loss_s`, once the washout has faded the cue out to home (or,
/// should it not, kDriveSettleTimeout_s later) -> kVehicleLost (never before the first vehicle
/// state: the platform waits engaged at home); a stop request -> kSignal; the duration ->
/// kDuration.
[[nodiscard]] std::optional<DriveEndReason> DriveEndDue(const DriveOptions& options, bool engaged,
                                                        const SupervisorInput& input) noexcept;

/// What the wiring does after a tick, in this order.
struct SupervisorActions {
  bool start_operator = false;  ///< the platform engaged for the first time: the operator drives
  std::optional<DriveEndReason> end;  ///< an end was decided at this tick (for the log)
  bool park = false;  ///< stop the operator's stream, then ask the controller to park
  bool done = false;  ///< the drive is over: stop the loop and sum up
  bool at_rest = false;  ///< with `done`: parked or off (false: the parking gave up)
  double parking_s = 0.0;  ///< with `done`: from the park request (s)
};

/// The facts at the end that the exit status is decided from, besides the supervisor's own.
struct DriveEndFacts {
  PlatformMode mode = PlatformMode::kOff;  ///< the last snapshot's
  std::uint32_t faults = kFaultNone;
  bool home_asked = false;  ///< PlatformWord::home_asked
  bool had_operator = false;
  std::uint64_t vehicle_states = 0;
  std::optional<VehicleStop> first_uncommanded;
};

class DriveSupervisor {
 public:
  explicit DriveSupervisor(const DriveOptions& options);

  /// One tick. Not real-time (it runs on the supervisor's thread) but allocation-free.
  [[nodiscard]] SupervisorActions Tick(const SupervisorInput& input) noexcept;

  /// Parking or done: every operator's word is refused.
  [[nodiscard]] bool ending() const noexcept { return phase_ != Phase::kRunning; }
  [[nodiscard]] bool done() const noexcept { return phase_ == Phase::kDone; }
  /// Homed without a fault at some tick; engaged at some tick.
  [[nodiscard]] bool homed() const noexcept { return homed_; }
  [[nodiscard]] bool engaged() const noexcept { return engaged_; }
  /// Why the drive ends (meaningful once ending()).
  [[nodiscard]] DriveEndReason end_reason() const noexcept { return end_reason_; }

  /// The exit status: with --engage the drive was to home, engage and park; on the operator's
  /// word it was to end at rest without a fault, parked at home once homing was asked for.
  [[nodiscard]] DriveVerdict Verdict(const DriveEndFacts& facts) const;

 private:
  enum class Phase { kRunning, kParking, kDone };

  DriveOptions options_;
  Phase phase_ = Phase::kRunning;
  bool homed_ = false;
  bool engaged_ = false;
  DriveEndReason end_reason_ = DriveEndReason::kDuration;
  std::uint64_t park_request_cycle_ = 0;
  double park_started_s_ = 0.0;
};

}  // namespace teleop::master
