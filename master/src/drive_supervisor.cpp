#include "teleop/master/drive_supervisor.hpp"

namespace teleop::master {

std::optional<DriveEndReason> DriveEndDue(const DriveOptions& options,
                                          const DriveTick& tick) noexcept {
  const bool time_up = options.duration_s > 0.0 && tick.elapsed_s >= options.duration_s;
  if (!tick.driving) {
    if (tick.stop_requested) return DriveEndReason::kSignal;
    if (time_up) return DriveEndReason::kDuration;
    if ((tick.ends_on_fault && tick.faults != kFaultNone) ||
        tick.pending_word_s > kDriveSettleTimeout_s) {
      return DriveEndReason::kHomingFailed;
    }
    return std::nullopt;
  }
  if (tick.ends_on_fault && tick.faults != kFaultNone) return DriveEndReason::kFault;
  // Before any vehicle state the platform waits engaged at home: a slave may start later.
  // A lost vehicle's cue washes out first (the fade takes 2 s by default), so that the
  // platform is at home when parking begins.
  const bool washed_out = tick.cue_engagement <= 1e-9;
  if (tick.vehicle_samples > 0 && tick.vehicle_stale_s > options.park_after_vehicle_loss_s &&
      (washed_out ||
       tick.vehicle_stale_s > options.park_after_vehicle_loss_s + kDriveSettleTimeout_s)) {
    return DriveEndReason::kVehicleLost;
  }
  if (tick.stop_requested) return DriveEndReason::kSignal;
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
    actions.end = DriveEndDue(options_, {.driving = engaged_,
                                         .elapsed_s = input.elapsed_s,
                                         .stop_requested = input.stop_requested,
                                         .faults = input.faults,
                                         .vehicle_samples = input.vehicle_samples,
                                         .vehicle_stale_s = input.vehicle_stale_s,
                                         .cue_engagement = input.cue_engagement,
                                         .pending_word_s = input.pending_word_s,
                                         .ends_on_fault = options_.engage_at_start});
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
