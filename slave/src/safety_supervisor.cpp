#include "teleop/slave/safety_supervisor.hpp"

#include <cmath>

#include "teleop/core/demand.hpp"
#include "teleop/slave/config_bounds.hpp"

namespace teleop::slave {
namespace {

using messages::Gear;
using messages::StopCause;
using messages::SupervisorMode;

bool IsFraction(double value) noexcept { return value >= 0.0 && value <= 1.0; }

constexpr BrakeDemand FractionBrake(double fraction) noexcept {
  return BrakeDemand{BrakeMode::kFraction, fraction, 0.0};
}

}  // namespace

const char* ToString(Rejection reason) noexcept {
  switch (reason) {
    case Rejection::kNotFinite: return "not_finite";
    case Rejection::kOutOfRange: return "out_of_range";
    case Rejection::kReplayed: return "replayed";
    case Rejection::kOutOfOrder: return "out_of_order";
    case Rejection::kTooOld: return "too_old";
    case Rejection::kFromTheFuture: return "from_the_future";
    case Rejection::kNotCommander: return "not_commander";
    case Rejection::kNotArmed: return "not_armed";
  }
  return "unknown";
}

std::string SafetySupervisorConfigError(const SafetySupervisorConfig& config) {
  // The bounds live in config_bounds, which the loader reads them from too.
  const std::optional<bounds::SettingError> error = bounds::FindSupervisorSettingError(config);
  return error ? error->key + " " + error->message : std::string{};
}

SafetySupervisor::SafetySupervisor(const SafetySupervisorConfig& config) : config_(config) {
  TELEOP_DEMAND(SafetySupervisorConfigError(config).empty(),
                "SafetySupervisor needs a validated config (SafetySupervisorConfigError)");
}

std::optional<Rejection> SafetySupervisor::Validate(const DriverCommand& command, double now_s,
                                                    bool from_commander) const noexcept {
  if (!std::isfinite(command.source_time_s) || !std::isfinite(command.throttle_fraction) ||
      !std::isfinite(command.brake_fraction) || !std::isfinite(command.steering_angle_rad)) {
    return Rejection::kNotFinite;
  }
  if (command.invalid_at_edge || !IsFraction(command.throttle_fraction) ||
      !IsFraction(command.brake_fraction) ||
      std::abs(command.steering_angle_rad) > config_.max_steering_angle_rad ||
      static_cast<std::uint8_t>(command.gear) > static_cast<std::uint8_t>(Gear::kDrive)) {
    return Rejection::kOutOfRange;
  }
  if (from_commander && last_sequence_) {
    if (command.sequence_number == *last_sequence_) return Rejection::kReplayed;
    if (command.sequence_number < *last_sequence_) return Rejection::kOutOfOrder;
  }
  const double age_s = now_s - command.source_time_s;
  if (age_s > config_.max_command_age_s) return Rejection::kTooOld;
  if (age_s < -config_.max_command_lead_s) return Rejection::kFromTheFuture;
  return std::nullopt;
}

bool SafetySupervisor::CommanderLost(double now_s) const noexcept {
  return !last_valid_command_time_s_ ||
         now_s - *last_valid_command_time_s_ > config_.link_loss_timeout_s;
}

void SafetySupervisor::CountForeign(const WriterId& writer) noexcept {
  for (std::size_t i = 0; i < foreign_writer_count_; ++i) {
    if (foreign_writers_[i].writer == writer) {
      ++foreign_writers_[i].rejected;
      return;
    }
  }
  if (foreign_writer_count_ < kMaxForeignWriters) {
    foreign_writers_[foreign_writer_count_++] = ForeignWriter{writer, 1};
  } else {
    ++foreign_rejected_other_;
  }
}

bool SafetySupervisor::IsSafeFirstCommand(const DriverCommand& command) const noexcept {
  return command.enable && !command.emergency_stop && !command.reset_request &&
         command.throttle_fraction <= config_.arm_max_throttle_fraction &&
         command.brake_fraction >= config_.arm_min_brake_fraction;
}

bool SafetySupervisor::ObstacleInPath(const SupervisorInput& input, Gear gear,
                                      double clearance_m) const noexcept {
  // The direction of travel is what the gear asks for and what the wheels do: a car rolling
  // back in drive needs its rear sensors as much as one reversing.
  const double speed_mps = input.speed_mps;
  const bool forward = gear == Gear::kDrive || speed_mps > config_.standstill_speed_mps;
  const bool rearward = gear == Gear::kReverse || speed_mps < -config_.standstill_speed_mps;
  // A NaN speed is a latched fault already; here it counts as fast, never as slow.
  const double v = std::isfinite(speed_mps) ? std::abs(speed_mps) : 1.0e3;
  const double stopping_distance_m = v * config_.obstacle_reaction_time_s +
                                     v * v / (2.0 * config_.max_brake_deceleration_mps2) +
                                     config_.obstacle_margin_m + clearance_m;
  // A valid reading that is NaN is a broken sensor claiming a reading: treat it as blocked.
  auto blocks = [stopping_distance_m](const RangeReading& reading) noexcept {
    return reading.valid && (std::isnan(reading.range_m) || reading.range_m < stopping_distance_m);
  };
  const auto& us = input.ranges.ultrasonic;
  if (forward && (blocks(input.ranges.laser) ||
                  blocks(us[static_cast<std::size_t>(Ultrasonic::kFrontLeft)]) ||
                  blocks(us[static_cast<std::size_t>(Ultrasonic::kFrontRight)]))) {
    return true;
  }
  if (rearward && (blocks(us[static_cast<std::size_t>(Ultrasonic::kRearLeft)]) ||
                   blocks(us[static_cast<std::size_t>(Ultrasonic::kRearRight)]))) {
    return true;
  }
  return false;
}

std::uint32_t SafetySupervisor::ActiveFaults(const SupervisorInput& input) const noexcept {
  std::uint32_t faults = 0;
  for (const can::Ecu id : kSupervisedEcus) {
    const EcuHealth& ecu = input.can.of(id);
    if (ecu.feedback_timeout) faults |= fault::FeedbackTimeout(id);
    if (ecu.consecutive_e2e_errors >= config_.max_consecutive_e2e_errors) {
      faults |= fault::E2eErrors(id);
    }
    if (ecu.tracking_error) faults |= fault::TrackingError(id);
    if (ecu.reports_fault) faults |= fault::EcuReported(id);
  }
  if (input.can.bus_off) faults |= fault::kBusOff;
  if (!std::isfinite(input.speed_mps)) faults |= fault::kSpeedInvalid;
  return faults;
}

ActuatorDemand SafetySupervisor::Demand(double speed_mps, bool obstacle_in_path) const noexcept {
  ActuatorDemand demand;
  if (applied_) {
    demand.steering_angle_rad = applied_->steering_angle_rad;
    demand.steering_active = true;
    demand.gear = applied_->gear;
  }
  // Not finite counts as moving: keep braking.
  const bool moving = !(std::abs(speed_mps) <= config_.standstill_speed_mps);
  const BrakeDemand hold = FractionBrake(config_.hold_brake_fraction);
  const BrakeDemand maximum = FractionBrake(1.0);
  switch (mode_) {
    case SupervisorMode::kStandby:
      demand.brake = hold;
      break;
    case SupervisorMode::kDriving:
      demand.throttle_fraction = applied_->throttle_fraction;
      demand.brake = FractionBrake(applied_->brake_fraction);
      break;
    case SupervisorMode::kStopping:
      if (!moving) {
        demand.brake = hold;
      } else if (obstacle_in_path) {
        demand.brake = maximum;  // a link-loss stop that meets an obstacle brakes hard
      } else {
        demand.brake = BrakeDemand{BrakeMode::kDeceleration, 0.0,
                                   config_.controlled_stop_deceleration_mps2};
      }
      break;
    case SupervisorMode::kObstacleStop:
      demand.brake = moving ? maximum : hold;
      break;
    case SupervisorMode::kEmergencyStop:
    case SupervisorMode::kFaultStop:
      demand.brake = maximum;
      break;
  }
  return demand;
}

SupervisorOutput SafetySupervisor::Step(const SupervisorInput& input) noexcept {
  SupervisorOutput out;

  // Time: a clock that is not finite or runs backwards makes every timer meaningless.
  double now_s = input.now_s;
  if (!std::isfinite(now_s)) {
    latched_faults_ |= fault::kClockInvalid;
    now_s = last_now_s_.value_or(0.0);
  } else {
    if (last_now_s_ && now_s < *last_now_s_) latched_faults_ |= fault::kClockInvalid;
    last_now_s_ = now_s;  // resynchronise, so that a reset can clear the fault
  }

  const bool standstill = std::abs(input.speed_mps) <= config_.standstill_speed_mps;

  // A step that comes much later than the one before: the loop (or the whole process) was
  // stalled, and nothing watched the vehicle meanwhile.
  const bool stalled = last_step_s_ && now_s - *last_step_s_ > config_.loop_stall_timeout_s;
  last_step_s_ = now_s;
  if (stalled && (mode_ == SupervisorMode::kDriving || mode_ == SupervisorMode::kObstacleStop)) {
    mode_ = SupervisorMode::kStopping;
    stop_cause_ = StopCause::kLoopStall;
  }

  // The commander. Its role falls vacant once it is lost and the vehicle is stopped, so that a
  // restarted master (a new writer) or a second simulator can take over, never while moving.
  if (commander_ && CommanderLost(now_s) && standstill && mode_ != SupervisorMode::kDriving &&
      mode_ != SupervisorMode::kObstacleStop) {
    commander_.reset();
    last_sequence_.reset();
  }

  // The commands, oldest first.
  std::optional<DriverCommand> accepted;
  bool command_estop = false;
  bool command_reset = false;
  for (const DriverCommand& command : input.commands) {
    // Stopping is always allowed: the flag counts from every writer, valid or not.
    command_estop = command_estop || command.emergency_stop;
    const bool from_commander = commander_ && command.writer == *commander_;
    std::optional<Rejection> rejection;
    if (commander_ && !from_commander) {
      rejection = Rejection::kNotCommander;
      CountForeign(command.writer);
    } else {
      rejection = Validate(command, now_s, from_commander);
    }
    // The newest valid word on the e-stop, from the commander or while no one commands: a
    // reset needs it released.
    if (!rejection) estop_in_valid_command_ = command.emergency_stop;
    if (!rejection && !from_commander) {
      // No one commands: a valid reset request may clear latched stops (it moves nothing),
      // and a safe first command in standby or after a stop makes its writer the commander.
      command_reset = command_reset || command.reset_request;
      const bool may_take_over =
          mode_ == SupervisorMode::kStandby || mode_ == SupervisorMode::kStopping;
      if (may_take_over && latched_faults_ == 0 && !input.arming_inhibited &&
          IsSafeFirstCommand(command)) {
        commander_ = command.writer;
      } else {
        rejection = Rejection::kNotArmed;
        if (command.enable) ++refused_arm_count_;
      }
    }
    if (rejection) {
      ++rejected_counts_[static_cast<std::size_t>(*rejection)];
      out.command_rejection = rejection;
      continue;
    }
    accepted = command;
    last_sequence_ = command.sequence_number;
    last_valid_command_time_s_ = now_s;
    latest_ = command;
    command_reset = command_reset || command.reset_request;
  }
  const bool link_ok = !CommanderLost(now_s);

  // Latches. An emergency stop is honoured even from a rejected command: stopping is always
  // safe, and a garbled sample that carries one is more likely real than not.
  if (command_estop) latched_faults_ |= fault::kEmergencyStopCommand;
  if (input.remote_emergency_stop) latched_faults_ |= fault::kEmergencyStopRemote;
  if (input.local_emergency_stop) latched_faults_ |= fault::kEmergencyStopLocal;
  const std::uint32_t active_faults = ActiveFaults(input);
  latched_faults_ |= active_faults;

  // Reset: only at standstill with every cause gone; the commander stays.
  bool just_reset = false;
  if ((input.reset_request || command_reset) && latched_faults_ != 0) {
    const bool estop_engaged = command_estop || input.remote_emergency_stop ||
                               input.local_emergency_stop || estop_in_valid_command_;
    const bool clock_ok = std::isfinite(input.now_s);
    if (active_faults == 0 && !estop_engaged && clock_ok && standstill) {
      latched_faults_ = 0;
      mode_ = SupervisorMode::kStandby;
      stop_cause_ = StopCause::kNone;
      just_reset = true;
    } else {
      ++refused_reset_count_;
    }
  }

  const Gear travel_gear = latest_ ? latest_->gear : Gear::kPark;
  const bool obstacle = ObstacleInPath(input, travel_gear, 0.0);
  const bool way_clear = !ObstacleInPath(input, travel_gear, config_.obstacle_clear_hysteresis_m);

  if ((latched_faults_ & fault::kAnyEmergencyStop) != 0) {
    mode_ = SupervisorMode::kEmergencyStop;
  } else if (latched_faults_ != 0) {
    mode_ = SupervisorMode::kFaultStop;
  } else {
    // Arming: only from a command that arrived in this step (so it is fresh by construction)
    // and not in the step of a reset (the first command must follow the reset).
    if ((mode_ == SupervisorMode::kStandby || mode_ == SupervisorMode::kStopping) && accepted &&
        !just_reset && latest_->enable && !latest_->reset_request) {
      if (IsSafeFirstCommand(*latest_)) {
        mode_ = SupervisorMode::kDriving;
        stop_cause_ = StopCause::kNone;
      } else {
        ++refused_arm_count_;
      }
    }
    if (mode_ == SupervisorMode::kDriving || mode_ == SupervisorMode::kObstacleStop) {
      if (!link_ok) {
        mode_ = SupervisorMode::kStopping;
        stop_cause_ = StopCause::kLinkLoss;
      } else if (!latest_->enable) {
        mode_ = SupervisorMode::kStopping;
        stop_cause_ = StopCause::kDeadManReleased;
      } else if (mode_ == SupervisorMode::kDriving) {
        if (obstacle) mode_ = SupervisorMode::kObstacleStop;
      } else if (way_clear && latest_->throttle_fraction <= config_.arm_max_throttle_fraction) {
        mode_ = SupervisorMode::kDriving;
      }
      // While driving, and during an obstacle stop (the link is sound, so the operator may
      // steer or select reverse to get away), the operator's steering and gear apply; the
      // obstacle stop ignores the throttle.
      if (mode_ == SupervisorMode::kDriving || mode_ == SupervisorMode::kObstacleStop) {
        applied_ = latest_;
      }
    }
  }

  out.mode = mode_;
  switch (mode_) {
    case SupervisorMode::kStopping: out.stop_cause = stop_cause_; break;
    case SupervisorMode::kObstacleStop: out.stop_cause = StopCause::kObstacle; break;
    case SupervisorMode::kEmergencyStop: out.stop_cause = StopCause::kEmergencyStop; break;
    case SupervisorMode::kFaultStop: out.stop_cause = StopCause::kFault; break;
    case SupervisorMode::kStandby:
    case SupervisorMode::kDriving: out.stop_cause = StopCause::kNone; break;
  }
  out.latched_faults = latched_faults_;
  out.demand = Demand(input.speed_mps, obstacle);
  out.accepted_command = accepted;
  out.link_ok = link_ok;
  out.obstacle_in_path = obstacle;
  out.refused_arm_count = refused_arm_count_;
  out.refused_reset_count = refused_reset_count_;
  out.rejected_counts = rejected_counts_;
  out.commander = commander_;
  out.foreign_writers = foreign_writers_;
  out.foreign_writer_count = foreign_writer_count_;
  out.foreign_rejected_other = foreign_rejected_other_;
  return out;
}

}  // namespace teleop::slave
