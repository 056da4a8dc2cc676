#include "teleop/master/drive_supervisor.hpp"

namespace teleop::master {

std::optional<DriveEndReason> DriveEndDue(const DriveOptions& options, bool engaged,
                                          const SupervisorInput& input) noexcept {
  const bool time_up = options.duration_s > 0.0 && input.elapsed_s >= options.duration_s;
  const bool fault_ends_it = options.engage_at_start && input.faults != kFaultNone;
  if (!engaged) {
    if (input.stop_requested) return DriveEndReason::kSignal;
    if (time_up) return DriveEndReason::kDuration;
    if (fault_ends_it || input.pending_word_s > kDriveSettleTimeout_s) {
      return DriveEndReason::kHomingFailed;
    }
    return std::nullopt;
  }
  if (fault_ends_it) return DriveEndReason::kFault;
  // Before any vehicle state the platform waits engaged at home: a slave may start later.
  // A lost vehicle's cue washes out first (the fade takes 2 s by default), so that the
  // platform is at home when parking begins.
  const bool washed_out = input.cue_engagement <= 1e-9;
  if (input.vehicle_samples > 0 && input.vehicle_stale_s > options.park_after_vehicle_loss_s &&
      (washed_out ||
       input.vehicle_stale_s > options.park_after_vehicle_loss_s + kDriveSettleTimeout_s)) {
    return DriveEndReason::kVehicleLost;
  }
  if (input.stop_requested) return DriveEndReason::kSignal;
  if (time_up) return DriveEndReason::kDuration;
  return std::nullopt;
}

DriveSupervisor::DriveSupervisor(const DriveOptions& options) : options_(options) {}

SupervisorActions DriveSupervisor::Tick(const SupervisorInput& input) noexcept {
  SupervisorActions actions;
  if (phase_ == Phase::kDone) {
    actions.done = true;
    return actions;
  }
  if (input.cycle > 1 && input.faults == kFaultNone && input.mode != PlatformMode::kOff &&
      input.mode != PlatformMode::kHoming) {
    homed_ = true;
  }
  if (phase_ == Phase::kRunning) {
    if (input.mode == PlatformMode::kEngaged && !engaged_) {
      engaged_ = true;
      actions.start_operator = true;  // the operator drives once the platform follows
    }
    actions.end = DriveEndDue(options_, engaged_, input);
    if (actions.end) {
      end_reason_ = *actions.end;
      phase_ = Phase::kParking;
      actions.park = true;
      // Only a snapshot taken after the controller saw the request counts as parked.
      park_request_cycle_ = input.cycle + 1;
      park_started_s_ = input.elapsed_s;
    }
    return actions;
  }
  const bool seen = input.cycle > park_request_cycle_ + 1;
  const bool at_rest = input.mode == PlatformMode::kParked || input.mode == PlatformMode::kOff;
  const double parking_s = input.elapsed_s - park_started_s_;
  if ((seen && at_rest) || parking_s > kDriveSettleTimeout_s) {
    phase_ = Phase::kDone;
    actions.done = true;
    actions.at_rest = seen && at_rest;
    actions.parking_s = parking_s;
  }
  return actions;
}

DriveVerdict DriveSupervisor::Verdict(const DriveEndFacts& facts) const {
  const bool parked_at_end = facts.mode == PlatformMode::kParked;
  const bool at_rest_at_end = parked_at_end || facts.mode == PlatformMode::kOff;
  const bool platform_ok =
      facts.faults == kFaultNone &&
      (options_.engage_at_start ? homed_ && engaged_ && parked_at_end
                                : at_rest_at_end && (!facts.home_asked || parked_at_end));
  return DecideDriveExit({.platform_ok = platform_ok,
                          .vehicle_lost = ending() && end_reason_ == DriveEndReason::kVehicleLost,
                          .had_operator = facts.had_operator,
                          .vehicle_states = facts.vehicle_states,
                          .first_uncommanded = facts.first_uncommanded});
}

}  // namespace teleop::master
