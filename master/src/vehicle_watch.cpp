#include "teleop/master/vehicle_watch.hpp"

#include <cstdio>

namespace teleop::master {

using messages::StopCause;
using messages::SupervisorMode;

const char* ToString(StopOwner owner) noexcept {
  switch (owner) {
    case StopOwner::kOperator: return "operator";
    case StopOwner::kProtective: return "protective";
    case StopOwner::kUncommanded: return "uncommanded";
  }
  return "unknown";
}

StopOwner OwnerOf(StopCause cause, bool operator_estop) noexcept {
  switch (cause) {
    case StopCause::kDeadManReleased:
      return StopOwner::kOperator;
    case StopCause::kEmergencyStop:
      // The vehicle cannot say whose stop it is beyond "remote": if the master's was engaged,
      // the operator asked for it (another station's may have been engaged too).
      return operator_estop ? StopOwner::kOperator : StopOwner::kUncommanded;
    case StopCause::kObstacle:
      return StopOwner::kProtective;
    case StopCause::kNone:
    case StopCause::kLinkLoss:
    case StopCause::kLoopStall:
    case StopCause::kFault:
      return StopOwner::kUncommanded;
  }
  return StopOwner::kUncommanded;
}

bool IsStopMode(SupervisorMode mode) noexcept {
  return mode == SupervisorMode::kStopping || mode == SupervisorMode::kObstacleStop ||
         mode == SupervisorMode::kEmergencyStop || mode == SupervisorMode::kFaultStop;
}

std::optional<VehicleModeChange> VehicleStopLog::Observe(const messages::VehicleState& state,
                                                         double t_s, bool operator_estop,
                                                         bool after_operator) {
  if (mode_ && *mode_ == state.supervisor_mode && cause_ == state.stop_cause) {
    return std::nullopt;
  }
  VehicleModeChange change;
  change.t_s = t_s;
  change.from_mode = mode_;
  change.mode = state.supervisor_mode;
  change.cause = state.stop_cause;
  change.speed_mps = state.speed_mps;
  change.latched_faults = state.latched_faults;
  const bool was_stopped = mode_ && IsStopMode(*mode_);
  const bool new_cause = cause_ != state.stop_cause;
  if (IsStopMode(state.supervisor_mode) && (!was_stopped || new_cause)) {
    VehicleStop stop;
    stop.t_s = t_s;
    stop.mode = state.supervisor_mode;
    stop.cause = state.stop_cause;
    stop.speed_mps = state.speed_mps;
    stop.latched_faults = state.latched_faults;
    stop.owner = OwnerOf(state.stop_cause, operator_estop);
    stop.after_operator = after_operator;
    stops_.push_back(stop);
    change.stop = stop;
  }
  mode_ = state.supervisor_mode;
  cause_ = state.stop_cause;
  ++changes_;
  return change;
}

std::optional<VehicleStop> VehicleStopLog::FirstUncommanded() const {
  for (const VehicleStop& stop : stops_) {
    if (stop.owner == StopOwner::kUncommanded && !stop.after_operator) return stop;
  }
  return std::nullopt;
}

std::optional<VehicleStateGap> VehicleStateGapWatch::Tick(double t_s, bool seen, double stale_s) {
  const bool open = !gaps_.empty() && gaps_.back().open;
  if (!seen) return std::nullopt;
  if (stale_s > timeout_s_) {
    if (open) {
      gaps_.back().duration_s = stale_s;
      return std::nullopt;
    }
    gaps_.push_back({t_s - stale_s, stale_s, true});
    return gaps_.back();
  }
  if (open) {
    gaps_.back().open = false;
    gaps_.back().duration_s = t_s - gaps_.back().t_s - stale_s;
    return gaps_.back();
  }
  return std::nullopt;
}

DriveVerdict DecideDriveExit(const DriveOutcome& outcome) {
  if (!outcome.platform_ok) {
    return {kDriveExitFailed,
            "the platform did not end at rest without a fault (with --engage: homed, engaged "
            "and parked)"};
  }
  if (outcome.vehicle_lost) {
    return {kDriveExitVehicleLost, "the vehicle was lost (no fresh vehicle state)"};
  }
  if (outcome.had_operator && outcome.vehicle_states == 0) {
    return {kDriveExitNoVehicle, "no vehicle state ever arrived: the operator drove no vehicle"};
  }
  if (outcome.had_operator && outcome.first_uncommanded) {
    const VehicleStop& stop = *outcome.first_uncommanded;
    char text[160];
    std::snprintf(text, sizeof text,
                  "the vehicle stopped for %s at %.2f s (%.2f m/s), which the operator did not "
                  "command",
                  messages::ToString(stop.cause), stop.t_s, stop.speed_mps);
    return {kDriveExitVehicleStopped, text};
  }
  return {kDriveExitOk, "the drive ended as commanded"};
}

}  // namespace teleop::master
